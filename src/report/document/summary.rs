//! `summary.md`: the Table-1 layout for a few cases, extremes for many, and the bounds.

use crate::report::table::{ColumnData, PeakTable};
use crate::report::verdict::bounds::{CaseLabels, Violation};
use crate::response::schema::{Column, Fixed, PEAK_COLUMNS, Statistic};
use crate::study::Bound;
use std::fmt::Write;

/// Up to this many cases, the summary shows every case as a column.
pub const TABLE_LAYOUT_MAX_CASES: usize = 8;

/// Context printed above the tables.
pub struct SummaryHeader<'a> {
    pub name: &'a str,
    pub description: Option<&'a str>,
    pub wall_s: f64,
    pub threads: usize,
    /// Which part of each run the peaks come from, in words.
    pub peak_window: &'a str,
    /// How the cases start, in words.
    pub initial_state: &'a str,
    /// How `bridge_acc_en_ms2` is taken, in words.
    pub en_band: &'a str,
    /// `(I, N)` when the table is shard I of N of the study.
    pub shard: Option<(usize, usize)>,
}

/// How `cases` start, in words.
pub fn initial_state_words(cases: &[crate::study::StudyCase]) -> String {
    use crate::model::settings::InitialState;
    let rest = cases.iter().filter(|c| c.facts.initial_state == InitialState::Rest).count();
    let vehicles = cases.iter().any(|c| c.facts.meets(crate::response::columns::Needs::Vehicle).is_ok());
    let equilibrium = match vehicles {
        true => "from the static equilibrium of the vehicle standing on the track (no start-up transient)",
        false => "from the static deflection under the moving forces where they stand (no start-up transient)",
    };
    let at_rest = "at rest in the unloaded position, the wheel loads applied at once (run.initial_state = \"rest\")";
    match rest {
        0 => format!("Each case starts {equilibrium}."),
        r if r == cases.len() => format!("Each case starts {at_rest}."),
        r => format!("{} cases start {equilibrium}; {r} start {at_rest}.", cases.len() - r),
    }
}

/// How `bridge_acc_en_ms2` is taken in `cases`, in words.
pub fn en_band_words(cases: &[crate::study::StudyCase]) -> String {
    use crate::model::observation::EnBand;
    let lowpass = cases.iter().filter(|c| c.facts.en_band == EnBand::Lowpass).count();
    let modal = "the acceleration of the bridge beam's own bending modes up to the EN 1990 A2 cut-off (A2.4.4.2.1: \
                 max(30 Hz, 1.5 n0, n3)), the deck's acceleration projected on each bare-deck mode in the band \
                 (observation.en_band = \"modal\")";
    let filtered = "the deck acceleration through a zero-phase low-pass, flat up to the EN 1990 A2 cut-off (A2.4.4.2.1: \
                    max(30 Hz, 1.5 n0, n3)) and a raised-cosine roll-off to zero at the beam's next mode or 1.5 x the \
                    cut-off (observation.en_band = \"lowpass\")";
    match lowpass {
        0 => format!("`bridge_acc_en_ms2` is {modal}."),
        l if l == cases.len() => format!("`bridge_acc_en_ms2` is {filtered}."),
        l => format!("`bridge_acc_en_ms2` is, in {} cases, {modal}; in {l}, {filtered}.", cases.len() - l),
    }
}

/// The peak windows of `cases` in words: one sentence if all cases share it.
pub fn peak_window_words(cases: &[crate::study::StudyCase]) -> String {
    use crate::model::observation::PeakWindow;
    let mut kinds: Vec<(PeakWindow, u64)> = cases
        .iter()
        .map(|c| {
            let window = c.facts.peak_window;
            (window, if window == PeakWindow::Passage { c.facts.approach_m.to_bits() } else { 0 })
        })
        .collect();
    kinds.sort_by_key(|(w, a)| (w.name(), *a));
    kinds.dedup();
    let words = |(w, a): (PeakWindow, u64)| match w {
        PeakWindow::Passage => format!(
            "the bridge passage, from when the first wheel is {} m before the first bridge end until the last wheel \
             is {} m past the last one (observation.peak_window = \"passage\", observation.approach_m = {})",
            f64::from_bits(a),
            f64::from_bits(a),
            f64::from_bits(a)
        ),
        PeakWindow::WholeRun => "the whole run (observation.peak_window = \"whole_run\")".to_string(),
    };
    match kinds.as_slice() {
        [one] => format!("Peaks are taken over {}.", words(*one)),
        _ => format!(
            "Peaks are taken over each case's window: {}.",
            kinds.iter().map(|k| words(*k)).collect::<Vec<_>>().join("; or ")
        ),
    }
}

