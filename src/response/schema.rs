//! Every column a vtb table can hold, as one type ([`Column`]): its name, its unit and
//! what it means, and one [`Column::parse`] for the tables that `check`, `plot` and
//! `merge` read back. The lists behind it are the only places a column is spelled:
//!
//! - the fixed columns, [`FIXED_COLUMNS`] (case index, case, status, message, the peak
//!   window, the bridge frequencies, the statistics table's own);
//! - the peak columns, [`PEAK_COLUMNS`] (with their times, `<peak>_t_s`);
//! - each extra bridge observation point's signals, [`POINT_SIGNALS`]
//!   (`bridge_p<k>_<suffix>`), and each vehicle's of a train, [`VEHICLE_SIGNALS`]
//!   (`vehicle<k>_<suffix>`);
//! - the statistics over random-track samples, [`STATISTICS`] (`<peak>_<statistic>`);
//! - everything else is a study parameter, named by the study ([`Column::Param`]).
//!
//! A new column of any kind is one entry in one of these lists.

use super::CasePeaks;
pub use super::columns::{Needs, PEAK_COLUMNS, PeakColumn, peak_column};
pub use super::statistics::{STATISTICS, Statistic};
use std::borrow::Cow;

/// A column of a peaks or statistics table.
#[derive(Debug, Clone)]
pub enum Column {
    Fixed(Fixed),
    /// A study parameter (an axis, or a key of the case entries), by its name.
    Param(String),
    /// A peak column's value.
    Peak(&'static PeakColumn),
    /// The time of a peak column's value (s): `<peak>_t_s`.
    PeakTime(&'static PeakColumn),
    /// A signal of extra bridge observation point `point` (from 1; the main point's are
    /// the peak columns).
    Point {
        point: usize,
        signal: &'static Signal,
    },
    /// A signal of vehicle `vehicle` (from 0) of a train of more than one.
    Vehicle {
        vehicle: usize,
        signal: &'static Signal,
    },
    /// A peak column's relative change from the case's solution to its finer one
    /// (`run.verify`): `<peak>_change`, `(finer - case) / |case|`
    /// ([`crate::response::verification::relative_change`]).
    Change(&'static PeakColumn),
    /// A statistic of a peak column over the random-track samples of a row of the
    /// statistics table.
    Statistic {
        peak: &'static PeakColumn,
        statistic: &'static Statistic,
    },
}

/// The columns every table (or every statistics table) has, or may have, by that name.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Fixed {
    CaseIndex,
    Case,
    Status,
    Message,
    WindowStart,
    WindowEnd,
    BridgeN0,
    BridgeN3,
    /// The statistics table's count of samples in a row.
    SampleCount,
}

/// A fixed column: its name, unit and meaning, and for a column that each case's peaks
/// fill, how.
pub struct FixedColumn {
    pub fixed: Fixed,
    pub name: &'static str,
    /// `1` for a count, empty for words.
    pub unit: &'static str,
    pub words: &'static str,
    /// How a case's peaks give its cell (`None`: the table makes the column itself, from
    /// the study, the case or its outcome).
    pub of_case: Option<CaseValue>,
}

/// How a case's peaks give a fixed column's cell.
#[derive(Clone, Copy)]
pub enum CaseValue {
    /// A time (s), rounded to the resolution of the case's time step.
    Time(fn(&CasePeaks) -> f64),
}

/// The fixed columns that each case's peaks fill, in the tables' order (after the peak
/// times).
pub fn case_fixed_columns() -> impl Iterator<Item = (&'static FixedColumn, CaseValue)> {
    FIXED_COLUMNS.iter().filter_map(|c| c.of_case.map(|v| (c, v)))
}

/// How many fixed columns each case's peaks fill.
pub const N_CASE_FIXED: usize = {
    let mut n = 0;
    let mut k = 0;
    while k < FIXED_COLUMNS.len() {
        if FIXED_COLUMNS[k].of_case.is_some() {
            n += 1;
        }
        k += 1;
    }
    n
};

/// Every fixed column, once.
pub const FIXED_COLUMNS: &[FixedColumn] = &[
    FixedColumn {
        fixed: Fixed::CaseIndex,
        name: "case_index",
        unit: "1",
        words: "Position of the case in the study's expansion order",
        of_case: None,
    },
    FixedColumn { fixed: Fixed::Case, name: "case", unit: "", words: "The case's name", of_case: None },
    FixedColumn {
        fixed: Fixed::Status,
        name: "status",
        unit: "",
        words: "ok, or failed (the message says why)",
        of_case: None,
    },
    FixedColumn {
        fixed: Fixed::Message,
        name: "message",
        unit: "",
        words: "What is particular to this case: contact loss, its own warnings, or why it failed",
        of_case: None,
    },
    FixedColumn {
        fixed: Fixed::WindowStart,
        name: "peak_window_start_s",
        unit: "s",
        words: "Start of the peak window (s)",
        of_case: Some(CaseValue::Time(|p| p.window_start_s)),
    },
    FixedColumn {
        fixed: Fixed::WindowEnd,
        name: "peak_window_end_s",
        unit: "s",
        words: "End of the peak window (s)",
        of_case: Some(CaseValue::Time(|p| p.window_end_s)),
    },
    FixedColumn {
        fixed: Fixed::BridgeN0,
        name: "bridge_n0_hz",
        unit: "Hz",
        words: "Bridge first bending frequency n0 (Hz)",
        of_case: None,
    },
    FixedColumn {
        fixed: Fixed::BridgeN3,
        name: "bridge_n3_hz",
        unit: "Hz",
        words: "Bridge third bending frequency n3 (Hz)",
        of_case: None,
    },
    FixedColumn { fixed: Fixed::SampleCount, name: "n", unit: "1", words: "Samples in the row", of_case: None },
];

impl Fixed {
    pub fn entry(self) -> &'static FixedColumn {
        FIXED_COLUMNS.iter().find(|c| c.fixed == self).expect("every fixed column has its entry")
    }

    pub fn name(self) -> &'static str {
        self.entry().name
    }
}

