//! The vehicle standing on the track: the contact forces carry exactly its weight.
//!
//! TEST GOAL: for the paper's car at its start position (embankment) and with its front
//! bogie on the span, Σ contact forces = vehicle weight to a relative 1e-9, and on the
//! uniform embankment every axle carries its static load (13 737.5 kg x 9.81 m/s²).

mod common;

use vtb::model::preset;
use vtb::multibody::RigidVehicle;
use vtb::solve::PreparedCase;

#[test]
fn contact_forces_sum_to_the_weight() {
    for kind in preset::IrregularityKind::PAPER_TYPES {
        let case = preset::paper_case(kind);
        let prepared = PreparedCase::new(&case).unwrap();
        let weight = RigidVehicle::from_vehicle(&case.vehicle).weight_n();
        common::assert_close("weight by hand", weight, (41_750.0 + 2.0 * 3040.0 + 4.0 * 1780.0) * 9.81, 1e-15);
        for front in [25.0, 50.0, 61.3, 80.0] {
            let p = prepared.static_equilibrium(front).unwrap().contact_n;
            let sum: f64 = p.iter().sum();
            assert!((sum - weight).abs() <= 1e-9 * weight, "{kind:?} at {front} m: {sum} vs {weight}");
        }
        let p = prepared.static_equilibrium(25.0).unwrap().contact_n;
        for pj in p {
            common::assert_close("axle load on the embankment", pj, 134_764.875, 1e-3);
        }
    }
}

/// TEST GOAL: starting from the static equilibrium with the deflection bowl already
/// moving (`q̇ = -v ∂q/∂x`), the car runs along a uniform embankment without a start-up
/// jolt: every contact force stays within 1 % of the static axle load (134.765 kN, by
/// hand) from the first step on. At dt = 1 ms (v dt / h = 0.11). At the paper's 5 ms the
/// trailing wheel of each bogie meets a +2 % / -4 % blip where the leading wheel stood at
/// t = 0 (docs/paper-table1.md, "Start"); it is gone at 1 ms.
#[test]
fn no_start_up_transient_on_a_uniform_track() {
    let mut case = preset::paper_case(preset::IrregularityKind::SMOOTH);
    case.layout.spans.clear();
    case.run.time_step_s = 0.001;
    let r = vtb::simulate(&case, &vtb::SimulationOptions::default()).unwrap();
    for (j, e) in r.peaks.contact.iter().enumerate() {
        for v in [e.max, e.min] {
            common::assert_close(&format!("contact force of wheel {j}"), v, 134_764.875, 0.01);
        }
    }
}
