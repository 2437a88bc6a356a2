//! The shipped EN 1991-2 study, run as a user runs it: `vtb run studies/en1991-hslm.toml`.

mod common;

use std::collections::HashMap;

/// The rows of a `peaks.csv` as column -> text (no quoted commas in these tables).
fn read_csv(path: &std::path::Path) -> Vec<HashMap<String, String>> {
    let text = std::fs::read_to_string(path).unwrap();
    let mut lines = text.lines();
    let head: Vec<String> = lines.next().unwrap().split(',').map(str::to_string).collect();
    lines.map(|l| head.iter().cloned().zip(l.split(',').map(str::to_string)).collect()).collect()
}

/// TEST GOAL: on the shipped 20 m span (n0 = 6.66 Hz by hand, pi/(2 L²) sqrt(EI/m)),
/// each HSLM train's largest EN deck acceleration lies within one grid step (5 km/h) of
/// one of its resonant speeds v = n0 D / i (EN 1991-2 eq. 6.9, λ = D / i; i = 2 and 3
/// fall in 144-360 km/h; Frýba, *Dynamics of Railway Bridges* (1996), 9.2). The run
/// uses average acceleration (no `run.integrator` in the file), gives n0 in the
/// manifest, and exits 3 because the deck acceleration exceeds 3.5 m/s² (the summary's
/// verdict says which train governs).
#[test]
fn every_train_resonates_where_theory_says() {
    let out = common::scratch("en1991", "study");
    let o = common::bin::command()
        .args(["run", "studies/en1991-hslm.toml", "--quiet", "--out"])
        .arg(&out)
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(3), "{}", String::from_utf8_lossy(&o.stderr));
    let n0 = std::f64::consts::PI / (2.0 * 20f64.powi(2)) * (3.6e10 * 1.6 / 2.0e4f64).sqrt();
    assert!((n0 - 6.664).abs() < 1e-3, "{n0}");
    let manifest: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("manifest.json")).unwrap()).unwrap();
    common::assert_close("manifest n0", manifest["bridge_n0_hz"].as_f64().unwrap(), n0, 1e-9);
    let rows = read_csv(&out.join("peaks.csv"));
    assert_eq!(rows.len(), 610);
    for (k, d) in (18..=27).enumerate() {
        let train = format!("A{}", k + 1);
        let best = rows
            .iter()
            .filter(|r| r["train.hslm"] == train)
            .max_by(|a, b| {
                let v = |r: &HashMap<String, String>| r["bridge_acc_en_ms2"].parse::<f64>().unwrap();
                v(a).total_cmp(&v(b))
            })
            .unwrap();
        let v_kmh: f64 = best["speed_kmh"].parse().unwrap();
        let nearest =
            (1..=4).map(|i| n0 * d as f64 / i as f64 * 3.6).map(|r| (r - v_kmh).abs()).fold(f64::MAX, f64::min);
        assert!(nearest <= 5.0, "HSLM-{train}: peak at {v_kmh} km/h, {nearest:.1} km/h from n0 D / i");
    }
    let summary = std::fs::read_to_string(out.join("summary.md")).unwrap();
    assert!(summary.contains("| Deck acceleration (EN band) | HSLM-A3 at 240 km/h |"), "{summary}");
    assert!(summary.contains("AverageAcceleration") && summary.contains("it adds no numerical damping"));
    assert!(summary.contains("required: V = 300 km/h > 200 km/h and L = 20 m < 40 m"));
    assert!(out.join("plots/bridge_acc_en_ms2_vs_speed_kmh.svg").exists());
}
