//! Study files: a base model, axes and explicit cases expanded into a grid, bounds.
//!
//! Expansion order (fixed by `tests/study_grid.rs`): explicit cases outermost, in file
//! order; then the axes in file order, the last axis varying fastest, as nested loops.

mod base;
mod case;
mod en_speeds;
mod error;
mod expand;
pub mod file;
pub mod fingerprint;
mod grid;
mod locate;
pub mod params;
mod report;
pub mod source;
mod values;

pub use case::{CaseFacts, CaseGrid, CaseNames, CaseValues, StudyCase, model_fingerprint, shared_warnings};
pub use error::{Problem, StudyError};
pub use file::{Bound, StudyFile};
pub use grid::EN_INTEGRATOR;
pub use params::{AxisValue, Param};

use report::{Report, check_structure};
use source::{SourceMap, Step};
use std::path::{Path, PathBuf};

/// Largest grid accepted; a larger one is almost surely a mistyped range.
pub const MAX_CASES: usize = 100_000;

/// Largest study file read (bytes): a study of many cases is a few axes, not a long file.
pub const MAX_STUDY_BYTES: u64 = 16 << 20;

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
        use std::io::Read;
        let read = |reason| StudyError::Read { path: path.into(), reason };
        let file = std::fs::File::open(path).map_err(read)?;
        let mut bytes = vec![];
        file.take(MAX_STUDY_BYTES + 1).read_to_end(&mut bytes).map_err(read)?;
        let problem = |message: String| StudyError::Problems {
            path: path.into(),
            problems: vec![Problem { at: None, key: None, message }],
        };
        if bytes.len() as u64 > MAX_STUDY_BYTES {
            return Err(problem(format!(
                "larger than {} MiB: not a study file (a study of many cases is written with axes)",
                MAX_STUDY_BYTES >> 20
            )));
        }
        let text = String::from_utf8(bytes).map_err(|e| {
            problem(format!("not UTF-8 text (byte {} is not): a study file is TOML", e.utf8_error().valid_up_to()))
        })?;
        Self::from_text(path, &text)
    }

    /// As [`Study::load`], from text already read; `path` names it in messages. Every
    /// problem of the file is reported at once, each with its line and column.
    pub fn from_text(path: &Path, text: &str) -> Result<Self, StudyError> {
        let fail = |problems: Vec<Problem>| StudyError::Problems { path: path.into(), problems };
        if text.lines().all(|l| l.trim().is_empty() || l.trim_start().starts_with('#')) {
            return Err(fail(vec![Problem {
                at: None,
                key: None,
                message: "the study file is empty (or only comments): it needs at least a [base], a [[case]] or an \
                          [[axis]]; to run the paper's example, give `[base]` with `preset = \"paper\"`"
                    .into(),
            }]));
        }
        // A file of more cases than any study may have is refused before it is parsed (the
        // parsed document takes about 100 times the text's size).
        let headers = text.lines().filter(|l| l.trim() == "[[case]]").count();
        if headers > MAX_CASES {
            return Err(fail(vec![Problem {
                at: None,
                key: Some("case".into()),
                message: format!(
                    "the study has {headers} [[case]] entries, more than the {MAX_CASES} cases allowed; write a \
                     large study with axes"
                ),
            }]));
        }
        let map = SourceMap::parse(text).map_err(|(at, message)| fail(vec![Problem { at, key: None, message }]))?;
        let mut report = Report { map: &map, problems: vec![] };
        check_structure(&mut report);
        if !report.problems.is_empty() {
            return Err(fail(report.finish()));
        }
        let file: StudyFile = map.deserialize().map_err(|(at, message)| {
            let key = at.and_then(|a| key_on_line(text, a.line));
            let word = at.and_then(|a| word_on_line(text, a.line));
            let message = explain_untagged(&plain_serde(&message), word.as_deref());
            fail(vec![Problem { at, key, message }])
        })?;
        let study = expand::expand(path, text, file, &mut report);
        match study {
            Some(study) if report.problems.is_empty() => Ok(study),
            _ => Err(fail(report.finish())),
        }
    }

    pub fn bounds(&self) -> &[Bound] {
        &self.file.bounds
    }
}

/// Characters a case or study name cannot hold: path separators (names become file and
/// folder names), the comma (`--case A,B` separates names), and what breaks a Markdown
/// table or HTML (`|`, `<`, `>`, `` ` ``).
pub const NAME_FORBIDDEN: [char; 7] = ['/', '\\', ',', '|', '<', '>', '`'];

