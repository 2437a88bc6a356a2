//! One implicit step of the coupled vehicle-track-bridge system, at the cost of one
//! multi-column solve with the constant track-bridge factor.
//!
//! With Newmark, every wheel term is linear in the unknowns at the end of the step, so
//! the contact force of wheel `j` is
//! ```text
//! P_j = c_j - g_jᵀ q + τ_jᵀ u
//! g_j = (k + c a1 + m a0) N + (c v + m (2 v a1 + a)) N' + m v² N''
//! τ_j = (k + c a1) T_j
//! ```
//! (`T_j` = the suspension point's row over the vehicle DOFs `u`). The track equations
//! `A q = f + Σ N_jᵀ P_j`, `A = K + a0 M + a1 C`, are solved through the constant
//! factor of `A` (the moving, unsymmetric wheel terms never enter it):
//! ```text
//! q = y + Σ_k Z_k P_k,    A y = f,    A Z_k = N_kᵀ        (one sweep, 1 + n_wheels columns)
//! ```
//! leaving a dense system of `n_wheels + n_vehicle_dofs` unknowns in `(P, u)`:
//! ```text
//! P_j + Σ_k (g_j · Z_k) P_k - τ_j · u              = c_j - g_j · y
//! A_v u - Σ_j T_jᵀ Σ_k (σ_j · Z_k) P_k              = f_u + Σ_j T_jᵀ (σ_j · y + s0_j)
//! σ_j = (k + c a1) N + c v N'     (the wheel side of the suspension force, k w + c ẇ)
//! ```
//! This is the Sherman-Morrison-Woodbury identity, one rank-1 term per wheel.

use super::wheel::{WheelAtStep, WheelConstants, dot4};
use crate::linalg::SkylineLdlt;
use faer::dyn_stack::{MemBuffer, MemStack};
use faer::linalg::lu::partial_pivoting::{factor as lu_factor, solve as lu_solve};
use faer::{Conj, MatMut, Par};

/// The known parts of one step.
pub struct StepInputs<'a> {
    /// The effective matrix is `K + a0 M + a1 C`; zero for a static solve.
    pub a0: f64,
    pub a1: f64,
    /// Speed and acceleration of the contact points (m/s, m/s²); zero for a static solve.
    pub speed_m_per_s: f64,
    pub accel_m_per_s2: f64,
    /// Track right-hand side `f = M h_a + C h_v` (length n).
    pub track_rhs: &'a [f64],
    pub track_ha: &'a [f64],
    pub track_hv: &'a [f64],
    /// Vehicle right-hand side `M_v h_a + C_v h_v` (length n_u).
    pub vehicle_rhs: &'a [f64],
    pub vehicle_hv: &'a [f64],
    /// `A_v = K_v + a0 M_v + a1 C_v`, column-major n_u x n_u.
    pub vehicle_matrix: &'a [f64],
    pub wheels: &'a [WheelAtStep],
    pub constants: &'a [WheelConstants],
}

/// The solution of one step.
pub struct StepOutputs<'a> {
    pub track: &'a mut [f64],
    pub vehicle: &'a mut [f64],
    /// Contact force of each wheel on the rail (N, down).
    pub contact_n: &'a mut [f64],
    /// `m ẅ` of each wheel (N).
    pub wheel_inertia_n: &'a mut [f64],
}

/// Scratch memory for [`CoupledStep::solve`], sized once per case.
pub struct CoupledStep {
    n_w: usize,
    n_u: usize,
    block: Vec<f64>,
    small: Vec<f64>,
    small_rhs: Vec<f64>,
    perm: Vec<usize>,
    perm_inv: Vec<usize>,
    stack: MemBuffer,
    g: Vec<[f64; 4]>,
    sigma: Vec<[f64; 4]>,
    mu: Vec<[f64; 4]>,
    c: Vec<f64>,
    s0: Vec<f64>,
    m0: Vec<f64>,
}

/// The coupled system is singular (a wheel with no support at all).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct SingularCoupling;

impl CoupledStep {
    pub fn new(n_track: usize, n_wheels: usize, n_vehicle: usize) -> Self {
        let s = n_wheels + n_vehicle;
        let m = 1 + n_wheels;
        let req = lu_factor::lu_in_place_scratch::<usize, f64>(s, s, Par::Seq, Default::default())
            .or(lu_solve::solve_in_place_scratch::<usize, f64>(s, 1, Par::Seq));
        Self {
            n_w: n_wheels,
            n_u: n_vehicle,
            block: vec![0.0; n_track * m],
            small: vec![0.0; s * s],
            small_rhs: vec![0.0; s],
            perm: vec![0; s],
            perm_inv: vec![0; s],
            stack: MemBuffer::new(req),
            g: vec![[0.0; 4]; n_wheels],
            sigma: vec![[0.0; 4]; n_wheels],
            mu: vec![[0.0; 4]; n_wheels],
            c: vec![0.0; n_wheels],
            s0: vec![0.0; n_wheels],
            m0: vec![0.0; n_wheels],
        }
    }

