//! Study files: a base model, axes and explicit cases expanded into a grid, bounds.
//!
//! Expansion order (fixed by `tests/study_grid.rs`): explicit cases outermost, in file
//! order; then the axes in file order, the last axis varying fastest, as nested loops.

mod error;
pub mod file;
pub mod fingerprint;
pub mod journal;
pub mod params;
pub mod runner;
pub mod source;

pub use error::{Problem, StudyError};
pub use file::{Bound, StudyFile};
pub use params::{AxisValue, Param};

use crate::model::{Case, preset};
use serde_json::Value;
use source::{Position, SourceMap, Step, did_you_mean};
use std::path::{Path, PathBuf};

/// Largest grid accepted; a larger one is almost surely a mistyped range.
pub const MAX_CASES: usize = 100_000;

/// Most distinct reasons for invalid cases listed; the rest are counted.
const MAX_REASONS: usize = 20;

/// One case of a study, ready to run.
#[derive(Debug, Clone)]
pub struct StudyCase {
    /// Position in the expansion order.
    pub index: usize,
    /// The explicit case's name, or the index.
    pub name: String,
    /// One value per study column (`None` where this case does not set it).
    pub values: Vec<Option<AxisValue>>,
    pub case: Case,
    pub warnings: Vec<crate::model::Warning>,
}

/// A loaded, expanded and validated study.
#[derive(Debug, Clone)]
pub struct Study {
    pub path: PathBuf,
    /// The file as read.
    pub text: String,
    pub name: String,
    pub file: StudyFile,
    /// Names of the parameter columns, in order: case entries first, then axes.
    pub columns: Vec<String>,
    pub cases: Vec<StudyCase>,
}

impl Study {
    /// Reads, expands and validates a study file.
    pub fn load(path: &Path) -> Result<Self, StudyError> {
        let text = std::fs::read_to_string(path).map_err(|source| StudyError::Read { path: path.into(), source })?;
        Self::from_text(path, &text)
    }

    /// As [`Study::load`], from text already read; `path` names it in messages. Every
    /// problem of the file is reported at once, each with its line and column.
    pub fn from_text(path: &Path, text: &str) -> Result<Self, StudyError> {
        let fail = |problems: Vec<Problem>| StudyError::Problems { path: path.into(), problems };
        let map = SourceMap::parse(text).map_err(|(at, message)| fail(vec![Problem { at, key: None, message }]))?;
        let mut report = Report { map: &map, problems: vec![] };
        check_structure(&mut report);
        if !report.problems.is_empty() {
            return Err(fail(report.finish()));
        }
        let file: StudyFile =
            map.deserialize().map_err(|(at, message)| fail(vec![Problem { at, key: None, message }]))?;
        let study = expand(path, text, file, &mut report);
        match study {
            Some(study) if report.problems.is_empty() => Ok(study),
            _ => Err(fail(report.finish())),
        }
    }

    pub fn bounds(&self) -> &[Bound] {
        &self.file.bounds
    }
}

/// The problems found so far, located through the source map.
struct Report<'m, 'a> {
    map: &'m SourceMap<'a>,
    problems: Vec<Problem>,
}

impl Report<'_, '_> {
    /// A problem with the key at `path`.
    fn key(&mut self, path: &[Step], key: &str, message: impl Into<String>) {
        let at = self.map.key_position(path);
        self.problems.push(Problem { at, key: Some(key.to_string()), message: message.into() });
    }

    /// A problem with the value at `path`.
    fn value(&mut self, path: &[Step], key: &str, message: impl Into<String>) {
        let at = self.map.value_position(path);
        self.problems.push(Problem { at, key: Some(key.to_string()), message: message.into() });
    }

    /// The problems in the order of the file (unlocated ones last), each once.
    fn finish(mut self) -> Vec<Problem> {
        self.problems.sort_by_key(|p| p.at.map_or((usize::MAX, usize::MAX), |a| (a.line, a.column)));
        self.problems.dedup();
        self.problems
    }
}

const TOP_KEYS: [&str; 6] = ["name", "description", "base", "case", "axis", "bound"];
const AXIS_KEYS: [&str; 3] = ["name", "values", "range"];
const RANGE_KEYS: [&str; 3] = ["start", "stop", "step"];
const BOUND_KEYS: [&str; 4] = ["column", "max", "min", "clause"];

