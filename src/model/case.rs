//! One case: everything needed to run a simulation, as plain data.

use super::{
    bridge::Layout,
    irregularity::Irregularities,
    observation::{Observation, PeakWindow},
    run::RunSettings,
    track::Track,
    train::Train,
    vehicle::Vehicle,
};
use crate::error::ModelError;
use crate::vehicle::RigidVehicle;
use serde::{Deserialize, Serialize};

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Case {
    /// The vehicle, or the vehicle of which `train` makes copies.
    pub vehicle: Vehicle,
    #[serde(default)]
    pub train: Train,
    pub track: Track,
    pub layout: Layout,
    #[serde(default)]
    pub irregularities: Irregularities,
    #[serde(default)]
    pub observation: Observation,
    pub run: RunSettings,
}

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
}

impl Warning {
    /// A name for the kind of warning, the same whatever its numbers.
    pub fn kind(&self) -> &'static str {
        match self {
            Warning::CoarseStepUndamped { .. } => "coarse_step_undamped",
            Warning::CoarseForFrequency { .. } => "coarse_for_frequency",
            Warning::WindowOpensAtStart { .. } => "window_opens_at_start",
        }
    }
}

impl std::fmt::Display for Warning {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Warning::CoarseStepUndamped { advance_per_element } => write!(
                f,
                "the wheel advances {advance_per_element:.2} element lengths per time step (v dt / h > {}) with an \
                 integrator without numerical damping: expect ringing in the mesh modes (rail accelerations); use \
                 integrator damped_newmark or a smaller time step",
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

/// The `what` of the refusal of a train that does not fit on the track between its
/// margins; [`TRAIN_FIT_PARAMETERS`] are what sets it.
pub const TRAIN_FIT: &str = "vehicle and run margins";

/// The parameters a train's fit on the track depends on, in the order to point at.
pub const TRAIN_FIT_PARAMETERS: [&str; 7] = [
    "train.count",
    "train.coupling_distance_m",
    "run.entry_margin_m",
    "run.exit_margin_m",
    "layout.left_embankment_m",
    "layout.right_embankment_m",
    "layout.spans",
];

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

/// The first bending frequencies (Hz, ascending) of a beam over `spans`, pinned at every
/// support: `f_n = n² π / (2 L²) √(EI/m)` for one span, else the eigenfrequencies of a
/// dense model with 16 elements per span.
fn beam_frequencies_hz(spans: &[super::bridge::Span]) -> Vec<f64> {
    use std::f64::consts::PI;
    match spans {
        [one] => (1..=6)
            .map(|n| {
                let n = n as f64;
                n * n * PI / (2.0 * one.length_m.powi(2))
                    * (one.section.flexural_rigidity_nm2() / one.section.mass_per_length_kg_per_m).sqrt()
            })
            .collect(),
        many => crate::fe::rayleigh::continuous_beam_frequencies(many, 16).iter().map(|w| w / (2.0 * PI)).collect(),
    }
}

/// Frequency (Hz) up to which EN 1990 A2, A2.4.4.2.1 asks for the deck acceleration of a
/// beam: `max(30 Hz, 1.5 f1, f3)`, with `f1`, `f3` its first and third bending frequencies.
pub fn acceleration_check_frequency_hz(spans: &[super::bridge::Span]) -> f64 {
    cut_off_hz(&beam_frequencies_hz(spans))
}

fn cut_off_hz(f: &[f64]) -> f64 {
    let f3 = f.get(2).copied().unwrap_or(f[f.len() - 1]);
    30f64.max(1.5 * f[0]).max(f3)
}

/// The band of the EN 1990 A2 deck-acceleration check on a beam over `spans`
/// (A2.4.4.2.1: the response counted up to `max(30 Hz, 1.5 f1, f3)`, the modes at that
/// frequency included): everything up to the cut-off kept, nothing from the beam's next
/// bending mode above it on (or from 1.5 x the cut-off, if that is lower). For a single
/// simply supported span the cut-off is `f3 = 9 f1` and the stop `1.5 f3 < f4 = 16 f1`.
pub fn acceleration_band(spans: &[super::bridge::Span]) -> crate::signal::Band {
    let f = beam_frequencies_hz(spans);
    let keep = cut_off_hz(&f);
    let next = f.iter().copied().find(|&x| x > keep * (1.0 + 1e-9)).unwrap_or(f64::INFINITY);
    crate::signal::Band { keep_up_to_hz: keep, remove_from_hz: next.min(1.5 * keep) }
}

impl Case {
    /// Checks every parameter; returns the warnings of a legal case.
    pub fn validate(&self) -> Result<Vec<Warning>, ModelError> {
        self.vehicle.validate()?;
        self.train.validate()?;
        self.track.validate()?;
        self.layout.validate()?;
        self.run.validate()?;
        let length = self.layout.track_length_m();
        self.irregularities.validate(length)?;
        self.observation.validate()?;

        let stretches = [self.layout.left_embankment_m, self.layout.right_embankment_m]
            .into_iter()
            .chain(self.layout.spans.iter().map(|s| s.length_m));
        let elements: f64 = stretches.map(|l| (l / self.run.element_length_m).ceil()).sum();
        if elements > MAX_ELEMENTS as f64 {
            return Err(ModelError::invalid(
                "run.element_length_m",
                self.run.element_length_m,
                format!(
                    "large enough for at most {MAX_ELEMENTS} elements on the {length} m track (it gives {elements:.0})"
                ),
            ));
        }
        if let Some(shortest) = self.layout.spans.iter().map(|s| s.length_m).reduce(f64::min)
            && self.run.element_length_m > shortest / MIN_ELEMENTS_PER_SPAN
        {
            return Err(ModelError::invalid(
                "run.element_length_m",
                self.run.element_length_m,
                format!(
                    "at most {} m, a {MIN_ELEMENTS_PER_SPAN:.0}th of the shortest span ({shortest} m): with fewer \
                     elements a span cannot bend in its first three modes, which the deck checks count",
                    shortest / MIN_ELEMENTS_PER_SPAN
                ),
            ));
        }
        let vehicle = RigidVehicle::from_case(self);
        let (start, end) = self.front_wheel_travel_m(&vehicle);
        if start >= end {
            return Err(ModelError::Inconsistent {
                what: TRAIN_FIT.into(),
                detail: format!(
                    "the train ({:.3} m between first and last wheel) with entry margin {} m and exit margin {} m \
                     does not fit on the {length} m track",
                    vehicle.wheelbase_m(),
                    self.run.entry_margin_m,
                    self.run.exit_margin_m
                ),
            });
        }
        if let Some(x) = self.observation.rail_point_m
            && !(0.0..=length).contains(&x)
        {
            return Err(ModelError::invalid("observation.rail_point_m", x, format!("on the track [0, {length}] m")));
        }
        if let Some(x) = self.observation.bridge_point_m
            && self.layout.span_at(x).is_none()
        {
            return Err(ModelError::invalid("observation.bridge_point_m", x, "on a bridge span"));
        }
        for (k, &x) in self.observation.extra_bridge_points_m.iter().enumerate() {
            if self.layout.span_at(x).is_none() {
                return Err(ModelError::invalid(
                    format!("observation.extra_bridge_points_m[{k}]"),
                    x,
                    "on a bridge span",
                ));
            }
        }

        let observed_end = self
            .layout
            .spans
            .len()
            .checked_sub(1)
            .map(|k| self.layout.span_extent_m(k).1)
            .unwrap_or(0.0)
            .max(self.rail_point_m())
            .max(self.bridge_points_m().into_iter().fold(0.0, f64::max));
        let a = self.run.acceleration_m_per_s2;
        if a < 0.0 {
            let v = self.run.speed_m_per_s;
            let front_at_stop = start + v * v / (2.0 * -a);
            let needed = observed_end + vehicle.wheelbase_m();
            if front_at_stop < end && front_at_stop < needed {
                return Err(ModelError::invalid(
                    "run.acceleration_m_per_s2",
                    a,
                    format!(
                        "at least {} m/s² (braking less): from {v} m/s it stops the train with its front wheel at \
                         {front_at_stop:.2} m, before its last wheel has left the bridge and observation points \
                         (front wheel at {needed:.2} m)",
                        crate::error::readable((-v * v / (2.0 * (needed.min(end) - start)) * 1e4).round() / 1e4)
                    ),
                ));
            }
        }
        let rear_at_end = end - vehicle.wheelbase_m();
        if rear_at_end < observed_end {
            return Err(ModelError::Inconsistent {
                what: "layout.right_embankment_m".into(),
                detail: format!(
                    "the run ends when the front wheel is {} m from the track end, but then the last wheel has not \
                     yet left the bridge and observation points (it is at {rear_at_end:.2} m, they end at \
                     {observed_end:.2} m): make the right embankment at least {:.2} m longer",
                    self.run.exit_margin_m,
                    observed_end - rear_at_end
                ),
            });
        }
        let steps = self.run.duration_s(end - start) / self.run.effective_time_step_s(end - start);
        if steps > super::run::MAX_STEPS as f64 {
            return Err(ModelError::invalid(
                "run.time_step_s",
                self.run.effective_time_step_s(end - start),
                format!(
                    "large enough that the run takes at most {} steps (it takes {steps:.0})",
                    super::run::MAX_STEPS
                ),
            ));
        }
        let mut warnings = vec![];
        let (window_from, window_to) = self.peak_window_front_m(&vehicle);
        if window_to < start || window_from > end {
            return Err(ModelError::Inconsistent {
                what: "run.entry_margin_m".into(),
                detail: format!(
                    "the peak window (front wheel from {window_from:.2} to {window_to:.2} m) and the run (front wheel \
                     from {start:.2} to {end:.2} m) do not meet: no peak could be taken; move the train's start \
                     (run.entry_margin_m) or the observation points"
                ),
            });
        }
        if self.observation.peak_window == PeakWindow::Passage && window_from < start {
            warnings.push(Warning::WindowOpensAtStart { window_from_m: window_from, start_m: start });
        }
        let dt = self.run.effective_time_step_s(end - start);
        let advance = self.run.max_speed_m_per_s(end - start) * dt / self.run.element_length_m;
        if advance > 1.0 {
            return Err(ModelError::invalid(
                "run.time_step_s",
                dt,
                format!(
                    "at most {:.3e} s: at {:.2} m/s the wheel would cross {advance:.2} elements of {} m per step and \
                     the contact would skip elements (or set run.max_advance_per_step)",
                    self.run.element_length_m / self.run.max_speed_m_per_s(end - start),
                    self.run.max_speed_m_per_s(end - start),
                    self.run.element_length_m
                ),
            ));
        }
        if advance > COARSE_STEP_ADVANCE && !self.run.integrator.is_dissipative() {
            warnings.push(Warning::CoarseStepUndamped { advance_per_element: advance });
        }
        let frequency_hz = self
            .layout
            .beams()
            .into_iter()
            .map(|b| acceleration_check_frequency_hz(&self.layout.spans[b]))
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

    /// Time step of the run (s).
    pub fn time_step_s(&self, vehicle: &RigidVehicle) -> f64 {
        let (start, end) = self.front_wheel_travel_m(vehicle);
        self.run.effective_time_step_s(end - start)
    }

    /// Front-wheel position at the start and at the end of the run (m along the track).
    pub fn front_wheel_travel_m(&self, vehicle: &RigidVehicle) -> (f64, f64) {
        let start = self.run.entry_margin_m + vehicle.wheelbase_m();
        let end = self.layout.track_length_m() - self.run.exit_margin_m;
        (start, end)
    }

    /// The front-wheel positions (m) between which the peaks are taken: the passage
    /// window of [`PeakWindow::Passage`] (over the bridge and the rail observation
    /// point), or the whole run.
    pub fn peak_window_front_m(&self, vehicle: &RigidVehicle) -> (f64, f64) {
        match self.observation.peak_window {
            PeakWindow::WholeRun => (f64::NEG_INFINITY, f64::INFINITY),
            PeakWindow::Passage => {
                let rail = self.rail_point_m();
                let (first, last) = match self.layout.spans.len() {
                    0 => (rail, rail),
                    // The rail observation point may lie on an embankment (a transition study).
                    n => (self.layout.span_extent_m(0).0.min(rail), self.layout.span_extent_m(n - 1).1.max(rail)),
                };
                let a = self.observation.approach_m;
                (first - a, last + a + vehicle.wheelbase_m())
            }
        }
    }

    /// Whether some vehicle of the train has a car body (is not moving forces).
    pub fn has_car_body(&self) -> bool {
        let single = std::slice::from_ref(&self.vehicle);
        let vehicles = if self.train.vehicles.is_empty() { single } else { &self.train.vehicles[..] };
        vehicles.iter().any(|v| !matches!(v, super::vehicle::Vehicle::MovingForces(_)))
    }

    /// The rail observation point with its default applied.
    pub fn rail_point_m(&self) -> f64 {
        self.observation.rail_point_m.unwrap_or(0.5 * self.layout.track_length_m())
    }

    /// The bridge observation point with its default applied; `None` without spans.
    pub fn bridge_point_m(&self) -> Option<f64> {
        self.observation.bridge_point_m.or_else(|| self.layout.default_bridge_point_m())
    }

    /// Every bridge observation point, the main one first; empty without spans.
    pub fn bridge_points_m(&self) -> Vec<f64> {
        self.bridge_point_m().into_iter().chain(self.observation.extra_bridge_points_m.iter().copied()).collect()
    }
}
