//! Trains, acceleration and braking, and the Wilson-θ integrator.

mod common;

use vtb::model::layout::Layout;
use vtb::model::preset::{self, IrregularityKind, paper_case};
use vtb::model::settings::Integrator;
use vtb::multibody::RigidVehicle;
use vtb::solve::PreparedCase;
use vtb::{SimulationOptions, simulate};

/// TEST GOAL: three coupled paper cars standing on the track (one on the span): the
/// contact forces carry the train's weight, 3 x 54,950 kg x 9.81 m/s², to 1e-9.
#[test]
fn a_standing_train_is_carried_by_its_wheels() {
    let mut case = paper_case(IrregularityKind::SMOOTH);
    case.train.count = 3;
    case.train.coupling_distance_m = 5.0;
    case.layout.left_embankment_m = 80.0;
    case.layout.right_embankment_m = 80.0;
    let prepared = PreparedCase::new(&case).unwrap();
    let weight = RigidVehicle::from_case(&case).weight_n();
    common::assert_close("train weight by hand", weight, 3.0 * 54_950.0 * 9.81, 1e-12);
    let p = prepared.static_equilibrium(120.0).unwrap().contact_n;
    assert_eq!(p.len(), 12);
    assert!((p.iter().sum::<f64>() - weight).abs() <= 1e-9 * weight);
}

/// TEST GOAL: accelerating at 1.5 m/s² from 15 m/s along a 200 m embankment the contact
/// forces stay at the static axle load (134.765 kN by hand) within 1 %: the moving-contact
/// terms in `a` add no drift. Braking at -3 m/s² from 15 m/s stops the train after
/// v²/2|a| = 37.5 m and the run ends there, after v/|a| = 5 s.
#[test]
fn accelerating_and_braking_keep_the_static_load() {
    let mut case = paper_case(IrregularityKind::SMOOTH);
    case.layout = Layout { left_embankment_m: 100.0, spans: vec![], right_embankment_m: 100.0 };
    // Peaks over the whole run: the braking train stops (at 62.5 m) short of the track
    // midpoint, where the rail is observed by default.
    case.observation.peak_window = vtb::model::observation::PeakWindow::WholeRun;
    case.observation.rail_point_m = Some(40.0);
    case.run.time_step_s = 0.001;
    case.run.speed_m_per_s = 15.0;
    case.run.acceleration_m_per_s2 = 1.5;
    let r = simulate(&case, &SimulationOptions::default()).unwrap();
    for e in &r.peaks.contact {
        common::assert_close("largest contact force", e.max, 134_764.875, 0.01);
        common::assert_close("smallest contact force", e.min, 134_764.875, 0.01);
    }
    case.run.acceleration_m_per_s2 = -3.0;
    let r = simulate(&case, &SimulationOptions { record_histories: true, ..Default::default() }).unwrap();
    let h = r.histories.unwrap();
    common::assert_close("stop time", *h.time_s.last().unwrap(), 5.0, 2e-3);
    common::assert_close("stop distance", h.front_wheel_m.last().unwrap() - h.front_wheel_m[0], 37.5, 1e-6);
    for e in &r.peaks.contact {
        common::assert_close("contact force while braking", e.max, 134_764.875, 0.01);
    }
}

/// TEST GOAL: on the paper's smooth case at dt = 0.5 ms, Wilson-θ (θ = 1.4) and Newmark
/// (γ = 0.55) give the same displacements within 0.2 % and front contact force within
/// 0.5 % (both converged: docs/convergence.md).
#[test]
fn wilson_theta_agrees_with_newmark_when_refined() {
    let run = |integrator| {
        let mut case = paper_case(IrregularityKind::SMOOTH);
        case.run.time_step_s = 0.0005;
        case.run.integrator = integrator;
        simulate(&case, &SimulationOptions::default()).unwrap().peaks
    };
    let (w, n) = (run(Integrator::WilsonTheta { theta: 1.4 }), run(Integrator::DampedNewmark { gamma: 0.55 }));
    common::assert_close("car body", w.car_body_disp_mm(), n.car_body_disp_mm(), 2e-3);
    common::assert_close("rail", w.rail_disp_mm(), n.rail_disp_mm(), 2e-3);
    common::assert_close("bridge", w.bridge_disp_mm(), n.bridge_disp_mm(), 2e-3);
    common::assert_close("front contact", w.contact_front().max, n.contact_front().max, 5e-3);
}

