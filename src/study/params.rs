//! What a study axis or a case entry can set, and how it changes a case.
//!
//! Names with a meaning of their own:
//!
//! | name | value | sets |
//! |---|---|---|
//! | `speed_ms`, `speed_kmh` | number | `run.speed_m_per_s` |
//! | `irregularity` | `smooth`, `dip`, `void`, `dip_and_void` | which irregularities the case has |
//! | `dip_depth_mm`, `dip_length_m`, `dip_centre_m` | number | the dip (default 1 mm, 1 m, deepest at the rail observation point; with a void, at the void's start, as in the paper) |
//! | `void_start_m`, `void_length_m` | number | the void (default: from the rail observation point, 0.2 m) |
//! | `void_layer` | `continuous`, `pads` | the layer the void removes (default continuous) |
//! | `integrator` | `average_acceleration`, `damped_newmark`, `wilson_theta`, `generalized_alpha` | `run.integrator` (γ = 0.55, θ = 1.4, ρ∞ = 0.8) |
//!
//! Any other name is the path of a numeric model parameter in the case, as in the
//! base overrides: `vehicle.car_body_mass_kg`, `run.time_step_s`,
//! `layout.spans.0.damping_ratio`, `track.support.stiffness_n_per_m2`, `train.count`
//! (whole numbers), `run.acceleration_m_per_s2`, `layout.spans.0.continuous_with_next`
//! (a switch: 0 or 1).

use crate::model::Case;
use crate::model::error::{ParamPath, Seg};
use crate::model::irregularity::{CosineDip, Irregularities, IrregularityKind, SupportLayer, SupportVoid};
use crate::model::settings::Integrator;
use serde_json::Value;

/// A value of an axis or a case entry.
#[derive(Debug, Clone, PartialEq)]
pub enum AxisValue {
    Number(f64),
    Text(String),
}

impl std::fmt::Display for AxisValue {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            AxisValue::Number(v) => write!(f, "{v}"),
            AxisValue::Text(s) => write!(f, "{s}"),
        }
    }
}

/// A settable parameter.
#[derive(Debug, Clone, PartialEq)]
pub enum Param {
    SpeedMs,
    SpeedKmh,
    Irregularity,
    /// The random profile's sample number.
    Sample,
    DipDepthMm,
    DipLengthM,
    DipCentreM,
    VoidStartM,
    VoidLengthM,
    VoidLayer,
    /// The time integrator by name, with its default constants.
    Integrator,
    /// A numeric field of the case, by its path.
    Path(ParamPath),
}

/// A parameter with a name of its own: its name in a study, what its values are, and the
/// model paths it sets (`*` stands for any list index; a path below one of these is set
/// by it too).
pub struct Named {
    pub param: Param,
    pub name: &'static str,
    /// Its values are words (else numbers).
    pub text: bool,
    /// Part of the case's irregularities (which need an `irregularity` to mean anything).
    pub irregularity: bool,
    pub sets: &'static str,
    /// What it is, with its unit: the tables' description of its column.
    pub words: &'static str,
}

