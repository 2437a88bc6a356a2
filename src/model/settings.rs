//! How a case is run: speed, mesh, time step, integrator, where the vehicle starts and stops.

use crate::model::error::{ModelError, ParamPath, require_non_negative, require_positive};
use serde::{Deserialize, Serialize};

/// The Newmark family of time integrators.
///
/// ```text
/// u₁ = u₀ + Δt u̇₀ + Δt² [(½ - β) ü₀ + β ü₁]
/// u̇₁ = u̇₀ + Δt [(1 - γ) ü₀ + γ ü₁]
/// ```
/// Unconditionally stable for `2β >= γ >= ½`. With `γ > ½` the scheme damps the
/// highest (mesh) modes and is first-order accurate; `β = (γ + ½)² / 4` maximises that
/// high-frequency damping for a given γ.
///
/// # References
/// N. M. Newmark, "A method of computation for structural dynamics", J. Eng. Mech. Div.
/// ASCE 85 (1959) 67-94. T. J. R. Hughes, *The Finite Element Method* (1987), section 9.1.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(tag = "scheme", rename_all = "snake_case", deny_unknown_fields)]
pub enum Integrator {
    /// γ = ½, β = ¼: second order, no numerical damping (spectral radius 1).
    AverageAcceleration,
    /// γ > ½ with β = (γ + ½)² / 4: damps the mesh modes the moving contact excites.
    DampedNewmark { gamma: f64 },
    /// Any stable (γ, β).
    Newmark { gamma: f64, beta: f64 },
    /// Wilson-θ: linear acceleration over θΔt, θ >= 1.37 (1.4 by default).
    WilsonTheta {
        #[serde(default = "default_theta")]
        theta: f64,
    },
    /// Generalized-α (Chung and Hulbert 1993): second order, unconditionally stable,
    /// numerical damping set by the spectral radius at infinite frequency `rho_inf` in
    /// [0, 1] (1: none, average acceleration; 0: the high modes removed in one step) and
    /// little of it in the low modes.
    GeneralizedAlpha {
        #[serde(default = "default_rho_inf")]
        rho_inf: f64,
    },
}

fn default_theta() -> f64 {
    1.4
}

/// ρ∞ of `{ scheme = "generalized_alpha" }` when the study gives none.
pub const DEFAULT_RHO_INF: f64 = 0.8;

fn default_rho_inf() -> f64 {
    DEFAULT_RHO_INF
}

/// The parameters of the generalized-α method for a spectral radius `rho_inf` at
/// infinite frequency (Chung and Hulbert 1993, eqs. 25 and 17-20):
/// ```text
/// α_m = (2ρ∞ - 1)/(ρ∞ + 1)   α_f = ρ∞/(ρ∞ + 1)   γ = ½ - α_m + α_f   β = ¼ (1 - α_m + α_f)²
/// ```
/// in their convention: the equation of motion holds at `M a(n+1-α_m) + C v(n+1-α_f) +
/// K u(n+1-α_f) = f(t(n+1-α_f))`, with Newmark's update of `u` and `v`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GeneralizedAlphaParameters {
    pub alpha_m: f64,
    pub alpha_f: f64,
    pub gamma: f64,
    pub beta: f64,
}

impl GeneralizedAlphaParameters {
    pub fn new(rho_inf: f64) -> Self {
        let alpha_m = (2.0 * rho_inf - 1.0) / (rho_inf + 1.0);
        let alpha_f = rho_inf / (rho_inf + 1.0);
        let gamma = 0.5 - alpha_m + alpha_f;
        let beta = 0.25 * (1.0 - alpha_m + alpha_f).powi(2);
        Self { alpha_m, alpha_f, gamma, beta }
    }
}

