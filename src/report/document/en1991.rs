//! The EN 1991-2 dynamic-analysis chapter of `summary.md`, for a study of HSLM trains:
//! per train the largest value of each check over the speeds and the speed it occurs
//! at, the governing train, each check against its limit with its clause, whether
//! EN 1991-2 Figure 6.9 asks for a dynamic analysis at all, and the time integration.

use crate::model::{Case, hslm::Hslm};
use crate::report::table::PeakTable;
use crate::solve::deck_band::bridge_frequencies_hz;
use crate::study::{Study, StudyCase};
use std::fmt::Write;

/// End rotation limits used (rad): ballasted track, deck to embankment; direct
/// fastening. EN 1990 A2, A2.4.4.2.3 leaves them to EN 1991-2 6.5.4 and the National
/// Annex; these are the values railway administrations publish (6.5e-3 and 5e-3 rad,
/// e.g. Infrabel PTR CE01 chapter 9).
pub const END_ROTATION_LIMIT_RAD: (f64, f64) = (6.5e-3, 5.0e-3);

/// One check of the chapter: a peak column, how it reads, and its limit if the
/// standard gives one here.
struct Check {
    column: &'static str,
    label: &'static str,
    clause: &'static str,
    scale: f64,
    unit: &'static str,
}

const CHECKS: [Check; 4] = [
    Check {
        column: "bridge_acc_en_ms2",
        label: "Deck acceleration (EN band)",
        clause: "EN 1990 A2, A2.4.4.2.1(4)P",
        scale: 1.0,
        unit: "m/s²",
    },
    Check {
        column: "bridge_daf",
        label: "Dynamic amplification 1 + φ'dyn",
        clause: "EN 1991-2 6.4.6.5(3)",
        scale: 1.0,
        unit: "",
    },
    Check { column: "bridge_disp_mm", label: "Deflection", clause: "EN 1990 A2, A2.4.4.2.3", scale: 1.0, unit: "mm" },
    Check {
        column: "bridge_end_rotation_rad",
        label: "End rotation",
        clause: "EN 1990 A2, A2.4.4.2.3(2); EN 1991-2 6.5.4",
        scale: 1e3,
        unit: "mrad",
    },
];

/// The row of the largest value of `values` among `rows`, with the value.
fn worst(values: &crate::report::table::Numbers, rows: &[usize]) -> Option<(usize, f64)> {
    rows.iter().filter_map(|&r| values.get(r).map(|v| (r, v))).max_by(|a, b| a.1.total_cmp(&b.1))
}

/// The chapter, if the study runs HSLM trains (`None` otherwise). `cases` are the
/// table's rows in order.
pub fn en1991_section(study: &Study, cases: &[StudyCase], table: &PeakTable) -> Option<String> {
    let trains: Vec<Option<Hslm>> = cases.iter().map(|c| c.facts.hslm).collect();
    let mut s = String::from("\n## EN 1991-2 dynamic analysis\n\n");
    let first = match cases.iter().find(|c| c.facts.hslm.is_some())?.model() {
        Ok(model) => model,
        Err(e) => return Some(format!("{s}{e}\n")),
    };
    let first = first.case();
    s.push_str(&bridge_paragraph(first));
    s.push_str(&figure_6_9(study, cases, first));
    let speed = |r: usize| cases[r].facts.speed_m_per_s * 3.6;
    let mut present: Vec<Hslm> = trains.iter().flatten().copied().collect();
    present.sort_by_key(|h| *h as usize);
    present.dedup();
    let _ = writeln!(s, "\n### Envelope per train\n");
    let _ = writeln!(s, "Largest value over the speeds, and the speed (km/h) it occurs at.\n");
    let head: Vec<String> = CHECKS
        .iter()
        .map(|c| if c.unit.is_empty() { c.label.to_string() } else { format!("{} ({})", c.label, c.unit) })
        .collect();
    let _ = writeln!(s, "| train | {} |", head.iter().map(|h| format!("{h} | at")).collect::<Vec<_>>().join(" | "));
    let _ = writeln!(s, "|---|{}", "---|---|".repeat(CHECKS.len()));
    for h in &present {
        let rows: Vec<usize> = (0..cases.len()).filter(|&r| trains[r] == Some(*h)).collect();
        let cells: Vec<String> = CHECKS
            .iter()
            .map(|c| match table.numbers(c.column).and_then(|v| worst(v, &rows)) {
                Some((r, v)) => format!("{} | {:.0}", sig(v * c.scale), speed(r)),
                None => "- | -".into(),
            })
            .collect();
        let _ = writeln!(s, "| HSLM-{h:?} | {} |", cells.join(" | "));
    }
    let all: Vec<usize> = (0..cases.len()).filter(|&r| trains[r].is_some()).collect();
    let _ = writeln!(s, "\n### Checks, governing train\n");
    let _ = writeln!(s, "| check | governing | value | limit | clause | verdict |");
    let _ = writeln!(s, "|---|---|---|---|---|---|");
    let limits = limits(first);
    for (c, limit) in CHECKS.iter().zip(limits) {
        let Some((r, v)) = table.numbers(c.column).and_then(|vals| worst(vals, &all)) else { continue };
        let governing = format!("HSLM-{:?} at {:.0} km/h", trains[r].expect("an HSLM row"), speed(r));
        let (limit_text, verdict) = match limit {
            Some((l, why)) => {
                (format!("{} {}{why}", sig(l * c.scale), c.unit), if v <= l { "pass" } else { "**fails**" })
            }
            None => ("-".into(), "see note"),
        };
        let _ = writeln!(
            s,
            "| {} | {governing} | {} {} | {limit_text} | {} | {verdict} |",
            c.label,
            sig(v * c.scale),
            c.unit,
            c.clause
        );
    }
    s.push_str(&notes(first));
    s.push_str(&damping_words(first));
    s.push_str(&integration(first));
    Some(s)
}

