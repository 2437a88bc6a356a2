//! A parsed study file expanded into its cases: the explicit cases and the axes checked
//! key by key, the grid built case by case (explicit cases outermost, in file order, then
//! the axes in file order, the last varying fastest), each case's model checked, and the
//! reasons cases are refused said once each, at the key to edit.

use super::base::base_case;
use super::file::StudyFile;
use super::grid::{BuildError, DesignedCases, Entry, Grid};
use super::locate::{Assignment, culprit_key, locate_parameter};
use super::params::{AxisValue, Param};
use super::report::Report;
use super::source::Step;
use super::values::{axis_value, axis_values, check_bound, check_param};
use super::{MAX_CASES, Problem, Study, StudyCase, check_name};
use serde_json::Value;
use std::collections::{HashMap, HashSet};
use std::path::Path;
use std::sync::Arc;

/// Most distinct reasons for invalid cases listed; the rest are counted.
const MAX_REASONS: usize = 20;

/// The problems of the content (base, cases, axes, bounds, each expanded case), and the
/// study when there were none that keep it from being expanded.
pub(super) fn expand(path: &Path, text: &str, file: StudyFile, report: &mut Report) -> Option<Study> {
    let name = study_name(path, &file, report);
    let base = base_case(&file.base, report).map(|mut b| {
        if let Some(r) = &file.random {
            b.irregularities.random = Some(crate::model::random_track::RandomIrregularity {
                spectrum: r.spectrum.clone(),
                wavelength_m: r.wavelength_m,
                seed: r.seed,
                sample: 0,
                ramp_m: r.ramp_m.unwrap_or(crate::model::random_track::DEFAULT_RAMP_M),
            });
        }
        b
    });
    if file.random.is_some() {
        let axis = file.axes.iter().any(|a| a.name == "irregularity");
        let every_case = !file.cases.is_empty() && file.cases.iter().all(|c| c.contains_key("irregularity"));
        if !(axis || every_case) {
            report.key(
                &[Step::Key("random")],
                "random",
                "`[random]` gives the profile of the cases whose irregularity is random, and some cases of this study \
                 set no `irregularity`: say which are random, with an `irregularity` axis or key (`random`, \
                 `random_and_dip`, ... or `smooth`)",
            );
        }
    }
    if !file.allow_unphysical {
        super::base::implausible_overrides(&file.base, &mut vec![], report);
    }
    if let Some(b) = &base {
        let mut keys: Vec<&str> = file.axes.iter().map(|a| a.name.as_str()).collect();
        keys.extend(file.cases.iter().flat_map(|c| c.keys().map(String::as_str)));
        super::base::unused_overrides(&file.base, b, &keys, report);
    }
    let base_tree = base.as_ref().and_then(|b| serde_json::to_value(b).ok());
    let (mut columns, entries) = explicit_cases(&file, base_tree.as_ref(), report)?;
    let n0_hz = super::en_speeds::base_n0_hz(base.as_ref());
    let axes = axes(&file, base_tree.as_ref(), n0_hz, &mut columns, report);
    check_grid_size(&file, &entries, &axes, report);
    for (i, b) in file.bounds.iter().enumerate() {
        if let Err((field, m)) = check_bound(b) {
            // The column names a bound; another field is named by its own key.
            let key = if field == super::values::BoundField::Column { b.column.as_str() } else { field.key() };
            report.value(&[Step::Key("bound"), Step::Index(i), Step::Key(field.key())], key, m);
        }
    }
    if !report.problems.is_empty() {
        return None;
    }
    let design = Box::new(Grid::new(entries, axes, &columns));
    let cases_of = Arc::new(DesignedCases::new(base?, design, !study_sets_integrator(&file)));
    let cases = build_cases(&cases_of, &file, report);
    super::check_bounds_can_be_met(&file, &columns, &cases, report);
    Some(Study { path: path.into(), text: text.to_string(), name, file, columns, cases })
}

/// The study's name: the file's `name`, or the file name without its extension.
fn study_name(path: &Path, file: &StudyFile, report: &mut Report) -> String {
    let name = file
        .name
        .clone()
        .unwrap_or_else(|| path.file_stem().map_or("study".into(), |s| s.to_string_lossy().into_owned()));
    if let Err(m) = check_name(&name, "study") {
        report.value(&[Step::Key("name")], "name", m);
    } else if name == "." || name == ".." {
        report.value(&[Step::Key("name")], "name", format!("`{name}` cannot name an output folder"));
    }
    name
}