/// A case's status: `ok`, or `failed` (its peaks empty, its message says why).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Status {
    Ok,
    Failed,
}

impl Status {
    pub const fn as_str(self) -> &'static str {
        match self {
            Status::Ok => "ok",
            Status::Failed => "failed",
        }
    }

    pub fn parse(text: &str) -> Option<Self> {
        [Status::Ok, Status::Failed].into_iter().find(|s| s.as_str() == text)
    }
}

/// A signal of each of several parts of a case (its extra bridge observation points
/// `bridge_p<k>_<suffix>`, its vehicles `vehicle<k>_<suffix>`).
pub struct Signal {
    pub suffix: &'static str,
    /// What it is, with its unit, to follow "Bridge " or "Vehicle k of the train: ".
    pub words: &'static str,
    /// Its peak for part `k` of a case, if the case has that part.
    pub value: fn(&CasePeaks, usize) -> Option<f64>,
}

/// The signals of each extra bridge observation point, in the tables' order.
pub const POINT_SIGNALS: &[Signal] = &[
    Signal { suffix: "disp_mm", words: "displacement (mm)", value: |p, k| p.bridge_disp.get(k).map(|e| e.max * 1e3) },
    Signal {
        suffix: "acc_ms2",
        words: "acceleration (m/s²)",
        value: |p, k| p.bridge_acc.get(k).map(|e| e.abs_max().0),
    },
    Signal {
        suffix: "acc_en_ms2",
        words: "acceleration in the EN 1990 A2 band (m/s²)",
        value: |p, k| p.bridge_acc_en.get(k).map(|e| e.abs_max().0),
    },
];

/// The signals of each vehicle of a train of more than one, in the tables' order.
pub const VEHICLE_SIGNALS: &[Signal] = &[
    Signal {
        suffix: "car_body_disp_mm",
        words: "car body displacement (mm)",
        value: |p, k| p.car_body_disp.get(k).map(|e| e.max * 1e3),
    },
    Signal {
        suffix: "car_body_acc_ms2",
        words: "car body acceleration (m/s²)",
        value: |p, k| p.car_body_acc.get(k).map(|e| e.abs_max().0),
    },
    Signal {
        suffix: "contact_max_kn",
        words: "largest contact force of its wheels (kN)",
        value: |p, k| Some(p.vehicle_contact(k)?.iter().map(|e| e.max).fold(f64::NEG_INFINITY, f64::max) / 1e3),
    },
    Signal {
        suffix: "contact_min_kn",
        words: "smallest contact force of its wheels (kN)",
        value: |p, k| Some(p.vehicle_contact(k)?.iter().map(|e| e.min).fold(f64::INFINITY, f64::min) / 1e3),
    },
];

