//! The checks a case passes before it runs: each part's values (the model's own checks),
//! then what only the physics can tell: whether the train fits on the track, whether the
//! mesh and the time step resolve what the peaks need, whether the peak window meets the
//! run. A case that passes is a [`ValidCase`]; what is legal but suspect is a [`Warning`].

use super::deck_band::acceleration_check_frequency_hz;
use crate::model::Case;
use crate::model::error::{ModelError, ParamPath, Subject, readable};
use crate::model::observation::PeakWindow;
use crate::model::settings::MAX_STEPS;
use crate::multibody::RigidVehicle;

/// Something legal but suspect about a case, reported before it runs.
#[derive(Debug, Clone, PartialEq)]
pub enum Warning {
    /// The wheel crosses a large part of an element per step with a scheme that does not
    /// damp the mesh modes this excites.
    CoarseStepUndamped { advance_per_element: f64 },
    /// The time step resolves the highest bridge frequency an acceleration check needs
    /// with fewer than [`MIN_STEPS_PER_PERIOD`] steps per period.
    CoarseForFrequency { time_step_s: f64, frequency_hz: f64, period_error: f64 },
    /// The passage window opens before the run starts, so the vehicle's settling after
    /// its static start counts towards the peaks.
    WindowOpensAtStart { window_from_m: f64, start_m: f64 },
    /// Under a contact law that lets go, the time step resolves the wheel's bounce on its
    /// contact spring with fewer than [`MIN_STEPS_PER_PERIOD`] steps per period.
    CoarseForContact { time_step_s: f64, frequency_hz: f64 },
}

impl Warning {
    /// A name for the kind of warning, the same whatever its numbers.
    pub fn kind(&self) -> &'static str {
        match self {
            Warning::CoarseStepUndamped { .. } => "coarse_step_undamped",
            Warning::CoarseForFrequency { .. } => "coarse_for_frequency",
            Warning::WindowOpensAtStart { .. } => "window_opens_at_start",
            Warning::CoarseForContact { .. } => "coarse_for_contact",
        }
    }
}

impl std::fmt::Display for Warning {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Warning::CoarseStepUndamped { advance_per_element } => write!(
                f,
                "the wheel advances {advance_per_element:.2} element lengths per time step (v dt / h > {}) with an \
                 integrator without numerical damping: expect ringing in the mesh modes (rail accelerations), and \
                 with a vehicle on the rail an unstable solution (docs/stability.md); use integrator \
                 generalized_alpha or damped_newmark, or a smaller time step",
                COARSE_STEP_ADVANCE
            ),
            Warning::CoarseForFrequency { time_step_s, frequency_hz, period_error } => write!(
                f,
                "run.time_step_s = {time_step_s} s gives {:.1} steps per period at {frequency_hz:.1} Hz, the highest \
                 bridge frequency the deck-acceleration check asks for (max(30 Hz, 1.5 f1, f3), EN 1990 A2, \
                 A2.4.4.2.1); the average-acceleration period error there is {:.1} %: use a step of at most {:.2} ms \
                 to resolve it",
                1.0 / (time_step_s * frequency_hz),
                100.0 * period_error,
                1e3 / (MIN_STEPS_PER_PERIOD * frequency_hz)
            ),
            Warning::CoarseForContact { time_step_s, frequency_hz } => write!(
                f,
                "run.time_step_s = {time_step_s} s gives {:.1} steps per period at {frequency_hz:.0} Hz, the bounce of \
                 a wheelset on its contact spring (run.contact): use a step of at most {:.3} ms to resolve the contact \
                 force and the landings",
                1.0 / (time_step_s * frequency_hz),
                1e3 / (MIN_STEPS_PER_PERIOD * frequency_hz)
            ),
            Warning::WindowOpensAtStart { window_from_m, start_m } => write!(
                f,
                "the peak window opens with the front wheel at {window_from_m:.2} m (observation.approach_m before \
                 the bridge), but the run starts with it at {start_m:.2} m: the vehicle's settling after its static \
                 start counts towards the peaks; lengthen layout.left_embankment_m by {:.2} m (or shorten \
                 run.entry_margin_m or observation.approach_m)",
                start_m - window_from_m
            ),
        }
    }
}

