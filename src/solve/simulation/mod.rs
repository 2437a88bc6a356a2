//! A case from start to end: assembly, static start, the time loop, the peaks.

use super::checks::ValidCase;
use super::contact::ContactLaw;
use super::contact_step::ContactStepError;
use super::coupled_step::{CoupledStep, SingularCoupling, SmallLayout, StepInputs, StepOutputs};
use super::error::{CaseError, SolveError};
use super::integrator::Scheme;
use super::wheel::{WheelAtStep, WheelConstants};
use crate::fe::{Layer, TrackBridge, hermite::shape_values};
use crate::linalg::{PairProduct, SkylineLdlt};
use crate::model::Case;
use crate::model::observation::EnBand;
use crate::multibody::RigidVehicle;
use crate::response::{CasePeaks, Histories};
use nalgebra::DMatrix;
use std::sync::Arc;

/// What to keep besides the peaks.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct SimulationOptions {
    /// Keep the full time history of every signal.
    pub record_histories: bool,
    /// Run a train of moving forces through the coupled step, as if its wheels were
    /// vehicles, instead of the one-solve load path: the reference the load path is
    /// tested against. Needs a track (the coupled step puts wheels on the rail).
    pub moving_forces_through_coupled_step: bool,
}

/// Everything a case produced.
#[derive(Debug, Clone)]
pub struct SimulationOutput {
    pub peaks: CasePeaks,
    pub histories: Option<Histories>,
    /// Time steps of the run.
    pub n_steps: usize,
}

/// The coupled static equilibrium of the vehicle standing on the track.
#[derive(Debug, Clone, PartialEq)]
pub struct StaticState {
    /// Track and bridge displacements (m, rad), by the DOF map.
    pub track: Vec<f64>,
    /// Vehicle body displacements from their rigid-track equilibrium.
    pub vehicle: Vec<f64>,
    /// Contact force of each wheel, front to rear (N).
    pub contact_n: Vec<f64>,
}

impl BeamPoint {
    fn read(&self, x: &[f64]) -> f64 {
        self.dofs.iter().zip(&self.n).map(|(d, n)| d.map_or(0.0, |d| n * x[d])).sum()
    }

    /// `f += Nᵀ p`
    fn add_force(&self, p: f64, f: &mut [f64]) {
        for (d, n) in self.dofs.iter().zip(&self.n) {
            if let Some(d) = *d {
                f[d] += n * p;
            }
        }
    }
}

/// A validated, assembled and factored case, ready to run.
pub struct PreparedCase<'a> {
    case: &'a Case,
    pub track: Arc<TrackBridge>,
    vehicle: RigidVehicle,
    wheels: Vec<WheelConstants>,
    scheme: Scheme,
    factor: Arc<SkylineLdlt>,
    /// `M h_a + C h_v` over the entries of M and C that are not both zero.
    rhs_product: Arc<PairProduct>,
    /// The factor of the static stiffness `K`: the static start and the influence lines.
    static_factor: Arc<SkylineLdlt>,
    vehicle_mass: DMatrix<f64>,
    vehicle_damping: DMatrix<f64>,
    vehicle_stiffness: DMatrix<f64>,
    /// `None` without a track.
    rail_probe: Option<BeamPoint>,
    bridge_probes: Vec<BeamPoint>,
    /// `K⁻¹ Nᵀ` of each bridge probe: by Maxwell's reciprocity, `N(x) · g` is the static
    /// deflection at the probe under a unit force at `x` (the probe's influence line).
    influence: Arc<Vec<Vec<f64>>>,
    /// The rotation DOF at each end of each span (its bearings).
    bearing_rotations: Vec<usize>,
    /// Every wheel is a constant force (no vehicle DOFs, no wheel mass, no suspension):
    /// each step is one solve with a load vector.
    moving_forces: bool,
    /// Each wheel's contact law (`None`: rigid contact, the wheel follows the rail) and
    /// its compression at its static load on a rigid rail (m).
    contact_laws: Option<Vec<ContactLaw>>,
    delta0: Vec<f64>,
    /// The profile under the wheels: the dips and the sampled random profile.
    profile: super::track_profile::TrackProfile,
    /// The EN 1990 A2 deck-acceleration band of the beam under each bridge probe.
    bridge_bands: Arc<Vec<crate::signal::Band>>,
    /// Under `observation.en_band = "modal"`: the weights `g` of each bridge probe,
    /// `a_EN = g · q̈` ([`crate::solve::deck_band::modal_band_weights`]).
    modal_en: Option<Arc<Vec<crate::solve::deck_band::DofWeights>>>,
    /// Distance between the train's first and last wheel (m).
    wheelbase_m: f64,
}

