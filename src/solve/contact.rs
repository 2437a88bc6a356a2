//! Wheel-rail contact laws that let go, and the per-step solve of the contact forces.
//!
//! Hertz's law for the compression δ of a wheel on the rail (wheel displacement minus
//! the rail's under it minus the irregularity, down positive):
//! ```text
//! P = (δ / G)^{3/2}   for δ > 0,      P = 0 off the rail (δ <= 0)
//! G = 4.57 R^{-0.149} x 10⁻⁸ m/N^{2/3}                       (conical tread, radius R in m)
//! ```
//! The linearised law is its tangent at the static wheel load P₀,
//! `P = k_H δ` (δ > 0) with `k_H = dP/dδ (P₀) = 3 P₀^{1/3} / (2 G)`; it carries P₀ at
//! `δ₀ = P₀ / k_H = ⅔ G P₀^{2/3}`.
//!
//! The wheel displacements are measured from the static equilibrium on a rigid rail under
//! the same law, so the law is applied to `δ₀ + δ'` with `δ'` the compression change.
//!
//! Per step the track responds linearly to the contact forces, `q = y + Σ Z_k P_k`, and
//! so do the wheels and bodies: the compressions are `δ' = d - B P` with `d` and `B`
//! known. The only nonlinear equations are the n_wheels contact laws
//! `F(P) = P - H(δ₀ + d - B P) = 0`, solved by a semismooth Newton method (the
//! derivative of `H` is 0 off the rail) with backtracking on `max |F|`.
//!
//! # References
//! The constant G of a conical-tread wheel: W. Zhai, *Vehicle-Track Coupled Dynamics*
//! (Springer, 2020), chapter 2 (wheel-rail normal contact), after Jenkins et al.,
//! Railway Engineering Journal 3 (1974) 2-16. The 3/2 power law and the impact of
//! elastic bodies: K. L. Johnson, *Contact Mechanics* (1985), chapters 4 and 11.

use crate::model::settings::ContactModel;

/// Hertz's G (m/N^{2/3}) of a conical-tread wheel of radius `radius_m` on a rail:
/// `4.57 R^-0.149 x 10⁻⁸` (Zhai 2020, chapter 2).
pub fn hertz_constant_from_radius(radius_m: f64) -> f64 {
    4.57e-8 * radius_m.powf(-0.149)
}

/// One wheel's contact law.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum ContactLaw {
    /// `P = (δ / G)^{3/2}`, δ > 0.
    Hertz { g: f64 },
    /// `P = k δ`, δ > 0.
    Linear { stiffness_n_per_m: f64 },
}

impl ContactLaw {
    /// The law of `model` with Hertz constant `g` for a wheel of static load `p0_n`;
    /// `None` for rigid contact.
    pub fn new(model: ContactModel, g: f64, p0_n: f64) -> Option<Self> {
        match model {
            ContactModel::Rigid => None,
            ContactModel::Hertz => Some(ContactLaw::Hertz { g }),
            ContactModel::LinearHertz => Some(ContactLaw::Linear { stiffness_n_per_m: 1.5 * p0_n.max(0.0).cbrt() / g }),
        }
    }

    /// The contact force (N) at the compression `delta_m`.
    pub fn force(&self, delta_m: f64) -> f64 {
        if delta_m <= 0.0 {
            return 0.0;
        }
        match *self {
            ContactLaw::Hertz { g } => (delta_m / g).powf(1.5),
            ContactLaw::Linear { stiffness_n_per_m } => stiffness_n_per_m * delta_m,
        }
    }

    /// `dP/dδ` at `delta_m` (N/m), 0 off the rail.
    pub fn stiffness(&self, delta_m: f64) -> f64 {
        if delta_m <= 0.0 {
            return 0.0;
        }
        match *self {
            ContactLaw::Hertz { g } => 1.5 * (delta_m / g).sqrt() / g,
            ContactLaw::Linear { stiffness_n_per_m } => stiffness_n_per_m,
        }
    }

    /// The energy stored at the compression `delta_m` (J), `∫₀^δ P dδ`: `⅖ δ P(δ)` for
    /// Hertz, `½ k δ²` for the linear law, 0 off the rail.
    pub fn potential_j(&self, delta_m: f64) -> f64 {
        if delta_m <= 0.0 {
            return 0.0;
        }
        match *self {
            ContactLaw::Hertz { .. } => 0.4 * delta_m * self.force(delta_m),
            ContactLaw::Linear { stiffness_n_per_m } => 0.5 * stiffness_n_per_m * delta_m * delta_m,
        }
    }

    /// The compression (m) that carries `p_n` >= 0.
    pub fn compression(&self, p_n: f64) -> f64 {
        match *self {
            ContactLaw::Hertz { g } => g * p_n.max(0.0).powf(2.0 / 3.0),
            ContactLaw::Linear { stiffness_n_per_m } => p_n.max(0.0) / stiffness_n_per_m,
        }
    }
}

/// Newton iterations allowed per step.
pub const MAX_ITERATIONS: usize = 60;

