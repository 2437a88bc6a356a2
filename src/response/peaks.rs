//! Per-case signals reduced to their extremes as the run goes, and optional histories.
//!
//! Peak definitions (DESIGN.md section 3): displacement = largest downward value;
//! acceleration = largest absolute value; contact force = largest and smallest. Every
//! extreme is taken inside the case's peak window (`observation.peak_window`, the bridge
//! passage by default) and carries its time; the time in contact loss is counted over the
//! whole run, since a wheel in tension anywhere leaves the rigid-contact model behind.

use serde::{Deserialize, Serialize};

/// Largest and smallest value of a signal, with their times.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Extremes {
    #[serde(with = "super::json_float")]
    pub max: f64,
    #[serde(with = "super::json_float")]
    pub t_max_s: f64,
    #[serde(with = "super::json_float")]
    pub min: f64,
    #[serde(with = "super::json_float")]
    pub t_min_s: f64,
}

impl Default for Extremes {
    fn default() -> Self {
        Self { max: f64::NEG_INFINITY, t_max_s: f64::NAN, min: f64::INFINITY, t_min_s: f64::NAN }
    }
}

impl Extremes {
    pub fn update(&mut self, t_s: f64, value: f64) {
        if value > self.max {
            self.max = value;
            self.t_max_s = t_s;
        }
        if value < self.min {
            self.min = value;
            self.t_min_s = t_s;
        }
    }

    /// Largest absolute value and its time.
    pub fn abs_max(&self) -> (f64, f64) {
        if self.max.abs() >= self.min.abs() { (self.max.abs(), self.t_max_s) } else { (self.min.abs(), self.t_min_s) }
    }
}

/// Extremes of every signal of one case. Car-body signals are empty for moving forces
/// (no bodies), bridge signals empty without spans.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct CasePeaks {
    /// Car body (each vehicle's first body) vertical displacement (m) and acceleration
    /// (m/s²), per vehicle of the train, front to rear.
    pub car_body_disp: Vec<Extremes>,
    pub car_body_acc: Vec<Extremes>,
    /// Rail at the observation point.
    pub rail_disp: Extremes,
    pub rail_acc: Extremes,
    /// Bridge at each observation point (the main point first).
    pub bridge_disp: Vec<Extremes>,
    pub bridge_acc: Vec<Extremes>,
    /// Bridge acceleration in the band of the EN 1990 A2 deck check, at each observation
    /// point: of the bridge's modes up to the cut-off ([`crate::solve::deck_band::modal_band_weights`]),
    /// or low-passed ([`crate::signal`], [`crate::solve::deck_band::acceleration_band`]).
    #[serde(default)]
    pub bridge_acc_en: Vec<Extremes>,
    /// Static deflection at each bridge observation point under the train's static
    /// wheel loads where they are at each sample (the influence-line value).
    #[serde(default)]
    pub bridge_disp_static: Vec<Extremes>,
    /// Largest absolute rotation over the span ends (rad).
    #[serde(default)]
    pub bridge_end_rotation: Extremes,
    /// Contact force of each wheel, front to rear (N, on the rail, down).
    pub contact: Vec<Extremes>,
    /// Static load + suspension force of each wheel (N): the contact force without the
    /// wheelset inertia.
    pub wheel_load: Vec<Extremes>,
    /// Static load of each wheel (N).
    pub static_wheel_load_n: Vec<f64>,
    /// Front wheel of the front bogie and rear wheel of the rear bogie of each vehicle.
    pub front_wheels: Vec<usize>,
    pub rear_wheels: Vec<usize>,
    /// Total time during which some wheel's contact force was below zero (s), over the
    /// whole run: past the first instant of tension the rigid-contact model no longer
    /// holds.
    #[serde(default, with = "super::json_float")]
    pub contact_loss_s: f64,
    /// Where contact was first lost.
    #[serde(default)]
    pub first_contact_loss: Option<ContactLoss>,
    /// Whether the contact law lets go (Hertz): then contact loss is a wheel off the rail,
    /// within the model, not tension outside it.
    #[serde(default)]
    pub contact_lets_go: bool,
    /// Largest contact force within [`IMPACT_WINDOW_S`] after a wheel landed back on the
    /// rail (N), over the whole run; NaN if no wheel left it.
    #[serde(default = "nan", with = "super::json_float")]
    pub contact_impact_max_n: f64,
    #[serde(default = "nan", with = "super::json_float")]
    pub contact_impact_t_s: f64,
    /// Times of the first and the last sample inside the peak window (s); NaN if no
    /// sample fell inside.
    #[serde(default = "nan", with = "super::json_float")]
    pub window_start_s: f64,
    #[serde(default = "nan", with = "super::json_float")]
    pub window_end_s: f64,
    /// The largest share of the energy passing through the system that the solution made
    /// up beyond what gravity, the moving contact and the irregularities put in and the
    /// dampers took out (see `solve::simulation::energy`); NaN when not measured.
    #[serde(default = "nan", with = "super::json_float")]
    pub energy_balance_error: f64,
    /// When it was reached (s): NaN where the balance never erred upwards.
    #[serde(default = "nan", with = "super::json_float")]
    pub energy_balance_error_t_s: f64,
    /// The wheels are moving forces: their contact forces are their static loads, and the
    /// contact columns are left empty.
    #[serde(default)]
    pub wheels_are_forces: bool,
}

