//! Cases that differ only in the profile under the wheels run as one batch (one sweep and
//! one small LU per step for all; `solve::simulation::batch`).
//!
//! TEST GOAL: a batch gives every case exactly what the case gives alone, bit for bit:
//! peaks and full histories, with dips, voids and random profiles; cases that cannot
//! share a batch (other speeds, supports, Hertz contact, moving forces) are not put in
//! one, and a case on a contact law falls back to running alone.
//! Reference: the same cases run one by one (`simulate_valid`, `max_batch = 1`).

mod common;

use std::path::Path;
use vtb::run::runner::{RunOptions, default_batch, plan_batches, run_batches_with, run_cases};
use vtb::solve::{SimulationOptions, simulate_batch, simulate_valid};
use vtb::study::Study;

fn study(rest: &str) -> Study {
    Study::from_text(Path::new("batches.toml"), &common::small_study("batches", rest)).unwrap()
}

/// Peaks as JSON text with round-trip floats: equal text, equal bits.
fn bits<T: serde::Serialize>(value: &T) -> String {
    serde_json::to_string(value).unwrap()
}

const DIPS_VOIDS_RANDOM: &str = r#"
[random]
spectrum = "german_high"
seed = 7
samples = 2

[[axis]]
name = "irregularity"
values = ["random_and_dip", "random_and_dip_and_void"]

[[axis]]
name = "dip_depth_mm"
values = [0.5, 2.0]

[[axis]]
name = "speed_ms"
values = [30.0, 45.0]
"#;

#[test]
fn a_batch_gives_each_case_its_own_result_bit_for_bit() {
    let s = study(DIPS_VOIDS_RANDOM);
    let options = SimulationOptions { record_histories: true, ..Default::default() };
    let batches = plan_batches(&s.cases, 16);
    assert!(batches.iter().any(|b| b.len() >= 4), "dips and random samples at one speed share a batch: {batches:?}");
    for batch in &batches {
        let models: Vec<_> = batch.iter().map(|&i| s.cases[i].model().unwrap()).collect();
        let cases: Vec<_> = models.iter().collect();
        let together = simulate_batch(&cases, &options);
        for (case, result) in cases.iter().zip(together) {
            let together = result.unwrap();
            let alone = simulate_valid(case, &options).unwrap();
            assert_eq!(bits(&together.peaks), bits(&alone.peaks));
            assert_eq!(together.histories, alone.histories);
            assert_eq!(together.n_steps, alone.n_steps);
        }
    }
}

#[test]
fn the_runner_batched_and_case_by_case_give_the_same_outcomes() {
    let s = study(DIPS_VOIDS_RANDOM);
    let run = |max_batch| {
        let report = run_cases(&s.cases, RunOptions { threads: 2, max_batch, ..Default::default() }).unwrap();
        report.outcomes.iter().map(|o| (o.index, o.result.as_ref().map(bits).unwrap())).collect::<Vec<_>>()
    };
    let (batched, alone) = (run(0), run(1));
    assert_eq!(batched.len(), s.cases.len());
    assert!(batched.iter().enumerate().all(|(i, (index, _))| *index == s.cases[i].index), "in the cases' order");
    assert_eq!(batched, alone);
}

#[test]
fn batches_hold_only_cases_that_share_their_steps() {
    let s = study(DIPS_VOIDS_RANDOM);
    for batch in plan_batches(&s.cases, 16) {
        let first = s.cases[batch[0]].model().unwrap();
        let first = first.case();
        for &i in &batch {
            let c = s.cases[i].model().unwrap();
            let c = c.case();
            assert_eq!(c.run.speed_m_per_s, first.run.speed_m_per_s, "one speed per batch");
            assert_eq!(c.irregularities.voids, first.irregularities.voids, "one set of supports per batch");
        }
    }
    // Per speed, 2 depths x 2 samples on the plain supports and as many over the void.
    let sizes: Vec<usize> = plan_batches(&s.cases, 16).iter().map(Vec::len).collect();
    assert_eq!(sizes, [4, 4, 4, 4]);
    // A cap splits a group into near-equal parts.
    let capped: Vec<usize> = plan_batches(&s.cases, 3).iter().map(Vec::len).collect();
    assert_eq!(capped, [2, 2, 2, 2, 2, 2, 2, 2], "4 split by a cap of 3: 2 + 2, not 3 + 1");
    assert!(plan_batches(&s.cases, 1).iter().all(|b| b.len() == 1));
}

