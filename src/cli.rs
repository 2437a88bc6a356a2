//! The command line (a contract: DESIGN.md section 4). Definitions only; no physics.

use clap::{Parser, Subcommand};
use std::path::PathBuf;

#[derive(Debug, Parser)]
#[command(name = "vtb", version, about = "Parametric studies of vehicle-track-bridge coupled dynamics")]
pub struct Cli {
    #[command(subcommand)]
    pub command: Command,
}

#[derive(Debug, Subcommand)]
pub enum Command {
    /// Run every case of a study; write peaks.parquet, peaks.csv, summary.md, manifest.json.
    ///
    /// Exit codes: 0 all cases ran and all bounds held; 3 a bound was exceeded; 1 a case
    /// failed (the others are still written); 2 usage or study file error; 130 stopped by
    /// Ctrl-C or SIGTERM (finished cases kept for --resume, no table written).
    Run {
        /// The study file (TOML).
        study: PathBuf,
        /// Output folder [default: results/<study name>/].
        #[arg(long)]
        out: Option<PathBuf>,
        /// Worker threads; 0 = all cores.
        #[arg(long, default_value_t = 0)]
        threads: usize,
        /// Run only shard I of N (0-based): cases with index % N == I. Inside a Slurm job
        /// array it defaults to SLURM_ARRAY_TASK_ID/SLURM_ARRAY_TASK_COUNT.
        #[arg(long, value_name = "I/N", value_parser = parse_shard)]
        shard: Option<(usize, usize)>,
        /// Keep the cases an interrupted run of this study already finished in the output
        /// folder (its progress/ part files) and run only the others.
        #[arg(long)]
        resume: bool,
        /// Expand and validate the study, print the cases, run nothing.
        #[arg(long)]
        dry_run: bool,
        /// No progress bar.
        #[arg(long)]
        quiet: bool,
    },
    /// Time histories of one case of a study, as CSV.
    Simulate {
        study: PathBuf,
        /// The case's name (the `case` column) or index.
        #[arg(long)]
        case: String,
        /// Output folder [default: results/<study name>/histories/].
        #[arg(long)]
        out: Option<PathBuf>,
    },
    /// Check the bounds of a study file on an existing peaks table (same exit codes as run).
    Check {
        /// A peaks.parquet written by `vtb run`.
        table: PathBuf,
        /// The study file whose [[bound]] entries to apply.
        #[arg(long)]
        bounds: PathBuf,
    },
    /// Merge the shard tables of one study into one table.
    Merge {
        /// Folders holding peaks.parquet, one per shard.
        #[arg(required = true)]
        dirs: Vec<PathBuf>,
        #[arg(long)]
        out: PathBuf,
    },
}

pub fn parse_shard(s: &str) -> Result<(usize, usize), String> {
    let (i, n) = s.split_once('/').ok_or("expected I/N, e.g. 0/4")?;
    let (i, n): (usize, usize) =
        (i.parse().map_err(|_| "I is not a number")?, n.parse().map_err(|_| "N is not a number")?);
    if n == 0 || i >= n {
        return Err(format!("shard {i}/{n}: need 0 <= I < N"));
    }
    Ok((i, n))
}
