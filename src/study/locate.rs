//! Where in the study file to point for a problem: the axis or case entry that sets the
//! parameter a case was refused for, or its place in `[base]`. Model errors name their
//! parameters by [`ParamPath`]; the named study parameters say which paths they set
//! ([`Param::sets`]), so the culprit is found by comparing paths.

use super::file::StudyFile;
use super::params::Param;
use super::source::{Position, SourceMap, Step};
use crate::model::error::{ParamPath, Seg};

/// One key of an axis or a case entry, as written and as read.
#[derive(Debug, Clone)]
pub(super) struct Assignment {
    /// The key as the file writes it (an axis name or a case entry's key).
    pub key: String,
    pub param: Param,
    pub value: super::AxisValue,
}

/// Parameters whose allowed values depend on others: the time step a case may use
/// depends on its speed, acceleration, mesh and advance per step.
const DRIVERS: [(&str, [&str; 4]); 1] = [(
    "run.time_step_s",
    ["run.speed_m_per_s", "run.max_advance_per_step", "run.element_length_m", "run.acceleration_m_per_s2"],
)];

/// The parameters that drive the allowed values of `path`.
fn drivers_of(path: &ParamPath) -> Vec<ParamPath> {
    DRIVERS
        .iter()
        .filter(|(p, _)| ParamPath::parse(p) == *path)
        .flat_map(|(_, ds)| ds.iter().map(|d| ParamPath::parse(d)))
        .collect()
}

/// The study key to point at for an error about `parameters` (most direct first): the
/// axis or case entry that sets one of them, else the first the file's `[base]` sets,
/// else the first axis, case entry or `[base]` key that sets what drives them, else, for
/// an error about one parameter, its own dotted path.
pub(super) fn culprit_key(
    parameters: &[ParamPath],
    assignments: &[Assignment],
    map: &SourceMap,
    file: &StudyFile,
) -> Option<String> {
    let in_base = |p: &&ParamPath| locate_parameter(map, &p.dotted(), file).is_some();
    if let Some(key) = parameters.iter().find_map(|p| in_random_table(p, assignments, file)) {
        return Some(key);
    }
    if let Some(key) = parameters.iter().find_map(|p| set_by(p, assignments)) {
        return Some(key);
    }
    // A parameter the file writes itself, before one that only shares a table with it.
    if let Some(p) = parameters.iter().find(|p| base_sets_exactly(map, p)) {
        return Some(p.dotted());
    }
    if let Some(p) = parameters.iter().find(in_base) {
        return Some(p.dotted());
    }
    // A value the file does not set (the preset's time step) refused because of values it
    // does set (a speed axis): point at those.
    let drivers: Vec<ParamPath> = parameters.iter().flat_map(drivers_of).collect();
    if let Some(key) = drivers.iter().find_map(|d| set_by(d, assignments)) {
        return Some(key);
    }
    if let Some(d) = drivers.iter().find(in_base) {
        return Some(d.dotted());
    }
    match parameters {
        [one] => Some(one.dotted()),
        _ => None,
    }
}

/// The key of the study's `[random]` table that gives the random profile's parameter at
/// `path` (`irregularities.random.wavelength_m` -> `random.wavelength_m`), unless an axis
/// or a case entry sets that path itself: the `irregularity` that makes a case random is
/// not the place to edit.
fn in_random_table(path: &ParamPath, assignments: &[Assignment], file: &StudyFile) -> Option<String> {
    let random = file.random.as_ref()?;
    let dotted = path.dotted();
    let field = dotted.strip_prefix("irregularities.random.")?.split('.').next()?;
    if assignments.iter().any(|a| a.key.starts_with("irregularities.random")) {
        return None;
    }
    let given = match field {
        "wavelength_m" => random.wavelength_m.is_some(),
        "ramp_m" => random.ramp_m.is_some(),
        "spectrum" | "seed" => true,
        _ => false,
    };
    given.then(|| format!("random.{field}"))
}

/// The axis or case entry among `assignments` that sets the model parameter at `path`:
/// the most specific one (a model path itself before a named parameter that sets a whole
/// part, such as `irregularity`), the last of equals.
fn set_by(path: &ParamPath, assignments: &[Assignment]) -> Option<String> {
    assignments
        .iter()
        .enumerate()
        .filter_map(|(i, a)| a.param.sets(path).map(|depth| (depth, i)))
        .max()
        .map(|(_, i)| assignments[i].key.clone())
}

/// Where `key` is set in the file: an axis or case entry of that name, or its path in
/// `[base]`; `None` when it keeps the preset's value.
pub(super) fn locate_parameter(map: &SourceMap, key: &str, file: &StudyFile) -> Option<Position> {
    if let Some(field) = key.strip_prefix("random.") {
        return map.value_position(&[Step::Key("random"), Step::Key(field)]);
    }
    if let Some(i) = file.axes.iter().position(|a| a.name == key) {
        return map.value_position(&[Step::Key("axis"), Step::Index(i), Step::Key("name")]);
    }
    if let Some(i) = file.cases.iter().position(|c| c.contains_key(key)) {
        return map.key_position(&[Step::Key("case"), Step::Index(i), Step::Key(key)]);
    }
    let path = ParamPath::parse(key);
    let steps: Vec<Step> = std::iter::once(Step::Key("base"))
        .chain(path.0.iter().map(|s| match s {
            Seg::Key(k) => Step::Key(k),
            Seg::Index(i) => Step::Index(*i),
        }))
        .collect();
    (1..=steps.len()).rev().find_map(|n| map.key_span(&steps[..n]).filter(|_| n > 1).map(|s| map.position(s.start)))
}

/// Whether `[base]` writes the key at `path` itself.
fn base_sets_exactly(map: &SourceMap, path: &ParamPath) -> bool {
    let steps: Vec<Step> = std::iter::once(Step::Key("base"))
        .chain(path.0.iter().map(|s| match s {
            Seg::Key(k) => Step::Key(k),
            Seg::Index(i) => Step::Index(*i),
        }))
        .collect();
    map.key_span(&steps).is_some()
}
