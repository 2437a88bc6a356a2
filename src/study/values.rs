//! Values of axes, case entries and bounds: their kinds, ranges and checks.

use super::MAX_CASES;
use super::file::{AxisDef, Bound};
use super::params::{self, AxisValue, Param};
use super::source::did_you_mean;
use serde_json::Value;

/// Checks a value for a study key: its type, its plausible range
/// ([`crate::model::ranges`], unless `allow_unphysical`) and, for a model path, that the
/// path exists in the base case and takes this value. `scratch` is a copy of the base case's tree
/// that the check writes the value into; one copy serves every value of an axis.
pub(super) fn check_param(
    key: &str,
    value: &AxisValue,
    scratch: Option<&mut Value>,
    allow_unphysical: bool,
) -> Result<(), String> {
    let param = Param::parse(key);
    params::check_value(&param, value)?;
    if let AxisValue::Number(x) = value
        && !allow_unphysical
        && let Some(why) = crate::model::ranges::implausible(key.rsplit('.').next().unwrap_or(key), *x)
    {
        return Err(format!("{key} = {why}"));
    }
    let (Param::Path(p), Some(tree)) = (&param, scratch) else { return Ok(()) };
    let set = params::set_path(tree, p, value);
    set.map_err(|m| {
        if p.0.len() > 1 {
            return m;
        }
        let names: Vec<&str> = params::NAMED.iter().map(|n| n.name).collect();
        let top = tree.as_object().into_iter().flat_map(|o| o.keys().map(String::as_str));
        let known: Vec<&str> = names.iter().copied().chain(top).collect();
        format!(
            "unknown study parameter `{key}`{} (named parameters: {}; or a model path such as \
             vehicle.car_body_mass_kg)",
            did_you_mean(key, known.iter().copied()),
            names.join(", ")
        )
    })
}

/// The field of a `[[bound]]` a problem is pointed at.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(super) enum BoundField {
    Column,
    Max,
    Min,
    Statistic,
    MaxChange,
}

impl BoundField {
    /// The key as the study file writes it.
    pub(super) fn key(self) -> &'static str {
        match self {
            BoundField::Column => "column",
            BoundField::Max => "max",
            BoundField::Min => "min",
            BoundField::Statistic => "statistic",
            BoundField::MaxChange => "max_change",
        }
    }
}

/// A bound's problem: the field to point at and what is wrong.
pub(super) fn check_bound(b: &Bound) -> Result<(), (BoundField, String)> {
    if crate::response::columns::peak_column(&b.column).is_none() {
        let names: Vec<&str> = crate::response::columns::PEAK_COLUMNS.iter().map(|c| c.name).collect();
        let hint = did_you_mean(&b.column, names.iter().copied());
        return Err((
            BoundField::Column,
            format!("unknown peak column `{}`{hint}; bounds apply to: {}", b.column, names.join(", ")),
        ));
    }
    if let Some(s) = &b.statistic
        && crate::response::schema::Statistic::parse(s).is_none()
    {
        let names = crate::response::schema::Statistic::names().join(", ");
        return Err((BoundField::Statistic, format!("unknown statistic `{s}`; one of {names}")));
    }
    if let Some(m) = b.max_change {
        if !(m.is_finite() && m >= 0.0) {
            return Err((
                BoundField::MaxChange,
                format!("max_change = {m}: the largest relative change allowed, a finite number >= 0 (0.02 = 2 %)"),
            ));
        }
        if b.statistic.is_some() {
            return Err((
                BoundField::MaxChange,
                "max_change applies to each case's peaks, not to a statistic over the samples: give it in a bound \
                 on the peak column itself"
                    .into(),
            ));
        }
        if !crate::response::verification::has_change(&b.column) {
            return Err((
                BoundField::MaxChange,
                format!("`{}` is a check of the solution itself, with no change to bound; bound it with max", b.column),
            ));
        }
    }
    match (b.min, b.max) {
        (None, None) if b.max_change.is_some() => Ok(()),
        (None, None) => Err((BoundField::Column, "a bound needs `max`, `min`, `max_change`, or several".into())),
        (lo, hi) if lo.is_some_and(|v| !v.is_finite()) || hi.is_some_and(|v| !v.is_finite()) => Err((
            if hi.is_some_and(|v| !v.is_finite()) { BoundField::Max } else { BoundField::Min },
            "bounds must be finite numbers".into(),
        )),
        (Some(lo), Some(hi)) if lo > hi => Err((BoundField::Min, format!("min = {lo} is above max = {hi}"))),
        _ => Ok(()),
    }
}