impl Column {
    /// The column of that name: a fixed, peak, peak-time, point, vehicle or statistics
    /// column if the name is one, else a study parameter.
    pub fn parse(name: &str) -> Column {
        if let Some(c) = peak_column(name) {
            return Column::Peak(c);
        }
        if let Some(c) = FIXED_COLUMNS.iter().find(|c| c.name == name) {
            return Column::Fixed(c.fixed);
        }
        if let Some(c) = name.strip_suffix("_t_s").and_then(peak_column) {
            return Column::PeakTime(c);
        }
        if let Some(c) =
            name.strip_suffix("_change").and_then(peak_column).filter(|c| super::verification::has_change(c.name))
        {
            return Column::Change(c);
        }
        // Longest suffix first, so that `_p95_upper95` is not read as `_p95` of another.
        let mut statistics: Vec<&'static Statistic> = STATISTICS.iter().collect();
        statistics.sort_by_key(|s| std::cmp::Reverse(s.name.len()));
        for statistic in statistics {
            if let Some(peak) =
                name.strip_suffix(statistic.name).and_then(|b| b.strip_suffix('_')).and_then(peak_column)
            {
                return Column::Statistic { peak, statistic };
            }
        }
        if let Some((point, suffix)) = name.strip_prefix("bridge_p").and_then(numbered)
            && let Some(signal) = POINT_SIGNALS.iter().find(|s| s.suffix == suffix)
        {
            return Column::Point { point, signal };
        }
        if let Some((vehicle, suffix)) = name.strip_prefix("vehicle").and_then(numbered)
            && let Some(signal) = VEHICLE_SIGNALS.iter().find(|s| s.suffix == suffix)
        {
            return Column::Vehicle { vehicle, signal };
        }
        Column::Param(name.to_string())
    }

    /// Its name in the tables.
    pub fn name(&self) -> Cow<'static, str> {
        match self {
            Column::Fixed(f) => Cow::Borrowed(f.name()),
            Column::Param(name) => Cow::Owned(name.clone()),
            Column::Peak(c) => Cow::Borrowed(c.name),
            Column::PeakTime(c) => Cow::Owned(format!("{}_t_s", c.name)),
            Column::Change(c) => Cow::Owned(format!("{}_change", c.name)),
            Column::Point { point, signal } => Cow::Owned(format!("bridge_p{point}_{}", signal.suffix)),
            Column::Vehicle { vehicle, signal } => Cow::Owned(format!("vehicle{vehicle}_{}", signal.suffix)),
            Column::Statistic { peak, statistic } => Cow::Owned(format!("{}_{}", peak.name, statistic.name)),
        }
    }

    /// Its unit (DESIGN.md section 3: the unit is in the name): `1` for a ratio or a
    /// count, empty for words.
    pub fn unit(&self) -> &'static str {
        match self {
            Column::Fixed(f) => f.entry().unit,
            Column::Param(name) if name == "irregularity" => "",
            Column::Param(name) => unit_of_name(name),
            Column::Peak(c) | Column::Statistic { peak: c, .. } => unit_of_name(c.name),
            Column::PeakTime(_) => "s",
            Column::Change(_) => "1",
            Column::Point { signal, .. } => unit_of_name(signal.suffix),
            Column::Vehicle { signal, .. } => unit_of_name(signal.suffix),
        }
    }

    /// What it holds, in words, with its unit in parentheses where it has one; `None`
    /// for a study parameter, whose words are the study's ([`Column::param_words`] is the
    /// fallback).
    pub fn words(&self) -> Option<String> {
        Some(match self {
            Column::Fixed(f) => f.entry().words.to_string(),
            Column::Param(_) => return None,
            Column::Peak(c) => c.label.to_string(),
            Column::PeakTime(c) => format!("Time of the peak: {} (s)", lowercase_first(c.label)),
            Column::Change(c) => format!(
                "Relative change of the peak when the case is solved again finer (run.verify), (finer - case) / \
                 |case|: {}",
                lowercase_first(c.label)
            ),
            Column::Point { point, signal } => format!("Bridge {} at observation point {point}", signal.words),
            Column::Vehicle { vehicle, signal } => format!("Vehicle {vehicle} of the train: {}", signal.words),
            Column::Statistic { peak, statistic } => {
                format!("{} over the random-track samples: {}", statistic.words, lowercase_first(peak.label))
            }
        })
    }

    /// The words of a study parameter without words of its own: "Study parameter
    /// `name` (unit)".
    pub fn param_words(name: &str) -> String {
        match Column::Param(name.to_string()).unit() {
            "" | "1" => format!("Study parameter {name}"),
            unit => format!("Study parameter {name} ({unit})"),
        }
    }
}

/// Each column's entry prints as its name.
macro_rules! debug_by_name {
    ($($t:ty => $field:ident),*) => {$(
        impl std::fmt::Debug for $t {
            fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
                f.write_str(self.$field)
            }
        }
    )*};
}
debug_by_name!(PeakColumn => name, Signal => suffix);

impl PartialEq for Column {
    fn eq(&self, other: &Self) -> bool {
        self.name() == other.name()
    }
}

/// `3_disp_mm` -> `(3, "disp_mm")`.
fn numbered(rest: &str) -> Option<(usize, &str)> {
    let end = rest.find(|c: char| !c.is_ascii_digit())?;
    Some((rest[..end].parse().ok()?, rest[end..].strip_prefix('_')?))
}

