//! Newmark coefficients in the effective-stiffness form.
//!
//! ```text
//! (K + a0 M + a1 C) u₁ = f₁ + M h_a + C h_v
//! h_a = a0 u₀ + a2 u̇₀ + a3 ü₀          ü₁ = a0 u₁ - h_a
//! h_v = a1 u₀ + a4 u̇₀ + a5 ü₀          u̇₁ = a1 u₁ - h_v
//! a0 = 1/(β Δt²)  a1 = γ/(β Δt)  a2 = 1/(β Δt)  a3 = 1/(2β) - 1
//! a4 = γ/β - 1    a5 = Δt (γ/(2β) - 1)
//! ```
//!
//! # References
//! K.-J. Bathe, *Finite Element Procedures*, 2nd ed. (2014), table 9.3.

#[derive(Debug, Clone, Copy, PartialEq)]
pub struct NewmarkCoefficients {
    pub a0: f64,
    pub a1: f64,
    pub a2: f64,
    pub a3: f64,
    pub a4: f64,
    pub a5: f64,
}

impl NewmarkCoefficients {
    pub fn new(gamma: f64, beta: f64, dt_s: f64) -> Self {
        Self {
            a0: 1.0 / (beta * dt_s * dt_s),
            a1: gamma / (beta * dt_s),
            a2: 1.0 / (beta * dt_s),
            a3: 0.5 / beta - 1.0,
            a4: gamma / beta - 1.0,
            a5: dt_s * (0.5 * gamma / beta - 1.0),
        }
    }

    /// Fills `h_a` and `h_v` from the state at the start of the step.
    pub fn history(&self, u: &[f64], v: &[f64], a: &[f64], ha: &mut [f64], hv: &mut [f64]) {
        // Slices of one length up front: the loop then runs without bounds checks, in
        // vector registers (the same operations, lane by lane).
        let n = u.len();
        let (v, a, ha, hv) = (&v[..n], &a[..n], &mut ha[..n], &mut hv[..n]);
        for i in 0..n {
            ha[i] = self.a0 * u[i] + self.a2 * v[i] + self.a3 * a[i];
            hv[i] = self.a1 * u[i] + self.a4 * v[i] + self.a5 * a[i];
        }
    }

    /// Velocity and acceleration at the end of the step from the new displacement.
    pub fn update(&self, u_new: &[f64], ha: &[f64], hv: &[f64], v: &mut [f64], a: &mut [f64]) {
        let n = u_new.len();
        let (ha, hv, v, a) = (&ha[..n], &hv[..n], &mut v[..n], &mut a[..n]);
        for i in 0..n {
            a[i] = self.a0 * u_new[i] - ha[i];
            v[i] = self.a1 * u_new[i] - hv[i];
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Undamped SDOF free vibration, u(0) = 1, T = 1 s. Average acceleration conserves
    /// the energy ½ k u² + ½ m u̇² exactly and lengthens the period by (ωΔt)²/12 to
    /// leading order (Hughes, *The Finite Element Method*, 1987, section 9.1.3).
    #[test]
    fn sdof_free_vibration_period_and_energy() {
        let (k, m) = (4.0 * std::f64::consts::PI * std::f64::consts::PI, 1.0);
        let dt = 0.01;
        let c = NewmarkCoefficients::new(0.5, 0.25, dt);
        let (mut u, mut v, mut a) = ([1.0], [0.0], [-k / m]);
        let (mut ha, mut hv) = ([0.0], [0.0]);
        let energy = |u: f64, v: f64| 0.5 * k * u * u + 0.5 * m * v * v;
        let e0 = energy(u[0], v[0]);
        let mut crossings = vec![];
        let mut t = 0.0;
        for _ in 0..1000 {
            c.history(&u, &v, &a, &mut ha, &mut hv);
            let u_new = [(m * ha[0]) / (k + c.a0 * m)];
            c.update(&u_new, &ha, &hv, &mut v, &mut a);
            if u[0] > 0.0 && u_new[0] <= 0.0 {
                crossings.push(t + dt * u[0] / (u[0] - u_new[0]));
            }
            u = u_new;
            t += dt;
            assert!((energy(u[0], v[0]) - e0).abs() < 1e-12 * e0, "energy drift at t = {t}");
        }
        let period = (crossings[crossings.len() - 1] - crossings[0]) / (crossings.len() - 1) as f64;
        let omega_dt = 2.0 * std::f64::consts::PI * dt;
        let predicted = 1.0 + omega_dt * omega_dt / 12.0;
        assert!((period - predicted).abs() < 1e-5, "period {period} vs {predicted}");
    }

    /// γ = 0.55 removes energy: after 10 periods at Ω = ωΔt = 0.0628 the amplitude has
    /// decayed, by a factor close to exp(-ξ̄ Ω · steps), ξ̄ ≈ (γ - ½)Ω/2 (Hughes, eq. 9.1.40).
    #[test]
    fn damped_newmark_dissipates() {
        let (k, m) = (4.0 * std::f64::consts::PI * std::f64::consts::PI, 1.0);
        let dt = 0.01;
        let gamma = 0.55;
        let beta = 0.25 * (gamma + 0.5) * (gamma + 0.5);
        let c = NewmarkCoefficients::new(gamma, beta, dt);
        let (mut u, mut v, mut a) = ([1.0], [0.0], [-k / m]);
        let (mut ha, mut hv) = ([0.0], [0.0]);
        for _ in 0..1000 {
            c.history(&u, &v, &a, &mut ha, &mut hv);
            let u_new = [(m * ha[0]) / (k + c.a0 * m)];
            c.update(&u_new, &ha, &hv, &mut v, &mut a);
            u = u_new;
        }
        let amplitude = (u[0] * u[0] + (v[0] / (2.0 * std::f64::consts::PI)).powi(2)).sqrt();
        let omega_dt = 2.0 * std::f64::consts::PI * dt;
        let predicted = (-(gamma - 0.5) * omega_dt / 2.0 * omega_dt * 1000.0).exp();
        assert!(amplitude < 1.0);
        assert!((amplitude - predicted).abs() < 0.02, "amplitude {amplitude} vs {predicted}");
    }
}