/// TEST GOAL: six paper cars, 25 m apart axle to axle (20 m wheelbase + 5 m coupling),
/// over a 30 m simply supported span made more flexible than the paper's (I = 0.836 m⁴,
/// f₁ = 2.50 Hz): the peak deck acceleration against speed peaks at the first
/// resonance v = f₁ d = 62.5 m/s, within the sweep's 1 m/s.
/// Reference: L. Frýba, *Dynamics of Railway Bridges* (1996), section 9.2, resonance of
/// a bridge under a row of equal, equally spaced loads: v_i = f_j d / i. (On the paper's
/// stiffer span the first resonance lies at 116 m/s; studies/train-resonance.toml uses
/// this flexible span too.)
#[test]
fn a_train_of_equal_cars_resonates_where_theory_says() {
    let mut span = preset::paper_span();
    span.section.second_moment_m4 = 0.836;
    let f1 = (std::f64::consts::PI / span.length_m).powi(2)
        * (span.section.flexural_rigidity_nm2() / span.section.mass_per_length_kg_per_m).sqrt()
        / (2.0 * std::f64::consts::PI);
    let v_res = f1 * 25.0;
    assert!((v_res - 62.47).abs() < 0.01, "theory by hand: {v_res}");
    let speeds: Vec<f64> = (57..=67).map(f64::from).collect();
    let acc: Vec<f64> = speeds
        .iter()
        .map(|&v| {
            let mut case = paper_case(IrregularityKind::SMOOTH);
            case.train.count = 6;
            case.train.coupling_distance_m = 5.0;
            case.layout = Layout { left_embankment_m: 160.0, spans: vec![span], right_embankment_m: 160.0 };
            case.run.element_length_m = 0.5;
            case.run.speed_m_per_s = v;
            case.run.max_advance_per_step = Some(0.5);
            simulate(&case, &SimulationOptions::default()).unwrap().peaks.bridge_acc_ms2()
        })
        .collect();
    let best = (0..speeds.len()).max_by(|&a, &b| acc[a].total_cmp(&acc[b])).unwrap();
    assert!(best > 0 && best < speeds.len() - 1, "a peak inside the sweep: {acc:?}");
    assert!((speeds[best] - v_res).abs() <= 1.0, "peak at {} m/s, theory {v_res:.2} m/s: {acc:?}", speeds[best]);
    // A resonance, not a trend: the peak stands well above both ends of the sweep.
    assert!(acc[best] > 1.2 * acc[0] && acc[best] > 1.2 * acc[speeds.len() - 1], "{acc:?}");
}

/// TEST GOAL: a two-span continuous bridge observed at both midspans: the bridge peak
/// is the worse of the two points, and the first span's midpoint (main point, nearest
/// the track middle) deflects like the second by symmetry of the passage, within 5 %.
#[test]
fn several_bridge_points_on_a_continuous_bridge() {
    let mut case = paper_case(IrregularityKind::SMOOTH);
    let mut span = preset::paper_span();
    span.continuous_with_next = true;
    let mut second = preset::paper_span();
    second.continuous_with_next = false;
    case.layout = Layout { left_embankment_m: 45.0, spans: vec![span, second], right_embankment_m: 45.0 };
    case.observation.bridge_point_m = Some(60.0);
    case.observation.extra_bridge_points_m = vec![90.0];
    let p = simulate(&case, &SimulationOptions::default()).unwrap().peaks;
    assert_eq!(p.bridge_disp.len(), 2);
    let (a, b) = (p.bridge_disp[0].max, p.bridge_disp[1].max);
    assert_eq!(p.bridge_disp_mm(), a.max(b) * 1e3);
    common::assert_close("midspan 2 vs midspan 1", b, a, 0.05);
    // Continuity lowers the midspan deflection below that of the simple span (2.14 mm).
    assert!(a * 1e3 < 2.0, "continuous span deflects less: {} mm", a * 1e3);
}

