//! A case that fails while running (an error, or a panic inside the case) becomes a failed
//! row with its reason; the other cases' rows are exactly what they are when run alone.
//!
//! TEST GOAL: the runner catches a real panic and a real solver error amid good cases.
//! Reference: the good cases run on their own.

mod common;

use std::path::Path;
use vtb::report::table::PeakTable;
use vtb::run::runner::{RunOptions, run_cases, run_cases_with};
use vtb::study::Study;

const REST: &str = r#"
[[axis]]
name = "speed_ms"
values = [20, 25, 30, 35]
"#;

fn study_text() -> String {
    common::small_study("failing", REST)
}

#[test]
fn a_panic_and_an_error_are_failed_rows_and_the_rest_is_untouched() {
    let study = Study::from_text(Path::new("failing.toml"), &study_text()).unwrap();
    let options = RunOptions { threads: 2, ..Default::default() };
    let report = run_cases_with(&study.cases, options, |c| match c.index {
        1 => panic!("forced panic in case 1"),
        2 => Err("forced error in case 2".into()),
        _ => vtb::simulate(&c.model().unwrap(), &Default::default()).map(|r| r.peaks).map_err(|e| e.to_string()),
    })
    .unwrap();
    assert!(!report.stopped);
    let table = PeakTable::from_outcomes(&study, &study.cases, &report.outcomes);
    let status = table.texts("status").unwrap();
    let message = table.texts("message").unwrap();
    assert_eq!(status.iter().map(|s| s.as_deref().unwrap()).collect::<Vec<_>>(), ["ok", "failed", "failed", "ok"]);
    assert!(message[1].as_deref().unwrap().contains("panicked: forced panic in case 1"), "{message:?}");
    assert_eq!(message[2].as_deref(), Some("forced error in case 2"));
    assert_eq!(table.failed_rows(), vec![1, 2]);

    // The good rows equal the same cases run alone.
    let alone: Vec<_> = [0, 3].iter().map(|&i| study.cases[i].clone()).collect();
    let alone_report = run_cases(&alone, RunOptions { threads: 1, ..Default::default() }).unwrap();
    let alone_table = PeakTable::from_outcomes(&study, &alone, &alone_report.outcomes);
    for column in ["bridge_disp_mm", "contact_front_max_kn", "car_body_acc_ms2"] {
        let (all, solo) = (table.numbers(column).unwrap(), alone_table.numbers(column).unwrap());
        assert!(all.get(1).is_none() && all.get(2).is_none(), "failed rows have empty peaks");
        assert_eq!((all.get(0), all.get(3)), (solo.get(0), solo.get(1)), "{column}");
    }
}