/// The parameter columns the explicit cases set, and each case's name and assignments
/// (one nameless entry without explicit cases); `None` if there are too many.
fn explicit_cases(
    file: &StudyFile,
    base_tree: Option<&Value>,
    report: &mut Report,
) -> Option<(Vec<String>, Vec<Entry>)> {
    if file.cases.len() > MAX_CASES {
        report.key(
            &[Step::Key("case"), Step::Index(MAX_CASES), Step::Key("name")],
            "case",
            format!("the study has {} explicit cases, more than the {MAX_CASES} allowed", file.cases.len()),
        );
        return None;
    }
    let mut columns: Vec<String> = vec![];
    let mut entries: Vec<Entry> = vec![];
    let mut names: HashSet<String> = Default::default();
    for (i, table) in file.cases.iter().enumerate() {
        let mut case_name = format!("case{i}");
        let mut sets = vec![];
        let mut scratch = base_tree.cloned();
        for (k, v) in table {
            let at = [Step::Key("case"), Step::Index(i), Step::Key(k)];
            if k == "name" {
                match v.as_str() {
                    Some(s) => match check_name(s, "case") {
                        Ok(()) => case_name = s.to_string(),
                        Err(m) => report.value(&at, "name", m),
                    },
                    None => report.value(&at, "name", "a case name is text"),
                }
                continue;
            }
            match axis_value(v)
                .and_then(|value| check_param(k, &value, scratch.as_mut(), file.allow_unphysical).map(|_| value))
            {
                Ok(value) => sets.push(Assignment { key: k.clone(), param: Param::parse(k), value }),
                Err(m) => report.value(&at, k, m),
            }
            if !columns.contains(k) {
                columns.push(k.clone());
            }
        }
        if !names.insert(case_name.clone()) {
            let at = [Step::Key("case"), Step::Index(i), Step::Key("name")];
            report.value(&at, "name", format!("two cases are named `{case_name}`"));
        }
        entries.push((case_name, sets));
    }
    if entries.is_empty() {
        entries.push((String::new(), vec![]));
    }
    Some((columns, entries))
}

