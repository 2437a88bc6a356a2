//! The record of finished cases of a study run, kept while it runs so that an
//! interrupted run (Ctrl-C, SIGTERM from a scheduler, SIGKILL, a crash) loses nothing.
//!
//! Each run appends to a part file of its own, `OUT/progress/part-<time>-<pid>.jsonl`,
//! one JSON line per finished case, written in one `write` call as the case ends and
//! synced to disk at most every [`SYNC_INTERVAL`]. A line cut short by a kill does not
//! parse and is ignored when read back, so its case simply runs again; so is a line that
//! parses but fails its checksum. `--resume` reads every part file of the folder, and the
//! records a finished run leaves beside its table; the part files are removed once the
//! full table is written.

use super::StudyCase;
use super::fingerprint::case_fingerprint;
use super::runner::CaseOutcome;
use crate::output::CasePeaks;
use serde::{Deserialize, Serialize};
use std::collections::HashMap;
use std::fs::{File, OpenOptions};
use std::io::Write;
use std::path::{Path, PathBuf};
use std::sync::Mutex;
use std::time::{Duration, Instant};

/// Longest time a finished case may sit in the page cache before it is synced.
pub const SYNC_INTERVAL: Duration = Duration::from_secs(2);

/// One finished case as recorded.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct Record {
    pub case_index: usize,
    pub case: String,
    /// [`case_fingerprint`] of the case's model: a record is reused only for the same model.
    pub fingerprint: String,
    pub solve_s: f64,
    pub peaks: Option<CasePeaks>,
    pub error: Option<String>,
    /// FNV-1a of the record's JSON without this field: a record edited by hand (or
    /// damaged in a way that still parses) fails it and its case is computed again.
    #[serde(default)]
    pub checksum: Option<String>,
}

/// The part file this run appends to.
pub struct Journal {
    path: PathBuf,
    file: Mutex<(File, Instant)>,
}

/// The folder of part files inside an output folder.
pub fn progress_dir(out: &Path) -> PathBuf {
    out.join("progress")
}

impl Journal {
    /// Opens a new part file in `OUT/progress/`.
    pub fn create(out: &Path) -> std::io::Result<Self> {
        let dir = progress_dir(out);
        std::fs::create_dir_all(&dir)?;
        let stamp = std::time::SystemTime::now().duration_since(std::time::UNIX_EPOCH).map_or(0, |d| d.as_millis());
        let path = dir.join(format!("part-{stamp}-{}.jsonl", std::process::id()));
        let file = OpenOptions::new().create_new(true).append(true).open(&path)?;
        Ok(Self { path, file: Mutex::new((file, Instant::now())) })
    }

    pub fn path(&self) -> &Path {
        &self.path
    }

    /// Appends the outcome of `case` as one line.
    pub fn record(&self, case: &StudyCase, outcome: &CaseOutcome) -> std::io::Result<()> {
        let mut line = serde_json::to_vec(&Record::of(case, outcome)).map_err(std::io::Error::other)?;
        line.push(b'\n');
        let mut guard = self.file.lock().unwrap_or_else(|poisoned| poisoned.into_inner());
        let (file, synced) = &mut *guard;
        file.write_all(&line)?;
        if synced.elapsed() >= SYNC_INTERVAL {
            file.sync_data()?;
            *synced = Instant::now();
        }
        Ok(())
    }

    /// Syncs what was written.
    pub fn sync(&self) -> std::io::Result<()> {
        let guard = self.file.lock().unwrap_or_else(|poisoned| poisoned.into_inner());
        guard.0.sync_data()
    }
}

/// Whether `path` is a part file this program writes (`part-<time>-<pid>.jsonl`).
fn is_part_file(path: &Path) -> bool {
    path.file_name().and_then(|n| n.to_str()).is_some_and(|n| n.starts_with("part-") && n.ends_with(".jsonl"))
}

/// What the part files of `out` and the record file of a finished run (`finished`, if
/// given and present) hold, by case fingerprint (the last record of a case wins), and
/// how many lines could not be used: cut short by a kill, or failing their checksum.
pub fn read_records(out: &Path, finished: Option<&Path>) -> std::io::Result<(HashMap<String, Record>, usize)> {
    let mut records = HashMap::new();
    let mut unusable = 0;
    let mut files: Vec<PathBuf> = finished.filter(|f| f.exists()).map(Path::to_path_buf).into_iter().collect();
    if let Ok(entries) = std::fs::read_dir(progress_dir(out)) {
        let mut parts: Vec<PathBuf> =
            entries.filter_map(|e| e.ok().map(|e| e.path())).filter(|p| is_part_file(p)).collect();
        parts.sort();
        files.extend(parts);
    }
    for file in files {
        let text = std::fs::read(&file)?;
        for line in text.split(|&b| b == b'\n').filter(|l| !l.is_empty()) {
            match serde_json::from_slice::<Record>(line) {
                Ok(r) if r.verified() => {
                    records.insert(r.fingerprint.clone(), r);
                }
                _ => unusable += 1,
            }
        }
    }
    Ok((records, unusable))
}

/// Removes the part files of `out` (after the full table is written), and the folder if
/// that leaves it empty; files this program did not write stay.
pub fn clear(out: &Path) -> std::io::Result<()> {
    let dir = progress_dir(out);
    let entries = match std::fs::read_dir(&dir) {
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => return Ok(()),
        other => other?,
    };
    for entry in entries {
        let path = entry?.path();
        if is_part_file(&path) {
            std::fs::remove_file(&path)?;
        }
    }
    match std::fs::remove_dir(&dir) {
        // Not empty: somebody else's files are in it.
        Err(e) if e.kind() == std::io::ErrorKind::DirectoryNotEmpty => Ok(()),
        other => other,
    }
}

impl Record {
    /// The record of `case`'s `outcome`.
    pub fn of(case: &StudyCase, outcome: &CaseOutcome) -> Self {
        let (peaks, error) = match &outcome.result {
            Ok(p) => (Some(p.clone()), None),
            Err(e) => (None, Some(e.clone())),
        };
        let mut record = Self {
            case_index: case.index,
            case: case.name.clone(),
            fingerprint: case_fingerprint(case),
            solve_s: outcome.solve_s,
            peaks,
            error,
            checksum: None,
        };
        record.checksum = Some(record.content_checksum());
        record
    }

    /// FNV-1a of the record's JSON with no checksum in it.
    fn content_checksum(&self) -> String {
        let bare = Self { checksum: None, ..self.clone() };
        let bytes = serde_json::to_vec(&bare).unwrap_or_default();
        format!("{:016x}", super::fingerprint::fnv1a(&bytes))
    }

    /// Whether the record carries the checksum of its content.
    pub fn verified(&self) -> bool {
        self.checksum.as_deref() == Some(self.content_checksum().as_str())
    }

    /// The outcome this record stands for.
    pub fn outcome(&self, index: usize) -> CaseOutcome {
        let result = match (&self.peaks, &self.error) {
            (Some(p), _) => Ok(p.clone()),
            (None, Some(e)) => Err(e.clone()),
            (None, None) => Err("recorded without peaks or error".into()),
        };
        CaseOutcome { index, result, solve_s: self.solve_s }
    }
}