/// Every named parameter, once: parsing, naming, the kinds of their values and which
/// model paths they set all read this table. Everything else is a model path.
pub const NAMED: [Named; 11] = [
    Named {
        param: Param::SpeedMs,
        name: "speed_ms",
        text: false,
        irregularity: false,
        sets: "run.speed_m_per_s",
        words: "Train speed (m/s)",
    },
    Named {
        param: Param::SpeedKmh,
        name: "speed_kmh",
        text: false,
        irregularity: false,
        sets: "run.speed_m_per_s",
        words: "Train speed (km/h)",
    },
    Named {
        param: Param::Irregularity,
        name: "irregularity",
        text: true,
        irregularity: true,
        sets: "irregularities",
        words: "Irregularity type",
    },
    Named {
        param: Param::Sample,
        name: "sample",
        text: false,
        irregularity: false,
        sets: "irregularities.random.sample",
        words: "Random track sample",
    },
    Named {
        param: Param::DipDepthMm,
        name: "dip_depth_mm",
        text: false,
        irregularity: true,
        sets: "irregularities.dips.*.depth_m",
        words: "Dip depth (mm)",
    },
    Named {
        param: Param::DipLengthM,
        name: "dip_length_m",
        text: false,
        irregularity: true,
        sets: "irregularities.dips.*.length_m",
        words: "Dip length (m)",
    },
    Named {
        param: Param::DipCentreM,
        name: "dip_centre_m",
        text: false,
        irregularity: true,
        sets: "irregularities.dips.*.centre_m",
        words: "Dip centre along the track (m)",
    },
    Named {
        param: Param::VoidStartM,
        name: "void_start_m",
        text: false,
        irregularity: true,
        sets: "irregularities.voids.*.start_m",
        words: "Void start along the track (m)",
    },
    Named {
        param: Param::VoidLengthM,
        name: "void_length_m",
        text: false,
        irregularity: true,
        sets: "irregularities.voids.*.length_m",
        words: "Void length (m)",
    },
    Named {
        param: Param::VoidLayer,
        name: "void_layer",
        text: true,
        irregularity: true,
        sets: "irregularities.voids.*.layer",
        words: "Layer the void removes",
    },
    Named {
        param: Param::Integrator,
        name: "integrator",
        text: true,
        irregularity: false,
        sets: "run.integrator",
        words: "Time integrator",
    },
];

/// How many steps of `path` the pattern `sets` (a dotted path, `*` for any index)
/// covers, if `path` lies at or below it.
fn covers(sets: &str, path: &ParamPath) -> Option<usize> {
    let pattern: Vec<&str> = sets.split('.').collect();
    let fits = pattern.len() <= path.0.len()
        && pattern.iter().zip(&path.0).all(|(p, seg)| match seg {
            Seg::Key(k) => p == k,
            Seg::Index(i) => *p == "*" || p.parse() == Ok(*i),
        });
    fits.then_some(pattern.len())
}

impl Param {
    pub fn parse(name: &str) -> Self {
        match NAMED.iter().find(|n| n.name == name) {
            Some(n) => n.param.clone(),
            None => Param::Path(ParamPath::parse(name)),
        }
    }

    fn named(&self) -> Option<&'static Named> {
        NAMED.iter().find(|n| n.param == *self)
    }

    /// The name as a study writes it.
    pub fn name(&self) -> String {
        match self {
            Param::Path(p) => p.dotted(),
            named => named.named().map_or_else(String::new, |n| n.name.to_string()),
        }
    }

    /// Its column's description: a named parameter's words, else "Study parameter
    /// `name` (unit)".
    pub fn words(name: &str) -> String {
        match NAMED.iter().find(|n| n.name == name) {
            Some(n) => n.words.to_string(),
            None => crate::response::schema::Column::param_words(name),
        }
    }

    /// True for parameters whose values are words, not numbers.
    pub fn is_text(&self) -> bool {
        self.named().is_some_and(|n| n.text)
    }

    /// True for a model path rather than a named parameter.
    pub fn is_path(&self) -> bool {
        matches!(self, Param::Path(_))
    }

    pub(crate) fn is_irregularity(&self) -> bool {
        self.named().is_some_and(|n| n.irregularity)
    }

    /// How specifically this parameter sets the model parameter at `path`: the steps of
    /// `path` it names (a model path only itself, wholly), or `None` if it does not set it.
    pub fn sets(&self, path: &ParamPath) -> Option<usize> {
        match self {
            Param::Path(p) => (p == path).then_some(usize::MAX),
            named => named.named().and_then(|n| covers(n.sets, path)),
        }
    }
}

