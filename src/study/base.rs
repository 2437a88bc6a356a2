//! The base case of a study: a preset with the `[base]` overrides merged in, every
//! unknown or mistyped key reported at its place.

use super::report::Report;
use super::source::{Step, did_you_mean};
use crate::model::{Case, preset};
use serde_json::Value;

/// The base case: the preset with the overrides of `[base]` merged in. Every unknown
/// or mistyped key is reported; `None` if there was one.
pub(super) fn base_case(base: &toml::Table, report: &mut Report) -> Option<Case> {
    let at_preset = [Step::Key("base"), Step::Key("preset")];
    let case = match base.get("preset") {
        None => preset::paper_case(preset::IrregularityKind::SMOOTH),
        Some(toml::Value::String(s)) if s == "paper" => preset::paper_case(preset::IrregularityKind::SMOOTH),
        Some(toml::Value::String(s)) => {
            let hint = did_you_mean(s, ["paper"]);
            report.value(&at_preset, "preset", format!("unknown preset `{s}`{hint}; built in: paper"));
            return None;
        }
        Some(_) => {
            report.value(&at_preset, "preset", "the preset is named by a word, e.g. \"paper\"");
            return None;
        }
    };
    let preset_tree = serde_json::to_value(&case).ok()?;
    let mut tree = preset_tree.clone();
    let mut overrides = base.clone();
    overrides.remove("preset");
    let before = report.problems.len();
    // NaN and dates have no JSON form: said here, at their key, not as "null" later.
    for (k, v) in &overrides {
        unrepresentable(v, &mut vec![Seg::Key(k.clone())], report);
    }
    if report.problems.len() > before {
        return None;
    }
    let overrides = serde_json::to_value(&overrides).ok()?;
    merge(&mut tree, &overrides, &mut vec![], report);
    if report.problems.len() > before {
        return None;
    }
    match serde_json::from_value(tree) {
        Ok(case) => Some(case),
        Err(e) => {
            // Find the override(s) the model refuses by trying each alone on the preset.
            let mut leaves = vec![];
            leaf_paths(&overrides, &mut vec![], &mut leaves);
            let mut located = false;
            for path in leaves {
                let mut alone = preset_tree.clone();
                let mut scratch = Report { map: report.map, problems: vec![] };
                merge(&mut alone, &only(&overrides, &path), &mut vec![], &mut scratch);
                if let Err(e) = serde_json::from_value::<Case>(alone) {
                    let word = value_at(&overrides, &path).and_then(|v| v.as_str().map(str::to_string));
                    let message = super::explain_untagged(&e.to_string(), word.as_deref());
                    report.value(&steps(&path), &dotted(&path), message);
                    located = true;
                }
            }
            if !located {
                report.key(&[Step::Key("base")], "base", format!("the [base] overrides together: {e}"));
            }
            None
        }
    }
}

/// The study keys that decide whether another parameter is used: the contact law, the
/// track model, how the train is given, the vehicle model.
const DECIDING: [&str; 5] = ["run.contact", "track.model", "train", "run.vehicle_model", "vehicle"];

/// Reports each `[base]` override that `case` (the base case) does not use
/// ([`crate::model::unused`]), unless an axis or a case entry (`keys`) sets one of the
/// parameters that decide it, in which case some case may use it.
pub(super) fn unused_overrides(base: &toml::Table, case: &Case, keys: &[&str], report: &mut Report) {
    if keys.iter().any(|k| DECIDING.iter().any(|d| k.starts_with(d))) {
        return;
    }
    let mut overrides = base.clone();
    overrides.remove("preset");
    let Ok(overrides) = serde_json::to_value(&overrides) else { return };
    let mut leaves = vec![];
    leaf_paths(&overrides, &mut vec![], &mut leaves);
    for path in leaves {
        let at = crate::model::ParamPath::parse(&dotted(&path));
        if let Some(why) = crate::model::unused::unused_by(case, &at) {
            report.value(
                &steps(&path),
                &dotted(&path),
                format!("`{}` is not used by the study's cases: {why}", dotted(&path)),
            );
        }
    }
}

/// Reports each number of the `[base]` overrides (`table`, at `path`) outside its
/// plausible range ([`crate::model::ranges`]), lists of tables and of numbers included.
pub(super) fn implausible_overrides(table: &toml::Table, path: &mut Vec<Seg>, report: &mut Report) {
    fn walk(v: &toml::Value, name: &str, path: &mut Vec<Seg>, report: &mut Report) {
        match v {
            toml::Value::Table(t) => implausible_overrides(t, path, report),
            toml::Value::Array(items) => {
                for (i, item) in items.iter().enumerate() {
                    path.push(Seg::Index(i));
                    walk(item, name, path, report);
                    path.pop();
                }
            }
            toml::Value::Integer(_) | toml::Value::Float(_) => {
                let x = v.as_float().or_else(|| v.as_integer().map(|i| i as f64)).unwrap_or(f64::NAN);
                if let Some(why) = crate::model::ranges::implausible(name, x) {
                    report.value(&steps(path), &dotted(path), format!("{} = {why}", dotted(path)));
                }
            }
            _ => {}
        }
    }
    for (k, v) in table {
        if path.is_empty() && k == "preset" {
            continue;
        }
        path.push(Seg::Key(k.clone()));
        walk(v, k, path, report);
        path.pop();
    }
}

