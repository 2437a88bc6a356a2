//! Where the rail and bridge responses are read, and over which part of the run.

use crate::model::error::{ModelError, ParamPath};
use serde::{Deserialize, Serialize};

/// The part of the run the peaks are taken from.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum PeakWindow {
    /// From when the first wheel is `approach_m` before the first bridge end until the
    /// last wheel is `approach_m` past the last one (without spans: before and past the
    /// rail observation point). Leaves out the start of the run, where the vehicle
    /// settles on the embankment, and the empty track after the train has gone.
    #[default]
    Passage,
    /// Every time step of the run.
    WholeRun,
}

impl PeakWindow {
    pub fn name(self) -> &'static str {
        match self {
            PeakWindow::Passage => "passage",
            PeakWindow::WholeRun => "whole_run",
        }
    }
}

/// How `bridge_acc_en_ms2`, the deck acceleration EN 1990 A2 limits, is taken from the
/// response (A2.4.4.2.1(4)P: frequencies up to `max(30 Hz, 1.5 n0, n3)`, "including
/// consideration of associated mode shapes").
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum EnBand {
    /// The acceleration of the bridge beam's own bending modes up to the cut-off: the
    /// deck's acceleration field projected on each mass-normalised bare-deck mode
    /// `φ_k` with `f_k <= cut-off`, `a_EN(x) = Σ_k φ_k(x) φ_kᵀ M_b q̈_b`, at every step.
    /// What a modal-superposition design code computes.
    #[default]
    Modal,
    /// The raw deck acceleration at the point through a zero-phase low-pass: flat up to
    /// the cut-off, a raised-cosine roll-off to zero at the beam's next mode (or
    /// 1.5 x the cut-off), `crate::signal::low_pass_zero_phase`.
    Lowpass,
}

impl EnBand {
    pub fn name(self) -> &'static str {
        match self {
            EnBand::Modal => "modal",
            EnBand::Lowpass => "lowpass",
        }
    }
}

/// Default length of track before and after the bridge that the passage window takes in
/// (m). 10 m, about half a car: the wheels' crossing of the embankment-bridge joint,
/// where the support changes, is inside; the paper car's start on the embankment (front
/// wheel at 25 m, bridge from 45 m), where the static start settles, is outside; and at
/// 100 m/s it still leaves 0.1 s of the span's free vibration after the last wheel.
pub const DEFAULT_APPROACH_M: f64 = 10.0;

fn default_approach_m() -> f64 {
    DEFAULT_APPROACH_M
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Observation {
    /// Rail observation point (m along the track); the track midpoint by default.
    #[serde(default)]
    pub rail_point_m: Option<f64>,
    /// Bridge observation point (m along the track); by default the midspan of the span
    /// nearest the track midpoint.
    #[serde(default)]
    pub bridge_point_m: Option<f64>,
    /// More bridge observation points (m along the track), each on a span. The bridge
    /// peak columns take the worst point; each point also gets columns of its own.
    #[serde(default)]
    pub extra_bridge_points_m: Vec<f64>,
    /// Which part of the run the peaks come from; the bridge passage by default.
    #[serde(default)]
    pub peak_window: PeakWindow,
    /// Track before the first and after the last bridge end that the passage window
    /// takes in (m), >= 0.
    #[serde(default = "default_approach_m")]
    pub approach_m: f64,
    /// How the EN-band deck acceleration is taken; the bridge's modes by default.
    #[serde(default)]
    pub en_band: EnBand,
}

impl Default for Observation {
    fn default() -> Self {
        Self {
            rail_point_m: None,
            bridge_point_m: None,
            extra_bridge_points_m: vec![],
            peak_window: PeakWindow::default(),
            approach_m: DEFAULT_APPROACH_M,
            en_band: EnBand::default(),
        }
    }
}

impl Observation {
    pub(crate) fn validate(&self) -> Result<(), ModelError> {
        crate::model::error::require_non_negative(ParamPath::parse("observation.approach_m"), self.approach_m)
    }
}
