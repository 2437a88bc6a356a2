//! The peak table's numbers beyond what the report reads (peak times, extra bridge
//! points, each vehicle of a train) are spilled to a file with no name while a run fills
//! the table, and read back a chunk of rows at a time when its files are written
//! (`src/report/rows.rs`, `src/report/spill.rs`). These tests hold the files to the
//! cases' own peaks, bit for bit, across chunk boundaries.

use vtb::report::StudyFolder;
use vtb::report::table::number::round_time_s;
use vtb::report::table::parquet::{ROWS_PER_WRITE, read_parquet};
use vtb::report::table::rows::TableRows;
use vtb::report::table::{ColumnData, PeakTable};
use vtb::report::write::{TableFacts, write_results};
use vtb::response::columns::PEAK_COLUMNS;
use vtb::response::{CaseOutcome, CasePeaks};
use vtb::run::runner::{RunOptions, run_cases};
use vtb::study::Study;

/// A two-car train and two extra bridge points on a coarse mesh: wide rows. The speed
/// axis gives more cases than two writes of rows; only three of them are run, and their
/// outcomes stand for the rest (the table's bookkeeping does not care which case gave them).
const STUDY: &str = r#"
name = "wide-rows"
[base]
preset = "paper"
train.count = 2
train.coupling_distance_m = 5.0
layout.right_embankment_m = 75.0
observation.extra_bridge_points_m = [52.5, 67.5]
run.element_length_m = 1.0
run.time_step_s = 0.005
run.max_advance_per_step = 1.0

[[axis]]
name = "speed_ms"
range = { start = 20.0, stop = 61.05, step = 0.005 }
"#;