/// Checks and runs one case.
pub fn simulate(case: &Case, options: &SimulationOptions) -> Result<SimulationOutput, CaseError> {
    crate::solve::checks::check(case)?;
    Ok(PreparedCase::assemble(case)?.time_loop(options)?)
}

/// Runs one case that has passed its checks.
pub fn simulate_valid(case: &ValidCase, options: &SimulationOptions) -> Result<SimulationOutput, CaseError> {
    Ok(PreparedCase::from_valid(case)?.time_loop(options)?)
}

mod batch;
mod energy;
mod load_path;
mod observer;
mod state;
mod time_loop;

pub use batch::{BatchKey, simulate_batch};
pub use energy::{DIVERGENCE_RATIO, EVERY_STEPS as ENERGY_CHECK_EVERY_STEPS, WARNING_RATIO as ENERGY_WARNING_RATIO};

use load_path::BeamPoint;
use observer::Observer;
use state::LoopState;

impl<'a> PreparedCase<'a> {
    /// Checks, assembles and factors.
    pub fn new(case: &'a Case) -> Result<Self, CaseError> {
        crate::solve::checks::check(case)?;
        Ok(Self::assemble(case)?)
    }

    /// Assembles and factors a case that has passed its checks.
    pub fn from_valid(case: &'a ValidCase) -> Result<Self, SolveError> {
        Self::assemble(case.case())
    }

    /// Assembles and factors a case known to be valid.
    fn assemble(case: &'a Case) -> Result<Self, SolveError> {
        Self::assemble_sharing(case, None)
    }

    /// As [`PreparedCase::from_valid`], taking the assembly, the factors, the product,
    /// the influence lines and the deck bands from `lead`, a case of the same
    /// [`BatchKey`] (equal keys, equal parts): a batch assembles and factors once.
    pub(super) fn from_valid_sharing(case: &'a ValidCase, lead: &PreparedCase) -> Result<Self, SolveError> {
        Self::assemble_sharing(case.case(), Some(lead))
    }