/// TEST GOAL: a study over the number of vehicles and the integrator runs, and a train's
/// table has per-vehicle columns whose extremes bound the train-wide ones.
#[test]
fn train_axes_and_per_vehicle_columns() {
    let text = r#"
[base]
preset = "paper"
run.element_length_m = 0.5
train.coupling_distance_m = 5.0
layout.left_embankment_m = 80.0
layout.right_embankment_m = 80.0
[[axis]]
name = "train.count"
values = [1, 3]
[[axis]]
name = "integrator"
values = ["damped_newmark", "wilson_theta"]
"#;
    let study = vtb::study::Study::from_text(std::path::Path::new("trains.toml"), text).unwrap();
    assert_eq!(study.cases.len(), 4);
    let fourth = study.cases[3].model().unwrap();
    assert_eq!(fourth.train.count, 3);
    assert_eq!(fourth.run.integrator, Integrator::WilsonTheta { theta: 1.4 });
    let options = vtb::run::runner::RunOptions { threads: 2, ..Default::default() };
    let outcomes = vtb::run::runner::run_cases(&study.cases, options).unwrap().outcomes;
    let table = vtb::report::table::PeakTable::from_outcomes(&study, &study.cases, &outcomes);
    let front_min = table.numbers("contact_front_min_kn").unwrap();
    for k in 0..3 {
        let v = table.numbers(&format!("vehicle{k}_contact_min_kn")).unwrap();
        // Row 0 is the single car: it is vehicle 0 and has no vehicles 1 and 2.
        assert_eq!(v.get(0).is_some(), k == 0, "vehicle {k} of the single car");
        assert!(v.get(2).is_some());
        assert!(v.get(2).unwrap() <= front_min.get(2).unwrap() + 1e-9);
    }
    // The Wilson-θ and Newmark runs of the 3-car train agree to 1 % at this step.
    let disp = table.numbers("bridge_disp_mm").unwrap();
    common::assert_close("Wilson vs Newmark, 3 cars", disp.get(3).unwrap(), disp.get(2).unwrap(), 0.01);
    // Two bogies of neighbouring cars share the span: the train deflects it more.
    assert!(disp.get(2).unwrap() > disp.get(0).unwrap(), "more cars, more deck deflection");
}

/// `train.hslm` makes the train an HSLM-A train of moving axle loads (EN 1991-2 Annex E;
/// the axle positions are tested against hand values in `src/model/hslm.rs`): every axle
/// at its place with its load, and the train's weight carried by the track.
#[test]
fn an_hslm_train_is_its_axle_loads() {
    use vtb::model::hslm::Hslm;
    use vtb::model::vehicle::Vehicle;
    let text = r#"
[base]
preset = "paper"
layout.left_embankment_m = 420.0
layout.right_embankment_m = 420.0
run.element_length_m = 0.5
[[case]]
name = "A1"
"train.hslm" = "A1"
[[case]]
name = "A4"
"train.hslm" = "A4"
"#;
    let study = vtb::study::Study::from_text(std::path::Path::new("hslm.toml"), text).unwrap();
    for (c, train) in study.cases.iter().zip([Hslm::A1, Hslm::A4]) {
        let c_model = c.model().unwrap();
        let vehicles = c_model.train.vehicles(&c_model.vehicle);
        let [Vehicle::MovingForces(f)] = &vehicles[..] else { panic!("{vehicles:?}") };
        assert_eq!(f.positions_behind_front_m, train.axle_positions_m());
        assert!(f.loads_n.iter().all(|&p| p == train.axle_load_n()));
        let prepared = vtb::solve::PreparedCase::new(&c_model).unwrap();
        let (front, _) = c_model.front_wheel_travel_m(train.span_m());
        let s = prepared.static_equilibrium(front).unwrap();
        let weight = f.loads_n.len() as f64 * train.axle_load_n();
        common::assert_close("contact forces = train weight", s.contact_n.iter().sum(), weight, 1e-9);
    }
    // A train that does not fit, and a train EN 1991-2 does not have, are refused at the
    // key that names the train.
    let short = text.replace("420.0", "100.0");
    let err = vtb::study::Study::from_text(std::path::Path::new("hslm.toml"), &short).unwrap_err().to_string();
    assert!(err.contains("key `train.hslm`") && err.contains("does not fit"), "{err}");
    let coupled =
        text.replace("run.element_length_m = 0.5", "run.element_length_m = 0.5\ntrain.coupling_distance_m = 5.0");
    let err = vtb::study::Study::from_text(std::path::Path::new("hslm.toml"), &coupled).unwrap_err().to_string();
    assert!(err.contains("train.coupling_distance_m = 5 is not allowed") && err.contains("ignored"), "{err}");
    let unknown = text.replace("\"A4\"\n", "\"A11\"\n");
    let err = vtb::study::Study::from_text(std::path::Path::new("hslm.toml"), &unknown).unwrap_err().to_string();
    assert!(err.contains("key `train.hslm`") && err.contains("unknown variant `A11`"), "{err}");
}