/// Unknown keys in the fixed parts of the format, with the nearest known key.
fn check_structure(report: &mut Report) {
    use toml::de::DeValue;
    let root = report.map.root();
    let mut found = vec![];
    for (k, _) in root.iter() {
        if !TOP_KEYS.contains(&k.get_ref().as_ref()) {
            found.push((vec![Step::Key(k.get_ref())], k.get_ref().to_string(), &TOP_KEYS[..], "a study"));
        }
    }
    for (section, keys, what) in [("axis", &AXIS_KEYS[..], "an [[axis]]"), ("bound", &BOUND_KEYS[..], "a [[bound]]")] {
        let Some(DeValue::Array(items)) = root.get(section).map(|v| v.get_ref()) else { continue };
        for (i, item) in items.iter().enumerate() {
            let DeValue::Table(t) = item.get_ref() else { continue };
            for (k, v) in t.iter() {
                let key = k.get_ref();
                if !keys.contains(&key.as_ref()) {
                    found.push((vec![Step::Key(section), Step::Index(i), Step::Key(key)], key.to_string(), keys, what));
                }
                if section == "axis"
                    && key == "range"
                    && let DeValue::Table(r) = v.get_ref()
                {
                    for (rk, _) in r.iter() {
                        let rkey = rk.get_ref();
                        if !RANGE_KEYS.contains(&rkey.as_ref()) {
                            found.push((
                                vec![Step::Key(section), Step::Index(i), Step::Key("range"), Step::Key(rkey)],
                                rkey.to_string(),
                                &RANGE_KEYS[..],
                                "a range",
                            ));
                        }
                    }
                }
            }
        }
    }
    let found: Vec<_> = found.into_iter().map(|(p, k, keys, what)| (p, k, keys.to_vec(), what)).collect();
    for (path, key, keys, what) in &found {
        let hint = did_you_mean(key, keys.iter().copied());
        report.key(path, key, format!("{what} has no key `{key}`{hint} (keys: {})", keys.join(", ")));
    }
}

