//! A study's design: the points its cases are built from. A point is a list of
//! assignments (study key = value) applied to the study's base; the cases are the points
//! in order. [`Design`] is the seam: the full grid of explicit cases and axes
//! ([`Grid`]) is one design, and a sampled design (Latin hypercube, Sobol, Morris) or a
//! table of points is another, with no change to the runner, the journal or the shards,
//! which see cases by their index.

use super::locate::Assignment;
use super::params::{self, AxisValue, Param};
use crate::model::Case;
use crate::model::settings::Integrator;
use crate::solve::ValidCase;

/// The points of a study's cases.
pub(super) trait Design: Send + Sync {
    /// How many points.
    fn len(&self) -> usize;

    /// How many study columns (parameters) the design sets.
    fn n_columns(&self) -> usize;

    /// Every study key point `point` sets, with its value, in the order they apply.
    fn assignments(&self, point: usize) -> Vec<Assignment>;

    /// The value of study column `column` at point `point` (`None` where it sets none).
    fn value(&self, point: usize, column: usize) -> Option<AxisValue>;

    /// The name of point `point`'s case, before any index is added to tell it from
    /// another case's.
    fn case_name(&self, point: usize) -> String;
}

/// An explicit case: its name (empty for the one nameless entry of a study without
/// `[[case]]`s) and what it sets.
pub(super) type Entry = (String, Vec<Assignment>);

/// The full grid: each explicit case (outermost, in file order) times every
/// combination of the axes' values (in file order, the last varying fastest).
pub(super) struct Grid {
    entries: Vec<Entry>,
    axes: Vec<(String, Vec<AxisValue>)>,
    /// Each axis's stride: how many points lie between two of its values (the product
    /// of the lengths of the axes after it).
    strides: Vec<usize>,
    /// Points per explicit case: the product of the axes' lengths.
    per_entry: usize,
    /// Each study column's key, and the axis it is (`None`: the explicit cases set it).
    sources: Vec<(String, Option<usize>)>,
}

impl Grid {
    /// The grid of `entries` times `axes`; `columns` are the study's column keys.
    pub(super) fn new(entries: Vec<Entry>, axes: Vec<(String, Vec<AxisValue>)>, columns: &[String]) -> Self {
        let mut strides = vec![1; axes.len()];
        for a in (0..axes.len().saturating_sub(1)).rev() {
            strides[a] = strides[a + 1] * axes[a + 1].1.len();
        }
        let per_entry = axes.iter().map(|(_, v)| v.len()).product();
        let sources = columns.iter().map(|c| (c.clone(), axes.iter().position(|(n, _)| n == c))).collect();
        Self { entries, axes, strides, per_entry, sources }
    }

    /// The explicit case of `point` and its position among that case's points.
    fn split(&self, point: usize) -> (usize, usize) {
        (point / self.per_entry.max(1), point % self.per_entry.max(1))
    }

    /// The index into axis `a`'s values of the point at `flat` within its explicit case:
    /// the one mixed-radix decode of a grid point.
    fn pick(&self, flat: usize, a: usize) -> usize {
        (flat / self.strides[a]) % self.axes[a].1.len()
    }

    /// Each axis's key and value at `flat` within an explicit case.
    fn axis_values(&self, flat: usize) -> impl Iterator<Item = (&str, &AxisValue)> {
        self.axes.iter().enumerate().map(move |(a, (key, values))| (key.as_str(), &values[self.pick(flat, a)]))
    }
}

impl std::fmt::Debug for Grid {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "Grid {{ {} entries, {} axes }}", self.entries.len(), self.axes.len())
    }
}

impl Design for Grid {
    fn len(&self) -> usize {
        self.entries.len() * self.per_entry
    }

    fn n_columns(&self) -> usize {
        self.sources.len()
    }

    /// The explicit case's assignments, then one per axis.
    fn assignments(&self, point: usize) -> Vec<Assignment> {
        let (entry, flat) = self.split(point);
        let mut assignments = self.entries[entry].1.clone();
        assignments.extend(self.axis_values(flat).map(|(key, value)| Assignment {
            key: key.to_string(),
            param: Param::parse(key),
            value: value.clone(),
        }));
        assignments
    }

    fn value(&self, point: usize, column: usize) -> Option<AxisValue> {
        let (entry, flat) = self.split(point);
        match &self.sources[column] {
            (_, Some(a)) => Some(self.axes[*a].1[self.pick(flat, *a)].clone()),
            (key, None) => self.entries[entry].1.iter().find(|s| s.key == *key).map(|s| s.value.clone()),
        }
    }

    fn case_name(&self, point: usize) -> String {
        let (entry, flat) = self.split(point);
        grid_case_name(&self.entries[entry].0, self.axis_values(flat))
    }
}