    /// Assembles and factors a case known to be valid, or takes those parts from `lead`.
    ///
    /// Long on purpose: it builds every part of a prepared case, each from the parts
    /// before it (vehicle, mesh, DOF map, matrices, factors, product, influence lines,
    /// deck bands), and decides in one place for each part whether it is taken from
    /// `lead`, so that a batch never shares one part and builds another differently.
    fn assemble_sharing(case: &'a Case, lead: Option<&PreparedCase>) -> Result<Self, SolveError> {
        let vehicle = RigidVehicle::from_case(case);
        let static_loads = vehicle.static_wheel_loads_n().ok_or(SolveError::UnrestrainedVehicle)?;
        let front = vehicle.front_wheel_position_m();
        let wheels: Vec<WheelConstants> = vehicle
            .wheels
            .iter()
            .zip(static_loads)
            .map(|(w, p0)| WheelConstants {
                offset_from_front_m: w.position_m - front,
                static_load_n: p0,
                mass_kg: w.mass_kg,
                stiffness_n_per_m: w.suspension.as_ref().map_or(0.0, |s| s.stiffness_n_per_m),
                damping_ns_per_m: w.suspension.as_ref().map_or(0.0, |s| s.damping_ns_per_m),
                upper: w.suspension.as_ref().map(|s| vehicle.dofs.point_row(&s.upper)),
            })
            .collect();
        // Built front to rear: wheel 0 is the train's front wheel, the last its rear one.
        debug_assert!(wheels.windows(2).all(|w| w[0].offset_from_front_m >= w[1].offset_from_front_m));

        let wheelbase_m = vehicle.wheelbase_m();
        let scheme = Scheme::new(&case.run.integrator, case.time_step_s(wheelbase_m));
        let (track, factor, static_factor, rhs_product) = match lead {
            Some(l) => (l.track.clone(), l.factor.clone(), l.static_factor.clone(), l.rhs_product.clone()),
            None => {
                let track = TrackBridge::assemble(case);
                let (a0, a1) = scheme.matrix_coefficients();
                let effective = track.stiffness.combine(1.0, &track.mass, a0).combine(1.0, &track.damping, a1);
                // Only the coupled step solves the twisted way: moving forces, and the
                // static solves, take the top-down factor alone.
                let factor = match vehicle.is_moving_forces() {
                    true => SkylineLdlt::factor_top_down(&effective),
                    false => SkylineLdlt::factor(&effective),
                }
                .map_err(SolveError::from)?;
                let static_factor = SkylineLdlt::factor_top_down(&track.stiffness)?;
                let rhs_product = PairProduct::new(&track.mass, &track.damping);
                (Arc::new(track), Arc::new(factor), Arc::new(static_factor), Arc::new(rhs_product))
            }
        };

        let probe = |layer: Layer, e: usize, xi: f64| BeamPoint {
            dofs: track.dofs.element(layer, e).expect("probe element exists"),
            n: shape_values(track.mesh.element_length_m(e), xi).n,
        };
        let (e, xi) = track.mesh.locate(case.rail_point_m());
        let rail_probe = track.dofs.has_rail().then(|| probe(Layer::Rail, e, xi));
        let bridge_probes = case
            .bridge_points_m()
            .into_iter()
            .map(|x| {
                let k = case.layout.span_at(x).expect("validated bridge point");
                let (e, xi) = track.mesh.locate_in_span(k, x);
                probe(Layer::Bridge(k), e, xi)
            })
            .collect::<Vec<_>>();
        let influence = match lead {
            Some(l) => l.influence.clone(),
            None => Arc::new(
                bridge_probes
                    .iter()
                    .map(|p: &BeamPoint| {
                        let mut g = vec![0.0; track.dofs.len()];
                        p.add_force(1.0, &mut g);
                        static_factor.solve_in_place(&mut g);
                        g
                    })
                    .collect(),
            ),
        };
        let bearing_rotations = (0..track.mesh.n_spans())
            .flat_map(|k| {
                let (first, last) = track.mesh.span_nodes(k);
                [first, last].map(|i| track.dofs.node(Layer::Bridge(k), i).and_then(|d| d[1]))
            })
            .flatten()
            .collect();
        let moving_forces = vehicle.is_moving_forces();
        let contact = case.run.contact;
        let contact_laws: Option<Vec<ContactLaw>> = vehicle
            .wheels
            .iter()
            .zip(&wheels)
            .map(|(w, c)| {
                let g = contact
                    .hertz_constant()
                    .unwrap_or_else(|| super::contact::hertz_constant_from_radius(w.radius_m.unwrap_or(f64::NAN)));
                ContactLaw::new(contact.model(), g, c.static_load_n)
            })
            .collect();
        let delta0 = match &contact_laws {
            Some(laws) => laws.iter().zip(&wheels).map(|(l, c)| l.compression(c.static_load_n)).collect(),
            None => vec![0.0; wheels.len()],
        };
        let bridge_bands = match lead {
            Some(l) => l.bridge_bands.clone(),
            None => Arc::new(bridge_bands_of(case)),
        };
        let modal_en = match (lead, case.observation.en_band) {
            (_, EnBand::Lowpass) => None,
            (Some(l), EnBand::Modal) => l.modal_en.clone(),
            (None, EnBand::Modal) => Some(Arc::new(
                case.bridge_points_m()
                    .into_iter()
                    .map(|x| {
                        crate::solve::deck_band::modal_band_weights(case, &track.mesh, &track.dofs, x)
                            .expect("validated bridge point")
                    })
                    .collect(),
            )),
        };
        Ok(Self {
            case,
            vehicle_mass: vehicle.mass_matrix(),
            vehicle_damping: vehicle.damping_matrix(),
            vehicle_stiffness: vehicle.stiffness_matrix(),
            track,
            vehicle,
            wheels,
            scheme,
            factor,
            rhs_product,
            static_factor,
            rail_probe,
            bridge_probes,
            influence,
            bearing_rotations,
            moving_forces,
            contact_laws,
            delta0,
            profile: super::track_profile::TrackProfile::new(
                &case.irregularities,
                case.layout.track_length_m(),
                case.front_wheel_travel_m(wheelbase_m).0,
                case.run.element_length_m,
            ),
            bridge_bands,
            modal_en,
            wheelbase_m,
        })
    }

