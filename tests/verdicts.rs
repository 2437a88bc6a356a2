//! Verdicts that cannot pass by accident, and exit codes that mean one thing.
//!
//! TEST GOAL: the real binary on small studies and on real Parquet tables edited the way a
//! broken pipeline would edit them (values set to NaN or null, rows dropped, a row
//! failed): every documented exit code of every subcommand, bounds that fail on missing
//! values, `--resume` on a finished run, journal records that fail their checksum, the
//! Slurm environment, the integrator forms the docs show.
//! Reference: the README's exit-code contract (0 ok, 1 a case failed, 2 usage, invalid
//! input or I/O, 3 a bound exceeded or uncheckable).

mod common;
use common::bin::{code, vtb, vtb_env};

use std::path::{Path, PathBuf};
use std::process::Output;
use vtb::report::table::ColumnData;
use vtb::report::table::parquet::{read_parquet, write_tables};

fn err(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

const REST: &str = r#"
[[axis]]
name = "irregularity"
values = ["smooth", "dip"]
[[axis]]
name = "speed_ms"
values = [20, 30]
[[bound]]
column = "bridge_disp_mm"
max = LIMIT
"#;

fn study(dir: &Path, limit: f64) -> PathBuf {
    let p = dir.join(format!("verdicts-{limit}.toml"));
    std::fs::write(&p, common::small_study("verdicts", &REST.replace("LIMIT", &limit.to_string()))).unwrap();
    p
}

/// Runs a study that passes its bound into `dir/out` and returns the table's path.
fn passing_table(dir: &Path) -> (PathBuf, PathBuf) {
    let s = study(dir, 100.0);
    let out = dir.join("out");
    let o = vtb(&["run", s.to_str().unwrap(), "--out", out.to_str().unwrap()]);
    assert_eq!(code(&o), 0, "{}", err(&o));
    (s, out.join("peaks.parquet"))
}

/// Writes a copy of the table at `table` with `edit` applied, into `dir/<name>/`.
fn edited(table: &Path, dir: &Path, name: &str, edit: impl Fn(&mut vtb::report::table::PeakTable)) -> PathBuf {
    let mut t = read_parquet(table).unwrap();
    edit(&mut t);
    let out = dir.join(name);
    std::fs::create_dir_all(&out).unwrap();
    write_tables(&out, &t, &Default::default()).unwrap();
    out.join("peaks.parquet")
}

fn numbers_mut<'a>(t: &'a mut vtb::report::table::PeakTable, name: &str) -> &'a mut vtb::report::table::Numbers {
    match t.columns.iter_mut().find(|(n, _)| n == name).map(|(_, c)| c) {
        Some(ColumnData::Number(v)) => v,
        _ => panic!("no numeric column {name}"),
    }
}

fn check(table: &Path, bounds: &Path) -> Output {
    vtb(&["check", table.to_str().unwrap(), "--bounds", bounds.to_str().unwrap()])
}

#[test]
fn a_bound_on_a_missing_or_nan_value_fails() {
    let dir = common::scratch("verdicts", "missing");
    let (bounds, table) = passing_table(&dir);
    assert_eq!(code(&check(&table, &bounds)), 0);

    let nan = edited(&table, &dir, "nan", |t| numbers_mut(t, "bridge_disp_mm").set(1, Some(f64::NAN)));
    let o = check(&nan, &bounds);
    assert_eq!(code(&o), 3, "{}", err(&o));
    assert!(err(&o).contains("bridge_disp_mm cannot be checked") && err(&o).contains("NaN"), "{}", err(&o));

    let null = edited(&table, &dir, "null", |t| numbers_mut(t, "bridge_disp_mm").set(2, None));
    let o = check(&null, &bounds);
    assert_eq!(code(&o), 3, "{}", err(&o));
    assert!(err(&o).contains("empty (null) in a case that ran"), "{}", err(&o));

    let absent = edited(&table, &dir, "absent", |t| t.columns.retain(|(n, _)| n != "bridge_disp_mm"));
    let o = check(&absent, &bounds);
    assert_eq!(code(&o), 3, "{}", err(&o));
    assert!(err(&o).contains("has no column `bridge_disp_mm`"), "{}", err(&o));

    let empty = edited(&table, &dir, "empty", |t| *t = t.rows_where(|_| false));
    let o = check(&empty, &bounds);
    assert_eq!(code(&o), 3, "{}", err(&o));
    assert!(err(&o).contains("the table has no rows"), "{}", err(&o));

    // A failed row is exit 1 (its values are empty, and it is not passed off as a bound).
    let failed = edited(&table, &dir, "failed", |t| {
        if let Some((_, ColumnData::Text(s))) = t.columns.iter_mut().find(|(n, _)| n == "status") {
            s[0] = Some("failed".into());
        }
        numbers_mut(t, "bridge_disp_mm").set(0, None);
    });
    assert_eq!(code(&check(&failed, &bounds)), 1);
}

