//! The time loop of one case, and the parts of a step every path shares.

use super::state::{LoopState, StepNext, StepRhs, StepScratch};
use super::{Observer, PreparedCase, SimulationOptions, SimulationOutput, contact_failure};
use crate::model::settings::InitialState;
use crate::solve::contact_step::{WheelInputs, WheelOutputs};
use crate::solve::coupled_step::{StepInputs, StepOutputs};
use crate::solve::error::SolveError;

impl<'a> PreparedCase<'a> {
    /// Runs the time loop: the static start (or rest), then one step per time step, each
    /// sample reduced to the peaks as it comes.
    pub fn time_loop(&self, options: &SimulationOptions) -> Result<SimulationOutput, SolveError> {
        if self.steps_are_linear_coupled(options) {
            let mut one = super::batch::time_loop_batch(std::slice::from_ref(self), options);
            return one.pop().expect("a batch of one gives one result");
        }
        let run = &self.case.run;
        let (x_start, _) = self.case.front_wheel_travel_m(self.wheelbase_m);
        let (n_steps, dt) = (self.n_steps(), self.case.time_step_s(self.wheelbase_m));
        let mut state = LoopState::new(self);
        let mut observer = Observer::new(self, options, n_steps, dt);
        self.start(&mut state, &mut observer)?;
        let mut scratch = StepScratch::new(self);
        let load_path = self.uses_load_path(options);
        for k in 1..=n_steps {
            let t = k as f64 * dt;
            if load_path {
                self.load_step(t, dt, &mut state, &mut scratch)?;
            } else {
                self.contact_step(k, t, dt, &mut state, &mut scratch)?;
            }
            observer.record_step(t, x_start + run.distance_at(t), &state, &state.wheel_load)?;
        }
        let (peaks, histories) = observer.finish();
        Ok(SimulationOutput { peaks, histories, n_steps })
    }

    /// Whether every step is the linear coupled step ([`crate::solve::coupled_step`]):
    /// rigid contact, vehicles (or moving forces sent through it). Such cases run in
    /// batches.
    pub(super) fn steps_are_linear_coupled(&self, options: &SimulationOptions) -> bool {
        self.contact_laws.is_none() && !self.uses_load_path(options)
    }

    /// Whether every step is one solve with a load vector (a train of moving forces).
    pub(super) fn uses_load_path(&self, options: &SimulationOptions) -> bool {
        self.moving_forces && !(options.moving_forces_through_coupled_step && self.track.dofs.has_rail())
    }

    /// The state at `t = 0`: the static equilibrium moving at the run's speed, or rest;
    /// the first sample, and the wheel loads the first step starts from.
    pub(super) fn start(&self, state: &mut LoopState, observer: &mut Observer) -> Result<(), SolveError> {
        let run = &self.case.run;
        let (x_start, _) = self.case.front_wheel_travel_m(self.wheelbase_m);
        if run.initial_state == InitialState::StaticEquilibrium {
            let s0 = self.static_equilibrium(x_start)?;
            state.q.copy_from_slice(&s0.track);
            state.u.copy_from_slice(&s0.vehicle);
            state.contact.copy_from_slice(&s0.contact_n);
            self.convected_velocities(run.speed_m_per_s, &state.q, &mut state.qd);
            self.wheels_on_the_rail(x_start, run.speed_m_per_s, state);
            observer.record(0.0, x_start, state, &state.contact);
            observer.start_energy(x_start, state, self.energy_reference_j(x_start, Some(&s0.track))?);
        } else {
            observer.start_energy(x_start, state, self.energy_reference_j(x_start, None)?);
        }
        state.wheel_load.copy_from_slice(&state.contact);
        Ok(())
    }

    /// The scale the energy balance is measured against (J): the train's static strain
    /// energy where the run starts (`q_start`, when the static state there is known), or,
    /// where that is zero (moving forces on a deck, starting on rigid ground), with the
    /// front wheel at the middle of the first span.
    fn energy_reference_j(&self, x_start: f64, q_start: Option<&[f64]>) -> Result<f64, SolveError> {
        let at = |x: f64| -> Result<f64, SolveError> {
            Ok(self.static_strain_energy_j(x, &self.static_equilibrium(x)?.track))
        };
        let start = match q_start {
            Some(q) => self.static_strain_energy_j(x_start, q),
            None => at(x_start)?,
        };
        if start > 0.0 {
            return Ok(start);
        }
        match self.case.layout.spans.first() {
            Some(_) => {
                let (from, to) = self.case.layout.span_extent_m(0);
                at(0.5 * (from + to))
            }
            None => Ok(start),
        }
    }

    /// The solve time of the step that ends at `t`: Newmark solves at the end of the
    /// step, Wilson-θ at θΔt past its start.
    pub(super) fn solve_time_s(&self, t: f64, dt: f64) -> f64 {
        t - dt + self.scheme.solve_offset_s(dt)
    }