/// The axes with their values, each checked against the base case; their names are
/// appended to `columns`.
fn axes(
    file: &StudyFile,
    base_tree: Option<&Value>,
    n0_hz: Option<f64>,
    columns: &mut Vec<String>,
    report: &mut Report,
) -> Vec<(String, Vec<AxisValue>)> {
    let mut axes: Vec<(String, Vec<AxisValue>)> = vec![];
    // `[random] samples = N`: an axis `sample` over 0..N-1, the last (fastest) one.
    let too_many = file.random.as_ref().and_then(|r| r.samples).filter(|&n| n > MAX_CASES as u64);
    if let Some(n) = too_many {
        report.value(
            &[Step::Key("random"), Step::Key("samples")],
            "samples",
            format!("samples = {n} is more than the {MAX_CASES} cases a study may have"),
        );
    }
    let shorthand =
        file.random.as_ref().and_then(|r| r.samples).filter(|_| too_many.is_none()).map(|n| super::file::AxisDef {
            name: "sample".into(),
            values: None,
            range: Some(super::file::RangeDef { start: 0.0, stop: n.saturating_sub(1) as f64, step: 1.0 }),
            en1991: None,
        });
    if file.random.as_ref().and_then(|r| r.samples) == Some(0) {
        report.value(&[Step::Key("random"), Step::Key("samples")], "samples", "at least 1 sample");
    }
    if shorthand.as_ref().is_some_and(|_| file.axes.iter().any(|a| a.name == "sample")) {
        report.value(
            &[Step::Key("random"), Step::Key("samples")],
            "samples",
            "give the samples by `[random] samples` or by an axis `sample`, not both",
        );
    }
    for (i, axis) in file.axes.iter().chain(shorthand.iter()).enumerate() {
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
        let field = match (&axis.range, &axis.en1991) {
            (_, Some(_)) => "en1991",
            (Some(_), None) => "range",
            (None, None) => "values",
        };
        let values = match axis_values(axis, n0_hz) {
            Ok(v) => v,
            Err(m) => {
                report.value(&[Step::Key("axis"), Step::Index(i), Step::Key(field)], k, m);
                continue;
            }
        };
        let mut ok = true;
        let mut scratch = base_tree.cloned();
        for (j, v) in values.iter().enumerate() {
            if let Err(m) = check_param(k, v, scratch.as_mut(), file.allow_unphysical) {
                let at = match axis.values {
                    Some(_) => vec![Step::Key("axis"), Step::Index(i), Step::Key("values"), Step::Index(j)],
                    None => vec![Step::Key("axis"), Step::Index(i), Step::Key(field)],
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
    axes
}

/// The number of cases of the grid, refused beyond [`MAX_CASES`].
fn check_grid_size(file: &StudyFile, entries: &[Entry], axes: &[(String, Vec<AxisValue>)], report: &mut Report) {
    let grid: usize = axes.iter().try_fold(entries.len(), |n, (_, v)| n.checked_mul(v.len())).unwrap_or(usize::MAX);
    if grid > MAX_CASES {
        let last = file.axes.len().saturating_sub(1);
        report.key(
            &[Step::Key("axis"), Step::Index(last), Step::Key("name")],
            axes.last().map_or("case", |(n, _)| n.as_str()),
            format!("the study expands to {grid} cases, more than the {MAX_CASES} allowed"),
        );
    }
}

/// Distinct reasons (message, culprit key) for refused cases with the cases they hit, in
/// order of first appearance; the map finds a reason's entry without a scan.
#[derive(Default)]
struct Refusals {
    reasons: Vec<(String, Option<String>, Vec<usize>)>,
    at: HashMap<(String, Option<String>), usize>,
    count: usize,
}

impl Refusals {
    fn add(&mut self, message: String, culprit: Option<String>, case: usize) {
        self.count += 1;
        match self.at.get(&(message.clone(), culprit.clone())) {
            Some(&k) => self.reasons[k].2.push(case),
            None => {
                self.at.insert((message.clone(), culprit.clone()), self.reasons.len());
                self.reasons.push((message, culprit, vec![case]));
            }
        }
    }
}

/// Every case of the design, built and checked; the refused ones reported.
fn build_cases(cases_of: &Arc<DesignedCases>, file: &StudyFile, report: &mut Report) -> Vec<StudyCase> {
    let n_points = cases_of.design.len();
    let mut cases = Vec::with_capacity(n_points);
    let mut refused = Refusals::default();
    let mut facts = super::case::SharedFacts::default();
    // Each kept case's name as a hash: the names themselves are made again when read.
    let mut name_hashes = Vec::with_capacity(n_points);
    for point in 0..n_points {
        let assignments = cases_of.design.assignments(point);
        match cases_of.build_from(&assignments) {
            Ok(valid) => {
                let name = cases_of.design.case_name(point);
                name_hashes.push(super::fingerprint::fnv1a(name.as_bytes()));
                cases.push(StudyCase::new(point, &valid, &mut facts, cases_of));
            }
            Err(error) => {
                // An apply error names its study keys; a model error its parameters.
                let (message, keys) = match error {
                    BuildError::Apply(e) => (e.message, e.keys),
                    BuildError::Model(e) => {
                        let keys = culprit_of(&e, &assignments, report, file);
                        (e.to_string(), keys)
                    }
                };
                let culprit = keys.into_iter().next();
                refused.add(message, culprit, point);
            }
        }
    }
    report_refusals(refused, cases.len(), file, report);
    make_names_unique(&mut cases, &name_hashes);
    cases
}

/// Names made from values can meet (a value written two ways, a character replaced):
/// then the cases whose name another case has too get their index after it,
/// `dip speed_ms=20 #12`; the others, and every explicit `[[case]]` name, are kept.
///
/// Found without holding every name: the cases whose names' hashes (`name_hashes`, one
/// per case) meet are the only ones whose names can, and only their names are compared.
fn make_names_unique(cases: &mut [StudyCase], name_hashes: &[u64]) {
    let mut hashes: HashMap<u64, u32> = HashMap::with_capacity(name_hashes.len());
    for h in name_hashes {
        *hashes.entry(*h).or_default() += 1;
    }
    let mut count: HashMap<String, usize> = HashMap::new();
    let candidates: Vec<usize> = (0..cases.len()).filter(|&i| hashes[&name_hashes[i]] > 1).collect();
    for &i in &candidates {
        *count.entry(cases[i].name()).or_default() += 1;
    }
    for &i in &candidates {
        if count[&cases[i].name()] > 1 {
            cases[i].tell_apart();
        }
    }
}

/// Whether the study file sets the integrator anywhere: in `[base]`, a case or an axis.
fn study_sets_integrator(file: &StudyFile) -> bool {
    // TOML's dotted keys (`run.integrator.gamma = 0.6`) are nested tables when read.
    let sets = |t: &toml::Table| t.get("run").and_then(|r| r.as_table()).is_some_and(|r| r.contains_key("integrator"));
    sets(&file.base) || file.cases.iter().any(sets) || file.axes.iter().any(|a| a.name.starts_with("run.integrator"))
}

/// The study key to blame for a model error (as a one-key list, or none).
fn culprit_of(
    e: &crate::model::ModelError,
    assignments: &[Assignment],
    report: &Report,
    file: &StudyFile,
) -> Vec<String> {
    culprit_key(&e.parameters(), assignments, report.map, file).into_iter().collect()
}

/// The same reason for many cases is said once, with the cases it hits.
fn report_refusals(refused: Refusals, n_valid: usize, file: &StudyFile, report: &mut Report) {
    let n_cases = n_valid + refused.count;
    let n_reasons = refused.reasons.len();
    if n_reasons > MAX_REASONS {
        let hidden: usize = refused.reasons[MAX_REASONS..].iter().map(|(_, _, c)| c.len()).sum();
        report.problems.push(Problem {
            at: None,
            key: None,
            message: format!(
                "and {} more reasons like those above, in {hidden} more cases (fix those first)",
                n_reasons - MAX_REASONS
            ),
        });
    }
    for (message, culprit, hit) in refused.reasons.into_iter().take(MAX_REASONS) {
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
        let at = culprit.as_deref().and_then(|key| locate_parameter(report.map, key, file));
        report.problems.push(Problem { at, key: culprit, message });
    }
}
