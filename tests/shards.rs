//! Shards and the checked merge: a deterministic, balanced partition; the shard from a
//! Slurm array's environment; a merge that equals the one-machine table byte for byte and
//! refuses parts of other studies, missing cases and doubled ones by name.
//!
//! TEST GOAL: real `vtb` processes and files. Reference: the one-machine run of the study.

mod common;
use common::bin::vtb;

use std::path::{Path, PathBuf};
use std::process::Output;
use vtb::study::Study;

const REST: &str = r#"
[[axis]]
name = "speed_ms"
values = [20, 22, 24, 26, 28, 30, 32]
[[bound]]
column = "bridge_disp_mm"
max = 10.0
"#;

fn study_text() -> String {
    common::small_study("shards", REST)
}

fn scratch(name: &str) -> PathBuf {
    common::scratch("shards", name)
}

fn run_shards(study: &Path, dir: &Path, n: usize) -> Vec<String> {
    (0..n)
        .map(|i| {
            let d = dir.join(format!("shard-{i}-of-{n}"));
            let o =
                vtb(&["run", study.to_str().unwrap(), "--out", d.to_str().unwrap(), "--shard", &format!("{i}/{n}")]);
            // 0, or 3 when a bound is exceeded: a shard's table is written either way.
            assert!(matches!(o.status.code(), Some(0 | 3)), "{}", String::from_utf8_lossy(&o.stderr));
            d.to_str().unwrap().to_string()
        })
        .collect()
}

fn merge(parts: &[String], out: &Path) -> Output {
    let mut args = vec!["merge"];
    args.extend(parts.iter().map(String::as_str));
    args.extend(["--out", out.to_str().unwrap()]);
    vtb(&args)
}

#[test]
fn shards_partition_the_cases_evenly() {
    let text =
        study_text().replace("values = [20, 22, 24, 26, 28, 30, 32]", "range = { start = 20, stop = 42, step = 1 }");
    let study = Study::from_text(Path::new("shards.toml"), &text).unwrap();
    assert_eq!(study.cases.len(), 23);
    for n in 1..=9 {
        let mut seen = [0; 23];
        let sizes: Vec<usize> = (0..n).map(|i| vtb::run::shard::shard_cases(&study, i, n).len()).collect();
        for i in 0..n {
            for c in vtb::run::shard::shard_cases(&study, i, n) {
                seen[c.index] += 1;
            }
        }
        assert!(seen.iter().all(|&k| k == 1), "{n} shards: every case exactly once");
        assert!(sizes.iter().max().unwrap() - sizes.iter().min().unwrap() <= 1, "{n} shards: {sizes:?}");
    }
}

#[test]
fn slurm_array_environment_selects_the_shard() {
    let dir = scratch("env");
    let study = dir.join("shards.toml");
    std::fs::write(&study, study_text()).unwrap();
    let o = common::bin::command()
        .args(["run", study.to_str().unwrap(), "--dry-run"])
        .env("SLURM_ARRAY_TASK_ID", "1")
        .env("SLURM_ARRAY_TASK_COUNT", "3")
        .output()
        .unwrap();
    let stdout = String::from_utf8_lossy(&o.stdout);
    assert!(stdout.starts_with("shards: 2 cases (shard 1/3)"), "{stdout}");
    let indices: Vec<&str> = stdout.lines().skip(1).filter_map(|l| l.split_whitespace().next()).collect();
    assert_eq!(indices, ["1", "4"]);
}

#[test]
fn merged_shards_equal_the_one_machine_table() {
    let dir = scratch("merge");
    let study = dir.join("shards.toml");
    std::fs::write(&study, study_text()).unwrap();
    let whole = dir.join("whole");
    assert_eq!(vtb(&["run", study.to_str().unwrap(), "--out", whole.to_str().unwrap()]).status.code(), Some(0));
    let parts = run_shards(&study, &dir, 3);
    let merged = dir.join("merged");
    // Any order of the parts.
    let o = merge(&[parts[2].clone(), parts[0].clone(), parts[1].clone()], &merged);
    assert_eq!(o.status.code(), Some(0), "{}", String::from_utf8_lossy(&o.stderr));
    for file in ["peaks.csv", "peaks.parquet"] {
        assert_eq!(std::fs::read(merged.join(file)).unwrap(), std::fs::read(whole.join(file)).unwrap(), "{file}");
    }
    let summary = std::fs::read_to_string(merged.join("summary.md")).unwrap();
    assert!(summary.contains("bridge_disp_mm"), "{summary}");

    // The bounds of the study are applied to the merged table: exit 3 when one is exceeded.
    let tight = dir.join("tight.toml");
    std::fs::write(&tight, study_text().replace("max = 10.0", "max = 0.001")).unwrap();
    let tight_parts: Vec<String> = run_shards(&tight, &dir.join("tight"), 2);
    let o = merge(&tight_parts, &dir.join("tight-merged"));
    assert_eq!(o.status.code(), Some(3), "{}", String::from_utf8_lossy(&o.stderr));
}

