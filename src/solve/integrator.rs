//! The time-stepping schemes, in one effective-stiffness form.
//!
//! Each step solves `(K + a0 M + a1 C) u_s = f_s + M h_a + C h_v` for the displacement
//! `u_s` at the solve time `t + τ`, then advances the state to `t + Δt`.
//!
//! Newmark (τ = Δt): see [`super::newmark`].
//!
//! Wilson-θ (τ = θΔt), linear acceleration over the extended step:
//! ```text
//! a0 = 6/τ²   a1 = 3/τ   h_a = a0 u + (6/τ) u̇ + 2 ü   h_v = a1 u + 2 u̇ + (τ/2) ü
//! ü₁ = (6/(θτ²)) (u_τ - u) - (6/(θτ)) u̇ + (1 - 3/θ) ü
//! u̇₁ = u̇ + (Δt/2)(ü₁ + ü)          u₁ = u + Δt u̇ + (Δt²/6)(ü₁ + 2ü)
//! ```
//! The moving contact is imposed at `t + τ`, and forces at `t + Δt` are interpolated
//! linearly, as the scheme's linear acceleration implies. Unconditionally stable for
//! θ >= 1.37.
//!
//! # References
//! K.-J. Bathe, *Finite Element Procedures*, 2nd ed. (2014), table 9.2 (Wilson θ) and
//! table 9.3 (Newmark). E. L. Wilson, I. Farhoomand, K.-J. Bathe, "Nonlinear dynamic
//! analysis of complex structures", Earthq. Eng. Struct. Dyn. 1 (1973) 241-252.

use super::newmark::NewmarkCoefficients;
use crate::model::settings::Integrator;

#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Scheme {
    Newmark(NewmarkCoefficients),
    WilsonTheta { theta: f64, dt: f64 },
}

impl Scheme {
    pub fn new(integrator: &Integrator, dt_s: f64) -> Self {
        match *integrator {
            Integrator::WilsonTheta { theta } => Scheme::WilsonTheta { theta, dt: dt_s },
            other => {
                let (gamma, beta) = other.gamma_beta();
                Scheme::Newmark(NewmarkCoefficients::new(gamma, beta, dt_s))
            }
        }
    }

    /// `(a0, a1)` of the effective matrix `K + a0 M + a1 C`.
    pub fn matrix_coefficients(&self) -> (f64, f64) {
        match *self {
            Scheme::Newmark(c) => (c.a0, c.a1),
            Scheme::WilsonTheta { theta, dt } => {
                let tau = theta * dt;
                (6.0 / (tau * tau), 3.0 / tau)
            }
        }
    }

    /// Solve time after the start of a step of `dt_s` (s): `Δt`, or `θΔt`.
    pub fn solve_offset_s(&self, dt_s: f64) -> f64 {
        match *self {
            Scheme::Newmark(_) => dt_s,
            Scheme::WilsonTheta { theta, .. } => theta * dt_s,
        }
    }

    /// `h_a`, `h_v` from the state at the start of the step.
    pub fn history(&self, u: &[f64], v: &[f64], a: &[f64], ha: &mut [f64], hv: &mut [f64]) {
        match *self {
            Scheme::Newmark(c) => c.history(u, v, a, ha, hv),
            Scheme::WilsonTheta { theta, dt } => {
                let tau = theta * dt;
                let (a0, a1) = (6.0 / (tau * tau), 3.0 / tau);
                for i in 0..u.len() {
                    ha[i] = a0 * u[i] + 2.0 * a1 * v[i] + 2.0 * a[i];
                    hv[i] = a1 * u[i] + 2.0 * v[i] + 0.5 * tau * a[i];
                }
            }
        }
    }

    /// The state at `t + Δt` from the solved displacement `u_s`; `u`, `v`, `a` hold the
    /// state at `t` on entry.
    pub fn advance(&self, u_s: &[f64], ha: &[f64], hv: &[f64], u: &mut [f64], v: &mut [f64], a: &mut [f64]) {
        match *self {
            Scheme::Newmark(c) => {
                c.update(u_s, ha, hv, v, a);
                u.copy_from_slice(u_s);
            }
            Scheme::WilsonTheta { theta, dt } => {
                let tau = theta * dt;
                for i in 0..u.len() {
                    let a_new = 6.0 / (theta * tau * tau) * (u_s[i] - u[i]) - 6.0 / (theta * tau) * v[i]
                        + (1.0 - 3.0 / theta) * a[i];
                    u[i] += dt * v[i] + dt * dt / 6.0 * (a_new + 2.0 * a[i]);
                    v[i] += 0.5 * dt * (a_new + a[i]);
                    a[i] = a_new;
                }
            }
        }
    }