    /// `A_v = K_v + a0 M_v + a1 C_v`, column-major.
    fn effective_vehicle_matrix(&self) -> Vec<f64> {
        let (a0, a1) = self.scheme.matrix_coefficients();
        (&self.vehicle_stiffness + &self.vehicle_mass * a0 + &self.vehicle_damping * a1).as_slice().to_vec()
    }

    /// The factor of the effective track-bridge matrix `K + a0 M + a1 C`.
    pub fn factor(&self) -> &SkylineLdlt {
        &self.factor
    }

    /// Number of time steps of the run.
    pub fn n_steps(&self) -> usize {
        let (start, end) = self.case.front_wheel_travel_m(self.wheelbase_m);
        let run = &self.case.run;
        (run.duration_s(end - start) / self.case.time_step_s(self.wheelbase_m) - 1e-9).ceil().max(1.0) as usize
    }

    /// Where each wheel is with the front wheel at `front_m`, and, at `(t_s, dt_s)` of the
    /// run, the acceleration the profile imposes on it (none for a static solve).
    ///
    /// The imposed acceleration `r̈ = d²r/dt² = v² r'' + a r'` of a wheel at `x(t)` is not
    /// sampled at `t` but taken from the step means of `r̈` around `t`, which follow
    /// exactly from the continuous `ṙ = v r'`:
    /// ```text
    /// m(τ) = (ṙ(t + τ/2) - ṙ(t - τ/2)) / τ            mean of r̈ over a window τ wide
    /// r̈(t) ≈ (4 m(Δt) - m(2Δt)) / 3                   (Richardson: the h² terms cancel)
    /// ```
    /// Why: a cosine dip's curvature jumps at its two ends. A sample sees a jump or not
    /// depending on whether an end falls just before or just after a step, so moving the
    /// dip by a micrometre changed one step's wheel inertia force by tens of kN and the
    /// deck acceleration by up to a third. `m(τ)` depends on `r'` alone, which is
    /// continuous, so the excitation now moves continuously with the dip; its weights
    /// sum to one, so the profile's velocity change over the run is imposed exactly; and
    /// where `r` is smooth it equals the sample up to `O(Δt⁴)` (the plain step mean `m(Δt)`
    /// would lose `(k v Δt)²/24` of a wavenumber `k`: 2.6 % for a 1 m dip at the speed
    /// sweep's half-element steps).
    fn wheels_at(&self, front_m: f64, imposed_at: Option<(f64, f64)>, out: &mut [WheelAtStep]) {
        let (mesh, run) = (&self.track.mesh, &self.case.run);
        let irr = &self.profile;
        let (x_start, _) = self.case.front_wheel_travel_m(self.wheelbase_m);
        for (w, c) in out.iter_mut().zip(&self.wheels) {
            let off = c.offset_from_front_m;
            let (e, xi) = mesh.locate(front_m + off);
            let imposed_acc_ms2 = imposed_at.map_or(0.0, |(t, dt)| {
                // The widest window reaches back Δt from a solve time of at least Δt, so it
                // never starts before t = 0; the clamp only guards that.
                let rate = |t: f64| {
                    let t = t.max(0.0);
                    run.speed_at(t) * irr.at(x_start + run.distance_at(t) + off).slope
                };
                let mean = |tau: f64| (rate(t + 0.5 * tau) - rate(t - 0.5 * tau)) / tau;
                (4.0 * mean(dt) - mean(2.0 * dt)) / 3.0
            });
            *w = WheelAtStep {
                dofs: self.track.dofs.rail_element(e).expect("the coupled step runs on a track (solve::checks)"),
                shape: shape_values(mesh.element_length_m(e), xi),
                profile: irr.at(front_m + off),
                imposed_acc_ms2,
            };
        }
    }

