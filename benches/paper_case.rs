//! One paper case (120 m track, 0.25 m elements, dt = 0.005 s), single-threaded, against
//! the floor of DESIGN.md section 6: one pre-factored solve per time step.
//!
//! Run: `cargo bench --bench paper_case`

use vtb::model::preset::{IrregularityKind, paper_case};
use vtb::solve::{PreparedCase, SimulationOptions};

fn main() {
    divan::main();
}

/// The whole case: validation, assembly, factorization, static start, time loop.
#[divan::bench(args = [IrregularityKind::SMOOTH, IrregularityKind::DIP_AND_VOID])]
fn whole_case(kind: IrregularityKind) {
    let case = paper_case(kind);
    let r = vtb::simulate(divan::black_box(&case), &SimulationOptions::default()).unwrap();
    divan::black_box(r.peaks);
}

/// Setup only: validation, assembly, factorization.
#[divan::bench]
fn setup() {
    let case = paper_case(IrregularityKind::SMOOTH);
    divan::black_box(PreparedCase::new(divan::black_box(&case)).unwrap().n_steps());
}

/// The time loop of a prepared case (static start included).
#[divan::bench]
fn time_loop(bencher: divan::Bencher) {
    let case = paper_case(IrregularityKind::SMOOTH);
    let prepared = PreparedCase::new(&case).unwrap();
    bencher.bench_local(|| divan::black_box(prepared.time_loop(&SimulationOptions::default()).unwrap().peaks));
}

/// The floor: n_steps single-column solves with the case's own factor.
#[divan::bench]
fn floor_one_solve_per_step(bencher: divan::Bencher) {
    let case = paper_case(IrregularityKind::SMOOTH);
    let prepared = PreparedCase::new(&case).unwrap();
    let n = prepared.track.dofs.len();
    let steps = prepared.n_steps();
    // A fresh right-hand side each step: solving the same vector again and again would
    // shrink it into subnormal numbers and time those instead.
    let rhs: Vec<f64> = (0..n).map(|i| ((i % 7) as f64 - 3.0) * 1e3).collect();
    let mut b = rhs.clone();
    bencher.bench_local(|| {
        for _ in 0..steps {
            b.copy_from_slice(&rhs);
            prepared.factor().solve_in_place(divan::black_box(&mut b));
        }
    });
}

/// A train of `cars` paper cars (5 m coupling) on the paper's track, lengthened so the
/// train fits: the time loop per case, for the cost per wheel against a single car.
#[divan::bench(args = [1, 2, 4, 8])]
fn time_loop_train(bencher: divan::Bencher, cars: usize) {
    let mut case = paper_case(IrregularityKind::SMOOTH);
    case.train.count = cars;
    case.train.coupling_distance_m = 5.0;
    let extra_m = 25.0 * (cars - 1) as f64;
    case.layout.left_embankment_m += extra_m;
    case.layout.right_embankment_m += extra_m;
    let prepared = PreparedCase::new(&case).unwrap();
    bencher.bench_local(|| divan::black_box(prepared.time_loop(&SimulationOptions::default()).unwrap().peaks));
}

/// The paper case with its car as moving forces (`run.vehicle_model = "moving_forces"`):
/// the one-solve load path against the same forces carried through the coupled step,
/// and against the interaction model (`time_loop` above), per case.
#[divan::bench(args = ["load_path", "coupled_step"])]
fn time_loop_moving_forces(bencher: divan::Bencher, path: &str) {
    let mut case = paper_case(IrregularityKind::SMOOTH);
    case.run.vehicle_model = vtb::model::settings::VehicleModel::MovingForces;
    let prepared = PreparedCase::new(&case).unwrap();
    let options =
        SimulationOptions { moving_forces_through_coupled_step: path == "coupled_step", ..Default::default() };
    bencher.bench_local(|| divan::black_box(prepared.time_loop(&options).unwrap().peaks));
}

