//! The fixed keys of the study format, checked with the nearest known key for a typo,
//! and the list of problems found, each located in the file.

use super::Problem;
use super::source::{SourceMap, Step, did_you_mean};

/// The problems found so far, located through the source map.
pub(super) struct Report<'m, 'a> {
    pub(super) map: &'m SourceMap<'a>,
    pub(super) problems: Vec<Problem>,
}

impl Report<'_, '_> {
    /// A problem with the key at `path`.
    pub(super) fn key(&mut self, path: &[Step], key: &str, message: impl Into<String>) {
        let at = self.map.key_position(path);
        self.problems.push(Problem { at, key: Some(key.to_string()), message: message.into() });
    }

    /// A problem with the value at `path`.
    pub(super) fn value(&mut self, path: &[Step], key: &str, message: impl Into<String>) {
        let at = self.map.value_position(path);
        self.problems.push(Problem { at, key: Some(key.to_string()), message: message.into() });
    }

    /// The problems in the order of the file (unlocated ones last), each once.
    pub(super) fn finish(mut self) -> Vec<Problem> {
        self.problems.sort_by_key(|p| p.at.map_or((usize::MAX, usize::MAX), |a| (a.line, a.column)));
        self.problems.dedup();
        self.problems
    }
}

const TOP_KEYS: [&str; 8] = ["name", "description", "allow_unphysical", "base", "case", "axis", "bound", "random"];

const AXIS_KEYS: [&str; 4] = ["name", "values", "range", "en1991"];

const RANGE_KEYS: [&str; 3] = ["start", "stop", "step"];

const BOUND_KEYS: [&str; 6] = ["column", "max", "min", "max_change", "clause", "statistic"];

/// Unknown keys in the fixed parts of the format, with the nearest known key.
pub(super) fn check_structure(report: &mut Report) {
    use toml::de::DeValue;
    let root = report.map.root();
    let mut found = vec![];
    for (k, _) in root.iter() {
        if !TOP_KEYS.contains(&k.get_ref().as_ref()) {
            found.push((vec![Step::Key(k.get_ref())], k.get_ref().to_string(), &TOP_KEYS[..], "a study"));
        }
    }
    for (section, keys, what) in [("axis", &AXIS_KEYS[..], "an [[axis]]"), ("bound", &BOUND_KEYS[..], "a [[bound]]")] {
        let Some(DeValue::Array(items)) = root.get(section).map(|v| v.get_ref()) else { continue };
        for (i, item) in items.iter().enumerate() {
            let DeValue::Table(t) = item.get_ref() else { continue };
            for (k, v) in t.iter() {
                let key = k.get_ref();
                if !keys.contains(&key.as_ref()) {
                    found.push((vec![Step::Key(section), Step::Index(i), Step::Key(key)], key.to_string(), keys, what));
                }
                if section == "axis"
                    && key == "range"
                    && let DeValue::Table(r) = v.get_ref()
                {
                    for (rk, _) in r.iter() {
                        let rkey = rk.get_ref();
                        if !RANGE_KEYS.contains(&rkey.as_ref()) {
                            found.push((
                                vec![Step::Key(section), Step::Index(i), Step::Key("range"), Step::Key(rkey)],
                                rkey.to_string(),
                                &RANGE_KEYS[..],
                                "a range",
                            ));
                        }
                    }
                }
            }
        }
    }
    let found: Vec<_> = found.into_iter().map(|(p, k, keys, what)| (p, k, keys.to_vec(), what)).collect();
    for (path, key, keys, what) in &found {
        let hint = did_you_mean(key, keys.iter().copied());
        report.key(path, key, format!("{what} has no key `{key}`{hint} (keys: {})", keys.join(", ")));
    }
}