/// A peak for people: `digits` significant digits, `-` for none.
pub fn fmt(v: Option<f64>, digits: usize) -> String {
    v.map_or("-".into(), |v| crate::report::table::number::significant(v, digits))
}

/// The summary's section: per combination of the other parameters, n and mean / p95 /
/// 95 % bound of p95 of the main columns.
pub fn statistics_section(stats: &PeakTable, parameters: &[String]) -> String {
    use std::fmt::Write;
    let others: Vec<&String> = parameters.iter().filter(|p| *p != crate::report::table::stats::SAMPLE).collect();
    let mut s = String::from(
        "\n## Statistics over the random-track samples\n\nPer combination of the other parameters \
         (`stats.parquet`, `stats.csv` hold every column): mean / p95 / the one-sided 95 % upper bound of p95 \
         from the order statistics (Wilks; the sample maximum with 59 samples, `-` with fewer).\n\n",
    );
    let shown: Vec<&str> = PEAK_COLUMNS
        .iter()
        .filter(|c| c.sample_summary)
        .filter(|&peak| {
            let mean = Column::Statistic { peak, statistic: Statistic::named("mean") };
            stats.numbers_of(&mean).is_some_and(|v| v.iter().any(|x| x.is_some()))
        })
        .map(|c| c.name)
        .collect();
    let head: Vec<String> = others
        .iter()
        .map(|p| p.to_string())
        .chain(["n".to_string()])
        .chain(shown.iter().map(|c| c.to_string()))
        .collect();
    let _ = writeln!(s, "| {} |", head.join(" | "));
    let _ = writeln!(s, "|{}", "---|".repeat(head.len()));
    let fmt = |v: Option<f64>| fmt(v, 4);
    let n = match stats.get(&Column::Fixed(Fixed::SampleCount)) {
        Some(ColumnData::Index(v)) => v.clone(),
        _ => vec![],
    };
    for r in 0..stats.n_rows() {
        let mut cells: Vec<String> = others
            .iter()
            .map(|p| match stats.column(p) {
                Some(ColumnData::Number(v)) => v.get(r).map_or("-".to_string(), |x| x.to_string()),
                Some(ColumnData::Text(v)) => v[r].as_deref().unwrap_or_default().to_string(),
                _ => String::new(),
            })
            .collect();
        cells.push(n.get(r).map_or(String::new(), |n| n.to_string()));
        for c in &shown {
            let get = |stat: &str| stats.numbers(&format!("{c}_{stat}")).and_then(|v| v.get(r));
            cells.push(format!(
                "{} / {} / {}",
                fmt(get(Statistic::named("mean").name)),
                fmt(get(Statistic::named("p95").name)),
                fmt(get(Statistic::named("p95_upper95").name))
            ));
        }
        let _ = writeln!(s, "| {} |", cells.join(" | "));
    }
    s
}

/// The summary as Markdown: the header, the peaks (every case as a column for a few
/// cases, the extremes and their cases for many), the bounds, the failed cases.
pub fn summary_markdown(
    head: &SummaryHeader,
    table: &PeakTable,
    bounds: &[Bound],
    violations: &[Violation],
    labels: &CaseLabels,
) -> String {
    let mut s = header(head, table);
    if table.n_rows() <= TABLE_LAYOUT_MAX_CASES {
        s.push_str(&case_columns(table));
    } else {
        s.push_str(&extremes(table));
    }
    if !bounds.is_empty() {
        s.push_str(&bounds_section(bounds, violations, labels));
    }
    let failed = table.failed_rows();
    if !failed.is_empty() {
        let _ = writeln!(s, "\n## Failed cases\n");
        for &i in &failed {
            let _ = writeln!(s, "- case {}: {}", table.case_label(i), table.message(i).unwrap_or_default());
        }
    }
    s
}