/// HSLM-A1 (50 axles) on the paper track, lengthened so the train fits: the load path
/// against the coupled step (51 columns per step), per case.
#[divan::bench(args = ["load_path", "coupled_step"], sample_count = 5)]
fn time_loop_hslm_a1(bencher: divan::Bencher, path: &str) {
    let mut case = paper_case(IrregularityKind::SMOOTH);
    case.train.hslm = Some(vtb::model::hslm::Hslm::A1);
    case.layout.left_embankment_m = 420.0;
    case.layout.right_embankment_m = 420.0;
    case.run.element_length_m = 0.5;
    let prepared = PreparedCase::new(&case).unwrap();
    let options =
        SimulationOptions { moving_forces_through_coupled_step: path == "coupled_step", ..Default::default() };
    bencher.bench_local(|| divan::black_box(prepared.time_loop(&options).unwrap().peaks));
}

/// One case of `studies/en1991-hslm.toml`: HSLM-A1 on the bare 20 m deck
/// (`track.model = "none"`, 80 DOFs) at 240 km/h, dt = 1 ms, about 6,600 steps.
#[divan::bench]
fn time_loop_hslm_a1_bare_deck(bencher: divan::Bencher) {
    let mut case = paper_case(IrregularityKind::SMOOTH);
    case.train.hslm = Some(vtb::model::hslm::Hslm::A1);
    case.track.model = vtb::model::track::TrackModel::None;
    let mut span = case.layout.spans[0];
    span.length_m = 20.0;
    span.section = vtb::model::section::BeamSection {
        youngs_modulus_pa: 3.6e10,
        second_moment_m4: 1.6,
        mass_per_length_kg_per_m: 2.0e4,
    };
    span.damping_ratio = 0.01.into();
    case.layout = vtb::model::layout::Layout { left_embankment_m: 410.0, spans: vec![span], right_embankment_m: 410.0 };
    case.irregularities = Default::default();
    case.run.element_length_m = 0.5;
    case.run.time_step_s = 0.001;
    case.run.entry_margin_m = 1.0;
    case.run.exit_margin_m = 1.0;
    case.run.speed_m_per_s = 240.0 / 3.6;
    case.run.integrator = vtb::model::settings::Integrator::AverageAcceleration;
    let prepared = PreparedCase::new(&case).unwrap();
    bencher.bench_local(|| divan::black_box(prepared.time_loop(&SimulationOptions::default()).unwrap().peaks));
}

/// The paper's dip case at dt = 0.2 ms, the step Hertz contact needs at a dip
/// (docs/convergence.md), under rigid and under Hertz contact: per case (about 16,200
/// steps), so per step. The difference is the wheels' own system and the Newton
/// iterations on the contact forces.
#[divan::bench(args = ["rigid", "hertz"], sample_count = 20)]
fn time_loop_contact(bencher: divan::Bencher, contact: &str) {
    let mut case = paper_case(IrregularityKind::DIP);
    case.run.time_step_s = 2e-4;
    if contact == "hertz" {
        case.run.contact = vtb::model::settings::Contact::Model(vtb::model::settings::ContactModel::Hertz);
    }
    let prepared = PreparedCase::new(&case).unwrap();
    bencher.bench_local(|| divan::black_box(prepared.time_loop(&SimulationOptions::default()).unwrap().peaks));
}

/// `cases` paper cases with a dip and a void, the dips 0.5 to 2 mm deep (the same steps,
/// other right-hand sides), run as one batch (`simulate_batch`) or one by one: per
/// bench iteration all the cases, so divide by `cases` for the time per case.
#[divan::bench(args = [(1, "batch"), (4, "batch"), (16, "batch"), (16, "alone")], sample_count = 10)]
fn time_loop_batch(bencher: divan::Bencher, (cases, how): (usize, &str)) {
    use vtb::solve::{ValidCase, simulate_batch, simulate_valid};
    let valid: Vec<ValidCase> = (0..cases)
        .map(|k| {
            let mut case = paper_case(IrregularityKind::DIP_AND_VOID);
            case.irregularities.dips[0].depth_m = 0.5e-3 + 1.5e-3 * k as f64 / 15.0;
            ValidCase::new(case).unwrap()
        })
        .collect();
    let refs: Vec<&ValidCase> = valid.iter().collect();
    let options = SimulationOptions::default();
    bencher.bench_local(|| match how {
        "batch" => divan::black_box(simulate_batch(&refs, &options).len()),
        _ => divan::black_box(refs.iter().map(|c| simulate_valid(c, &options).unwrap().n_steps).sum::<usize>()),
    });
}
