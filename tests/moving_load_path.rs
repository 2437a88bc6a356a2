//! The moving-load path: trains of constant forces, one solve per step, on the track or
//! on the bare deck (`track.model = "none"`), with the static deflection, the dynamic
//! amplification and the end rotation.

mod common;

use std::f64::consts::PI;
use vtb::model::hslm::Hslm;
use vtb::model::layout::{Layout, Span};
use vtb::model::preset::{self, IrregularityKind, paper_case};
use vtb::model::settings::{Integrator, VehicleModel};
use vtb::model::track::TrackModel;
use vtb::model::train::Axle;
use vtb::model::{Case, irregularity::Irregularities, observation::Observation};
use vtb::response::CasePeaks;
use vtb::{SimulationOptions, simulate};

fn run(case: &Case, through_coupled_step: bool) -> CasePeaks {
    let options = SimulationOptions { moving_forces_through_coupled_step: through_coupled_step, ..Default::default() };
    simulate(case, &options).unwrap().peaks
}

/// TEST GOAL: the paper case with its car as moving forces (`run.vehicle_model =
/// "moving_forces"`) and a four-axle train of axle loads give, through the one-solve load
/// path, the same peaks as the same forces carried through the coupled step as massless
/// wheels, within 1e-9 relative on displacements, forces and rotations and 1e-7 on
/// accelerations (recovered from differences of displacements, so rounding in the
/// different order of operations grows by about 1/(ω dt)²): the load path is the coupled
/// model with `P` known.
#[test]
fn the_load_path_is_the_coupled_step_with_known_forces() {
    let mut car = paper_case(IrregularityKind::DIP);
    car.run.vehicle_model = VehicleModel::MovingForces;
    let mut axles = paper_case(IrregularityKind::SMOOTH);
    axles.train.axles = [(0.0, 170.0), (3.0, 170.0), (14.0, 200.0), (17.0, 200.0)]
        .map(|(position_m, load_kn)| Axle { position_m, load_kn })
        .to_vec();
    axles.run.integrator = Integrator::WilsonTheta { theta: 1.4 };
    for case in [car, axles] {
        let (fast, coupled) = (run(&case, false), run(&case, true));
        for (what, a, b, tol) in [
            ("rail disp", fast.rail_disp_mm(), coupled.rail_disp_mm(), 1e-9),
            ("rail acc", fast.rail_acc_ms2(), coupled.rail_acc_ms2(), 1e-7),
            ("bridge disp", fast.bridge_disp_mm(), coupled.bridge_disp_mm(), 1e-9),
            ("bridge static disp", fast.bridge_disp_static_mm(), coupled.bridge_disp_static_mm(), 1e-9),
            ("bridge acc", fast.bridge_acc_ms2(), coupled.bridge_acc_ms2(), 1e-7),
            ("bridge acc EN", fast.bridge_acc_en_ms2(), coupled.bridge_acc_en_ms2(), 1e-7),
            ("end rotation", fast.bridge_end_rotation.max, coupled.bridge_end_rotation.max, 1e-9),
            ("contact", fast.contact_front().max, coupled.contact_front().max, 1e-9),
        ] {
            common::assert_close(what, a, b, tol);
        }
    }
}

/// A simply supported span alone, no track: the EN 1991-2 moving-load model.
fn bare_deck(span: Span, embankment_m: f64) -> Case {
    let mut case = paper_case(IrregularityKind::SMOOTH);
    case.track.model = TrackModel::None;
    case.layout = Layout { left_embankment_m: embankment_m, spans: vec![span], right_embankment_m: embankment_m };
    case.irregularities = Irregularities::default();
    case.observation = Observation::default();
    case.run.integrator = Integrator::AverageAcceleration;
    case.run.entry_margin_m = 1.0;
    case.run.exit_margin_m = 1.0;
    case
}