/// The unit a name's suffix gives: `_kn` kN, `_ms2` m/s², `_n_per_m2` N/m²; `1` for a
/// name without one.
pub fn unit_of_name(name: &str) -> &'static str {
    // Longest first, so that `_n_per_m2` is not read as `_m2`.
    const SUFFIXES: [(&str, &str); 23] = [
        ("_kg_per_m", "kg/m"),
        ("_n_per_m2", "N/m²"),
        ("_ns_per_m2", "N·s/m²"),
        ("_ns_per_m", "N·s/m"),
        ("_n_per_m", "N/m"),
        ("_m_per_s2", "m/s²"),
        ("_m_per_s", "m/s"),
        ("_kgm2", "kg·m²"),
        ("_ms2", "m/s²"),
        ("_kmh", "km/h"),
        ("_rad", "rad"),
        ("_pa", "Pa"),
        ("_hz", "Hz"),
        ("_kg", "kg"),
        ("_kn", "kN"),
        ("_ms", "m/s"),
        ("_mm", "mm"),
        ("_m4", "m⁴"),
        ("_m2", "m²"),
        ("_kw", "kW"),
        ("_m", "m"),
        ("_s", "s"),
        ("_n", "N"),
    ];
    SUFFIXES.iter().find(|(s, _)| name.ends_with(s)).map_or("1", |(_, u)| u)
}

/// `text` with its first letter in lower case.
pub fn lowercase_first(text: &str) -> String {
    let mut chars = text.chars();
    match chars.next() {
        Some(c) => c.to_lowercase().chain(chars).collect(),
        None => String::new(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_column_parses_back_from_its_name() {
        let mut columns: Vec<Column> = FIXED_COLUMNS.iter().map(|c| Column::Fixed(c.fixed)).collect();
        for c in PEAK_COLUMNS {
            columns.push(Column::Peak(c));
            columns.push(Column::PeakTime(c));
            if super::super::verification::has_change(c.name) {
                columns.push(Column::Change(c));
            }
            columns.extend(STATISTICS.iter().map(|statistic| Column::Statistic { peak: c, statistic }));
        }
        columns.extend(POINT_SIGNALS.iter().map(|signal| Column::Point { point: 2, signal }));
        columns.extend(VEHICLE_SIGNALS.iter().map(|signal| Column::Vehicle { vehicle: 11, signal }));
        columns.push(Column::Param("layout.spans.0.damping_ratio".into()));
        for c in &columns {
            let parsed = Column::parse(&c.name());
            assert_eq!(parsed.name(), c.name());
            assert_eq!(std::mem::discriminant(&parsed), std::mem::discriminant(c), "{}", c.name());
        }
        let names: std::collections::HashSet<_> = columns.iter().map(Column::name).collect();
        assert_eq!(names.len(), columns.len(), "no two columns share a name");
    }

    #[test]
    fn units_and_words() {
        let unit = |name: &str| Column::parse(name).unit();
        assert_eq!(unit("bridge_acc_en_ms2"), "m/s²");
        assert_eq!(unit("speed_ms"), "m/s");
        assert_eq!(unit("speed_kmh"), "km/h");
        assert_eq!(unit("contact_front_max_kn"), "kN");
        assert_eq!(unit("bridge_daf"), "1");
        assert_eq!(unit("rail_acc_ms2_t_s"), "s");
        assert_eq!(unit("irregularity"), "");
        assert_eq!(unit("track.support.stiffness_n_per_m2"), "N/m²");
        assert_eq!(unit("layout.spans.0.second_moment_m4"), "m⁴");
        assert_eq!(unit("car_body_acc_ms2_p95"), "m/s²");
        assert_eq!(unit("bridge_p1_acc_en_ms2"), "m/s²");
        assert_eq!(unit("contact_front_min_kn_change"), "1");
        assert!(matches!(Column::parse("energy_balance_error_change"), Column::Param(_)), "no change of a credential");
        let words = |name: &str| Column::parse(name).words().unwrap_or_else(|| Column::param_words(name));
        assert_eq!(words("bridge_acc_ms2"), "Bridge acceleration, worst observation point (m/s²)");
        assert!(words("bridge_acc_ms2_t_s").starts_with("Time of the peak: bridge acceleration"));
        assert_eq!(words("vehicle.car_body_mass_kg"), "Study parameter vehicle.car_body_mass_kg (kg)");
        assert_eq!(words("layout.spans.0.damping_ratio"), "Study parameter layout.spans.0.damping_ratio");
        assert!(words("car_body_acc_ms2_p95").starts_with("95th percentile over the random-track samples: car body"));
        assert!(words("bridge_disp_mm_p95_upper95").starts_with("One-sided 95 % upper confidence bound"));
        assert_eq!(
            words("bridge_p1_acc_en_ms2"),
            "Bridge acceleration in the EN 1990 A2 band (m/s²) at observation point 1"
        );
        assert_eq!(
            words("vehicle2_contact_max_kn"),
            "Vehicle 2 of the train: largest contact force of its wheels (kN)"
        );
    }
}