/// Whether `name` can name a case or a study (`what`); if not, why not.
fn check_name(name: &str, what: &str) -> Result<(), String> {
    if name.is_empty() {
        return Err(format!("a {what} name cannot be empty (leave `name` out for the default)"));
    }
    if name.trim() != name {
        return Err(format!("the {what} name `{name}` starts or ends with a space"));
    }
    if let Some(c) = name.chars().find(|c| c.is_control()) {
        return Err(format!("the {what} name {name:?} holds a control character ({c:?}): one line of text, please"));
    }
    if let Some(c) = name.chars().find(|c| NAME_FORBIDDEN.contains(c)) {
        return Err(format!(
            "`{c}` cannot be in a {what} name (`{name}`): names become file names, are picked with --case A,B and \
             are written into Markdown tables; use letters, digits, spaces and - _ . + ( ) = instead"
        ));
    }
    Ok(())
}

/// The key written on line `line` (1-based) of `text`: what stands before its `=`.
fn key_on_line(text: &str, line: usize) -> Option<String> {
    let (key, _) = text.lines().nth(line.checked_sub(1)?)?.split_once('=')?;
    let key = key.trim().trim_matches('"');
    (!key.is_empty() && !key.starts_with('[')).then(|| key.to_string())
}

/// The quoted word written after the `=` on line `line` (1-based) of `text`, if any.
fn word_on_line(text: &str, line: usize) -> Option<String> {
    let (_, value) = text.lines().nth(line.checked_sub(1)?)?.split_once('=')?;
    let value = value.trim();
    let word = value.strip_prefix('"')?.split('"').next()?;
    Some(word.to_string())
}

/// serde's "data did not match any variant of untagged enum X" for the model's
/// word-or-value parameters, with the words they take (and the nearest to `word`): the
/// contact law, a span's damping rule, a random spectrum's name.
pub(crate) fn explain_untagged(message: &str, word: Option<&str>) -> String {
    use crate::model::{layout::DampingRule, random_track::NamedSpectrum, settings::ContactModel};
    let Some(name) = message.strip_prefix("data did not match any variant of untagged enum ") else {
        return message.to_string();
    };
    let probe = |v: serde_json::Value| -> Option<String> {
        let error = match name.trim() {
            "Contact" => serde_json::from_value::<ContactModel>(v).err(),
            "DampingRatio" => serde_json::from_value::<DampingRule>(v).err(),
            "Spectrum" => serde_json::from_value::<NamedSpectrum>(v).err(),
            _ => None,
        }?;
        let text = error.to_string();
        Some(text.split_once("expected ").map_or(text.clone(), |(_, names)| names.to_string()))
    };
    let Some(names) = probe(serde_json::Value::String(word.unwrap_or("").to_string())) else {
        return message.to_string();
    };
    let other = match name.trim() {
        "Contact" => ", or a table `{ model = \"hertz\", hertz_constant_m_per_n_2_3 = ... }`",
        "DampingRatio" => ", or a number (a fraction of critical, 0.01 = 1 %)",
        "Spectrum" => ", or a table `{ table = [[wavenumber_rad_per_m, psd], ...] }`",
        _ => "",
    };
    let all: Vec<String> =
        names.trim_start_matches("one of ").split(", ").map(|n| n.trim_matches('`').to_string()).collect();
    // An alias (`fra_class1` beside `fra_class_1`) is not listed.
    let is_alias = |n: &String| {
        let (head, digit) = n.split_at(n.len().saturating_sub(1));
        digit.chars().all(|c| c.is_ascii_digit()) && all.contains(&format!("{head}_{digit}"))
    };
    let words: Vec<&String> = all.iter().filter(|n| !is_alias(n)).collect();
    let listed = words.iter().map(|w| format!("`{w}`")).collect::<Vec<_>>().join(", ");
    match word {
        Some(w) => {
            let hint = source::did_you_mean(w, words.iter().map(|s| s.as_str()));
            format!("unknown word `{w}`{hint} (it takes {listed}{other})")
        }
        None => format!("it takes {listed}{other}"),
    }
}