/// The problems of the content (base, cases, axes, bounds, each expanded case), and the
/// study when there were none that keep it from being expanded.
fn expand(path: &Path, text: &str, file: StudyFile, report: &mut Report) -> Option<Study> {
    let name = file
        .name
        .clone()
        .unwrap_or_else(|| path.file_stem().map_or("study".into(), |s| s.to_string_lossy().into_owned()));
    if name.is_empty() || name.contains(['/', '\\']) || name == "." || name == ".." {
        report.value(&[Step::Key("name")], "name", format!("`{name}` cannot name an output folder"));
    }
    let base = base_case(&file.base, report);
    let base_tree = base.as_ref().and_then(|b| serde_json::to_value(b).ok());

    // Columns and the assignments of each explicit case.
    let mut columns: Vec<String> = vec![];
    let mut entries: Vec<(String, Vec<(String, AxisValue)>)> = vec![];
    for (i, table) in file.cases.iter().enumerate() {
        let mut case_name = format!("case{i}");
        let mut sets = vec![];
        for (k, v) in table {
            let at = [Step::Key("case"), Step::Index(i), Step::Key(k)];
            if k == "name" {
                match v.as_str() {
                    Some(s) => case_name = s.to_string(),
                    None => report.value(&at, "name", "a case name is text"),
                }
                continue;
            }
            match axis_value(v).and_then(|value| check_param(k, &value, base_tree.as_ref()).map(|_| value)) {
                Ok(value) => sets.push((k.clone(), value)),
                Err(m) => report.value(&at, k, m),
            }
            if !columns.contains(k) {
                columns.push(k.clone());
            }
        }
        if entries.iter().any(|(n, _)| n == &case_name) {
            report.value(&[Step::Key("case"), Step::Index(i), Step::Key("name")], "name", {
                format!("two cases are named `{case_name}`")
            });
        }
        entries.push((case_name, sets));
    }
    if entries.is_empty() {
        entries.push((String::new(), vec![]));
    }

    let mut axes: Vec<(String, Vec<AxisValue>)> = vec![];
    for (i, axis) in file.axes.iter().enumerate() {
        let k = axis.name.as_str();
        let at_name = [Step::Key("axis"), Step::Index(i), Step::Key("name")];
        if axes.iter().any(|(n, _)| n == k) {
            report.value(&at_name, k, "this axis is given twice");
            continue;
        }
        if columns.iter().any(|c| c == k) {
            report.value(&at_name, k, "set both by a [[case]] and by an axis; keep one");
            continue;
        }
        let field = if axis.range.is_some() { "range" } else { "values" };
        let values = match axis_values(axis) {
            Ok(v) => v,
            Err(m) => {
                report.value(&[Step::Key("axis"), Step::Index(i), Step::Key(field)], k, m);
                continue;
            }
        };
        let mut ok = true;
        for (j, v) in values.iter().enumerate() {
            if let Err(m) = check_param(k, v, base_tree.as_ref()) {
                let at = match axis.values {
                    Some(_) => vec![Step::Key("axis"), Step::Index(i), Step::Key("values"), Step::Index(j)],
                    None => vec![Step::Key("axis"), Step::Index(i), Step::Key("range")],
                };
                report.value(&at, k, m);
                ok = false;
                if Param::parse(k).is_path() {
                    break; // a wrong path is wrong for every value
                }
            }
        }
        if ok {
            columns.push(k.to_string());
            axes.push((k.to_string(), values));
        }
    }

    let grid: usize = axes.iter().try_fold(entries.len(), |n, (_, v)| n.checked_mul(v.len())).unwrap_or(usize::MAX);
    if grid > MAX_CASES {
        let last = file.axes.len().saturating_sub(1);
        report.key(
            &[Step::Key("axis"), Step::Index(last), Step::Key("name")],
            axes.last().map_or("case", |(n, _)| n.as_str()),
            format!("the study expands to {grid} cases, more than the {MAX_CASES} allowed"),
        );
    }
    for (i, b) in file.bounds.iter().enumerate() {
        if let Err((field, m)) = check_bound(b) {
            report.value(&[Step::Key("bound"), Step::Index(i), Step::Key(field)], &b.column, m);
        }
    }
    if !report.problems.is_empty() {
        return None;
    }
    let base = base?;

    // Expansion: nested loops, last axis fastest.
    let mut cases = Vec::with_capacity(grid);
    // Distinct reasons (message, culprit key) with the cases they hit, in order of first
    // appearance; the map finds a reason's entry without a scan.
    let mut invalid: Vec<(String, Option<String>, Vec<usize>)> = vec![];
    let mut reason_at: std::collections::HashMap<(String, Option<String>), usize> = Default::default();
    let mut n_invalid = 0;
    let sizes: Vec<usize> = axes.iter().map(|(_, v)| v.len()).collect();
    let per_entry: usize = sizes.iter().product();
    for (entry_name, sets) in &entries {
        for flat in 0..per_entry {
            let index = cases.len() + n_invalid;
            let mut assignments: Vec<(String, AxisValue)> = sets.clone();
            let mut rest = flat;
            let mut picks = vec![0; axes.len()];
            for a in (0..axes.len()).rev() {
                picks[a] = rest % sizes[a];
                rest /= sizes[a];
            }
            for (a, (n, v)) in axes.iter().enumerate() {
                assignments.push((n.clone(), v[picks[a]].clone()));
            }
            let name = match (entry_name.is_empty(), axes.is_empty()) {
                (false, true) => entry_name.clone(),
                (false, false) => format!("{entry_name}/{flat}"),
                (true, _) => index.to_string(),
            };
            let typed: Vec<(Param, AxisValue)> =
                assignments.iter().map(|(n, v)| (Param::parse(n), v.clone())).collect();
            let built = params::apply(&base, &typed).map_err(|m| (m, None)).and_then(|c| match c.validate() {
                Ok(w) => Ok((c, w)),
                Err(e) => Err((e.to_string(), Some(e.parameter().to_string()))),
            });
            match built {
                Ok((case, warnings)) => {
                    let values = columns
                        .iter()
                        .map(|c| assignments.iter().find(|(n, _)| n == c).map(|(_, v)| v.clone()))
                        .collect();
                    cases.push(StudyCase { index, name, values, case, warnings });
                }
                Err((message, parameter)) => {
                    // The same reason for many cases is said once, with the cases it hits.
                    let culprit = parameter.and_then(|p| culprit_key(&p, &assignments));
                    n_invalid += 1;
                    match reason_at.get(&(message.clone(), culprit.clone())) {
                        Some(&k) => invalid[k].2.push(index),
                        None => {
                            reason_at.insert((message.clone(), culprit.clone()), invalid.len());
                            invalid.push((message, culprit, vec![index]));
                        }
                    }
                }
            }
        }
    }
    let n_cases = cases.len() + n_invalid;
    let n_reasons = invalid.len();
    if n_reasons > MAX_REASONS {
        let hidden: usize = invalid[MAX_REASONS..].iter().map(|(_, _, c)| c.len()).sum();
        report.problems.push(Problem {
            at: None,
            key: None,
            message: format!(
                "and {} more reasons like those above, in {hidden} more cases (fix those first)",
                n_reasons - MAX_REASONS
            ),
        });
    }
    for (message, culprit, hit) in invalid.into_iter().take(MAX_REASONS) {
        let which = if n_cases == 1 {
            String::new()
        } else if hit.len() == n_cases {
            format!(" [all {n_cases} cases]")
        } else {
            let shown: Vec<String> = hit.iter().take(5).map(|i| i.to_string()).collect();
            let more = if hit.len() > 5 { format!(" and {} more", hit.len() - 5) } else { String::new() };
            format!(" [{} of {n_cases} cases: {}{more}]", hit.len(), shown.join(", "))
        };
        let message = format!("{message}{which}");
        match culprit {
            Some(key) => {
                let at = locate_parameter(report.map, &key, &file);
                report.problems.push(Problem { at, key: Some(key), message });
            }
            None => report.problems.push(Problem { at: None, key: None, message }),
        }
    }
    Some(Study { path: path.into(), text: text.to_string(), name, file, columns, cases })
}