/// TEST GOAL: one force crossing the paper's 30 m span with no track: the static
/// deflection column is P L³ / (48 EI) (0.8944 mm by hand) to 1e-6, and the dynamic
/// amplification is the peak of Frýba's series over that static value, within 1 %.
/// Reference: Frýba (1999), eq. (1.21), and the textbook midspan deflection of a
/// simply supported beam under a central point load.
#[test]
fn one_force_on_a_bare_deck_has_fryba_s_amplification() {
    let p = 134_764.875;
    let span = preset::paper_span();
    let mut case = bare_deck(Span { damping_ratio: 0.0.into(), ..span }, 45.0);
    case.vehicle = common::moving_force(p);
    case.run.time_step_s = 0.0005;
    case.run.speed_m_per_s = 27.78;
    let peaks = run(&case, false);
    let static_m = p * span.length_m.powi(3) / (48.0 * span.section.flexural_rigidity_nm2());
    assert!((static_m - 0.8944e-3).abs() < 1e-7, "hand value {static_m}");
    common::assert_close("static deflection", peaks.bridge_disp_static_mm(), static_m * 1e3, 1e-6);
    let v = case.run.speed_m_per_s;
    let t_on = span.length_m / v;
    let peak_ref =
        (0..=20_000).map(|i| common::fryba_midspan(p, &span, v, t_on * i as f64 / 20_000.0)).fold(0.0, f64::max);
    common::assert_close("DAF", peaks.bridge_daf(), peak_ref / static_m, 0.01);
    assert!(
        !peaks.rail_disp_mm().is_finite() && !peaks.rail_acc_ms2().is_finite(),
        "no rail to read: empty in the table"
    );
    // End rotation under the static load at midspan would be P L² / (16 EI); the moving
    // force turns the bearing most near the far end: at least that much, at most 2x.
    let theta_mid = p * span.length_m.powi(2) / (16.0 * span.section.flexural_rigidity_nm2());
    let theta = peaks.bridge_end_rotation.max;
    assert!(theta > theta_mid && theta < 2.0 * theta_mid, "end rotation {theta:e} vs P L²/16EI = {theta_mid:e}");
}

/// TEST GOAL: the quasi-static limit: HSLM-A1 on a bare 25 m span at 1 m/s has a dynamic
/// amplification within 0.5 % of 1 (the loads change over seconds, the span's period
/// is 0.28 s), and at 5 m/s it is still within 2 % (EN 1991-2 6.4.6.5: φ'dyn -> 0 as
/// v -> 0).
#[test]
fn the_amplification_tends_to_one_as_the_speed_tends_to_zero() {
    for (v, tol) in [(1.0, 0.005), (5.0, 0.02)] {
        let mut case = bare_deck(shipped_span(), 400.0);
        case.train.hslm = Some(Hslm::A1);
        case.run.speed_m_per_s = v;
        case.run.time_step_s = 0.01;
        case.run.element_length_m = 0.5;
        case.run.max_advance_per_step = None;
        let peaks = run(&case, false);
        let daf = peaks.bridge_daf();
        assert!((daf - 1.0).abs() < tol, "DAF at {v} m/s = {daf}");
    }
}

/// The span of `studies/en1991-hslm.toml`: 25 m of prestressed concrete, 15 t/m,
/// EI = 3.6e10 x 0.85 N m² (n0 = 3.59 Hz), 1 % damping (EN 1991-2 Table 6.6, L >= 20 m).
fn shipped_span() -> Span {
    let mut span = preset::paper_span();
    span.length_m = 25.0;
    span.section.youngs_modulus_pa = 3.6e10;
    span.section.second_moment_m4 = 0.85;
    span.section.mass_per_length_kg_per_m = 15_000.0;
    span.damping_ratio = 0.01.into();
    span
}

