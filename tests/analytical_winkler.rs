//! Beam on a Winkler foundation under a static point load.
//!
//! TEST GOAL: the rail on the paper's continuous layer, loaded by one wheel load in the
//! middle of a 90 m track, deflects `w = P β / (2k)` under the load, β = (k / 4EI)^¼,
//! within 1 %.
//!
//! ```text
//!                     | P = 134.76 kN
//!   ==================v==================   rail EI = 2.06e11 x 4.074e-5 N m²
//!   \/\/\/\/\/\/\/\/\/\/\/\/\/\/\/\/\/\/\   k = 1.316e8 N/m²  (rigid ground below)
//! ```
//! Reference: M. Hetényi, *Beams on Elastic Foundation* (1946), section 10, eq. (10a).
//!
//! Also shows what the paper's dummy slab (I_s = m_s = 1e-10, pads 1e13 N/m at every
//! node) does: it softens the track by an amount that shrinks with the element length,
//! and tends to the rail-on-layer value.

mod common;

use vtb::fe::Layer;
use vtb::model::layout::Layout;
use vtb::model::preset;
use vtb::solve::PreparedCase;

const LOAD_N: f64 = 134_764.875;

fn deflection_under_load(with_dummy_slab: bool, element_m: f64) -> f64 {
    let mut case = preset::paper_case(preset::IrregularityKind::SMOOTH);
    case.vehicle = common::moving_force(LOAD_N);
    if !with_dummy_slab {
        case.track.slab = None;
    }
    case.layout = Layout { left_embankment_m: 45.0, spans: vec![], right_embankment_m: 45.0 };
    case.run.element_length_m = element_m;
    case.run.max_advance_per_step = Some(0.5); // static only; keeps the step legal on fine meshes
    case.run.entry_margin_m = 40.0;
    let prepared = PreparedCase::new(&case).unwrap();
    let st = prepared.static_equilibrium(45.0).unwrap();
    let (q, p) = (st.track, st.contact_n);
    assert!((p[0] - LOAD_N).abs() < 1e-6 * LOAD_N);
    let (e, xi) = prepared.track.mesh.locate(45.0);
    assert_eq!(xi, 0.0, "the load sits on a node");
    q[prepared.track.dofs.node(Layer::Rail, e).unwrap()[0].unwrap()]
}

fn hetenyi() -> f64 {
    let t = preset::paper_track();
    let (k, ei) = (t.support.stiffness_n_per_m2, t.rail.flexural_rigidity_nm2());
    let beta = (k / (4.0 * ei)).powf(0.25);
    LOAD_N * beta / (2.0 * k)
}

#[test]
fn rail_on_layer_matches_hetenyi() {
    let want = hetenyi(); // 0.7204 mm
    assert!((want - 0.7204e-3).abs() < 1e-7, "hand value of the reference: {want}");
    common::assert_close("w(0), h = 0.25 m", deflection_under_load(false, 0.25), want, 0.01);
    common::assert_close("w(0), h = 0.5 m", deflection_under_load(false, 0.5), want, 0.01);
}

#[test]
fn dummy_slab_tends_to_rail_on_layer() {
    let want = hetenyi();
    let coarse = deflection_under_load(true, 0.25);
    let fine = deflection_under_load(true, 0.0625);
    let err = |w: f64| (w - want) / want;
    eprintln!("dummy slab: h = 0.25 m {:+.4}, h = 0.0625 m {:+.4}", err(coarse), err(fine));
    // Softer than the rail on the layer, less so on a finer mesh (measured: +4.6 %, +0.1 %).
    assert!(err(coarse) > 0.0 && err(fine) > 0.0);
    assert!(err(fine) < 0.25 * err(coarse), "coarse {:.4}, fine {:.4}", err(coarse), err(fine));
    assert!(err(fine) < 0.01);
}
