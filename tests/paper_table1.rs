//! The paper's Table 1: the four irregularity types at the paper's mesh and time step.
//!
//! TEST GOAL: the bars of issue 2 against the paper's printed values (Table 1 of "A
//! versatile method for analyzing the influence of track irregularity on vehicle-track-
//! bridge coupled system"): smooth-track car-body and bridge midpoint displacement and
//! front contact force within 5 %, rail midpoint displacement within 7 %. The
//! accelerations, the dip-case contact force and the void case are not asserted against
//! the paper: docs/paper-table1.md shows why they differ. What the paper says of its
//! table qualitatively (which responses a dip or a void changes) is asserted instead.
//!
//! Model: preset `paper_case` (0.25 m elements, dt = 0.005 s, Newmark γ = 0.55).

mod common;

use vtb::model::preset::{IrregularityKind, paper_case};
use vtb::response::CasePeaks;
use vtb::{SimulationOptions, simulate};

fn peaks(kind: IrregularityKind) -> CasePeaks {
    simulate(&paper_case(kind), &SimulationOptions::default()).unwrap().peaks
}

#[test]
fn smooth_track_against_the_paper() {
    let p = peaks(IrregularityKind::SMOOTH);
    common::assert_close("car body displacement (mm)", p.car_body_disp_mm(), 2.2280, 0.05);
    common::assert_close("bridge midpoint displacement (mm)", p.bridge_disp_mm(), 2.1170, 0.05);
    common::assert_close("front contact force (kN)", p.contact_front().max / 1e3, 135.30, 0.05);
    common::assert_close("rail midpoint displacement (mm)", p.rail_disp_mm(), 2.4070, 0.07);
}

#[test]
fn what_each_irregularity_changes() {
    let [smooth, dip, void, both] = IrregularityKind::PAPER_TYPES.map(peaks);
    // A 1 m, 1 mm dip leaves the displacements of car body and bridge almost as they are
    // (paper: identical to 4 digits) ...
    common::assert_close("car body, dip vs smooth", dip.car_body_disp_mm(), smooth.car_body_disp_mm(), 0.01);
    common::assert_close("bridge, dip vs smooth", dip.bridge_disp_mm(), smooth.bridge_disp_mm(), 0.01);
    // ... and multiplies the rail acceleration (paper: 7.3 -> 21.9 m/s²).
    assert!(dip.rail_acc_ms2() > 3.0 * smooth.rail_acc_ms2());
    assert!(dip.bridge_acc_ms2() > 3.0 * smooth.bridge_acc_ms2());
    // The wheel load with the dip (static + suspension force) is the paper's "contact
    // force" of the dip case: 138.3 kN.
    common::assert_close("front wheel load with the dip (kN)", dip.wheel_load_front().max / 1e3, 138.3, 0.03);
    // A void under the rail midpoint lowers the rail there.
    assert!(void.rail_disp_mm() > smooth.rail_disp_mm() * 1.05);
    // Both together load the rail more than either alone (paper's conclusion).
    assert!(both.rail_disp_mm() > void.rail_disp_mm() && both.rail_disp_mm() > dip.rail_disp_mm());
    assert!(both.rail_acc_ms2() > dip.rail_acc_ms2());
    // The unloading ratio of the dip case is real but far from wheel lift.
    assert!(dip.unloading_ratio() > 0.2 && dip.unloading_ratio() < 0.5);
}
