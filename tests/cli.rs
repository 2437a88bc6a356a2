//! The `vtb` binary on a tiny study: exit codes, files, Parquet read back, threads.

mod common;
use common::bin::{code, vtb};
use polars::prelude::*;
use std::path::{Path, PathBuf};
use std::process::Command;

fn scratch(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("vtb-cli-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

/// Four short cases: 2 irregularities x 2 speeds on a 60 m track over a 10 m span.
const TINY: &str = r#"
name = "tiny"
[base]
preset = "paper"
run.element_length_m = 0.5
layout.left_embankment_m = 25.0
layout.right_embankment_m = 25.0
layout.spans = [{ length_m = 10.0, damping_ratio = 0.02, section = { youngs_modulus_pa = 2.943e10, second_moment_m4 = 2.88, mass_per_length_kg_per_m = 1.2e4 } }]
[[axis]]
name = "irregularity"
values = ["smooth", "dip"]
[[axis]]
name = "speed_kmh"
values = [100, 150]
[[bound]]
column = "bridge_disp_mm"
max = BRIDGE_MAX
"#;

fn write_study(dir: &Path, bridge_max: f64) -> PathBuf {
    let p = dir.join("tiny.toml");
    std::fs::write(&p, TINY.replace("BRIDGE_MAX", &bridge_max.to_string())).unwrap();
    p
}

#[test]
fn run_writes_every_output_and_exits_0() {
    let dir = scratch("ok");
    let study = write_study(&dir, 10.0);
    let out = dir.join("out");
    let o = vtb(&["run", study.to_str().unwrap(), "--out", out.to_str().unwrap(), "--threads", "2"]);
    assert_eq!(code(&o), 0, "{}", String::from_utf8_lossy(&o.stderr));
    for f in ["peaks.parquet", "peaks.csv", "summary.md", "manifest.json"] {
        assert!(out.join(f).is_file(), "{f} written");
    }
    assert!(
        o.stderr.is_empty() || !String::from_utf8_lossy(&o.stderr).contains('\r'),
        "no progress bar when not a terminal"
    );
    let manifest: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("manifest.json")).unwrap()).unwrap();
    assert_eq!(manifest["cases"], 4);
    assert_eq!(manifest["threads"], 2);
    assert!(manifest["study"].as_str().unwrap().contains("name = \"tiny\""));
    let summary = std::fs::read_to_string(out.join("summary.md")).unwrap();
    // Grid cases are named from what they set, so that the `case` column is text.
    assert!(
        summary.contains(
            "| response | smooth speed_kmh=100 | smooth speed_kmh=150 | dip speed_kmh=100 | dip speed_kmh=150 |"
        ),
        "{summary}"
    );

    // Parquet read back equals the CSV, and both equal the peaks computed in memory.
    let parquet = ParquetReader::new(std::fs::File::open(out.join("peaks.parquet")).unwrap()).finish().unwrap();
    let csv = CsvReadOptions::default()
        .with_has_header(true)
        .try_into_reader_with_file_path(Some(out.join("peaks.csv")))
        .unwrap()
        .finish()
        .unwrap();
    assert_eq!(parquet.shape(), (4, csv.width()));
    let s = vtb::study::Study::load(&study).unwrap();
    for col in vtb::response::columns::PEAK_COLUMNS {
        let p: Vec<Option<f64>> = parquet.column(col.name).unwrap().f64().unwrap().iter().collect();
        let c: Vec<Option<f64>> =
            csv.column(col.name).unwrap().cast(&DataType::Float64).unwrap().f64().unwrap().iter().collect();
        assert_eq!(p, c, "{}: Parquet and CSV agree", col.name);
        for (i, case) in s.cases.iter().enumerate() {
            let peaks = vtb::simulate(&case.model().unwrap(), &vtb::SimulationOptions::default()).unwrap().peaks;
            // A value the case does not have (NaN: no landing, no rail) is an empty cell.
            let want = Some((col.value)(&peaks)).filter(|v| v.is_finite());
            assert_eq!(p[i], want, "{} of case {i}: file equals memory", col.name);
        }
    }
    let status: Vec<Option<&str>> = parquet.column("status").unwrap().str().unwrap().iter().collect();
    assert_eq!(status, vec![Some("ok"); 4]);
}

#[test]
fn bound_exceeded_exits_3_and_names_the_case() {
    let dir = scratch("bound");
    let study = write_study(&dir, 0.01);
    let out = dir.join("out");
    let o = vtb(&["run", study.to_str().unwrap(), "--out", out.to_str().unwrap()]);
    assert_eq!(code(&o), 3);
    let err = String::from_utf8_lossy(&o.stderr);
    // One line per bound: the bound, how many cases break it, the worst case; then the verdict.
    assert!(err.contains("bound bridge_disp_mm <= 0.01: EXCEEDED in 4 of 4 cases, worst "), "{err}");
    assert!(
        err.lines().last().unwrap().starts_with("verdict: FAIL (bounds) (exit 3): tiny: 4 cases, 0 of 1 bounds held"),
        "{err}"
    );
    assert!(out.join("peaks.parquet").is_file(), "the tables are still written");
    // `vtb check` on the table gives the same verdict, and 0 with a loose bound.
    let table = out.join("peaks.parquet");
    assert_eq!(code(&vtb(&["check", table.to_str().unwrap(), "--bounds", study.to_str().unwrap()])), 3);
    let loose = write_study(&dir, 10.0);
    assert_eq!(code(&vtb(&["check", table.to_str().unwrap(), "--bounds", loose.to_str().unwrap()])), 0);
}

