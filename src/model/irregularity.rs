//! Track irregularities: local cosine dips in the rail surface, and support voids.
//!
//! A dip (paper eq. 11), deepest at `x_c`, `a` deep and `l_a` long:
//! ```text
//! r(x) = a/2 (1 - cos(2π (x - x_c + l_a/2) / l_a))   for |x - x_c| <= l_a/2, else 0
//! ```
//! Downward positive: a dip lowers the wheel. Several dips add up.
//!
//! A void zeroes the springs and dampers of one support layer over an interval (the
//! paper's "subsidence": the slab-bridge layer over 0.2 m).

use crate::model::error::{ModelError, ParamPath, require_positive};
use serde::{Deserialize, Serialize};
use std::f64::consts::PI;

#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Irregularities {
    #[serde(default)]
    pub dips: Vec<CosineDip>,
    #[serde(default)]
    pub voids: Vec<SupportVoid>,
    /// A random profile from a standard spectrum, along the whole track under every
    /// wheel, added to the dips (see [`super::random_track`]).
    #[serde(default)]
    pub random: Option<super::random_track::RandomIrregularity>,
}

#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CosineDip {
    /// Greatest depth a (m), > 0.
    pub depth_m: f64,
    /// Length l_a (m), > 0.
    pub length_m: f64,
    /// Position of the deepest point along the track (m).
    pub centre_m: f64,
}

/// Which support layer a void removes.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum SupportLayer {
    /// The continuous layer under the slab (or under the rail without a slab).
    Continuous,
    /// The rail pads between rail and slab.
    Pads,
}

#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SupportVoid {
    /// Start along the track (m).
    pub start_m: f64,
    /// Length (m), > 0.
    pub length_m: f64,
    /// Layer that loses its springs and dampers; the continuous layer by default.
    #[serde(default = "default_void_layer")]
    pub layer: SupportLayer,
}

fn default_void_layer() -> SupportLayer {
    SupportLayer::Continuous
}

/// Profile value and its first two derivatives along the track at one point.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct ProfilePoint {
    /// r (m)
    pub value: f64,
    /// dr/dx (-)
    pub slope: f64,
    /// d²r/dx² (1/m)
    pub curvature: f64,
}

impl CosineDip {
    /// r, r', r'' of this dip at `x_m`.
    pub fn at(&self, x_m: f64) -> ProfilePoint {
        let u = x_m - self.centre_m + 0.5 * self.length_m;
        if !(0.0..=self.length_m).contains(&u) {
            return ProfilePoint::default();
        }
        let k = 2.0 * PI / self.length_m;
        let half = 0.5 * self.depth_m;
        ProfilePoint {
            value: half * (1.0 - (k * u).cos()),
            slope: half * k * (k * u).sin(),
            curvature: half * k * k * (k * u).cos(),
        }
    }
}

impl SupportVoid {
    pub fn end_m(&self) -> f64 {
        self.start_m + self.length_m
    }
}

impl Irregularities {
    /// Sum of all dips at `x_m`.
    pub fn profile_at(&self, x_m: f64) -> ProfilePoint {
        self.dips.iter().fold(ProfilePoint::default(), |acc, d| {
            let p = d.at(x_m);
            ProfilePoint {
                value: acc.value + p.value,
                slope: acc.slope + p.slope,
                curvature: acc.curvature + p.curvature,
            }
        })
    }

    pub(crate) fn validate(&self, track_length_m: f64) -> Result<(), ModelError> {
        if let Some(r) = &self.random {
            r.validate(&ParamPath::root("irregularities").key("random"))?;
        }
        let (dips, voids) =
            (ParamPath::root("irregularities").key("dips"), ParamPath::root("irregularities").key("voids"));
        for (k, d) in self.dips.iter().enumerate() {
            require_positive(dips.index(k).key("depth_m"), d.depth_m)?;
            require_positive(dips.index(k).key("length_m"), d.length_m)?;
            let (a, b) = (d.centre_m - 0.5 * d.length_m, d.centre_m + 0.5 * d.length_m);
            if !(a >= 0.0 && b <= track_length_m) {
                return Err(ModelError::invalid(
                    dips.index(k).key("centre_m"),
                    d.centre_m,
                    format!("such that the dip [{a}, {b}] m lies on the track [0, {track_length_m}] m"),
                ));
            }
        }
        for (k, v) in self.voids.iter().enumerate() {
            require_positive(voids.index(k).key("length_m"), v.length_m)?;
            if !(v.start_m >= 0.0 && v.end_m() <= track_length_m) {
                return Err(ModelError::invalid(
                    voids.index(k).key("start_m"),
                    v.start_m,
                    format!(
                        "such that the void [{}, {}] m lies on the track [0, {track_length_m}] m",
                        v.start_m,
                        v.end_m()
                    ),
                ));
            }
        }
        Ok(())
    }
}

/// A kind of track defect, which a study's `irregularity` names alone or joined with
/// others: each has its own parameters (a dip's depth, length and centre; a void's start,
/// length and layer; a random profile's spectrum and sample).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Defect {
    /// A random profile (`irregularities.random`) along the whole track.
    Random,
    /// A local cosine dip in the rail surface.
    Dip,
    /// A support void.
    Void,
}

impl Defect {
    /// Every defect, in the order a kind's name lists them (`random_and_dip_and_void`).
    pub const ALL: [Defect; 3] = [Defect::Random, Defect::Dip, Defect::Void];

    /// Its name in a study.
    pub const fn name(self) -> &'static str {
        match self {
            Defect::Random => "random",
            Defect::Dip => "dip",
            Defect::Void => "void",
        }
    }

    const fn bit(self) -> u8 {
        1 << self as u8
    }
}

