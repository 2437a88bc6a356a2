//! `manifest.json`: how a table was made. Written by `vtb run` and `vtb merge`, read by
//! `vtb merge` (which shards belong together) and `vtb plot` (the study's bounds).

use serde::{Deserialize, Serialize};

/// The manifest of an output folder. Fields in alphabetical order, as they are written.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Manifest {
    /// Cases outside a bound, or whose bounded value is missing.
    pub bound_violations: usize,
    /// The bending modes of the beam under the bridge point up to the EN 1990 A2 cut-off, `[f Hz, damping
    /// ratio]` each, when every case has the same beam and damping.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub bridge_modes_in_band: Option<Vec<[f64; 2]>>,
    /// The first and third bending frequencies of the beam under the bridge point (Hz),
    /// when every case has the same; else each row has them.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub bridge_n0_hz: Option<f64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub bridge_n3_hz: Option<f64>,
    /// The study indices of the cases in this table (a run; a merge holds them all).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub case_indices: Option<Vec<usize>>,
    /// Rows of this table.
    pub cases: usize,
    /// Cases in which a wheel's contact force went below zero.
    pub contact_loss_cases: usize,
    pub failed: usize,
    pub initial_state: String,
    /// The shard folders a merged table was made from.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub merged_from: Option<Vec<MergedPart>>,
    /// The peak windows, in words.
    pub peak_window: String,
    /// Cases of a resumed run taken from the records of an earlier one.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub resumed_cases: Option<usize>,
    /// `I/N` for shard I of N.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub shard: Option<String>,
    pub solver_time_s: f64,
    pub started_unix_s: u64,
    /// The study file as read.
    pub study: String,
    /// Cases of the whole study.
    pub study_cases: usize,
    pub study_file: String,
    /// `study::fingerprint::study_fingerprint` of the expanded study.
    pub study_fingerprint: String,
    pub threads: usize,
    pub vtb_version: String,
    pub wall_time_s: f64,
}

/// One shard folder of a merged table.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct MergedPart {
    pub cases: usize,
    pub dir: String,
    pub shard: Option<String>,
}

impl Manifest {
    /// The manifest as written: pretty JSON.
    pub fn to_json(&self) -> String {
        serde_json::to_string_pretty(self).expect("a manifest is plain data")
    }

    /// The bounds of the study the table was made from.
    pub fn bounds(&self) -> Result<Vec<crate::study::Bound>, toml::de::Error> {
        toml::from_str::<crate::study::StudyFile>(&self.study).map(|f| f.bounds)
    }
}

#[cfg(test)]
mod tests {
    use super::{Manifest, MergedPart};

    fn manifest() -> Manifest {
        Manifest {
            bound_violations: 1,
            bridge_n0_hz: Some(4.6),
            bridge_n3_hz: Some(41.4),
            bridge_modes_in_band: Some(vec![[4.6, 0.02], [18.4, 0.0125], [41.4, 0.02]]),
            case_indices: Some(vec![0, 2]),
            cases: 2,
            contact_loss_cases: 0,
            failed: 0,
            initial_state: "Each case starts from rest.".into(),
            merged_from: Some(vec![MergedPart { cases: 2, dir: "a/shard-0-of-2".into(), shard: Some("0/2".into()) }]),
            peak_window: "the whole run".into(),
            resumed_cases: Some(1),
            shard: Some("0/2".into()),
            solver_time_s: 0.1 + 0.2,
            started_unix_s: 1_766_000_000,
            study: "name = \"s\"\n[[bound]]\ncolumn = \"rail_acc_ms2\"\nmax = 1.5\n".into(),
            study_cases: 4,
            study_file: "studies/s.toml".into(),
            study_fingerprint: "0123456789abcdef".into(),
            threads: 2,
            vtb_version: "0.2.0".into(),
            wall_time_s: 1.0 / 3.0,
        }
    }

    #[test]
    fn a_manifest_reads_back_as_written() {
        let m = manifest();
        let back: Manifest = serde_json::from_str(&m.to_json()).unwrap();
        assert_eq!(back, m);
        // Floats bit for bit, so wall and solver times add up the same after a merge.
        assert_eq!(back.solver_time_s.to_bits(), (0.1f64 + 0.2).to_bits());
        assert_eq!(back.bounds().unwrap()[0].max, Some(1.5));
        // The keys stand in alphabetical order in the file, as a reader scanning it expects.
        let text = m.to_json();
        let keys: Vec<&str> = text.lines().filter_map(|l| l.strip_prefix("  \"")?.split('"').next()).collect();
        let mut sorted = keys.clone();
        sorted.sort();
        assert_eq!(keys.len(), 22, "{text}");
        assert_eq!(keys, sorted);
    }

    #[test]
    fn optional_entries_are_left_out_and_required_ones_refused_when_missing() {
        let m = Manifest {
            bridge_n0_hz: None,
            bridge_n3_hz: None,
            bridge_modes_in_band: None,
            case_indices: None,
            merged_from: None,
            resumed_cases: None,
            shard: None,
            ..manifest()
        };
        let text = m.to_json();
        assert!(!text.contains("merged_from") && !text.contains("\"shard\""), "{text}");
        assert_eq!(serde_json::from_str::<Manifest>(&text).unwrap(), m);
        let err = serde_json::from_str::<Manifest>(&text.replace("\"study_fingerprint\"", "\"x\"")).unwrap_err();
        assert!(err.to_string().contains("study_fingerprint"), "{err}");
    }
}
