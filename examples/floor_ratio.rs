//! One paper case and its floor (one solve per step), for instruction counts:
//! `valgrind --tool=callgrind --collect-atstart=no --toggle-collect='floor_ratio::time_loop' --toggle-collect='floor_ratio::floor' target/release/examples/floor_ratio`
//! (a glob such as `*time_loop*` also matches the library's `time_loop`, whose entry toggles
//! collection off again).
use vtb::model::preset::{IrregularityKind, paper_case};
use vtb::solve::{PreparedCase, SimulationOptions};

#[inline(never)]
fn time_loop(p: &PreparedCase) -> f64 {
    p.time_loop(&SimulationOptions::default()).unwrap().peaks.rail_disp_mm()
}

#[inline(never)]
fn floor(p: &PreparedCase, rhs: &[f64], b: &mut [f64]) {
    for _ in 0..p.n_steps() {
        b.copy_from_slice(rhs);
        p.factor().solve_in_place(b);
    }
}

fn main() {
    let case = paper_case(IrregularityKind::SMOOTH);
    let prepared = PreparedCase::new(&case).unwrap();
    let rhs: Vec<f64> = (0..prepared.track.dofs.len()).map(|i| ((i % 7) as f64 - 3.0) * 1e3).collect();
    let mut b = rhs.clone();
    let t0 = std::time::Instant::now();
    let v = time_loop(&prepared);
    let t1 = std::time::Instant::now();
    floor(&prepared, &rhs, &mut b);
    let t2 = std::time::Instant::now();
    println!(
        "time loop {:.2} ms, floor {:.2} ms ({})",
        (t1 - t0).as_secs_f64() * 1e3,
        (t2 - t1).as_secs_f64() * 1e3,
        v + b[0]
    );
}