/// Fewest elements per bridge span: below it the span's third bending mode (part of the
/// EN 1990 A2 deck check) is not represented.
pub const MIN_ELEMENTS_PER_SPAN: f64 = 4.0;

/// Largest mesh accepted, in elements along the track.
pub const MAX_ELEMENTS: usize = 1_000_000;

/// `v dt / h` above which an undamped Newmark scheme rings visibly (DESIGN.md section 2).
pub const COARSE_STEP_ADVANCE: f64 = 0.1;

/// Fewest time steps per period of the highest frequency of interest before a warning:
/// at 10 steps the average-acceleration scheme lengthens the period by 3.3 %
/// (`T̄/T = (ω dt/2) / atan(ω dt/2)`; Chopra, *Dynamics of Structures*, 4th ed., 5.5.2,
/// recommends `dt <= T/10`).
pub const MIN_STEPS_PER_PERIOD: f64 = 10.0;

/// A case that passed [`check`], with its warnings. Reads as the [`Case`] it holds.
#[derive(Debug, Clone, PartialEq)]
pub struct ValidCase {
    case: Case,
    warnings: Vec<Warning>,
    /// The run's time step (s).
    time_step_s: f64,
}

impl ValidCase {
    /// Checks `case`; the case and its warnings if it can run.
    pub fn new(case: Case) -> Result<Self, ModelError> {
        let warnings = check(&case)?;
        let time_step_s = case.time_step_s(RigidVehicle::from_case(&case).wheelbase_m());
        Ok(Self { case, warnings, time_step_s })
    }

    /// The run's time step (s).
    pub fn run_time_step_s(&self) -> f64 {
        self.time_step_s
    }

    pub fn case(&self) -> &Case {
        &self.case
    }

    pub fn warnings(&self) -> &[Warning] {
        &self.warnings
    }
}

impl std::ops::Deref for ValidCase {
    type Target = Case;
    fn deref(&self) -> &Case {
        &self.case
    }
}

/// Checks every parameter of `case`; returns the warnings of a legal case.
pub fn check(case: &Case) -> Result<Vec<Warning>, ModelError> {
    case.validate_parts()?;
    check_mesh(case)?;
    let vehicle = RigidVehicle::from_case(case);
    check_track_model(case, &vehicle)?;
    let wheelbase_m = vehicle.wheelbase_m();
    check_fit(case, wheelbase_m)?;
    check_observation_points(case)?;
    check_braking(case, wheelbase_m)?;
    check_step_count(case, wheelbase_m)?;
    let mut warnings = check_peak_window(case, wheelbase_m)?;
    warnings.extend(check_time_step(case, wheelbase_m)?);
    warnings.extend(check_contact_step(case, &vehicle, wheelbase_m));
    Ok(warnings)
}

/// Not too many elements, and enough on every span for its first three bending modes.
fn check_mesh(case: &Case) -> Result<(), ModelError> {
    let (layout, h) = (&case.layout, case.run.element_length_m);
    let length = layout.track_length_m();
    let element_length = || ParamPath::parse("run.element_length_m");
    let stretches = [layout.left_embankment_m, layout.right_embankment_m]
        .into_iter()
        .chain(layout.spans.iter().map(|s| s.length_m));
    let elements: f64 = stretches.map(|l| (l / h).ceil()).sum();
    if elements > MAX_ELEMENTS as f64 {
        return Err(ModelError::invalid(
            element_length(),
            h,
            format!(
                "large enough for at most {MAX_ELEMENTS} elements on the {length} m track (it gives {elements:.0})"
            ),
        ));
    }
    if let Some(shortest) = layout.spans.iter().map(|s| s.length_m).reduce(f64::min)
        && h > shortest / MIN_ELEMENTS_PER_SPAN
    {
        return Err(ModelError::invalid(
            element_length(),
            h,
            format!(
                "at most {} m, a {MIN_ELEMENTS_PER_SPAN:.0}th of the shortest span ({shortest} m): with fewer \
                 elements a span cannot bend in its first three modes, which the deck checks count",
                shortest / MIN_ELEMENTS_PER_SPAN
            ),
        ));
    }
    Ok(())
}

