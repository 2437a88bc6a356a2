//! The verdict of a table: for each bound the cases checked, the violations and the
//! worst case; the failed cases; the warnings. One value for every reader: the console's
//! closing lines, `--json` on stdout and the `--junit` report are three renderings of it.
//! Text only; the command prints and writes.

pub mod bounds;
pub mod warnings;

use crate::report::table::{PeakTable, Text};
use crate::study::Bound;
use bounds::{Breach, CaseLabels, Violation};
use serde::Serialize;
use std::io::Write;
use warnings::WarningNote;

/// Version of the `--json` document's layout (README, "Verdicts for CI").
pub const JSON_SCHEMA: &str = "vtb-verdict/1";

/// What the run or check says, in one word; the exit code follows from it.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Outcome {
    /// Every case ran and every bound held (and no warning was denied).
    Pass,
    /// A bound was exceeded or could not be checked.
    BoundExceeded,
    /// Warnings were given and `--deny-warnings` turns them into a failure.
    WarningsDenied,
    /// A case failed (the others are still written and checked).
    CaseFailed,
}

/// Exit codes of DESIGN.md section 4 (README, "Exit codes"): every case ran and every
/// bound held.
pub const EXIT_OK: u8 = 0;
/// A case failed (the others are still written and checked).
pub const EXIT_FAILED: u8 = 1;
/// The command line or the study file is wrong: nothing ran.
pub const EXIT_USAGE: u8 = 2;
/// A bound was exceeded or could not be checked (or `--deny-warnings` and a warning).
pub const EXIT_BOUND: u8 = 3;
/// A run stopped by SIGINT or SIGTERM (128 + SIGINT, the shell's convention).
pub const EXIT_INTERRUPTED: u8 = 130;

impl Outcome {
    /// The exit code.
    pub fn exit_code(self) -> u8 {
        match self {
            Outcome::Pass => EXIT_OK,
            Outcome::CaseFailed => EXIT_FAILED,
            Outcome::BoundExceeded | Outcome::WarningsDenied => EXIT_BOUND,
        }
    }

    pub fn word(self) -> &'static str {
        match self {
            Outcome::Pass => "PASS",
            Outcome::BoundExceeded => "FAIL (bounds)",
            Outcome::WarningsDenied => "FAIL (warnings denied)",
            Outcome::CaseFailed => "FAIL (failed cases)",
        }
    }
}

/// One bound over the table.
#[derive(Debug, Clone, Serialize)]
pub struct BoundResult {
    /// Position in the study's list of bounds.
    pub index: usize,
    pub column: String,
    pub min: Option<f64>,
    pub max: Option<f64>,
    pub statistic: Option<String>,
    /// The largest relative change allowed in the finer solution (`run.verify`).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub max_change: Option<f64>,
    pub clause: Option<String>,
    /// Rows the bound was checked on (cases that ran, or rows of statistics).
    pub checked: usize,
    pub violations: usize,
    /// The case outside the bound by the most; without violations, the one closest to it.
    pub worst_case: Option<String>,
    /// Its value (none when the worst violation is a value that is missing).
    pub worst_value: Option<f64>,
    /// Why the worst case's value is missing, when it is.
    pub worst_missing: Option<String>,
    pub passed: bool,
}

impl BoundResult {
    /// The bound in symbols: `bridge_acc_en_ms2 <= 3.5`, `p95 of ... <= 3.5`.
    pub fn expression(&self) -> String {
        let column = match &self.statistic {
            Some(s) => format!("{s}({})", self.column),
            None => self.column.clone(),
        };
        let limits = match (self.min, self.max) {
            (Some(lo), Some(hi)) => format!("{lo} <= {column} <= {hi}"),
            (Some(lo), None) => format!("{column} >= {lo}"),
            (None, Some(hi)) => format!("{column} <= {hi}"),
            (None, None) if self.max_change.is_some() => String::new(),
            (None, None) => format!("{column} (no limit)"),
        };
        match self.max_change {
            Some(m) if limits.is_empty() => format!("|{column}_change| <= {m}"),
            Some(m) => format!("{limits}, |change| <= {m}"),
            None => limits,
        }
    }