impl Integrator {
    /// (γ, β) of the Newmark schemes; Wilson-θ is not one (γ = ½, β = ⅙ over θΔt);
    /// generalized-α's Newmark update.
    pub fn gamma_beta(&self) -> (f64, f64) {
        match *self {
            Integrator::GeneralizedAlpha { rho_inf } => {
                let p = GeneralizedAlphaParameters::new(rho_inf);
                (p.gamma, p.beta)
            }
            Integrator::AverageAcceleration => (0.5, 0.25),
            Integrator::DampedNewmark { gamma } => (gamma, 0.25 * (gamma + 0.5) * (gamma + 0.5)),
            Integrator::Newmark { gamma, beta } => (gamma, beta),
            Integrator::WilsonTheta { .. } => (0.5, 1.0 / 6.0),
        }
    }

    /// True when the scheme damps the highest frequencies (γ > ½, Wilson-θ, or
    /// generalized-α with ρ∞ < 1).
    pub fn is_dissipative(&self) -> bool {
        matches!(self, Integrator::WilsonTheta { .. }) || self.gamma_beta().0 > 0.5 + 1e-12
    }

    /// The scheme's name as a study spells it.
    pub fn name(&self) -> &'static str {
        match self {
            Integrator::AverageAcceleration => "average_acceleration",
            Integrator::DampedNewmark { .. } => "damped_newmark",
            Integrator::Newmark { .. } => "newmark",
            Integrator::WilsonTheta { .. } => "wilson_theta",
            Integrator::GeneralizedAlpha { .. } => "generalized_alpha",
        }
    }

    pub(crate) fn validate(&self) -> Result<(), ModelError> {
        if let Integrator::GeneralizedAlpha { rho_inf } = *self {
            if !(rho_inf.is_finite() && (0.0..=1.0).contains(&rho_inf)) {
                return Err(ModelError::invalid(
                    ParamPath::parse("run.integrator.rho_inf"),
                    rho_inf,
                    "in [0, 1] (1: no numerical damping, 0: the most)",
                ));
            }
            return Ok(());
        }
        if let Integrator::WilsonTheta { theta } = *self {
            if !(theta.is_finite() && (1.37..=2.0).contains(&theta)) {
                return Err(ModelError::invalid(
                    ParamPath::parse("run.integrator.theta"),
                    theta,
                    "in [1.37, 2] for unconditional stability",
                ));
            }
            return Ok(());
        }
        let (gamma, beta) = self.gamma_beta();
        if !(gamma.is_finite() && (0.5..=1.0).contains(&gamma)) {
            return Err(ModelError::invalid(ParamPath::parse("run.integrator.gamma"), gamma, "in [0.5, 1]"));
        }
        if !(beta.is_finite() && 2.0 * beta >= gamma - 1e-12 && beta <= 1.0) {
            return Err(ModelError::invalid(
                ParamPath::parse("run.integrator.beta"),
                beta,
                format!("in [gamma/2, 1] = [{}, 1] for unconditional stability", gamma / 2.0),
            ));
        }
        Ok(())
    }
}

/// State of the system at `t = 0`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum InitialState {
    /// The vehicle standing on the track at its start position, everything in static
    /// equilibrium: no start-up transient.
    StaticEquilibrium,
    /// Everything at rest in its unloaded position; the wheel loads come on at once.
    Rest,
}

/// The wheel-rail contact: `run.contact = "rigid"` (the paper's), `"hertz"`,
/// `"linear_hertz"`, or a table `{ model = "hertz", hertz_constant_m_per_n_2_3 = ... }`
/// that gives the Hertz constant G directly instead of from the wheel radius.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(untagged)]
pub enum Contact {
    Model(ContactModel),
    Table(ContactTable),
}

impl Default for Contact {
    fn default() -> Self {
        Contact::Model(ContactModel::Rigid)
    }
}

/// The contact law of each wheel.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum ContactModel {
    /// The wheel follows the rail; the contact force may go negative (tension).
    #[default]
    Rigid,
    /// Hertz's law `P = (δ / G)^{3/2}` for a compression δ > 0, no force off the rail.
    Hertz,
    /// The tangent of Hertz's law at the static wheel load, no force off the rail.
    LinearHertz,
}

