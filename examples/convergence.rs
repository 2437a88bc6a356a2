//! Mesh and time-step convergence of the Table-1 peaks, written as Markdown to stdout.
//!
//! Run: `cargo run --release --example convergence > docs/convergence-data.md`
use vtb::model::preset::{IrregularityKind, paper_case};
use vtb::model::settings::Integrator;
use vtb::{SimulationOptions, simulate};

fn main() {
    let integrators = [
        ("average acceleration", Integrator::AverageAcceleration),
        ("damped Newmark γ = 0.55", Integrator::DampedNewmark { gamma: 0.55 }),
    ];
    let grid: &[(f64, f64)] = &[
        (0.25, 0.005),
        (0.25, 0.0025),
        (0.25, 0.001),
        (0.25, 0.0005),
        (0.25, 0.00025),
        (0.125, 0.0005),
        (0.125, 0.00025),
        (0.0625, 0.00025),
        (0.0625, 0.000125),
    ];
    println!(
        "| type | integrator | h (m) | dt (s) | v dt / h | car mm | car m/s² | rail mm | rail m/s² | bridge mm | bridge m/s² | front max kN | front min kN | rear min kN | wheel load front kN |"
    );
    println!("|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|");
    for kind in IrregularityKind::PAPER_TYPES {
        for (name, integrator) in integrators {
            for &(h, dt) in grid {
                let mut case = paper_case(kind);
                case.run.element_length_m = h;
                case.run.time_step_s = dt;
                case.run.integrator = integrator;
                let r = simulate(&case, &SimulationOptions::default()).expect("case runs");
                let p = &r.peaks;
                println!(
                    "| {kind:?} | {name} | {h} | {dt} | {:.3} | {:.4} | {:.4} | {:.4} | {:.3} | {:.4} | {:.4} | {:.2} | {:.2} | {:.2} | {:.2} |",
                    case.run.speed_m_per_s * dt / h,
                    p.car_body_disp_mm(),
                    p.car_body_acc_ms2(),
                    p.rail_disp_mm(),
                    p.rail_acc_ms2(),
                    p.bridge_disp_mm(),
                    p.bridge_acc_ms2(),
                    p.contact_front().max / 1e3,
                    p.contact_front().min / 1e3,
                    p.contact_rear().min / 1e3,
                    p.wheel_load_front().max / 1e3,
                );
            }
        }
    }
}