    /// Static equilibrium of the vehicle standing with its front wheel at `front_m`:
    /// track displacements, vehicle displacements and contact forces.
    pub fn static_equilibrium(&self, front_m: f64) -> Result<StaticState, SolveError> {
        let (n, n_w, n_u) = (self.track.dofs.len(), self.wheels.len(), self.vehicle.n_dofs());
        if self.moving_forces {
            let mut q = vec![0.0; n];
            self.add_wheel_loads(front_m, &mut q);
            self.static_factor.solve_in_place(&mut q);
            return Ok(StaticState { track: q, vehicle: vec![], contact_n: self.static_loads_n() });
        }
        let factor = &self.static_factor;
        let mut wheels = vec![dummy_wheel(); n_w];
        self.wheels_at(front_m, None, &mut wheels);
        let zeros_n = vec![0.0; n];
        let zeros_u = vec![0.0; n_u];
        let (mut q, mut u, mut p, mut inertia) = (vec![0.0; n], vec![0.0; n_u], vec![0.0; n_w], vec![0.0; n_w]);
        let inputs = StepInputs {
            a0: 0.0,
            a1: 0.0,
            speed_m_per_s: 0.0,
            accel_m_per_s2: 0.0,
            track_rhs: &zeros_n,
            track_ha: &zeros_n,
            track_hv: &zeros_n,
            vehicle_rhs: &zeros_u,
            vehicle_hv: &zeros_u,
            vehicle_matrix: self.vehicle_stiffness.as_slice(),
            wheels: &wheels,
            constants: &self.wheels,
        };
        let out = StepOutputs { track: &mut q, vehicle: &mut u, contact_n: &mut p, wheel_inertia_n: &mut inertia };
        let mut step = CoupledStep::new(n, n_w, n_u);
        let layout = step.layout();
        step.solve(factor, &inputs, out).map_err(|e| singular(e, layout, 0, 0.0))?;
        Ok(StaticState { track: q, vehicle: u, contact_n: p })
    }

    /// Newton tolerance on the contact forces (N): 1e-9 of the largest static wheel load.
    fn contact_tolerance_n(&self) -> f64 {
        1e-9 * self.wheels.iter().map(|w| w.static_load_n).fold(1e-3, f64::max)
    }

    /// Under a contact law, puts the wheels of the static start on the rail: each at the
    /// rail under it plus its irregularity plus its compression change from the rigid-rail
    /// static load (`δ(P) - δ₀`), moving with the rail under it at speed `v`
    /// (`ẇ = N q̇ + v N' q + v r'`).
    fn wheels_on_the_rail(&self, front_m: f64, v: f64, state: &mut LoopState) {
        let Some(laws) = &self.contact_laws else { return };
        let mut wheels = vec![dummy_wheel(); self.wheels.len()];
        self.wheels_at(front_m, None, &mut wheels);
        for (j, w) in wheels.iter().enumerate() {
            let compression = laws[j].compression(state.contact[j]);
            state.w[j] = w.n_dot(&state.q) + w.profile.value + compression - self.delta0[j];
            state.wd[j] = w.n_dot(&state.qd) + v * w.dn_dot(&state.q) + v * w.profile.slope;
            state.wdd[j] = 0.0;
            state.compression[j] = compression;
        }
    }

