//! Loading and validating large studies: expansion and per-case validation must be
//! linear in the number of cases (a 150,000-case file once took 69 s, because checking
//! case names for duplicates compared every pair).
//!
//! Run: `cargo bench --bench validation`

use std::path::Path;
use vtb::study::Study;

fn main() {
    divan::main();
}

/// `n` explicit `[[case]]` entries, each with its own name and speed.
fn explicit_cases(n: usize) -> String {
    let mut s = String::from("[base]\npreset = \"paper\"\nrun.max_advance_per_step = 0.5\n");
    for i in 0..n {
        s.push_str(&format!("[[case]]\nname = \"c{i}\"\nspeed_ms = {}\n", 20.0 + (i % 80) as f64));
    }
    s
}

/// `n` cases from two axes.
fn axis_cases(n: usize) -> String {
    let speeds: Vec<String> = (0..100).map(|i| format!("{}", 20.0 + 0.8 * i as f64)).collect();
    let depths: Vec<String> = (0..n / 100).map(|i| format!("{}", 0.5 + 1e-3 * i as f64)).collect();
    format!(
        "[base]\npreset = \"paper\"\nrun.max_advance_per_step = 0.5\n[[case]]\nirregularity = \"dip\"\n[[axis]]\nname = \"speed_ms\"\nvalues = [{}]\n\
         [[axis]]\nname = \"dip_depth_mm\"\nvalues = [{}]\n",
        speeds.join(", "),
        depths.join(", ")
    )
}

#[divan::bench(args = [10_000, 100_000], sample_count = 3)]
fn explicit(n: usize) {
    let text = explicit_cases(n);
    let study = Study::from_text(Path::new("big.toml"), divan::black_box(&text)).unwrap();
    assert_eq!(study.cases.len(), n);
}

#[divan::bench(args = [10_000, 100_000], sample_count = 3)]
fn axes(n: usize) {
    let text = axis_cases(n);
    let study = Study::from_text(Path::new("big.toml"), divan::black_box(&text)).unwrap();
    assert_eq!(study.cases.len(), n);
}
