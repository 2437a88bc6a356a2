//! Running a study's cases: on a thread pool with a journal of finished cases that an
//! interrupted run resumes from, split into shards, or as a Slurm job array.

pub mod journal;
pub mod runner;
pub mod shard;
pub mod slurm;
pub mod verify;