/// How a row's `message` begins to say that a wheel went into tension under rigid
/// contact (`vtb check` finds such rows by it).
pub const RIGID_CONTACT_LOSS: &str = "contact lost";

fn nan() -> f64 {
    f64::NAN
}

/// The first instant a wheel's contact force went below zero.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct ContactLoss {
    /// Time (s), interpolated between the two samples around the zero crossing.
    #[serde(with = "super::json_float")]
    pub t_s: f64,
    /// Position of that wheel along the track (m).
    #[serde(with = "super::json_float")]
    pub x_m: f64,
    /// Which wheel, 0 = the front wheel of the train.
    pub wheel: usize,
}

/// Where the signals of a case come from: the train's layout.
#[derive(Debug, Clone, PartialEq)]
pub struct RecorderPlan {
    pub n_wheels: usize,
    pub n_car_bodies: usize,
    /// Number of bridge observation points (0 without spans).
    pub n_bridge_points: usize,
    pub static_wheel_load_n: Vec<f64>,
    pub front_wheels: Vec<usize>,
    pub rear_wheels: Vec<usize>,
    /// Each wheel's position ahead of the front wheel (m, <= 0), front to rear.
    pub wheel_offsets_m: Vec<f64>,
    /// Front-wheel positions between which peaks are taken (m), see
    /// [`crate::model::Case::peak_window_front_m`].
    pub window_front_m: (f64, f64),
    /// The EN 1990 A2 band of the beam under each bridge observation point.
    pub bridge_bands: Vec<crate::signal::Band>,
    /// Time between samples (s).
    pub time_step_s: f64,
    /// The contact law lets go (the samples carry the wheels' compressions).
    pub contact_lets_go: bool,
    /// The wheels are moving forces, not vehicles.
    pub wheels_are_forces: bool,
    /// The samples carry the modal EN-band acceleration ([`Sample::bridge_en`]): no
    /// history is kept to filter.
    pub modal_en_band: bool,
}

/// How long after a landing the contact force counts as the landing impact (s).
pub const IMPACT_WINDOW_S: f64 = 0.020;

impl CasePeaks {
    fn new(layout: &RecorderPlan) -> Self {
        Self {
            car_body_disp: vec![Extremes::default(); layout.n_car_bodies],
            car_body_acc: vec![Extremes::default(); layout.n_car_bodies],
            rail_disp: Extremes::default(),
            rail_acc: Extremes::default(),
            bridge_disp: vec![Extremes::default(); layout.n_bridge_points],
            bridge_acc: vec![Extremes::default(); layout.n_bridge_points],
            bridge_acc_en: vec![Extremes::default(); layout.n_bridge_points],
            bridge_disp_static: vec![Extremes::default(); layout.n_bridge_points],
            bridge_end_rotation: Extremes::default(),
            contact: vec![Extremes::default(); layout.n_wheels],
            wheel_load: vec![Extremes::default(); layout.n_wheels],
            static_wheel_load_n: layout.static_wheel_load_n.clone(),
            front_wheels: layout.front_wheels.clone(),
            rear_wheels: layout.rear_wheels.clone(),
            contact_loss_s: 0.0,
            first_contact_loss: None,
            contact_lets_go: layout.contact_lets_go,
            contact_impact_max_n: f64::NAN,
            contact_impact_t_s: f64::NAN,
            window_start_s: f64::NAN,
            window_end_s: f64::NAN,
            energy_balance_error: f64::NAN,
            energy_balance_error_t_s: f64::NAN,
            wheels_are_forces: layout.wheels_are_forces,
        }
    }

