//! The summary compares the governing case of a bound on `bridge_acc_en_ms2` under both
//! definitions of the EN band (modal and low-pass) and says so where they differ by more
//! than 10 % (issue 33).

mod common;

use common::bin::{code, vtb};
use vtb::report::table::parquet::read_parquet;

/// The paper's dip case at 66 m/s, the speed sweep's governing case: issue 33 measured
/// 5.5 m/s² from the bridge's modes and 3.6 m/s² low-passed at 62 m/s.
fn study(en_band: &str) -> String {
    format!(
        "name = \"en-band-{en_band}\"\n[base]\npreset = \"paper\"\nrun.max_advance_per_step = 0.125\n\
         observation.en_band = \"{en_band}\"\n[[case]]\nirregularity = \"dip\"\nspeed_ms = 66.0\n[[bound]]\ncolumn = \
         \"bridge_acc_en_ms2\"\nmax = 3.5\n"
    )
}

/// TEST GOAL: the summary of a modal run names the governing case's low-passed value, and
/// that value is the `bridge_acc_en_ms2` of the same case run with
/// `observation.en_band = "lowpass"` (to 4 digits, as printed); the two differ by more
/// than 10 % here, and the bound fails on one and holds on the other, which the summary
/// says.
#[test]
fn the_governing_case_is_given_under_both_definitions() {
    let dir = common::scratch("en-band", "both");
    let mut values = vec![];
    for band in ["modal", "lowpass"] {
        let path = dir.join(format!("{band}.toml"));
        std::fs::write(&path, study(band)).unwrap();
        let out = dir.join(band);
        let o = vtb(&["run", path.to_str().unwrap(), "--out", out.to_str().unwrap()]);
        // Modal: 5.9 m/s², above the 3.5 m/s² bound; low-passed 3.2 m/s², below it.
        let exit = if band == "modal" { 3 } else { 0 };
        assert_eq!(code(&o), exit, "{band}: {}", String::from_utf8_lossy(&o.stderr));
        let table = read_parquet(&out.join("peaks.parquet")).unwrap();
        values.push(table.numbers("bridge_acc_en_ms2").unwrap().get(0).unwrap());
    }
    let (modal, lowpass) = (values[0], values[1]);
    assert!((modal - lowpass).abs() > 0.10 * modal, "modal {modal}, lowpass {lowpass}");
    let summary = std::fs::read_to_string(dir.join("modal/summary.md")).unwrap();
    let digits = |v: f64| vtb::report::table::number::significant(v, 4);
    let line = summary.lines().find(|l| l.starts_with("- Bound 1 governed by")).unwrap_or_else(|| panic!("{summary}"));
    assert!(line.contains(&format!("{} m/s² of the bridge's modes", digits(modal))), "{line}");
    assert!(line.contains(&format!("{} m/s² low-passed", digits(lowpass))), "{line}");
    assert!(line.contains("the bound holds under the other definition: the verdict rests on how"), "{line}");
}