/// A grid case's name, from what it sets: the explicit case's name (if any), then each
/// axis's value, words alone and numbers as `axis=value`, separated by spaces:
/// `dip_and_void speed_ms=37`. Never a bare number, so that the `case` column reads as
/// text everywhere; `base` for the one case of a study without axes or cases.
fn grid_case_name<'a>(entry_name: &str, axis_values: impl Iterator<Item = (&'a str, &'a AxisValue)>) -> String {
    let mut parts: Vec<String> = vec![];
    if !entry_name.is_empty() {
        parts.push(entry_name.to_string());
    }
    let plain = |t: &str| {
        !t.is_empty() && t.parse::<f64>().is_err() && !t.contains([' ', '=']) && !t.chars().any(char::is_control)
    };
    for (key, value) in axis_values {
        let part = match value {
            AxisValue::Text(t) if plain(t) => t.clone(),
            v => format!("{key}={v}"),
        };
        // Names become file names and `--case A,B` picks: no separator, no control character.
        let part: String =
            part.chars().map(|c| if super::NAME_FORBIDDEN.contains(&c) || c.is_control() { '_' } else { c }).collect();
        parts.push(part);
    }
    let name = parts.join(" ");
    if name.trim().is_empty() { "base".to_string() } else { name.trim().to_string() }
}

/// The integrator of an HSLM case when the study names none: average acceleration,
/// which adds no numerical damping. A dissipative scheme (the paper preset's Newmark
/// γ = 0.55) damps the span's first mode by about (γ - ½) ω Δt / 2 on top of its
/// structural ratio, 0.08 percentage points at 5 Hz and 1 ms (8 % of a 1 % ratio), and
/// lowers the resonant peaks the EN check is about.
pub const EN_INTEGRATOR: Integrator = Integrator::AverageAcceleration;

/// Why a point's model cannot be built: the apply error's message and study keys, or the
/// model error.
pub(super) enum BuildError {
    Apply(params::ApplyError),
    Model(crate::model::ModelError),
}

/// A study's cases as a recipe: its base and its design. Every case's model is built
/// from them, at the expansion and again when the case runs.
pub(super) struct DesignedCases {
    base: Case,
    pub(super) design: Box<dyn Design>,
    /// HSLM cases get [`EN_INTEGRATOR`] (the study names no integrator).
    en_integrator: bool,
}

impl std::fmt::Debug for DesignedCases {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "DesignedCases {{ {} points }}", self.design.len())
    }
}

impl DesignedCases {
    pub(super) fn new(base: Case, design: Box<dyn Design>, en_integrator: bool) -> Self {
        Self { base, design, en_integrator }
    }

    /// The checked model of `assignments` (a point of this design).
    pub(super) fn build_from(&self, assignments: &[Assignment]) -> Result<ValidCase, BuildError> {
        let typed: Vec<(Param, AxisValue)> = assignments.iter().map(|a| (a.param.clone(), a.value.clone())).collect();
        let mut c = params::apply(&self.base, &typed).map_err(BuildError::Apply)?;
        if self.en_integrator && c.train.hslm.is_some() {
            c.run.integrator = EN_INTEGRATOR;
        }
        ValidCase::new(c).map_err(BuildError::Model)
    }

    /// The checked model of point `point`, as the expansion built it; the reason if it
    /// cannot be built.
    pub(super) fn build(&self, point: usize) -> Result<ValidCase, (String, Vec<String>)> {
        self.build_from(&self.design.assignments(point)).map_err(|e| match e {
            BuildError::Apply(e) => (e.message, e.keys),
            BuildError::Model(e) => (e.to_string(), vec![]),
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn numbers(key: &str, values: &[f64]) -> (String, Vec<AxisValue>) {
        (key.into(), values.iter().map(|&v| AxisValue::Number(v)).collect())
    }

    /// Two explicit cases times axes of 3 and 2 values: the last axis varies fastest,
    /// the explicit cases outermost; names and values agree with the assignments.
    #[test]
    fn the_grid_decodes_each_point_once() {
        let entry = |name: &str, v: f64| {
            let key = "vehicle.car_body_mass_kg".to_string();
            (name.to_string(), vec![Assignment { param: Param::parse(&key), key, value: AxisValue::Number(v) }])
        };
        let columns: Vec<String> = ["vehicle.car_body_mass_kg", "speed_ms", "dip_depth_mm"].map(String::from).into();
        let grid = Grid::new(
            vec![entry("light", 1.0), entry("heavy", 2.0)],
            vec![numbers("speed_ms", &[10.0, 20.0, 30.0]), numbers("dip_depth_mm", &[1.0, 2.0])],
            &columns,
        );
        assert_eq!(grid.len(), 12);
        assert_eq!(grid.case_name(0), "light speed_ms=10 dip_depth_mm=1");
        assert_eq!(grid.case_name(5), "light speed_ms=30 dip_depth_mm=2");
        assert_eq!(grid.case_name(7), "heavy speed_ms=10 dip_depth_mm=2");
        for point in 0..grid.len() {
            let a = grid.assignments(point);
            assert_eq!(a.len(), 3);
            for (column, key) in columns.iter().enumerate() {
                let set = a.iter().find(|s| s.key == *key).map(|s| s.value.clone());
                assert_eq!(grid.value(point, column), set, "point {point}, {key}");
            }
        }
        assert_eq!(grid.value(9, 1), Some(AxisValue::Number(20.0)));
        assert_eq!(grid.value(9, 2), Some(AxisValue::Number(2.0)));
    }

    #[test]
    fn a_grid_without_axes_or_cases_is_one_base_point() {
        let grid = Grid::new(vec![(String::new(), vec![])], vec![], &[]);
        assert_eq!((grid.len(), grid.case_name(0)), (1, "base".to_string()));
        assert!(grid.assignments(0).is_empty());
    }
}
