//! A file the user names for vtb to write outside its output folder (`--junit`): checked
//! before anything runs, and written so that nothing it points at is destroyed.
//!
//! - A regular file, or a path with nothing there yet, is written whole or not at all
//!   (a temporary file beside it, then a rename); its folder must exist and take files.
//! - A character device or a FIFO (`/dev/stdout`, a named pipe) is written in place, as
//!   a stream: a rename would put a regular file where the device or the pipe was.
//! - Anything else (a folder, a socket, a block device) is refused, and so is a file the
//!   same command reads or writes itself (its study file, its table, the files of its
//!   output folder).

use std::fs::File;
use std::io::{BufWriter, Write};
use std::path::{Path, PathBuf};

/// A checked target.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum Target {
    /// A regular file, or nothing yet: replaced whole or not at all.
    File(PathBuf),
    /// A character device or a FIFO: written in place, as a stream.
    Stream(PathBuf),
}

/// A file the command uses itself, which no target may be: its path, and what it is
/// ("the study file").
pub type Protected<'a> = (PathBuf, &'a str);

impl Target {
    /// `path` (named by `flag`, as `--junit`) as a target, checked before anything runs;
    /// `protected` are the files the command reads or writes itself.
    pub fn check(path: &Path, flag: &str, protected: &[Protected]) -> Result<Target, String> {
        use std::os::unix::fs::FileTypeExt;
        let shown = path.display();
        let here = resolved(path);
        if let Some((_, what)) = protected.iter().find(|(p, _)| here.is_some() && resolved(p) == here) {
            return Err(format!("{flag} {shown} is {what}, which this command uses itself: name another file"));
        }
        match std::fs::metadata(path) {
            Ok(m) if m.file_type().is_char_device() || m.file_type().is_fifo() => {
                return Ok(Target::Stream(path.to_path_buf()));
            }
            Ok(m) if m.is_file() => {}
            Ok(m) if m.is_dir() => return Err(format!("{flag} {shown} is a folder: name a file")),
            Ok(_) => {
                return Err(format!(
                    "{flag} {shown} is neither a regular file nor a character device or FIFO: vtb does not replace it"
                ));
            }
            Err(e) if e.kind() == std::io::ErrorKind::NotFound => {}
            Err(e) => return Err(format!("{flag} {shown}: {e}")),
        }
        let dir = path.parent().filter(|p| !p.as_os_str().is_empty()).unwrap_or(Path::new("."));
        if !dir.is_dir() {
            return Err(format!(
                "{flag} {shown}: the folder {} does not exist (vtb creates no folder for {flag})",
                dir.display()
            ));
        }
        if !writable(dir) {
            return Err(format!("{flag} {shown}: the folder {} does not take new files", dir.display()));
        }
        Ok(Target::File(path.to_path_buf()))
    }

    /// `path` as a file vtb writes whole (a table, a chart), checked as [`Target::check`]
    /// checks; a FIFO or a device is refused too, since a whole-file write would put a
    /// regular file in its place.
    pub fn check_file(path: &Path, flag: &str, protected: &[Protected]) -> Result<PathBuf, String> {
        match Self::check(path, flag, protected)? {
            Target::File(p) => Ok(p),
            Target::Stream(p) => Err(format!(
                "{flag} {}: a FIFO or a device, which vtb would replace by the file it writes whole; name a file",
                p.display()
            )),
        }
    }

    pub fn path(&self) -> &Path {
        match self {
            Target::File(p) | Target::Stream(p) => p,
        }
    }

    /// Writes what `body` writes: a file whole or not at all, a stream in place.
    pub fn write(&self, body: impl FnOnce(&mut BufWriter<File>) -> anyhow::Result<()>) -> anyhow::Result<()> {
        match self {
            Target::File(p) => super::atomic::write_atomically(p, |w| body(w)),
            Target::Stream(p) => {
                let stream = File::options().write(true).open(p)?;
                let mut w = BufWriter::new(stream);
                body(&mut w)?;
                w.flush()?;
                Ok(())
            }
        }
        .map_err(|e| e.context(format!("cannot write {}", self.path().display())))
    }
}

/// `path` made absolute with every link resolved, for comparing two paths: the path
/// itself if it exists, else its resolved folder and its name, else (a folder not made
/// yet) the absolute path as written.
fn resolved(path: &Path) -> Option<PathBuf> {
    if let Ok(p) = std::fs::canonicalize(path) {
        return Some(p);
    }
    let dir = path.parent().filter(|p| !p.as_os_str().is_empty()).unwrap_or(Path::new("."));
    if let (Ok(dir), Some(name)) = (std::fs::canonicalize(dir), path.file_name()) {
        return Some(dir.join(name));
    }
    std::path::absolute(path).ok()
}

/// Whether the process may create files in `dir` (`access(2)`, `W_OK`).
pub fn writable(dir: &Path) -> bool {
    use std::os::unix::ffi::OsStrExt;
    let Ok(c) = std::ffi::CString::new(dir.as_os_str().as_bytes()) else { return false };
    // SAFETY: `c` is a valid NUL-terminated path for the duration of the call.
    unsafe { libc::access(c.as_ptr(), libc::W_OK) == 0 }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn scratch(name: &str) -> PathBuf {
        let dir = std::env::temp_dir().join(format!("vtb-target-{}-{name}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        std::fs::create_dir_all(&dir).unwrap();
        dir
    }

    #[test]
    fn each_kind_of_path_is_told_apart() {
        let dir = scratch("kinds");
        let file = dir.join("report.xml");
        assert_eq!(Target::check(&file, "--junit", &[]), Ok(Target::File(file.clone())));
        std::fs::write(&file, "old").unwrap();
        assert_eq!(Target::check(&file, "--junit", &[]), Ok(Target::File(file.clone())));
        assert_eq!(Target::check(Path::new("/dev/null"), "--junit", &[]), Ok(Target::Stream("/dev/null".into())));
        assert!(Target::check(&dir, "--junit", &[]).unwrap_err().contains("is a folder"));
        let missing = dir.join("no/such/folder/report.xml");
        assert!(Target::check(&missing, "--junit", &[]).unwrap_err().contains("does not exist"));
        // The same file by another spelling is still the protected one.
        let study = dir.join("s.toml");
        std::fs::write(&study, "").unwrap();
        let other = dir.join(".").join("s.toml");
        let e = Target::check(&other, "--junit", &[(study.clone(), "the study file")]).unwrap_err();
        assert!(e.contains("is the study file"), "{e}");
        let _ = std::fs::remove_dir_all(&dir);
    }
}