#[test]
fn merge_names_missing_and_doubled_cases_and_foreign_parts() {
    let dir = scratch("checks");
    let study = dir.join("shards.toml");
    std::fs::write(&study, study_text()).unwrap();
    let parts = run_shards(&study, &dir, 3);

    // Shard 1 never ran: its folder is named, and so are its cases (indices 1 and 4).
    let missing = dir.join("shard-9-of-9");
    let o = merge(&[parts[0].clone(), missing.to_str().unwrap().into(), parts[2].clone()], &dir.join("m1"));
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(1), "{err}");
    assert!(err.contains("shard-9-of-9: no such folder"), "{err}");
    assert!(err.contains("2 cases are in no part: speed_ms=22, speed_ms=28"), "{err}");
    assert!(!dir.join("m1/peaks.csv").exists(), "no table from an incomplete merge");

    // A part given twice: its cases are doubled, an input error (exit 2).
    let o = merge(&[parts[0].clone(), parts[1].clone(), parts[2].clone(), parts[1].clone()], &dir.join("m2"));
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "{err}");
    assert!(err.contains("case speed_ms=22 is in") && err.contains("case speed_ms=28 is in"), "{err}");

    // A part of another study (one parameter changed) is refused.
    let other = dir.join("other.toml");
    std::fs::write(&other, study_text().replace("length_m = 10.0", "length_m = 11.0")).unwrap();
    let foreign = run_shards(&other, &dir.join("other"), 3);
    let o = merge(&[parts[0].clone(), foreign[1].clone(), parts[2].clone()], &dir.join("m3"));
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "{err}");
    assert!(err.contains("are not shards of one study"), "{err}");

    // A part of the same cases under another bound is refused too, in either order: the
    // merged verdict would depend on which part came first.
    let bounded = dir.join("bounded.toml");
    std::fs::write(&bounded, study_text().replace("max = 10.0", "max = 0.01")).unwrap();
    let strict = run_shards(&bounded, &dir.join("bounded"), 3);
    for given in [
        [parts[0].clone(), strict[1].clone(), parts[2].clone()],
        [strict[0].clone(), parts[1].clone(), strict[2].clone()],
    ] {
        let o = merge(&given, &dir.join("m-bounds"));
        let err = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(2), "{err}");
        assert!(err.contains("ran different study files"), "{err}");
        assert!(!dir.join("m-bounds/peaks.csv").exists());
    }

    // Parts whose records are another study's (their outcomes.jsonl replaced; each record
    // is whole and checked, but of another model): refused, naming the first such case
    // in the study's order, whatever order the parts are given in.
    let copy_of_part = |k: usize, name: &str| {
        let to = dir.join(name);
        std::fs::create_dir_all(&to).unwrap();
        std::fs::copy(Path::new(&parts[k]).join("manifest.json"), to.join("manifest.json")).unwrap();
        to
    };
    let copy_of_part_1 = |name: &str| copy_of_part(1, name);
    let swapped = copy_of_part(1, "swapped");
    std::fs::copy(Path::new(&foreign[1]).join("outcomes.jsonl"), swapped.join("outcomes.jsonl")).unwrap();
    let swapped_2 = copy_of_part(2, "swapped-2");
    std::fs::copy(Path::new(&foreign[2]).join("outcomes.jsonl"), swapped_2.join("outcomes.jsonl")).unwrap();
    let given = [swapped_2.display().to_string(), swapped.display().to_string(), parts[0].clone()];
    let o = merge(&given, &dir.join("m4"));
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "{err}");
    assert!(err.contains("the record of case speed_ms=22 is of another model"), "{err}");
    assert!(!dir.join("m4/peaks.csv").exists());

    // A record edited by hand fails its checksum: the part cannot be used, its cases are
    // missing.
    let edited = copy_of_part_1("edited");
    let text = std::fs::read_to_string(Path::new(&parts[1]).join("outcomes.jsonl")).unwrap();
    let at = text.find("\"solve_s\":").unwrap() + "\"solve_s\":".len();
    std::fs::write(edited.join("outcomes.jsonl"), format!("{}9{}", &text[..at], &text[at..])).unwrap();
    let o = merge(&[parts[0].clone(), edited.display().to_string(), parts[2].clone()], &dir.join("m5"));
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(1), "{err}");
    assert!(err.contains("fails its checksum") && err.contains("2 cases are in no part"), "{err}");
}