#[test]
fn every_subcommand_exits_2_on_bad_input() {
    let dir = common::scratch("verdicts", "exit2");
    let (bounds, table) = passing_table(&dir);
    let csv = table.with_extension("csv");
    let s = bounds.to_str().unwrap();
    let merged = dir.join("m");
    let cases = [
        vec!["check", "/no/such/peaks.parquet", "--bounds", s],
        vec!["check", csv.to_str().unwrap(), "--bounds", s],
        vec!["simulate", s, "--case", "nosuch"],
        vec!["plot", "/no/such/peaks.parquet", "--x", "speed_ms", "--y", "bridge_acc_ms2"],
        vec!["plot", table.to_str().unwrap(), "--x", "speed_ms", "--y", "no_such_column"],
        vec!["run", s, "--threads", "100000"],
        vec!["run", s, "--out", csv.to_str().unwrap()],
        // A filesystem that refuses new folders (sysfs; read-only to everyone).
        vec!["run", s, "--out", "/sys/vtb-verdicts-out"],
        vec!["simulate", s, "--case", "0", "--out", csv.to_str().unwrap()],
        vec!["merge", "/no/such/part", "--out", merged.to_str().unwrap()],
        vec!["slurm", "/no/such/study.toml", "--shards", "2", "--dry-run"],
    ];
    for args in cases {
        let o = vtb(&args);
        assert_eq!(code(&o), 2, "{args:?}: {}", err(&o));
        let e = err(&o);
        assert!(!e.contains("panicked"), "{args:?}: {e}");
        assert!(!e.contains("(os error 2): No such file"), "{args:?}: the OS error once: {e}");
    }
    let o = vtb(&["run", s, "--out", csv.to_str().unwrap()]);
    assert!(err(&o).contains("a file is there, not a folder"), "{}", err(&o));
    let o = vtb(&["run", s, "--threads", "100000"]);
    assert!(err(&o).contains("--threads 100000: at most"), "{}", err(&o));
    // The good forms of the same commands.
    assert_eq!(code(&vtb(&["simulate", s, "--case", "0", "--out", dir.join("h").to_str().unwrap()])), 0);
    let png = dir.join("chart");
    let o = vtb(&[
        "plot",
        table.to_str().unwrap(),
        "--x",
        "speed_ms",
        "--y",
        "bridge_acc_ms2",
        "--out",
        png.to_str().unwrap(),
    ]);
    assert_eq!(code(&o), 0, "{}", err(&o));
    assert_eq!(code(&vtb(&["slurm", s, "--shards", "2", "--dry-run"])), 0);
}

#[test]
fn resume_on_a_finished_run_reuses_every_case() {
    let dir = common::scratch("verdicts", "resume");
    let (s, table) = passing_table(&dir);
    let out = table.parent().unwrap();
    let before = std::fs::read(out.join("peaks.csv")).unwrap();
    let o = vtb(&["run", s.to_str().unwrap(), "--out", out.to_str().unwrap(), "--resume"]);
    assert_eq!(code(&o), 0, "{}", err(&o));
    assert!(err(&o).contains("4 of 4 cases already done, 0 to run"), "{}", err(&o));
    assert_eq!(std::fs::read(out.join("peaks.csv")).unwrap(), before);

    // A record edited into other valid JSON fails its checksum and is computed again.
    let records = std::fs::read_to_string(out.join("outcomes.jsonl")).unwrap();
    let first = records.lines().next().unwrap();
    let at = first.find("\"solve_s\":").unwrap() + "\"solve_s\":".len();
    let end = at + first[at..].find(',').unwrap();
    let edited_line = format!("{}12345.0{}", &first[..at], &first[end..]);
    assert!(serde_json::from_str::<serde_json::Value>(&edited_line).is_ok(), "still valid JSON");
    let tampered = records.replacen(first, &edited_line, 1);
    std::fs::write(out.join("outcomes.jsonl"), tampered).unwrap();
    let o = vtb(&["run", s.to_str().unwrap(), "--out", out.to_str().unwrap(), "--resume"]);
    assert_eq!(code(&o), 0, "{}", err(&o));
    assert!(err(&o).contains("3 of 4 cases already done, 1 to run"), "{}", err(&o));
    assert!(err(&o).contains("failing their checksum"), "{}", err(&o));
    assert_eq!(std::fs::read(out.join("peaks.csv")).unwrap(), before);
}