/// Title, description, shard notice and what the numbers mean.
fn header(head: &SummaryHeader, table: &PeakTable) -> String {
    let mut s = String::new();
    let n = table.n_rows();
    let _ = writeln!(s, "# {}\n", head.name);
    if let Some(d) = head.description {
        let _ = writeln!(s, "{}\n", crate::report::plain::paragraph(d));
    }
    if let Some((i, k)) = head.shard {
        let _ = writeln!(
            s,
            "**This is shard {i}/{k} of the study, not the whole study**: {n} of its cases. Merge the shards \
             with `vtb merge DIR... --out DIR` for the study's table and verdict.\n"
        );
    }
    let _ = writeln!(
        s,
        "{n} cases, {} failed, in {:.1} s on {} threads. {} Peaks: displacement = largest downward value, \
         acceleration = largest absolute value. {} The time with a wheel in tension (`contact_loss_s`) is counted \
         over the whole run. {}\n",
        table.failed_rows().len(),
        head.wall_s,
        head.threads,
        head.initial_state,
        head.peak_window,
        head.en_band
    );
    s
}

/// The Table-1 layout: one row per peak column, one column per case.
fn case_columns(table: &PeakTable) -> String {
    let mut s = String::new();
    let n = table.n_rows();
    let _ = writeln!(s, "| response | {} |", table.case_labels().join(" | "));
    let _ = writeln!(s, "|---|{}", "---|".repeat(n));
    for col in PEAK_COLUMNS {
        let values = table.numbers(col.name).unwrap_or(&crate::report::table::NO_NUMBERS);
        let cells: Vec<String> = (0..n).map(|i| fmt(values.get(i), col.digits)).collect();
        let _ = writeln!(s, "| {} | {} |", col.label, cells.join(" | "));
    }
    let (from, to) = (
        table.numbers(Fixed::WindowStart.name()).unwrap_or(&crate::report::table::NO_NUMBERS),
        table.numbers(Fixed::WindowEnd.name()).unwrap_or(&crate::report::table::NO_NUMBERS),
    );
    let cells: Vec<String> = (0..n)
        .map(|i| match (from.get(i), to.get(i)) {
            (Some(a), Some(b)) => format!("{a:.3}-{b:.3}"),
            _ => "-".into(),
        })
        .collect();
    let _ = writeln!(s, "| Peak window (s) | {} |", cells.join(" | "));
    s
}

/// For many cases: each peak column's largest and smallest value, with its case.
fn extremes(table: &PeakTable) -> String {
    let mut s = "| response | largest | case | smallest | case |\n|---|---|---|---|---|\n".to_string();
    for col in PEAK_COLUMNS {
        let values = table.numbers(col.name).unwrap_or(&crate::report::table::NO_NUMBERS);
        let pick = |better: fn(f64, f64) -> bool| {
            values.iter().enumerate().filter_map(|(i, v)| v.map(|v| (i, v))).fold(
                None,
                |acc: Option<(usize, f64)>, (i, v)| match acc {
                    Some((_, w)) if !better(v, w) => acc,
                    _ => Some((i, v)),
                },
            )
        };
        let hi = pick(|a, b| a > b);
        let lo = pick(|a, b| a < b);
        let label = |p: Option<(usize, f64)>| p.map_or("-".to_string(), |(i, _)| describe(table, i));
        let _ = writeln!(
            s,
            "| {} | {} | {} | {} | {} |",
            col.label,
            fmt(hi.map(|p| p.1), col.digits),
            label(hi),
            fmt(lo.map(|p| p.1), col.digits),
            label(lo)
        );
    }
    s
}

/// Each bound, its clause, how many cases break it and the worst of them.
fn bounds_section(bounds: &[Bound], violations: &[Violation], labels: &CaseLabels) -> String {
    let mut s = "\n## Bounds\n\n| column | bound | clause | violations | worst |\n|---|---|---|---|---|\n".to_string();
    for (k, b) in bounds.iter().enumerate() {
        let mine: Vec<&Violation> = violations.iter().filter(|v| v.bound == k).collect();
        let worst = mine.iter().max_by(|a, c| a.excess().total_cmp(&c.excess())).map_or("-".into(), |v| {
            let case = labels.case(v).map_or(String::new(), |c| format!(" (case {c})"));
            match (&v.breach, v.value()) {
                (crate::report::verdict::bounds::Breach::Unconverged { change, .. }, _) => {
                    format!("changes {}{case}", crate::report::verdict::bounds::percent(*change))
                }
                (_, Some(x)) => format!("{}{case}", crate::report::table::number::significant(x, 4)),
                (_, None) => format!("no value{case}"),
            }
        });
        let mut range = match (b.min, b.max) {
            (Some(lo), Some(hi)) => format!("{lo} to {hi}"),
            (Some(lo), None) => format!(">= {lo}"),
            (None, Some(hi)) => format!("<= {hi}"),
            (None, None) => String::new(),
        };
        if let Some(m) = b.max_change {
            let sep = if range.is_empty() { "" } else { ", " };
            range = format!("{range}{sep}change <= {} %", 100.0 * m);
        }
        if range.is_empty() {
            range = "-".into();
        }
        let _ = writeln!(
            s,
            "| {} | {range} | {} | {} | {worst} |",
            b.column,
            crate::report::plain::one_line(b.clause.as_deref().unwrap_or("")),
            if mine.is_empty() { "none".to_string() } else { mine.len().to_string() }
        );
    }
    s
}

