//! What is wrong with a study file, said with the file, the line, the column and the key.

use super::source::Position;
use std::path::PathBuf;

/// One thing wrong with a study file.
#[derive(Debug, Clone, PartialEq)]
pub struct Problem {
    /// Where to edit; `None` when the value came from the preset.
    pub at: Option<Position>,
    /// The key (or axis name, or bound column) the problem is about.
    pub key: Option<String>,
    pub message: String,
}

impl std::fmt::Display for Problem {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        if let Some(at) = self.at {
            write!(f, ":{at}")?;
        }
        f.write_str(": ")?;
        if let Some(key) = &self.key {
            write!(f, "key `{key}`: ")?;
        }
        f.write_str(&self.message)
    }
}

#[derive(Debug, thiserror::Error)]
pub enum StudyError {
    /// The file could not be read (the OS's reason is said once, not again as a cause).
    #[error("cannot read {}: {reason}", path.display())]
    Read { path: PathBuf, reason: std::io::Error },
    /// Everything found wrong with the file, in the order of the file; nothing was run.
    #[error("{}", describe(path, problems))]
    Problems { path: PathBuf, problems: Vec<Problem> },
}

fn describe(path: &std::path::Path, problems: &[Problem]) -> String {
    let path = path.display();
    match problems {
        [one] => format!("{path}{one}"),
        many => {
            let lines: Vec<String> = many.iter().map(|p| format!("  {path}{p}")).collect();
            format!("{path}: {} problems, no case was run:\n{}", many.len(), lines.join("\n"))
        }
    }
}
