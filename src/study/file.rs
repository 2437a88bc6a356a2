//! The study file format (TOML), as read.
//!
//! ```toml
//! name = "speed-sweep"                 # optional, default: the file name
//! description = "..."
//! allow_unphysical = false             # true lifts the plausible ranges of the inputs
//!
//! [base]                               # the built-in preset, with overrides
//! preset = "paper"
//! run.element_length_m = 0.25          # any model parameter, by its path
//! layout.spans = [{ length_m = 20.0, damping_ratio = 0.01, section = { ... } }]
//!
//! [[case]]                             # explicit cases (optional)
//! name = "type2"
//! irregularity = "dip"
//!
//! [[axis]]                             # axes, expanded as a cartesian product
//! name = "speed_kmh"
//! range = { start = 100, stop = 300, step = 10 }
//!
//! [[axis]]
//! name = "vehicle.car_body_mass_kg"
//! values = [40000, 45000]
//!
//! [[bound]]                            # checks on the peak columns
//! column = "bridge_acc_ms2"
//! max = 3.5
//! max_change = 0.02                    # and converged to 2 % (needs run.verify)
//! clause = "EN 1990 A2, A2.4.4.2.1, ballasted track"
//! ```

use serde::{Deserialize, Serialize};

#[derive(Debug, Clone, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct StudyFile {
    pub name: Option<String>,
    pub description: Option<String>,
    /// Lift the plausible ranges of the physical inputs ([`crate::model::ranges`]), for
    /// research use.
    #[serde(default, skip_serializing_if = "std::ops::Not::not")]
    pub allow_unphysical: bool,
    /// `preset = "..."` plus overrides of any model parameter.
    #[serde(default)]
    pub base: toml::Table,
    #[serde(default, rename = "case")]
    pub cases: Vec<toml::Table>,
    #[serde(default, rename = "axis")]
    pub axes: Vec<AxisDef>,
    #[serde(default, rename = "bound")]
    pub bounds: Vec<Bound>,
    /// The random profile of the cases whose irregularity is random.
    pub random: Option<RandomDef>,
}

/// `[random]`: the spectrum, band and seed of the random profiles, and the shorthand
/// `samples = N` for an axis `sample` over 0..N-1.
#[derive(Debug, Clone, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct RandomDef {
    pub spectrum: crate::model::random_track::Spectrum,
    pub wavelength_m: Option<[f64; 2]>,
    #[serde(default)]
    pub seed: u64,
    pub samples: Option<u64>,
    pub ramp_m: Option<f64>,
}

#[derive(Debug, Clone, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct AxisDef {
    pub name: String,
    pub values: Option<Vec<toml::Value>>,
    pub range: Option<RangeDef>,
    /// The speeds of an EN 1991-2 dynamic analysis (`speed_kmh` only).
    pub en1991: Option<En1991SpeedsDef>,
}

/// `en1991 = { line_speed_kmh = 300 }`: see `study::en_speeds`.
#[derive(Debug, Clone, Copy, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct En1991SpeedsDef {
    pub line_speed_kmh: f64,
}

/// `start, start + step, ...` up to and including `stop` (within 1e-9 of a step).
#[derive(Debug, Clone, Copy, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct RangeDef {
    pub start: f64,
    pub stop: f64,
    pub step: f64,
}

/// An upper and/or lower bound on one peak column.
#[derive(Debug, Clone, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct Bound {
    pub column: String,
    pub max: Option<f64>,
    pub min: Option<f64>,
    /// A statistic over the random-track samples (`mean`, `std`, `min`, `max`, `p50`,
    /// `p95`, `p95_upper95`): the bound then applies to each row of `stats.parquet`.
    #[serde(default)]
    pub statistic: Option<String>,
    /// The largest relative change of the column allowed between each verified case's
    /// solution and its finer one (`run.verify`; 0.02 = 2 %): the bound then also asks
    /// that the value be converged.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub max_change: Option<f64>,
    /// Where the limit comes from, shown with a violation.
    pub clause: Option<String>,
}