    /// What a step knows before its solve: the Newmark histories of the track and the
    /// vehicle, the vehicle's right-hand side and the wheels at the solve time `t_solve`.
    /// The track's right-hand side is [`PreparedCase::track_rhs`], or a batch's product.
    pub(super) fn known_parts(&self, t_solve: f64, dt: f64, state: &LoopState, known: &mut StepRhs) {
        let (run, scheme) = (&self.case.run, &self.scheme);
        let (x_start, _) = self.case.front_wheel_travel_m(self.wheelbase_m);
        let StepRhs { ha, hv, ha_u, hv_u, rhs_u, wheels, .. } = known;
        scheme.history(&state.q, &state.qd, &state.qdd, ha, hv);
        scheme.history(&state.u, &state.ud, &state.udd, ha_u, hv_u);
        for (r, f) in rhs_u.iter_mut().enumerate() {
            *f = (0..ha_u.len())
                .map(|s| self.vehicle_mass[(r, s)] * ha_u[s] + self.vehicle_damping[(r, s)] * hv_u[s])
                .sum();
        }
        // A wheel on a contact law is a DOF of its own: the imposed acceleration of a
        // wheel that follows the rail is not needed. It is taken when the inertia forces
        // hold (for generalized-α not the solve time).
        let t_inertia = t_solve - scheme.solve_offset_s(dt) + scheme.inertia_offset_s(dt);
        let imposed = self.contact_laws.is_none().then_some((t_inertia, dt));
        self.wheels_at(x_start + run.distance_at(t_solve), imposed, wheels);
    }

    /// The track's Newmark right-hand side `M h_a + C h_v`, from the known histories.
    pub(super) fn track_rhs(&self, known: &mut StepRhs) {
        known.rhs.fill(0.0);
        self.rhs_product.mul_add(&known.ha, &known.hv, &mut known.rhs);
    }

    /// The coupled step's inputs at the solve time `t_solve` from the known parts.
    pub(super) fn step_inputs<'s>(
        &'s self,
        t_solve: f64,
        known: &'s StepRhs,
        vehicle_matrix: &'s [f64],
    ) -> StepInputs<'s> {
        let run = &self.case.run;
        let (a0, a1) = self.scheme.matrix_coefficients();
        let speed = run.speed_at(t_solve);
        StepInputs {
            a0,
            a1,
            speed_m_per_s: speed,
            // Once stopped the train stays stopped.
            accel_m_per_s2: if speed > 0.0 { run.acceleration_m_per_s2 } else { 0.0 },
            track_rhs: &known.rhs,
            track_ha: &known.ha,
            track_hv: &known.hv,
            vehicle_rhs: &known.rhs_u,
            vehicle_hv: &known.hv_u,
            vehicle_matrix,
            wheels: &known.wheels,
            constants: &self.wheels,
        }
    }

    /// Advances the state to the step's end `t` from its solution at the solve time;
    /// `next.q` is used up (it holds the old displacements after).
    pub(super) fn finish_step(
        &self,
        t: f64,
        state: &mut LoopState,
        known: &StepRhs,
        next: &mut StepNext,
    ) -> Result<(), SolveError> {
        let scheme = &self.scheme;
        scheme.advance_taking(&mut next.q, &known.ha, &known.hv, &mut state.q, &mut state.qd, &mut state.qdd);
        scheme.advance(&next.u, &known.ha_u, &known.hv_u, &mut state.u, &mut state.ud, &mut state.udd);
        for j in 0..state.contact.len() {
            let inertia_start = state.wheel_load[j] - state.contact[j];
            state.contact[j] = scheme.force_at_step_end(state.contact[j], next.contact[j]);
            state.wheel_load[j] = state.contact[j] + scheme.force_at_step_end(inertia_start, next.inertia[j]);
        }
        if !state.contact.iter().all(|p| p.is_finite()) {
            return Err(SolveError::NonFinite { time_s: t });
        }
        Ok(())
    }

    /// Step `k` of a case whose wheels touch the rail through contact laws, from `t - dt`
    /// to `t` ([`crate::solve::contact_step`]).
    fn contact_step(
        &self,
        k: usize,
        t: f64,
        dt: f64,
        state: &mut LoopState,
        scratch: &mut StepScratch,
    ) -> Result<(), SolveError> {
        let t_solve = self.solve_time_s(t, dt);
        self.known_parts(t_solve, dt, state, &mut scratch.known);
        self.track_rhs(&mut scratch.known);
        let (Some(laws), Some(c)) = (&self.contact_laws, scratch.contact.as_mut()) else {
            unreachable!("a case without contact laws steps through the linear coupled step")
        };
        let inputs = self.step_inputs(t_solve, &scratch.known, &scratch.vehicle_matrix);
        let next = &mut scratch.next;
        let out = StepOutputs {
            track: &mut next.q,
            vehicle: &mut next.u,
            contact_n: &mut next.contact,
            wheel_inertia_n: &mut next.inertia,
        };
        // The previous solve's forces (in `next.contact`) start the Newton iteration.
        self.scheme.history(&state.w, &state.wd, &state.wdd, &mut c.ha_w, &mut c.hv_w);
        let wheel_in = WheelInputs {
            ha: &c.ha_w,
            hv: &c.hv_w,
            laws,
            delta0: &self.delta0,
            tolerance_n: self.contact_tolerance_n(),
        };
        let wheel_out = WheelOutputs { displacement: &mut c.w_next, compression: &mut c.compression_next };
        c.step.solve(&self.factor, &inputs, &wheel_in, out, wheel_out).map_err(|e| contact_failure(e, k, t))?;
        self.scheme.advance(&c.w_next, &c.ha_w, &c.hv_w, &mut state.w, &mut state.wd, &mut state.wdd);
        state.compression.copy_from_slice(&c.compression_next);
        self.finish_step(t, state, &scratch.known, &mut scratch.next)
    }
}