    /// [`Scheme::advance`], `u_s` given up: Newmark takes it as the new `u` by swapping
    /// the two vectors (no copy), and leaves the old `u` in `u_s`.
    pub fn advance_taking(
        &self,
        u_s: &mut Vec<f64>,
        ha: &[f64],
        hv: &[f64],
        u: &mut Vec<f64>,
        v: &mut [f64],
        a: &mut [f64],
    ) {
        match *self {
            Scheme::Newmark(c) => {
                c.update(u_s, ha, hv, v, a);
                std::mem::swap(u, u_s);
            }
            Scheme::WilsonTheta { .. } => self.advance(u_s, ha, hv, u, v, a),
        }
    }

    /// The damping ratio the scheme itself adds to an undamped oscillator of circular
    /// frequency `omega_rad_s`: from the eigenvalues `λ = ρ e^{±iφ}` of one step's
    /// amplification of the state `(u, u̇, ü)`, `ξ̄ = -ln ρ / √(ln² ρ + φ²)` (Hughes, *The
    /// Finite Element Method* (1987), 9.3; for Newmark with β = (γ + ½)²/4 it is about
    /// (γ - ½) ω Δt / 2 at small ω Δt). Zero for average acceleration.
    pub fn numerical_damping_ratio(&self, omega_rad_s: f64) -> f64 {
        let (a0, _) = self.matrix_coefficients();
        let k = omega_rad_s * omega_rad_s;
        let mut amplification = nalgebra::Matrix3::<f64>::zeros();
        for j in 0..3 {
            let mut state = [[0.0], [0.0], [0.0]];
            state[j][0] = 1.0;
            let [mut u, mut v, mut a] = state;
            let (mut ha, mut hv) = ([0.0], [0.0]);
            self.history(&u, &v, &a, &mut ha, &mut hv);
            let u_s = [ha[0] / (k + a0)];
            self.advance(&u_s, &ha, &hv, &mut u, &mut v, &mut a);
            amplification.set_column(j, &nalgebra::Vector3::new(u[0], v[0], a[0]));
        }
        let physical = amplification
            .complex_eigenvalues()
            .iter()
            .copied()
            .filter(|l| l.im.abs() > 1e-12)
            .max_by(|x, y| x.norm().total_cmp(&y.norm()));
        physical.map_or(f64::NAN, |l| {
            let (ln_rho, phi) = (l.norm().ln(), l.im.atan2(l.re).abs());
            -ln_rho / (ln_rho * ln_rho + phi * phi).sqrt()
        })
    }

