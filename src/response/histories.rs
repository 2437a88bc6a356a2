//! Full time histories of a case's signals, kept when asked (`vtb simulate`).

use super::recorder::Sample;
use serde::{Deserialize, Serialize};

/// Full time histories of one case, kept only when asked.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct Histories {
    pub time_s: Vec<f64>,
    /// Per vehicle, front to rear.
    pub car_body_disp_m: Vec<Vec<f64>>,
    pub car_body_acc_ms2: Vec<Vec<f64>>,
    pub rail_disp_m: Vec<f64>,
    pub rail_acc_ms2: Vec<f64>,
    /// Per bridge observation point.
    pub bridge_disp_m: Vec<Vec<f64>>,
    pub bridge_acc_ms2: Vec<Vec<f64>>,
    /// Per wheel, front to rear.
    pub contact_n: Vec<Vec<f64>>,
    pub wheel_load_n: Vec<Vec<f64>>,
    /// Position of the front wheel (m).
    pub front_wheel_m: Vec<f64>,
    /// Per wheel, under a contact law that lets go (empty otherwise): displacement from
    /// its rigid-rail static position and compression (m).
    #[serde(default)]
    pub wheel_disp_m: Vec<Vec<f64>>,
    #[serde(default)]
    pub compression_m: Vec<Vec<f64>>,
}

impl Histories {
    pub fn with_capacity(n: usize, n_wheels: usize, n_car_bodies: usize, n_bridge_points: usize) -> Self {
        let v = || Vec::with_capacity(n);
        Self {
            time_s: v(),
            car_body_disp_m: (0..n_car_bodies).map(|_| v()).collect(),
            car_body_acc_ms2: (0..n_car_bodies).map(|_| v()).collect(),
            rail_disp_m: v(),
            rail_acc_ms2: v(),
            bridge_disp_m: (0..n_bridge_points).map(|_| v()).collect(),
            bridge_acc_ms2: (0..n_bridge_points).map(|_| v()).collect(),
            contact_n: (0..n_wheels).map(|_| v()).collect(),
            wheel_load_n: (0..n_wheels).map(|_| v()).collect(),
            front_wheel_m: v(),
            wheel_disp_m: vec![],
            compression_m: vec![],
        }
    }

    pub fn record(&mut self, s: &Sample) {
        self.time_s.push(s.t_s);
        self.front_wheel_m.push(s.front_wheel_m);
        for ((&(d, a), hd), ha) in s.car_body.iter().zip(&mut self.car_body_disp_m).zip(&mut self.car_body_acc_ms2) {
            hd.push(d);
            ha.push(a);
        }
        self.rail_disp_m.push(s.rail.0);
        self.rail_acc_ms2.push(s.rail.1);
        for ((&(d, a), hd), ha) in s.bridge.iter().zip(&mut self.bridge_disp_m).zip(&mut self.bridge_acc_ms2) {
            hd.push(d);
            ha.push(a);
        }
        for (h, &p) in self.contact_n.iter_mut().zip(s.contact_n) {
            h.push(p);
        }
        for (h, &p) in self.wheel_load_n.iter_mut().zip(s.wheel_load_n) {
            h.push(p);
        }
        if let Some(w) = s.wheels {
            if self.wheel_disp_m.is_empty() {
                self.wheel_disp_m = vec![Vec::with_capacity(self.time_s.capacity()); w.displacement_m.len()];
                self.compression_m = vec![Vec::with_capacity(self.time_s.capacity()); w.compression_m.len()];
            }
            for (h, &x) in self.wheel_disp_m.iter_mut().zip(w.displacement_m) {
                h.push(x);
            }
            for (h, &x) in self.compression_m.iter_mut().zip(w.compression_m) {
                h.push(x);
            }
        }
    }
}