    /// The bound's name as a JUnit test: its position and expression (two bounds may read
    /// alike: another clause, a statistic).
    pub fn test_name(&self) -> String {
        format!("bound {}: {}", self.index + 1, self.expression())
    }

    /// One console line: the bound, its count, its worst case and value.
    pub fn line(&self) -> String {
        let clause =
            self.clause.as_deref().map_or(String::new(), |c| format!(" ({})", crate::report::plain::one_line(c)));
        let worst = match (&self.worst_case, self.worst_value) {
            (Some(c), Some(v)) => format!("{c} = {}", crate::report::table::number::significant(v, 4)),
            (Some(c), None) => format!("{c}: {}", self.worst_missing.as_deref().unwrap_or("no value")),
            (None, _) => "no value to check".into(),
        };
        let rows = if self.statistic.is_some() { "rows" } else { "cases" };
        if self.passed {
            format!("bound {}{clause}: ok, {} {rows} checked, closest {worst}", self.expression(), self.checked)
        } else {
            format!(
                "bound {}{clause}: EXCEEDED in {} of {} {rows}, worst {worst}",
                self.expression(),
                self.violations,
                self.checked.max(self.violations)
            )
        }
    }
}

/// A case that failed, and why (texts shared with the table).
#[derive(Debug, Clone, Serialize)]
pub struct FailedCase {
    #[serde(serialize_with = "text")]
    pub case: Text,
    #[serde(serialize_with = "text")]
    pub message: Text,
}

/// One violation as the JSON document gives it (texts shared with the table and the
/// bound).
#[derive(Debug, Clone, Serialize)]
pub struct ViolationRecord {
    /// The case's name; none for a table without rows.
    pub case: Option<String>,
    /// Position of the bound in the study's list.
    pub bound: usize,
    #[serde(serialize_with = "text")]
    pub column: Text,
    /// `above`, `below`, `missing` or `unconverged` (then `value` is the relative change
    /// and `limit` the bound's `max_change`).
    pub kind: &'static str,
    pub value: Option<f64>,
    pub limit: Option<f64>,
    /// Why a value is missing.
    #[serde(serialize_with = "optional_text")]
    pub why: Option<Text>,
}

/// A shared text as the string it is (serde's own form for `Arc` needs its `rc` feature).
fn text<S: serde::Serializer>(t: &Text, s: S) -> Result<S::Ok, S::Error> {
    s.serialize_str(t)
}

fn optional_text<S: serde::Serializer>(t: &Option<Text>, s: S) -> Result<S::Ok, S::Error> {
    match t {
        Some(t) => s.serialize_some(&**t),
        None => s.serialize_none(),
    }
}

impl ViolationRecord {
    /// The record of `v`, its case named by `labels`.
    fn of(v: &Violation, labels: &CaseLabels) -> Self {
        let (kind, value, limit, why) = match &v.breach {
            Breach::Above { value, limit } => ("above", Some(*value), Some(*limit), None),
            Breach::Below { value, limit } => ("below", Some(*value), Some(*limit), None),
            Breach::Missing { why } => ("missing", None, None, Some(why.clone())),
            Breach::Unconverged { change, limit } => ("unconverged", Some(*change), Some(*limit), None),
        };
        Self { case: labels.case(v), bound: v.bound, column: v.column.clone(), kind, value, limit, why }
    }
}

/// A verdict's violations, with what names their cases: each given as a
/// [`ViolationRecord`] made as it is written (at a violation per case of a large study,
/// the records at once would be hundreds of MB).
#[derive(Debug, Clone)]
pub struct Violations {
    list: Vec<Violation>,
    labels: CaseLabels,
}

impl Violations {
    pub fn len(&self) -> usize {
        self.list.len()
    }

    pub fn is_empty(&self) -> bool {
        self.list.is_empty()
    }

    /// Each violation's record, in order.
    pub fn records(&self) -> impl Iterator<Item = ViolationRecord> + '_ {
        self.list.iter().map(|v| ViolationRecord::of(v, &self.labels))
    }
}

impl Serialize for Violations {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        s.collect_seq(self.records())
    }
}

