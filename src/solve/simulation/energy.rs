//! The energy balance of a run: a numerically unstable solution shows itself as energy
//! that nothing put into the system.
//!
//! The coupled system's mechanical energy, measured from the unloaded track and the
//! vehicle's rigid-track equilibrium,
//! ```text
//! E = ½ q̇ᵀM q̇ + ½ qᵀK q                                     track and bridge
//!   + ½ u̇ᵀM_v u̇ + ½ uᵀK_v u + Σ_j (½ m_j ẇ_j² + ½ k_j w_j² - k_j w_j T_j u)   vehicles
//!   + Σ_j (V_j(δ_j) - V_j(δ₀_j))                             contact springs (Hertz)
//! ```
//! changes only by the work of the static wheel loads `P₀_j` (gravity and the suspension
//! preload) on the wheels, of the moving contact, and of the dampers:
//! ```text
//! E(t) - E(0) = Σ_j P₀_j (w_j(t) - w_j(0)) - ∫ Σ_j P_j v s_j dt - D(t),    s_j = N_j' q + r_j'
//! D(t) = ∫ (q̇ᵀC q̇ + u̇ᵀC_v u̇ + Σ_j c_j (ẇ_j² - 2 ẇ_j T_j u̇)) dt
//! ```
//! The contact force `P_j` does the work `P_j N_j q̇` on the rail and `-P_j ẇ_j` on the
//! wheel; the two differ by `P_j (ẇ_j - N_j q̇) = P_j v s_j`, because the contact point
//! moves along a rail that is deflected and rough (a rigid constraint that moves does
//! work). `D(t)` is what the track's, the bridge's and the suspension's dampers took out
//! (`C_v` holds the primary dampers seen from the body, as `K_v` their springs). So the
//! energy the solution *created*,
//! ```text
//! ΔE(t) = E(t) - E(0) - Σ_j P₀_j (w_j(t) - w_j(0)) + ∫ Σ_j P_j v s_j dt + D(t)
//! ```
//! is zero for the exact solution, a discretisation error (negative where the integrator
//! damps numerically) in a sound one, and grows without bound in an unstable one. It is
//! measured against the energy that has passed through the system so far: the most it
//! has held, at least the train's static strain energy `E_s = ½ Σ_j P₀_j w_j,static`,
//! plus what the dampers took out, `max(E_s, max_τ≤t E(τ)) + D(t)` (at a resonance the
//! deck holds many times `E_s`; on a long run the dampers take out tens of `E_s`, and the
//! same relative error of the step means more joules). The ratio is the share of that
//! energy the solution made up; its largest value over the run (0 at the start) is the
//! column `energy_balance_error`. A run whose ratio passes [`DIVERGENCE_RATIO`] is
//! stopped as diverged (an unstable solution's energy grows exponentially and soon
//! outweighs all the rest), one above [`WARNING_RATIO`] is warned of.
//!
//! Both integrals take the state at the end of every step: the work by the trapezoidal
//! rule (a few operations per wheel), the dissipation by the midpoint rule on the step's
//! mean velocities, which is the average-acceleration scheme's own discrete energy
//! identity (one pass over the nonzeros of `C`); `E` is evaluated every [`EVERY_STEPS`]
//! steps and at the end.

use super::PreparedCase;
use super::state::LoopState;
use crate::fe::hermite::shape_values;
use crate::linalg::SkylineMatrix;
use crate::solve::wheel::WheelAtStep;

/// A run stops as diverged when the energy it created passes this multiple of the most
/// energy the system has held: its solution is then more made-up than physical. Sound
/// runs of every shipped study stay below 0.02; unstable ones pass 1 within tens of
/// milliseconds of starting to grow (docs/stability.md).
pub const DIVERGENCE_RATIO: f64 = 0.5;

/// Above this ratio a run is warned of: its step is too coarse for the balance to close
/// (docs/stability.md: the rail accelerations of such runs move by tens of percent when
/// the step is refined).
pub const WARNING_RATIO: f64 = 0.05;