/// The modal moving-load solution of a damped simply supported beam, midspan
/// deflection and acceleration, over modes `1..=modes`: each modal coordinate obeys
/// `q̈ₙ + 2ζₙωₙ q̇ₙ + ωₙ² qₙ = (2 / m L) Σₖ Pₖ sin(nπ xₖ/L)` (the loads on the span),
/// `w(L/2) = Σ qₙ sin(nπ/2)`, integrated by classical RK4 at `dt` (Frýba 1999, section
/// 1.3; Biggs, *Introduction to Structural Dynamics* (1964), 8.2). Returns the peak
/// midspan deflection and acceleration while any load is on the span or within `tail_s`
/// after the last one leaves.
fn modal_series(span: &Span, zeta: &[f64], axles_behind_front_m: &[f64], load_n: f64, v: f64) -> (f64, f64) {
    let (l, m) = (span.length_m, span.section.mass_per_length_kg_per_m);
    let c = (span.section.flexural_rigidity_nm2() / m).sqrt();
    let omega: Vec<f64> = (1..=zeta.len()).map(|n| (n as f64 * PI / l).powi(2) * c).collect();
    let last = axles_behind_front_m.iter().copied().fold(0.0, f64::max);
    let force = |n: usize, t: f64| -> f64 {
        let front = v * t;
        let mut sum = 0.0;
        for &d in axles_behind_front_m {
            let x = front - d;
            if x > 0.0 && x < l {
                sum += (n as f64 * PI * x / l).sin();
            }
        }
        2.0 * load_n * sum / (m * l)
    };
    let duration = (l + last) / v + 0.5;
    let dt = 2e-4;
    let steps = (duration / dt).ceil() as usize;
    let mut q = vec![[0.0f64; 2]; zeta.len()];
    let (mut w_max, mut a_max): (f64, f64) = (0.0, 0.0);
    for i in 0..steps {
        let t = i as f64 * dt;
        let (mut w, mut a) = (0.0, 0.0);
        for (n, s) in q.iter_mut().enumerate() {
            let (om, z) = (omega[n], zeta[n]);
            let rhs = |t: f64, y: [f64; 2]| [y[1], force(n + 1, t) - 2.0 * z * om * y[1] - om * om * y[0]];
            let k1 = rhs(t, *s);
            let k2 = rhs(t + dt / 2.0, [s[0] + dt / 2.0 * k1[0], s[1] + dt / 2.0 * k1[1]]);
            let k3 = rhs(t + dt / 2.0, [s[0] + dt / 2.0 * k2[0], s[1] + dt / 2.0 * k2[1]]);
            let k4 = rhs(t + dt, [s[0] + dt * k3[0], s[1] + dt * k3[1]]);
            for j in 0..2 {
                s[j] += dt / 6.0 * (k1[j] + 2.0 * k2[j] + 2.0 * k3[j] + k4[j]);
            }
            let mode = ((n + 1) as f64 * PI / 2.0).sin();
            w += s[0] * mode;
            a += rhs(t + dt, *s)[1] * mode;
        }
        w_max = w_max.max(w);
        a_max = a_max.max(a.abs());
    }
    (w_max, a_max)
}

/// Each mode's damping ratio under vtb's Rayleigh fit of a bridge beam, by hand: ζ at
/// `ω₁` and at the EN cut-off `ω_c = 2π max(30 Hz, 1.5 n0, n3)`, so
/// `ζ_n = ζ (ω₁ ω_c + ω_n²) / (ω_n (ω₁ + ω_c))` (Chopra 2012, eq. 11.4.9), for the
/// modes of a simply supported span up to the cut-off.
fn rayleigh_ratios_up_to_the_cut_off(span: &Span) -> Vec<f64> {
    let c = (span.section.flexural_rigidity_nm2() / span.section.mass_per_length_kg_per_m).sqrt();
    let w = |n: usize| (n as f64 * PI / span.length_m).powi(2) * c;
    let w_c = (2.0 * PI * 30.0).max(1.5 * w(1)).max(w(3));
    let z = span.damping();
    (1..)
        .map(w)
        .take_while(|&wn| wn <= w_c * (1.0 + 1e-9))
        .map(|wn| z * (w(1) * w_c + wn * wn) / (wn * (w(1) + w_c)))
        .collect()
}

