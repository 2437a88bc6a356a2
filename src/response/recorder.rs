//! The extremes of a case's signals taken as the run goes: what a case's signals are
//! ([`RecorderPlan`]), one instant of them ([`Sample`]), and the recorder that reduces the
//! samples to a case's [`CasePeaks`] inside its peak window, with the contact losses and
//! landing impacts counted over the whole run.

use super::peaks::{CasePeaks, ContactLoss, Extremes, IMPACT_WINDOW_S};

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

impl CasePeaks {
    /// No extremes yet, for the signals of `layout`.
    pub(super) fn new(layout: &RecorderPlan) -> Self {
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
            verification: None,
        }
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
