//! Which charts vtb draws: the time histories of DESIGN.md section 3 (the paper's Figs.
//! 5-12: car body, rail and bridge displacement and acceleration, the contact forces of
//! the front wheel of the front bogie and the rear wheel of the rear bogie), and peak
//! columns against a swept parameter (`sweep`). Data selection only; [`crate::report::chart::render`] draws.

use crate::response::{CasePeaks, Histories};
use render::{Chart, PeakMark, Series};

pub mod render;
mod sweep;

pub use sweep::{MAX_LINES, MAX_PARTS, StudyCharts, peak_chart, shade_mean_to_p95, study_charts};

/// The columns of a history table: time, the front wheel's position and every signal,
/// in SI units named in the column.
pub fn history_columns(h: &Histories) -> Vec<(String, &[f64])> {
    let mut cols: Vec<(String, &[f64])> = vec![
        ("time_s".into(), &h.time_s),
        ("front_wheel_m".into(), &h.front_wheel_m),
        ("rail_disp_m".into(), &h.rail_disp_m),
        ("rail_acc_ms2".into(), &h.rail_acc_ms2),
    ];
    for (k, (d, a)) in h.car_body_disp_m.iter().zip(&h.car_body_acc_ms2).enumerate() {
        cols.push((format!("car_body{k}_disp_m"), d));
        cols.push((format!("car_body{k}_acc_ms2"), a));
    }
    for (k, (d, a)) in h.bridge_disp_m.iter().zip(&h.bridge_acc_ms2).enumerate() {
        cols.push((format!("bridge_p{k}_disp_m"), d));
        cols.push((format!("bridge_p{k}_acc_ms2"), a));
    }
    for (j, v) in h.contact_n.iter().enumerate() {
        cols.push((format!("contact_wheel{j}_n"), v));
    }
    for (j, v) in h.wheel_load_n.iter().enumerate() {
        cols.push((format!("wheel_load_wheel{j}_n"), v));
    }
    for (j, (d, c)) in h.wheel_disp_m.iter().zip(&h.compression_m).enumerate() {
        cols.push((format!("wheel{j}_disp_m"), d));
        cols.push((format!("compression_wheel{j}_m"), c));
    }
    cols
}

/// The context of a history chart of `cases` (of a study with parameter `columns`): the
/// speed, the parameters every case shares (those that differ are in the case names of
/// the legend), where the rail and the bridge are observed.
pub fn history_subtitle(cases: &[&crate::study::StudyCase], columns: &[String]) -> String {
    let Some(first) = cases.first() else { return String::new() };
    let mut parts: Vec<String> = vec![];
    let speeds: Vec<f64> = cases.iter().map(|c| c.facts.speed_m_per_s).collect();
    if speeds.iter().all(|v| *v == speeds[0]) {
        parts.push(format!(
            "{} m/s ({} km/h)",
            crate::report::table::number::plain(speeds[0], 4),
            crate::report::table::number::plain(speeds[0] * 3.6, 4)
        ));
    }
    for (k, name) in columns.iter().enumerate() {
        if name == "speed_ms" || name == "speed_kmh" {
            continue;
        }
        let v = first.value(k);
        if v.is_some() && cases.iter().all(|c| c.value(k) == v) {
            parts.push(format!("{name} = {}", v.as_ref().map_or(String::new(), |v| v.to_string())));
        }
    }
    let rail: Vec<f64> = cases.iter().map(|c| c.facts.rail_point_m).collect();
    if rail.iter().all(|v| *v == rail[0]) {
        parts.push(format!("rail observed at x = {} m", crate::report::table::number::plain(rail[0], 4)));
    }
    let bridge: Vec<Option<f64>> = cases.iter().map(|c| c.facts.bridge_point_m).collect();
    if let Some(b) = bridge[0]
        && bridge.iter().all(|v| *v == bridge[0])
    {
        parts.push(format!("bridge at x = {} m", crate::report::table::number::plain(b, 4)));
    }
    parts.join("; ")
}

/// One case's histories with the label it gets in a legend.
pub struct CaseHistory<'a> {
    pub label: String,
    pub histories: &'a Histories,
    pub peaks: &'a CasePeaks,
}