/// Steps between two evaluations of the energy.
pub const EVERY_STEPS: usize = 64;

/// The kinematics of one wheel's contact point at one instant.
#[derive(Debug, Clone, Copy, Default)]
struct WheelKinematics {
    /// Displacement and velocity of the wheel (m, m/s, down positive).
    w: f64,
    wd: f64,
    /// Slope of the rail plus its irregularity under the wheel, `N' q + r'`.
    slope: f64,
}

/// A symmetric matrix's nonzeros by rows, the strict lower triangle doubled: a quadratic
/// form in one pass over what is there.
struct SparseSymmetric {
    diagonal: Vec<f64>,
    /// Row `i`'s entries left of the diagonal: `columns[starts[i]..starts[i + 1]]`.
    starts: Vec<u32>,
    columns: Vec<u32>,
    doubled: Vec<f64>,
}

impl SparseSymmetric {
    fn of(a: &SkylineMatrix) -> Self {
        let p = a.profile();
        let n = a.order();
        let (mut starts, mut columns, mut doubled) = (Vec::with_capacity(n + 1), vec![], vec![]);
        let diagonal = (0..n).map(|i| a.get(i, i)).collect();
        for i in 0..n {
            starts.push(columns.len() as u32);
            for j in p.first(i)..i {
                let v = a.get(i, j);
                if v != 0.0 {
                    columns.push(j as u32);
                    doubled.push(2.0 * v);
                }
            }
        }
        starts.push(columns.len() as u32);
        Self { diagonal, starts, columns, doubled }
    }

    /// `xᵀ A x`.
    fn form(&self, x: &[f64]) -> f64 {
        let mut sum = 0.0;
        for (i, (&d, &xi)) in self.diagonal.iter().zip(x).enumerate() {
            let (from, to) = (self.starts[i] as usize, self.starts[i + 1] as usize);
            let off: f64 =
                self.columns[from..to].iter().zip(&self.doubled[from..to]).map(|(&j, v)| v * x[j as usize]).sum();
            sum += xi * (d * xi + off);
        }
        sum
    }
}

/// The running energy balance of one case.
pub(super) struct EnergyBalance {
    track_damping: SparseSymmetric,
    /// Scratch: the step's mean track velocity.
    mean_qd: Vec<f64>,
    /// The velocities at the end of the last step: track, bodies, wheels.
    last_qd: Vec<f64>,
    last_ud: Vec<f64>,
    last_wd: Vec<f64>,
    mean_ud: Vec<f64>,
    /// `D(t)` so far (J).
    dissipated_j: f64,
    wheels: Vec<WheelKinematics>,
    at_step: Vec<WheelAtStep>,
    /// The wheels' positions, the track's displacements and the contact forces at the end
    /// of the last step.
    last_at_step: Vec<WheelAtStep>,
    last_q: Vec<f64>,
    last_contact: Vec<f64>,
    w0: Vec<f64>,
    e0_j: f64,
    /// `-∫ Σ P v s dt` so far (J).
    moving_work_j: f64,
    last_power_w: f64,
    last_t_s: f64,
    /// `E_s` (J).
    reference_j: f64,
    /// The largest `E` so far (J).
    peak_energy_j: f64,
    steps: usize,
    /// Largest ratio so far, and when (s).
    worst_ratio: f64,
    worst_t_s: f64,
    started: bool,
}

/// The energy created was too much: at `time_s`, the share `ratio` of the energy passing
/// through the system.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) struct Diverged {
    pub(super) time_s: f64,
    pub(super) ratio: f64,
}