    pub fn solve(&mut self, factor: &SkylineLdlt, inp: &StepInputs, out: StepOutputs) -> Result<(), SingularCoupling> {
        let (n_w, n_u) = (self.n_w, self.n_u);
        let m = 1 + n_w;
        let s = n_w + n_u;
        let (a0, a1) = (inp.a0, inp.a1);
        let (v, acc) = (inp.speed_m_per_s, inp.accel_m_per_s2);

        // Wheel coefficients.
        for (j, (w, wc)) in inp.wheels.iter().zip(inp.constants).enumerate() {
            let (kp, cp, mw) = (wc.stiffness_n_per_m, wc.damping_ns_per_m, wc.mass_kg);
            let sh = &w.shape;
            for i in 0..4 {
                self.sigma[j][i] = (kp + cp * a1) * sh.n[i] + cp * v * sh.dn_dx[i];
                self.mu[j][i] = mw * (a0 * sh.n[i] + (2.0 * v * a1 + acc) * sh.dn_dx[i] + v * v * sh.d2n_dx2[i]);
                self.g[j][i] = self.sigma[j][i] + self.mu[j][i];
            }
            let r = &w.profile;
            self.s0[j] = kp * r.value - cp * w.n_dot(inp.track_hv) + cp * v * r.slope;
            self.m0[j] = mw * (-w.n_dot(inp.track_ha) - 2.0 * v * w.dn_dot(inp.track_hv) + w.imposed_acc_ms2);
            let upper_hist = wc.upper.map_or(0.0, |t| cp * t.dot_slice(inp.vehicle_hv));
            self.c[j] = wc.static_load_n - self.s0[j] - self.m0[j] - upper_hist;
        }

        // One sweep: y and every Z_k.
        for (row, &f) in self.block.chunks_exact_mut(m).zip(inp.track_rhs) {
            row[0] = f;
            row[1..].fill(0.0);
        }
        for (j, w) in inp.wheels.iter().enumerate() {
            for (&d, &nv) in w.dofs.iter().zip(&w.shape.n) {
                self.block[d * m + 1 + j] += nv;
            }
        }
        let first_wheel_row = inp.wheels.iter().flat_map(|w| w.dofs).min().unwrap_or(0);
        factor.solve_many_in_place_from(&mut self.block, m, first_wheel_row);
        let block = &self.block;
        let at = |d: usize, col: usize| block[d * m + col];
        let gather = |coef: &[f64; 4], w: &WheelAtStep, col: usize| -> f64 {
            (0..4).map(|i| coef[i] * at(w.dofs[i], col)).sum()
        };

        // Dense system in (P, u), column-major s x s.
        let a = &mut self.small;
        a.fill(0.0);
        let rhs = &mut self.small_rhs;
        for (j, w) in inp.wheels.iter().enumerate() {
            a[j + j * s] += 1.0;
            for kk in 0..n_w {
                a[j + kk * s] += gather(&self.g[j], w, 1 + kk);
            }
            if let Some(t) = inp.constants[j].upper {
                let wc = &inp.constants[j];
                let tau = wc.stiffness_n_per_m + wc.damping_ns_per_m * a1;
                t.for_each(|d, coef| a[j + (n_w + d) * s] -= tau * coef);
            }
            rhs[j] = self.c[j] - gather(&self.g[j], w, 0);
        }
        for r in 0..n_u {
            for c in 0..n_u {
                a[(n_w + r) + (n_w + c) * s] = inp.vehicle_matrix[r + c * n_u];
            }
            rhs[n_w + r] = inp.vehicle_rhs[r];
        }
        for (j, w) in inp.wheels.iter().enumerate() {
            if let Some(t) = inp.constants[j].upper {
                let side = gather(&self.sigma[j], w, 0) + self.s0[j];
                t.for_each(|d, coef| rhs[n_w + d] += coef * side);
                for kk in 0..n_w {
                    let sz = gather(&self.sigma[j], w, 1 + kk);
                    t.for_each(|d, coef| a[(n_w + d) + kk * s] -= coef * sz);
                }
            }
        }

        // LU with partial pivoting, in place, no allocation.
        let stack = MemStack::new(&mut self.stack);
        let mut mat = MatMut::from_column_major_slice_mut(&mut a[..], s, s);
        let (_, perm) = lu_factor::lu_in_place(
            mat.as_mut(),
            &mut self.perm,
            &mut self.perm_inv,
            Par::Seq,
            stack,
            Default::default(),
        );
        let lu = mat.as_ref();
        let pivot_ok = (0..s).all(|i| lu[(i, i)].is_finite() && lu[(i, i)] != 0.0);
        if !pivot_ok {
            return Err(SingularCoupling);
        }
        let x = MatMut::from_column_major_slice_mut(&mut rhs[..], s, 1);
        lu_solve::solve_in_place_with_conj(lu, lu, perm, Conj::No, x, Par::Seq, stack);

        // Back to the track: q = y + Σ Z_k P_k.
        let p = &rhs[..n_w];
        for (qi, row) in out.track.iter_mut().zip(block.chunks_exact(m)) {
            *qi = row[0] + row[1..].iter().zip(p).map(|(z, pk)| z * pk).sum::<f64>();
        }
        out.vehicle.copy_from_slice(&rhs[n_w..]);
        out.contact_n.copy_from_slice(p);
        for (j, w) in inp.wheels.iter().enumerate() {
            out.wheel_inertia_n[j] = dot4(&self.mu[j], &w.dofs, out.track) + self.m0[j];
        }
        Ok(())
    }
}
