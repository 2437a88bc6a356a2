//! What each column of a peaks table holds, in words and units: the key-value metadata
//! of `peaks.parquet` (`vtb.columns`) and the charts' axis titles. The words are the
//! column schema's ([`crate::response::schema`]); a study parameter's are those of its
//! named parameter ([`crate::study::Param::words`]).

use crate::response::schema::Column;

/// The unit of a column (DESIGN.md section 3: the unit is in the name); `1` for a ratio
/// or a count, empty for words.
pub fn unit_of(column: &str) -> &'static str {
    Column::parse(column).unit()
}

/// A column's meaning in words, with its unit in parentheses where it has one
/// ("Bridge deck acceleration, worst observation point (m/s²)").
pub fn describe(column: &str) -> String {
    Column::parse(column).words().unwrap_or_else(|| crate::study::Param::words(column))
}

/// A column as a chart's axis title, with its unit: a peak column's short label
/// ("Bridge deck acceleration (m/s²)"), else its description.
pub fn axis_title(column: &str) -> String {
    match Column::parse(column) {
        Column::Peak(c) => c.axis.to_string(),
        _ => describe(column),
    }
}

/// `text` without a trailing unit in parentheses: "Train speed (m/s)" -> "Train speed".
pub fn without_unit(text: &str) -> &str {
    match text.rfind(" (") {
        Some(i) if text.ends_with(')') => &text[..i],
        _ => text,
    }
}

pub use crate::response::schema::lowercase_first;

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn parameters_are_described_by_their_own_words() {
        assert_eq!(describe("speed_kmh"), "Train speed (km/h)");
        assert_eq!(describe("dip_centre_m"), "Dip centre along the track (m)");
        assert_eq!(describe("sample"), "Random track sample");
        assert_eq!(describe("n"), "Samples in the row");
        assert_eq!(describe("train.hslm"), "Study parameter train.hslm");
        assert_eq!(axis_title("bridge_acc_en_ms2"), "Deck acceleration, EN 1990 A2 band (m/s²)");
        assert_eq!(without_unit("Train speed (m/s)"), "Train speed");
    }
}
