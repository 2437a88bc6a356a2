//! The samples of a run, reduced to the peaks as they come.

use super::PreparedCase;
use super::energy::EnergyBalance;
use super::state::LoopState;
use crate::response::{
    CasePeaks, Histories, PeakRecorder, RecorderPlan,
    recorder::{Sample, WheelSample},
};
use crate::solve::SimulationOptions;
use crate::solve::SolveError;

/// Reads each sample at the observation points and reduces it to the peaks as the run
/// goes; keeps the histories if asked.
pub(super) struct Observer<'p> {
    prepared: &'p PreparedCase<'p>,
    /// The DOF of each car body's bounce.
    cars: Vec<usize>,
    car_sample: Vec<(f64, f64)>,
    bridge_sample: Vec<(f64, f64)>,
    bridge_static: Vec<f64>,
    /// The modal EN-band acceleration at each bridge point (m/s²), under
    /// `observation.en_band = "modal"`.
    bridge_en: Vec<f64>,
    peaks: PeakRecorder,
    histories: Option<Histories>,
    energy: EnergyBalance,
    n_steps: usize,
    steps: usize,
    time_step_s: f64,
}

impl<'p> Observer<'p> {
    pub(super) fn new(p: &'p PreparedCase<'p>, options: &SimulationOptions, n_steps: usize, dt: f64) -> Self {
        let members = &p.vehicle.members;
        let cars: Vec<usize> = members.iter().filter_map(|m| m.car_body.map(|b| p.vehicle.dofs.body(b).0)).collect();
        let n_w = p.wheels.len();
        let peaks = PeakRecorder::new(RecorderPlan {
            n_wheels: n_w,
            n_car_bodies: cars.len(),
            n_bridge_points: p.bridge_probes.len(),
            static_wheel_load_n: p.wheels.iter().map(|w| w.static_load_n).collect(),
            front_wheels: members.iter().map(|m| m.wheels.start).collect(),
            rear_wheels: members.iter().map(|m| m.wheels.end - 1).collect(),
            wheel_offsets_m: p.wheels.iter().map(|w| w.offset_from_front_m).collect(),
            window_front_m: p.case.peak_window_front_m(p.wheelbase_m),
            bridge_bands: p.bridge_bands.to_vec(),
            time_step_s: dt,
            contact_lets_go: p.contact_laws.is_some(),
            wheels_are_forces: p.moving_forces,
            modal_en_band: p.modal_en.is_some(),
        });
        let histories = options
            .record_histories
            .then(|| Histories::with_capacity(n_steps + 1, n_w, cars.len(), p.bridge_probes.len()));
        Self {
            prepared: p,
            car_sample: vec![(0.0, 0.0); cars.len()],
            bridge_sample: vec![(0.0, 0.0); p.bridge_probes.len()],
            bridge_static: vec![0.0; p.bridge_probes.len()],
            bridge_en: vec![0.0; p.bridge_probes.len()],
            cars,
            peaks,
            histories,
            energy: EnergyBalance::new(p),
            n_steps,
            steps: 0,
            time_step_s: dt,
        }
    }

    /// Starts the energy balance from the state at `t = 0`, the front wheel at `front_m`,
    /// with the train's static strain energy `reference_j`.
    pub(super) fn start_energy(&mut self, front_m: f64, state: &LoopState, reference_j: f64) {
        self.energy.start(self.prepared, front_m, state, reference_j);
    }

    /// The sample at the end of a time step ([`Observer::record`]), and the energy
    /// balance there: a run that created too much energy has diverged.
    pub(super) fn record_step(
        &mut self,
        t_s: f64,
        front_m: f64,
        state: &LoopState,
        wheel_load: &[f64],
    ) -> Result<(), SolveError> {
        self.record(t_s, front_m, state, wheel_load);
        self.steps += 1;
        let last = self.steps >= self.n_steps;
        self.energy.step(self.prepared, t_s, front_m, state, last).map_err(|d| {
            let p = self.prepared;
            SolveError::Diverged {
                time_s: d.time_s,
                front_wheel_m: front_m,
                energy_ratio: d.ratio,
                integrator: p.case.run.integrator.name(),
                time_step_s: self.time_step_s,
            }
        })
    }

    /// The sample at time `t_s`, front wheel at `front_m`, with `wheel_load` for each wheel.
    pub(super) fn record(&mut self, t_s: f64, front_m: f64, state: &LoopState, wheel_load: &[f64]) {
        let p = self.prepared;
        for (c, &i) in self.car_sample.iter_mut().zip(&self.cars) {
            *c = (state.u[i], state.udd[i]);
        }
        for (b, probe) in self.bridge_sample.iter_mut().zip(&p.bridge_probes) {
            *b = (probe.read(&state.q), probe.read(&state.qdd));
        }
        if let Some(weights) = &p.modal_en {
            for (a, g) in self.bridge_en.iter_mut().zip(weights.iter()) {
                *a = g.iter().map(|&(d, w)| w * state.qdd[d]).sum();
            }
        }
        p.static_bridge_deflections(front_m, &mut self.bridge_static);
        let sample = Sample {
            t_s,
            front_wheel_m: front_m,
            car_body: &self.car_sample,
            rail: p.rail_probe.map_or((f64::NAN, f64::NAN), |r| (r.read(&state.q), r.read(&state.qdd))),
            bridge: &self.bridge_sample,
            bridge_en: p.modal_en.is_some().then_some(&self.bridge_en[..]),
            bridge_static: &self.bridge_static,
            bearing_rotation_rad: p.bearing_rotation_rad(&state.q),
            contact_n: &state.contact,
            wheel_load_n: wheel_load,
            wheels: p
                .contact_laws
                .is_some()
                .then_some(WheelSample { displacement_m: &state.w, compression_m: &state.compression }),
        };
        self.peaks.record(&sample);
        if let Some(h) = self.histories.as_mut() {
            h.record(&sample);
        }
    }

    pub(super) fn finish(self) -> (CasePeaks, Option<Histories>) {
        let mut peaks = self.peaks.finish();
        peaks.energy_balance_error = self.energy.worst_ratio();
        peaks.energy_balance_error_t_s = self.energy.worst_t_s();
        (peaks, self.histories)
    }
}