impl EnergyBalance {
    pub(super) fn new(p: &PreparedCase) -> Self {
        let n_w = p.wheels.len();
        Self {
            track_damping: SparseSymmetric::of(&p.track.damping),
            mean_qd: vec![0.0; p.track.dofs.len()],
            last_qd: vec![0.0; p.track.dofs.len()],
            last_ud: vec![0.0; p.vehicle.n_dofs()],
            last_wd: vec![0.0; n_w],
            mean_ud: vec![0.0; p.vehicle.n_dofs()],
            dissipated_j: 0.0,
            wheels: vec![WheelKinematics::default(); n_w],
            at_step: vec![super::dummy_wheel(); n_w],
            last_at_step: vec![super::dummy_wheel(); n_w],
            last_q: vec![0.0; p.track.dofs.len()],
            last_contact: vec![0.0; n_w],
            w0: vec![0.0; n_w],
            e0_j: 0.0,
            moving_work_j: 0.0,
            last_power_w: 0.0,
            last_t_s: 0.0,
            reference_j: f64::NAN,
            peak_energy_j: 0.0,
            steps: 0,
            worst_ratio: 0.0,
            worst_t_s: f64::NAN,
            started: false,
        }
    }

    /// The state at `t = 0`, and the reference `E_s` (J).
    pub(super) fn start(&mut self, p: &PreparedCase, front_m: f64, state: &LoopState, reference_j: f64) {
        let v = p.case.run.speed_at(0.0);
        p.wheel_kinematics(front_m, v, state, &mut self.at_step, &mut self.wheels);
        for (w0, k) in self.w0.iter_mut().zip(&self.wheels) {
            *w0 = k.w;
        }
        self.e0_j = p.energy_j(state, &self.wheels);
        self.last_power_w = self.power_w(state, v);
        self.remember_state(state);
        self.reference_j = reference_j;
        self.peak_energy_j = self.e0_j;
        self.started = true;
    }

    fn remember_state(&mut self, state: &LoopState) {
        self.last_q.copy_from_slice(&state.q);
        self.last_contact.copy_from_slice(&state.contact);
        self.last_qd.copy_from_slice(&state.qd);
        self.last_ud.copy_from_slice(&state.ud);
        for (last, k) in self.last_wd.iter_mut().zip(&self.wheels) {
            *last = k.wd;
        }
    }

    /// What the dampers took out over a step of `dt_s` that ended in `state` (J), at the
    /// step's mean velocities.
    fn dissipation_j(&mut self, p: &PreparedCase, state: &LoopState, dt_s: f64) -> f64 {
        for (m, (a, b)) in self.mean_qd.iter_mut().zip(self.last_qd.iter().zip(&state.qd)) {
            *m = 0.5 * (a + b);
        }
        let track = self.track_damping.form(&self.mean_qd);
        for (m, (a, b)) in self.mean_ud.iter_mut().zip(self.last_ud.iter().zip(&state.ud)) {
            *m = 0.5 * (a + b);
        }
        let ud = &self.mean_ud;
        let n_u = ud.len();
        let bodies: f64 =
            (0..n_u).map(|r| ud[r] * (0..n_u).map(|c| p.vehicle_damping[(r, c)] * ud[c]).sum::<f64>()).sum();
        let mut wheels = 0.0;
        for ((k, last), c) in self.wheels.iter().zip(&self.last_wd).zip(&p.wheels) {
            if c.damping_ns_per_m != 0.0 {
                let wd = 0.5 * (k.wd + last);
                let tud = c.upper.map_or(0.0, |row| row.dot_slice(ud));
                wheels += c.damping_ns_per_m * (wd * wd - 2.0 * wd * tud);
            }
        }
        (track + bodies + wheels) * dt_s
    }

