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
//! Generalized-α (Chung and Hulbert 1993), parameters
//! [`GeneralizedAlphaParameters`]: the equation of motion holds with the inertia at
//! `t + (1 - α_m)Δt` and the rest at `t + (1 - α_f)Δt`, so the solved unknown is
//! `u_s = (1 - α_f) u₁ + α_f u` (τ = (1 - α_f)Δt) and, from Newmark's update,
//! ```text
//! a0 = (1 - α_m)/((1 - α_f) β Δt²)      a1 = γ/(β Δt)
//! h_a = a0 u + (1 - α_m)/(β Δt) u̇ + ((1 - α_m)(1/(2β) - 1) - α_m) ü
//! h_v = a1 u + ((1 - α_f) γ/β - 1) u̇ + (1 - α_f) Δt (γ/(2β) - 1) ü
//! u₁ = (u_s - α_f u)/(1 - α_f)   ü₁ = (u₁ - u - Δt u̇)/(β Δt²) - (1/(2β) - 1) ü
//! u̇₁ = u̇ + Δt ((1 - γ) ü + γ ü₁)
//! ```
//! where `a0 u_s - h_a = (1 - α_m) ü₁ + α_m ü` and `a1 u_s - h_v = (1 - α_f) u̇₁ + α_f u̇`.
//! The moving contact is imposed at `t + (1 - α_f)Δt`, the profile's acceleration under
//! a wheel taken at the inertia's time `t + (1 - α_m)Δt`, and forces at `t + Δt` are
//! extrapolated linearly from `t` through the solve time, as for Wilson-θ.
//!
//! # References
//! K.-J. Bathe, *Finite Element Procedures*, 2nd ed. (2014), table 9.2 (Wilson θ) and
//! table 9.3 (Newmark). E. L. Wilson, I. Farhoomand, K.-J. Bathe, "Nonlinear dynamic
//! analysis of complex structures", Earthq. Eng. Struct. Dyn. 1 (1973) 241-252.
//! J. Chung, G. M. Hulbert, "A time integration algorithm for structural dynamics with
//! improved numerical dissipation: the generalized-α method", J. Appl. Mech. 60 (1993)
//! 371-375.

use super::newmark::NewmarkCoefficients;
use crate::model::settings::{GeneralizedAlphaParameters, Integrator};

#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Scheme {
    Newmark(NewmarkCoefficients),
    WilsonTheta { theta: f64, dt: f64 },
    GeneralizedAlpha { p: GeneralizedAlphaParameters, dt: f64 },
}

impl Scheme {
    pub fn new(integrator: &Integrator, dt_s: f64) -> Self {
        match *integrator {
            Integrator::WilsonTheta { theta } => Scheme::WilsonTheta { theta, dt: dt_s },
            Integrator::GeneralizedAlpha { rho_inf } => {
                Scheme::GeneralizedAlpha { p: GeneralizedAlphaParameters::new(rho_inf), dt: dt_s }
            }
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
            Scheme::GeneralizedAlpha { p, dt } => {
                ((1.0 - p.alpha_m) / ((1.0 - p.alpha_f) * p.beta * dt * dt), p.gamma / (p.beta * dt))
            }
        }
    }

    /// Solve time after the start of a step of `dt_s` (s): `Δt`, `θΔt`, or `(1 - α_f)Δt`.
    pub fn solve_offset_s(&self, dt_s: f64) -> f64 {
        match *self {
            Scheme::Newmark(_) => dt_s,
            Scheme::WilsonTheta { theta, .. } => theta * dt_s,
            Scheme::GeneralizedAlpha { p, .. } => (1.0 - p.alpha_f) * dt_s,
        }
    }