/// Without a track (`track.model = "none"`) the loads act on the deck: only moving
/// forces can, a span must be there to carry them, and there is no support to void.
/// The additional damping Δζ of EN 1991-2 6.4.6.3.1(3) stands in for the vehicle-bridge
/// interaction of a moving-load model: with the vehicles modelled it would count twice.
fn check_track_model(case: &Case, vehicle: &RigidVehicle) -> Result<(), ModelError> {
    if !vehicle.is_moving_forces()
        && let Some(k) = case.layout.spans.iter().position(|s| s.en1991_additional_damping)
    {
        return Err(ModelError::inconsistent(
            ParamPath::root("layout").key("spans").index(k).key("en1991_additional_damping"),
            "applies to moving loads only (EN 1991-2 6.4.6.3.1(3)): with the vehicles modelled the interaction it \
             stands for would count twice; set run.vehicle_model = \"moving_forces\" or leave it out",
        ));
    }
    let lets_go = case.run.contact.model() != crate::model::settings::ContactModel::Rigid;
    if lets_go && vehicle.wheels.iter().any(|w| w.radius_m.is_none() || (w.mass_kg == 0.0 && w.suspension.is_none())) {
        return Err(ModelError::inconsistent(
            ParamPath::parse("run.contact"),
            "a contact law that lets go needs wheels with a mass or a suspension: moving forces (train.hslm, \
             train.axles, run.vehicle_model = \"moving_forces\") have none to bounce",
        ));
    }
    if case.track.is_modelled() {
        return Ok(());
    }
    let model = || ParamPath::parse("track.model");
    if !vehicle.is_moving_forces() {
        return Err(ModelError::inconsistent(
            model(),
            "\"none\" carries moving forces only (train.hslm, train.axles or run.vehicle_model = \"moving_forces\"): \
             a vehicle's wheels need a rail to run on",
        ));
    }
    if case.layout.spans.is_empty() {
        return Err(ModelError::inconsistent(
            model(),
            "\"none\" needs a bridge span to carry the loads (layout.spans is empty)",
        ));
    }
    if !case.irregularities.voids.is_empty() {
        return Err(ModelError::inconsistent(
            ParamPath::parse("irregularities.voids"),
            "a support void needs a track to remove support from (track.model = \"none\")",
        ));
    }
    Ok(())
}

/// The wheelset's bounce on its contact spring, `f = √(k_H / m) / 2π` with `k_H` the
/// tangent at the static load (the rail's own mass only lowers it), resolved with at
/// least [`MIN_STEPS_PER_PERIOD`] steps.
fn check_contact_step(case: &Case, vehicle: &RigidVehicle, wheelbase_m: f64) -> Option<Warning> {
    use super::contact::{ContactLaw, hertz_constant_from_radius};
    let model = case.run.contact.model();
    let loads = vehicle.static_wheel_loads_n()?;
    let frequency_hz = vehicle
        .wheels
        .iter()
        .zip(loads)
        .filter(|(w, _)| w.mass_kg > 0.0)
        .filter_map(|(w, p0)| {
            let g = match case.run.contact.hertz_constant() {
                Some(g) => g,
                None => hertz_constant_from_radius(w.radius_m?),
            };
            let law = ContactLaw::new(model, g, p0)?;
            Some((law.stiffness(law.compression(p0)) / w.mass_kg).sqrt() / (2.0 * std::f64::consts::PI))
        })
        .fold(0.0, f64::max);
    let dt = case.time_step_s(wheelbase_m);
    (frequency_hz > 0.0 && dt * frequency_hz > 1.0 / MIN_STEPS_PER_PERIOD)
        .then_some(Warning::CoarseForContact { time_step_s: dt, frequency_hz })
}