    /// `value` for a train of vehicles; NaN (an empty cell) for moving forces, whose
    /// contact forces are their axle loads by definition.
    pub fn of_vehicles(&self, value: f64) -> f64 {
        if self.wheels_are_forces { f64::NAN } else { value }
    }

    /// The extremes of several signals taken together.
    fn joined(all: &[Extremes], which: &[usize]) -> Extremes {
        let mut e = Extremes::default();
        for &k in which {
            e.update(all[k].t_max_s, all[k].max);
            e.update(all[k].t_min_s, all[k].min);
        }
        e
    }

    /// The extremes of all of `signals` together; `None` if there are none.
    fn all_of(signals: &[Extremes]) -> Option<Extremes> {
        (!signals.is_empty()).then(|| Self::joined(signals, &(0..signals.len()).collect::<Vec<_>>()))
    }

    /// Car-body displacement extremes over the train (the worst vehicle).
    pub fn car_body_disp_train(&self) -> Option<Extremes> {
        Self::all_of(&self.car_body_disp)
    }

    pub fn car_body_acc_train(&self) -> Option<Extremes> {
        Self::all_of(&self.car_body_acc)
    }

    /// Largest downward car-body displacement over the train (mm).
    pub fn car_body_disp_mm(&self) -> f64 {
        self.car_body_disp_train().map_or(f64::NAN, |e| e.max * 1e3)
    }
    /// Largest car-body acceleration over the train (m/s²).
    pub fn car_body_acc_ms2(&self) -> f64 {
        self.car_body_acc_train().map_or(f64::NAN, |e| e.abs_max().0)
    }
    pub fn rail_disp_mm(&self) -> f64 {
        self.rail_disp.max * 1e3
    }
    pub fn rail_acc_ms2(&self) -> f64 {
        self.rail_acc.abs_max().0
    }
    /// Largest downward bridge displacement over the observation points (mm).
    pub fn bridge_disp_mm(&self) -> f64 {
        self.bridge_disp_all().map_or(f64::NAN, |e| e.max * 1e3)
    }
    /// Largest bridge acceleration over the observation points (m/s²).
    pub fn bridge_acc_ms2(&self) -> f64 {
        self.bridge_acc_all().map_or(f64::NAN, |e| e.abs_max().0)
    }
    /// Bridge displacement extremes over the observation points (the worst point).
    pub fn bridge_disp_all(&self) -> Option<Extremes> {
        Self::all_of(&self.bridge_disp)
    }
    pub fn bridge_acc_all(&self) -> Option<Extremes> {
        Self::all_of(&self.bridge_acc)
    }
    /// Front wheel of the front bogie (of every vehicle of a train, taken together).
    pub fn contact_front(&self) -> Extremes {
        Self::joined(&self.contact, &self.front_wheels)
    }
    /// Rear wheel of the rear bogie (of every vehicle, taken together).
    pub fn contact_rear(&self) -> Extremes {
        Self::joined(&self.contact, &self.rear_wheels)
    }
    /// The contact extremes of vehicle `k`'s wheels, front to rear; `None` past the train.
    pub fn vehicle_contact(&self, k: usize) -> Option<&[Extremes]> {
        let (a, b) = (*self.front_wheels.get(k)?, *self.rear_wheels.get(k)?);
        self.contact.get(a..=b)
    }
    pub fn wheel_load_front(&self) -> Extremes {
        Self::joined(&self.wheel_load, &self.front_wheels)
    }
    /// Largest EN-band bridge acceleration over the observation points (m/s²).
    pub fn bridge_acc_en_ms2(&self) -> f64 {
        self.bridge_acc_en_all().map_or(f64::NAN, |e| e.abs_max().0)
    }
    pub fn bridge_acc_en_all(&self) -> Option<Extremes> {
        Self::all_of(&self.bridge_acc_en)
    }
    pub fn bridge_disp_static_all(&self) -> Option<Extremes> {
        Self::all_of(&self.bridge_disp_static)
    }
    /// Largest downward static deflection over the observation points (mm).
    pub fn bridge_disp_static_mm(&self) -> f64 {
        self.bridge_disp_static_all().map_or(f64::NAN, |e| e.max * 1e3)
    }
    /// Dynamic amplification `1 + φ'_dyn = max y_dyn / max y_stat` (EN 1991-2 6.4.6.5),
    /// of the largest downward deflections over the observation points.
    pub fn bridge_daf(&self) -> f64 {
        self.bridge_disp_mm() / self.bridge_disp_static_mm()
    }
    /// What a row says when a wheel went into tension: where and when, and that what
    /// follows is outside the rigid-contact model. Under a law that lets go: where the
    /// wheel first left the rail, and the landing impact.
    pub fn contact_loss_note(&self) -> Option<String> {
        let l = self.first_contact_loss?;
        if self.contact_lets_go {
            return Some(format!(
                "wheel {} left the rail at t = {:.4} s, x = {:.3} m; wheels off the rail for {:.4} s in all; largest \
                 force within {} ms of a landing {:.1} kN",
                l.wheel,
                l.t_s,
                l.x_m,
                self.contact_loss_s,
                IMPACT_WINDOW_S * 1e3,
                self.contact_impact_max_n / 1e3
            ));
        }
        Some(format!(
            "{RIGID_CONTACT_LOSS} (wheel {} in tension) at t = {:.4} s, x = {:.3} m, {:.4} s in all: the rigid-contact \
             model does not hold from there on, and the later peaks are outside its validity",
            l.wheel, l.t_s, l.x_m, self.contact_loss_s
        ))
    }

