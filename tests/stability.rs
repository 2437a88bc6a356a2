//! Numerical stability: a diverging solution is a failed case, never an `ok` row, and
//! the energy balance closes on sound ones (docs/stability.md).

mod common;

use std::path::Path;
use vtb::model::preset::{IrregularityKind, paper_case};
use vtb::model::settings::Integrator;
use vtb::solve::{CaseError, DIVERGENCE_RATIO, ENERGY_WARNING_RATIO, SolveError};
use vtb::study::Study;
use vtb::{SimulationOptions, simulate};

/// The study of issue 33's divergent case: the paper car over a 25 m prestressed span
/// on 250 m embankments, dt 1.5 ms, three integrators x four speeds.
fn divergent_study() -> Study {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("docs/studies/diverging-average-acceleration.toml");
    Study::from_text(&path, &std::fs::read_to_string(&path).unwrap()).unwrap()
}

fn run_named(study: &Study, name: &str) -> Result<vtb::SimulationOutput, CaseError> {
    let case = study.cases.iter().find(|c| c.name() == name).unwrap_or_else(|| panic!("no case {name}"));
    vtb::solve::simulate_valid(&case.model().unwrap(), &SimulationOptions::default())
}

/// TEST GOAL: under average acceleration at 280 km/h the solution of the divergent case
/// grows without bound (an independent implementation of the same discretisation grows
/// the same way: issue 33); vtb stops it as diverged, early, and the message names the
/// time, the first wheel's position, the integrator and step, and what to change.
#[test]
fn average_acceleration_diverges_and_the_case_fails() {
    let study = divergent_study();
    let error = run_named(&study, "smooth average_acceleration speed_kmh=280").unwrap_err();
    let CaseError::Solve(SolveError::Diverged { time_s, energy_ratio, integrator, time_step_s, .. }) = &error else {
        panic!("expected a divergence, got {error}");
    };
    assert!(*energy_ratio > DIVERGENCE_RATIO, "{energy_ratio}");
    assert_eq!(*integrator, "average_acceleration");
    common::assert_close("time step", *time_step_s, 0.0015, 1e-12);
    // Long before the train reaches the bridge (250 m): the run stops as soon as it grows.
    assert!(*time_s < 1.0, "stopped only at {time_s} s");
    let text = error.to_string();
    for words in ["diverged at t =", "front wheel at", "average_acceleration", "dt = 0.0015 s", "generalized_alpha"] {
        assert!(text.contains(words), "message lacks {words:?}: {text}");
    }
}

/// TEST GOAL: the same case under generalized-α (ρ∞ = 0.8) is sound at every speed of
/// the study: car body below 1 m/s², deck below 10 m/s² (issue 33's bar), and the energy
/// balance closes to 1 %.
#[test]
fn generalized_alpha_integrates_the_divergent_case() {
    let study = divergent_study();
    for kmh in [200, 250, 280, 300] {
        let out = run_named(&study, &format!("smooth generalized_alpha speed_kmh={kmh}")).unwrap();
        let p = &out.peaks;
        assert!(p.car_body_acc_ms2() < 1.0, "{kmh} km/h: car body {}", p.car_body_acc_ms2());
        assert!(p.bridge_acc_ms2() < 10.0, "{kmh} km/h: deck {}", p.bridge_acc_ms2());
        assert!(p.energy_balance_error < 0.01, "{kmh} km/h: energy balance {}", p.energy_balance_error);
    }
}

/// TEST GOAL: the energy balance closes on the paper's dip-and-void case at its own step
/// (the balance's terms are right: rail, vehicle, dampers, moving contact, irregularity),
/// and closes better when the step is halved (what it measures is a discretisation error).
#[test]
fn the_energy_balance_closes_on_the_paper_case() {
    let run = |dt: f64| {
        let mut case = paper_case(IrregularityKind::DIP_AND_VOID);
        case.run.time_step_s = dt;
        simulate(&case, &SimulationOptions::default()).unwrap().peaks.energy_balance_error
    };
    let (coarse, fine) = (run(0.001), run(0.0005));
    assert!(coarse.is_finite() && coarse < 0.2 * ENERGY_WARNING_RATIO, "dt 1 ms: {coarse}");
    assert!(fine <= coarse, "dt 0.5 ms: {fine} above dt 1 ms: {coarse}");
}

/// TEST GOAL: generalized-α (ρ∞ = 0.8) and Newmark γ = 0.55 agree on the paper case at
/// dt = 0.5 ms (both converged: docs/convergence.md) within 0.2 % on the displacements
/// and 0.5 % on the front contact force, as Wilson-θ does (tests/trains.rs).
#[test]
fn generalized_alpha_agrees_with_newmark_when_refined() {
    let run = |integrator| {
        let mut case = paper_case(IrregularityKind::DIP_AND_VOID);
        case.run.time_step_s = 0.0005;
        case.run.integrator = integrator;
        simulate(&case, &SimulationOptions::default()).unwrap().peaks
    };
    let (g, n) = (run(Integrator::GeneralizedAlpha { rho_inf: 0.8 }), run(Integrator::DampedNewmark { gamma: 0.55 }));
    common::assert_close("car body", g.car_body_disp_mm(), n.car_body_disp_mm(), 2e-3);
    common::assert_close("rail", g.rail_disp_mm(), n.rail_disp_mm(), 2e-3);
    common::assert_close("bridge", g.bridge_disp_mm(), n.bridge_disp_mm(), 2e-3);
    common::assert_close("front contact", g.contact_front().max, n.contact_front().max, 5e-3);
}