/// Checks one value for a parameter: its type, and for words, that vtb knows it.
pub fn check_value(param: &Param, value: &AxisValue) -> Result<(), String> {
    match (param, value) {
        (Param::Irregularity, AxisValue::Text(s)) => IrregularityKind::parse(s).map(|_| ()).ok_or_else(|| {
            format!(
                "unknown irregularity `{s}`, expected `smooth` or defects joined by `_and_`: one of {:?}",
                IrregularityKind::names()
            )
        }),
        (Param::Integrator, AxisValue::Text(s)) => integrator(s).map(|_| ()),
        (Param::VoidLayer, AxisValue::Text(s)) => match s.as_str() {
            "continuous" | "pads" => Ok(()),
            _ => Err(format!("unknown void layer `{s}`, expected `continuous` or `pads`")),
        },
        // A model path may hold a word (an optional choice such as `train.hslm`); whether
        // the word is one the model knows is said when the case is built.
        (Param::Path(_), AxisValue::Text(_)) => Ok(()),
        (p, AxisValue::Number(v)) if !p.is_text() => {
            if v.is_finite() {
                Ok(())
            } else {
                Err(format!("{v} is not a finite number"))
            }
        }
        (p, v) => Err(format!("{} value expected, got `{v}`", if p.is_text() { "a word" } else { "a number" })),
    }
}

/// Sets the field of `tree` at `path` (a number in the path indexes a list) to `value`:
/// a number into a numeric field ([`set_number`]), a word into a field of words or an
/// unset choice (`train.hslm`). The field must exist, so a mistyped path is an error.
pub fn set_path(tree: &mut Value, path: &ParamPath, value: &AxisValue) -> Result<(), String> {
    let node = walk(tree, path)?;
    match value {
        AxisValue::Number(v) => set_number(node, path, *v),
        AxisValue::Text(s) => match node {
            Value::String(_) | Value::Null => {
                *node = Value::String(s.clone());
                Ok(())
            }
            other => Err(format!("`{}` holds {other}, not a word: give it a number", path.dotted())),
        },
    }
}

/// The node of `tree` at `path`; why not, if there is none.
fn walk<'t>(tree: &'t mut Value, path: &ParamPath) -> Result<&'t mut Value, String> {
    let mut node = tree;
    let mut walked = vec![];
    for seg in &path.0 {
        let part = match seg {
            Seg::Key(k) => k.clone(),
            Seg::Index(i) => i.to_string(),
        };
        let next = match node {
            Value::Object(map) => {
                let known: Vec<String> = map.keys().cloned().collect();
                map.get_mut(&part).ok_or_else(|| {
                    let hint = crate::study::source::did_you_mean(&part, known.iter().map(String::as_str));
                    format!("no parameter `{part}` under `{}`{hint} (known: {})", walked.join("."), known.join(", "))
                })?
            }
            Value::Array(list) => {
                let len = list.len();
                let index = match seg {
                    Seg::Index(i) => Some(*i),
                    Seg::Key(_) => None,
                };
                index
                    .and_then(|i| list.get_mut(i))
                    .ok_or_else(|| format!("`{}` is a list of {len}: index it with 0..{len}", walked.join(".")))?
            }
            _ => return Err(format!("`{}` is a number, it has no field `{part}`", walked.join("."))),
        };
        walked.push(part);
        node = next;
    }
    Ok(node)
}

/// Sets a numeric field: a number, a count (whole numbers only) or a switch (0 or 1).
fn set_number(node: &mut Value, path: &ParamPath, v: f64) -> Result<(), String> {
    let path = path.dotted();
    match node {
        Value::Number(n) if n.is_u64() || n.is_i64() => {
            // A count (such as `train.count`): whole numbers only.
            if v.fract() != 0.0 || v < 0.0 {
                return Err(format!("`{path}` counts something: {v} is not a whole number >= 0"));
            }
            *node = Value::Number(serde_json::Number::from(v as u64));
            Ok(())
        }
        Value::Number(_) => {
            *node = serde_json::Number::from_f64(v).map(Value::Number).ok_or_else(|| format!("{v} is not finite"))?;
            Ok(())
        }
        Value::Bool(_) => {
            // A switch (such as `layout.spans.0.continuous_with_next`): 0 or 1.
            if v != 0.0 && v != 1.0 {
                return Err(format!("`{path}` is a switch: give 0 (no) or 1 (yes), not {v}"));
            }
            *node = Value::Bool(v == 1.0);
            Ok(())
        }
        Value::Null => Err(format!("`{path}` is not set in the base model (set it in [base] first)")),
        other => Err(format!("`{path}` is not a number (it holds {other})")),
    }
}

