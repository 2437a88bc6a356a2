//! The plausible range of every physical input, by the unit its name ends with (or by
//! the name itself where a quantity has a narrower range of its own). A study value
//! outside its range is refused before any case runs, with the range in the message;
//! `allow_unphysical = true` at the top of a study file lifts the limits for research
//! use. The limits are wide on purpose: they catch a typed exponent (a 1e300 kN axle, a
//! 1e299 mm dip), not an unusual design.

/// One quantity's plausible range.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Range {
    /// The field name it applies to, or the unit suffix (`_kg`) it applies to.
    pub name: &'static str,
    /// Whether `name` is a whole field name (else a suffix).
    pub whole: bool,
    pub min: f64,
    pub max: f64,
    /// What it is, for the message and the README's table.
    pub what: &'static str,
}

const fn field(name: &'static str, min: f64, max: f64, what: &'static str) -> Range {
    Range { name, whole: true, min, max, what }
}

const fn suffix(name: &'static str, min: f64, max: f64, what: &'static str) -> Range {
    Range { name, whole: false, min, max, what }
}

/// Every range, the whole names first (they are narrower than their unit's).
pub const RANGES: &[Range] = &[
    field("load_kn", 0.0, 1000.0, "an axle load (kN): heavy haul is about 350 kN"),
    field("hertz_constant_m_per_n_2_3", 1e-9, 1e-6, "Hertz's constant G (m/N^(2/3)): about 4.5e-8 for a 0.45 m wheel"),
    field("depth_m", 0.0, 0.1, "a dip's depth (m): track defects are millimetres to centimetres"),
    field("dip_depth_mm", 0.0, 100.0, "a dip's depth (mm)"),
    field("wheel_radius_m", 0.1, 1.5, "a wheel's radius (m)"),
    field("damping_ratio", 0.0, 0.5, "a damping ratio (fraction of critical)"),
    field("acceleration_m_per_s2", -10.0, 10.0, "the train's acceleration (m/s²): braking is about -1.5"),
    suffix("_kg_m2", 0.1, 1e8, "a rotational inertia (kg m²)"),
    suffix("_kg_per_m", 1e-12, 1e6, "a mass per length (kg/m)"),
    suffix("_kg", 1.0, 1e6, "a mass (kg)"),
    suffix("_ns_per_m2", 0.0, 1e11, "a damping per length (N s/m²)"),
    suffix("_ns_per_m", 0.0, 1e10, "a damping coefficient (N s/m)"),
    suffix("_n_per_m2", 1e3, 1e14, "a stiffness per length (N/m²)"),
    suffix("_n_per_m", 1e2, 1e14, "a stiffness (N/m)"),
    suffix("_pa", 1e6, 1e13, "a Young's modulus (Pa): timber is about 1e10, steel 2.1e11"),
    suffix("_m4", 1e-10, 1e4, "a second moment of area (m⁴)"),
    suffix("_mm", -1000.0, 1000.0, "a length in millimetres"),
    suffix("_m", -1e5, 1e5, "a length or position (m)"),
];

/// The range of the parameter named `name` (the last key of its path), if it has one.
pub fn range_of(name: &str) -> Option<&'static Range> {
    RANGES.iter().find(|r| if r.whole { r.name == name } else { name.ends_with(r.name) })
}

/// Why `value` of the parameter named `name` is implausible, if it is.
pub fn implausible(name: &str, value: f64) -> Option<String> {
    let r = range_of(name)?;
    // A sign the model itself refuses (a negative mass, a zero stiffness) is left to its
    // own check, which names the rule ("must be > 0").
    if value <= 0.0 && r.min >= 0.0 {
        return None;
    }
    (value < r.min || value > r.max).then(|| {
        format!(
            "{} is outside the plausible range of {} [{}, {}]; set `allow_unphysical = true` at the top of the \
             study file to run it anyway",
            super::error::readable(value),
            r.what,
            super::error::readable(r.min),
            super::error::readable(r.max)
        )
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Every number of the paper's preset is inside its range (the limits refuse typos,
    /// not the paper).
    #[test]
    fn the_preset_is_plausible_and_typed_exponents_are_not() {
        fn walk(v: &serde_json::Value, name: &str, out: &mut Vec<String>) {
            match v {
                serde_json::Value::Object(m) => m.iter().for_each(|(k, x)| walk(x, k, out)),
                serde_json::Value::Array(a) => a.iter().for_each(|x| walk(x, name, out)),
                serde_json::Value::Number(n) => {
                    if let Some(why) = implausible(name, n.as_f64().unwrap_or(f64::NAN)) {
                        out.push(format!("{name}: {why}"));
                    }
                }
                _ => {}
            }
        }
        let paper = crate::model::preset::paper_case(crate::model::preset::IrregularityKind::DIP_AND_VOID);
        let mut out = vec![];
        walk(&serde_json::to_value(&paper).unwrap(), "", &mut out);
        assert!(out.is_empty(), "{out:?}");
        assert!(implausible("load_kn", 1e300).is_some());
        assert!(implausible("dip_depth_mm", 1e299).is_some());
        assert!(implausible("car_body_mass_kg", 4.0e4).is_none());
        assert!(implausible("car_body_mass_kg", 1e-3).is_some());
        assert!(implausible("car_body_mass_kg", -1.0).is_none(), "a sign is the model's own check");
        assert_eq!(range_of("stiffness_n_per_m2").unwrap().name, "_n_per_m2", "the longest suffix wins");
        assert_eq!(range_of("second_moment_m4").unwrap().name, "_m4");
    }
}

#[cfg(test)]
mod documented {
    /// TEST GOAL: the README's table of ranges is this table: every entry's name and
    /// limits appear in one row of it.
    #[test]
    fn the_readme_shows_every_range() {
        let readme = include_str!("../../README.md");
        for r in super::RANGES {
            let row = readme.lines().find(|l| l.starts_with(&format!("| `{}` |", r.name)));
            let row = row.unwrap_or_else(|| panic!("README has no row for `{}`", r.name));
            let cells: Vec<&str> = row.split('|').map(str::trim).collect();
            let limits: Vec<f64> = cells[2].split(" to ").filter_map(|x| x.trim().parse().ok()).collect();
            assert_eq!(limits, [r.min, r.max], "README row {row:?}");
        }
    }
}