/// The study key that sets model parameter `parameter` in a case: the axis or case entry
/// that sets it, else its own dotted path (for `[base]`); `None` for a problem of several
/// parameters together.
fn culprit_key(parameter: &str, assignments: &[(String, AxisValue)]) -> Option<String> {
    if parameter.contains(' ') {
        return None;
    }
    // `layout.spans[0].length_m` is written `layout.spans.0.length_m` in a study.
    let dotted = parameter.replace('[', ".").replace(']', "");
    let named = match dotted.as_str() {
        p if p.starts_with("irregularities.dips.") => match p.rsplit('.').next() {
            Some("centre_m") => Some("dip_centre_m"),
            Some("depth_m") => Some("dip_depth_mm"),
            Some("length_m") => Some("dip_length_m"),
            _ => None,
        },
        p if p.starts_with("irregularities.voids.") => match p.rsplit('.').next() {
            Some("start_m") => Some("void_start_m"),
            Some("length_m") => Some("void_length_m"),
            _ => Some("void_layer"),
        },
        "run.speed_m_per_s" => Some("speed_ms"),
        _ => None,
    };
    let sets = |n: &str| {
        n == dotted
            || Some(n) == named
            || (named == Some("speed_ms") && n == "speed_kmh")
            || (dotted.starts_with("run.integrator") && n == "integrator")
    };
    let found = assignments.iter().rev().find(|(n, _)| sets(n)).map(|(n, _)| n.clone());
    let irregular = || {
        dotted
            .starts_with("irregularities")
            .then(|| assignments.iter().find(|(n, _)| n == "irregularity").map(|(n, _)| n.clone()))
            .flatten()
    };
    found.or_else(irregular).or(Some(dotted))
}

/// Where `key` is set in the file: an axis or case entry of that name, or its path in
/// `[base]`; `None` when it keeps the preset's value.
fn locate_parameter(map: &SourceMap, key: &str, file: &StudyFile) -> Option<Position> {
    if let Some(i) = file.axes.iter().position(|a| a.name == key) {
        return map.value_position(&[Step::Key("axis"), Step::Index(i), Step::Key("name")]);
    }
    if let Some(i) = file.cases.iter().position(|c| c.contains_key(key)) {
        return map.key_position(&[Step::Key("case"), Step::Index(i), Step::Key(key)]);
    }
    let mut steps = vec![Step::Key("base")];
    let parts: Vec<&str> = key.split('.').collect();
    for p in &parts {
        steps.push(p.parse().map_or(Step::Key(p), Step::Index));
    }
    (1..=steps.len()).rev().find_map(|n| map.key_span(&steps[..n]).filter(|_| n > 1).map(|s| map.position(s.start)))
}

/// Checks a value for a study key: its type and, for a model path, that the path exists
/// in the base case and takes this value.
fn check_param(key: &str, value: &AxisValue, base_tree: Option<&Value>) -> Result<(), String> {
    let param = Param::parse(key);
    params::check_value(&param, value)?;
    if let (Param::Path(p), AxisValue::Number(x), Some(tree)) = (&param, value, base_tree) {
        params::set_path(&mut tree.clone(), p, *x).map_err(|m| {
            if p.contains('.') {
                m
            } else {
                let known: Vec<&str> =
                    params::NAMED.iter().copied().chain(tree.as_object().into_iter().flat_map(|o| o.keys().map(String::as_str))).collect();
                format!("unknown study parameter `{p}`{} (named parameters: {}; or a model path such as vehicle.car_body_mass_kg)", did_you_mean(p, known.iter().copied()), params::NAMED.join(", "))
            }
        })?;
    }
    Ok(())
}