/// The verdict of one table.
#[derive(Debug, Clone, Serialize)]
pub struct Verdict {
    pub schema: &'static str,
    pub outcome: Outcome,
    pub exit_code: u8,
    pub study: String,
    /// Rows of the table (cases).
    pub cases: usize,
    pub bounds: Vec<BoundResult>,
    pub violations: Violations,
    pub failed_cases: Vec<FailedCase>,
    pub warnings: Vec<WarningNote>,
    pub deny_warnings: bool,
    /// The files read or written (name -> path).
    pub outputs: std::collections::BTreeMap<String, String>,
}

/// What the verdict is made of.
pub struct VerdictInputs<'a> {
    pub study: &'a str,
    pub table: &'a PeakTable,
    /// The statistics table of a sampled study, which bounds on a statistic are checked on.
    pub stats: Option<&'a PeakTable>,
    pub bounds: &'a [Bound],
    pub violations: Vec<Violation>,
    pub warnings: &'a [WarningNote],
    pub deny_warnings: bool,
}

impl Verdict {
    pub fn new(inputs: VerdictInputs) -> Self {
        let VerdictInputs { study, table, stats, bounds, violations, warnings, deny_warnings } = inputs;
        let labels = CaseLabels::of(table, stats);
        let messages = table.texts(crate::response::schema::Fixed::Message.name()).unwrap_or(&[]);
        let failed_cases: Vec<FailedCase> = table
            .failed_rows()
            .into_iter()
            .map(|i| FailedCase {
                case: table.case_text(i),
                message: messages.get(i).cloned().flatten().unwrap_or_else(|| "".into()),
            })
            .collect();
        let bounds: Vec<BoundResult> = bounds
            .iter()
            .enumerate()
            .map(|(k, b)| {
                let on = if b.statistic.is_some() { stats } else { Some(table) };
                bound_result(k, b, on, &violations, &labels)
            })
            .collect();
        let outcome = if !failed_cases.is_empty() {
            Outcome::CaseFailed
        } else if !violations.is_empty() {
            Outcome::BoundExceeded
        } else if deny_warnings && !warnings.is_empty() {
            Outcome::WarningsDenied
        } else {
            Outcome::Pass
        };
        Self {
            schema: JSON_SCHEMA,
            outcome,
            exit_code: outcome.exit_code(),
            study: study.to_string(),
            cases: table.n_rows(),
            bounds,
            violations: Violations { list: violations, labels },
            failed_cases,
            warnings: warnings.to_vec(),
            deny_warnings,
            outputs: Default::default(),
        }
    }

    /// Adds a warning met after the verdict was made (the outcome follows it under
    /// `--deny-warnings`).
    pub fn add_warning(&mut self, w: &WarningNote) {
        self.warnings.push(w.clone());
        if self.deny_warnings && self.outcome == Outcome::Pass {
            self.outcome = Outcome::WarningsDenied;
            self.exit_code = self.outcome.exit_code();
        }
    }

    /// The one-line verdict the console ends with.
    pub fn verdict_line(&self) -> String {
        let exceeded = self.bounds.iter().filter(|b| !b.passed).count();
        let mut parts = vec![format!("{} cases", self.cases)];
        if !self.bounds.is_empty() {
            parts.push(format!("{} of {} bounds held", self.bounds.len() - exceeded, self.bounds.len()));
        }
        if !self.failed_cases.is_empty() {
            parts.push(format!("{} failed", self.failed_cases.len()));
        }
        if !self.warnings.is_empty() {
            let denied = if self.deny_warnings { ", denied" } else { "" };
            parts.push(format!("{} warning(s){denied}", self.warnings.len()));
        }
        format!("verdict: {} (exit {}): {}: {}", self.outcome.word(), self.exit_code, self.study, parts.join(", "))
    }

    /// The document `--json` prints, written to `w` as it is made: with a violation per
    /// case of a large study it is hundreds of MB, which are never held at once.
    pub fn write_json(&self, w: &mut impl Write) -> std::io::Result<()> {
        serde_json::to_writer_pretty(&mut *w, self).map_err(std::io::Error::other)
    }