/// TEST GOAL: HSLM-A1 (50 axles of 170 kN, D = 18 m) on the bare 25 m span of the
/// shipped EN study, at the first resonance v = n0 D = 64.6 m/s and off it at 50 m/s:
/// at dt = 0.5 ms (62 steps per period of n3), the midspan deflection within 1 % and the
/// EN-band deck acceleration (the bridge's modes up to the cut-off,
/// `observation.en_band = "modal"`) within 1 % of a modal
/// moving-load series with the three modes up to the EN cut-off (n3 = 9 n0 = 32.3 Hz >
/// 30 Hz) and each mode's damping ratio from the span's Rayleigh damping; and never more
/// than 3 % below the same series with the stated ratio on every mode (issue 33: the fit
/// on modes 1 and 2 gave mode 3 1.89 ζ and lowered the acceleration by up to 17.5 %).
#[test]
fn hslm_a1_on_a_bare_span_matches_the_modal_series_at_and_off_resonance() {
    let span = shipped_span();
    let c = (span.section.flexural_rigidity_nm2() / span.section.mass_per_length_kg_per_m).sqrt();
    let n0 = PI / (2.0 * span.length_m.powi(2)) * c;
    assert!((n0 - 3.59).abs() < 0.01, "n0 by hand {n0}");
    let zeta = rayleigh_ratios_up_to_the_cut_off(&span);
    // n3 = 32.3 Hz is the cut-off: ζ on modes 1 and 3, (9 + 16)/(4 · 10) ζ = 0.625 ζ on mode 2.
    assert_eq!(zeta.len(), 3);
    common::assert_close("ζ₂", zeta[1], 0.625 * span.damping(), 1e-12);
    common::assert_close("ζ₃", zeta[2], span.damping(), 1e-12);
    let axles = Hslm::A1.axle_positions_m();
    for v in [n0 * 18.0, 50.0] {
        let mut case = bare_deck(span, 400.0);
        case.train.hslm = Some(Hslm::A1);
        case.run.speed_m_per_s = v;
        case.run.time_step_s = 0.0005;
        case.run.element_length_m = 0.25;
        case.run.max_advance_per_step = None;
        let peaks = run(&case, false);
        let (w_ref, a_ref) = modal_series(&span, &zeta, &axles, 170e3, v);
        common::assert_close(&format!("deflection at {v:.1} m/s"), peaks.bridge_disp_mm(), w_ref * 1e3, 0.01);
        common::assert_close(&format!("EN acceleration at {v:.1} m/s"), peaks.bridge_acc_en_ms2(), a_ref, 0.01);
        let (_, a_stated) = modal_series(&span, &[span.damping(); 3], &axles, 170e3, v);
        assert!(
            peaks.bridge_acc_en_ms2() >= 0.97 * a_stated,
            "{} vs {a_stated} at {v:.1} m/s",
            peaks.bridge_acc_en_ms2()
        );
    }
}

/// A prestressed-concrete span of length `length_m` and 1st bending frequency `n0_hz`
/// (E = 36 GPa, `mass` kg/m, I from `n0 = π/(2L²) √(EI/m)`), damped by `zeta`.
fn span_of_frequency(length_m: f64, n0_hz: f64, mass: f64, zeta: f64) -> Span {
    let mut span = preset::paper_span();
    span.length_m = length_m;
    span.section.youngs_modulus_pa = 3.6e10;
    span.section.mass_per_length_kg_per_m = mass;
    let c = n0_hz * 2.0 * length_m.powi(2) / PI;
    span.section.second_moment_m4 = c * c * mass / 3.6e10;
    span.damping_ratio = zeta.into();
    span
}

/// TEST GOAL: issue 33's bar for HSLM at single speeds: the EN-band deck acceleration is
/// never more than 3 % below a modal series with the stated damping ratio on every mode
/// up to the cut-off, on a stiff span (10 m, n0 = 12 Hz, ζ = 1.7 % by EN 1991-2
/// Table 6.6 for L < 20 m: three modes up to n3 = 108 Hz) and a long one (30 m,
/// n0 = 3.5 Hz, ζ = 1 %: cut-off n3 = 31.5 Hz), with HSLM-A1 at its resonance or a
/// sub-resonance (v = n0 D / k, D = 18 m) and at 340 km/h, where the old fit on modes 1
/// and 2 was 17.5 % low on the long span. Steps: 93 and 63 per period of the cut-off mode.
#[test]
fn hslm_en_acceleration_is_never_far_below_the_stated_damping_on_every_mode() {
    let stiff = span_of_frequency(10.0, 12.0, 10_000.0, 0.017);
    let long = span_of_frequency(30.0, 3.5, 15_000.0, 0.01);
    let axles = Hslm::A1.axle_positions_m();
    for (span, dt, speeds) in
        [(stiff, 0.0001, [12.0 * 18.0 / 3.0, 94.4, 12.0 * 18.0 / 2.0]), (long, 0.0005, [50.0, 3.5 * 18.0, 94.4])]
    {
        let n_modes = rayleigh_ratios_up_to_the_cut_off(&span).len();
        assert_eq!(n_modes, 3, "{} m: three modes up to the cut-off", span.length_m);
        for v in speeds {
            let mut case = bare_deck(span, 400.0);
            case.train.hslm = Some(Hslm::A1);
            case.run.speed_m_per_s = v;
            case.run.time_step_s = dt;
            case.run.element_length_m = 0.25;
            case.run.max_advance_per_step = None;
            let got = run(&case, false).bridge_acc_en_ms2();
            let (_, a_stated) = modal_series(&span, &vec![span.damping(); n_modes], &axles, 170e3, v);
            assert!(
                got >= 0.97 * a_stated,
                "{} m at {v:.1} m/s: {got} vs {a_stated} with the stated ratio",
                span.length_m
            );
        }
    }
}

