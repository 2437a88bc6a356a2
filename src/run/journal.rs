//! The record of finished cases of a study run, kept while it runs so that an
//! interrupted run (Ctrl-C, SIGTERM from a scheduler, SIGKILL, a crash) loses nothing.
//!
//! Each run appends to a part file of its own, `OUT/progress/part-<time>-<pid>.jsonl`
//! ([`StudyFolder::progress_dir`]),
//! one JSON line per finished case, written in one `write` call as the case ends and
//! synced to disk at most every [`SYNC_INTERVAL`]. A line cut short by a kill does not
//! parse and is ignored when read back, so its case simply runs again; so is a line that
//! parses but fails its checksum. `--resume` reads every part file of the folder, and the
//! records a finished run leaves beside its table; the part files are removed once the
//! full table is written.

use crate::report::{CaseRecord, StudyFolder};
use crate::response::CaseOutcome;
use crate::study::StudyCase;
use std::collections::HashMap;
use std::fs::{File, OpenOptions};
use std::io::Write;
use std::path::{Path, PathBuf};
use std::sync::Mutex;
use std::time::{Duration, Instant};

/// A case's line in the part file: 16 bytes (a study has at most 100,000 cases and a
/// line is a few KB).
#[derive(Debug, Clone, Copy)]
struct LineAt {
    case_index: u32,
    length: u32,
    offset: u64,
}

/// Longest time a finished case may sit in the page cache before it is synced.
pub const SYNC_INTERVAL: Duration = Duration::from_secs(2);

/// The part file this run appends to.
pub struct Journal {
    path: PathBuf,
    file: Mutex<PartFile>,
}

/// The open part file, when it was last synced, and where each case's line is in it.
struct PartFile {
    file: File,
    synced: Instant,
    /// Where each line written whole is, in writing order.
    lines: Vec<LineAt>,
    /// The lines that could not be written (a full disk), by case index: kept here so
    /// that the finished run's `outcomes.jsonl` still has every case.
    unwritten: Vec<(usize, Vec<u8>)>,
}

impl Journal {
    /// Opens a new part file in the folder's `progress/`.
    pub fn create(folder: &StudyFolder) -> std::io::Result<Self> {
        let dir = folder.progress_dir();
        std::fs::create_dir_all(&dir)?;
        let stamp = std::time::SystemTime::now().duration_since(std::time::UNIX_EPOCH).map_or(0, |d| d.as_millis());
        let path = dir.join(format!("part-{stamp}-{}.jsonl", std::process::id()));
        let file = OpenOptions::new().create_new(true).append(true).open(&path)?;
        Ok(Self { path, file: Mutex::new(PartFile { file, synced: Instant::now(), lines: vec![], unwritten: vec![] }) })
    }

    pub fn path(&self) -> &Path {
        &self.path
    }

    /// Appends the outcome of `case` as one line.
    pub fn record(&self, case: &StudyCase, outcome: &CaseOutcome) -> std::io::Result<()> {
        let mut line = serde_json::to_vec(&CaseRecord::of(case, outcome)).map_err(std::io::Error::other)?;
        line.push(b'\n');
        let (Ok(case_index), Ok(length)) = (u32::try_from(case.index), u32::try_from(line.len())) else {
            return Err(std::io::Error::other(format!("case {} or its record is too large to index", case.index)));
        };
        let mut guard = self.file.lock().unwrap_or_else(|poisoned| poisoned.into_inner());
        let part = &mut *guard;
        // The file's length, not a running count: a write cut short by a full disk
        // leaves part of a line, and the lines after it start where the file ends.
        let written = part.file.metadata().map(|m| m.len()).and_then(|offset| {
            part.file.write_all(&line)?;
            Ok(offset)
        });
        let offset = match written {
            Ok(offset) => offset,
            Err(e) => {
                part.unwritten.push((case.index, line));
                return Err(e);
            }
        };
        part.lines.push(LineAt { case_index, length, offset });
        if part.synced.elapsed() >= SYNC_INTERVAL {
            part.file.sync_data()?;
            part.synced = Instant::now();
        }
        Ok(())
    }

    /// Syncs what was written.
    pub fn sync(&self) -> std::io::Result<()> {
        let guard = self.file.lock().unwrap_or_else(|poisoned| poisoned.into_inner());
        guard.file.sync_data()
    }

    /// Copies the line this run recorded for each case of `indices` (the last one, if a
    /// case was recorded twice), in that order, to `out`: the records of a finished run,
    /// read back from the part file one at a time instead of held in memory (a line that
    /// could not be written is taken from memory). Returns how many of the cases this
    /// run never recorded.
    pub fn copy_records(
        &self,
        indices: impl IntoIterator<Item = usize>,
        out: &mut dyn Write,
    ) -> std::io::Result<usize> {
        use std::io::{Read, Seek, SeekFrom};
        let (mut lines, unwritten) = {
            let guard = self.file.lock().unwrap_or_else(|poisoned| poisoned.into_inner());
            let unwritten: HashMap<usize, Vec<u8>> = guard.unwritten.iter().cloned().collect();
            (guard.lines.clone(), unwritten)
        };
        // Stable: of two lines of one case, the later stays last.
        lines.sort_by_key(|l| l.case_index);
        let mut file = File::open(&self.path)?;
        let (mut missing, mut line) = (0, vec![]);
        for index in indices {
            if let Some(held) = unwritten.get(&index) {
                out.write_all(held)?;
                continue;
            }
            let end = lines.partition_point(|l| (l.case_index as usize) <= index);
            match lines[..end].last() {
                Some(l) if l.case_index as usize == index => {
                    line.resize(l.length as usize, 0);
                    file.seek(SeekFrom::Start(l.offset))?;
                    file.read_exact(&mut line)?;
                    out.write_all(&line)?;
                }
                _ => missing += 1,
            }
        }
        Ok(missing)
    }
}