/// The train between its entry and exit margins on the track.
fn check_fit(case: &Case, wheelbase_m: f64) -> Result<(), ModelError> {
    let (start, end) = case.front_wheel_travel_m(wheelbase_m);
    if start >= end {
        return Err(ModelError::Inconsistent {
            subject: Subject::TrainFit,
            detail: format!(
                "the train ({wheelbase_m:.3} m between first and last wheel) with entry margin {} m and exit margin \
                 {} m does not fit on the {} m track",
                case.run.entry_margin_m,
                case.run.exit_margin_m,
                case.layout.track_length_m()
            ),
        });
    }
    Ok(())
}

/// Every observation point on the track, the bridge ones on a span.
fn check_observation_points(case: &Case) -> Result<(), ModelError> {
    let length = case.layout.track_length_m();
    let observation = ParamPath::root("observation");
    if let Some(x) = case.observation.rail_point_m
        && !(0.0..=length).contains(&x)
    {
        return Err(ModelError::invalid(observation.key("rail_point_m"), x, format!("on the track [0, {length}] m")));
    }
    if let Some(x) = case.observation.bridge_point_m
        && case.layout.span_at(x).is_none()
    {
        return Err(ModelError::invalid(observation.key("bridge_point_m"), x, "on a bridge span"));
    }
    for (k, &x) in case.observation.extra_bridge_points_m.iter().enumerate() {
        if case.layout.span_at(x).is_none() {
            return Err(ModelError::invalid(observation.key("extra_bridge_points_m").index(k), x, "on a bridge span"));
        }
    }
    Ok(())
}

/// The far end of what is observed: the last span's end, or an observation point beyond.
fn observed_end_m(case: &Case) -> f64 {
    let spans = &case.layout.spans;
    spans
        .len()
        .checked_sub(1)
        .map(|k| case.layout.span_extent_m(k).1)
        .unwrap_or(0.0)
        .max(case.rail_point_m())
        .max(case.bridge_points_m().into_iter().fold(0.0, f64::max))
}

/// A braking train does not stop before its last wheel has passed what is observed, and
/// the run does not end before then either.
fn check_braking(case: &Case, wheelbase_m: f64) -> Result<(), ModelError> {
    let (start, end) = case.front_wheel_travel_m(wheelbase_m);
    let observed_end = observed_end_m(case);
    let a = case.run.acceleration_m_per_s2;
    if a < 0.0 {
        let v = case.run.speed_m_per_s;
        let front_at_stop = start + v * v / (2.0 * -a);
        let needed = observed_end + wheelbase_m;
        if front_at_stop < end && front_at_stop < needed {
            return Err(ModelError::invalid(
                ParamPath::parse("run.acceleration_m_per_s2"),
                a,
                format!(
                    "at least {} m/s² (braking less): from {v} m/s it stops the train with its front wheel at \
                     {front_at_stop:.2} m, before its last wheel has left the bridge and observation points \
                     (front wheel at {needed:.2} m)",
                    readable((-v * v / (2.0 * (needed.min(end) - start)) * 1e4).round() / 1e4)
                ),
            ));
        }
    }
    let rear_at_end = end - wheelbase_m;
    if rear_at_end < observed_end {
        return Err(ModelError::inconsistent(
            ParamPath::parse("layout.right_embankment_m"),
            format!(
                "the run ends when the front wheel is {} m from the track end, but then the last wheel has not yet \
                 left the bridge and observation points (it is at {rear_at_end:.2} m, they end at \
                 {observed_end:.2} m): make the right embankment at least {:.2} m longer",
                case.run.exit_margin_m,
                observed_end - rear_at_end
            ),
        ));
    }
    Ok(())
}