/// `label (param = value, ...)` of row `i`.
fn describe(table: &PeakTable, i: usize) -> String {
    let label = table.case_label(i);
    let mut parts = vec![];
    // The parameter columns sit between `case` and the first peak column.
    for (name, _) in table.columns.iter().skip(2) {
        if matches!(Column::parse(name), Column::Peak(_)) {
            break;
        }
        let v = match table.column(name) {
            Some(crate::report::table::ColumnData::Number(v)) => v.get(i).map(|x| format!("{x}")),
            Some(crate::report::table::ColumnData::Text(v)) => v[i].as_deref().map(str::to_string),
            Some(crate::report::table::ColumnData::Values { values, words }) => match values.get(i) {
                Some(crate::study::AxisValue::Number(x)) if !words => Some(format!("{x}")),
                Some(v) if *words => Some(v.to_string()),
                _ => None,
            },
            _ => None,
        };
        if let Some(v) = v {
            parts.push(format!("{name} = {v}"));
        }
    }
    if parts.is_empty() { label } else { format!("{label} ({})", parts.join(", ")) }
}

/// Beside the paper's printed Table 1: for each row that is the paper's example of one of
/// its four types exactly (`rows`: the row and the paper's values of
/// [`PAPER_TABLE1_COLUMNS`]), the paper's value, vtb's and their difference.
pub fn paper_section(table: &PeakTable, rows: &[(usize, [f64; 7])]) -> String {
    use crate::model::preset::PAPER_TABLE1_COLUMNS;
    if rows.is_empty() {
        return String::new();
    }
    let mut s =
        "\n## Beside the paper's Table 1\n\nThe paper's printed values, vtb's on the same model, mesh and step, and \
                 their difference (vtb - paper) / paper. Why some rows differ, and what a converged mesh and step \
                 give: [docs/paper-table1.md](../../docs/paper-table1.md).\n\n"
            .to_string();
    let head: Vec<String> = rows.iter().map(|(r, _)| format!("{} paper | vtb | diff", table.case_label(*r))).collect();
    let _ = writeln!(s, "| response | {} |", head.join(" | "));
    let _ = writeln!(s, "|---|{}", "---|---|---|".repeat(rows.len()));
    for (k, name) in PAPER_TABLE1_COLUMNS.iter().enumerate() {
        let col = crate::response::schema::peak_column(name);
        let (label, digits) = col.map_or((*name, 4), |c| (c.label, c.digits));
        let values = table.numbers(name).unwrap_or(&crate::report::table::NO_NUMBERS);
        let cells: Vec<String> = rows
            .iter()
            .map(|(r, paper)| {
                let want = paper[k];
                match values.get(*r) {
                    Some(v) => format!(
                        "{} | {} | {:+.1} %",
                        crate::report::table::number::significant(want, 4),
                        crate::report::table::number::significant(v, digits),
                        100.0 * (v - want) / want
                    ),
                    None => format!("{} | - | -", crate::report::table::number::significant(want, 4)),
                }
            })
            .collect();
        let _ = writeln!(s, "| {label} | {} |", cells.join(" | "));
    }
    s
}

/// Each kind of warning once: its words, and which cases it concerns.
pub fn warnings_section(notes: &[crate::report::verdict::warnings::WarningNote]) -> String {
    if notes.is_empty() {
        return String::new();
    }
    let mut s = "\n## Warnings\n\n".to_string();
    for n in notes {
        let which = if n.every_case {
            "every case".to_string()
        } else if n.cases == 1 {
            format!("case {}", n.first_case)
        } else {
            format!("{} cases, the first {}; the rows of those cases say it in `message`", n.cases, n.first_case)
        };
        let _ = writeln!(s, "- {} ({which})", n.text);
    }
    s
}