/// Whether `path` is a part file this program writes (`part-<time>-<pid>.jsonl`).
fn is_part_file(path: &Path) -> bool {
    path.file_name().and_then(|n| n.to_str()).is_some_and(|n| n.starts_with("part-") && n.ends_with(".jsonl"))
}

/// Where the usable records of a folder are (its part files and, for a finished run, its
/// `outcomes.jsonl`), by case fingerprint: the last record of a case wins. The records
/// themselves are read again one at a time as their cases are resumed
/// ([`RecordIndex::read`]): at the 100,000-case limit they are hundreds of MB, and a
/// resume must fit in the memory of a run.
#[derive(Debug)]
pub struct RecordIndex {
    /// The files indexed, and the one open now: one at a time, however many part files
    /// a folder has gathered.
    files: Vec<PathBuf>,
    open: Option<(u32, File)>,
    /// Per fingerprint: the file, the line's length and its offset.
    lines: HashMap<String, (u32, u32, u64)>,
    /// Lines that could not be used: cut short by a kill, or failing their checksum.
    pub unusable: usize,
}

impl RecordIndex {
    /// Usable records, one per case fingerprint.
    pub fn len(&self) -> usize {
        self.lines.len()
    }

    pub fn is_empty(&self) -> bool {
        self.lines.is_empty()
    }

    /// The record of the case with `fingerprint`, if the folder has a usable one. A line
    /// that no longer reads as the record it was (a file changed since it was indexed)
    /// counts as none: its case runs again.
    pub fn read(&mut self, fingerprint: &str) -> Option<CaseRecord> {
        use std::io::{Read, Seek, SeekFrom};
        let &(number, length, offset) = self.lines.get(fingerprint)?;
        if self.open.as_ref().is_none_or(|(open, _)| *open != number) {
            self.open = Some((number, File::open(self.files.get(number as usize)?).ok()?));
        }
        let (_, file) = self.open.as_mut()?;
        let mut line = vec![0; length as usize];
        file.seek(SeekFrom::Start(offset)).ok()?;
        file.read_exact(&mut line).ok()?;
        let record: CaseRecord = serde_json::from_slice(line.strip_suffix(b"\n").unwrap_or(&line)).ok()?;
        (record.verified() && record.fingerprint == fingerprint).then_some(record)
    }
}

/// The [`RecordIndex`] of the part files of `folder` and, with `finished`, of the records
/// of a finished run there. Each file is read line by line.
pub fn index_records(folder: &StudyFolder, finished: bool) -> std::io::Result<RecordIndex> {
    use std::io::{BufRead, BufReader};
    let mut paths: Vec<PathBuf> = Some(folder.outcomes()).filter(|f| finished && f.exists()).into_iter().collect();
    if let Ok(entries) = std::fs::read_dir(folder.progress_dir()) {
        let mut parts: Vec<PathBuf> =
            entries.filter_map(|e| e.ok().map(|e| e.path())).filter(|p| is_part_file(p)).collect();
        parts.sort();
        paths.extend(parts);
    }
    let mut index = RecordIndex { files: vec![], open: None, lines: HashMap::new(), unusable: 0 };
    for path in paths {
        let file_number = u32::try_from(index.files.len()).map_err(std::io::Error::other)?;
        let mut reader = BufReader::new(File::open(&path)?);
        let (mut offset, mut line) = (0u64, vec![]);
        loop {
            line.clear();
            let read = reader.read_until(b'\n', &mut line)?;
            if read == 0 {
                break;
            }
            let text = line.strip_suffix(b"\n").unwrap_or(&line);
            if !text.is_empty() {
                match (serde_json::from_slice::<CaseRecord>(text), u32::try_from(read)) {
                    (Ok(r), Ok(length)) if r.verified() => {
                        index.lines.insert(r.fingerprint, (file_number, length, offset));
                    }
                    _ => index.unusable += 1,
                }
            }
            offset += read as u64;
        }
        index.files.push(path);
    }
    Ok(index)
}

/// Removes the part files of `folder` but `keep` (a resumed run's own, once it holds
/// every case the others did).
pub fn remove_other_parts(folder: &StudyFolder, keep: &Path) -> std::io::Result<()> {
    for entry in std::fs::read_dir(folder.progress_dir())? {
        let path = entry?.path();
        if is_part_file(&path) && path != keep {
            std::fs::remove_file(&path)?;
        }
    }
    Ok(())
}

/// Removes the part files of `folder` (after the full table is written), and their
/// folder if that leaves it empty; files this program did not write stay.
pub fn clear(folder: &StudyFolder) -> std::io::Result<()> {
    let dir = folder.progress_dir();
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
