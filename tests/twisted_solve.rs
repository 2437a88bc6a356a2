//! The twisted solve on the paper's own matrix is as sound as the top-down solve.
//!
//! Reference: a manufactured solution. `x` is chosen, `b = A x` formed with the
//! assembled matrix, and both solves are compared with `x` itself. The effective matrix
//! `K + a0 M + a1 C` of the paper case is ill-conditioned (stiff girder and rail beside
//! soft pads), so neither solve returns `x` to 1e-15. What this test asks is that the
//! twisted one, at every place its window can take, is backward stable as the top-down
//! one is (the same residual `A x̂ - b`), and that its error in `x` stays of the same
//! order (docs/benchmarks.md gives the numbers).

use vtb::linalg::{SkylineLdlt, TwistWindow};
use vtb::model::preset::{IrregularityKind, paper_case};
use vtb::solve::PreparedCase;
use vtb::solve::integrator::Scheme;

#[test]
fn the_twisted_solve_of_the_paper_matrix_is_backward_stable_as_the_top_down_one() {
    let case = paper_case(IrregularityKind::SMOOTH);
    let prepared = PreparedCase::new(&case).unwrap();
    let track = &prepared.track;
    let (a0, a1) = Scheme::new(&case.run.integrator, case.time_step_s(0.0)).matrix_coefficients();
    let a = track.stiffness.combine(1.0, &track.mass, a0).combine(1.0, &track.damping, a1);
    let factor = SkylineLdlt::factor(&a).unwrap();
    let n = a.order();
    // x in [-0.5, 0.5), a 64-bit LCG (Knuth's MMIX constants).
    let mut state = 12345u64;
    let x: Vec<f64> = (0..n)
        .map(|_| {
            state = state.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
            (state >> 11) as f64 / (1u64 << 53) as f64 - 0.5
        })
        .collect();
    let mut b = vec![0.0; n];
    a.mul_vec(&x, &mut b);
    let error = |y: &[f64]| y.iter().zip(&x).fold(0.0f64, |e, (u, v)| e.max((u - v).abs()));
    let residual = |y: &[f64]| {
        let mut ay = vec![0.0; n];
        a.mul_vec(y, &mut ay);
        ay.iter().zip(&b).fold(0.0f64, |e, (u, v)| e.max((u - v).abs()))
    };

    let mut top_down = b.clone();
    factor.solve_in_place(&mut top_down);
    let (top_down_error, top_down_residual) = (error(&top_down), residual(&top_down));

    let mut window = TwistWindow::default();
    let (mut worst, mut worst_residual) = (0.0f64, 0.0f64);
    let mut windows = 0;
    for p in (1..n).step_by(7) {
        assert!(factor.prepare_twist(p, &mut window), "a window at row {p}");
        windows += 1;
        let mut z = b.clone();
        factor.solve_many_twisted(&mut z, 1, 1, p, &window);
        let mut q = z.clone();
        factor.backward_both_ends(&z, 1, 0, &mut q, p, &window);
        worst = worst.max(error(&q));
        worst_residual = worst_residual.max(residual(&q));
    }
    assert!(windows > 300);
    // Backward stable as the top-down solve is: residuals of a few units in the last
    // place of `b` (1.2e14 here, an ulp 0.016): 0.031 top-down, at most 0.055 twisted.
    let b_max = b.iter().fold(0.0f64, |e, v| e.max(v.abs()));
    assert!(top_down_residual <= 1e-15 * b_max, "top-down residual {top_down_residual:e} of {b_max:e}");
    assert!(worst_residual <= 1e-15 * b_max, "twisted residual {worst_residual:e} of {b_max:e}");
    // The error in `x` is the conditioning's: 3.6e-10 top-down (worst at DOF 950),
    // 1.35e-9 twisted (worst at the last DOF, the first the bottom-up factor takes),
    // against values up to 0.5.
    assert!(top_down_error < 1e-9, "top-down error {top_down_error:e}");
    assert!(worst < 5e-9, "twisted error {worst:e} against top-down {top_down_error:e}");
}