/// Why assignments cannot make a case, and the study keys that are to blame (the first
/// one is pointed at).
#[derive(Debug, Clone, PartialEq)]
pub struct ApplyError {
    pub message: String,
    pub keys: Vec<String>,
}

impl From<String> for ApplyError {
    fn from(message: String) -> Self {
        Self { message, keys: vec![] }
    }
}

/// Applies the assignments, in order, to a copy of `base`. A parameter the case does not
/// use (a dip depth without a dip, both `speed_ms` and `speed_kmh`) is an error, not a
/// silent no-op.
pub fn apply(base: &Case, assignments: &[(Param, AxisValue)]) -> Result<Case, ApplyError> {
    let mut tree = serde_json::to_value(base).map_err(|e| e.to_string())?;
    for (p, v) in assignments {
        if let Param::Path(path) = p {
            set_path(&mut tree, path, v)?;
        }
    }
    if assignments.iter().any(|(p, _)| *p == Param::SpeedMs) && assignments.iter().any(|(p, _)| *p == Param::SpeedKmh) {
        return Err(ApplyError {
            message: "both `speed_ms` and `speed_kmh` set the speed of this case; one would be ignored: keep one"
                .into(),
            keys: vec!["speed_kmh".into(), "speed_ms".into()],
        });
    }
    // A word the model does not know (`train.hslm = "A11"`) is refused here, by the
    // words the case sets.
    let mut case: Case = serde_json::from_value(tree).map_err(|e| ApplyError {
        message: super::explain_untagged(
            &e.to_string(),
            assignments.iter().find_map(|(p, v)| match v {
                AxisValue::Text(t) if p.is_path() => Some(t.as_str()),
                _ => None,
            }),
        ),
        keys: assignments
            .iter()
            .filter(|(p, v)| p.is_path() && matches!(v, AxisValue::Text(_)))
            .map(|(p, _)| p.name())
            .collect(),
    })?;
    for (p, v) in assignments {
        match (p, v) {
            (Param::SpeedMs, AxisValue::Number(x)) => case.run.speed_m_per_s = *x,
            (Param::SpeedKmh, AxisValue::Number(x)) => case.run.speed_m_per_s = *x / 3.6,
            (Param::Integrator, AxisValue::Text(name)) => {
                case.run.integrator = integrator(name).map_err(ApplyError::from)?
            }
            _ => {}
        }
    }
    if assignments.iter().any(|(p, _)| p.is_irregularity()) {
        case.irregularities = irregularities(&case, assignments)?;
    }
    if let Some((_, v)) = assignments.iter().rev().find(|(p, _)| *p == Param::Sample) {
        let AxisValue::Number(n) = v else { return Err("`sample` is a whole number".to_string().into()) };
        if !(n.fract() == 0.0 && *n >= 0.0 && *n < 1e15) {
            return Err(ApplyError {
                message: format!("`sample` = {n} is not a whole number >= 0"),
                keys: vec!["sample".into()],
            });
        }
        match case.irregularities.random.as_mut() {
            Some(r) => r.sample = *n as u64,
            None => {
                return Err(ApplyError {
                    message: "`sample` is set, but this case has no random profile (irregularity random, \
                              random_and_dip, ...): the value would be ignored"
                        .into(),
                    keys: vec!["sample".into()],
                });
            }
        }
    }
    refuse_unused(&case, assignments)?;
    Ok(case)
}

