//! A random-track study run as a user runs it: samples, statistics, bounds on a statistic.

mod common;

const STUDY: &str = r#"
name = "random-small"
[base]
preset = "paper"
run.max_advance_per_step = 0.5
[random]
spectrum = "german_high"
seed = 7
samples = 5
[[axis]]
name = "irregularity"
values = ["random"]
[[axis]]
name = "speed_ms"
values = [30.0, 60.0]
[[bound]]
column = "car_body_acc_ms2"
statistic = "p95"
max = 0.01
clause = "a limit no sample set meets"
"#;

/// The fields of one CSV line, double quotes respected.
fn fields(line: &str) -> Vec<String> {
    let (mut out, mut cur, mut quoted) = (vec![], String::new(), false);
    for c in line.chars() {
        match c {
            '"' => quoted = !quoted,
            ',' if !quoted => out.push(std::mem::take(&mut cur)),
            c => cur.push(c),
        }
    }
    out.push(cur);
    out
}

fn run(dir: &std::path::Path, threads: &str) -> std::process::Output {
    common::bin::command()
        .args(["run", dir.join("s.toml").to_str().unwrap(), "--quiet", "--threads", threads, "--out"])
        .arg(dir.join(format!("out{threads}")))
        .output()
        .unwrap()
}

/// TEST GOAL: `[random] samples = 5` runs 5 samples per speed; `stats.csv` has one row
/// per speed with n = 5 and the p95 of the 5 sampled car-body accelerations (type 7, by
/// hand from `peaks.csv`); the bound on `p95` fails both rows (exit 3, named by their
/// parameters); 1 and 2 threads give byte-identical tables.
#[test]
fn samples_statistics_and_a_bound_on_a_statistic() {
    let dir = common::scratch("random", "study");
    std::fs::write(dir.join("s.toml"), STUDY).unwrap();
    let (one, two) = (run(&dir, "1"), run(&dir, "2"));
    assert_eq!(one.status.code(), Some(3), "{}", String::from_utf8_lossy(&one.stderr));
    // Quiet: the verdict line alone; without --quiet, the bound's line names the worst row.
    let stderr = String::from_utf8_lossy(&two.stderr);
    assert_eq!(stderr.lines().count(), 1, "{stderr}");
    assert!(stderr.starts_with("verdict: FAIL (bounds) (exit 3)"), "{stderr}");
    let check = common::bin::command()
        .args([
            "check",
            dir.join("out2/peaks.parquet").to_str().unwrap(),
            "--bounds",
            dir.join("s.toml").to_str().unwrap(),
        ])
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&check.stderr);
    assert!(stderr.contains("bound p95(car_body_acc_ms2) <= ") && stderr.contains("speed_ms=60"), "{stderr}");
    for f in ["peaks.csv", "stats.csv"] {
        let a = std::fs::read(dir.join("out1").join(f)).unwrap();
        let b = std::fs::read(dir.join("out2").join(f)).unwrap();
        assert_eq!(a, b, "{f} differs between 1 and 2 threads");
    }
    let text = std::fs::read_to_string(dir.join("out1/peaks.csv")).unwrap();
    let mut lines = text.lines();
    let head = fields(lines.next().unwrap());
    let col = |name: &str| head.iter().position(|h| *h == name).unwrap();
    let (speed, acc) = (col("speed_ms"), col("car_body_acc_ms2"));
    let mut at_30: Vec<f64> =
        lines.map(fields).filter(|r| r[speed] == "30.0").map(|r| r[acc].parse().unwrap()).collect();
    at_30.sort_by(f64::total_cmp);
    assert_eq!(at_30.len(), 5);
    let p95_hand = at_30[3] + 0.8 * (at_30[4] - at_30[3]);
    let stats = std::fs::read_to_string(dir.join("out1/stats.csv")).unwrap();
    let mut lines = stats.lines();
    let head = fields(lines.next().unwrap());
    let rows: Vec<Vec<String>> = lines.map(fields).collect();
    assert_eq!(rows.len(), 2);
    let col = |name: &str| head.iter().position(|h| *h == name).unwrap();
    let first = &rows[0];
    assert_eq!(first[col("n")], "5");
    let p95: f64 = first[col("car_body_acc_ms2_p95")].parse().unwrap();
    assert!((p95 - p95_hand).abs() <= 1e-12 * p95_hand, "{p95} vs {p95_hand}");
    assert_eq!(first[col("car_body_acc_ms2_p95_upper95")], "", "5 samples cannot bound p95 at 95 %");
}

/// TEST GOAL: `vtb profile` writes the profile a case runs on: `x_m,irregularity_m` at a
/// quarter of the 0.25 m element, level under the train at the start (the first 25 m:
/// 5 m margin + 20 m of car), the same values as the case's own profile, and the PSD chart.
#[test]
fn profile_writes_the_case_s_profile() {
    let dir = common::scratch("random", "profile");
    std::fs::write(dir.join("s.toml"), STUDY).unwrap();
    // `--out` names a file in a folder that exists: vtb makes none for it.
    std::fs::create_dir_all(dir.join("p")).unwrap();
    let out = dir.join("p/case3.csv");
    let o = common::bin::command()
        .args(["profile", dir.join("s.toml").to_str().unwrap(), "--case", "3", "--out"])
        .arg(&out)
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(0), "{}", String::from_utf8_lossy(&o.stderr));
    let text = std::fs::read_to_string(&out).unwrap();
    let rows: Vec<(f64, f64)> = text
        .lines()
        .skip(1)
        .map(|l| {
            let f = fields(l);
            (f[0].parse().unwrap(), f[1].parse().unwrap())
        })
        .collect();
    assert!(text.starts_with("x_m,irregularity_m"));
    assert!((rows[1].0 - rows[0].0 - 0.0625).abs() < 1e-12);
    assert!(rows.iter().filter(|(x, _)| *x <= 25.0).all(|(_, r)| *r == 0.0), "level under the train at t = 0");
    let sigma = (rows.iter().filter(|(x, _)| *x > 40.0).map(|(_, r)| r * r).sum::<f64>() / rows.len() as f64).sqrt();
    assert!(sigma > 1e-4 && sigma < 2e-2, "German high disturbance: millimetres, got {sigma} m");
    assert!(dir.join("p/case3_psd.png").exists());
}
