//! The legend: one entry per series and per level (a bound's value before its clause),
//! packed into rows under the plot, at most [`MAX_LEGEND_ROWS`] of them.

use super::*;

/// One legend entry: a line sample (dashed for a level) and its words.
pub(super) struct LegendEntry {
    pub(super) text: String,
    pub(super) colour: RGBColor,
    pub(super) dashed: bool,
}

pub(super) const LEGEND_SAMPLE_PX: i32 = 28;
pub(super) const LEGEND_GAP_PX: i32 = 22;
pub(super) const LEGEND_ROW_PX: i32 = 22;

/// Rows the legend may take; beyond, the last series are summed up in one entry.
pub(super) const MAX_LEGEND_ROWS: i32 = 6;

pub(super) fn legend_entries(chart: &Chart) -> Vec<LegendEntry> {
    let max_text = WIDTH_PX as i32 - 2 * EDGE_PX - LEGEND_SAMPLE_PX - 8;
    let series: Vec<LegendEntry> = chart
        .series
        .iter()
        .enumerate()
        .map(|(k, s)| LegendEntry {
            text: fit_text(&drawable(&s.label), LEGEND_PX, max_text),
            colour: colour(k),
            dashed: false,
        })
        .collect();
    // A level's value first: a long clause is cut at the end, never the value.
    let levels: Vec<LegendEntry> = chart
        .levels
        .iter()
        .map(|l| LegendEntry {
            text: fit_text(
                &drawable(&match l.label.split_once(" (") {
                    Some((head, rest)) => format!("{head} = {} ({rest}", short(l.y)),
                    None => format!("{} = {}", l.label, short(l.y)),
                }),
                LEGEND_PX,
                max_text,
            ),
            colour: LEVEL_COLOUR,
            dashed: true,
        })
        .collect();
    let n = series.len();
    let with = |kept: usize, series: Vec<LegendEntry>| -> Vec<LegendEntry> {
        let mut entries: Vec<LegendEntry> = series.into_iter().take(kept).collect();
        if kept < n {
            entries.push(LegendEntry {
                text: format!("… and {} more lines", n - kept),
                colour: RGBColor(150, 150, 150),
                dashed: false,
            });
        }
        entries
    };
    let rows = |entries: &[LegendEntry], levels: &[LegendEntry]| {
        let all: Vec<&LegendEntry> = entries.iter().chain(levels).collect();
        legend_rows_of(&all)
    };
    // The bounds always keep their entries; as many series as the rows leave room for.
    let mut kept = n;
    while kept > 0 && rows(&with(kept, series.iter().map(LegendEntry::copy).collect()), &levels) > MAX_LEGEND_ROWS {
        kept -= 1;
    }
    let mut entries = with(kept, series);
    entries.extend(levels);
    entries
}

impl LegendEntry {
    fn copy(&self) -> Self {
        Self { text: self.text.clone(), colour: self.colour, dashed: self.dashed }
    }
}

/// The legend's entries packed into rows across the canvas: each entry's top-left corner.
pub(super) fn legend_layout<E: std::borrow::Borrow<LegendEntry>>(entries: &[E], top: i32) -> Vec<(i32, i32)> {
    let right = WIDTH_PX as i32 - EDGE_PX;
    let (mut x, mut y) = (EDGE_PX + 4, top);
    let mut at = vec![];
    for e in entries {
        let w = LEGEND_SAMPLE_PX + 8 + text_size_px(&e.borrow().text, LEGEND_PX).0;
        if x > EDGE_PX + 4 && x + w > right {
            x = EDGE_PX + 4;
            y += LEGEND_ROW_PX;
        }
        at.push((x, y));
        x += w + LEGEND_GAP_PX;
    }
    at
}

/// Rows the legend takes.
pub(super) fn legend_rows_of<E: std::borrow::Borrow<LegendEntry>>(entries: &[E]) -> i32 {
    let at = legend_layout(entries, 0);
    at.last().map_or(0, |(_, y)| y / LEGEND_ROW_PX + 1)
}

pub(super) const LEVEL_COLOUR: RGBColor = RGBColor(200, 0, 0);