/// A parameter the built `case` does not use ([`crate::model::unused`]) is an error: an
/// axis over it would give identical rows.
fn refuse_unused(case: &Case, assignments: &[(Param, AxisValue)]) -> Result<(), ApplyError> {
    use crate::model::unused::{moving_forces_ignore_the_profile, unused_by, wheels_ride_the_profile};
    for (p, _) in assignments {
        if let Param::Path(path) = p
            && let Some(why) = unused_by(case, path)
        {
            return Err(ApplyError {
                message: format!("`{}` is set, but this case does not use it: {why}", p.name()),
                keys: vec![p.name()],
            });
        }
    }
    let profile = case.irregularities.random.is_some() || !case.irregularities.dips.is_empty();
    if profile && !wheels_ride_the_profile(case) {
        let keys: Vec<String> = assignments
            .iter()
            .filter(|(p, _)| p.is_irregularity() || *p == Param::Sample)
            .map(|(p, _)| p.name())
            .collect();
        if !keys.is_empty() {
            return Err(ApplyError {
                message: format!(
                    "`{}` is set, but this case does not use it: {}",
                    keys[0],
                    moving_forces_ignore_the_profile()
                ),
                keys,
            });
        }
    }
    Ok(())
}

/// An integrator by name: `average_acceleration`, `damped_newmark` (γ = 0.55),
/// `wilson_theta` (θ = 1.4), `generalized_alpha` (ρ∞ = 0.8).
fn integrator(name: &str) -> Result<Integrator, String> {
    match name {
        "average_acceleration" => Ok(Integrator::AverageAcceleration),
        "damped_newmark" => Ok(Integrator::DampedNewmark { gamma: 0.55 }),
        "wilson_theta" => Ok(Integrator::WilsonTheta { theta: 1.4 }),
        "generalized_alpha" => Ok(Integrator::GeneralizedAlpha { rho_inf: crate::model::settings::DEFAULT_RHO_INF }),
        other => Err(format!(
            "unknown integrator `{other}`, expected average_acceleration, damped_newmark, wilson_theta or \
             generalized_alpha"
        )),
    }
}

