//! The paper's numerical example as a built-in preset.
//!
//! Values from the paper's section "Numerical examples": one four-axle vehicle at
//! 27.78 m/s over a 30 m simply supported span between two 45 m embankments, track on a
//! dummy slab (I_s = m_s = 1e-10, pads 1e13 N/m), dt = 0.005 s. Rail, pad and layer
//! values are for both rails together.

/// The preset's cases are chosen by the paper's irregularity type.
pub use super::irregularity::IrregularityKind;

use super::{
    case::Case,
    irregularity::{CosineDip, Irregularities, SupportLayer, SupportVoid},
    layout::{DampingRatio, Layout, Span},
    observation::Observation,
    section::BeamSection,
    settings::{InitialState, Integrator, RunSettings, VehicleModel},
    track::{ContinuousLayer, Pads, Slab, Track},
    vehicle::{FourAxleCar, Vehicle},
};

pub fn paper_vehicle() -> Vehicle {
    Vehicle::FourAxleCar(FourAxleCar {
        car_body_mass_kg: 4.175e4,
        car_body_pitch_inertia_kgm2: 2.08e6,
        bogie_mass_kg: 3040.0,
        bogie_pitch_inertia_kgm2: 3.93e3,
        wheelset_mass_kg: 1.78e3,
        secondary_stiffness_n_per_m: 5.3e5,
        secondary_damping_ns_per_m: 9.02e4,
        primary_stiffness_n_per_m: 1.18e6,
        primary_damping_ns_per_m: 3.92e4,
        half_bogie_distance_m: 8.75,
        half_axle_distance_m: 1.25,
        wheel_radius_m: super::vehicle::DEFAULT_WHEEL_RADIUS_M,
    })
}

pub fn paper_track() -> Track {
    Track {
        model: Default::default(),
        ballasted: true,
        rail: BeamSection {
            youngs_modulus_pa: 2.06e11,
            second_moment_m4: 2.0 * 2.037e-5,
            mass_per_length_kg_per_m: 2.0 * 51.5,
        },
        slab: Some(Slab {
            section: BeamSection {
                youngs_modulus_pa: 2.1e10,
                second_moment_m4: 1e-10,
                mass_per_length_kg_per_m: 1e-10,
            },
            pads: Pads { stiffness_n_per_m: 1e13, damping_ns_per_m: 0.0, spacing_m: None },
        }),
        support: ContinuousLayer { stiffness_n_per_m2: 2.0 * 6.58e7, damping_ns_per_m2: 2.0 * 3.21e4 },
    }
}

pub fn paper_span() -> Span {
    Span {
        length_m: 30.0,
        section: BeamSection { youngs_modulus_pa: 2.943e10, second_moment_m4: 2.88, mass_per_length_kg_per_m: 1.2e4 },
        damping_ratio: DampingRatio::Fraction(0.02),
        kind: None,
        en1991_additional_damping: false,
        continuous_with_next: false,
    }
}

pub fn paper_layout() -> Layout {
    Layout { left_embankment_m: 45.0, spans: vec![paper_span()], right_embankment_m: 45.0 }
}

pub fn paper_run() -> RunSettings {
    RunSettings {
        speed_m_per_s: 27.78,
        acceleration_m_per_s2: 0.0,
        time_step_s: 0.005,
        max_advance_per_step: None,
        element_length_m: 0.25,
        // The paper names Newmark-β without its constants. Plain average acceleration at
        // this step (v dt / h = 0.56) rings in the mesh modes (docs/convergence.md); a
        // little numerical damping removes that and leaves the converged peaks unchanged.
        integrator: Integrator::DampedNewmark { gamma: 0.55 },
        entry_margin_m: 5.0,
        exit_margin_m: 5.0,
        initial_state: InitialState::StaticEquilibrium,
        vehicle_model: VehicleModel::Interaction,
        contact: Default::default(),
        verify: None,
    }
}

/// The paper's dip: 1 mm deep, 1 m long, deepest at the rail midpoint (60 m).
pub fn paper_dip() -> CosineDip {
    CosineDip { depth_m: 1e-3, length_m: 1.0, centre_m: 60.0 }
}

/// The paper's subsidence: 0.2 m of the slab-bridge layer removed right of the rail
/// midpoint.
pub fn paper_void() -> SupportVoid {
    SupportVoid { start_m: 60.0, length_m: 0.2, layer: SupportLayer::Continuous }
}

/// The paper's irregularities of one of its four types (Table 1): none, its dip, its
/// void, or both; a random kind adds a German low-disturbance profile (seed 0, sample 0),
/// which a study's `[random]` table replaces.
pub fn paper_irregularities(kind: IrregularityKind) -> Irregularities {
    let dips = if kind.has_dip() { vec![paper_dip()] } else { vec![] };
    let voids = if kind.has_void() { vec![paper_void()] } else { vec![] };
    let random = kind.has_random().then_some(super::random_track::RandomIrregularity {
        spectrum: super::random_track::Spectrum::Named(super::random_track::NamedSpectrum::GermanLow),
        wavelength_m: None,
        seed: 0,
        sample: 0,
        ramp_m: super::random_track::DEFAULT_RAMP_M,
    });
    Irregularities { dips, voids, random }
}

/// The paper's printed Table 1 for its four irregularity types, as the peak columns of
/// vtb's tables that correspond to its rows (DESIGN.md section 3 says which column
/// matches which row; docs/paper-table1.md why some differ): per type, the values of
/// [`PAPER_TABLE1_COLUMNS`].
pub const PAPER_TABLE1: [(IrregularityKind, [f64; 7]); 4] = [
    (IrregularityKind::SMOOTH, [2.228, 0.0196, 2.407, 7.316, 2.117, 0.0447, 135.3]),
    (IrregularityKind::DIP, [2.228, 0.0249, 2.686, 21.88, 2.117, 0.346, 138.3]),
    (IrregularityKind::VOID, [2.633, 0.0237, 3.469, 8.026, 2.677, 0.1058, 135.4]),
    (IrregularityKind::DIP_AND_VOID, [2.633, 0.0237, 3.78, 27.18, 2.678, 0.4043, 139.6]),
];

/// The columns of [`PAPER_TABLE1`]'s values, in order: car body, rail and bridge
/// displacement and acceleration, and the front wheel's largest contact force.
pub const PAPER_TABLE1_COLUMNS: [&str; 7] = [
    "car_body_disp_mm",
    "car_body_acc_ms2",
    "rail_disp_mm",
    "rail_acc_ms2",
    "bridge_disp_mm",
    "bridge_acc_ms2",
    "contact_front_max_kn",
];

/// The paper's Table 1 values for `case` when it is the paper's example of one of the
/// four types exactly (the preset unchanged): those of [`PAPER_TABLE1_COLUMNS`].
pub fn paper_table1_values(case: &Case) -> Option<[f64; 7]> {
    paper_table1_row(case).map(|r| PAPER_TABLE1[r].1)
}

/// The row of [`PAPER_TABLE1`] whose example `case` is, exactly.
pub fn paper_table1_row(case: &Case) -> Option<usize> {
    PAPER_TABLE1.iter().position(|(kind, _)| paper_case(*kind) == *case)
}

/// The paper's example with the given irregularity type.
pub fn paper_case(kind: IrregularityKind) -> Case {
    Case {
        vehicle: paper_vehicle(),
        train: Default::default(),
        track: paper_track(),
        layout: paper_layout(),
        irregularities: paper_irregularities(kind),
        observation: Observation::default(),
        run: paper_run(),
    }
}