    /// When, after the start of a step, the inertia forces hold (s): the solve time, but
    /// `(1 - α_m)Δt` for generalized-α.
    pub fn inertia_offset_s(&self, dt_s: f64) -> f64 {
        match *self {
            Scheme::GeneralizedAlpha { p, .. } => (1.0 - p.alpha_m) * dt_s,
            _ => self.solve_offset_s(dt_s),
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
            Scheme::GeneralizedAlpha { p, dt } => {
                let (a0, a1) = self.matrix_coefficients();
                let (am, af, g, b) = (p.alpha_m, p.alpha_f, p.gamma, p.beta);
                let (cv_a, ca_a) = ((1.0 - am) / (b * dt), (1.0 - am) * (0.5 / b - 1.0) - am);
                let (cv_v, ca_v) = ((1.0 - af) * g / b - 1.0, (1.0 - af) * dt * (0.5 * g / b - 1.0));
                let n = u.len();
                let (v, a, ha, hv) = (&v[..n], &a[..n], &mut ha[..n], &mut hv[..n]);
                for i in 0..n {
                    ha[i] = a0 * u[i] + cv_a * v[i] + ca_a * a[i];
                    hv[i] = a1 * u[i] + cv_v * v[i] + ca_v * a[i];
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
            Scheme::GeneralizedAlpha { p, dt } => {
                let (af, g, b) = (p.alpha_f, p.gamma, p.beta);
                let n = u.len();
                let (u_s, v, a) = (&u_s[..n], &mut v[..n], &mut a[..n]);
                for i in 0..n {
                    let u_new = (u_s[i] - af * u[i]) / (1.0 - af);
                    let a_new = (u_new - u[i] - dt * v[i]) / (b * dt * dt) - (0.5 / b - 1.0) * a[i];
                    v[i] += dt * ((1.0 - g) * a[i] + g * a_new);
                    a[i] = a_new;
                    u[i] = u_new;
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
            Scheme::WilsonTheta { .. } | Scheme::GeneralizedAlpha { .. } => self.advance(u_s, ha, hv, u, v, a),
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
            Scheme::GeneralizedAlpha { p, .. } => at_start + (at_solve - at_start) / (1.0 - p.alpha_f),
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

    /// The amplification matrix of generalized-α on an undamped unit oscillator, from the
    /// method's own three equations in `(u, Δt u̇, Δt² ü)` (Chung and Hulbert 1993, eqs.
    /// 2-4 with c = 0, f = 0), not from the effective form the code uses:
    /// ```text
    /// (1 - α_m) a₁ + α_m a₀ + Ω² ((1 - α_f) u₁ + α_f u₀) = 0
    /// u₁ = u₀ + v₀ + (½ - β) a₀ + β a₁        v₁ = v₀ + (1 - γ) a₀ + γ a₁
    /// ```
    fn generalized_alpha_closed_form(rho_inf: f64, omega_dt: f64) -> nalgebra::Matrix3<f64> {
        let p = GeneralizedAlphaParameters::new(rho_inf);
        let (am, af, g, b, w2) = (p.alpha_m, p.alpha_f, p.gamma, p.beta, omega_dt * omega_dt);
        let d = (1.0 - am) + w2 * (1.0 - af) * b;
        // a₁ = -(Ω² u₀ + Ω² (1 - α_f) v₀ + (α_m + Ω² (1 - α_f)(½ - β)) a₀) / d
        let a_row = [-w2 / d, -w2 * (1.0 - af) / d, -(am + w2 * (1.0 - af) * (0.5 - b)) / d];
        let [a_u, a_v, a_a] = a_row;
        nalgebra::Matrix3::new(
            1.0 + b * a_u,
            1.0 + b * a_v,
            0.5 - b + b * a_a,
            g * a_u,
            1.0 + g * a_v,
            1.0 - g + g * a_a,
            a_u,
            a_v,
            a_a,
        )
    }

    /// The code's one-step operator on `(u, Δt u̇, Δt² ü)`, Δt = 1, k = Ω², m = 1.
    fn scheme_operator(scheme: Scheme, omega_dt: f64) -> nalgebra::Matrix3<f64> {
        let (a0, _) = scheme.matrix_coefficients();
        let k = omega_dt * omega_dt;
        let mut m = nalgebra::Matrix3::zeros();
        for c in 0..3 {
            let mut s = [0.0; 3];
            s[c] = 1.0;
            let (mut u, mut v, mut a) = ([s[0]], [s[1]], [s[2]]);
            let (mut ha, mut hv) = ([0.0], [0.0]);
            scheme.history(&u, &v, &a, &mut ha, &mut hv);
            scheme.advance(&[ha[0] / (k + a0)], &ha, &hv, &mut u, &mut v, &mut a);
            m.set_column(c, &nalgebra::Vector3::new(u[0], v[0], a[0]));
        }
        m
    }

    fn spectral_radius(m: &nalgebra::Matrix3<f64>) -> f64 {
        m.complex_eigenvalues().iter().map(|z| z.norm()).fold(0.0, f64::max)
    }

    /// Period ratio T̄/T = Ω / arg λ of the principal (complex) roots; the spurious root
    /// is real (negative for ρ∞ = 1, where it is -1 and its argument π).
    fn period_ratio(m: &nalgebra::Matrix3<f64>, omega_dt: f64) -> f64 {
        let arg = m
            .complex_eigenvalues()
            .iter()
            .filter(|z| z.im.abs() > 1e-12)
            .map(|z| z.im.atan2(z.re).abs())
            .fold(0.0, f64::max);
        omega_dt / arg
    }

    /// The code's generalized-α step is the method: its one-step operator equals the
    /// closed-form amplification matrix to rounding at every Ω and ρ∞; its spectral
    /// radius tends to ρ∞ at high frequency (Chung and Hulbert's design condition) and
    /// stays 1 to within O(Ω³) in the low modes; ρ∞ = 1 is average acceleration
    /// (period ratio 1 + Ω²/12 to leading order, radius 1); the period error is second
    /// order.
    #[test]
    fn generalized_alpha_matches_its_closed_form_amplification() {
        for rho in [0.0, 0.5, 0.8, 0.9, 1.0] {
            let scheme = Scheme::new(&Integrator::GeneralizedAlpha { rho_inf: rho }, 1.0);
            for omega_dt in [0.01, 0.1, 0.5, 1.0, 3.0, 10.0, 100.0] {
                let code = scheme_operator(scheme, omega_dt);
                let closed = generalized_alpha_closed_form(rho, omega_dt);
                let diff = (code - closed).abs().max();
                assert!(diff < 1e-12 * closed.abs().max().max(1.0), "ρ∞ {rho}, Ω {omega_dt}: {code} vs {closed}");
            }
            let at_infinity = spectral_radius(&scheme_operator(scheme, 1e5));
            assert!((at_infinity - rho).abs() < 1e-3, "ρ∞ {rho}: radius {at_infinity} at Ω = 1e5");
            let low = spectral_radius(&scheme_operator(scheme, 0.05));
            assert!(low <= 1.0 + 1e-12 && 1.0 - low < 1e-4, "ρ∞ {rho}: radius {low} at Ω = 0.05");
            // Unconditionally stable: never above 1 over the whole range (to the rounding
            // of a 3 x 3 eigen-solve with entries up to Ω²).
            for e in -3..=5 {
                let omega = 10f64.powi(e);
                let r = spectral_radius(&scheme_operator(scheme, omega));
                assert!(r <= 1.0 + 1e-15 * omega.powi(2).max(1e3), "ρ∞ {rho}, Ω 1e{e}: radius {r}");
            }
        }
        let avg = Scheme::new(&Integrator::GeneralizedAlpha { rho_inf: 1.0 }, 1.0);
        for omega_dt in [0.01, 0.05, 0.1] {
            let ratio = period_ratio(&scheme_operator(avg, omega_dt), omega_dt);
            assert!((ratio - (1.0 + omega_dt * omega_dt / 12.0)).abs() < 1e-5, "{ratio}");
        }
        let g = Scheme::new(&Integrator::GeneralizedAlpha { rho_inf: 0.8 }, 1.0);
        let error = |w: f64| period_ratio(&scheme_operator(g, w), w) - 1.0;
        let order = error(0.1) / error(0.05);
        assert!((order - 4.0).abs() < 0.1, "period error ratio on halving Ω: {order}");
    }

    /// Generalized-α's numerical damping is far below damped Newmark's in the low modes
    /// at equal high-frequency damping: at 5 Hz and dt = 1 ms (Ω = 0.0314) ρ∞ = 0.8
    /// adds a damping ratio below 1e-5, γ = 0.55 Newmark 7.85e-4.
    #[test]
    fn generalized_alpha_spares_the_low_modes() {
        let omega = 2.0 * std::f64::consts::PI * 5.0;
        let ga = Scheme::new(&Integrator::GeneralizedAlpha { rho_inf: 0.8 }, 0.001).numerical_damping_ratio(omega);
        assert!(ga > 0.0 && ga < 1e-5, "{ga}");
    }
}
