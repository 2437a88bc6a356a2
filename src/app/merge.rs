//! `vtb merge`: shard folders checked against each other and joined into one table.

use super::{
    EXIT_FAILED, EXIT_USAGE, UsageError, create_out_dir, lock_folder, report_verdict, study_warnings, write_results,
};
use crate::report::document::manifest::{Manifest, MergedPart};
use crate::report::table::rows::TableRows;
use crate::report::write::TableFacts;
use crate::report::{CaseRecord, StudyFolder};
use crate::study::Study;
use crate::study::fingerprint::{case_fingerprint, study_fingerprint};
use anyhow::{Context, Result, bail};
use std::path::{Path, PathBuf};
use std::process::ExitCode;

/// One shard's folder as `vtb merge` reads it. Its records are read as they are needed,
/// one at a time: at the case limit they are hundreds of MB.
struct Part {
    folder: StudyFolder,
    manifest: Manifest,
    /// Records in its `outcomes.jsonl`, each checked.
    cases: usize,
}

impl Part {
    fn dir(&self) -> std::path::Display<'_> {
        self.folder.root().display()
    }

    /// `read`, the count of records a pass over the part's `outcomes.jsonl` read, is the
    /// count it had when checked.
    fn read_whole(&self, read: Result<usize>) -> Result<()> {
        match read {
            Ok(n) if n == self.cases => Ok(()),
            Ok(n) => {
                bail!("{}: outcomes.jsonl changed while it was merged ({} records, then {n})", self.dir(), self.cases)
            }
            Err(e) => Err(e.context("run that shard again")),
        }
    }
}

fn read_part(dir: &Path) -> Result<Part> {
    if !dir.is_dir() {
        bail!("{}: no such folder (did that shard run?)", dir.display());
    }
    let folder = StudyFolder::new(dir);
    if !folder.manifest().exists() || !folder.outcomes().exists() {
        let hint = if folder.progress_dir().exists() {
            "it was interrupted: run that shard again with --resume"
        } else {
            "it is not the output folder of a finished `vtb run --shard I/N`"
        };
        bail!("{}: no outcomes.jsonl and manifest.json: {hint}", dir.display());
    }
    let manifest = folder.read_manifest()?;
    let cases = folder.for_each_outcome(|_| Ok(())).map_err(|e| e.context("run that shard again"))?;
    Ok(Part { folder, manifest, cases })
}

/// Names of the cases at `indices`, at most 20 of them.
fn name_cases(study: &Study, indices: &[usize]) -> String {
    let mut names: Vec<String> =
        indices.iter().take(20).map(|&i| study.cases.get(i).map_or(i.to_string(), |c| c.name())).collect();
    if indices.len() > 20 {
        names.push(format!("and {} more", indices.len() - 20));
    }
    names.join(", ")
}

/// The parts that can be read (at least one), and why the others cannot.
fn read_parts(dirs: &[PathBuf]) -> Result<(Vec<Part>, Vec<String>)> {
    let mut parts = vec![];
    let mut unusable = vec![];
    for d in dirs {
        match read_part(d) {
            Ok(p) => parts.push(p),
            Err(e) => unusable.push(format!("{e:#}")),
        }
    }
    if parts.is_empty() {
        bail!("no part to merge:\n  {}", unusable.join("\n  "));
    }
    Ok((parts, unusable))
}

/// The study all parts are shards of, expanded again from the first part's copy of it
/// and checked to give the same cases.
fn common_study(parts: &[Part]) -> Result<Study> {
    let first = &parts[0].manifest;
    for p in &parts[1..] {
        if p.manifest.study_fingerprint != first.study_fingerprint {
            bail!(
                "{} (study {}, fingerprint {}) and {} (study {}, fingerprint {}) are not shards of one study",
                parts[0].dir(),
                first.study_file,
                first.study_fingerprint,
                p.dir(),
                p.manifest.study_file,
                p.manifest.study_fingerprint
            );
        }
    }
    // The same cases are not enough: the parts' study files must agree on everything,
    // bounds included, or the merged verdict would depend on the order of the parts.
    let file_of = |p: &Part| toml::from_str::<crate::study::StudyFile>(&p.manifest.study).ok();
    let first_file = file_of(&parts[0]);
    if let Some(p) = parts[1..].iter().find(|p| file_of(p) != first_file) {
        bail!(
            "{} and {} are shards of one grid of cases but ran different study files ({} and {}: their bounds, \
             random profile or description differ): merge the shards of one study file",
            parts[0].dir(),
            p.dir(),
            first.study_file,
            p.manifest.study_file
        );
    }
    let study = Study::from_text(Path::new(&first.study_file), &first.study).map_err(UsageError)?;
    if study_fingerprint(&study) != first.study_fingerprint {
        bail!(
            "this vtb ({}) expands {} into other cases than the vtb {} that ran the shards: merge with that version",
            env!("CARGO_PKG_VERSION"),
            first.study_file,
            first.vtb_version
        );
    }
    Ok(study)
}