    /// `(P₀ - P_min) / P₀` of the worst wheel, and the time of that minimum.
    fn worst_unloading(&self) -> (f64, f64) {
        self.contact
            .iter()
            .zip(&self.static_wheel_load_n)
            .map(|(e, p0)| ((p0 - e.min) / p0, e.t_min_s))
            .fold((f64::NEG_INFINITY, f64::NAN), |a, b| if b.0 > a.0 { b } else { a })
    }
    /// `(P₀ - P_min) / P₀`, worst wheel.
    pub fn unloading_ratio(&self) -> f64 {
        self.worst_unloading().0
    }
    /// Time of the worst wheel's smallest contact force (s).
    pub fn unloading_ratio_t_s(&self) -> f64 {
        self.worst_unloading().1
    }
}

/// The values of every signal at one instant.
#[derive(Debug, Clone, Copy)]
pub struct Sample<'a> {
    pub t_s: f64,
    pub front_wheel_m: f64,
    /// (displacement, acceleration) of each vehicle's car body.
    pub car_body: &'a [(f64, f64)],
    pub rail: (f64, f64),
    /// (displacement, acceleration) at each bridge observation point.
    pub bridge: &'a [(f64, f64)],
    /// The EN-band acceleration at each bridge observation point from the bridge's
    /// modes (`observation.en_band = "modal"`); `None` when it is filtered at the end.
    pub bridge_en: Option<&'a [f64]>,
    /// Static deflection at each bridge observation point under the static wheel loads.
    pub bridge_static: &'a [f64],
    /// Largest absolute rotation over the span ends (rad); 0 without spans.
    pub bearing_rotation_rad: f64,
    pub contact_n: &'a [f64],
    pub wheel_load_n: &'a [f64],
    /// Under a contact law that lets go: each wheel's displacement and compression (m);
    /// a wheel is off the rail while its compression is <= 0.
    pub wheels: Option<WheelSample<'a>>,
}

/// The wheels of a sample under a contact law that lets go.
#[derive(Debug, Clone, Copy)]
pub struct WheelSample<'a> {
    pub displacement_m: &'a [f64],
    pub compression_m: &'a [f64],
}

/// Reduces a case's samples to its [`CasePeaks`] as the run goes: the extremes inside
/// the peak window, the time in contact loss over the whole run, and, at the end, the
/// EN-band bridge acceleration (which needs the whole history to filter).
pub struct PeakRecorder {
    peaks: CasePeaks,
    layout: RecorderPlan,
    /// Time, front-wheel position and contact forces of the previous sample.
    previous: Option<(f64, f64)>,
    previous_contact_n: Vec<f64>,
    /// When each wheel last landed on the rail (s), under a law that lets go.
    landed_s: Vec<f64>,
    /// Bridge acceleration at each point, every sample of the run.
    bridge_acc_ms2: Vec<Vec<f64>>,
    in_window: Vec<bool>,
    times_s: Vec<f64>,
}

