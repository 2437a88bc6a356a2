//! Bad parameters are refused with the parameter's name, its value and the allowed
//! range, before anything runs, and never panic.

use vtb::model::irregularity::{CosineDip, SupportLayer, SupportVoid};
use vtb::model::preset::{IrregularityKind, paper_case};
use vtb::model::settings::Integrator;
use vtb::model::vehicle::Vehicle;
use vtb::{Case, CaseError, ModelError, SimulationOptions, simulate};

fn refused(case: &Case) -> String {
    match simulate(case, &SimulationOptions::default()) {
        Err(CaseError::Model(e)) => e.to_string(),
        other => panic!("expected a model error, got {other:?}"),
    }
}

fn with(f: impl FnOnce(&mut Case)) -> Case {
    let mut c = paper_case(IrregularityKind::SMOOTH);
    f(&mut c);
    c
}

#[test]
fn unphysical_values_name_the_parameter() {
    let cases: Vec<(Case, &str)> = vec![
        (
            with(|c| {
                if let Vehicle::FourAxleCar(v) = &mut c.vehicle {
                    v.car_body_mass_kg = -1.0
                }
            }),
            "vehicle.car_body_mass_kg = -1",
        ),
        (
            with(|c| {
                if let Vehicle::FourAxleCar(v) = &mut c.vehicle {
                    v.primary_stiffness_n_per_m = 0.0
                }
            }),
            "vehicle.primary_stiffness_n_per_m = 0",
        ),
        (with(|c| c.track.rail.second_moment_m4 = 0.0), "track.rail.second_moment_m4 = 0"),
        (with(|c| c.track.support.damping_ns_per_m2 = -5.0), "track.support.damping_ns_per_m2 = -5"),
        (with(|c| c.layout.spans[0].length_m = f64::NAN), "layout.spans[0].length_m = NaN"),
        (with(|c| c.layout.spans[0].damping_ratio = 1.5.into()), "layout.spans[0].damping_ratio = 1.5"),
        (with(|c| c.run.time_step_s = 0.0), "run.time_step_s = 0"),
        (with(|c| c.run.speed_m_per_s = -27.78), "run.speed_m_per_s = -27.78"),
        (with(|c| c.run.integrator = Integrator::Newmark { gamma: 0.6, beta: 0.2 }), "run.integrator.beta = 0.2"),
        (with(|c| c.run.integrator = Integrator::DampedNewmark { gamma: 0.3 }), "run.integrator.gamma = 0.3"),
        (
            with(|c| c.irregularities.dips.push(CosineDip { depth_m: 1e-3, length_m: 1.0, centre_m: 119.8 })),
            "irregularities.dips[0].centre_m = 119.8",
        ),
        (
            with(|c| {
                c.irregularities.voids.push(SupportVoid { start_m: -1.0, length_m: 0.2, layer: SupportLayer::Pads })
            }),
            "irregularities.voids[0].start_m = -1",
        ),
        (with(|c| c.observation.bridge_point_m = Some(20.0)), "observation.bridge_point_m = 20"),
        (with(|c| c.run.time_step_s = 1e-9), "run.time_step_s = 1e-9"),
        (with(|c| c.run.element_length_m = 1e-5), "run.element_length_m = 1e-5"),
    ];
    for (case, want) in cases {
        let msg = refused(&case);
        assert!(msg.starts_with(want), "message {msg:?} should start with {want:?}");
        assert!(msg.contains("must be"), "message {msg:?} should say what is allowed");
    }
}

#[test]
fn a_vehicle_that_does_not_fit_is_refused() {
    let case = with(|c| {
        c.layout.left_embankment_m = 5.0;
        c.layout.right_embankment_m = 5.0;
        c.layout.spans[0].length_m = 12.0;
    });
    match simulate(&case, &SimulationOptions::default()) {
        Err(CaseError::Model(ModelError::Inconsistent { subject, detail })) => {
            assert_eq!(subject, vtb::model::error::Subject::TrainFit);
            assert_eq!(subject.to_string(), "vehicle and run margins");
            assert!(detail.contains("train (20.000 m between first and last wheel)"), "{detail}");
        }
        other => panic!("expected a fit error, got {other:?}"),
    }
}