/// The contact forces did not converge: the wheel with the largest residual, and it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ContactNotConverged {
    pub wheel: usize,
    pub residual_n: f64,
    pub iterations: usize,
}

/// Scratch of [`ContactSolver::solve`], sized once.
pub struct ContactSolver {
    n: usize,
    delta: Vec<f64>,
    residual: Vec<f64>,
    jacobian: Vec<f64>,
    step: Vec<f64>,
    trial: Vec<f64>,
    lu: super::dense_lu::DenseLu,
}

impl ContactSolver {
    pub fn new(n: usize) -> Self {
        Self {
            n,
            delta: vec![0.0; n],
            residual: vec![0.0; n],
            jacobian: vec![0.0; n * n],
            step: vec![0.0; n],
            trial: vec![0.0; n],
            lu: super::dense_lu::DenseLu::new(n, 1),
        }
    }

    /// Solves `P_j = H_j(δ₀_j + d_j - Σ_k B_jk P_k)` for every wheel, starting from `p`
    /// (the previous step's forces); `b` is column-major `n x n`. Converged when every
    /// residual is below `tol_n`. Returns the number of iterations.
    pub fn solve(
        &mut self,
        laws: &[ContactLaw],
        delta0: &[f64],
        d: &[f64],
        b: &[f64],
        tol_n: f64,
        p: &mut [f64],
    ) -> Result<usize, ContactNotConverged> {
        let n = self.n;
        let mut norm = self.residual_of(laws, delta0, d, b, p);
        for it in 0..MAX_ITERATIONS {
            if norm <= tol_n {
                return Ok(it);
            }
            // J = I + diag(H'(δ)) B; J Δ = -F.
            for r in 0..n {
                let k = laws[r].stiffness(self.delta[r]);
                for c in 0..n {
                    self.jacobian[r + c * n] = k * b[r + c * n] + if r == c { 1.0 } else { 0.0 };
                }
            }
            for r in 0..n {
                self.step[r] = -self.residual[r];
            }
            // J = I + diag(k) B with B a small positive compliance: singular only on
            // non-finite input, which the residual then reports.
            if self.lu.solve(&mut self.jacobian, &mut self.step).is_err() {
                break;
            }
            // Backtracking: halve the step until the largest residual falls.
            let mut alpha = 1.0;
            let mut accepted = false;
            for _ in 0..30 {
                for ((t, &pr), &sr) in self.trial.iter_mut().zip(p.iter()).zip(&self.step) {
                    *t = pr + alpha * sr;
                }
                let trial = std::mem::take(&mut self.trial);
                let trial_norm = self.residual_of(laws, delta0, d, b, &trial);
                self.trial = trial;
                if trial_norm < norm || trial_norm <= tol_n {
                    p.copy_from_slice(&self.trial);
                    norm = trial_norm;
                    accepted = true;
                    break;
                }
                alpha *= 0.5;
            }
            if !accepted {
                break;
            }
        }
        if norm <= tol_n {
            return Ok(MAX_ITERATIONS);
        }
        let (wheel, residual_n) = self
            .residual
            .iter()
            .enumerate()
            .map(|(j, r)| (j, r.abs()))
            .max_by(|a, b| a.1.total_cmp(&b.1))
            .unwrap_or((0, f64::NAN));
        Err(ContactNotConverged { wheel, residual_n, iterations: MAX_ITERATIONS })
    }

    /// `F(P)` into `self.residual` (and δ into `self.delta`); its largest magnitude.
    fn residual_of(&mut self, laws: &[ContactLaw], delta0: &[f64], d: &[f64], b: &[f64], p: &[f64]) -> f64 {
        let n = self.n;
        let mut norm: f64 = 0.0;
        for r in 0..n {
            let bp: f64 = (0..n).map(|c| b[r + c * n] * p[c]).sum();
            self.delta[r] = delta0[r] + d[r] - bp;
            self.residual[r] = p[r] - laws[r].force(self.delta[r]);
            norm = norm.max(if self.residual[r].is_finite() { self.residual[r].abs() } else { f64::INFINITY });
        }
        norm
    }