/// TEST GOAL: the modal EN band is the modal series: on bare simply supported spans under
/// a row of moving forces, `bridge_acc_en_ms2` equals an independent modal moving-load
/// series of the modes up to the EN cut-off, with the damping vtb applies to each mode,
/// within 1 % at every speed, at dt = 0.5 ms (62 steps per period of the 32-42 Hz cut-off
/// modes). Two spans: the paper's 30 m (n0 = 4.64 Hz, cut-off n3 = 41.8 Hz, three modes)
/// and a long 40 m one (n0 = 2.0 Hz: cut-off 30 Hz, modes 1-3 below it); speeds off and
/// near their resonances.
#[test]
fn the_modal_en_band_is_the_modal_series_of_the_modes_up_to_the_cut_off() {
    let mut long = preset::paper_span();
    long.length_m = 40.0;
    long.section.second_moment_m4 = 1.6;
    for span in [preset::paper_span(), long] {
        let zeta = rayleigh_ratios_up_to_the_cut_off(&span);
        assert_eq!(zeta.len(), 3, "three modes up to the cut-off");
        let axles = [0.0, 2.5, 17.5, 20.0, 25.0, 27.5, 42.5, 45.0];
        for v in [30.0, 55.0, 83.3] {
            let mut case = bare_deck(span, 60.0);
            case.train.axles = axles.iter().map(|&d| Axle { position_m: d, load_kn: 140.0 }).collect::<Vec<_>>();
            case.run.speed_m_per_s = v;
            case.run.time_step_s = 0.0005;
            case.run.element_length_m = 0.25;
            case.run.max_advance_per_step = None;
            let peaks = run(&case, false);
            let (_, a_ref) = modal_series(&span, &zeta, &axles, 140e3, v);
            common::assert_close(&format!("{} m span, {v} m/s", span.length_m), peaks.bridge_acc_en_ms2(), a_ref, 0.01);
        }
    }
}

/// TEST GOAL: a moving force's contact force is its axle load by definition, not a
/// result: the contact, unloading, contact-loss, landing and wheel-load columns of a
/// moving-force row are empty (NaN in the peaks, null in the table), on the load path and
/// through the coupled step alike; the car's own rows keep them.
#[test]
fn moving_forces_leave_the_contact_columns_empty() {
    use vtb::response::columns::{Needs, PEAK_COLUMNS};
    let mut forces = paper_case(IrregularityKind::DIP);
    forces.run.vehicle_model = VehicleModel::MovingForces;
    let contact_columns: Vec<_> = PEAK_COLUMNS.iter().filter(|c| c.needs == Needs::Vehicle).collect();
    assert_eq!(contact_columns.len(), 8, "{:?}", contact_columns.iter().map(|c| c.name).collect::<Vec<_>>());
    for through_coupled_step in [false, true] {
        let p = run(&forces, through_coupled_step);
        for c in &contact_columns {
            assert!((c.value)(&p).is_nan(), "{} = {} for moving forces", c.name, (c.value)(&p));
        }
        assert!(p.bridge_disp_mm() > 0.0);
    }
    let vehicle = run(&paper_case(IrregularityKind::DIP), false);
    // (No landing under rigid contact: that column is empty for the car as well.)
    for c in contact_columns.iter().filter(|c| c.name != "contact_impact_max_kn") {
        assert!(!(c.value)(&vehicle).is_nan(), "{} empty for the paper car", c.name);
    }
}
