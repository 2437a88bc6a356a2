//! Peaks an engineer can sign: independent of where a dip's ends fall between time
//! steps, taken over the bridge passage, contact loss reported, and the deck acceleration
//! in the band EN 1990 A2 asks for.
//!
//! TEST GOAL: the acceptance bars of the sound-peaks issue, each against a number from
//! outside the solver: the dip's position (a micrometre must not matter), the run's own
//! kinematics (when the front wheel reaches 10 m before the bridge), the sign of the
//! contact force, and the EN band of the paper span from its closed-form frequencies
//! `f_n = n² π/(2L²) √(EI/m)` (f1 = 4.639 Hz, f3 = 41.75 Hz; hand value in
//! src/fe/rayleigh.rs).

mod common;

use vtb::model::Case;
use vtb::model::observation::{EnBand, PeakWindow};
use vtb::model::preset::{IrregularityKind, paper_case};
use vtb::response::CasePeaks;
use vtb::response::columns::PEAK_COLUMNS;
use vtb::{SimulationOptions, simulate};

fn peaks(case: &Case) -> CasePeaks {
    simulate(case, &SimulationOptions::default()).unwrap().peaks
}

/// The speed sweep's dip case at `speed` (paper preset, half an element per step, the
/// sweep's setting when the issue was filed), its dip centred at `centre_m`.
fn sweep_dip(speed: f64, centre_m: f64) -> Case {
    sweep_dip_at(speed, centre_m, 0.5)
}

/// The same at `advance` element lengths per step (studies/speed-sweep.toml now: 0.125).
fn sweep_dip_at(speed: f64, centre_m: f64, advance: f64) -> Case {
    let mut c = paper_case(IrregularityKind::DIP);
    c.run.speed_m_per_s = speed;
    c.run.max_advance_per_step = Some(advance);
    c.irregularities.dips[0].centre_m = centre_m;
    c
}

#[test]
fn a_micrometre_move_of_the_dip_changes_no_peak_by_a_percent() {
    // At these speeds every wheel lands exactly on a dip end at a step when the dip is
    // centred at 60 m (front wheel from 25 m, v dt = 0.125 m): the setting in which
    // sampling the curvature at the step ends moved the deck acceleration by up to 33 %.
    // The same holds at the sweep's present eighth of an element (v dt = 31.25 mm).
    for (speed, advance) in [(40.0, 0.5), (62.0, 0.5), (75.0, 0.5), (62.0, 0.125)] {
        let a = peaks(&sweep_dip_at(speed, 60.0, advance));
        let b = peaks(&sweep_dip_at(speed, 60.000001, advance));
        for col in PEAK_COLUMNS {
            let (x, y) = ((col.value)(&a), (col.value)(&b));
            if x.is_nan() && y.is_nan() {
                continue; // a value neither case has (a landing impact under rigid contact)
            }
            let scale = x.abs().max(y.abs());
            // contact_loss_s is a duration that may be zero: 1e-5 s absolute beside 1 %.
            let floor = if col.name == "contact_loss_s" { 1e-5 } else { 1e-12 };
            assert!(
                (x - y).abs() <= 0.01 * scale + floor,
                "{speed} m/s, {advance} elements per step, {}: {x} with the dip at 60 m, {y} at 60.000001 m",
                col.name
            );
        }
    }
}

#[test]
fn peaks_come_from_the_passage_window() {
    let case = paper_case(IrregularityKind::SMOOTH);
    let p = peaks(&case);
    // The front wheel starts at 25 m (5 m margin + 20 m between first and last wheel) at
    // 27.78 m/s; it is 10 m before the bridge (45 m) at t = 10 / 27.78 = 0.36 s.
    let reaches_35_m = 10.0 / case.run.speed_m_per_s;
    assert!(p.unloading_ratio_t_s() >= reaches_35_m, "unloading ratio at t = {}", p.unloading_ratio_t_s());
    assert!((p.window_start_s - reaches_35_m).abs() <= 0.005 + 1e-9, "window opens at {}", p.window_start_s);
    // The last wheel is 10 m past the bridge (85 m) when the front wheel is at 105 m.
    let leaves = 80.0 / case.run.speed_m_per_s;
    assert!((p.window_end_s - leaves).abs() <= 0.005 + 1e-9, "window closes at {}", p.window_end_s);
    for col in PEAK_COLUMNS {
        let t = (col.time)(&p);
        // contact_loss_s and energy_balance_error are over the whole run (the latter's
        // time is when the balance erred most); a value the case lacks has no time.
        if !["contact_loss_s", "energy_balance_error"].contains(&col.name) && (col.value)(&p).is_finite() {
            assert!(t.is_finite(), "{} has no time", col.name);
            assert!(t >= p.window_start_s && t <= p.window_end_s, "{} at {t} s, outside the window", col.name);
        }
    }
    // The whole run gives today's start-up values, which are larger for the rear wheel.
    let mut whole = case.clone();
    whole.observation.peak_window = PeakWindow::WholeRun;
    let w = peaks(&whole);
    assert!(w.unloading_ratio() > p.unloading_ratio(), "{} vs {}", w.unloading_ratio(), p.unloading_ratio());
    assert!(w.unloading_ratio_t_s() < reaches_35_m);
}