fn irregularities(case: &Case, assignments: &[(Param, AxisValue)]) -> Result<Irregularities, ApplyError> {
    let number = |want: &Param| {
        assignments.iter().rev().find_map(|(p, v)| match v {
            AxisValue::Number(x) if p == want => Some(*x),
            _ => None,
        })
    };
    let text = |want: &Param| {
        assignments.iter().rev().find_map(|(p, v)| match v {
            AxisValue::Text(s) if p == want => Some(s.clone()),
            _ => None,
        })
    };
    let kind = text(&Param::Irregularity)
        .map(|s| IrregularityKind::parse(&s).ok_or_else(|| format!("unknown irregularity `{s}`")))
        .transpose()?
        .ok_or_else(|| ApplyError {
            message: "dip and void parameters need an `irregularity` (dip, void or dip_and_void)".into(),
            keys: assignments.iter().filter(|(p, _)| p.is_irregularity()).map(|(p, _)| p.name()).collect(),
        })?;
    let unused = |which: &[Param], has: bool, what: &str| -> Result<(), ApplyError> {
        match assignments.iter().find(|(p, _)| which.contains(p)) {
            Some((p, _)) if !has => Err(ApplyError {
                message: format!(
                    "`{}` is set, but this case's irregularity `{}` has no {what}: the value would be ignored \
                     (use an irregularity with a {what}, or do not set it for this case)",
                    p.name(),
                    kind.name()
                ),
                keys: vec![p.name()],
            }),
            _ => Ok(()),
        }
    };
    unused(&[Param::DipDepthMm, Param::DipLengthM, Param::DipCentreM], kind.has_dip(), "dip")?;
    unused(&[Param::VoidStartM, Param::VoidLengthM, Param::VoidLayer], kind.has_void(), "void")?;
    let here = case.rail_point_m();
    let void = kind.has_void().then(|| SupportVoid {
        start_m: number(&Param::VoidStartM).unwrap_or(here),
        length_m: number(&Param::VoidLengthM).unwrap_or(0.2),
        layer: match text(&Param::VoidLayer).as_deref() {
            Some("pads") => SupportLayer::Pads,
            _ => SupportLayer::Continuous,
        },
    });
    let dip = kind.has_dip().then(|| CosineDip {
        depth_m: number(&Param::DipDepthMm).unwrap_or(1.0) * 1e-3,
        length_m: number(&Param::DipLengthM).unwrap_or(1.0),
        centre_m: number(&Param::DipCentreM).unwrap_or(void.map_or(here, |v| v.start_m)),
    });
    // The random part: the case's own (a study's `[random]` table, or `[base]`); a random
    // irregularity without a spectrum is refused, not run on a default one.
    let random = match (kind.has_random(), &case.irregularities.random) {
        (false, _) => None,
        (true, Some(r)) => Some(r.clone()),
        (true, None) => {
            return Err(ApplyError {
                message: format!(
                    "irregularity `{}` needs a random profile, and the study gives none: add a `[random]` table \
                     with its spectrum, e.g. `[random]` `spectrum = \"german_low\"` `samples = 59`",
                    kind.name()
                ),
                keys: vec![Param::Irregularity.name()],
            });
        }
    };
    Ok(Irregularities { dips: dip.into_iter().collect(), voids: void.into_iter().collect(), random })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::preset::{IrregularityKind, paper_case};

    #[test]
    fn paths_set_numbers_and_refuse_unknown_fields() {
        let base = paper_case(IrregularityKind::SMOOTH);
        let c = apply(&base, &[(Param::parse("layout.spans.0.damping_ratio"), AxisValue::Number(0.01))]).unwrap();
        assert_eq!(c.layout.spans[0].damping(), 0.01);
        let err =
            apply(&base, &[(Param::parse("vehicle.car_body_mas_kg"), AxisValue::Number(1.0))]).unwrap_err().message;
        assert!(
            err.contains("no parameter `car_body_mas_kg` under `vehicle`") && err.contains("car_body_mass_kg"),
            "{err}"
        );
        let err =
            apply(&base, &[(Param::parse("layout.spans.3.length_m"), AxisValue::Number(1.0))]).unwrap_err().message;
        assert!(err.contains("list of 1"), "{err}");
    }

    #[test]
    fn counts_take_whole_numbers_only() {
        let base = paper_case(IrregularityKind::SMOOTH);
        let c = apply(&base, &[(Param::parse("train.count"), AxisValue::Number(3.0))]).unwrap();
        assert_eq!(c.train.count, 3);
        let err = apply(&base, &[(Param::parse("train.count"), AxisValue::Number(2.5))]).unwrap_err().message;
        assert!(err.contains("not a whole number"), "{err}");
        let c = apply(&base, &[(Param::Integrator, AxisValue::Text("wilson_theta".into()))]).unwrap();
        assert_eq!(c.run.integrator, Integrator::WilsonTheta { theta: 1.4 });
    }

    #[test]
    fn kmh_and_ms_give_the_same_case() {
        let base = paper_case(IrregularityKind::SMOOTH);
        let a = apply(&base, &[(Param::SpeedKmh, AxisValue::Number(72.0))]).unwrap();
        let b = apply(&base, &[(Param::SpeedMs, AxisValue::Number(20.0))]).unwrap();
        assert_eq!(a, b);
    }

    #[test]
    fn paper_types_from_words() {
        let base = paper_case(IrregularityKind::SMOOTH);
        for kind in IrregularityKind::PAPER_TYPES {
            let word = kind.name();
            let c = apply(&base, &[(Param::Irregularity, AxisValue::Text(word.to_string()))]).unwrap();
            assert_eq!(c.irregularities, crate::model::preset::paper_irregularities(kind), "{word}");
        }
    }
}