/// `run.contact` as a table.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ContactTable {
    pub model: ContactModel,
    /// Hertz's G (m/N^{2/3}), > 0; default from each wheel's radius.
    #[serde(default)]
    pub hertz_constant_m_per_n_2_3: Option<f64>,
}

impl Contact {
    pub fn model(&self) -> ContactModel {
        match *self {
            Contact::Model(m) => m,
            Contact::Table(t) => t.model,
        }
    }

    /// The G given directly, if any.
    pub fn hertz_constant(&self) -> Option<f64> {
        match *self {
            Contact::Model(_) => None,
            Contact::Table(t) => t.hertz_constant_m_per_n_2_3,
        }
    }
}

/// How the vehicles act on the track.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum VehicleModel {
    /// The vehicles' bodies, suspensions and wheelsets, coupled to the track (the paper's
    /// model).
    #[default]
    Interaction,
    /// Each wheelset as a constant force, its static load on a level rigid track: the
    /// comparison a bridge engineer makes against the interaction model.
    MovingForces,
}

#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RunSettings {
    /// Speed at `t = 0` (m/s), > 0.
    pub speed_m_per_s: f64,
    /// Constant acceleration (m/s²); negative brakes. The run ends when the front wheel
    /// reaches its end position or the train stops.
    #[serde(default)]
    pub acceleration_m_per_s2: f64,
    /// Time step (s), > 0: the largest one used.
    pub time_step_s: f64,
    /// If set, the step is also cut so that the wheel advances at most this many element
    /// lengths per step (> 0): `dt = min(time_step_s, f h / v)`. Keeps a speed sweep
    /// equally resolved at every speed.
    #[serde(default)]
    pub max_advance_per_step: Option<f64>,
    /// Largest element length (m), > 0; each stretch between supports is split evenly.
    pub element_length_m: f64,
    pub integrator: Integrator,
    /// Distance from the track start to the rear wheel at `t = 0` (m), >= 0.
    pub entry_margin_m: f64,
    /// Distance from the front wheel to the track end when the run stops (m), >= 0.
    pub exit_margin_m: f64,
    pub initial_state: InitialState,
    /// The vehicles with their dynamics (default) or as their static axle loads.
    #[serde(default)]
    pub vehicle_model: VehicleModel,
    /// The wheel-rail contact law (default rigid).
    #[serde(default)]
    pub contact: Contact,
    /// Solve the case a second time, finer, and report how much each peak moved
    /// ([`super::verify::Verify`]); `None`: solve it once.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub verify: Option<super::verify::Verify>,
}

/// Speeds accepted (m/s): from a crawl to beyond the rail speed record (157 m/s).
pub const SPEED_RANGE_M_PER_S: (f64, f64) = (0.1, 200.0);

/// Longest run accepted, in time steps; beyond it a case is surely mis-typed.
pub const MAX_STEPS: usize = 20_000_000;

impl RunSettings {
    /// The time step actually used (s), for a run over `distance_m`.
    pub fn effective_time_step_s(&self, distance_m: f64) -> f64 {
        match self.max_advance_per_step {
            Some(f) => self.time_step_s.min(f * self.element_length_m / self.max_speed_m_per_s(distance_m)),
            None => self.time_step_s,
        }
    }

    /// Time to travel `distance_m`, or to stop if the train brakes to a halt first (s).
    pub fn duration_s(&self, distance_m: f64) -> f64 {
        let (v, a) = (self.speed_m_per_s, self.acceleration_m_per_s2);
        if a.abs() < 1e-12 {
            return distance_m / v;
        }
        let disc = v * v + 2.0 * a * distance_m;
        if disc <= 0.0 { -v / a } else { (disc.sqrt() - v) / a }
    }

    /// Speed at time `t_s` (m/s), never below zero.
    pub fn speed_at(&self, t_s: f64) -> f64 {
        (self.speed_m_per_s + self.acceleration_m_per_s2 * t_s).max(0.0)
    }

    /// Distance travelled at time `t_s` (m).
    pub fn distance_at(&self, t_s: f64) -> f64 {
        let a = self.acceleration_m_per_s2;
        let t = if a < 0.0 { t_s.min(-self.speed_m_per_s / a) } else { t_s };
        self.speed_m_per_s * t + 0.5 * a * t * t
    }