pub(super) fn merge_command(dirs: &[PathBuf], out: &Path, args: &crate::cli::VerdictArgs) -> Result<ExitCode> {
    // A part that is missing or unfinished is named, and its cases are found missing below.
    let (parts, unusable) = read_parts(dirs)?;
    let study = common_study(&parts)?;
    let mut protected = super::folder_files(&StudyFolder::new(out));
    for p in &parts {
        protected.extend(super::folder_files(&p.folder).into_iter().map(|(f, _)| (f, "a file of a part")));
    }
    let junit = super::junit_target(args, &protected)?;
    let study_file = parts[0].manifest.study_file.clone();
    if !args.quiet {
        for w in study_warnings(&study) {
            eprintln!("warning: {}", w.line());
        }
    }
    let found = locate_cases(&parts, &study)?;
    if let Some(code) = refuse_gaps(&parts, &study, &found.parts_of, &unusable, args, junit.as_ref())? {
        return Ok(code);
    }
    if let Some((i, k)) = found.of_another_model {
        bail!("{}: the record of case {} is of another model", parts[k].dir(), study.cases[i].name());
    }
    drop(found);

    let folder = StudyFolder::new(out);
    create_out_dir(folder.root())?;
    let (_lock, lock_warning) = lock_folder(folder.root())?;
    // Each case is in exactly one part now: its record fills its row.
    let mut rows = TableRows::spilled_into(&study, &study.cases, folder.root())
        .with_context(|| format!("cannot keep the table's rows in {}", folder.root().display()))?;
    for p in &parts {
        let read = p.folder.for_each_outcome(|r: CaseRecord| {
            if let Some(c) = study.cases.get(r.case_index) {
                rows.add(c, &r.outcome(c.index));
            }
            Ok(())
        });
        p.read_whole(read)?;
    }
    let facts = merged_facts(&parts, &study_file);
    if !args.quiet {
        for u in &unusable {
            eprintln!("note: {u} (all its cases are in the other parts)");
        }
        eprintln!("merging {} parts, {} cases of {study_file} -> {}", parts.len(), study.cases.len(), out.display());
    }
    let verdict = write_results(&folder, &study, &study.cases, rows, &facts, args, lock_warning.into_iter().collect())?;
    report_verdict(verdict, args, junit.as_ref(), facts.wall_s)
}

/// Where each case of the study was found among the parts.
struct Found {
    /// The parts each case's record is in (exactly one, for a merge to go on).
    parts_of: Vec<Vec<usize>>,
    /// The first case, in the study's order, whose record is of another model, and its part.
    of_another_model: Option<(usize, usize)>,
}

/// Each case's parts, the parts' records read one by one.
fn locate_cases(parts: &[Part], study: &Study) -> Result<Found> {
    let mut found = Found { parts_of: vec![vec![]; study.cases.len()], of_another_model: None };
    for (k, p) in parts.iter().enumerate() {
        let read = p.folder.for_each_outcome(|r: CaseRecord| {
            let Some(slot) = found.parts_of.get_mut(r.case_index) else {
                bail!("{}: case index {} is beyond the study's {} cases", p.dir(), r.case_index, study.cases.len());
            };
            slot.push(k);
            let c = &study.cases[r.case_index];
            // A case in two parts is a mistake in the folders given: reported by the caller.
            if slot.len() == 1
                && r.fingerprint != case_fingerprint(c)
                && found.of_another_model.is_none_or(|(i, _)| r.case_index < i)
            {
                found.of_another_model = Some((r.case_index, k));
            }
            Ok(())
        });
        p.read_whole(read)?;
    }
    Ok(found)
}

/// The exit code, the message said, when a case is in no part (1: it did not run) or in
/// two (2: a mistake in the folders given); `None` when every case is in one part.
fn refuse_gaps(
    parts: &[Part],
    study: &Study,
    parts_of: &[Vec<usize>],
    unusable: &[String],
    args: &crate::cli::VerdictArgs,
    junit: Option<&crate::report::target::Target>,
) -> Result<Option<ExitCode>> {
    let missing: Vec<usize> = (0..parts_of.len()).filter(|&i| parts_of[i].is_empty()).collect();
    let doubled: Vec<usize> = (0..parts_of.len()).filter(|&i| parts_of[i].len() > 1).collect();
    if missing.is_empty() && doubled.is_empty() {
        return Ok(None);
    }
    let mut why = unusable.to_vec();
    if !missing.is_empty() {
        why.push(format!("{} cases are in no part: {}", missing.len(), name_cases(study, &missing)));
    }
    for &i in doubled.iter().take(20) {
        let where_: Vec<String> = parts_of[i].iter().map(|&k| parts[k].dir().to_string()).collect();
        why.push(format!("case {} is in {}", study.cases[i].name(), where_.join(" and ")));
    }
    let study_file = &parts[0].manifest.study_file;
    let message = format!("cannot merge {} parts of {study_file}:\n  {}", parts.len(), why.join("\n  "));
    eprintln!("error: {message}");
    let code = if doubled.is_empty() { EXIT_FAILED } else { EXIT_USAGE };
    if args.json {
        super::print_json(&crate::report::verdict::error_json(&message, code))?;
    }
    if let Some(target) = junit {
        let report = crate::report::verdict::error_junit(&study.name, &message);
        target.write(|w| Ok(std::io::Write::write_all(w, report.as_bytes())?))?;
    }
    Ok(Some(ExitCode::from(code)))
}

/// The facts of the merged table: the parts' earliest start, summed wall times and
/// threads, and each part.
fn merged_facts(parts: &[Part], study_file: &str) -> TableFacts {
    TableFacts {
        study_file: study_file.to_string(),
        started_unix_s: parts.iter().map(|p| p.manifest.started_unix_s).min().unwrap_or(0),
        wall_s: parts.iter().map(|p| p.manifest.wall_time_s).sum(),
        threads: parts.iter().map(|p| p.manifest.threads).sum(),
        charts: true,
        shard: None,
        resumed_cases: None,
        merged_from: Some(
            parts
                .iter()
                .map(|p| MergedPart { cases: p.cases, dir: p.dir().to_string(), shard: p.manifest.shard.clone() })
                .collect(),
        ),
    }
}
