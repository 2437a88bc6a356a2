//! Wheel-rail contact that can let go (`run.contact = "hertz"` / `"linear_hertz"`).

mod common;

use vtb::model::Case;
use vtb::model::preset::{IrregularityKind, paper_case};
use vtb::model::settings::{Contact, ContactModel, Integrator};
use vtb::response::CasePeaks;
use vtb::{SimulationOptions, simulate};

fn with_contact(mut case: Case, model: ContactModel) -> Case {
    case.run.contact = Contact::Model(model);
    case
}

fn peaks(case: &Case) -> CasePeaks {
    simulate(case, &SimulationOptions::default()).unwrap().peaks
}

/// The paper's smooth case at dt = 0.2 ms (34 steps per period of the 145 Hz wheelset
/// bounce on its Hertz spring), average acceleration.
fn smooth() -> Case {
    let mut case = paper_case(IrregularityKind::SMOOTH);
    case.run.time_step_s = 2e-4;
    case.run.integrator = Integrator::AverageAcceleration;
    case
}

/// TEST GOAL: on smooth track the contact spring (1.48e9 N/m) is far stiffer than the
/// track, so Hertz contact gives the rigid-contact displacements and contact forces
/// within 1 % (the bar); the displacements are measured from the static
/// equilibrium under the same law, so the static compression (0.136 mm) is not counted.
/// The linearised law agrees with Hertz within 2 % while no wheel lifts off.
#[test]
fn on_smooth_track_hertz_is_rigid_contact() {
    let rigid = peaks(&smooth());
    let hertz = peaks(&with_contact(smooth(), ContactModel::Hertz));
    let linear = peaks(&with_contact(smooth(), ContactModel::LinearHertz));
    assert_eq!(hertz.contact_loss_s, 0.0);
    assert!(hertz.contact_impact_max_n.is_nan(), "no landing, no impact value");
    for (what, a, b) in [
        ("car body", hertz.car_body_disp_mm(), rigid.car_body_disp_mm()),
        ("rail", hertz.rail_disp_mm(), rigid.rail_disp_mm()),
        ("bridge", hertz.bridge_disp_mm(), rigid.bridge_disp_mm()),
        ("front contact max", hertz.contact_front().max, rigid.contact_front().max),
        ("front contact min", hertz.contact_front().min, rigid.contact_front().min),
        ("rear contact max", hertz.contact_rear().max, rigid.contact_rear().max),
    ] {
        common::assert_close(&format!("Hertz vs rigid: {what}"), a, b, 0.01);
    }
    for (what, a, b) in [
        ("car body", linear.car_body_disp_mm(), hertz.car_body_disp_mm()),
        ("rail", linear.rail_disp_mm(), hertz.rail_disp_mm()),
        ("bridge", linear.bridge_disp_mm(), hertz.bridge_disp_mm()),
        ("rail acceleration", linear.rail_acc_ms2(), hertz.rail_acc_ms2()),
        ("front contact max", linear.contact_front().max, hertz.contact_front().max),
    ] {
        common::assert_close(&format!("linear Hertz vs Hertz: {what}"), a, b, 0.02);
    }
}

/// TEST GOAL: the paper's dip and void at 83.3 m/s with 0.1 m elements and dt = 0.1 ms
/// (docs/convergence.md): where rigid contact pulls the wheel down with a negative
/// force, Hertz contact never goes below zero, reports time off the rail and a landing
/// impact above the static load.
#[test]
fn at_a_dip_at_high_speed_the_wheel_lifts_off_and_lands() {
    let mut case = paper_case(IrregularityKind::DIP_AND_VOID);
    case.run.speed_m_per_s = 83.3;
    case.run.element_length_m = 0.1;
    case.run.time_step_s = 1e-4;
    case.run.integrator = Integrator::AverageAcceleration;
    let rigid = peaks(&case);
    assert!(rigid.contact_front().min < 0.0 && rigid.contact_loss_s > 0.0, "rigid contact in tension: {rigid:?}");
    let hertz = peaks(&with_contact(case, ContactModel::Hertz));
    for e in &hertz.contact {
        assert!(e.min >= 0.0, "a Hertz contact force below zero: {e:?}");
    }
    assert!(hertz.contact_loss_s > 0.0, "the wheel leaves the rail");
    let p0 = hertz.static_wheel_load_n[0];
    assert!(hertz.contact_impact_max_n > 1.2 * p0, "landing impact {} vs P0 {p0}", hertz.contact_impact_max_n);
    assert!(hertz.contact_loss_note().unwrap().contains("left the rail"));
}

/// TEST GOAL: moving forces have no wheel to bounce: a contact law that lets go is
/// refused for them before the case runs, naming `run.contact`.
#[test]
fn moving_forces_cannot_bounce() {
    let mut case = with_contact(smooth(), ContactModel::Hertz);
    case.run.vehicle_model = vtb::model::settings::VehicleModel::MovingForces;
    let e = simulate(&case, &SimulationOptions::default()).unwrap_err().to_string();
    assert!(e.contains("run.contact"), "{e}");
}

/// TEST GOAL: the time-step check knows the contact frequency: the paper's 5 ms step is
/// too coarse for the wheelset on its Hertz spring (f = √(k_H / m) / 2π = √(1.483e9 /
/// 1780) / 2π = 145 Hz by hand) and is warned about, naming the frequency.
#[test]
fn a_coarse_step_for_the_contact_is_warned_about() {
    let case = with_contact(paper_case(IrregularityKind::SMOOTH), ContactModel::Hertz);
    let warnings = vtb::solve::checks::check(&case).unwrap();
    let w = warnings.iter().find(|w| w.kind() == "coarse_for_contact").expect("a contact-step warning");
    let text = w.to_string();
    assert!(text.contains("145 Hz"), "{text}");
    let rigid = vtb::solve::checks::check(&paper_case(IrregularityKind::SMOOTH)).unwrap();
    assert!(rigid.iter().all(|w| w.kind() != "coarse_for_contact"));
}