    /// The JUnit XML report, written to `w` a test case at a time: one test suite for the
    /// study, a test case per bound that holds, per (bound, case) outside it, per failed
    /// case and, with `--deny-warnings`, per warning; the warnings otherwise in the
    /// suite's `system-out`.
    pub fn write_junit(&self, time_s: f64, w: &mut impl Write) -> std::io::Result<()> {
        let class = format!("vtb.{}", self.study);
        let held = self.bounds.iter().filter(|b| b.passed || b.violations == 0).count();
        let denied = if self.deny_warnings { self.warnings.len() } else { 0 };
        // A suite is never empty: whether every case ran is a test of its own.
        let ran = usize::from(self.failed_cases.is_empty());
        let tests = held + self.violations.len() + ran + self.failed_cases.len() + denied;
        let failures = self.violations.len() + denied;
        let skipped = self.bounds.iter().filter(|b| !b.passed && b.violations == 0).count();
        let errors = self.failed_cases.len();
        writeln!(w, "<?xml version=\"1.0\" encoding=\"UTF-8\"?>")?;
        writeln!(
            w,
            "<testsuites name=\"vtb\" tests=\"{tests}\" failures=\"{failures}\" errors=\"{errors}\" time=\"{time_s:.3}\">"
        )?;
        writeln!(
            w,
            "  <testsuite name=\"{}\" tests=\"{tests}\" failures=\"{failures}\" errors=\"{errors}\" skipped=\"{skipped}\" time=\"{time_s:.3}\">",
            xml_escape(&class),
        )?;
        for b in &self.bounds {
            let name = b.test_name();
            if b.passed {
                w.write_all(test_case(&class, &name, None).as_bytes())?;
            } else if b.violations == 0 {
                w.write_all(test_case(&class, &name, Some(("skipped", "no row to check", ""))).as_bytes())?;
            }
        }
        for v in self.violations.records() {
            let b = &self.bounds[v.bound];
            let case = v.case.as_deref().unwrap_or("(no rows)");
            let name = format!("{} / case {case}", b.test_name());
            let what = match (v.kind, v.value) {
                ("missing", _) => format!("{} cannot be checked: {}", v.column, v.why.as_deref().unwrap_or("")),
                (_, Some(x)) => format!("{} = {x} is {} {}", v.column, v.kind, v.limit.unwrap_or(f64::NAN)),
                _ => v.column.to_string(),
            };
            let body = match &b.clause {
                Some(c) => format!("{what} ({c})"),
                None => what,
            };
            w.write_all(test_case(&class, &name, Some(("failure", "bound exceeded", &body))).as_bytes())?;
        }
        if ran == 1 {
            w.write_all(test_case(&class, &format!("all {} cases ran", self.cases), None).as_bytes())?;
        }
        for f in &self.failed_cases {
            let name = format!("case {}", f.case);
            w.write_all(test_case(&class, &name, Some(("error", "the case failed", &f.message))).as_bytes())?;
        }
        if self.deny_warnings {
            for warning in &self.warnings {
                let name = format!("warning {}", warning.kind);
                w.write_all(test_case(&class, &name, Some(("failure", "warning denied", &warning.text))).as_bytes())?;
            }
        }
        let out: Vec<String> =
            self.warnings.iter().map(|w| format!("warning: {} ({} cases)", w.text, w.cases)).collect();
        writeln!(w, "    <system-out>{}</system-out>", xml_escape(&out.join("\n")))?;
        writeln!(w, "  </testsuite>\n</testsuites>")
    }
}

/// The `--json` document of a command that could not run (usage, input or I/O error, or
/// shards that cannot be merged): the same schema, with `outcome = "error"`, the exit
/// code and the message.
pub fn error_json(message: &str, exit_code: u8) -> String {
    no_verdict_json("error", message, exit_code)
}

/// A JUnit report for a command that could not make a verdict (shards that cannot be
/// merged): one test case with the error, so that a CI reporter shows it.
pub fn error_junit(study: &str, message: &str) -> String {
    let class = format!("vtb.{study}");
    format!(
        "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<testsuites name=\"vtb\" tests=\"1\" failures=\"0\" \
         errors=\"1\" time=\"0\">\n  <testsuite name=\"{}\" tests=\"1\" failures=\"0\" errors=\"1\" skipped=\"0\" \
         time=\"0\">\n{}  </testsuite>\n</testsuites>\n",
        xml_escape(&class),
        test_case(&class, "verdict", Some(("error", "no verdict", message)))
    )
}

/// The `--json` document of a run stopped by Ctrl-C or SIGTERM: `outcome =
/// "interrupted"`, the exit code (130) and what was kept.
pub fn interrupted_json(message: &str, exit_code: u8) -> String {
    no_verdict_json("interrupted", message, exit_code)
}

