//! `vtb slurm`: the sbatch scripts of a study, written and, if asked, submitted.

use super::{EXIT_OK, UsageError, load};
use crate::report::{StudyFolder, atomic::write_text};
use crate::run::slurm::{ArrayJob, Resources, parse_job_id, shell_quote};
use crate::study::{Problem, StudyError};
use anyhow::{Context, Result, bail};
use std::path::{Path, PathBuf};
use std::process::ExitCode;

/// `vtb slurm`: the job of `study_file` with `resources`, written, printed or submitted.
pub(super) fn slurm_command(
    study_file: &Path,
    out: Option<PathBuf>,
    resources: Resources,
    submit: bool,
    dry_run: bool,
) -> Result<ExitCode> {
    let study = load(study_file, false)?;
    let out = out.unwrap_or_else(|| StudyFolder::default_for(&study.name, None).root().to_path_buf());
    let job = ArrayJob {
        name: study.name.clone(),
        vtb: std::env::current_exe().context("cannot find the vtb binary's own path")?,
        study: std::fs::canonicalize(study_file).with_context(|| format!("cannot resolve {}", study_file.display()))?,
        out: std::path::absolute(&out).with_context(|| format!("cannot resolve {}", out.display()))?,
        cases: study.cases.len(),
        resources,
    };
    write_or_submit(&job, submit, dry_run)
}

fn write_or_submit(job: &ArrayJob, submit: bool, dry_run: bool) -> Result<ExitCode> {
    let warnings = job.check().map_err(|e| {
        UsageError(StudyError::Problems {
            path: job.study.clone(),
            problems: vec![Problem { at: None, key: None, message: e }],
        })
    })?;
    for w in warnings {
        eprintln!("warning: {w}");
    }
    let (array, merge) = (job.array_script(), job.merge_script());
    let (array_path, merge_path) = (job.slurm_dir().join("array.sbatch"), job.slurm_dir().join("merge.sbatch"));
    let submit_lines = format!(
        "A=$(sbatch --parsable {})
sbatch --parsable --dependency=afterany:${{A%%;*}} {}",
        shell_quote(&array_path.display().to_string()),
        shell_quote(&merge_path.display().to_string())
    );
    if dry_run {
        println!(
            "# {}
{array}
# {}
{merge}
# submit with:
{submit_lines}",
            array_path.display(),
            merge_path.display()
        );
        return Ok(ExitCode::from(EXIT_OK));
    }
    // Slurm does not create the folders of --output: make them before anything is submitted.
    std::fs::create_dir_all(job.log_dir()).with_context(|| format!("cannot create {}", job.log_dir().display()))?;
    write_text(&array_path, &array)?;
    write_text(&merge_path, &merge)?;
    if !submit {
        eprintln!("wrote {} and {}; submit with:", array_path.display(), merge_path.display());
        println!("{submit_lines}");
        return Ok(ExitCode::from(EXIT_OK));
    }
    let sbatch = |args: &[&str]| -> Result<String> {
        let o = std::process::Command::new("sbatch").args(args).output().map_err(|e| {
            anyhow::anyhow!("cannot run sbatch ({e}): is this a Slurm login node with SLURM_CONF set? (--dry-run prints the scripts)")
        })?;
        let stdout = String::from_utf8_lossy(&o.stdout).into_owned();
        if !o.status.success() {
            bail!("sbatch {} failed: {}{}", args.join(" "), String::from_utf8_lossy(&o.stderr).trim(), stdout.trim());
        }
        parse_job_id(&stdout).with_context(|| format!("sbatch printed no job id: {stdout:?}"))
    };
    let array_id = sbatch(&["--parsable", &array_path.display().to_string()])?;
    let dependency = format!("--dependency=afterany:{array_id}");
    let merge_id = match sbatch(&["--parsable", &dependency, &merge_path.display().to_string()]) {
        Ok(id) => id,
        Err(e) => {
            eprintln!(
                "the merge job was not submitted; the array job {array_id} runs. Submit the merge later with:
                         sbatch {dependency} {}",
                merge_path.display()
            );
            return Err(e);
        }
    };
    println!("submitted: array {array_id} merge {merge_id}");
    eprintln!(
        "array job {array_id}: {} shards of {}; merge job {merge_id} runs after it ends (afterany) and writes {}. \
         Watch with `squeue -j {array_id},{merge_id}`; logs in {}.",
        job.resources.shards,
        job.name,
        job.out.display(),
        job.log_dir().display()
    );
    Ok(ExitCode::from(EXIT_OK))
}