    /// Velocities of a deflection that travels with the vehicle, `q(x, t) = q₀(x - v t)`:
    /// `q̇ = -v ∂q₀/∂x`, by central differences of each DOF between neighbouring nodes
    /// of its layer. On the uniform track where the vehicle starts this is the
    /// quasi-static moving state, so the static deflection bowl is not asked to start
    /// moving at once. Every DOF kind is differenced the same way, so DOFs tied by stiff
    /// pads (rail and slab deflections) get the same rates. Accelerations start at zero:
    /// differencing twice across the loaded nodes adds noise instead (measured).
    fn convected_velocities(&self, v: f64, q: &[f64], qd: &mut [f64]) {
        let mesh = &self.track.mesh;
        let mut layers = vec![];
        if self.track.dofs.has_rail() {
            layers.push(Layer::Rail);
        }
        if self.track.dofs.has_slab() {
            layers.push(Layer::Slab);
        }
        layers.extend((0..mesh.n_spans()).map(Layer::Bridge));
        for layer in layers {
            for i in 0..mesh.n_nodes() {
                let Some(here) = self.track.dofs.node(layer, i) else { continue };
                let before = i.checked_sub(1).and_then(|a| self.track.dofs.node(layer, a).map(|d| (a, d)));
                let after = self.track.dofs.node(layer, i + 1).map(|d| (i + 1, d));
                for k in 0..2 {
                    let Some(e) = here[k] else { continue };
                    let at = |n: Option<(usize, [Option<usize>; 2])>| {
                        n.map_or((mesh.node_x_m(i), q[e]), |(node, d)| {
                            (mesh.node_x_m(node), d[k].map_or(0.0, |j| q[j]))
                        })
                    };
                    let ((x0, q0), (x2, q2)) = (at(before), at(after));
                    if x2 > x0 {
                        qd[e] = -v * (q2 - q0) / (x2 - x0);
                    }
                }
            }
        }
    }
}

/// The EN 1990 A2 deck-acceleration band under each bridge point: one band per beam (a
/// continuous beam's needs an eigen-solve), then one per point.
fn bridge_bands_of(case: &Case) -> Vec<crate::signal::Band> {
    let beams = case.layout.beams();
    let beam_bands: Vec<_> =
        beams.iter().map(|b| crate::solve::deck_band::acceleration_band(&case.layout.spans[b.clone()])).collect();
    case.bridge_points_m()
        .into_iter()
        .map(|x| {
            let k = case.layout.span_at(x).expect("validated bridge point");
            beam_bands[beams.iter().position(|b| b.contains(&k)).expect("every span is on a beam")]
        })
        .collect()
}

fn dummy_wheel() -> WheelAtStep {
    WheelAtStep { dofs: [0; 4], shape: shape_values(1.0, 0.0), profile: Default::default(), imposed_acc_ms2: 0.0 }
}

/// The solve error of a step with contact laws at step `step` (time `time_s`).
fn contact_failure(e: ContactStepError, step: usize, time_s: f64) -> SolveError {
    match e {
        ContactStepError::Singular { pivot } => SolveError::SingularWheels { time_s, step, pivot },
        ContactStepError::NotConverged(c) => SolveError::ContactNotConverged {
            time_s,
            step,
            wheel: c.wheel,
            residual_n: c.residual_n,
            iterations: c.iterations,
        },
    }
}

/// The solve error of a singular coupled system at step `step` (time `time_s`).
fn singular(e: SingularCoupling, layout: SmallLayout, step: usize, time_s: f64) -> SolveError {
    SolveError::SingularCoupling {
        time_s,
        step,
        pivot: e.pivot,
        value: e.value,
        size: layout.size(),
        wheel: layout.wheel_of(e.pivot),
    }
}
