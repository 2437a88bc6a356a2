//! The record of finished cases of a study run, kept while it runs so that an
//! interrupted run (Ctrl-C, SIGTERM from a scheduler, SIGKILL, a crash) loses nothing.
//!
//! Each run appends to a part file of its own, `OUT/progress/part-<time>-<pid>.jsonl`,
//! one JSON line per finished case, written in one `write` call as the case ends and
//! synced to disk at most every [`SYNC_INTERVAL`]. A line cut short by a kill does not
//! parse and is ignored when read back, so its case simply runs again. `--resume` reads
//! every part file of the folder; the folder is removed once the full table is written.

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

/// What the part files of `out` hold, by case fingerprint (the last record of a case
/// wins), and how many lines could not be read (cut short by a kill).
pub fn read_records(out: &Path) -> std::io::Result<(HashMap<String, Record>, usize)> {
    let dir = progress_dir(out);
    let mut records = HashMap::new();
    let mut torn = 0;
    let Ok(entries) = std::fs::read_dir(&dir) else { return Ok((records, 0)) };
    let mut parts: Vec<PathBuf> = entries
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.extension().is_some_and(|e| e == "jsonl"))
        .collect();
    parts.sort();
    for part in parts {
        let text = std::fs::read(&part)?;
        for line in text.split(|&b| b == b'\n').filter(|l| !l.is_empty()) {
            match serde_json::from_slice::<Record>(line) {
                Ok(r) => {
                    records.insert(r.fingerprint.clone(), r);
                }
                Err(_) => torn += 1,
            }
        }
    }
    Ok((records, torn))
}

/// Removes the part files of `out` (after the full table is written).
pub fn clear(out: &Path) -> std::io::Result<()> {
    match std::fs::remove_dir_all(progress_dir(out)) {
        Err(e) if e.kind() != std::io::ErrorKind::NotFound => Err(e),
        _ => Ok(()),
    }
}

impl Record {
    /// The record of `case`'s `outcome`.
    pub fn of(case: &StudyCase, outcome: &CaseOutcome) -> Self {
        let (peaks, error) = match &outcome.result {
            Ok(p) => (Some(p.clone()), None),
            Err(e) => (None, Some(e.clone())),
        };
        Self {
            case_index: case.index,
            case: case.name.clone(),
            fingerprint: case_fingerprint(case),
            solve_s: outcome.solve_s,
            peaks,
            error,
        }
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