impl PeakRecorder {
    pub fn new(layout: RecorderPlan) -> Self {
        Self {
            peaks: CasePeaks::new(&layout),
            previous: None,
            previous_contact_n: vec![0.0; layout.n_wheels],
            landed_s: vec![f64::NEG_INFINITY; layout.n_wheels],
            bridge_acc_ms2: vec![vec![]; layout.n_bridge_points],
            in_window: vec![],
            times_s: vec![],
            layout,
        }
    }

    pub fn record(&mut self, s: &Sample) {
        self.landing_impact(s);
        self.contact_loss(s);
        let (from, to) = self.layout.window_front_m;
        let inside = s.front_wheel_m >= from && s.front_wheel_m <= to;
        if s.bridge_en.is_none() {
            for (h, &(_, a)) in self.bridge_acc_ms2.iter_mut().zip(s.bridge) {
                h.push(a);
            }
            self.in_window.push(inside);
            self.times_s.push(s.t_s);
        }
        if inside {
            if self.peaks.window_start_s.is_nan() {
                self.peaks.window_start_s = s.t_s;
            }
            self.peaks.window_end_s = s.t_s;
            self.peaks.record(s);
            for (e, &a) in self.peaks.bridge_acc_en.iter_mut().zip(s.bridge_en.unwrap_or(&[])) {
                e.update(s.t_s, a);
            }
        }
    }

    /// Under a law that lets go: notes each landing (a compression turning positive) and
    /// takes the largest force in the window after it.
    fn landing_impact(&mut self, s: &Sample) {
        let Some(w) = s.wheels else { return };
        for (j, (&c1, &p)) in w.compression_m.iter().zip(s.contact_n).enumerate() {
            let c0 = self.previous_contact_n[j];
            if self.previous.is_some() && c0 <= 0.0 && c1 > 0.0 {
                self.landed_s[j] = s.t_s;
            }
            if s.t_s - self.landed_s[j] <= IMPACT_WINDOW_S + 1e-12 {
                let peaks = &mut self.peaks;
                if peaks.contact_impact_max_n.is_nan() || p > peaks.contact_impact_max_n {
                    peaks.contact_impact_max_n = p;
                    peaks.contact_impact_t_s = s.t_s;
                }
            }
        }
    }

    /// Adds the time between the previous sample and this one during which some wheel
    /// was in tension (rigid contact) or off the rail (a law that lets go: compression
    /// <= 0), each taken as linear between the samples.
    fn contact_loss(&mut self, s: &Sample) {
        let margin = s.wheels.map_or(s.contact_n, |w| w.compression_m);
        let off = |m: f64| if s.wheels.is_some() { m <= 0.0 } else { m < 0.0 };
        let first = match self.previous {
            None => margin.iter().position(|&p| off(p)).map(|j| (s.t_s, s.front_wheel_m, j)),
            Some((t0, x0)) => {
                let dt = s.t_s - t0;
                // Each wheel's tension is a stretch at the start of the interval, at its
                // end, or all of it (forces linear between samples): the union is the
                // longest start stretch plus the longest end stretch, at most all of it.
                let (mut head, mut tail): (f64, f64) = (0.0, 0.0);
                let mut earliest: Option<(f64, usize)> = None;
                for (j, (&p0, &p1)) in self.previous_contact_n.iter().zip(margin).enumerate() {
                    let start = match (off(p0), off(p1)) {
                        (false, false) => continue,
                        (true, true) => {
                            head = 1.0;
                            0.0
                        }
                        (true, false) => {
                            head = head.max(p0 / (p0 - p1));
                            0.0
                        }
                        (false, true) => {
                            let zero = p0 / (p0 - p1);
                            tail = tail.max(1.0 - zero);
                            zero
                        }
                    };
                    if earliest.is_none_or(|(e, _)| start < e) {
                        earliest = Some((start, j));
                    }
                }
                let longest = (head + tail).min(1.0);
                self.peaks.contact_loss_s += longest * dt;
                earliest.map(|(f, j)| (t0 + f * dt, x0 + f * (s.front_wheel_m - x0), j))
            }
        };
        if self.peaks.first_contact_loss.is_none()
            && let Some((t_s, front_m, wheel)) = first
        {
            let x_m = front_m + self.layout.wheel_offsets_m.get(wheel).copied().unwrap_or(0.0);
            self.peaks.first_contact_loss = Some(ContactLoss { t_s, x_m, wheel });
        }
        self.previous = Some((s.t_s, s.front_wheel_m));
        self.previous_contact_n.copy_from_slice(margin);
    }