    /// The work of the moving contact over the last step (J), in the discrete form of
    /// `-∫ P v s dt`: `-P̄ (ΔN · q̄ + Δr)` with `P̄`, `q̄` the step's means and `ΔN`, `Δr`
    /// the change of the shape functions and the profile under the wheel. It is what the
    /// step's solution holds to: `Δw - N̄ · Δq = ΔN · q̄ + Δr` exactly, where a rule on
    /// `v s` at the step's ends would miss the curvature jumps of the rail's elements at
    /// every node the wheel crosses (a bias that grows with the advance per step).
    fn moving_contact_work_j(&self, p: &PreparedCase, state: &LoopState) -> f64 {
        let mut work = 0.0;
        for (j, (now, before)) in self.at_step.iter().zip(&self.last_at_step).enumerate() {
            let moved =
                now.n_dot(&state.q) + now.n_dot(&self.last_q) - before.n_dot(&state.q) - before.n_dot(&self.last_q);
            let profile = if p.moving_forces { 0.0 } else { now.profile.value - before.profile.value };
            work -= 0.5 * (state.contact[j] + self.last_contact[j]) * (0.5 * moved + profile);
        }
        work
    }

    fn power_w(&self, state: &LoopState, v: f64) -> f64 {
        -v * self.wheels.iter().zip(&state.contact).map(|(k, p)| p * k.slope).sum::<f64>()
    }

    /// The state at the end of a step, at `t_s` with the front wheel at `front_m`;
    /// `last` for the run's last step (the energy is evaluated then too).
    pub(super) fn step(
        &mut self,
        p: &PreparedCase,
        t_s: f64,
        front_m: f64,
        state: &LoopState,
        last: bool,
    ) -> Result<(), Diverged> {
        if !self.started {
            return Ok(());
        }
        let v = p.case.run.speed_at(t_s);
        std::mem::swap(&mut self.at_step, &mut self.last_at_step);
        p.wheel_kinematics(front_m, v, state, &mut self.at_step, &mut self.wheels);
        let power = self.power_w(state, v);
        self.moving_work_j += match p.track.dofs.has_rail() {
            true => self.moving_contact_work_j(p, state),
            false => 0.5 * (power + self.last_power_w) * (t_s - self.last_t_s),
        };
        self.dissipated_j += self.dissipation_j(p, state, t_s - self.last_t_s);
        self.remember_state(state);
        self.last_power_w = power;
        self.last_t_s = t_s;
        self.steps += 1;
        if !(last || self.steps.is_multiple_of(EVERY_STEPS)) {
            return Ok(());
        }
        let gravity_work_j: f64 =
            self.wheels.iter().zip(&self.w0).zip(&p.wheels).map(|((k, w0), c)| c.static_load_n * (k.w - w0)).sum();
        let energy = p.energy_j(state, &self.wheels);
        self.peak_energy_j = self.peak_energy_j.max(energy);
        let created = energy - self.e0_j - gravity_work_j - self.moving_work_j + self.dissipated_j;
        let ratio = created / (self.reference_j.max(self.peak_energy_j) + self.dissipated_j.max(0.0));
        if ratio.is_nan() && self.reference_j > 0.0 {
            return Err(Diverged { time_s: t_s, ratio: f64::INFINITY });
        }
        if ratio > self.worst_ratio {
            self.worst_ratio = ratio;
            self.worst_t_s = t_s;
        }
        if ratio > DIVERGENCE_RATIO {
            return Err(Diverged { time_s: t_s, ratio });
        }
        Ok(())
    }

    /// The largest share of the energy passing through the system that the run made up
    /// (the module docs); NaN when the case has no static strain energy (no load on
    /// anything that deflects).
    pub(super) fn worst_ratio(&self) -> f64 {
        if self.reference_j > 0.0 { self.worst_ratio } else { f64::NAN }
    }

    /// When the largest ratio was reached (s); NaN if the balance never erred upwards.
    pub(super) fn worst_t_s(&self) -> f64 {
        self.worst_t_s
    }
}

