//! `run.verify`: each case solved again with half its step, every peak's relative change
//! a column of its own, `max_change` a bound on it, and a verdict that differs between
//! the two solutions a warning (issue 33).
//!
//! Reference numbers: issue 33's measurements on the paper model at 0.1 m elements,
//! 83.3 m/s, dip and void: the front wheel's smallest contact force is -9.7 kN at
//! dt = 1 ms and -18.2 kN at 0.5 ms (so the change is far above 30 %), -24.5 kN at
//! 0.1 ms and -25.0 kN at 0.05 ms (below 5 %); an independent implementation of the
//! same model gives -24.3 kN at 0.1 ms.

mod common;

use common::bin::{code, vtb};
use std::path::{Path, PathBuf};
use vtb::report::table::parquet::read_parquet;

fn docs_study() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("docs/studies/verify-contact.toml")
}

/// TEST GOAL: at dt = 1 ms the change of the front contact minimum under a halved step
/// is above 30 % (the peak is not converged) and at 0.1 ms below 5 %; the 0.1 ms value
/// agrees with the independent code within 2 %; `max_change = 0.05` fails the 1 ms case
/// alone, so the run exits 3, and `--json` names the violation `unconverged`.
#[test]
fn a_coarse_step_shows_in_the_change_and_max_change_fails_it() {
    let out = common::scratch("verify", "contact");
    let o = vtb(&["run", docs_study().to_str().unwrap(), "--out", out.to_str().unwrap(), "--json"]);
    assert_eq!(code(&o), 3, "{}", String::from_utf8_lossy(&o.stderr));
    let table = read_parquet(&out.join("peaks.parquet")).unwrap();
    let step = table.numbers("run.time_step_s").unwrap();
    let value = table.numbers("contact_front_min_kn").unwrap();
    let change = table.numbers("contact_front_min_kn_change").unwrap();
    let row = |dt: f64| (0..table.n_rows()).find(|&r| step.get(r) == Some(dt)).unwrap();
    let (coarse, fine) = (row(0.001), row(0.0001));
    common::assert_close("contact minimum at 1 ms (kN)", value.get(coarse).unwrap(), -9.7, 0.02);
    common::assert_close("contact minimum at 0.1 ms (kN)", value.get(fine).unwrap(), -24.3, 0.02);
    let (c1, c01) = (change.get(coarse).unwrap(), change.get(fine).unwrap());
    assert!(c1.abs() > 0.30, "change at 1 ms: {c1}");
    // The finer solution's value, from the change: the issue's -18.2 kN at 0.5 ms.
    let finer = value.get(coarse).unwrap() * (1.0 - c1);
    common::assert_close("contact minimum at 0.5 ms (kN)", finer, -18.2, 0.02);
    assert!(c01.abs() < 0.05, "change at 0.1 ms: {c01}");
    let verdict: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    let violations = verdict["violations"].as_array().unwrap();
    assert_eq!(violations.len(), 1, "{violations:?}");
    assert_eq!(violations[0]["kind"], "unconverged");
    assert!(violations[0]["case"].as_str().unwrap().contains("0.001"), "{violations:?}");
    let summary = std::fs::read_to_string(out.join("summary.md")).unwrap();
    assert!(summary.contains("## Numerical credentials"), "{summary}");
}

/// TEST GOAL: a bound whose verdict differs between the case's solution and its finer one
/// (-9.7 kN passes `>= -15 kN`, -18.2 kN at half the step does not) is a `verdict_flip`
/// warning, in the run and in `vtb check` of its table, and `--deny-warnings` makes it
/// exit 3.
#[test]
fn a_verdict_that_flips_under_a_finer_step_is_a_warning() {
    let dir = common::scratch("verify", "flip");
    let text = std::fs::read_to_string(docs_study()).unwrap();
    let text = text.replace("values = [0.001, 0.0001]", "values = [0.001]").replace("max_change = 0.05", "min = -15.0");
    let study = dir.join("flip.toml");
    std::fs::write(&study, text).unwrap();
    let out = dir.join("out");
    let o = vtb(&["run", study.to_str().unwrap(), "--out", out.to_str().unwrap()]);
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(code(&o), 0, "{err}");
    assert!(err.contains("verdict differs between the case's solution and its finer one"), "{err}");
    let table = out.join("peaks.parquet");
    let o = vtb(&["check", table.to_str().unwrap(), "--bounds", study.to_str().unwrap(), "--deny-warnings"]);
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(code(&o), 3, "{err}");
    assert!(err.contains("verdict differs"), "{err}");
}

/// TEST GOAL: a verified study's table has a change column for every peak column but
/// the energy balance, empty in the cases the sample leaves out (`fraction`), and a
/// study without `run.verify` has none (its table is unchanged).
#[test]
fn change_columns_exist_only_for_verified_studies_and_sampled_cases() {
    let dir = common::scratch("verify", "columns");
    let sampled = common::small_study(
        "sampled",
        "run.verify = { time_step = 0.5, fraction = 0.5, seed = 3 }\n[[axis]]\nname = \"speed_ms\"\nrange = { start = \
         20.0, stop = 39.0, step = 1.0 }\n",
    );
    let once = common::small_study("once", "[[axis]]\nname = \"speed_ms\"\nvalues = [20.0, 21.0]\n");
    for (name, text) in [("sampled", &sampled), ("once", &once)] {
        let path = dir.join(format!("{name}.toml"));
        std::fs::write(&path, text).unwrap();
        let o = vtb(&["run", path.to_str().unwrap(), "--out", dir.join(name).to_str().unwrap()]);
        assert_eq!(code(&o), 0, "{name}: {}", String::from_utf8_lossy(&o.stderr));
    }
    let table = read_parquet(&dir.join("sampled/peaks.parquet")).unwrap();
    for col in vtb::response::schema::PEAK_COLUMNS {
        let name = format!("{}_change", col.name);
        assert_eq!(table.numbers(&name).is_some(), col.name != "energy_balance_error", "{name}");
    }
    let change = table.numbers("car_body_acc_ms2_change").unwrap();
    let verified = (0..table.n_rows()).filter(|&r| change.get(r).is_some()).count();
    assert!((4..=16).contains(&verified), "{verified} of 20 verified at fraction 0.5");
    let once = read_parquet(&dir.join("once/peaks.parquet")).unwrap();
    assert!(once.columns.iter().all(|(n, _)| !n.ends_with("_change")));
}