    /// A force at `t + Δt` from its value at `t` and at the solve time.
    pub fn force_at_step_end(&self, at_start: f64, at_solve: f64) -> f64 {
        match *self {
            Scheme::Newmark(_) => at_solve,
            Scheme::WilsonTheta { theta, .. } => at_start + (at_solve - at_start) / theta,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Average acceleration adds no damping; the preset's Newmark γ = 0.55 at 5 Hz and
    /// dt = 1 ms adds (γ - ½) ω Δt / 2 = 0.05 x 0.0314 / 2 = 7.85e-4 (0.0785 percentage
    /// points), within 1 % of that first-order value.
    #[test]
    fn numerical_damping_by_hand() {
        let omega = 2.0 * std::f64::consts::PI * 5.0;
        let none = Scheme::new(&Integrator::AverageAcceleration, 0.001).numerical_damping_ratio(omega);
        assert!(none.abs() < 1e-12, "{none}");
        let damped = Scheme::new(&Integrator::DampedNewmark { gamma: 0.55 }, 0.001).numerical_damping_ratio(omega);
        let hand = 0.05 * omega * 0.001 / 2.0;
        assert!((damped - hand).abs() < 0.01 * hand, "{damped} vs {hand}");
        let wilson = Scheme::new(&Integrator::WilsonTheta { theta: 1.4 }, 0.001).numerical_damping_ratio(omega);
        assert!(wilson > 0.0 && wilson < 0.01, "{wilson}");
    }

    /// Runs an undamped SDOF (ω = 2π, T = 1 s) from u = 1 and returns the period from
    /// the zero up-crossings.
    fn sdof_period(scheme: Scheme, dt: f64, steps: usize) -> f64 {
        let (k, m) = (4.0 * std::f64::consts::PI.powi(2), 1.0);
        let (a0, _) = scheme.matrix_coefficients();
        let (mut u, mut v, mut a) = ([1.0], [0.0], [-k]);
        let (mut ha, mut hv) = ([0.0], [0.0]);
        let mut crossings = vec![];
        for i in 0..steps {
            scheme.history(&u, &v, &a, &mut ha, &mut hv);
            // For Wilson the load is zero at both ends, so no load interpolation.
            let us = [m * ha[0] / (k + a0 * m)];
            let before = u[0];
            scheme.advance(&us, &ha, &hv, &mut u, &mut v, &mut a);
            if before < 0.0 && u[0] >= 0.0 {
                crossings.push((i as f64 + before / (before - u[0])) * dt);
            }
        }
        (crossings[crossings.len() - 1] - crossings[0]) / (crossings.len() - 1) as f64
    }

    /// Period of the Wilson-θ operator from its amplification matrix (Bathe and Wilson,
    /// "Stability and accuracy analysis of direct integration methods", Earthq. Eng.
    /// Struct. Dyn. 1 (1973) 283-291, eq. 31): `T̄/T = Ω / arg(λ)`, with λ the complex
    /// eigenvalue of A, Ω = ωΔt.
    fn wilson_period_ratio(theta: f64, omega_dt: f64) -> f64 {
        // Build A column by column from the scheme on unit states (u, Δt v, Δt² a).
        let scheme = Scheme::WilsonTheta { theta, dt: 1.0 };
        let k = omega_dt * omega_dt; // m = 1, Δt = 1
        let mut a_mat = [[0.0; 3]; 3];
        for col in 0..3 {
            let mut s = [0.0; 3];
            s[col] = 1.0;
            let (mut u, mut v, mut a) = ([s[0]], [s[1]], [s[2]]);
            let (mut ha, mut hv) = ([0.0], [0.0]);
            scheme.history(&u, &v, &a, &mut ha, &mut hv);
            let (a0, _) = scheme.matrix_coefficients();
            let us = [ha[0] / (k + a0)];
            scheme.advance(&us, &ha, &hv, &mut u, &mut v, &mut a);
            for (row, x) in [u[0], v[0], a[0]].into_iter().enumerate() {
                a_mat[row][col] = x;
            }
        }
        // Characteristic polynomial λ³ - A1 λ² + A2 λ - A3 and its complex root.
        let tr = a_mat[0][0] + a_mat[1][1] + a_mat[2][2];
        let minors = a_mat[0][0] * a_mat[1][1] - a_mat[0][1] * a_mat[1][0] + a_mat[0][0] * a_mat[2][2]
            - a_mat[0][2] * a_mat[2][0]
            + a_mat[1][1] * a_mat[2][2]
            - a_mat[1][2] * a_mat[2][1];
        let det = a_mat[0][0] * (a_mat[1][1] * a_mat[2][2] - a_mat[1][2] * a_mat[2][1])
            - a_mat[0][1] * (a_mat[1][0] * a_mat[2][2] - a_mat[1][2] * a_mat[2][0])
            + a_mat[0][2] * (a_mat[1][0] * a_mat[2][1] - a_mat[1][1] * a_mat[2][0]);
        let m = nalgebra::Matrix3::new(tr, -minors, det, 1.0, 0.0, 0.0, 0.0, 1.0, 0.0);
        let arg = m.complex_eigenvalues().iter().map(|z| z.im.atan2(z.re).abs()).fold(0.0, f64::max);
        omega_dt / arg
    }

    #[test]
    fn wilson_period_matches_its_amplification_matrix() {
        for dt in [0.02, 0.05, 0.1] {
            let measured = sdof_period(Scheme::WilsonTheta { theta: 1.4, dt }, dt, (40.0 / dt) as usize);
            let published = wilson_period_ratio(1.4, 2.0 * std::f64::consts::PI * dt);
            assert!((measured - published).abs() < 2e-3 * published, "dt {dt}: {measured} vs {published}");
        }
        // Published curve (Bathe and Wilson 1973, fig. 6), read off: between 4 and 7 % at
        // Δt/T = 0.1, about twice average acceleration's 3.3 %. The operator gives 6.15 %;
        // at the paper's step for the paper span (Δt/T = 0.0232) it gives 0.38 %.
        let pe = wilson_period_ratio(1.4, 2.0 * std::f64::consts::PI * 0.1) - 1.0;
        let pe_paper = wilson_period_ratio(1.4, 2.0 * std::f64::consts::PI * 0.0232) - 1.0;
        assert!((pe_paper - 0.0038).abs() < 2e-4, "{pe_paper}");
        assert!(pe > 0.04 && pe < 0.07, "period elongation at Δt/T = 0.1: {pe}");
    }

    #[test]
    fn wilson_is_second_order_and_newmark_unchanged() {
        let pe = |dt: f64| sdof_period(Scheme::WilsonTheta { theta: 1.4, dt }, dt, (20.0 / dt) as usize) - 1.0;
        let ratio = pe(0.02) / pe(0.01);
        assert!((ratio - 4.0).abs() < 0.2, "period error ratio {ratio}");
        let newmark = sdof_period(Scheme::new(&Integrator::AverageAcceleration, 0.01), 0.01, 2000);
        let w = 2.0 * std::f64::consts::PI * 0.01;
        assert!((newmark - (1.0 + w * w / 12.0)).abs() < 1e-5);
    }
}