/// serde's "invalid type: string \"3.5\", expected f64" as "expects a number, got the
/// text \"3.5\"".
fn plain_serde(message: &str) -> String {
    let Some((got, expected)) = message.strip_prefix("invalid type: ").and_then(|m| m.split_once(", expected ")) else {
        return message.to_string();
    };
    let want = match expected.trim() {
        "f64" | "f32" => "a number",
        "usize" | "u64" | "u32" | "i64" => "a whole number",
        "a string" => "a word (in quotes)",
        other => other,
    };
    let want = match want {
        "a sequence" => {
            "a list (each `case`, `axis` and `bound` is a section of its own: [[case]], [[axis]], [[bound]])"
        }
        other => other,
    };
    let number = want.starts_with("a number") || want.starts_with("a whole number");
    let got = match got.strip_prefix("string ") {
        Some(t) if number => format!("the text {t} (numbers go without quotes)"),
        Some(t) => format!("the text {t}"),
        None => got.to_string(),
    };
    format!("expects {want}, got {got}")
}

/// A bound on a column that some case cannot give a value (a bridge column without
/// spans, a car-body column of moving forces) would fail that case after the whole run:
/// refused before anything runs.
/// A bound on a statistic needs random-track samples, and as many as the statistic needs
/// for a value: one that could never be checked is refused before any case runs.
fn check_statistic_bounds(file: &StudyFile, columns: &[String], cases: &[StudyCase], report: &mut Report) {
    use crate::response::statistics::Statistic;
    let bounds: Vec<(usize, &'static Statistic)> = file
        .bounds
        .iter()
        .enumerate()
        .filter_map(|(i, b)| Some((i, Statistic::parse(b.statistic.as_deref()?)?)))
        .collect();
    if bounds.is_empty() {
        return;
    }
    // The samples of a row of the statistics table: the sample column's distinct values.
    let samples = columns.iter().position(|c| c == "sample").map(|k| {
        let mut values: Vec<String> = cases.iter().filter_map(|c| c.value(k)).map(|v| v.to_string()).collect();
        values.sort();
        values.dedup();
        values.len()
    });
    for (i, st) in bounds {
        let at = [Step::Key("bound"), Step::Index(i), Step::Key("statistic")];
        let (fewest, why) = st.min_samples;
        match samples {
            None => report.value(
                &at,
                "statistic",
                format!(
                    "a bound on the statistic `{}` needs random-track samples (`[random] samples = N` or a `sample` \
                     axis), and this study has none: it could never be checked",
                    st.name
                ),
            ),
            Some(n) if n < fewest => report.value(
                &at,
                "statistic",
                format!(
                    "`{}` needs at least {fewest} samples per row ({why}), and this study has {n}: a bound on it could \
                     never be checked; give `[random] samples = {fewest}` or more",
                    st.name
                ),
            ),
            _ => {}
        }
    }
}

/// A bound with `max_change` needs cases solved twice (`run.verify`): without one it could
/// never be checked, and is refused before any case runs.
fn check_change_bounds(file: &StudyFile, cases: &[StudyCase], report: &mut Report) {
    if cases.iter().any(|c| c.facts.verify.is_some()) {
        return;
    }
    for (i, b) in file.bounds.iter().enumerate() {
        if b.max_change.is_some() {
            report.value(
                &[Step::Key("bound"), Step::Index(i), Step::Key("max_change")],
                "max_change",
                format!(
                    "`max_change` bounds the change of `{}` between each case's solution and a finer one, and no \
                     case of this study is solved twice: set `run.verify = {{ time_step = 0.5 }}` in [base]",
                    b.column
                ),
            );
        }
    }
}

fn check_bounds_can_be_met(file: &StudyFile, columns: &[String], cases: &[StudyCase], report: &mut Report) {
    check_statistic_bounds(file, columns, cases, report);
    check_change_bounds(file, cases, report);
    for (i, b) in file.bounds.iter().enumerate() {
        let Some(col) = crate::response::columns::peak_column(&b.column) else { continue };
        let mut why = None;
        // The cases without a value, and the first five by name (names are made when
        // asked for: not every one of up to 100,000).
        let missing: Vec<&StudyCase> = cases
            .iter()
            .filter(|c| match c.facts.meets(col.needs) {
                Ok(()) => false,
                Err(w) => {
                    why.get_or_insert(w);
                    true
                }
            })
            .collect();
        if let Some(why) = why {
            let shown: Vec<String> = missing.iter().take(5).map(|c| c.name()).collect();
            let more = if missing.len() > 5 { format!(" and {} more", missing.len() - 5) } else { String::new() };
            report.value(
                &[Step::Key("bound"), Step::Index(i), Step::Key("column")],
                &b.column,
                format!(
                    "`{}` has no value in {} of {} cases ({}{more}): {why}; a bound on it could never pass there",
                    b.column,
                    missing.len(),
                    cases.len(),
                    shown.join(", ")
                ),
            );
        }
    }
}