/// A bound's problem: the field to point at and what is wrong.
fn check_bound(b: &Bound) -> Result<(), (&'static str, String)> {
    if crate::output::columns::peak_column(&b.column).is_none() {
        let names: Vec<&str> = crate::output::columns::PEAK_COLUMNS.iter().map(|c| c.name).collect();
        let hint = did_you_mean(&b.column, names.iter().copied());
        return Err((
            "column",
            format!("unknown peak column `{}`{hint}; bounds apply to: {}", b.column, names.join(", ")),
        ));
    }
    match (b.min, b.max) {
        (None, None) => Err(("column", "a bound needs `max`, `min` or both".into())),
        (lo, hi) if lo.is_some_and(|v| !v.is_finite()) || hi.is_some_and(|v| !v.is_finite()) => Err((
            if hi.is_some_and(|v| !v.is_finite()) { "max" } else { "min" },
            "bounds must be finite numbers".into(),
        )),
        (Some(lo), Some(hi)) if lo > hi => Err(("min", format!("min = {lo} is above max = {hi}"))),
        _ => Ok(()),
    }
}

fn axis_value(v: &toml::Value) -> Result<AxisValue, String> {
    match v {
        toml::Value::Integer(i) => Ok(AxisValue::Number(*i as f64)),
        toml::Value::Float(f) => Ok(AxisValue::Number(*f)),
        toml::Value::String(s) => Ok(AxisValue::Text(s.clone())),
        other => Err(format!("a number or a word expected, got `{other}`")),
    }
}

fn axis_values(axis: &file::AxisDef) -> Result<Vec<AxisValue>, String> {
    let values = match (&axis.values, &axis.range) {
        (Some(_), Some(_)) => return Err("give `values` or `range`, not both".into()),
        (None, None) => return Err("an axis needs `values` or `range`".into()),
        (Some(list), None) => list.iter().map(axis_value).collect::<Result<Vec<_>, _>>()?,
        (None, Some(r)) => {
            if !(r.start.is_finite() && r.stop.is_finite() && r.step.is_finite()) {
                return Err("range start, stop and step must be finite".into());
            }
            if r.step == 0.0 || (r.stop - r.start) * r.step < 0.0 {
                return Err(format!(
                    "range step {} does not lead from {} to {}: it must be nonzero and of the sign of stop - start",
                    r.step, r.start, r.stop
                ));
            }
            let n = ((r.stop - r.start) / r.step + 1e-9).floor();
            if n >= MAX_CASES as f64 {
                return Err(format!("range gives {n} values, more than the {MAX_CASES} allowed"));
            }
            // By index, never by accumulation, rounded to the decimals the file wrote, so
            // 0.1 + 6 x 0.1 is 0.7 and not 0.7000000000000001.
            let decimals = decimals(r.start).max(decimals(r.step)).min(15);
            let scale = 10f64.powi(decimals as i32);
            (0..=n as usize)
                .map(|i| AxisValue::Number(((r.start + i as f64 * r.step) * scale).round() / scale))
                .collect()
        }
    };
    if values.is_empty() {
        return Err("an axis needs at least one value".into());
    }
    let mut seen: Vec<String> = values.iter().map(|v| v.to_string()).collect();
    seen.sort();
    if let Some(w) = seen.windows(2).find(|w| w[0] == w[1]) {
        return Err(format!("value {} is given twice", w[0]));
    }
    Ok(values)
}

/// Digits after the decimal point in the shortest form of `x`.
fn decimals(x: f64) -> usize {
    let s = format!("{x}");
    s.split_once('.').map_or(0, |(_, frac)| frac.len())
}