impl PreparedCase<'_> {
    /// Each wheel's displacement, velocity and contact slope with the front wheel at
    /// `front_m`, moving at `v`.
    fn wheel_kinematics(
        &self,
        front_m: f64,
        v: f64,
        state: &LoopState,
        at_step: &mut [WheelAtStep],
        out: &mut [WheelKinematics],
    ) {
        if self.track.dofs.has_rail() {
            self.wheels_at(front_m, None, at_step);
            let follows_rail = self.contact_laws.is_none();
            for (j, (k, w)) in out.iter_mut().zip(at_step.iter()).enumerate() {
                // Moving forces take no part of the profile (they are the static loads).
                let r = if self.moving_forces { Default::default() } else { w.profile };
                let rail_slope = w.dn_dot(&state.q);
                k.slope = rail_slope + r.slope;
                (k.w, k.wd) = match follows_rail {
                    true => (w.n_dot(&state.q) + r.value, w.n_dot(&state.qd) + v * k.slope),
                    false => (state.w[j], state.wd[j]),
                };
            }
            return;
        }
        // Moving forces on the deck (no track): on a span, or on rigid ground.
        let mesh = &self.track.mesh;
        for (k, c) in out.iter_mut().zip(&self.wheels) {
            let x = front_m + c.offset_from_front_m;
            *k = WheelKinematics::default();
            let Some(span) = self.case.layout.span_at(x) else { continue };
            let (e, xi) = mesh.locate_in_span(span, x);
            let Some(dofs) = self.track.dofs.element(crate::fe::Layer::Bridge(span), e) else { continue };
            let sh = shape_values(mesh.element_length_m(e), xi);
            for (i, d) in dofs.iter().enumerate() {
                if let Some(d) = *d {
                    k.w += sh.n[i] * state.q[d];
                    k.slope += sh.dn_dx[i] * state.q[d];
                    k.wd += sh.n[i] * state.qd[d];
                }
            }
            k.wd += v * k.slope;
        }
    }

    /// The mechanical energy `E` of the module docs (J).
    fn energy_j(&self, state: &LoopState, wheels: &[WheelKinematics]) -> f64 {
        let t = &self.track;
        let track = 0.5 * (t.mass.quadratic_form(&state.qd) + t.stiffness.quadratic_form(&state.q));
        let (u, ud) = (&state.u, &state.ud);
        let form = |m: &nalgebra::DMatrix<f64>, x: &[f64]| -> f64 {
            let n = x.len();
            (0..n).map(|r| x[r] * (0..n).map(|c| m[(r, c)] * x[c]).sum::<f64>()).sum()
        };
        let bodies = 0.5 * (form(&self.vehicle_mass, ud) + form(&self.vehicle_stiffness, u));
        let mut wheel_energy = 0.0;
        for (j, (k, c)) in wheels.iter().zip(&self.wheels).enumerate() {
            let tu = c.upper.map_or(0.0, |row| row.dot_slice(u));
            wheel_energy +=
                0.5 * c.mass_kg * k.wd * k.wd + 0.5 * c.stiffness_n_per_m * k.w * k.w - c.stiffness_n_per_m * k.w * tu;
            if let Some(laws) = &self.contact_laws {
                wheel_energy += laws[j].potential_j(state.compression[j]) - laws[j].potential_j(self.delta0[j]);
            }
        }
        track + bodies + wheel_energy
    }

    /// The train's static strain energy `½ Σ P₀_j w_j` with the front wheel at `front_m`
    /// (J), from the static deflections `q_static` under the wheels.
    pub(super) fn static_strain_energy_j(&self, front_m: f64, q_static: &[f64]) -> f64 {
        let mut state = LoopState::new(self);
        state.q.copy_from_slice(q_static);
        let mut at_step = vec![super::dummy_wheel(); self.wheels.len()];
        let mut kin = vec![WheelKinematics::default(); self.wheels.len()];
        self.wheel_kinematics(front_m, 0.0, &state, &mut at_step, &mut kin);
        // Under a contact law the wheel's own DOF is not set here: the rail under it is.
        let deflection = |k: &WheelKinematics, w: &WheelAtStep| match self.track.dofs.has_rail() {
            true => w.n_dot(q_static),
            false => k.w,
        };
        let work: f64 =
            kin.iter().zip(&at_step).zip(&self.wheels).map(|((k, w), c)| c.static_load_n * deflection(k, w)).sum();
        0.5 * work
    }
}
