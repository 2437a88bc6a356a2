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
    /// The second, finer solution of a verified case (`run.verify`); `None` for a case
    /// solved once.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub verification: Option<super::Verification>,
}

/// How a row's `message` begins to say that a wheel went into tension under rigid
/// contact (`vtb check` finds such rows by it).
pub const RIGID_CONTACT_LOSS: &str = "contact lost";

/// How long after a landing the contact force counts as the landing impact (s).
pub const IMPACT_WINDOW_S: f64 = 0.020;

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

impl CasePeaks {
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