#[test]
fn cases_on_a_contact_law_run_alone_and_give_their_own_result() {
    let s = study(
        r#"
run.contact = "hertz"
run.time_step_s = 0.0005

[[axis]]
name = "irregularity"
values = ["dip"]

[[axis]]
name = "dip_depth_mm"
values = [0.5, 1.0]
"#,
    );
    assert!(plan_batches(&s.cases, 16).iter().all(|b| b.len() == 1), "a contact law is not linear: no batch");
    // Handed a batch anyway, simulate_batch falls back to one case at a time.
    let options = SimulationOptions::default();
    let models: Vec<_> = s.cases.iter().map(|c| c.model().unwrap()).collect();
    let cases: Vec<_> = models.iter().collect();
    for (case, result) in cases.iter().zip(simulate_batch(&cases, &options)) {
        assert_eq!(bits(&result.unwrap().peaks), bits(&simulate_valid(case, &options).unwrap().peaks));
    }
}

#[test]
fn a_panic_inside_a_batch_fails_only_its_case() {
    let s = study(DIPS_VOIDS_RANDOM);
    let batch: Vec<usize> = plan_batches(&s.cases, 16).into_iter().find(|b| b.len() >= 3).unwrap();
    let culprit = s.cases[batch[1]].index;
    let report = run_batches_with(
        &s.cases,
        std::slice::from_ref(&batch),
        RunOptions { threads: 1, ..Default::default() },
        |group| {
            assert!(
                group.len() == 1 || group.iter().all(|c| c.index != culprit),
                "forced panic: case {culprit} in a batch"
            );
            group
                .iter()
                .map(|c| {
                    if c.index == culprit {
                        panic!("forced panic in case {culprit}");
                    }
                    simulate_valid(&c.model().unwrap(), &Default::default()).map(|r| r.peaks).map_err(|e| e.to_string())
                })
                .collect()
        },
    )
    .unwrap();
    assert_eq!(report.outcomes.len(), batch.len());
    for o in &report.outcomes {
        match o.index == culprit {
            true => assert!(o.result.as_ref().unwrap_err().contains("forced panic"), "{:?}", o.result),
            false => assert!(o.result.is_ok(), "case {} failed: {:?}", o.index, o.result),
        }
    }
}

#[test]
fn a_batch_wider_than_one_kernel_gives_each_case_its_own_result() {
    // Ten random samples at one speed: ten full columns and four wheel columns, so the
    // sweep runs in strided chunks of eight with full columns in two of them, and the
    // track responses sum ten cases side by side.
    let s = study(
        r#"
[random]
spectrum = "german_high"
seed = 11
samples = 10

[[axis]]
name = "irregularity"
values = ["random_and_dip"]
"#,
    );
    let batches = plan_batches(&s.cases, 16);
    assert_eq!(batches.iter().map(Vec::len).collect::<Vec<_>>(), [10]);
    let options = SimulationOptions::default();
    let models: Vec<_> = s.cases.iter().map(|c| c.model().unwrap()).collect();
    let cases: Vec<_> = models.iter().collect();
    for (case, result) in cases.iter().zip(simulate_batch(&cases, &options)) {
        assert_eq!(bits(&result.unwrap().peaks), bits(&simulate_valid(case, &options).unwrap().peaks));
    }
}

#[test]
fn a_short_study_is_spread_over_the_workers() {
    // By default a batch is small enough that each worker gets four: 24 cases that could
    // share one batch run as eight batches of three on two workers, 16 cases on eight
    // workers one by one, and a large study in batches of 16; the outcomes are those of
    // the cases run alone.
    assert_eq!(default_batch(24, 2), 3);
    assert_eq!(default_batch(16, 8), 1);
    assert_eq!(default_batch(10_000, 2), 16);
    let s = study(
        r#"
[random]
spectrum = "german_low"
seed = 3
samples = 24

[[axis]]
name = "irregularity"
values = ["random"]
"#,
    );
    assert_eq!(plan_batches(&s.cases, default_batch(s.cases.len(), 2)).len(), 8);
    let run = |max_batch| {
        let report = run_cases(&s.cases, RunOptions { threads: 2, max_batch, ..Default::default() }).unwrap();
        report.outcomes.iter().map(|o| o.result.as_ref().map(bits).unwrap()).collect::<Vec<_>>()
    };
    assert_eq!(run(0), run(1));
}