    /// The peaks, with the EN-band bridge acceleration filtered from the whole history
    /// and its extremes taken inside the window.
    pub fn finish(mut self) -> CasePeaks {
        if self.layout.modal_en_band {
            return self.peaks;
        }
        for ((history, band), extremes) in
            self.bridge_acc_ms2.iter().zip(&self.layout.bridge_bands).zip(&mut self.peaks.bridge_acc_en)
        {
            let filtered = crate::signal::low_pass_zero_phase(history, self.layout.time_step_s, *band);
            for ((&a, &t), &inside) in filtered.iter().zip(&self.times_s).zip(&self.in_window) {
                if inside {
                    extremes.update(t, a);
                }
            }
        }
        self.peaks
    }
}

impl CasePeaks {
    /// Takes one sample into the extremes.
    fn record(&mut self, s: &Sample) {
        for ((&(d, a), ed), ea) in s.car_body.iter().zip(&mut self.car_body_disp).zip(&mut self.car_body_acc) {
            ed.update(s.t_s, d);
            ea.update(s.t_s, a);
        }
        self.rail_disp.update(s.t_s, s.rail.0);
        self.rail_acc.update(s.t_s, s.rail.1);
        for ((&(d, a), ed), ea) in s.bridge.iter().zip(&mut self.bridge_disp).zip(&mut self.bridge_acc) {
            ed.update(s.t_s, d);
            ea.update(s.t_s, a);
        }
        for (e, &d) in self.bridge_disp_static.iter_mut().zip(s.bridge_static) {
            e.update(s.t_s, d);
        }
        if !s.bridge.is_empty() {
            self.bridge_end_rotation.update(s.t_s, s.bearing_rotation_rad);
        }
        for (e, &p) in self.contact.iter_mut().zip(s.contact_n) {
            e.update(s.t_s, p);
        }
        for (e, &p) in self.wheel_load.iter_mut().zip(s.wheel_load_n) {
            e.update(s.t_s, p);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn recorder(n_wheels: usize) -> PeakRecorder {
        PeakRecorder::new(RecorderPlan {
            n_wheels,
            n_car_bodies: 0,
            n_bridge_points: 0,
            static_wheel_load_n: vec![1.0; n_wheels],
            front_wheels: vec![0],
            rear_wheels: vec![n_wheels - 1],
            wheel_offsets_m: (0..n_wheels).map(|j| -(j as f64)).collect(),
            window_front_m: (f64::NEG_INFINITY, f64::INFINITY),
            bridge_bands: vec![],
            time_step_s: 1.0,
            contact_lets_go: false,
            wheels_are_forces: false,
            modal_en_band: false,
        })
    }

    fn sample(t: f64, contact: &[f64]) -> Sample<'_> {
        Sample {
            t_s: t,
            front_wheel_m: 10.0 * t,
            car_body: &[],
            rail: (0.0, 0.0),
            bridge: &[],
            bridge_en: None,
            bridge_static: &[],
            bearing_rotation_rad: 0.0,
            contact_n: contact,
            wheel_load_n: contact,
            wheels: None,
        }
    }

    #[test]
    fn contact_loss_is_the_union_over_wheels_of_the_time_in_tension() {
        // Wheel 0 goes from -1 to +1 (in tension for the first half), wheel 1 from +1 to
        // -1 (the second half): together the whole second, and it starts at t = 0.
        let mut r = recorder(2);
        r.record(&sample(0.0, &[1.0, 1.0]));
        r.record(&sample(1.0, &[-1.0, 1.0]));
        r.record(&sample(2.0, &[1.0, -1.0]));
        let p = r.finish();
        // 0.5 s (wheel 0, 0.5-1.0) + 1 s (wheel 0 until 1.5 s, wheel 1 from 1.5 s).
        assert!((p.contact_loss_s - 1.5).abs() < 1e-12, "{}", p.contact_loss_s);
        let first = p.first_contact_loss.unwrap();
        assert_eq!(first.wheel, 0);
        assert!((first.t_s - 0.5).abs() < 1e-12 && (first.x_m - 5.0).abs() < 1e-12, "{first:?}");
        // One wheel in tension for a quarter of a step.
        let mut r = recorder(1);
        r.record(&sample(0.0, &[3.0]));
        r.record(&sample(1.0, &[-1.0]));
        assert!((r.finish().contact_loss_s - 0.25).abs() < 1e-12);
    }
}