/// The peak window meets the run; a warning when it opens before the run starts.
fn check_peak_window(case: &Case, wheelbase_m: f64) -> Result<Vec<Warning>, ModelError> {
    let (start, end) = case.front_wheel_travel_m(wheelbase_m);
    let (window_from, window_to) = case.peak_window_front_m(wheelbase_m);
    if window_to < start || window_from > end {
        return Err(ModelError::inconsistent(
            ParamPath::parse("run.entry_margin_m"),
            format!(
                "the peak window (front wheel from {window_from:.2} to {window_to:.2} m) and the run (front wheel \
                 from {start:.2} to {end:.2} m) do not meet: no peak could be taken; move the train's start \
                 (run.entry_margin_m) or the observation points"
            ),
        ));
    }
    let opens_early = case.observation.peak_window == PeakWindow::Passage && window_from < start;
    Ok(opens_early
        .then_some(Warning::WindowOpensAtStart { window_from_m: window_from, start_m: start })
        .into_iter()
        .collect())
}

/// At most [`MAX_STEPS`] time steps.
fn check_step_count(case: &Case, wheelbase_m: f64) -> Result<(), ModelError> {
    let run = &case.run;
    let (start, end) = case.front_wheel_travel_m(wheelbase_m);
    let dt = run.effective_time_step_s(end - start);
    let steps = run.duration_s(end - start) / dt;
    if steps > MAX_STEPS as f64 {
        return Err(ModelError::invalid(
            ParamPath::parse("run.time_step_s"),
            dt,
            format!("large enough that the run takes at most {MAX_STEPS} steps (it takes {steps:.0})"),
        ));
    }
    Ok(())
}

/// The wheel's advance per step (refused beyond one element, warned about beyond
/// [`COARSE_STEP_ADVANCE`] without numerical damping), and the steps per period of the
/// highest bridge frequency the deck check needs (warned below [`MIN_STEPS_PER_PERIOD`]).
fn check_time_step(case: &Case, wheelbase_m: f64) -> Result<Vec<Warning>, ModelError> {
    let run = &case.run;
    let (start, end) = case.front_wheel_travel_m(wheelbase_m);
    let dt = run.effective_time_step_s(end - start);
    let time_step = || ParamPath::parse("run.time_step_s");
    let v_max = run.max_speed_m_per_s(end - start);
    let advance = v_max * dt / run.element_length_m;
    if advance > 1.0 {
        return Err(ModelError::invalid(
            time_step(),
            dt,
            format!(
                "at most {:.3e} s: at {v_max:.2} m/s the wheel would cross {advance:.2} elements of {} m per step and \
                 the contact would skip elements (or set run.max_advance_per_step)",
                run.element_length_m / v_max,
                run.element_length_m
            ),
        ));
    }
    let mut warnings = vec![];
    // The ringing is the rail's mesh modes excited by the moving contact; without a
    // track there is no rail, and the deck's mesh modes lie far above the EN band.
    if advance > COARSE_STEP_ADVANCE && !run.integrator.is_dissipative() && case.track.is_modelled() {
        warnings.push(Warning::CoarseStepUndamped { advance_per_element: advance });
    }
    let frequency_hz = case
        .layout
        .beams()
        .into_iter()
        .map(|b| acceleration_check_frequency_hz(&case.layout.spans[b]))
        .fold(0.0, f64::max);
    if frequency_hz > 0.0 && dt * frequency_hz > 1.0 / MIN_STEPS_PER_PERIOD {
        let half = std::f64::consts::PI * frequency_hz * dt;
        warnings.push(Warning::CoarseForFrequency {
            time_step_s: dt,
            frequency_hz,
            period_error: half / half.atan() - 1.0,
        });
    }
    Ok(warnings)
}
