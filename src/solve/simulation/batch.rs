//! Cases that differ only in the profile under the wheels, run as one batch.
//!
//! Two cases with the same model, supports, vehicle, speed and time step have their
//! wheels at the same places at every step: the coupled step's influence columns
//! `Z_k = A⁻¹ N_kᵀ` and its small matrix are the same for both, and only the right-hand
//! sides differ (the dips and the random profile enter through them). A batch runs one
//! sweep with one column per case plus the shared `Z_k`, and one LU of the small matrix
//! per step. Every case's arithmetic is that of the case run alone, bit for bit
//! ([`crate::solve::coupled_step::CoupledStep::solve_batch`]), so a batched study gives
//! the tables of an unbatched one byte for byte, and the journal, resume and shards work
//! case by case as before.
//!
//! Only the linear coupled step batches: a case on a contact law (Hertz) or a train of
//! moving forces on the load path runs alone ([`simulate_batch`] falls back).

use super::state::{LoopState, StepNext, StepRhs};
use super::{Observer, PreparedCase, SimulationOptions, SimulationOutput, singular};
use crate::linalg::MAX_COLUMNS;
use crate::model::Case;
use crate::solve::checks::ValidCase;
use crate::solve::coupled_step::{CoupledStep, StepOutputs};
use crate::solve::error::{CaseError, SolveError};

/// What a case must share with the others of its batch: everything but its dips and
/// random profile. Equal keys, same steps.
#[derive(Debug, Clone, PartialEq, Eq, Hash)]
pub struct BatchKey(String);

impl BatchKey {
    /// The case's key; `None` for a case that runs alone (a contact law, moving forces
    /// on the load path).
    pub fn of(case: &Case) -> Option<Self> {
        let alone = case.run.contact.model() != crate::model::settings::ContactModel::Rigid
            || crate::multibody::RigidVehicle::from_case(case).is_moving_forces();
        if alone {
            return None;
        }
        let mut shared = case.clone();
        shared.irregularities.dips.clear();
        shared.irregularities.random = None;
        serde_json::to_string(&shared).ok().map(Self)
    }

    /// A 64-bit hash of the key, the same in every run (SipHash with fixed keys).
    pub fn digest(&self) -> u64 {
        use std::hash::{Hash, Hasher};
        let mut h = std::hash::DefaultHasher::new();
        self.0.hash(&mut h);
        h.finish()
    }
}

/// Runs the cases, which should share one [`BatchKey`], as one batch; a case's result is
/// that of [`super::simulate_valid`] for it alone. The first case is assembled and
/// factored, the others take those parts from it (`PreparedCase::from_valid_sharing`):
/// each adds only its state, its profile and its peaks. Cases that cannot batch run one
/// by one; more cases than the widest batch run in batches of it.
pub fn simulate_batch(cases: &[&ValidCase], options: &SimulationOptions) -> Vec<Result<SimulationOutput, CaseError>> {
    let alone = |c: &&ValidCase| -> Result<SimulationOutput, CaseError> {
        Ok(PreparedCase::from_valid(c)?.time_loop(options)?)
    };
    let shared_key =
        cases.windows(2).all(|w| BatchKey::of(w[0].case()).is_some_and(|k| Some(k) == BatchKey::of(w[1].case())));
    if cases.len() > MAX_COLUMNS {
        return cases.chunks(MAX_COLUMNS).flat_map(|chunk| simulate_batch(chunk, options)).collect();
    }
    if cases.len() < 2 || !shared_key {
        return cases.iter().map(alone).collect();
    }
    let lead = match PreparedCase::from_valid(cases[0]) {
        Ok(p) if p.steps_are_linear_coupled(options) => p,
        _ => return cases.iter().map(alone).collect(),
    };
    let rest: Result<Vec<PreparedCase>, SolveError> =
        cases[1..].iter().map(|c| PreparedCase::from_valid_sharing(c, &lead)).collect();
    let Ok(rest) = rest else { return cases.iter().map(alone).collect() };
    let prepared: Vec<PreparedCase> = std::iter::once(lead).chain(rest).collect();
    time_loop_batch(&prepared, options).into_iter().map(|r| r.map_err(CaseError::from)).collect()
}