/// The `--json` document of a command that ended without a verdict: `outcome`, the exit
/// code and the message.
fn no_verdict_json(outcome: &str, message: &str, exit_code: u8) -> String {
    let doc = serde_json::json!({
        "schema": JSON_SCHEMA,
        "outcome": outcome,
        "exit_code": exit_code,
        "error": message,
    });
    serde_json::to_string_pretty(&doc).unwrap_or_default()
}

/// One bound's result over the rows of `table` (`None`: a bound on a statistic of a
/// study without samples, which has no row to check).
fn bound_result(
    index: usize,
    b: &Bound,
    table: Option<&PeakTable>,
    violations: &[Violation],
    labels: &CaseLabels,
) -> BoundResult {
    let mine: Vec<&Violation> = violations.iter().filter(|v| v.bound == index).collect();
    let column = match &b.statistic {
        Some(s) => format!("{}_{s}", b.column),
        None => b.column.clone(),
    };
    let (mut checked, mut closest) = (0, None::<(usize, f64, f64)>);
    if let Some(t) = table {
        let labels_ok = |row: usize| b.statistic.is_some() || t.ran(row);
        let values = t.numbers(&column);
        for row in (0..t.n_rows()).filter(|&r| labels_ok(r)) {
            checked += 1;
            if let Some(v) = values.and_then(|v| v.get(row)).filter(|v| v.is_finite()) {
                let margin = b.max.map_or(f64::INFINITY, |hi| hi - v).min(b.min.map_or(f64::INFINITY, |lo| v - lo));
                if closest.is_none_or(|(_, _, m)| margin < m) {
                    closest = Some((row, v, margin));
                }
            }
        }
    }
    let worst = mine.iter().max_by(|a, c| a.excess().total_cmp(&c.excess()));
    let worst_missing = worst.and_then(|v| v.instead_of_value());
    let (worst_case, worst_value) = match worst {
        Some(v) => (Some(labels.case(v).unwrap_or_else(|| "(no rows)".into())), v.value()),
        None => match (closest, table) {
            (Some((row, v, _)), Some(t)) => (Some(t.case_label(row)), Some(v)),
            _ => (None, None),
        },
    };
    BoundResult {
        index,
        column: b.column.clone(),
        min: b.min,
        max: b.max,
        statistic: b.statistic.clone(),
        max_change: b.max_change,
        clause: b.clause.clone(),
        checked,
        violations: mine.len(),
        worst_case,
        worst_value,
        worst_missing,
        // A bound with no row to check has not been passed (every case failed: exit 1).
        passed: mine.is_empty() && checked > 0,
    }
}

/// `<testcase>` with an optional `<failure>` or `<error>` (element, message, body).
fn test_case(class: &str, name: &str, problem: Option<(&str, &str, &str)>) -> String {
    let head = format!("    <testcase classname=\"{}\" name=\"{}\" time=\"0\"", xml_escape(class), xml_escape(name));
    match problem {
        None => format!("{head}/>\n"),
        Some(("skipped", message, _)) => {
            format!("{head}>\n      <skipped message=\"{}\"/>\n    </testcase>\n", xml_escape(message))
        }
        Some((element, message, body)) => format!(
            "{head}>\n      <{element} message=\"{}\" type=\"{}\">{}</{element}>\n    </testcase>\n",
            xml_escape(message),
            xml_escape(&message.replace(' ', "_")),
            xml_escape(body)
        ),
    }
}

/// Text as XML character data or an attribute value: the five predefined entities, and
/// the control characters XML 1.0 cannot hold dropped.
pub fn xml_escape(text: &str) -> String {
    let mut s = String::with_capacity(text.len());
    for ch in text.chars() {
        match ch {
            '&' => s.push_str("&amp;"),
            '<' => s.push_str("&lt;"),
            '>' => s.push_str("&gt;"),
            '"' => s.push_str("&quot;"),
            '\'' => s.push_str("&apos;"),
            '\n' | '\t' | '\r' => s.push(ch),
            c if (c as u32) < 0x20 || c == '\u{FFFE}' || c == '\u{FFFF}' => {}
            c => s.push(c),
        }
    }
    s
}