/// Lists the model leaves empty on purpose (`train.axles = []`), which would run the
/// preset's vehicle as if they were not given.
const NOT_EMPTY: [&str; 2] = ["train.axles", "train.vehicles"];

/// Reports the non-finite numbers and the dates in `v` (at `path`), which no model
/// parameter can hold.
fn unrepresentable(v: &toml::Value, path: &mut Vec<Seg>, report: &mut Report) {
    match v {
        toml::Value::Float(f) if !f.is_finite() => {
            report.value(&steps(path), &dotted(path), format!("{f} is not a finite number"));
        }
        toml::Value::Datetime(d) => {
            report.value(&steps(path), &dotted(path), format!("`{d}` is a date or time, not a number or a word"));
        }
        toml::Value::Array(items) => {
            for (i, item) in items.iter().enumerate() {
                path.push(Seg::Index(i));
                unrepresentable(item, path, report);
                path.pop();
            }
        }
        toml::Value::Table(t) => {
            for (k, item) in t {
                path.push(Seg::Key(k.clone()));
                unrepresentable(item, path, report);
                path.pop();
            }
        }
        _ => {}
    }
}

/// The paths of the values (not tables) in `v`; a table naming a variant (`scheme`,
/// `kind`) is one value, since its fields only mean something together.
fn leaf_paths(v: &Value, path: &mut Vec<Seg>, out: &mut Vec<Vec<Seg>>) {
    match v {
        Value::Object(map) if !map.is_empty() && !VARIANT_TAGS.iter().any(|t| map.contains_key(*t)) => {
            for (k, item) in map {
                path.push(Seg::Key(k.clone()));
                leaf_paths(item, path, out);
                path.pop();
            }
        }
        _ => out.push(path.clone()),
    }
}

/// The value of `v` at `path`, if there is one.
fn value_at<'a>(v: &'a Value, path: &[Seg]) -> Option<&'a Value> {
    match path.split_first() {
        None => Some(v),
        Some((Seg::Key(k), rest)) => value_at(v.get(k)?, rest),
        Some((Seg::Index(i), rest)) => value_at(v.get(*i)?, rest),
    }
}

/// The part of `v` on `path` alone.
fn only(v: &Value, path: &[Seg]) -> Value {
    match path.split_first() {
        Some((Seg::Key(k), rest)) => {
            let inner = v.get(k).map_or(Value::Null, |x| only(x, rest));
            Value::Object([(k.clone(), inner)].into_iter().collect())
        }
        _ => v.clone(),
    }
}

/// One step of a path in the model tree.
#[derive(Debug, Clone)]
pub(super) enum Seg {
    Key(String),
    Index(usize),
}

pub(super) fn steps(path: &[Seg]) -> Vec<Step<'_>> {
    std::iter::once(Step::Key("base"))
        .chain(path.iter().map(|s| match s {
            Seg::Key(k) => Step::Key(k),
            Seg::Index(i) => Step::Index(*i),
        }))
        .collect()
}

pub(super) fn dotted(path: &[Seg]) -> String {
    let parts: Vec<String> = path
        .iter()
        .map(|s| match s {
            Seg::Key(k) => k.clone(),
            Seg::Index(i) => i.to_string(),
        })
        .collect();
    parts.join(".")
}

pub(super) fn kind(v: &Value) -> &'static str {
    match v {
        Value::Null => "nothing",
        Value::Bool(_) => "true or false",
        Value::Number(_) => "a number",
        Value::String(_) => "a word",
        Value::Array(_) => "a list",
        Value::Object(_) => "a table",
    }
}

/// The keys that name the variant of a tagged model enum: the integrator's `scheme`, the
/// vehicle's `kind`.
const VARIANT_TAGS: [&str; 2] = ["scheme", "kind"];

/// Parameters that take a number or a word (`damping_ratio = "en1991"`); serde checks
/// the word.
const NUMBER_OR_WORD: [&str; 1] = ["damping_ratio"];

/// Parameters that take a word or a table (`run.contact = "hertz"` or `{ model = "hertz",
/// ... }`); serde checks the content.
const WORD_OR_TABLE: [&str; 1] = ["contact"];