/// `train.axles` carries any axle-load train as moving forces (positions measured along
/// the train; only their differences count): the axle loads at their places, and bad
/// axles refused at their key.
#[test]
fn an_axle_load_train_is_its_axles() {
    use vtb::model::vehicle::Vehicle;
    let text = r#"
[base]
preset = "paper"
layout.left_embankment_m = 60.0
layout.right_embankment_m = 60.0
train.axles = [{ position_m = 2.0, load_kn = 200.0 }, { position_m = 4.5, load_kn = 200.0 }, { position_m = 14.0, load_kn = 150.0 }]
"#;
    let study = vtb::study::Study::from_text(std::path::Path::new("axles.toml"), text).unwrap();
    let c = &study.cases[0].model().unwrap();
    let vehicles = c.train.vehicles(&c.vehicle);
    let [Vehicle::MovingForces(f)] = &vehicles[..] else { panic!("{vehicles:?}") };
    assert_eq!(f.positions_behind_front_m, [0.0, 2.5, 12.0]);
    assert_eq!(f.loads_n, [200e3, 200e3, 150e3]);
    let prepared = vtb::solve::PreparedCase::new(c).unwrap();
    let s = prepared.static_equilibrium(c.front_wheel_travel_m(12.0).0).unwrap();
    common::assert_close("contact forces = axle loads", s.contact_n.iter().sum(), 550e3, 1e-9);
    let backwards = text.replace("position_m = 14.0", "position_m = 3.0");
    let err = vtb::study::Study::from_text(std::path::Path::new("axles.toml"), &backwards).unwrap_err().to_string();
    assert!(err.contains("train.axles[2].position_m = 3 is not allowed"), "{err}");
    let both = text.replace("train.axles", "train.hslm = \"A1\"\ntrain.axles");
    let err = vtb::study::Study::from_text(std::path::Path::new("axles.toml"), &both).unwrap_err().to_string();
    assert!(err.contains("leave train.hslm out"), "{err}");
}

/// `run.vehicle_model = "moving_forces"` carries each wheelset as its static load on a
/// level rigid track (reference: the interaction vehicle's own static wheel loads, which
/// `multibody`'s unit test checks against the paper car's hand value): constant contact
/// forces, no car body, and a car-body bound refused for such a case.
#[test]
fn the_moving_force_model_carries_the_static_wheel_loads() {
    let text = r#"
[base]
preset = "paper"
[[case]]
name = "interaction"
[[case]]
name = "forces"
"run.vehicle_model" = "moving_forces"
"#;
    let study = vtb::study::Study::from_text(std::path::Path::new("mf.toml"), text).unwrap();
    let static_loads = vtb::multibody::RigidVehicle::from_vehicle(&study.cases[0].model().unwrap().vehicle)
        .static_wheel_loads_n()
        .unwrap();
    let forces =
        vtb::solve::simulate_valid(&study.cases[1].model().unwrap(), &vtb::SimulationOptions::default()).unwrap().peaks;
    for (j, e) in forces.contact.iter().enumerate() {
        common::assert_close("contact max = static load", e.max, static_loads[j], 1e-12);
        common::assert_close("contact min = static load", e.min, static_loads[j], 1e-12);
    }
    assert!(forces.car_body_disp.is_empty() && forces.car_body_acc.is_empty());
    let with_bound = format!("{text}[[bound]]\ncolumn = \"car_body_acc_ms2\"\nmax = 1.0\n");
    let err = vtb::study::Study::from_text(std::path::Path::new("mf.toml"), &with_bound).unwrap_err().to_string();
    assert!(err.contains("has no value in 1 of 2 cases (forces)") && err.contains("vehicle_model"), "{err}");
}