#[test]
fn a_manifest_written_by_run_is_what_merge_reads() {
    use vtb::report::StudyFolder;
    let dir = scratch("manifest");
    let study_path = dir.join("shards.toml");
    std::fs::write(&study_path, study_text()).unwrap();
    let parts = run_shards(&study_path, &dir, 2);
    let study = Study::load(&study_path).unwrap();
    for (i, part) in parts.iter().enumerate() {
        let folder = StudyFolder::new(part);
        let m = folder.read_manifest().unwrap();
        // What merge checks: the shard, its cases, the study it belongs to.
        assert_eq!(m.shard.as_deref(), Some(format!("{i}/2").as_str()));
        let indices: Vec<usize> = vtb::run::shard::shard_cases(&study, i, 2).iter().map(|c| c.index).collect();
        assert_eq!(m.case_indices.as_deref(), Some(indices.as_slice()));
        assert_eq!((m.cases, m.study_cases, m.failed), (indices.len(), study.cases.len(), 0));
        let again = Study::from_text(Path::new(&m.study_file), &m.study).unwrap();
        assert_eq!(m.study_fingerprint, vtb::study::fingerprint::study_fingerprint(&again));
        let records = folder.read_outcomes().unwrap();
        assert_eq!(records.iter().map(|r| r.case_index).collect::<Vec<_>>(), indices);
        assert!(records.iter().all(|r| r.verified() && r.peaks.is_some()));
    }
    let merged = dir.join("merged");
    assert_eq!(merge(&parts, &merged).status.code(), Some(0));
    let m = StudyFolder::new(&merged).read_manifest().unwrap();
    // The solver time is the cases' times summed in the study's order, whatever order the
    // parts are given in.
    let mut times = vec![0.0; study.cases.len()];
    for part in &parts {
        for r in StudyFolder::new(part).read_outcomes().unwrap() {
            times[r.case_index] = r.solve_s;
        }
    }
    let in_order = times.iter().fold(0.0, |sum: f64, t| sum + t);
    assert_eq!(m.solver_time_s.to_bits(), in_order.to_bits());
    let reversed = dir.join("merged-reversed");
    let backwards: Vec<String> = parts.iter().rev().cloned().collect();
    assert_eq!(merge(&backwards, &reversed).status.code(), Some(0));
    let m_reversed = StudyFolder::new(&reversed).read_manifest().unwrap();
    assert_eq!(m_reversed.solver_time_s.to_bits(), in_order.to_bits());
    let from = m.merged_from.expect("a merged table says where it comes from");
    assert_eq!(from.iter().map(|p| p.shard.clone()).collect::<Vec<_>>(), [Some("0/2".into()), Some("1/2".into())]);
    assert_eq!((m.shard, m.case_indices, m.cases), (None, None, study.cases.len()));
}

#[test]
fn merge_reads_the_folders_a_library_caller_writes() {
    use vtb::report::write::{TableFacts, write_results};
    use vtb::report::{CaseRecord, StudyFolder};
    use vtb::run::runner::{RunOptions, run_cases};
    let dir = scratch("library");
    let study_path = dir.join("shards.toml");
    std::fs::write(&study_path, study_text()).unwrap();
    let study = Study::load(&study_path).unwrap();
    let mut parts = vec![];
    for i in 0..2 {
        let cases = vtb::run::shard::shard_cases(&study, i, 2);
        let report = run_cases(&cases, RunOptions { threads: 1, ..Default::default() }).unwrap();
        let folder = StudyFolder::new(dir.join(StudyFolder::shard_name(&i.to_string(), 2)));
        std::fs::create_dir_all(folder.root()).unwrap();
        folder.write_outcomes(cases.iter().zip(&report.outcomes).map(|(c, o)| CaseRecord::of(c, o))).unwrap();
        let facts = TableFacts {
            study_file: study_path.display().to_string(),
            threads: 1,
            shard: Some((i, 2)),
            resumed_cases: Some(0),
            ..Default::default()
        };
        let written = write_results(
            &folder,
            &study,
            &cases,
            vtb::report::table::rows::TableRows::filled_with(&study, &cases, &report.outcomes),
            &facts,
            None,
        )
        .unwrap();
        assert_eq!(written.table.n_rows(), cases.len());
        parts.push(folder.root().display().to_string());
    }
    let merged = dir.join("merged");
    let o = merge(&parts, &merged);
    assert_eq!(o.status.code(), Some(0), "{}", String::from_utf8_lossy(&o.stderr));
    let whole = dir.join("whole");
    assert_eq!(vtb(&["run", study_path.to_str().unwrap(), "--out", whole.to_str().unwrap()]).status.code(), Some(0));
    assert_eq!(std::fs::read(merged.join("peaks.csv")).unwrap(), std::fs::read(whole.join("peaks.csv")).unwrap());
}