/// Parameters a model leaves out of its JSON while they are unset (so that setting them
/// is the only change to a model's fingerprint): a study may set them though the preset
/// does not write them; serde checks the value.
const OMITTED_WHEN_UNSET: [&str; 1] = ["run.verify"];

/// Whether `v` may replace the preset's `slot` of the parameter named `key`: the same
/// kind of value, or one of the kinds a parameter of [`NUMBER_OR_WORD`] or
/// [`WORD_OR_TABLE`] takes.
fn value_fits(slot: &Value, v: &Value, key: Option<&str>) -> bool {
    let in_list = |list: &[&str]| key.is_some_and(|k| list.contains(&k));
    match (slot, v) {
        (Value::Null, _)
        | (Value::Number(_), Value::Number(_))
        | (Value::Bool(_), Value::Bool(_))
        | (Value::String(_), Value::String(_)) => true,
        (Value::Number(_) | Value::String(_), Value::Number(_) | Value::String(_)) => in_list(&NUMBER_OR_WORD),
        (Value::String(_) | Value::Object(_), Value::String(_) | Value::Object(_)) => in_list(&WORD_OR_TABLE),
        _ => false,
    }
}

/// Merges `over` into `into`: tables field by field, lists of tables element by element
/// (each element starting from the preset's first), a table with index keys into the
/// elements it names, anything else replaced. A key the
/// model does not have, or a value of the wrong kind, is reported at its place.
pub(super) fn merge(into: &mut Value, over: &Value, path: &mut Vec<Seg>, report: &mut Report) {
    match (into, over) {
        // A table naming another variant of a tagged enum (`run.integrator = { scheme =
        // "wilson_theta" }`, `vehicle = { kind = "sprung_mass", ... }`) replaces the
        // preset's whole: the other variant's fields do not apply to it.
        (Value::Object(a), Value::Object(b))
            if VARIANT_TAGS.iter().any(|t| b.get(*t).is_some_and(|v| a.get(*t).is_some_and(|w| w != v))) =>
        {
            *a = b.clone();
        }
        (Value::Object(a), Value::Object(b)) => {
            for (k, v) in b {
                path.push(Seg::Key(k.clone()));
                match a.get_mut(k) {
                    Some(slot) => merge(slot, v, path, report),
                    None if OMITTED_WHEN_UNSET.contains(&dotted(path).as_str()) => {
                        a.insert(k.clone(), v.clone());
                    }
                    None => {
                        let known: Vec<&str> = a.keys().map(String::as_str).collect();
                        let hint = did_you_mean(k, known.iter().copied());
                        let at = dotted(path);
                        report.key(
                            &steps(path),
                            &at,
                            format!("unknown parameter `{k}`{hint} (known here: {})", known.join(", ")),
                        );
                    }
                }
                path.pop();
            }
        }
        // `layout.spans.0.damping_ratio = 0.01`: list elements by index, as on an axis.
        (Value::Array(a), Value::Object(b)) if b.keys().all(|k| k.parse::<usize>().is_ok()) => {
            for (k, v) in b {
                path.push(Seg::Key(k.clone()));
                match k.parse::<usize>().ok().and_then(|i| a.get_mut(i)) {
                    Some(slot) => merge(slot, v, path, report),
                    None => {
                        let (at, len) = (dotted(path), a.len());
                        report.key(&steps(path), &at, format!("the list has {len} elements: index it with 0..{len}"));
                    }
                }
                path.pop();
            }
        }
        (Value::Array(_), Value::Array(b)) if b.is_empty() && NOT_EMPTY.contains(&dotted(path).as_str()) => {
            let at = dotted(path);
            report.value(
                &steps(path),
                &at,
                format!("`{at} = []` gives no train, and the preset's vehicle would run instead: leave `{at}` out, or list the train"),
            );
        }
        (Value::Array(a), Value::Array(b)) => {
            let template = a.first().filter(|t| t.is_object()).cloned();
            let mut merged = Vec::with_capacity(b.len());
            for (i, item) in b.iter().enumerate() {
                path.push(Seg::Index(i));
                match (&template, item) {
                    (Some(t), Value::Object(_)) => {
                        let mut slot = t.clone();
                        merge(&mut slot, item, path, report);
                        merged.push(slot);
                    }
                    _ => merged.push(item.clone()),
                }
                path.pop();
            }
            *a = merged;
        }
        (slot, v) => {
            let key = path.last().and_then(|s| match s {
                Seg::Key(k) => Some(k.as_str()),
                Seg::Index(_) => None,
            });
            let fits = value_fits(slot, v, key);
            if fits {
                *slot = v.clone();
            } else {
                let at = dotted(path);
                let (want, got) = (kind(slot), kind(v));
                report.value(&steps(path), &at, format!("expects {want}, got {got} `{v}`"));
            }
        }
    }
}