/// The time loop of cases that share everything but their right-hand sides (module
/// docs): each case's static start, then one batched coupled step per time step.
///
/// Long on purpose: the hot loop of a batch. Its per-step buffers live in this one frame,
/// where every step reads and swaps them without indirection (`docs/benchmarks.md`,
/// "Batches of cases"); the pieces that are concepts of their own (the step, the
/// observer, the state update) are already functions of their own.
pub(super) fn time_loop_batch(
    cases: &[PreparedCase],
    options: &SimulationOptions,
) -> Vec<Result<SimulationOutput, SolveError>> {
    let lead = &cases[0];
    let (x_start, _) = lead.case.front_wheel_travel_m(lead.wheelbase_m);
    let (n_steps, dt) = (lead.n_steps(), lead.case.time_step_s(lead.wheelbase_m));
    let run = &lead.case.run;
    let mut states: Vec<LoopState> = cases.iter().map(LoopState::new).collect();
    let mut observers: Vec<Observer> = cases.iter().map(|c| Observer::new(c, options, n_steps, dt)).collect();
    let mut failed: Vec<Option<SolveError>> =
        cases.iter().zip(&mut states).zip(&mut observers).map(|((c, s), o)| c.start(s, o).err()).collect();
    let mut known: Vec<StepRhs> = cases.iter().map(StepRhs::new).collect();
    let mut next: Vec<StepNext> = cases.iter().map(StepNext::new).collect();
    let vehicle_matrix = lead.effective_vehicle_matrix();
    let (n, n_w, n_u) = (lead.track.dofs.len(), lead.wheels.len(), lead.vehicle.n_dofs());
    let m = cases.len();
    let mut step = CoupledStep::for_batch(n, n_w, n_u, m);
    // The cases' Newmark histories, interleaved for the batch's one product (one case's
    // are read where they are).
    let interleaved = if m > 1 { n * m } else { 0 };
    let (mut ha, mut hv) = (vec![0.0; interleaved], vec![0.0; interleaved]);
    for k in 1..=n_steps {
        if failed.iter().all(Option::is_some) {
            break;
        }
        let t = k as f64 * dt;
        let t_solve = lead.solve_time_s(t, dt);
        for ((c, s), kn) in cases.iter().zip(&states).zip(&mut known) {
            c.known_parts(t_solve, dt, s, kn);
        }
        if let [one] = known.as_slice() {
            // One case: its histories are already the product's columns.
            step.load_track_rhs_products(&lead.rhs_product, &one.ha, &one.hv);
        } else {
            interleave(&known, |k| &k.ha, &mut ha);
            interleave(&known, |k| &k.hv, &mut hv);
            step.load_track_rhs_products(&lead.rhs_product, &ha, &hv);
        }
        let known = &known;
        let mut outs = next.iter_mut().map(|nx| StepOutputs {
            track: &mut nx.q,
            vehicle: &mut nx.u,
            contact_n: &mut nx.contact,
            wheel_inertia_n: &mut nx.inertia,
        });
        let solved = step.solve_loaded_batch(
            &lead.factor,
            |b| cases[b].step_inputs(t_solve, &known[b], &vehicle_matrix),
            |_| outs.next().expect("one output per case"),
        );
        drop(outs);
        if let Err(e) = solved {
            // The small matrix is the batch's: every case fails as it would alone.
            let error = singular(e, step.layout(), k, t);
            for f in failed.iter_mut().filter(|f| f.is_none()) {
                *f = Some(error.clone());
            }
            break;
        }
        for (b, c) in cases.iter().enumerate() {
            if failed[b].is_some() {
                continue;
            }
            match c.finish_step(t, &mut states[b], &known[b], &mut next[b]) {
                Ok(()) => {
                    let front = x_start + run.distance_at(t);
                    if let Err(e) = observers[b].record_step(t, front, &states[b], &states[b].wheel_load) {
                        failed[b] = Some(e);
                    }
                }
                Err(e) => failed[b] = Some(e),
            }
        }
    }
    observers
        .into_iter()
        .zip(failed)
        .map(|(o, f)| match f {
            Some(e) => Err(e),
            None => {
                let (peaks, histories) = o.finish();
                Ok(SimulationOutput { peaks, histories, n_steps })
            }
        })
        .collect()
}

/// `out[d * m + b] = part(known[b])[d]` for the `m` cases: row by row, so that the writes
/// run on and the reads are `m` sequential streams.
fn interleave(known: &[StepRhs], part: impl Fn(&StepRhs) -> &Vec<f64>, out: &mut [f64]) {
    macro_rules! dispatch {
        ($($m:literal)*) => {
            match known.len() {
                $($m => interleave_of::<$m>(known, part, out),)*
                m => panic!("an interleaved batch has 2 to {MAX_COLUMNS} cases, not {m}"),
            }
        };
    }
    dispatch!(2 3 4 5 6 7 8 9 10 11 12 13 14 15 16);
}

/// [`interleave`] of `M` cases, the loop over them unrolled.
fn interleave_of<const M: usize>(known: &[StepRhs], part: impl Fn(&StepRhs) -> &Vec<f64>, out: &mut [f64]) {
    let columns: [&[f64]; M] = std::array::from_fn(|b| part(&known[b]).as_slice());
    for (d, row) in out.chunks_exact_mut(M).enumerate() {
        for b in 0..M {
            row[b] = columns[b][d];
        }
    }
}