#[test]
fn rigid_contact_in_tension_is_reported() {
    // Dip and void at 83.3 m/s, 0.1 m elements, dt = 0.5 ms: the rigid contact pulls the
    // wheel down onto the rail (about -19 kN).
    let mut c = paper_case(IrregularityKind::DIP_AND_VOID);
    c.run.speed_m_per_s = 83.3;
    c.run.element_length_m = 0.1;
    c.run.time_step_s = 5e-4;
    let p = peaks(&c);
    assert!(p.contact_front().min.min(p.contact_rear().min) < 0.0);
    assert!(p.contact_loss_s > 0.0, "contact_loss_s = {}", p.contact_loss_s);
    let loss = p.first_contact_loss.expect("a first loss");
    // Where the wheel is in tension it is over the dip (59.5-60.5 m) or just past it.
    assert!(loss.x_m > 59.0 && loss.x_m < 62.0, "lost at x = {} m", loss.x_m);
    let note = p.contact_loss_note().unwrap();
    assert!(note.contains("contact lost") && note.contains("validity"), "{note}");

    let smooth = peaks(&paper_case(IrregularityKind::SMOOTH));
    assert_eq!(smooth.contact_loss_s, 0.0);
    assert!(smooth.first_contact_loss.is_none() && smooth.contact_loss_note().is_none());
}

#[test]
fn the_en_band_of_the_paper_span_and_its_deck_acceleration() {
    let case = paper_case(IrregularityKind::SMOOTH);
    let band = vtb::solve::deck_band::acceleration_band(&case.layout.spans);
    // max(30 Hz, 1.5 f1 = 6.96 Hz, f3 = 41.75 Hz) = f3; stop at 1.5 f3 (< f4 = 74.2 Hz).
    common::assert_close("cut-off (Hz)", band.keep_up_to_hz, 9.0 * 4.639, 1e-3);
    common::assert_close("stop (Hz)", band.remove_from_hz, 1.5 * 9.0 * 4.639, 1e-3);
    // On the smooth track the deck moves at low frequencies: the band-limited value is
    // the raw one within a few percent, by either definition of the band.
    for en_band in [EnBand::Modal, EnBand::Lowpass] {
        let mut c = case.clone();
        c.observation.en_band = en_band;
        let p = peaks(&c);
        common::assert_close("EN-band vs raw deck acceleration", p.bridge_acc_en_ms2(), p.bridge_acc_ms2(), 0.05);
    }
    // With the dip the raw value holds contact frequencies far above the band, which
    // the low-pass takes out.
    let mut dip_case = sweep_dip(62.0, 60.0);
    dip_case.observation.en_band = EnBand::Lowpass;
    let dip = peaks(&dip_case);
    assert!(
        dip.bridge_acc_en_ms2() < 0.8 * dip.bridge_acc_ms2(),
        "{} vs {}",
        dip.bridge_acc_en_ms2(),
        dip.bridge_acc_ms2()
    );
}

#[test]
fn the_window_takes_in_a_rail_point_on_the_embankment() {
    // A transition study: the rail observed 20 m before the bridge (at 25 m). The window
    // must open 10 m before that point, not 10 m before the bridge.
    let mut case = paper_case(IrregularityKind::DIP);
    case.layout.left_embankment_m = 60.0;
    case.observation.rail_point_m = Some(40.0);
    case.irregularities.dips[0].centre_m = 40.0;
    let p = peaks(&case);
    let reaches_30_m = (30.0 - 25.0) / case.run.speed_m_per_s;
    assert!((p.window_start_s - reaches_30_m).abs() <= 0.005 + 1e-9, "window opens at {}", p.window_start_s);
    // The dip at the rail point drives the rail acceleration: its peak is inside.
    assert!(p.rail_acc.abs_max().1 >= p.window_start_s && p.rail_acc_ms2() > 10.0, "{:?}", p.rail_acc);
}

#[test]
fn the_dip_shift_does_not_matter_with_wilson_theta_either() {
    for speed in [40.0, 62.0] {
        let run = |centre: f64| {
            let mut c = sweep_dip(speed, centre);
            c.run.integrator = vtb::model::settings::Integrator::WilsonTheta { theta: 1.4 };
            peaks(&c)
        };
        let (a, b) = (run(60.0), run(60.000001));
        for col in PEAK_COLUMNS {
            let (x, y) = ((col.value)(&a), (col.value)(&b));
            if x.is_nan() && y.is_nan() {
                continue;
            }
            let floor = if col.name == "contact_loss_s" { 1e-5 } else { 1e-12 };
            assert!(
                (x - y).abs() <= 0.01 * x.abs().max(y.abs()) + floor,
                "Wilson, {speed} m/s, {}: {x} vs {y}",
                col.name
            );
        }
    }
}

#[test]
fn the_whole_run_window_draws_no_window_warning() {
    let mut case = paper_case(IrregularityKind::SMOOTH);
    case.observation.peak_window = PeakWindow::WholeRun;
    let warnings = vtb::solve::check(&case).unwrap();
    assert!(warnings.iter().all(|w| w.kind() != "window_opens_at_start"), "{warnings:?}");
}