pub(super) fn axis_value(v: &toml::Value) -> Result<AxisValue, String> {
    match v {
        toml::Value::Integer(i) => Ok(AxisValue::Number(*i as f64)),
        toml::Value::Float(f) => Ok(AxisValue::Number(*f)),
        toml::Value::String(s) => Ok(AxisValue::Text(s.clone())),
        other => Err(format!("a number or a word expected, got `{other}`")),
    }
}

/// The values of an axis: listed, a range, or the EN 1991-2 speeds of the base bridge
/// `n0_hz`.
pub(super) fn axis_values(axis: &AxisDef, n0_hz: Option<f64>) -> Result<Vec<AxisValue>, String> {
    if let Some(en) = axis.en1991 {
        if axis.values.is_some() || axis.range.is_some() {
            return Err("give `en1991` alone, without `values` or `range`".into());
        }
        if axis.name != "speed_kmh" {
            return Err(format!("`en1991` gives speeds in km/h: name the axis `speed_kmh`, not `{}`", axis.name));
        }
        let speeds = super::en_speeds::en1991_speeds_kmh(en.line_speed_kmh, n0_hz)?;
        return Ok(speeds.into_iter().map(AxisValue::Number).collect());
    }
    let values = match (&axis.values, &axis.range) {
        (Some(_), Some(_)) => return Err("give `values` or `range`, not both".into()),
        (None, None) => return Err("an axis needs `values`, `range` or (for speed_kmh) `en1991`".into()),
        (Some(list), None) => list.iter().map(axis_value).collect::<Result<Vec<_>, _>>()?,
        (None, Some(r)) => {
            if !(r.start.is_finite() && r.stop.is_finite() && r.step.is_finite()) {
                return Err("range start, stop and step must be finite".into());
            }
            if r.step == 0.0 || (r.stop - r.start) * r.step < 0.0 {
                return Err(format!(
                    "range step {} does not lead from {} to {}: it must be nonzero and of the sign of stop - start",
                    r.step, r.start, r.stop
                ));
            }
            let n = ((r.stop - r.start) / r.step + 1e-9).floor();
            if n >= MAX_CASES as f64 {
                return Err(format!("range gives {} values, more than the {MAX_CASES} allowed", n + 1.0));
            }
            // By index, never by accumulation, rounded to the decimals the file wrote, so
            // 0.1 + 6 x 0.1 is 0.7 and not 0.7000000000000001.
            let decimals = decimals(r.start).max(decimals(r.step)).min(15);
            let scale = 10f64.powi(decimals as i32);
            (0..=n as usize)
                .map(|i| AxisValue::Number(((r.start + i as f64 * r.step) * scale).round() / scale))
                .collect()
        }
    };
    if values.is_empty() {
        return Err("an axis needs at least one value".into());
    }
    let mut seen: Vec<String> = values.iter().map(|v| v.to_string()).collect();
    seen.sort();
    if let Some(w) = seen.windows(2).find(|w| w[0] == w[1]) {
        return Err(format!("value {} is given twice", w[0]));
    }
    Ok(values)
}

/// Digits after the decimal point in the shortest form of `x`.
pub(super) fn decimals(x: f64) -> usize {
    let s = format!("{x}");
    s.split_once('.').map_or(0, |(_, frac)| frac.len())
}
