//! The output folder of a study run: which file is where. `vtb run`, `vtb merge`,
//! `vtb plot`, `vtb simulate`, the Slurm scripts and library callers all name its files
//! through [`StudyFolder`], so the layout is spelled once.
//!
//! ```text
//! results/<study>/               the default folder (shard I of N: shard-I-of-N/ inside it)
//!   peaks.parquet, peaks.csv     one row per case
//!   summary.md                   the Table-1 layout, the bounds' verdict, the charts
//!   manifest.json                how the table was made (Manifest)
//!   outcomes.jsonl               every case's record, for --resume and vtb merge
//!   progress/part-*.jsonl        the journal of a run that has not finished
//!   plots/                       charts against the swept parameters
//!   histories/                   time histories from vtb simulate
//! ```

use crate::report::document::manifest::Manifest;
use crate::report::record::CaseRecord;
use anyhow::{Context, Result, bail};
use std::path::{Path, PathBuf};

/// Where output folders go when none is given.
pub const DEFAULT_RESULTS_DIR: &str = "results";

/// The files a finished run writes, each whole or not at all.
pub const FINISHED_FILES: [&str; 4] = ["peaks.parquet", "peaks.csv", "summary.md", "manifest.json"];

/// The output folder of one study run (or of one shard of it).
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct StudyFolder {
    root: PathBuf,
}

impl StudyFolder {
    pub fn new(root: impl Into<PathBuf>) -> Self {
        Self { root: root.into() }
    }

    /// `results/<study>/`, and for shard `(i, n)` `results/<study>/shard-i-of-n/`.
    pub fn default_for(study_name: &str, shard: Option<(usize, usize)>) -> Self {
        let base = Self::new(Path::new(DEFAULT_RESULTS_DIR).join(study_name));
        match shard {
            Some((i, n)) => base.shard(i, n),
            None => base,
        }
    }

    /// The folder of shard `(i, n)` inside this one.
    pub fn shard(&self, i: usize, n: usize) -> Self {
        Self::new(self.root.join(Self::shard_name(&i.to_string(), n)))
    }

    /// The name of the folder of shard `i` of `n`; `i` may be a shell variable (`$shard`).
    pub fn shard_name(i: &str, n: usize) -> String {
        format!("shard-{i}-of-{n}")
    }

    pub fn root(&self) -> &Path {
        &self.root
    }

    pub fn peaks_parquet(&self) -> PathBuf {
        self.root.join(FINISHED_FILES[0])
    }

    pub fn peaks_csv(&self) -> PathBuf {
        self.root.join(FINISHED_FILES[1])
    }

    pub fn summary(&self) -> PathBuf {
        self.root.join(FINISHED_FILES[2])
    }

    pub fn manifest(&self) -> PathBuf {
        self.root.join(FINISHED_FILES[3])
    }

    /// Every case's record, written when the run has finished.
    pub fn outcomes(&self) -> PathBuf {
        self.root.join("outcomes.jsonl")
    }

    /// The journal's part files of a run that has not finished.
    pub fn progress_dir(&self) -> PathBuf {
        self.root.join("progress")
    }

    pub fn plots_dir(&self) -> PathBuf {
        self.root.join("plots")
    }

    pub fn histories_dir(&self) -> PathBuf {
        self.root.join("histories")
    }

    /// Where `vtb slurm` puts its scripts, and their logs below.
    pub fn slurm_dir(&self) -> PathBuf {
        self.root.join("slurm")
    }

    /// The manifest of a finished run.
    pub fn read_manifest(&self) -> Result<Manifest> {
        let path = self.manifest();
        let text = std::fs::read_to_string(&path).with_context(|| format!("cannot read {}", path.display()))?;
        serde_json::from_str(&text).with_context(|| format!("{} is not a vtb manifest", path.display()))
    }

    /// The records of a finished run, in its cases' order; a record that fails its
    /// checksum is refused. At the case limit they are hundreds of MB: a caller that
    /// needs one at a time reads them with [`StudyFolder::for_each_outcome`].
    pub fn read_outcomes(&self) -> Result<Vec<CaseRecord>> {
        let mut records = vec![];
        self.for_each_outcome(|r| {
            records.push(r);
            Ok(())
        })?;
        Ok(records)
    }

    /// Hands the records of a finished run to `each`, one by one in the file's order,
    /// and counts them; stops at the first line that is not a record, or whose record
    /// fails its checksum, or at the first error of `each`.
    pub fn for_each_outcome(&self, mut each: impl FnMut(CaseRecord) -> Result<()>) -> Result<usize> {
        use std::io::BufRead;
        let path = self.outcomes();
        let file = std::fs::File::open(&path).with_context(|| format!("cannot read {}", path.display()))?;
        let mut count = 0;
        for (i, line) in std::io::BufReader::new(file).lines().enumerate() {
            let line = line.with_context(|| format!("cannot read {}", path.display()))?;
            let record: CaseRecord = serde_json::from_str(&line)
                .with_context(|| format!("{}:{}: not a case record", path.display(), i + 1))?;
            if !record.verified() {
                bail!("{}: the record of case {} fails its checksum (edited or damaged)", path.display(), record.case);
            }
            each(record)?;
            count += 1;
        }
        Ok(count)
    }

    /// Writes the records of a finished run, one JSON line each, whole or not at all.
    /// They are written as they come: at the 100,000-case limit the file is hundreds of
    /// MB, which neither the records nor their text should hold in memory at once.
    pub fn write_outcomes<R: std::borrow::Borrow<CaseRecord>>(
        &self,
        records: impl IntoIterator<Item = R>,
    ) -> Result<()> {
        use std::io::Write;
        crate::report::atomic::write_atomically(&self.outcomes(), |w| {
            let mut any = false;
            for record in records {
                if any {
                    w.write_all(b"\n")?;
                }
                serde_json::to_writer(&mut *w, record.borrow())?;
                any = true;
            }
            w.write_all(b"\n")?;
            Ok(())
        })
    }

    /// The peak table of a finished run.
    #[cfg(feature = "tables")]
    pub fn read_table(&self) -> Result<crate::report::table::PeakTable> {
        crate::report::table::parquet::read_parquet(&self.peaks_parquet())
    }
}