    /// The compressions at the last residual evaluation (m).
    pub fn compressions(&self) -> &[f64] {
        &self.delta
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// G for R = 0.43 m by hand: 0.43^-0.149 = exp(0.149 x 0.84397) = 1.13405, so
    /// G = 5.1826e-8 m/N^{2/3}; the paper's static wheel load P₀ = 134,764.875 N gives
    /// δ₀ = G P₀^{2/3} = 0.1363 mm and k_H = 1.5 P₀ / δ₀ = 1.483e9 N/m.
    #[test]
    fn static_compression_of_the_paper_wheel() {
        let g = hertz_constant_from_radius(0.43);
        assert!((g - 5.1826e-8).abs() < 1e-11, "{g}");
        let p0 = 134_764.875;
        let law = ContactLaw::Hertz { g };
        let delta0 = law.compression(p0);
        assert!(((delta0 / (g * p0.powf(2.0 / 3.0))) - 1.0).abs() < 1e-12);
        assert!((law.force(delta0) - p0).abs() < 1e-9 * p0);
        assert!((delta0 - 0.1363e-3).abs() < 0.0005e-3, "{delta0}");
        let k = law.stiffness(delta0);
        assert!((k - 1.5 * p0 / delta0).abs() < 1e-6 * k && (k - 1.483e9).abs() < 0.005e9, "{k}");
        let linear = ContactLaw::new(ContactModel::LinearHertz, g, p0).unwrap();
        assert!((linear.stiffness(1e-4) - k).abs() < 1e-6 * k);
        assert!((linear.force(linear.compression(p0)) - p0).abs() < 1e-9 * p0);
        assert_eq!(law.force(-1e-6), 0.0);
    }

    /// A wheel of mass m dropped at v onto a rigid rail through a Hertz spring, no gravity,
    /// integrated by average acceleration with the contact force from `ContactSolver` at
    /// every step: the peak compression from ½ m v² = (2/5) δ^{5/2} / G^{3/2}, its force
    /// (δ/G)^{3/2}, and the contact time 2.9432 δ_max / v (Johnson 1985, chapter 11;
    /// the integral ∫₀¹ dx/√(1 - x^{5/2}) = 1.4716) within 0.5 %.
    #[test]
    fn drop_test_against_the_closed_form_impact() {
        let (m, v, g) = (1780.0, 0.5, hertz_constant_from_radius(0.43));
        let law = [ContactLaw::Hertz { g }];
        let delta_max = (1.25 * m * v * v * g.powf(1.5)).powf(0.4);
        let p_max_ref = (delta_max / g).powf(1.5);
        let t_contact_ref = 2.9432 * delta_max / v;
        let dt = t_contact_ref / 2000.0;
        let (a0, a1) = (4.0 / (dt * dt), 2.0 / dt);
        // State: w (m, into the rail), velocity, acceleration; starts touching at v.
        let (mut w, mut wd, mut wdd) = (0.0f64, v, 0.0f64);
        let mut solver = ContactSolver::new(1);
        let (mut p, mut p_max, mut t_on, mut t) = ([0.0f64], 0.0f64, 0.0f64, 0.0f64);
        loop {
            // m (a0 w1 - h) = -P with h = a0 w + (4/dt) ẇ + ẅ  =>  w1 = h/a0 - P/(m a0).
            let h = a0 * w + 2.0 * a1 * wd + wdd;
            let (d, b) = ([h / a0], [1.0 / (m * a0)]);
            solver.solve(&law, &[0.0], &d, &b, 1e-6, &mut p).unwrap();
            let w1 = h / a0 - p[0] / (m * a0);
            let wdd1 = a0 * w1 - h;
            wd += 0.5 * dt * (wdd + wdd1);
            w = w1;
            wdd = wdd1;
            t += dt;
            p_max = p_max.max(p[0]);
            if p[0] > 0.0 {
                t_on = t;
            }
            if w < -1e-6 || t > 3.0 * t_contact_ref {
                break;
            }
        }
        let rel = |a: f64, b: f64| (a - b).abs() / b;
        assert!(rel(p_max, p_max_ref) < 0.005, "peak force {p_max} vs {p_max_ref}");
        assert!(rel(t_on, t_contact_ref) < 0.005, "contact time {t_on} vs {t_contact_ref}");
    }

    /// A system Newton cannot solve (a non-finite compression for wheel 1) is reported
    /// with that wheel, never returned as forces.
    #[test]
    fn non_convergence_names_the_wheel() {
        let laws = [ContactLaw::Hertz { g: 5e-8 }; 2];
        let mut p = [1e5, 1e5];
        let e = ContactSolver::new(2)
            .solve(&laws, &[0.0, 0.0], &[1e-4, f64::NAN], &[1e-10, 0.0, 0.0, 1e-10], 1e-6, &mut p)
            .unwrap_err();
        assert_eq!(e.wheel, 1);
        let text = crate::solve::error::SolveError::ContactNotConverged {
            time_s: 0.5,
            step: 2500,
            wheel: e.wheel,
            residual_n: e.residual_n,
            iterations: e.iterations,
        }
        .to_string();
        assert!(text.contains("step 2500") && text.contains("wheel 1"), "{text}");
    }

    /// Two coupled wheels, one pressed and one lifted: the semismooth Newton finds the
    /// lifted wheel's zero force and the other's Hertz force, residual below 1e-6 N.
    #[test]
    fn one_wheel_on_one_off() {
        let g = 5e-8;
        let laws = [ContactLaw::Hertz { g }, ContactLaw::Hertz { g }];
        let (d, b) = ([2e-4, -3e-4], [1e-10, 2e-11, 2e-11, 1e-10]);
        let mut p = [1e5, 1e5];
        let mut solver = ContactSolver::new(2);
        solver.solve(&laws, &[0.0, 0.0], &d, &b, 1e-6, &mut p).unwrap();
        assert_eq!(p[1], 0.0);
        let delta = 2e-4 - 1e-10 * p[0];
        assert!((p[0] - (delta / g).powf(1.5)).abs() < 1e-6, "{p:?}");
    }
}