#[test]
fn a_full_run_removes_only_its_own_progress_files() {
    let dir = common::scratch("verdicts", "progress");
    let s = study(&dir, 100.0);
    let out = dir.join("out");
    std::fs::create_dir_all(out.join("progress")).unwrap();
    std::fs::write(out.join("progress/notes.txt"), "mine").unwrap();
    assert_eq!(code(&vtb(&["run", s.to_str().unwrap(), "--out", out.to_str().unwrap()])), 0);
    assert_eq!(std::fs::read_to_string(out.join("progress/notes.txt")).unwrap(), "mine");
    let left: Vec<_> = std::fs::read_dir(out.join("progress")).unwrap().collect();
    assert_eq!(left.len(), 1, "only the foreign file is left");
}

#[test]
fn a_slurm_environment_makes_a_shard_and_says_so() {
    let dir = common::scratch("verdicts", "slurm-env");
    let s = study(&dir, 100.0);
    let out = dir.join("out");
    let env = [("SLURM_ARRAY_TASK_ID", "1"), ("SLURM_ARRAY_TASK_COUNT", "2")];
    let o = vtb_env(&["run", s.to_str().unwrap(), "--out", out.to_str().unwrap()], &env);
    assert_eq!(code(&o), 0, "{}", err(&o));
    assert!(err(&o).contains("this run is shard 1/2 of the study") && err(&o).contains("vtb merge"), "{}", err(&o));
    let summary = std::fs::read_to_string(out.join("summary.md")).unwrap();
    assert!(summary.contains("This is shard 1/2 of the study, not the whole study"), "{summary}");
}

#[test]
fn two_bounds_on_one_column_are_reported_each_on_its_own() {
    let dir = common::scratch("verdicts", "two-bounds");
    let text = common::small_study("two-bounds", &REST.replace("LIMIT", "0.001"))
        + "[[bound]]\ncolumn = \"bridge_disp_mm\"\nmax = 100.0\nclause = \"loose\"\n";
    let s = dir.join("two.toml");
    std::fs::write(&s, text).unwrap();
    let out = dir.join("out");
    assert_eq!(code(&vtb(&["run", s.to_str().unwrap(), "--out", out.to_str().unwrap()])), 3);
    let summary = std::fs::read_to_string(out.join("summary.md")).unwrap();
    let rows: Vec<&str> = summary.lines().filter(|l| l.starts_with("| bridge_disp_mm |")).collect();
    assert_eq!(rows.len(), 2, "{summary}");
    assert!(rows[0].contains("<= 0.001") && rows[0].contains("| 4 |"), "{}", rows[0]);
    assert!(rows[1].contains("<= 100") && rows[1].contains("| none | - |"), "{}", rows[1]);
}

#[test]
fn every_integrator_form_the_docs_show_loads_from_base() {
    use vtb::model::settings::Integrator;
    let load = |line: &str| {
        let text = format!("[base]\npreset = \"paper\"\n{line}\n");
        vtb::study::Study::from_text(Path::new("forms.toml"), &text).unwrap_or_else(|e| panic!("{line}: {e}")).cases[0]
            .model()
            .unwrap()
            .run
            .integrator
    };
    assert_eq!(load("run.integrator = { scheme = \"wilson_theta\" }"), Integrator::WilsonTheta { theta: 1.4 });
    assert_eq!(
        load("run.integrator = { scheme = \"wilson_theta\", theta = 1.5 }"),
        Integrator::WilsonTheta { theta: 1.5 }
    );
    assert_eq!(
        load("run.integrator = { scheme = \"newmark\", gamma = 0.6, beta = 0.3025 }"),
        Integrator::Newmark { gamma: 0.6, beta: 0.3025 }
    );
    assert_eq!(load("run.integrator = { scheme = \"average_acceleration\" }"), Integrator::AverageAcceleration);
    assert_eq!(load("run.integrator.gamma = 0.6"), Integrator::DampedNewmark { gamma: 0.6 });
}

#[test]
fn the_summary_says_how_the_cases_start() {
    let dir = common::scratch("verdicts", "initial-state");
    let text = common::small_study("rest", "[[case]]\nname = \"still\"\n[[case]]\nname = \"settled\"\n")
        .replace("[base]\n", "[base]\nrun.initial_state = \"rest\"\n");
    let s = dir.join("rest.toml");
    std::fs::write(&s, text).unwrap();
    let out = dir.join("out");
    let o = vtb(&["run", s.to_str().unwrap(), "--out", out.to_str().unwrap()]);
    assert_eq!(code(&o), 0, "{}", err(&o));
    let summary = std::fs::read_to_string(out.join("summary.md")).unwrap();
    assert!(summary.contains("Each case starts at rest in the unloaded position"), "{summary}");
    assert!(!summary.contains("static equilibrium"), "{summary}");
}