    /// Largest speed over a run of `distance_m` (m/s).
    pub fn max_speed_m_per_s(&self, distance_m: f64) -> f64 {
        self.speed_m_per_s.max(self.speed_at(self.duration_s(distance_m)))
    }

    /// The run settings of `verify`'s second solution: the step scaled by `time_step`, the
    /// elements by `element_length`, and nothing else. `max_advance_per_step` is scaled
    /// by `time_step / element_length`, so that the step it sets
    /// (`f h / v`, [`RunSettings::effective_time_step_s`]) scales by `time_step` alone.
    /// The second solution verifies nothing itself.
    pub fn refined_by(&self, verify: &super::verify::Verify) -> RunSettings {
        let (ft, fh) = (verify.time_step_factor(), verify.element_length_factor());
        RunSettings {
            time_step_s: self.time_step_s * ft,
            element_length_m: self.element_length_m * fh,
            max_advance_per_step: self.max_advance_per_step.map(|a| a * ft / fh),
            verify: None,
            ..*self
        }
    }

    pub(crate) fn validate(&self) -> Result<(), ModelError> {
        require_positive(ParamPath::parse("run.speed_m_per_s"), self.speed_m_per_s)?;
        if !(SPEED_RANGE_M_PER_S.0..=SPEED_RANGE_M_PER_S.1).contains(&self.speed_m_per_s) {
            return Err(ModelError::invalid(
                ParamPath::parse("run.speed_m_per_s"),
                self.speed_m_per_s,
                format!(
                    "in [{}, {}] m/s ({} to {} km/h), the speeds of rail vehicles",
                    SPEED_RANGE_M_PER_S.0,
                    SPEED_RANGE_M_PER_S.1,
                    (SPEED_RANGE_M_PER_S.0 * 360.0).round() / 100.0,
                    (SPEED_RANGE_M_PER_S.1 * 360.0).round() / 100.0
                ),
            ));
        }
        if !self.acceleration_m_per_s2.is_finite() {
            return Err(ModelError::invalid(
                ParamPath::parse("run.acceleration_m_per_s2"),
                self.acceleration_m_per_s2,
                "finite",
            ));
        }
        require_positive(ParamPath::parse("run.time_step_s"), self.time_step_s)?;
        require_positive(ParamPath::parse("run.element_length_m"), self.element_length_m)?;
        if let Some(f) = self.max_advance_per_step {
            require_positive(ParamPath::parse("run.max_advance_per_step"), f)?;
        }
        require_non_negative(ParamPath::parse("run.entry_margin_m"), self.entry_margin_m)?;
        require_non_negative(ParamPath::parse("run.exit_margin_m"), self.exit_margin_m)?;
        if let Some(g) = self.contact.hertz_constant() {
            require_positive(ParamPath::parse("run.contact.hertz_constant_m_per_n_2_3"), g)?;
        }
        if let Some(v) = &self.verify {
            v.validate()?;
        }
        self.integrator.validate()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::verify::Verify;

    #[test]
    fn the_refined_run_scales_the_effective_step_by_the_time_factor_alone() {
        let run = RunSettings { max_advance_per_step: Some(0.25), ..crate::model::preset::paper_run() };
        let distance_m = 100.0;
        let base = run.effective_time_step_s(distance_m);
        for (time_step, element_length) in
            [(Some(0.5), None), (None, Some(0.5)), (Some(0.5), Some(0.5)), (Some(0.25), Some(0.8))]
        {
            let v = Verify { time_step, element_length, fraction: None, seed: 0 };
            let refined = run.refined_by(&v);
            let want = base * v.time_step_factor();
            assert!((refined.effective_time_step_s(distance_m) - want).abs() < 1e-15 * want, "{v:?}");
            assert_eq!(refined.element_length_m, run.element_length_m * v.element_length_factor());
            assert_eq!(refined.verify, None);
        }
    }
}