/// The limit of each of [`CHECKS`] for `case`'s track and span, with a short reason.
fn limits(case: &Case) -> [Option<(f64, String)>; 4] {
    let ballasted = case.track.ballasted;
    let track = if ballasted { "ballasted" } else { "direct-fastened" };
    let span = case.layout.spans.iter().map(|s| s.length_m).fold(0.0, f64::max);
    [
        Some((case.track.deck_acceleration_limit_ms2(), format!(", {track} track"))),
        None,
        Some((span * 1e3 / 600.0, format!(" (L/600 for L = {span} m)"))),
        Some((
            if ballasted { END_ROTATION_LIMIT_RAD.0 } else { END_ROTATION_LIMIT_RAD.1 },
            format!(", {track}, deck to embankment"),
        )),
    ]
}

/// The span, its frequencies and its damping.
fn bridge_paragraph(case: &Case) -> String {
    let spans: Vec<String> = case
        .layout
        .spans
        .iter()
        .map(|s| {
            let kind = s.kind.map_or(String::new(), |k| format!(", {}", k.name().replace('_', " ")));
            format!("{} m{kind}, damping {:.2} %", s.length_m, 100.0 * s.damping())
        })
        .collect();
    let f = bridge_frequencies_hz(case);
    let freq = f.map_or(String::new(), |f| {
        format!(
            " First and third bending frequencies n0 = {:.2} Hz and n3 = {:.2} Hz; the deck acceleration counts the \
             content up to max(30 Hz, 1.5 n0, n3) = {:.1} Hz.",
            f.n0_hz, f.n3_hz, f.cut_off_hz
        )
    });
    let track = if case.track.is_modelled() {
        "with the track modelled (rail, pads, layer)"
    } else {
        "on the bare deck (track.model = \"none\", the moving-load model of EN 1991-2 6.4.6)"
    };
    format!(
        "The HSLM-A trains of EN 1991-2 Annex E run as moving axle loads {track}. Spans: {}.{freq}\n",
        spans.join("; ")
    )
}

/// EN 1991-2 Figure 6.9 for the study's bridge and line speed, in words.
fn figure_6_9(study: &Study, cases: &[StudyCase], case: &Case) -> String {
    let line_kmh = study.file.axes.iter().find_map(|a| a.en1991.map(|e| e.line_speed_kmh));
    let (v, source) = match line_kmh {
        Some(v) => (v, "the line speed of the `en1991` speed axis"),
        None => (
            cases.iter().map(|c| c.facts.speed_m_per_s * 3.6).fold(0.0, f64::max) / 1.2,
            "the highest speed of the study / 1.2 (no `en1991` speed axis)",
        ),
    };
    let span = case.layout.spans.iter().map(|s| s.length_m).fold(0.0, f64::max);
    let continuous = case.layout.spans.iter().any(|s| s.continuous_with_next);
    let n0 = bridge_frequencies_hz(case).map_or(f64::NAN, |f| f.n0_hz);
    let (lower, upper) = figure_6_10_limits_hz(span);
    let within = n0 >= lower && n0 <= upper;
    let why = if v > 200.0 {
        if span >= 40.0 && within && !continuous {
            "not required: V > 200 km/h, a simple structure of L >= 40 m with n0 within the Figure 6.10 limits".into()
        } else {
            format!(
                "required: V = {v:.0} km/h > 200 km/h and {}",
                if continuous { "the bridge is continuous".to_string() } else { format!("L = {span} m < 40 m") }
            )
        }
    } else if continuous {
        "not required (note 5: a continuous bridge with V <= 200 km/h, provided the EN 1990 A2 limits hold)".into()
    } else if within {
        "not required: V <= 200 km/h and n0 within the Figure 6.10 limits".into()
    } else if n0 > upper {
        "required: n0 above the upper limit of Figure 6.10".into()
    } else {
        "decided by the torsion frequency and EN 1991-2 Annex F (n0 below the lower limit of Figure 6.10), which \
         this 2D model does not evaluate"
            .into()
    };
    format!(
        "\n**Is a dynamic analysis required? (EN 1991-2 6.4.4, Figure 6.9)** V = {v:.0} km/h ({source}), L = {span} \
         m, n0 = {n0:.2} Hz, Figure 6.10 limits {lower:.2} to {upper:.2} Hz: {why}.\n"
    )
}

