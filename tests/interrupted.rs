//! Interrupted studies lose nothing: a run killed part-way (SIGKILL, SIGINT) and resumed
//! gives the same table, byte for byte, as a run that was never interrupted.
//!
//! TEST GOAL: real `vtb` processes on a 48-case study. Reference: the uninterrupted run of
//! the same study (itself run on 1 and on 2 threads, and twice, with identical bytes).

mod common;

use std::io::BufRead;
use std::path::{Path, PathBuf};
use std::process::{Child, Command, Output};
use std::time::{Duration, Instant};

const REST: &str = r#"
[[axis]]
name = "irregularity"
values = ["smooth", "dip", "void"]
[[axis]]
name = "speed_ms"
range = { start = 20, stop = 35, step = 1 }
"#;

fn study_text() -> String {
    common::small_study("interrupt", REST)
}

const N_CASES: usize = 48;

fn scratch(name: &str) -> PathBuf {
    common::scratch("int", name)
}

fn study(dir: &Path) -> PathBuf {
    let p = dir.join("interrupt.toml");
    std::fs::write(&p, study_text()).unwrap();
    p
}

fn run(study: &Path, out: &Path, extra: &[&str]) -> Output {
    common::bin::command()
        .args(["run", study.to_str().unwrap(), "--out", out.to_str().unwrap()])
        .args(extra)
        .output()
        .unwrap()
}

fn spawn(study: &Path, out: &Path, extra: &[&str]) -> Child {
    common::bin::command()
        .args(["run", study.to_str().unwrap(), "--out", out.to_str().unwrap(), "--threads", "1"])
        .args(extra)
        .stderr(std::process::Stdio::piped())
        .spawn()
        .unwrap()
}

/// Finished cases recorded so far in `out`'s part files: distinct cases of whole lines
/// (a resumed run records the cases it reuses again in its own part file).
fn recorded(out: &Path) -> usize {
    let Ok(dir) = std::fs::read_dir(out.join("progress")) else { return 0 };
    let cases: std::collections::HashSet<u64> = dir
        .filter_map(|e| std::fs::File::open(e.ok()?.path()).ok())
        .flat_map(|f| std::io::BufReader::new(f).lines().map_while(Result::ok))
        .filter_map(|l| serde_json::from_str::<serde_json::Value>(&l).ok()?["case_index"].as_u64())
        .collect();
    cases.len()
}

/// Waits until at least `n` cases are recorded, then sends `signal` to the process.
fn interrupt_after(child: &mut Child, out: &Path, n: usize, signal: &str) {
    let t0 = Instant::now();
    while recorded(out) < n {
        assert!(t0.elapsed() < Duration::from_secs(120), "the run recorded no progress");
        assert!(child.try_wait().unwrap().is_none(), "the run ended before it could be interrupted");
        std::thread::sleep(Duration::from_millis(10));
    }
    let ok = Command::new("kill").args([signal, &child.id().to_string()]).status().unwrap().success();
    assert!(ok, "kill {signal}");
}

/// The records of `out/outcomes.jsonl` in its order, without the solve times (and so
/// without the checksums over them).
fn records(out: &Path) -> Vec<serde_json::Value> {
    let text = std::fs::read_to_string(out.join("outcomes.jsonl")).unwrap();
    let records: Vec<serde_json::Value> = text
        .lines()
        .map(|l| {
            let mut r: serde_json::Value = serde_json::from_str(l).unwrap();
            let o = r.as_object_mut().unwrap();
            o.remove("solve_s");
            o.remove("checksum");
            r
        })
        .collect();
    assert_eq!(records.len(), N_CASES);
    records
}

fn tables(out: &Path) -> (Vec<u8>, Vec<u8>) {
    (std::fs::read(out.join("peaks.csv")).unwrap(), std::fs::read(out.join("peaks.parquet")).unwrap())
}

#[test]
fn killed_and_interrupted_runs_resume_to_the_uninterrupted_table() {
    let dir = scratch("resume");
    let study = study(&dir);

    // Reference, and its determinism: 2 threads, 1 thread, and a rerun agree byte for byte.
    let whole = dir.join("whole");
    assert_eq!(run(&study, &whole, &["--threads", "2"]).status.code(), Some(0));
    let reference = tables(&whole);
    let csv = String::from_utf8_lossy(&reference.0).into_owned();
    assert_eq!(csv.lines().count(), N_CASES + 1, "{csv}");
    let one = dir.join("one-thread");
    assert_eq!(run(&study, &one, &["--threads", "1"]).status.code(), Some(0));
    assert_eq!(tables(&one), reference, "1 and 2 threads give identical tables");
    assert_eq!(run(&study, &one, &["--threads", "1"]).status.code(), Some(0));
    assert_eq!(tables(&one), reference, "a rerun gives identical tables");
    assert!(!one.join("progress").exists(), "a finished run leaves no part files");

    // SIGKILL part-way: no table, the finished cases are on disk.
    let out = dir.join("killed");
    let mut child = spawn(&study, &out, &[]);
    interrupt_after(&mut child, &out, 5, "-KILL");
    child.wait().unwrap();
    assert!(!out.join("peaks.csv").exists() && !out.join("peaks.parquet").exists(), "no table from a killed run");
    let after_kill = recorded(&out);
    assert!((5..N_CASES).contains(&after_kill), "{after_kill} cases recorded");

    // Resume, and interrupt that with SIGINT: it stops cleanly, keeps what finished, says how to go on.
    let mut child = spawn(&study, &out, &["--resume"]);
    interrupt_after(&mut child, &out, after_kill + 5, "-INT");
    let o = child.wait_with_output().unwrap();
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(130), "{err}");
    assert!(err.contains("resuming") && err.contains("interrupted:") && err.contains("--resume"), "{err}");
    assert!(!out.join("peaks.csv").exists(), "no table from an interrupted run");
    let after_int = recorded(&out);
    assert!(after_int > after_kill && after_int < N_CASES, "{after_kill} -> {after_int}");
    // The resumed run reused every record there was, so its own part file holds them all
    // and the killed run's is gone: resuming again reads one copy, the folder does not grow.
    let parts = std::fs::read_dir(out.join("progress")).unwrap().count();
    assert_eq!(parts, 1, "one part file after a resume");

    // The last resume runs only the missing cases and gives the reference table.
    let o = run(&study, &out, &["--resume", "--threads", "2"]);
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(0), "{err}");
    assert!(err.contains(&format!("{after_int} of {N_CASES} cases already done")), "{err}");
    assert_eq!(tables(&out), reference, "the resumed table is the uninterrupted one");
    assert_eq!(records(&out), records(&whole), "the resumed outcomes.jsonl is the uninterrupted one, but for times");
    assert!(!out.join("progress").exists());
    let manifest: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("manifest.json")).unwrap()).unwrap();
    assert_eq!(manifest["resumed_cases"], after_int);
}

