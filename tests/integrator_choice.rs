//! Converged peaks do not depend on the integrator, and the coarse-step guard warns.
//!
//! TEST GOAL: at dt = 0.5 ms (v dt / h = 0.056) plain average acceleration and Newmark
//! γ = 0.55 give the same car-body and bridge displacement (0.1 %) and front contact
//! force (0.5 %); at the paper's dt = 5 ms only the undamped scheme is warned about.
//! Reference: each scheme against the other at a step where both are converged
//! (docs/convergence.md, table rows h = 0.25 m).

mod common;

use vtb::model::preset::{IrregularityKind, paper_case};
use vtb::model::settings::Integrator;
use vtb::solve::Warning;
use vtb::{SimulationOptions, simulate};

#[test]
fn converged_peaks_are_the_same_for_both_schemes() {
    let run = |integrator| {
        let mut case = paper_case(IrregularityKind::SMOOTH);
        case.run.time_step_s = 0.0005;
        case.run.integrator = integrator;
        simulate(&case, &SimulationOptions::default()).unwrap().peaks
    };
    let plain = run(Integrator::AverageAcceleration);
    let damped = run(Integrator::DampedNewmark { gamma: 0.55 });
    common::assert_close("car body", damped.car_body_disp_mm(), plain.car_body_disp_mm(), 1e-3);
    common::assert_close("bridge", damped.bridge_disp_mm(), plain.bridge_disp_mm(), 1e-3);
    common::assert_close("contact front", damped.contact_front().max, plain.contact_front().max, 5e-3);
}

#[test]
fn coarse_step_without_damping_is_warned_about() {
    let mut case = paper_case(IrregularityKind::SMOOTH);
    case.run.time_step_s = 0.002; // 12 steps per period of the bridge's 41.7 Hz (below)
    assert!(vtb::solve::check(&case).unwrap().is_empty(), "the preset (damped) is not warned about");
    case.run.integrator = Integrator::AverageAcceleration;
    let w = vtb::solve::check(&case).unwrap();
    assert!(
        matches!(w[..], [Warning::CoarseStepUndamped { advance_per_element }] if (advance_per_element - 0.2222).abs() < 1e-3),
        "{w:?}"
    );
    // More than an element per step: the contact would skip elements, refused.
    case.run.time_step_s = 0.01;
    case.run.element_length_m = 0.2;
    let e = vtb::solve::check(&case).unwrap_err().to_string();
    assert!(e.contains("run.time_step_s") && e.contains("skip elements"), "{e}");
}

#[test]
fn time_step_too_coarse_for_the_acceleration_check_is_warned_about() {
    // The paper's 30 m span: f1 = (π / 2L²) √(EI/m) = 4.634 Hz, f3 = 9 f1 = 41.71 Hz, so
    // EN 1990 A2 asks for frequencies up to max(30, 1.5 f1, f3) = 41.71 Hz; the paper's
    // 5 ms step gives 4.8 steps per period there (fewer than 10: warned), and average
    // acceleration's period error there is (ω dt/2)/atan(ω dt/2) - 1 = 12.9 %.
    let case = paper_case(IrregularityKind::SMOOTH);
    let span = &case.layout.spans[0];
    let f = vtb::solve::deck_band::acceleration_check_frequency_hz(std::slice::from_ref(span));
    common::assert_close("frequency of interest", f, 41.71, 1e-3);
    let w = vtb::solve::check(&case).unwrap();
    assert!(
        matches!(w[..], [Warning::CoarseForFrequency { frequency_hz, period_error, .. }]
            if (frequency_hz - 41.71).abs() < 0.05 && (period_error - 0.129).abs() < 0.001),
        "{w:?}"
    );
    // A short stiff span is governed by the 30 Hz floor.
    let mut stiff = *span;
    stiff.length_m = 5.0;
    stiff.section.second_moment_m4 = 1e-3;
    let f1 = std::f64::consts::PI / (2.0 * 25.0) * (stiff.section.flexural_rigidity_nm2() / 1.2e4).sqrt();
    assert!(9.0 * f1 < 30.0);
    common::assert_close("30 Hz floor", vtb::solve::deck_band::acceleration_check_frequency_hz(&[stiff]), 30.0, 1e-12);
}