/// Which defects a case has, as a set. A study names it `smooth` (none) or by its
/// defects' names joined by `_and_`, in any order (`dip_and_void`, `random_and_dip`);
/// the paper's four types of Table 1 are [`IrregularityKind::PAPER_TYPES`]. A new defect
/// is one variant of [`Defect`], not a doubling of the kinds.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct IrregularityKind {
    /// One bit per [`Defect`].
    defects: u8,
}

impl IrregularityKind {
    pub const SMOOTH: Self = Self::of(&[]);
    pub const DIP: Self = Self::of(&[Defect::Dip]);
    pub const VOID: Self = Self::of(&[Defect::Void]);
    pub const DIP_AND_VOID: Self = Self::of(&[Defect::Dip, Defect::Void]);
    pub const RANDOM: Self = Self::of(&[Defect::Random]);

    /// The paper's four types (its Table 1): 1 smooth, 2 dip, 3 void, 4 dip and void.
    pub const PAPER_TYPES: [IrregularityKind; 4] = [Self::SMOOTH, Self::DIP, Self::VOID, Self::DIP_AND_VOID];

    /// The set of `defects`.
    pub const fn of(defects: &[Defect]) -> Self {
        let mut bits = 0;
        let mut k = 0;
        while k < defects.len() {
            bits |= defects[k].bit();
            k += 1;
        }
        Self { defects: bits }
    }

    pub fn has(self, defect: Defect) -> bool {
        self.defects & defect.bit() != 0
    }

    pub fn has_random(self) -> bool {
        self.has(Defect::Random)
    }

    pub fn has_dip(self) -> bool {
        self.has(Defect::Dip)
    }

    pub fn has_void(self) -> bool {
        self.has(Defect::Void)
    }

    /// Its defects, in the order of [`Defect::ALL`].
    pub fn defects(self) -> impl Iterator<Item = Defect> {
        Defect::ALL.into_iter().filter(move |d| self.has(*d))
    }

    /// Its name: `smooth`, or the defects' names in the order of [`Defect::ALL`] joined
    /// by `_and_`.
    pub fn name(self) -> String {
        if self.defects == 0 {
            return "smooth".into();
        }
        self.defects().map(Defect::name).collect::<Vec<_>>().join("_and_")
    }

    /// The kind a study names: `smooth`, or defects joined by `_and_`, each once.
    pub fn parse(s: &str) -> Option<Self> {
        if s == "smooth" {
            return Some(Self::SMOOTH);
        }
        let mut kind = Self::SMOOTH;
        for word in s.split("_and_") {
            let defect = Defect::ALL.into_iter().find(|d| d.name() == word)?;
            if kind.has(defect) {
                return None;
            }
            kind.defects |= defect.bit();
        }
        Some(kind)
    }

    /// Every kind's name, for a message: `smooth`, then each set of defects.
    pub fn names() -> Vec<String> {
        let mut kinds: Vec<Self> = (0..1u8 << Defect::ALL.len()).map(|bits| Self { defects: bits }).collect();
        // Fewer defects first, then in the order of their first defect.
        kinds.sort_by_key(|k| (k.defects.count_ones(), k.defects().map(|d| d as u8).collect::<Vec<_>>()));
        kinds.into_iter().map(Self::name).collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn kinds_are_sets_of_defects() {
        assert_eq!(IrregularityKind::parse("dip_and_void"), Some(IrregularityKind::DIP_AND_VOID));
        assert_eq!(IrregularityKind::parse("void_and_dip"), Some(IrregularityKind::DIP_AND_VOID));
        assert_eq!(IrregularityKind::DIP_AND_VOID.name(), "dip_and_void");
        assert_eq!(IrregularityKind::parse("random_and_dip_and_void").map(|k| k.defects().count()), Some(3));
        assert_eq!(IrregularityKind::parse("smooth"), Some(IrregularityKind::SMOOTH));
        for bad in ["dip_and_dip", "bump", "dip_and", "", "smooth_and_dip"] {
            assert_eq!(IrregularityKind::parse(bad), None, "{bad}");
        }
        let names = IrregularityKind::names();
        assert_eq!(names.len(), 8);
        assert_eq!(&names[..4], ["smooth", "random", "dip", "void"]);
        for n in &names {
            assert_eq!(IrregularityKind::parse(n).map(IrregularityKind::name).as_deref(), Some(n.as_str()));
        }
    }

    #[test]
    fn dip_has_its_depth_at_the_centre_and_is_smooth_at_the_ends() {
        let d = CosineDip { depth_m: 1e-3, length_m: 1.0, centre_m: 60.0 };
        assert!((d.at(60.0).value - 1e-3).abs() < 1e-18);
        assert!(d.at(60.0).slope.abs() < 1e-15);
        assert_eq!(d.at(59.4), ProfilePoint::default());
        assert!(d.at(59.5).value.abs() < 1e-18 && d.at(59.5).slope.abs() < 1e-15);
        // Curvature at the centre: -a/2 (2π/l)² = -0.0197392 1/m.
        assert!((d.at(60.0).curvature + 0.5e-3 * (2.0 * PI).powi(2)).abs() < 1e-12);
    }

    #[test]
    fn derivatives_match_finite_differences() {
        let d = CosineDip { depth_m: 2e-3, length_m: 1.5, centre_m: 3.0 };
        let (x, h) = (2.71, 1e-5);
        let fd1 = (d.at(x + h).value - d.at(x - h).value) / (2.0 * h);
        let fd2 = (d.at(x + h).slope - d.at(x - h).slope) / (2.0 * h);
        assert!((fd1 - d.at(x).slope).abs() < 1e-9);
        assert!((fd2 - d.at(x).curvature).abs() < 1e-7);
    }
}