#[test]
fn usage_errors_exit_2_with_a_clear_message() {
    assert_eq!(code(&vtb(&["frobnicate"])), 2);
    let o = vtb(&["run", "/no/such/study.toml"]);
    assert_eq!(code(&o), 2);
    assert!(String::from_utf8_lossy(&o.stderr).contains("cannot read /no/such/study.toml"));
    let dir = scratch("usage");
    let bad = dir.join("bad.toml");
    std::fs::write(
        &bad,
        "[base]\npreset = \"paper\"\n\n[[axis]]\nname = \"speed_ms\"\nrange = { start = 20, stop = 10, step = 1 }\n",
    )
    .unwrap();
    let o = vtb(&["run", bad.to_str().unwrap(), "--out", dir.join("out").to_str().unwrap()]);
    assert_eq!(code(&o), 2);
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(err.contains("bad.toml:6:9: key `speed_ms`"), "the range is pointed at: {err}");
    assert!(!dir.join("out").exists(), "nothing is written for a refused study");
}

#[test]
fn one_and_two_threads_give_identical_csv() {
    let dir = scratch("threads");
    let study = write_study(&dir, 10.0);
    let run = |t: &str| {
        let out = dir.join(format!("out{t}"));
        let o = vtb(&["run", study.to_str().unwrap(), "--out", out.to_str().unwrap(), "--threads", t]);
        assert_eq!(code(&o), 0);
        std::fs::read(out.join("peaks.csv")).unwrap()
    };
    assert_eq!(run("1"), run("2"));
}

#[test]
fn a_failing_case_becomes_a_failed_row_and_exit_1() {
    // A void over the whole track leaves the rail without support: the static start
    // cannot be solved. The other case still runs and every file is written.
    let dir = scratch("failing");
    let study = dir.join("failing.toml");
    std::fs::write(
        &study,
        TINY.replace("BRIDGE_MAX", "10.0").replace(
            "[[axis]]\nname = \"irregularity\"\nvalues = [\"smooth\", \"dip\"]\n[[axis]]\nname = \"speed_kmh\"\nvalues = [100, 150]\n",
            "[[axis]]\nname = \"irregularity\"\nvalues = [\"void\"]\n[[axis]]\nname = \"void_start_m\"\nvalues = [0.0]\n[[axis]]\nname = \"void_length_m\"\nvalues = [0.2, 60.0]\n",
        ),
    )
    .unwrap();
    let out = dir.join("out");
    let o = vtb(&["run", study.to_str().unwrap(), "--out", out.to_str().unwrap()]);
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(code(&o), 1, "{err}");
    assert!(err.contains("failed: case void void_start_m=0 void_length_m=60:") && err.contains("singular"), "{err}");
    let parquet = ParquetReader::new(std::fs::File::open(out.join("peaks.parquet")).unwrap()).finish().unwrap();
    let status: Vec<Option<&str>> = parquet.column("status").unwrap().str().unwrap().iter().collect();
    assert_eq!(status, vec![Some("ok"), Some("failed")]);
    let rail: Vec<Option<f64>> = parquet.column("rail_disp_mm").unwrap().f64().unwrap().iter().collect();
    assert!(rail[0].is_some() && rail[1].is_none(), "a failed row has empty peaks: {rail:?}");
    assert!(std::fs::read_to_string(out.join("summary.md")).unwrap().contains("## Failed cases"));
}

#[test]
fn progress_bar_on_a_terminal_only() {
    // A real pseudo-terminal through util-linux `script`: the bar is drawn there...
    let dir = scratch("tty");
    let study = write_study(&dir, 10.0);
    let cmd =
        format!("{} run {} --out {} --threads 1", common::bin::VTB, study.display(), dir.join("out-tty").display());
    let o =
        Command::new("script").args(["-qfec", &cmd, "/dev/null"]).env("TERM", "xterm").output().expect("script runs");
    let tty = String::from_utf8_lossy(&o.stdout);
    assert!(tty.contains("cases") && tty.contains("/4"), "bar drawn on a terminal: {tty:?}");
    // ... and not when stderr is a pipe.
    let o = vtb(&["run", study.to_str().unwrap(), "--out", dir.join("out-pipe").to_str().unwrap()]);
    let piped = String::from_utf8_lossy(&o.stderr);
    assert!(!piped.contains("/4 cases"), "no bar on a pipe: {piped:?}");
}

/// TEST GOAL: a listing read only in part (`vtb run --dry-run | head -1`) ends the
/// process quietly, as other command-line tools do, not with a panic on the closed pipe.
#[test]
fn a_reader_that_stops_early_ends_vtb_without_a_panic() {
    use std::io::{BufRead, BufReader};
    let dir = scratch("pipe");
    // Enough cases that the listing outgrows a pipe's buffer (64 KiB).
    let study = dir.join("many.toml");
    std::fs::write(
        &study,
        TINY.replace("values = [100, 150]", "range = { start = 50.0, stop = 350.0, step = 0.1 }")
            .replace("BRIDGE_MAX", "10.0"),
    )
    .unwrap();
    let mut child = common::bin::command()
        .args(["run", study.to_str().unwrap(), "--dry-run", "--quiet"])
        .stdout(std::process::Stdio::piped())
        .stderr(std::process::Stdio::piped())
        .spawn()
        .unwrap();
    let mut first = String::new();
    BufReader::new(child.stdout.take().unwrap()).read_line(&mut first).unwrap();
    assert!(first.starts_with("tiny: 6002 cases"), "{first}");
    // The reader is gone: the rest of the listing meets a closed pipe.
    let out = child.wait_with_output().unwrap();
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(!stderr.contains("panicked"), "{stderr}");
    use std::os::unix::process::ExitStatusExt;
    assert_eq!(out.status.signal(), Some(libc::SIGPIPE), "ended by SIGPIPE: {:?}", out.status);
}
