//! A train: vehicles in a row.
//!
//! ```text
//!   <- travel    [ vehicle 0 ]  gap  [ vehicle 1 ]  gap  [ vehicle 2 ]
//!               O  O     O  O       O  O     O  O       O  O     O  O
//!               ^ front wheel    |<->| coupling_distance_m: last wheel of one vehicle to
//!                                      the first wheel of the next
//! ```
//! (drawn with the front on the left here only; positions along the track grow with
//! travel.)

use super::hslm::Hslm;
use super::vehicle::{MovingForces, Vehicle};
use crate::model::error::{ModelError, ParamPath, require_non_negative, require_positive};
use serde::{Deserialize, Serialize};

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Train {
    /// Number of identical vehicles (copies of the case's `vehicle`), >= 1. Ignored when
    /// `vehicles` is given.
    #[serde(default = "one")]
    pub count: usize,
    /// Distance from the last wheel of one vehicle to the first wheel of the next (m), >= 0.
    #[serde(default)]
    pub coupling_distance_m: f64,
    /// Different vehicles, front to rear; when given, the case's `vehicle` and `count` are
    /// not used.
    #[serde(default)]
    pub vehicles: Vec<Vehicle>,
    /// An HSLM-A train of EN 1991-2 Annex E (`"A1"` to `"A10"`) as moving axle loads; when
    /// given, it is the train, and `vehicle`, `count` and `vehicles` are not used.
    #[serde(default)]
    pub hslm: Option<Hslm>,
    /// A train given as its axle loads (e.g. a real train of EN 1991-2 Annex D), carried
    /// as moving forces; when given, it is the train.
    #[serde(default)]
    pub axles: Vec<Axle>,
}

/// One axle of a train given by its axle loads.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Axle {
    /// Position along the train (m), increasing from the front axle to the rear; only the
    /// distances between axles matter.
    pub position_m: f64,
    /// Axle load (kN), > 0.
    pub load_kn: f64,
}

fn one() -> usize {
    1
}

impl Default for Train {
    fn default() -> Self {
        Self { count: 1, coupling_distance_m: 0.0, vehicles: vec![], hslm: None, axles: vec![] }
    }
}

/// Largest train accepted.
pub const MAX_VEHICLES: usize = 100;

/// Most axles a train given by its axle loads may have: ten times the longest passenger
/// train of EN 1991-2 Annex D (about 100 axles), room for a long freight train; a longer
/// list is surely not one train (200,000 axles ran for minutes at gigabytes).
pub const MAX_AXLES: usize = 1000;

impl Train {
    /// The vehicles front to rear, given the case's single `vehicle`; an HSLM train is one
    /// vehicle of moving forces.
    pub fn vehicles(&self, single: &Vehicle) -> Vec<Vehicle> {
        if let Some(h) = self.hslm {
            let positions_behind_front_m = h.axle_positions_m();
            let loads_n = vec![h.axle_load_n(); positions_behind_front_m.len()];
            return vec![Vehicle::MovingForces(MovingForces { loads_n, positions_behind_front_m })];
        }
        if let Some(first) = self.axles.first() {
            let positions_behind_front_m = self.axles.iter().map(|a| a.position_m - first.position_m).collect();
            let loads_n = self.axles.iter().map(|a| a.load_kn * 1e3).collect();
            return vec![Vehicle::MovingForces(MovingForces { loads_n, positions_behind_front_m })];
        }
        if self.vehicles.is_empty() { vec![single.clone(); self.count] } else { self.vehicles.clone() }
    }

    pub(crate) fn validate(&self) -> Result<(), ModelError> {
        self.validate_axles()?;
        if let Some(h) = self.hslm
            && (self.count != 1 || !self.vehicles.is_empty() || self.coupling_distance_m != 0.0)
        {
            let (what, value) = if self.count != 1 {
                ("train.count", self.count as f64)
            } else if !self.vehicles.is_empty() {
                ("train.vehicles", self.vehicles.len() as f64)
            } else {
                ("train.coupling_distance_m", self.coupling_distance_m)
            };
            return Err(ModelError::invalid(
                ParamPath::parse(what),
                value,
                format!("left out when train.hslm = \"{h:?}\" is the train: it would be ignored"),
            ));
        }
        if !(1..=MAX_VEHICLES).contains(&self.count) {
            return Err(ModelError::invalid(
                ParamPath::parse("train.count"),
                self.count as f64,
                format!("between 1 and {MAX_VEHICLES}"),
            ));
        }
        if !self.vehicles.is_empty() && self.count != 1 {
            return Err(ModelError::invalid(
                ParamPath::parse("train.count"),
                self.count as f64,
                format!(
                    "left out (or 1) when train.vehicles lists the train's {} vehicles: the count would be ignored",
                    self.vehicles.len()
                ),
            ));
        }
        if self.vehicles.len() > MAX_VEHICLES {
            return Err(ModelError::invalid(
                ParamPath::parse("train.vehicles"),
                self.vehicles.len() as f64,
                format!("at most {MAX_VEHICLES} vehicles"),
            ));
        }
        for (k, v) in self.vehicles.iter().enumerate() {
            v.validate(&ParamPath::root("train").key("vehicles").index(k))?;
        }
        require_non_negative(ParamPath::parse("train.coupling_distance_m"), self.coupling_distance_m)
    }

    /// An axle-load train: increasing positions, positive loads, and nothing else that
    /// would also say what the train is.
    fn validate_axles(&self) -> Result<(), ModelError> {
        if self.axles.is_empty() {
            return Ok(());
        }
        let axles = ParamPath::parse("train.axles");
        if self.axles.len() > MAX_AXLES {
            return Err(ModelError::invalid(
                axles,
                self.axles.len() as f64,
                format!("at most {MAX_AXLES} axles: a longer list is not one train"),
            ));
        }
        if self.hslm.is_some() || !self.vehicles.is_empty() || self.count != 1 || self.coupling_distance_m != 0.0 {
            let other = if self.hslm.is_some() {
                "train.hslm"
            } else if !self.vehicles.is_empty() {
                "train.vehicles"
            } else if self.count != 1 {
                "train.count"
            } else {
                "train.coupling_distance_m"
            };
            return Err(ModelError::inconsistent(
                axles,
                format!("the axle loads are the train: leave {other} out, it would be ignored"),
            ));
        }
        for (k, a) in self.axles.iter().enumerate() {
            require_positive(axles.index(k).key("load_kn"), a.load_kn)?;
            let previous = if k == 0 { f64::NEG_INFINITY } else { self.axles[k - 1].position_m };
            if !(a.position_m.is_finite() && a.position_m >= previous) {
                return Err(ModelError::invalid(
                    axles.index(k).key("position_m"),
                    a.position_m,
                    format!("finite and at least the previous axle's {previous} m (front to rear)"),
                ));
            }
        }
        Ok(())
    }
}
