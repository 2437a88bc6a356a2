//! What each column of a peaks table holds, in words and units: the key-value metadata
//! of `peaks.parquet` (`vtb.columns`) and the charts' axis titles.

use crate::response::columns::PEAK_COLUMNS;

/// The unit of a column, read from its name's suffix (DESIGN.md section 3: the unit is in
/// the name); `1` for a ratio or a count, empty for words.
pub fn unit_of(column: &str) -> &'static str {
    if let Some((base, _)) = statistic_of(column) {
        return unit_of(base);
    }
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
    if matches!(column, "case" | "status" | "message" | "irregularity" | "statistic") {
        return "";
    }
    SUFFIXES.iter().find(|(s, _)| column.ends_with(s)).map_or("1", |(_, u)| u)
}

/// A column's meaning in words, with its unit in parentheses where it has one
/// ("Bridge deck acceleration, worst observation point (m/s²)").
pub fn describe(column: &str) -> String {
    if let Some(c) = PEAK_COLUMNS.iter().find(|c| c.name == column) {
        return c.label.to_string();
    }
    if let Some((base, words)) = statistic_of(column) {
        return format!("{words} over the random-track samples: {}", lowercase_first(&describe(base)));
    }
    if let Some(text) = point_or_vehicle(column) {
        return text;
    }
    if let Some(base) = column.strip_suffix("_t_s")
        && let Some(c) = PEAK_COLUMNS.iter().find(|c| c.name == base)
    {
        return format!("Time of the peak: {} (s)", lowercase_first(c.label));
    }
    let fixed = match column {
        "case_index" => "Position of the case in the study's expansion order",
        "case" => "The case's name",
        "status" => "ok, or failed (the message says why)",
        "message" => "What is particular to this case: contact loss, its own warnings, or why it failed",
        "peak_window_start_s" => "Start of the peak window (s)",
        "peak_window_end_s" => "End of the peak window (s)",
        "bridge_n0_hz" => "Bridge first bending frequency n0 (Hz)",
        "bridge_n3_hz" => "Bridge third bending frequency n3 (Hz)",
        "speed_ms" => "Train speed (m/s)",
        "speed_kmh" => "Train speed (km/h)",
        "irregularity" => "Irregularity type",
        "dip_depth_mm" => "Dip depth (mm)",
        "dip_length_m" => "Dip length (m)",
        "dip_position_m" => "Dip position along the track (m)",
        "void_length_m" => "Void length (m)",
        "void_start_m" => "Void start along the track (m)",
        "sample" => "Random track sample",
        "n" => "Samples in the row",
        "hslm_train" => "HSLM train",
        _ => "",
    };
    if !fixed.is_empty() {
        return fixed.to_string();
    }
    match unit_of(column) {
        "" | "1" => format!("Study parameter {column}"),
        unit => format!("Study parameter {column} ({unit})"),
    }
}

/// The peak column and the statistic's words of a statistics column
/// (`car_body_acc_ms2_p95` -> `car_body_acc_ms2`, "95th percentile").
fn statistic_of(column: &str) -> Option<(&str, &'static str)> {
    const STATISTICS: [(&str, &str); 7] = [
        ("_p95_upper95", "One-sided 95 % upper confidence bound of the 95th percentile"),
        ("_mean", "Mean"),
        ("_std", "Standard deviation"),
        ("_min", "Smallest value"),
        ("_max", "Largest value"),
        ("_p50", "Median"),
        ("_p95", "95th percentile"),
    ];
    STATISTICS.iter().find_map(|(suffix, words)| {
        let base = column.strip_suffix(suffix)?;
        PEAK_COLUMNS.iter().any(|c| c.name == base).then_some((base, *words))
    })
}

/// The words of a peak column of an extra bridge point (`bridge_p1_disp_mm`) or of one
/// vehicle of a train (`vehicle2_car_body_acc_ms2`).
fn point_or_vehicle(column: &str) -> Option<String> {
    let digits_then = |rest: &str| -> Option<(usize, String)> {
        let end = rest.find(|c: char| !c.is_ascii_digit())?;
        Some((rest[..end].parse().ok()?, rest[end..].trim_start_matches('_').to_string()))
    };
    if let Some(rest) = column.strip_prefix("bridge_p") {
        let (k, tail) = digits_then(rest)?;
        let what = match tail.as_str() {
            "disp_mm" => "displacement (mm)",
            "acc_ms2" => "acceleration (m/s²)",
            "acc_en_ms2" => "acceleration in the EN 1990 A2 band (m/s²)",
            _ => return None,
        };
        return Some(format!("Bridge {what} at observation point {k}"));
    }
    let rest = column.strip_prefix("vehicle")?;
    let (k, tail) = digits_then(rest)?;
    let what = match tail.as_str() {
        "car_body_disp_mm" => "car body displacement (mm)",
        "car_body_acc_ms2" => "car body acceleration (m/s²)",
        "contact_max_kn" => "largest contact force of its wheels (kN)",
        "contact_min_kn" => "smallest contact force of its wheels (kN)",
        _ => return None,
    };
    Some(format!("Vehicle {k} of the train: {what}"))
}

/// A column as a chart's axis title, with its unit: a peak column's short label
/// ("Bridge deck acceleration (m/s²)"), else its description.
pub fn axis_title(column: &str) -> String {
    match PEAK_COLUMNS.iter().find(|c| c.name == column) {
        Some(c) => c.axis.to_string(),
        None => describe(column),
    }
}

/// `text` without a trailing unit in parentheses: "Train speed (m/s)" -> "Train speed".
pub fn without_unit(text: &str) -> &str {
    match text.rfind(" (") {
        Some(i) if text.ends_with(')') => &text[..i],
        _ => text,
    }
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
    fn units_come_from_the_names() {
        assert_eq!(unit_of("bridge_acc_en_ms2"), "m/s²");
        assert_eq!(unit_of("speed_ms"), "m/s");
        assert_eq!(unit_of("speed_kmh"), "km/h");
        assert_eq!(unit_of("contact_front_max_kn"), "kN");
        assert_eq!(unit_of("bridge_daf"), "1");
        assert_eq!(unit_of("rail_acc_ms2_t_s"), "s");
        assert_eq!(unit_of("irregularity"), "");
        assert_eq!(describe("bridge_acc_ms2"), "Bridge acceleration, worst observation point (m/s²)");
        assert!(describe("bridge_acc_ms2_t_s").starts_with("Time of the peak: bridge acceleration"));
        assert_eq!(unit_of("track.support.stiffness_n_per_m2"), "N/m²");
        assert_eq!(unit_of("layout.spans.0.second_moment_m4"), "m⁴");
        assert_eq!(describe("vehicle.car_body_mass_kg"), "Study parameter vehicle.car_body_mass_kg (kg)");
        assert_eq!(describe("layout.spans.0.damping_ratio"), "Study parameter layout.spans.0.damping_ratio");
        assert_eq!(unit_of("car_body_acc_ms2_p95"), "m/s²");
        assert!(
            describe("car_body_acc_ms2_p95").starts_with("95th percentile over the random-track samples: car body")
        );
        assert!(describe("bridge_disp_mm_p95_upper95").starts_with("One-sided 95 % upper confidence bound"));
        assert_eq!(
            describe("bridge_p1_acc_en_ms2"),
            "Bridge acceleration in the EN 1990 A2 band (m/s²) at observation point 1"
        );
        assert_eq!(unit_of("bridge_p1_acc_en_ms2"), "m/s²");
        assert_eq!(
            describe("vehicle2_contact_max_kn"),
            "Vehicle 2 of the train: largest contact force of its wheels (kN)"
        );
    }
}
