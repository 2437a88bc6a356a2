//! The `vtb` binary, run as a user runs it: for the tests that need the binary, which
//! exists only with both features (`tables` and `plots`).

use std::ffi::OsStr;
use std::process::{Command, Output};

/// The binary cargo built for these tests.
pub const VTB: &str = env!("CARGO_BIN_EXE_vtb");

/// A command for the binary, outside any Slurm job array (a test may itself run inside
/// one, whose task variables would make every run a shard).
pub fn command() -> Command {
    let mut c = Command::new(VTB);
    c.env_remove("SLURM_ARRAY_TASK_ID").env_remove("SLURM_ARRAY_TASK_COUNT");
    c
}

/// `vtb <args>`, run to its end.
pub fn vtb<S: AsRef<OsStr>>(args: &[S]) -> Output {
    command().args(args).output().expect("vtb runs")
}

/// `vtb <args>` with variables `env` set.
pub fn vtb_env(args: &[&str], env: &[(&str, &str)]) -> Output {
    command().args(args).envs(env.iter().copied()).output().expect("vtb runs")
}

/// The exit code (a test's binary is never killed by a signal).
pub fn code(o: &Output) -> i32 {
    o.status.code().expect("exit code")
}
