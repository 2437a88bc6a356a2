//! `vtb merge`: shard parts checked against each other and joined into one table.

use super::*;

/// One shard's folder as `vtb merge` reads it.
struct Part {
    dir: PathBuf,
    manifest: serde_json::Value,
    records: Vec<journal::Record>,
}

fn read_part(dir: &Path) -> Result<Part> {
    if !dir.is_dir() {
        bail!("{}: no such folder (did that shard run?)", dir.display());
    }
    let manifest_path = dir.join("manifest.json");
    let outcomes_path = dir.join(OUTCOMES_FILE);
    if !manifest_path.exists() || !outcomes_path.exists() {
        let progress = journal::progress_dir(dir);
        let hint = if progress.exists() {
            "it was interrupted: run that shard again with --resume"
        } else {
            "it is not the output folder of a finished `vtb run --shard I/N`"
        };
        bail!("{}: no {OUTCOMES_FILE} and manifest.json: {hint}", dir.display());
    }
    let manifest: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(&manifest_path)?)
        .with_context(|| format!("{} is not a vtb manifest", manifest_path.display()))?;
    let text = std::fs::read_to_string(&outcomes_path)?;
    let records = text
        .lines()
        .enumerate()
        .map(|(i, l)| {
            serde_json::from_str(l).with_context(|| format!("{}:{}: not a case record", outcomes_path.display(), i + 1))
        })
        .collect::<Result<Vec<journal::Record>>>()?;
    if let Some(r) = records.iter().find(|r| !r.verified()) {
        bail!(
            "{}: the record of case {} fails its checksum (edited or damaged): run that shard again",
            outcomes_path.display(),
            r.case
        );
    }
    Ok(Part { dir: dir.to_path_buf(), manifest, records })
}

/// Names of the cases at `indices`, at most 20 of them.
fn name_cases(study: &Study, indices: &[usize]) -> String {
    let mut names: Vec<String> =
        indices.iter().take(20).map(|&i| study.cases.get(i).map_or(i.to_string(), |c| c.name.clone())).collect();
    if indices.len() > 20 {
        names.push(format!("and {} more", indices.len() - 20));
    }
    names.join(", ")
}

pub(super) fn merge(dirs: &[PathBuf], out: &Path) -> Result<ExitCode> {
    // A part that is missing or unfinished is named, and its cases are found missing below.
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
    let text_of = |p: &Part, key: &str| p.manifest[key].as_str().unwrap_or("").to_string();
    let first = &parts[0];
    let fingerprint = text_of(first, "study_fingerprint");
    for p in &parts[1..] {
        if text_of(p, "study_fingerprint") != fingerprint {
            bail!(
                "{} (study {}, fingerprint {}) and {} (study {}, fingerprint {}) are not shards of one study",
                first.dir.display(),
                text_of(first, "study_file"),
                fingerprint,
                p.dir.display(),
                text_of(p, "study_file"),
                text_of(p, "study_fingerprint")
            );
        }
    }
    let study_file = text_of(first, "study_file");
    let study = Study::from_text(Path::new(&study_file), &text_of(first, "study")).map_err(UsageError)?;
    if fingerprint::study_fingerprint(&study) != fingerprint {
        bail!(
            "this vtb ({}) expands {study_file} into other cases than the vtb {} that ran the shards: merge with \
             that version",
            env!("CARGO_PKG_VERSION"),
            text_of(first, "vtb_version")
        );
    }

    // Every case exactly once.
    let mut found: Vec<Vec<(usize, &journal::Record)>> = vec![vec![]; study.cases.len()];
    for (k, p) in parts.iter().enumerate() {
        for r in &p.records {
            let Some(slot) = found.get_mut(r.case_index) else {
                bail!(
                    "{}: case index {} is beyond the study's {} cases",
                    p.dir.display(),
                    r.case_index,
                    study.cases.len()
                );
            };
            slot.push((k, r));
        }
    }
    let missing: Vec<usize> = (0..found.len()).filter(|&i| found[i].is_empty()).collect();
    let doubled: Vec<usize> = (0..found.len()).filter(|&i| found[i].len() > 1).collect();
    if !missing.is_empty() || !doubled.is_empty() {
        let mut why = unusable.clone();
        if !missing.is_empty() {
            why.push(format!("{} cases are in no part: {}", missing.len(), name_cases(&study, &missing)));
        }
        for &i in doubled.iter().take(20) {
            let where_: Vec<String> = found[i].iter().map(|(k, _)| parts[*k].dir.display().to_string()).collect();
            why.push(format!("case {} is in {}", study.cases[i].name, where_.join(" and ")));
        }
        eprintln!("error: cannot merge {} parts of {study_file}:\n  {}", parts.len(), why.join("\n  "));
        // Cases that are in no part did not run (1); a case in two parts is a mistake in
        // the folders given (2).
        return Ok(ExitCode::from(if doubled.is_empty() { EXIT_FAILED } else { EXIT_USAGE }));
    }
    let outcomes: Vec<runner::CaseOutcome> = study
        .cases
        .iter()
        .zip(&found)
        .map(|(c, f)| {
            let r = f[0].1;
            if r.fingerprint != fingerprint::case_fingerprint(c) {
                bail!("{}: the record of case {} is of another model", parts[f[0].0].dir.display(), c.name);
            }
            Ok(r.outcome(c.index))
        })
        .collect::<Result<_>>()?;

    create_out_dir(out)?;
    let _lock = lock_folder(out)?;
    let number = |p: &Part, key: &str| p.manifest[key].as_f64().unwrap_or(0.0);
    let run = RunFacts {
        study_file: study_file.clone(),
        started_unix_s: parts.iter().map(|p| number(p, "started_unix_s") as u64).min().unwrap_or(0),
        wall_s: parts.iter().map(|p| number(p, "wall_time_s")).sum(),
        threads: parts.iter().map(|p| number(p, "threads") as usize).sum(),
        charts: true,
        shard: None,
        extra: serde_json::json!({
            "merged_from": parts.iter().map(|p| serde_json::json!({
                "dir": p.dir.display().to_string(),
                "shard": p.manifest["shard"],
                "cases": p.records.len(),
            })).collect::<Vec<_>>(),
        }),
    };
    for u in &unusable {
        eprintln!("note: {u} (all its cases are in the other parts)");
    }
    eprintln!("merging {} parts, {} cases of {study_file} -> {}", parts.len(), study.cases.len(), out.display());
    write_results(out, &study, &study.cases, &outcomes, &run)
}