/// The limits of n0 in EN 1991-2 Figure 6.10 for a span of `l` m (4 to 100 m): lower
/// `80 / L` up to 20 m and `23.58 L^-0.592` beyond, upper `94.76 L^-0.748`.
pub fn figure_6_10_limits_hz(l: f64) -> (f64, f64) {
    let lower = if l <= 20.0 { 80.0 / l } else { 23.58 * l.powf(-0.592) };
    (lower, 94.76 * l.powf(-0.748))
}

/// What the numbers are, and what they are not.
fn notes(case: &Case) -> String {
    let span = case.layout.spans.iter().map(|s| s.length_m).fold(0.0, f64::max);
    let phi2 = (1.44 / (span.sqrt() - 0.2) + 0.82).clamp(1.0, 1.67);
    format!(
        "\nNotes. The amplification is the largest dynamic deflection over the largest static one under the same \
         train (`bridge_disp_static_mm`, from the influence line of the observation point); the design effect is \
         max[(1 + φ'dyn + φ''/2) HSLM, Φ LM71] (EN 1991-2 6.4.6.5(3)), with Φ2 = {phi2:.3} for L = {span} m \
         (6.4.5.2, carefully maintained track). The L/600 deflection limit of A2.4.4.2.3 applies to LM71 x Φ; the \
         HSLM deflection is shown against it for orientation. End rotations are the span-end rotations under the \
         trains alone (no temperature).\n"
    )
}

/// The damping each mode of the EN band gets: Rayleigh damping matched to the stated
/// ratio at n0 and at the cut-off, at most that ratio in between.
fn damping_words(case: &Case) -> String {
    let Some(modes) = crate::solve::deck_band::damping_in_band(case) else { return String::new() };
    let list: Vec<String> = modes.iter().map(|(f, z)| format!("{} Hz: {:.3} %", sig(*f), 100.0 * z)).collect();
    format!(
        "\nDamping of the modes in the band (Rayleigh, matched to the stated ratio at n0 and at the cut-off, \
         below it in between): {}.\n",
        list.join(", ")
    )
}

/// The time integration of the HSLM cases and its numerical damping at n0.
fn integration(case: &Case) -> String {
    use crate::solve::integrator::Scheme;
    let dt = case.run.time_step_s;
    let scheme = Scheme::new(&case.run.integrator, dt);
    let n0 = bridge_frequencies_hz(case).map_or(f64::NAN, |f| f.n0_hz);
    let extra = scheme.numerical_damping_ratio(2.0 * std::f64::consts::PI * n0);
    // Below 1e-7 (1e-5 percentage points) it is the rounding of the eigenvalue solve.
    let damping = if extra.abs() < 1e-7 {
        "it adds no numerical damping, and is stable here because moving forces leave the system's matrices \
         constant (with vehicles on the rail it is not: docs/stability.md)"
            .to_string()
    } else {
        format!(
            "its numerical damping at n0 is {:.4} percentage points on top of the structural damping",
            100.0 * extra
        )
    };
    format!("\nTime integration: {:?}, dt = {} ms (at most); {damping}.\n", case.run.integrator, dt * 1e3)
}

/// `v` with four significant digits.
fn sig(v: f64) -> String {
    if v == 0.0 || !v.is_finite() {
        return format!("{v}");
    }
    let digits = (3 - v.abs().log10().floor() as i32).max(0) as usize;
    format!("{v:.digits$}")
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Figure 6.10 by hand: L = 20 m: 80/20 = 4.0 Hz and 94.76 x 20^-0.748 = 10.15 Hz;
    /// L = 25 m: 23.58 x 25^-0.592 = 3.51 Hz.
    #[test]
    fn figure_6_10_by_hand() {
        let (lo, hi) = figure_6_10_limits_hz(20.0);
        assert!((lo - 4.0).abs() < 1e-12 && (hi - 10.08).abs() < 0.01, "{lo} {hi}");
        assert!((figure_6_10_limits_hz(25.0).0 - 3.51).abs() < 0.01);
    }

    #[test]
    fn four_significant_digits() {
        assert_eq!(sig(3.579123), "3.579");
        assert_eq!(sig(0.000548), "0.0005480");
        assert_eq!(sig(215.04), "215.0");
    }
}
