//! The command line (a contract: DESIGN.md section 4). Definitions only; no physics.

use clap::{Args, Parser, Subcommand};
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
        #[command(flatten)]
        verdict: VerdictArgs,
    },
    /// Time histories of cases of a study: Parquet and CSV per case, and one chart per
    /// signal (PNG and SVG) with the cases overlaid and each peak marked.
    Simulate {
        study: PathBuf,
        /// A case's name (the `case` column) or index; repeat (or separate by commas)
        /// to overlay several, e.g. --case type1-smooth --case type2-dip.
        #[arg(long = "case", required = true, value_delimiter = ',')]
        cases: Vec<String>,
        /// Output folder [default: results/<study name>/histories/].
        #[arg(long)]
        out: Option<PathBuf>,
    },
    /// Write the vertical profile a case runs on (`x_m,irregularity_m`, a step of at most
    /// a quarter element) as CSV and Parquet, with a chart of its random part's PSD
    /// beside the target spectrum.
    Profile {
        study: PathBuf,
        /// The case's name (the `case` column) or index.
        #[arg(long = "case")]
        case: String,
        /// The CSV file to write (the Parquet file and the chart go beside it).
        #[arg(long)]
        out: PathBuf,
    },
    /// Chart a peak column against a parameter from a peaks table (PNG and SVG), one line
    /// per group, the study's bounds on that column as horizontal lines.
    Plot {
        /// A peaks.parquet written by `vtb run` or `vtb merge`.
        table: PathBuf,
        /// The parameter column on the horizontal axis, e.g. speed_ms.
        #[arg(long)]
        x: String,
        /// The peak column on the vertical axis, e.g. bridge_acc_ms2.
        #[arg(long)]
        y: String,
        /// Columns whose values make the lines, e.g. irregularity (repeatable) [default:
        /// every other parameter that varies].
        #[arg(long, value_delimiter = ',')]
        by: Vec<String>,
        /// Where to write <FILE>.png and <FILE>.svg [default:
        /// DIR/plots/custom/<y>_vs_<x>_by_<by>, beside the run's own charts].
        #[arg(long)]
        out: Option<PathBuf>,
        /// The study whose [[bound]]s to draw [default: the one in DIR/manifest.json].
        #[arg(long)]
        bounds: Option<PathBuf>,
        /// Replace the files if they exist (else an existing chart is never overwritten).
        #[arg(long)]
        force: bool,
    },
    /// Check the bounds of a study file on an existing peaks table (same exit codes as run).
    Check {
        /// A peaks.parquet written by `vtb run`.
        table: PathBuf,
        /// The study file whose [[bound]] entries to apply.
        #[arg(long)]
        bounds: PathBuf,
        #[command(flatten)]
        verdict: VerdictArgs,
    },
    /// Write a Slurm job array that runs the study in shards, and a merge job that runs
    /// after it; with --submit, submit both.
    ///
    /// Scripts go to OUT/slurm/ (logs to OUT/slurm/logs/), shard I to OUT/shard-I-of-N/,
    /// the merged table to OUT/ [default OUT: results/<study name>/].
    Slurm {
        /// The study file (TOML).
        study: PathBuf,
        /// The output folder [default: results/<study name>/].
        #[arg(long)]
        out: Option<PathBuf>,
        #[command(flatten)]
        resources: crate::run::slurm::Resources,
        /// Submit the array and the merge job (needs sbatch on PATH).
        #[arg(long)]
        submit: bool,
        /// Print the scripts; write and submit nothing.
        #[arg(long, conflicts_with = "submit")]
        dry_run: bool,
    },
    /// Merge the shard tables of one study into one table.
    ///
    /// Checks that every part is of the same study and that every case is in exactly one
    /// part, then writes peaks.parquet, peaks.csv, summary.md and manifest.json as a run
    /// on one machine does (the same tables, byte for byte) and applies the bounds.
    Merge {
        /// The shards' output folders (of `vtb run --shard I/N`).
        #[arg(required = true)]
        dirs: Vec<PathBuf>,
        #[arg(long)]
        out: PathBuf,
        #[command(flatten)]
        verdict: VerdictArgs,
    },
}

/// How a command that checks bounds reports its verdict (`run`, `check`, `merge`).
///
/// Every such command ends with one line per bound (the column, the bound, how many cases
/// break it, the worst case and its value) and a one-line verdict, on stderr.
#[derive(Debug, Clone, Default, Args)]
pub struct VerdictArgs {
    /// Print only the one-line verdict and errors: no progress bar, warnings or
    /// per-bound lines.
    #[arg(long)]
    pub quiet: bool,
    /// Print the verdict as JSON on stdout: outcome, exit code, bounds, violations with
    /// case names and values, failed cases, warnings, output paths (README,
    /// "Verdicts for CI").
    #[arg(long)]
    pub json: bool,
    /// Write a JUnit XML report to FILE: one test case per bound that holds and per
    /// (bound, case) that does not, one per failed case.
    #[arg(long, value_name = "FILE")]
    pub junit: Option<PathBuf>,
    /// Turn warnings (time step, frequency band, contact loss, ...) into exit 3 when the
    /// run would otherwise pass.
    #[arg(long)]
    pub deny_warnings: bool,
}

impl Command {
    /// Whether the command was asked for a JSON verdict (then even a usage error is
    /// printed as JSON on stdout).
    pub fn wants_json(&self) -> bool {
        match self {
            Command::Run { verdict, .. } | Command::Check { verdict, .. } | Command::Merge { verdict, .. } => {
                verdict.json
            }
            _ => false,
        }
    }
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
