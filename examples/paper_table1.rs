//! The paper's Table 1 beside vtb's values, as Markdown (the tables of docs/paper-table1.md).
//!
//! Run: `cargo run --release --example paper_table1`
//!
//! Peaks over the bridge passage (the default peak window), as `vtb run` reports them.
use vtb::model::preset::{IrregularityKind, PAPER_TABLE1, paper_case};
use vtb::response::CasePeaks;
use vtb::{SimulationOptions, simulate};

/// Table 1 of the paper, per type: car mm, car m/s², rail mm, rail m/s², bridge mm,
/// bridge m/s², front contact kN (the preset module holds the printed values).
const PAPER: [[f64; 7]; 4] = [PAPER_TABLE1[0].1, PAPER_TABLE1[1].1, PAPER_TABLE1[2].1, PAPER_TABLE1[3].1];
const ROWS: [&str; 7] = [
    "Car body displacement (mm)",
    "Car body acceleration (m/s²)",
    "Rail midpoint displacement (mm)",
    "Rail midpoint acceleration (m/s²)",
    "Bridge midpoint displacement (mm)",
    "Bridge midpoint acceleration (m/s²)",
    "Front contact force, max (kN)",
];

fn values(p: &CasePeaks) -> [f64; 7] {
    [
        p.car_body_disp_mm(),
        p.car_body_acc_ms2(),
        p.rail_disp_mm(),
        p.rail_acc_ms2(),
        p.bridge_disp_mm(),
        p.bridge_acc_ms2(),
        p.contact_front().max / 1e3,
    ]
}

fn run(kind: IrregularityKind, refine: bool) -> CasePeaks {
    let mut case = paper_case(kind);
    if refine {
        case.run.element_length_m = 0.0625;
        case.run.time_step_s = 0.000125;
    }
    simulate(&case, &SimulationOptions::default()).expect("paper case runs").peaks
}

fn main() {
    let preset: Vec<CasePeaks> = IrregularityKind::PAPER_TYPES.iter().map(|&k| run(k, false)).collect();
    let fine: Vec<CasePeaks> = IrregularityKind::PAPER_TYPES.iter().map(|&k| run(k, true)).collect();
    for (t, kind) in IrregularityKind::PAPER_TYPES.iter().enumerate() {
        println!("\n### Type {} ({kind:?})\n", t + 1);
        println!("| response | paper | vtb, paper mesh and step | diff | vtb, converged | diff |");
        println!("|---|---|---|---|---|---|");
        let (a, b) = (values(&preset[t]), values(&fine[t]));
        for r in 0..7 {
            let want = PAPER[t][r];
            let pct = |v: f64| 100.0 * (v - want) / want;
            println!(
                "| {} | {want} | {:.4} | {:+.1} % | {:.4} | {:+.1} % |",
                ROWS[r],
                a[r],
                pct(a[r]),
                b[r],
                pct(b[r])
            );
        }
        let (wa, wb) = (preset[t].wheel_load_front().max / 1e3, fine[t].wheel_load_front().max / 1e3);
        let want = PAPER[t][6];
        println!(
            "| Front wheel load (static + suspension), max (kN) | ({want}) | {wa:.4} | {:+.1} % | {wb:.4} | {:+.1} % |",
            100.0 * (wa - want) / want,
            100.0 * (wb - want) / want
        );
        println!(
            "| Front contact force, min (kN) / unloading ratio | - | {:.2} / {:.3} | | {:.2} / {:.3} | |",
            preset[t].contact_front().min / 1e3,
            preset[t].unloading_ratio(),
            fine[t].contact_front().min / 1e3,
            fine[t].unloading_ratio()
        );
        println!(
            "| Rear contact force, max / min (kN) | - | {:.2} / {:.2} | | {:.2} / {:.2} | |",
            preset[t].contact_rear().max / 1e3,
            preset[t].contact_rear().min / 1e3,
            fine[t].contact_rear().max / 1e3,
            fine[t].contact_rear().min / 1e3
        );
        println!(
            "| Bridge midpoint acceleration, EN 1990 A2 band (m/s²) | - | {:.4} | | {:.4} | |",
            preset[t].bridge_acc_en_ms2(),
            fine[t].bridge_acc_en_ms2()
        );
        println!(
            "| Time with a wheel in tension (s) | - | {:.4} | | {:.4} | |",
            preset[t].contact_loss_s, fine[t].contact_loss_s
        );
    }
}