#[test]
fn a_changed_case_is_not_taken_from_an_old_record() {
    // Resume after editing the study: only cases whose model is unchanged are reused.
    let dir = scratch("changed");
    let study_path = study(&dir);
    let out = dir.join("out");
    let mut child = spawn(&study_path, &out, &[]);
    interrupt_after(&mut child, &out, 3, "-KILL");
    child.wait().unwrap();
    std::fs::write(&study_path, study_text().replace("length_m = 10.0", "length_m = 12.0")).unwrap();
    let o = run(&study_path, &out, &["--resume"]);
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(0), "{err}");
    assert!(err.contains(&format!("0 of {N_CASES} cases already done")), "{err}");
    let fresh = dir.join("fresh");
    assert_eq!(run(&study_path, &fresh, &[]).status.code(), Some(0));
    assert_eq!(tables(&out), tables(&fresh));
}

#[test]
fn a_second_run_into_a_busy_folder_is_refused() {
    let dir = scratch("busy");
    let study_path = study(&dir);
    let out = dir.join("out");
    let mut first = spawn(&study_path, &out, &[]);
    let t0 = Instant::now();
    while recorded(&out) < 1 {
        assert!(t0.elapsed() < Duration::from_secs(120) && first.try_wait().unwrap().is_none());
        std::thread::sleep(Duration::from_millis(5));
    }
    let o = run(&study_path, &out, &["--resume"]);
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "{err}");
    assert!(err.contains("another vtb run is writing into this folder"), "{err}");
    let status = first.wait().unwrap();
    assert_eq!(status.code(), Some(0), "the first run was not disturbed");
    assert!(out.join("peaks.csv").exists());
}

#[test]
fn a_resume_indexes_the_records_and_reads_each_case_s_last_one() {
    // What `--resume` reads, without holding the records: the index of the folder's
    // records by fingerprint, the last one of a case winning (part files after the
    // finished run's outcomes.jsonl, in their order; lines in file order), and lines cut
    // short or edited counted as unusable.
    use vtb::report::{CaseRecord, StudyFolder};
    use vtb::response::CaseOutcome;
    use vtb::run::journal::{Journal, index_records};
    let dir = scratch("index");
    let study = vtb::study::Study::from_text(Path::new("interrupt.toml"), &study_text()).unwrap();
    let (a, b, c) = (&study.cases[0], &study.cases[1], &study.cases[2]);
    let outcome = |c: &vtb::study::StudyCase, solve_s: f64| CaseOutcome {
        index: c.index,
        result: Err(format!("solved in {solve_s} s")),
        solve_s,
    };
    let folder = StudyFolder::new(dir.join("out"));
    std::fs::create_dir_all(folder.root()).unwrap();
    folder.write_outcomes([CaseRecord::of(b, &outcome(b, 9.0)), CaseRecord::of(c, &outcome(c, 5.0))]).unwrap();
    let journal = Journal::create(&folder).unwrap();
    for (case, t) in [(a, 1.0), (b, 2.0), (a, 3.0)] {
        journal.record(case, &outcome(case, t)).unwrap();
    }
    journal.sync().unwrap();
    // A line cut short, and a line edited by hand (a digit added to its time).
    let whole = serde_json::to_string(&CaseRecord::of(a, &outcome(a, 4.0))).unwrap();
    let edited = whole.replacen("\"solve_s\":4", "\"solve_s\":45", 1);
    assert_ne!(edited, whole);
    use std::io::Write;
    let mut part = std::fs::OpenOptions::new().append(true).open(journal.path()).unwrap();
    write!(part, "{edited}\n{}", &whole[..whole.len() / 2]).unwrap();
    drop(part);

    let fingerprint = |c| vtb::study::fingerprint::case_fingerprint(c);
    let mut index = index_records(&folder, true).unwrap();
    assert_eq!((index.len(), index.unusable), (3, 2));
    assert_eq!(index.read(&fingerprint(a)).map(|r| r.solve_s), Some(3.0));
    assert_eq!(index.read(&fingerprint(b)).map(|r| r.solve_s), Some(2.0), "the part file after outcomes.jsonl");
    assert_eq!(index.read(&fingerprint(c)).map(|r| r.solve_s), Some(5.0));
    assert!(index.read(&fingerprint(&study.cases[3])).is_none());
    // Without the finished run's records: the part file alone.
    let mut index = index_records(&folder, false).unwrap();
    assert_eq!((index.len(), index.unusable), (2, 2));
    assert_eq!(index.read(&fingerprint(b)).map(|r| r.solve_s), Some(2.0));
    assert!(index.read(&fingerprint(c)).is_none());
}