fn scratch(name: &str) -> std::path::PathBuf {
    let dir = std::env::temp_dir().join(format!("vtb-spilled-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

/// The cell the table gives `column` of a case with peaks `p` and time step `dt`, by the
/// table's definitions (README, "Output files"), for the spilled columns.
fn expected(p: &CasePeaks, dt: f64, column: &str) -> Option<f64> {
    let finite = |v: f64| v.is_finite().then_some(v);
    if let Some(name) = column.strip_suffix("_t_s") {
        let c = PEAK_COLUMNS.iter().find(|c| c.name == name)?;
        return finite((c.time)(p)).map(|t| round_time_s(t, dt));
    }
    if let Some(rest) = column.strip_prefix("bridge_p") {
        let (k, what) = rest.split_once('_')?;
        let k: usize = k.parse().ok()?;
        return match what {
            "disp_mm" => finite(p.bridge_disp.get(k)?.max * 1e3),
            "acc_ms2" => finite(p.bridge_acc.get(k)?.abs_max().0),
            "acc_en_ms2" => finite(p.bridge_acc_en.get(k)?.abs_max().0),
            _ => None,
        };
    }
    let rest = column.strip_prefix("vehicle")?;
    let (k, what) = rest.split_once('_')?;
    let k: usize = k.parse().ok()?;
    let wheels = &p.contact[p.front_wheels[k]..=p.rear_wheels[k]];
    match what {
        "car_body_disp_mm" => finite(p.car_body_disp.get(k)?.max * 1e3),
        "car_body_acc_ms2" => finite(p.car_body_acc.get(k)?.abs_max().0),
        "contact_max_kn" => finite(wheels.iter().map(|e| e.max).fold(f64::NEG_INFINITY, f64::max) / 1e3),
        "contact_min_kn" => finite(wheels.iter().map(|e| e.min).fold(f64::INFINITY, f64::min) / 1e3),
        _ => None,
    }
}

/// TEST GOAL: a wide table of more than two writes of rows, spilled to a file while it
/// fills, is written whole: every spilled cell of every row is the case's own number bit
/// for bit (empty for a failed case and a case never filled), as is each message; the
/// report's table holds the rest of the columns, the same as the files', and the failed
/// rows' messages; the spill leaves no file behind.
#[test]
fn a_spilled_table_is_written_with_every_case_s_own_numbers() {
    let dir = scratch("wide");
    let path = dir.join("wide.toml");
    std::fs::write(&path, STUDY).unwrap();
    let study = Study::load(&path).unwrap();
    let n = study.cases.len();
    assert!(n > 2 * ROWS_PER_WRITE, "{n} cases");
    let run = run_cases(&study.cases[..3], RunOptions { threads: 2, ..Default::default() }).unwrap();
    let peaks: Vec<&CasePeaks> = run.outcomes.iter().map(|o| o.result.as_ref().unwrap()).collect();
    assert_eq!((peaks[0].front_wheels.len(), peaks[0].bridge_disp.len()), (2, 3), "two cars, three bridge points");
    // Row `failed` fails; row `never` is never filled.
    let (failed, never) = (ROWS_PER_WRITE + 1, 2 * ROWS_PER_WRITE - 1);
    let outcome = |r: usize| CaseOutcome {
        index: study.cases[r].index,
        result: if r == failed { Err("made to fail".into()) } else { Ok(peaks[r % 3].clone()) },
        solve_s: 0.0,
    };
    let folder = StudyFolder::new(dir.join("out"));
    std::fs::create_dir_all(folder.root()).unwrap();
    let mut rows = TableRows::spilled_into(&study, &study.cases, folder.root()).unwrap();
    // In another order than the rows', as a run's batches end.
    for r in (0..n).rev().filter(|&r| r != never) {
        rows.add(&study.cases[r], &outcome(r));
    }
    let facts = TableFacts { study_file: path.display().to_string(), threads: 1, ..Default::default() };
    let written = write_results(&folder, &study, &study.cases, rows, &facts, None).unwrap();

    let file = read_parquet(&folder.peaks_parquet()).unwrap();
    assert_eq!(file.n_rows(), n);
    let spilled: Vec<&str> = file
        .columns
        .iter()
        .map(|(name, _)| name.as_str())
        .filter(|name| name.ends_with("_t_s") || name.starts_with("bridge_p") || name.starts_with("vehicle"))
        .collect();
    // A time per peak column, 3 numbers per extra bridge point, 4 per vehicle.
    assert_eq!(spilled.len(), PEAK_COLUMNS.len() + 2 * 3 + 2 * 4, "{spilled:?}");
    let dt = study.cases[0].facts.time_step_s;
    for name in &spilled {
        let cells = file.numbers(name).unwrap();
        for r in 0..n {
            let want = if r == failed || r == never { None } else { expected(peaks[r % 3], dt, name) };
            assert_eq!(cells.get(r).map(f64::to_bits), want.map(f64::to_bits), "{name}, row {r}");
        }
        // Not every peak has a time (no contact is lost here), but every other cell has a value.
        let empty_everywhere = !cells.iter().any(|v| v.is_some());
        assert!(!empty_everywhere || (name.ends_with("_t_s") && name != &"bridge_disp_mm_t_s"), "{name} has values");
    }
    assert_eq!(file.texts("message").unwrap()[never].as_deref(), Some("not run"));
    assert_eq!(file.texts("message").unwrap()[failed].as_deref(), Some("made to fail"));

    // The report's table: every column but the spilled ones, each the file's.
    let report: &PeakTable = &written.table;
    let names: Vec<&str> = report.columns.iter().map(|(n, _)| n.as_str()).collect();
    let others: Vec<&str> = file.columns.iter().map(|(n, _)| n.as_str()).filter(|n| !spilled.contains(n)).collect();
    assert_eq!(names, others);
    for (name, data) in report.columns.iter().filter(|(name, _)| name != "message") {
        // The `case` and parameter columns hold no names or values: they are made when
        // read, as the file's text and numbers.
        let cells = data.materialized();
        assert!(Some(&*cells) == file.column(name), "{name}: the report's column differs from the file's");
    }
    assert!(matches!(report.column("case"), Some(ColumnData::Names(_))), "the report's table holds no names");
    assert!(matches!(report.column("speed_ms"), Some(ColumnData::Values { words: false, .. })));
    // Of the messages, the report keeps the failed rows' (the files have every one).
    let messages = report.texts("message").unwrap();
    assert_eq!(messages.len(), n);
    for (r, message) in messages.iter().enumerate() {
        let want = [failed, never].contains(&r).then(|| file.texts("message").unwrap()[r].clone()).flatten();
        assert_eq!(*message, want, "message of row {r}");
    }
    // The spill has no name in the folder, and leaves nothing there.
    let mut left: Vec<String> =
        std::fs::read_dir(folder.root()).unwrap().map(|e| e.unwrap().file_name().to_string_lossy().into()).collect();
    left.sort();
    assert_eq!(left, ["manifest.json", "peaks.csv", "peaks.parquet", "summary.md"]);

    // The same table filled in memory, in the rows' order, is the same bytes.
    let outcomes: Vec<CaseOutcome> = (0..n).filter(|&r| r != never).map(outcome).collect();
    let in_memory = PeakTable::from_outcomes(&study, &study.cases, &outcomes);
    let again = dir.join("again");
    std::fs::create_dir_all(&again).unwrap();
    vtb::report::table::parquet::write_tables(
        &again,
        &in_memory,
        &vtb::report::table::parquet::TableMetadata::of(&study),
    )
    .unwrap();
    assert_eq!(std::fs::read(again.join("peaks.csv")).unwrap(), std::fs::read(folder.peaks_csv()).unwrap());
    std::fs::remove_dir_all(&dir).unwrap();
}