/// A signal of section 3 as charted: where it is in the histories, its scale to the
/// plotted unit, and which peak to mark.
struct Signal {
    stem: &'static str,
    title: &'static str,
    y_label: &'static str,
    unit: &'static str,
    scale: f64,
    peak: PeakMark,
    pick: fn(&CaseHistory) -> Option<Vec<f64>>,
}

fn wheel(c: &CaseHistory, front: bool) -> Option<Vec<f64>> {
    let j = if front { *c.peaks.front_wheels.first()? } else { *c.peaks.rear_wheels.first()? };
    c.histories.contact_n.get(j).cloned()
}

const SIGNALS: [Signal; 8] = [
    Signal {
        stem: "car_body_disp",
        title: "Car body vertical displacement (first vehicle, centre)",
        y_label: "displacement [mm], downward +",
        unit: "mm",
        scale: 1e3,
        peak: PeakMark::Max,
        pick: |c| c.histories.car_body_disp_m.first().cloned(),
    },
    Signal {
        stem: "car_body_acc",
        title: "Car body vertical acceleration (first vehicle, centre)",
        y_label: "acceleration [m/s²], downward +",
        unit: "m/s²",
        scale: 1.0,
        peak: PeakMark::AbsMax,
        pick: |c| c.histories.car_body_acc_ms2.first().cloned(),
    },
    Signal {
        stem: "rail_disp",
        title: "Rail vertical displacement at the observation point",
        y_label: "displacement [mm], downward +",
        unit: "mm",
        scale: 1e3,
        peak: PeakMark::Max,
        pick: |c| Some(c.histories.rail_disp_m.clone()),
    },
    Signal {
        stem: "rail_acc",
        title: "Rail vertical acceleration at the observation point",
        y_label: "acceleration [m/s²], downward +",
        unit: "m/s²",
        scale: 1.0,
        peak: PeakMark::AbsMax,
        pick: |c| Some(c.histories.rail_acc_ms2.clone()),
    },
    Signal {
        stem: "bridge_disp",
        title: "Bridge vertical displacement at the observation point",
        y_label: "displacement [mm], downward +",
        unit: "mm",
        scale: 1e3,
        peak: PeakMark::Max,
        pick: |c| c.histories.bridge_disp_m.first().cloned(),
    },
    Signal {
        stem: "bridge_acc",
        title: "Bridge vertical acceleration at the observation point",
        y_label: "acceleration [m/s²], downward +",
        unit: "m/s²",
        scale: 1.0,
        peak: PeakMark::AbsMax,
        pick: |c| c.histories.bridge_acc_ms2.first().cloned(),
    },
    Signal {
        stem: "contact_front",
        title: "Contact force, front wheel of the front bogie",
        y_label: "contact force [kN]",
        unit: "kN",
        scale: 1e-3,
        peak: PeakMark::MaxAndMin,
        pick: |c| wheel(c, true),
    },
    Signal {
        stem: "contact_rear",
        title: "Contact force, rear wheel of the rear bogie",
        y_label: "contact force [kN]",
        unit: "kN",
        scale: 1e-3,
        peak: PeakMark::MaxAndMin,
        pick: |c| wheel(c, false),
    },
];

/// One chart per signal that the cases have, each case a line, against time.
pub fn history_charts(cases: &[CaseHistory], subtitle: &str) -> Vec<(&'static str, Chart)> {
    SIGNALS
        .iter()
        .filter_map(|s| {
            let series: Vec<Series> = cases
                .iter()
                .filter_map(|c| {
                    let y = (s.pick)(c).filter(|y| !y.is_empty())?;
                    Some(Series {
                        label: c.label.clone(),
                        x: c.histories.time_s.clone(),
                        y: y.iter().map(|v| v * s.scale).collect(),
                        // The peak the table reports: inside the case's peak window.
                        peak_within: Some((c.peaks.window_start_s, c.peaks.window_end_s))
                            .filter(|(a, b)| a.is_finite() && b.is_finite()),
                    })
                })
                .collect();
            (!series.is_empty()).then(|| {
                (
                    s.stem,
                    Chart {
                        title: s.title.into(),
                        subtitle: subtitle.into(),
                        x_label: "time [s]".into(),
                        y_label: s.y_label.into(),
                        series,
                        levels: vec![],
                        peak: s.peak,
                        y_unit: s.unit.into(),
                        x_unit: "s".into(),
                        markers: false,
                        bands: vec![],
                    },
                )
            })
        })
        .collect()
}
