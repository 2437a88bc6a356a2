//! Continuous beams over two and three equal spans: natural frequencies of the assembled
//! bridge (shared rotation at the interior supports, deflection fixed at every support).
//!
//! TEST GOAL: ω_n = (λ_n / L)² √(EI/m) with the published frequency parameters λ_n,
//! within 0.5 %, for the paper's span section and L = 30 m per span.
//!
//! ```text
//!   Δ===========Δ===========Δ                  two spans:   λ = π, 3.9266, 2π, 7.0686
//!   Δ===========Δ===========Δ===========Δ      three spans: λ = π, 3.5564, 4.2975, 2π
//! ```
//! Reference: R. D. Blevins, *Formulas for Natural Frequency and Mode Shape* (1979),
//! table 8-6, "continuous beams on equally spaced pinned supports". The two-span values
//! also follow by hand: antisymmetric modes are those of one simply supported span (nπ),
//! symmetric ones those of a pinned-clamped span (tan λ = tanh λ: 3.9266, 7.0686).
//!
//! The Rayleigh damping of a continuous beam is matched at its first mode and at the
//! EN 1990 A2 cut-off max(30 Hz, 1.5 n0, n3), n0 and n3 from the same values: checked
//! against them.

mod common;

use nalgebra::DMatrix;
use std::f64::consts::PI;
use vtb::fe::{Layer, TrackBridge};
use vtb::model::layout::Layout;
use vtb::model::preset;

fn frequencies(n_spans: usize) -> (Vec<f64>, TrackBridge) {
    let mut case = common::bare_bridge_case(common::moving_force(1.0), 0.02);
    case.track.support.stiffness_n_per_m2 = 1e-3;
    let mut span = preset::paper_span();
    span.continuous_with_next = true;
    let mut spans = vec![span; n_spans];
    spans[n_spans - 1].continuous_with_next = false;
    case.layout = Layout { left_embankment_m: 10.0, spans, right_embankment_m: 10.0 };
    let tb = TrackBridge::assemble(&case);
    let mut eqs: Vec<usize> = (0..n_spans)
        .flat_map(|k| {
            let (first, last) = tb.mesh.span_nodes(k);
            let tb = &tb;
            (first..=last).flat_map(move |i| tb.dofs.node(Layer::Bridge(k), i).unwrap()).flatten()
        })
        .collect();
    eqs.sort();
    eqs.dedup();
    let n = eqs.len();
    let k = DMatrix::from_fn(n, n, |a, b| tb.stiffness.get(eqs[a], eqs[b]));
    let m = DMatrix::from_fn(n, n, |a, b| tb.mass.get(eqs[a], eqs[b]));
    let l_inv = m.cholesky().unwrap().l().try_inverse().unwrap();
    let a = &l_inv * k * l_inv.transpose();
    let mut w: Vec<f64> = ((&a + a.transpose()) * 0.5).symmetric_eigenvalues().iter().map(|v| v.sqrt()).collect();
    w.sort_by(f64::total_cmp);
    (w, tb)
}

fn check(n_spans: usize, lambdas: &[f64]) {
    let (w, tb) = frequencies(n_spans);
    let s = preset::paper_span();
    let c = (s.section.flexural_rigidity_nm2() / s.section.mass_per_length_kg_per_m).sqrt();
    for (i, lam) in lambdas.iter().enumerate() {
        let exact = (lam / s.length_m).powi(2) * c;
        common::assert_close(&format!("{n_spans} spans, ω_{}", i + 1), w[i], exact, 0.005);
    }
    let (w1, w2) = tb.span_damping[0].matched_rad_per_s;
    common::assert_close("Rayleigh ω₁", w1, (lambdas[0] / s.length_m).powi(2) * c, 0.005);
    let n = |i: usize| (lambdas[i] / s.length_m).powi(2) * c / (2.0 * PI);
    let cut_off_hz = 30f64.max(1.5 * n(0)).max(n(2));
    common::assert_close("Rayleigh at the EN cut-off", w2, 2.0 * PI * cut_off_hz, 0.005);
    assert!(tb.span_damping.iter().all(|r| *r == tb.span_damping[0]), "one beam, one damping");
}

#[test]
fn two_equal_spans() {
    check(2, &[PI, 3.9266, 2.0 * PI, 7.0686]);
}

#[test]
fn three_equal_spans() {
    check(3, &[PI, 3.5564, 4.2975, 2.0 * PI]);
}
