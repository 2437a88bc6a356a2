//! A study run as a real Slurm job array of 4 shards plus a merge job gives the same
//! table, byte for byte, as the same study run on one machine.
//!
//! TEST GOAL: `vtb slurm --submit` against a running Slurm (sbatch, scontrol), the merge
//! job started by `afterany` once the array ends. Reference: `vtb run` of the same study.
//!
//! Needs a cluster, so it is ignored by plain `cargo test`; `.ci/run` starts a
//! single-node Slurm on loopback (`ci/slurm/start-slurm.sh`) and runs
//! `cargo test --release --test slurm -- --ignored` with SLURM_CONF set.

mod common;
use common::bin::vtb;

use std::path::{Path, PathBuf};
use std::process::Command;
use std::time::{Duration, Instant};

const REST: &str = r#"
[[axis]]
name = "irregularity"
values = ["smooth", "dip"]
[[axis]]
name = "speed_ms"
range = { start = 20, stop = 27, step = 1 }
[[bound]]
column = "bridge_acc_ms2"
max = 3.5
"#;

fn scratch(name: &str) -> PathBuf {
    // Under the working directory, not /tmp: the jobs must see it as the submitter does.
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR")).join(format!("slurm-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

/// The job's state, or `None` once Slurm has forgotten it.
fn job_state(id: &str) -> Option<String> {
    let o = Command::new("scontrol").args(["show", "job", id]).output().ok()?;
    let text = String::from_utf8_lossy(&o.stdout);
    let state = text.split_whitespace().find_map(|w| w.strip_prefix("JobState="))?.to_string();
    Some(state)
}

#[test]
#[ignore = "needs a running Slurm: see ci/slurm/ and .ci/run"]
fn slurm_array_of_four_shards_and_merge_equals_one_machine() {
    assert!(std::env::var_os("SLURM_CONF").is_some(), "SLURM_CONF is not set: source /tmp/slurm-local/env.sh");
    let dir = scratch("array");
    let study = dir.join("slurm-check.toml");
    std::fs::write(&study, common::small_study("slurm-check", REST)).unwrap();
    let single = dir.join("single");
    let o = vtb(&["run", study.to_str().unwrap(), "--out", single.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(0), "{}", String::from_utf8_lossy(&o.stderr));

    let out = dir.join("cluster");
    let o = vtb(&[
        "slurm",
        study.to_str().unwrap(),
        "--shards",
        "4",
        "--max-parallel",
        "2",
        "--time",
        "00:10:00",
        "--out",
        out.to_str().unwrap(),
        "--submit",
    ]);
    let stdout = String::from_utf8_lossy(&o.stdout).into_owned();
    assert_eq!(o.status.code(), Some(0), "{stdout}{}", String::from_utf8_lossy(&o.stderr));
    let words: Vec<&str> = stdout.split_whitespace().collect();
    let (array, merge) = match words[..] {
        ["submitted:", "array", a, "merge", m] => (a.to_string(), m.to_string()),
        _ => panic!("unexpected output: {stdout}"),
    };

    let t0 = Instant::now();
    loop {
        match job_state(&merge).as_deref() {
            Some("COMPLETED") | None => break,
            Some(s @ ("FAILED" | "CANCELLED" | "TIMEOUT" | "NODE_FAIL" | "OUT_OF_MEMORY")) => {
                let logs: Vec<String> = std::fs::read_dir(out.join("slurm/logs"))
                    .into_iter()
                    .flatten()
                    .filter_map(|e| std::fs::read_to_string(e.ok()?.path()).ok())
                    .collect();
                panic!("merge job {merge} {s}; logs:\n{}", logs.join("\n---\n"));
            }
            _ => {}
        }
        assert!(t0.elapsed() < Duration::from_secs(240), "array {array} and merge {merge} did not end in 4 minutes");
        std::thread::sleep(Duration::from_millis(500));
    }
    for i in 0..4 {
        let part = out.join(format!("shard-{i}-of-4"));
        assert!(part.join("outcomes.jsonl").exists(), "shard {i} delivered its part");
    }
    let logs = std::fs::read_dir(out.join("slurm/logs")).unwrap().count();
    assert_eq!(logs, 5, "one log per array task and one of the merge");
    for file in ["peaks.csv", "peaks.parquet"] {
        assert_eq!(
            std::fs::read(out.join(file)).unwrap(),
            std::fs::read(single.join(file)).unwrap(),
            "{file}: merged from Slurm shards = one machine"
        );
    }
    let manifest: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("manifest.json")).unwrap()).unwrap();
    assert_eq!(manifest["merged_from"].as_array().unwrap().len(), 4);
}