/// The base case: the preset with the overrides of `[base]` merged in. Every unknown
/// or mistyped key is reported; `None` if there was one.
fn base_case(base: &toml::Table, report: &mut Report) -> Option<Case> {
    let at_preset = [Step::Key("base"), Step::Key("preset")];
    let case = match base.get("preset") {
        None => preset::paper_case(preset::PaperType::Smooth),
        Some(toml::Value::String(s)) if s == "paper" => preset::paper_case(preset::PaperType::Smooth),
        Some(toml::Value::String(s)) => {
            let hint = did_you_mean(s, ["paper"]);
            report.value(&at_preset, "preset", format!("unknown preset `{s}`{hint}; built in: paper"));
            return None;
        }
        Some(_) => {
            report.value(&at_preset, "preset", "the preset is named by a word, e.g. \"paper\"");
            return None;
        }
    };
    let mut tree = serde_json::to_value(&case).ok()?;
    let mut overrides = base.clone();
    overrides.remove("preset");
    let overrides = serde_json::to_value(&overrides).ok()?;
    let before = report.problems.len();
    merge(&mut tree, &overrides, &mut vec![], report);
    if report.problems.len() > before {
        return None;
    }
    match serde_json::from_value(tree) {
        Ok(case) => Some(case),
        Err(e) => {
            let msg = e.to_string();
            let key = msg.split('`').nth(1).unwrap_or("base").to_string();
            report.key(&[Step::Key("base")], &key, format!("in [base]: {msg}"));
            None
        }
    }
}

/// One step of a path in the model tree.
#[derive(Debug, Clone)]
enum Seg {
    Key(String),
    Index(usize),
}

fn steps(path: &[Seg]) -> Vec<Step<'_>> {
    std::iter::once(Step::Key("base"))
        .chain(path.iter().map(|s| match s {
            Seg::Key(k) => Step::Key(k),
            Seg::Index(i) => Step::Index(*i),
        }))
        .collect()
}

fn dotted(path: &[Seg]) -> String {
    let parts: Vec<String> = path
        .iter()
        .map(|s| match s {
            Seg::Key(k) => k.clone(),
            Seg::Index(i) => i.to_string(),
        })
        .collect();
    parts.join(".")
}

fn kind(v: &Value) -> &'static str {
    match v {
        Value::Null => "nothing",
        Value::Bool(_) => "true or false",
        Value::Number(_) => "a number",
        Value::String(_) => "a word",
        Value::Array(_) => "a list",
        Value::Object(_) => "a table",
    }
}

/// Merges `over` into `into`: tables field by field, lists of tables element by element
/// (each element starting from the preset's first), a table with index keys into the
/// elements it names, anything else replaced. A key the
/// model does not have, or a value of the wrong kind, is reported at its place.
fn merge(into: &mut Value, over: &Value, path: &mut Vec<Seg>, report: &mut Report) {
    match (into, over) {
        (Value::Object(a), Value::Object(b)) => {
            for (k, v) in b {
                path.push(Seg::Key(k.clone()));
                match a.get_mut(k) {
                    Some(slot) => merge(slot, v, path, report),
                    None => {
                        let known: Vec<&str> = a.keys().map(String::as_str).collect();
                        let hint = did_you_mean(k, known.iter().copied());
                        let at = dotted(path);
                        report.key(
                            &steps(path),
                            &at,
                            format!("unknown parameter `{k}`{hint} (known here: {})", known.join(", ")),
                        );
                    }
                }
                path.pop();
            }
        }
        // `layout.spans.0.damping_ratio = 0.01`: list elements by index, as on an axis.
        (Value::Array(a), Value::Object(b)) if b.keys().all(|k| k.parse::<usize>().is_ok()) => {
            for (k, v) in b {
                path.push(Seg::Key(k.clone()));
                match k.parse::<usize>().ok().and_then(|i| a.get_mut(i)) {
                    Some(slot) => merge(slot, v, path, report),
                    None => {
                        let (at, len) = (dotted(path), a.len());
                        report.key(&steps(path), &at, format!("the list has {len} elements: index it with 0..{len}"));
                    }
                }
                path.pop();
            }
        }
        (Value::Array(a), Value::Array(b)) => {
            let template = a.first().filter(|t| t.is_object()).cloned();
            let mut merged = Vec::with_capacity(b.len());
            for (i, item) in b.iter().enumerate() {
                path.push(Seg::Index(i));
                match (&template, item) {
                    (Some(t), Value::Object(_)) => {
                        let mut slot = t.clone();
                        merge(&mut slot, item, path, report);
                        merged.push(slot);
                    }
                    _ => merged.push(item.clone()),
                }
                path.pop();
            }
            *a = merged;
        }
        (slot, v) => {
            let fits = matches!(
                (&*slot, v),
                (Value::Null, _)
                    | (Value::Number(_), Value::Number(_))
                    | (Value::Bool(_), Value::Bool(_))
                    | (Value::String(_), Value::String(_))
            );
            if fits {
                *slot = v.clone();
            } else {
                let at = dotted(path);
                let (want, got) = (kind(slot), kind(v));
                report.value(&steps(path), &at, format!("expects {want}, got {got} `{v}`"));
            }
        }
    }
}
