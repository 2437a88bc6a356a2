//! Cases shared by the verification tests.
#![allow(dead_code)]

#[cfg(all(feature = "tables", feature = "plots"))]
pub mod bin;

use vtb::model::layout::{Layout, Span};
use vtb::model::preset;
use vtb::model::section::BeamSection;
use vtb::model::settings::Integrator;
use vtb::model::track::{ContinuousLayer, Track};
use vtb::model::vehicle::{MovingForces, Vehicle};
use vtb::model::{Case, irregularity::Irregularities, observation::Observation};

/// The paper's 30 m span under a track that only passes loads down: a light, limp rail
/// on a stiff layer. The bridge then behaves as the bare beam of the textbook solutions.
///
/// Neither may be overdone. A real rail (EI = 8.4e6 N m²) bonded stiffly to the deck and
/// to the embankments resists the rotation of the span ends through its own bending, by
/// about EI_rail β per support (β = (k / 4 EI_rail)^¼): for the 25 m beam of the
/// sprung-mass test that is a third of the span's own EI/L. And a layer far stiffer than
/// needed (1e12, 1e13 N/m²) ties the rail node over each support to the rigid
/// embankment and to the deck at once, which clamps the span end: the midspan peak then
/// drops by 1.5 % and 12 %. With EI_rail = 206 N m² and 1e10 N/m² both effects are
/// below 1e-4, and the load still reaches the deck within a few centimetres.
pub fn bare_bridge_case(vehicle: Vehicle, damping_ratio: f64) -> Case {
    let mut span = preset::paper_span();
    span.damping_ratio = damping_ratio.into();
    Case {
        vehicle,
        train: Default::default(),
        track: Track {
            model: Default::default(),
            ballasted: true,
            rail: BeamSection { youngs_modulus_pa: 2.06e11, second_moment_m4: 1e-9, mass_per_length_kg_per_m: 1.0 },
            slab: None,
            support: ContinuousLayer { stiffness_n_per_m2: 1e10, damping_ns_per_m2: 0.0 },
        },
        layout: Layout { left_embankment_m: 45.0, spans: vec![span], right_embankment_m: 45.0 },
        irregularities: Irregularities::default(),
        observation: Observation::default(),
        run: vtb::model::settings::RunSettings {
            integrator: Integrator::AverageAcceleration,
            entry_margin_m: 40.0,
            exit_margin_m: 1.0,
            ..preset::paper_run()
        },
    }
}

pub fn moving_force(load_n: f64) -> Vehicle {
    Vehicle::MovingForces(MovingForces { loads_n: vec![load_n], positions_behind_front_m: vec![0.0] })
}

pub fn span_of(case: &Case) -> Span {
    case.layout.spans[0]
}

pub fn assert_close(what: &str, got: f64, want: f64, rel_tol: f64) {
    let rel = (got - want).abs() / want.abs();
    assert!(rel <= rel_tol, "{what}: got {got:.6e}, reference {want:.6e}, relative error {rel:.3e} > {rel_tol:.1e}");
}

/// The `[base]` of the short studies the process tests run: the paper's vehicle and
/// track on 60 m (25 m embankments, a 10 m span), 0.5 m elements, so a case takes
/// milliseconds.
pub const SMALL_BASE: &str = "[base]
preset = \"paper\"
run.element_length_m = 0.5
layout.left_embankment_m = 25.0
layout.right_embankment_m = 25.0
layout.spans = [{ length_m = 10.0 }]
";

/// A study named `name` on [`SMALL_BASE`], with `rest` (axes, cases, bounds) after it.
pub fn small_study(name: &str, rest: &str) -> String {
    format!("name = \"{name}\"\n{SMALL_BASE}{rest}")
}

/// A fresh, empty scratch folder for one test.
pub fn scratch(prefix: &str, name: &str) -> std::path::PathBuf {
    let dir = std::env::temp_dir().join(format!("vtb-{prefix}-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

/// Whether the PNG beside an SVG chart exists (`a_0.5.svg` -> `a_0.5.png`).
pub fn with_suffix_exists(svg: &std::path::Path) -> bool {
    let s = svg.to_string_lossy();
    std::path::Path::new(&format!("{}.png", s.strip_suffix(".svg").unwrap_or(&s))).exists()
}

/// Frýba's undamped modal series for a constant force `p` (N) crossing the simply
/// supported `span` at `v` (m/s): the midspan deflection (m) at `t` (s) after the force
/// entered, `0 <= t <= L/v`, over the odd modes up to 99:
/// `w(L/2, t) = Σ_n (2P / mL) sin(nπ/2) / (ω_n² - Ω_n²) [sin Ω_n t - (Ω_n/ω_n) sin ω_n t]`,
/// `Ω_n = nπv/L`, `ω_n = (nπ/L)² √(EI/m)`. L. Frýba, *Vibration of Solids and Structures
/// under Moving Loads*, 3rd ed. (1999), section 1.3, eq. (1.21) with zero damping.
pub fn fryba_midspan(p: f64, span: &Span, v: f64, t: f64) -> f64 {
    use std::f64::consts::PI;
    let (l, m) = (span.length_m, span.section.mass_per_length_kg_per_m);
    let c = (span.section.flexural_rigidity_nm2() / m).sqrt();
    (1..=99)
        .step_by(2)
        .map(|n| {
            let nf = n as f64;
            let w = (nf * PI / l).powi(2) * c;
            let om = nf * PI * v / l;
            let sign = if (n / 2) % 2 == 0 { 1.0 } else { -1.0 };
            sign * 2.0 * p / (m * l) / (w * w - om * om) * ((om * t).sin() - om / w * (w * t).sin())
        })
        .sum()
}
