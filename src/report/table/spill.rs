//! Rows of bytes kept out of memory while a table fills: appended to a file that has no
//! name (removed as soon as it is open, so that a killed run leaves nothing behind) or,
//! for a table made without an output folder, to a buffer. Each row is read back by
//! where it went ([`RowAt`]); a row that could not be written (a full disk) is held in
//! memory instead, so that no row is lost.
//!
//! The peak table's numbers beyond what the report reads (the peak times, the extra
//! bridge points, the vehicles of a train) go here: at the case limit a wide table's
//! numbers are tens of MB that the report never reads, and that the table's files only
//! need a few thousand rows at a time (`docs/benchmarks.md`, "The table spilled").

use std::fs::{File, OpenOptions};
use std::io::{Read, Seek, SeekFrom, Write};
use std::path::{Path, PathBuf};
use std::sync::Mutex;

/// Where the rows are.
#[derive(Debug)]
enum Store {
    Memory(Vec<u8>),
    File {
        file: Mutex<File>,
        /// Bytes written whole so far: the next row goes there.
        len: u64,
        /// The file's path, if it could not be removed while open (removed when dropped).
        path: Option<PathBuf>,
    },
}

/// Rows of bytes, appended and read back.
#[derive(Debug)]
pub struct RowSpill {
    store: Store,
    /// Rows that could not be written.
    held: Vec<Box<[u8]>>,
}

/// Where one row is: 16 bytes.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum RowAt {
    Stored { offset: u64, len: u32 },
    Held(u32),
}

impl RowSpill {
    /// Rows kept in a buffer.
    pub fn in_memory() -> Self {
        Self { store: Store::Memory(vec![]), held: vec![] }
    }

    /// Rows kept in a file in `dir` that no one else sees: it has no name once open.
    pub fn in_folder(dir: &Path) -> std::io::Result<Self> {
        let stamp = std::time::SystemTime::now().duration_since(std::time::UNIX_EPOCH).map_or(0, |d| d.as_nanos());
        let path = dir.join(format!(".rows-{}-{stamp}.spill", std::process::id()));
        let file = OpenOptions::new().read(true).write(true).create_new(true).open(&path)?;
        // On a file system that cannot remove an open file, it goes when the spill does.
        let path = std::fs::remove_file(&path).err().map(|_| path);
        Ok(Self { store: Store::File { file: Mutex::new(file), len: 0, path }, held: vec![] })
    }

    /// Appends `row`; where it went. A row the file cannot take is held in memory.
    pub fn push(&mut self, row: &[u8]) -> RowAt {
        let Ok(len) = u32::try_from(row.len()) else { return self.hold(row) };
        match &mut self.store {
            Store::Memory(bytes) => {
                let offset = bytes.len() as u64;
                bytes.extend_from_slice(row);
                RowAt::Stored { offset, len }
            }
            Store::File { file, len: end, .. } => {
                let file = file.get_mut().unwrap_or_else(|p| p.into_inner());
                // A write cut short leaves bytes past `end` that the next row overwrites.
                match file.seek(SeekFrom::Start(*end)).and_then(|_| file.write_all(row)) {
                    Ok(()) => {
                        let offset = *end;
                        *end += u64::from(len);
                        RowAt::Stored { offset, len }
                    }
                    Err(_) => self.hold(row),
                }
            }
        }
    }

    fn hold(&mut self, row: &[u8]) -> RowAt {
        self.held.push(row.into());
        RowAt::Held((self.held.len() - 1) as u32)
    }

    /// The row at `at`, into `out` (cleared first).
    pub fn read(&self, at: RowAt, out: &mut Vec<u8>) -> std::io::Result<()> {
        out.clear();
        match at {
            RowAt::Held(k) => out.extend_from_slice(&self.held[k as usize]),
            RowAt::Stored { offset, len } => match &self.store {
                Store::Memory(bytes) => {
                    let start = offset as usize;
                    out.extend_from_slice(&bytes[start..start + len as usize]);
                }
                Store::File { file, .. } => {
                    let mut file = file.lock().unwrap_or_else(|p| p.into_inner());
                    out.resize(len as usize, 0);
                    file.seek(SeekFrom::Start(offset))?;
                    file.read_exact(out)?;
                }
            },
        }
        Ok(())
    }

    /// How many rows are held in memory because the file could not take them.
    pub fn held(&self) -> usize {
        self.held.len()
    }
}

impl Drop for RowSpill {
    fn drop(&mut self) {
        if let Store::File { path: Some(path), .. } = &self.store {
            let _ = std::fs::remove_file(path);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn rows() -> Vec<Vec<u8>> {
        (0..50u8).map(|i| (0..i * 7 % 23).map(|j| i ^ j).collect()).collect()
    }

    #[test]
    fn rows_read_back_as_written_from_memory_and_from_a_file_with_no_name() {
        let dir = std::env::temp_dir().join(format!("vtb-spill-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        for mut spill in [RowSpill::in_memory(), RowSpill::in_folder(&dir).unwrap()] {
            let at: Vec<RowAt> = rows().iter().map(|r| spill.push(r)).collect();
            // The file is gone from the folder while the spill still reads it.
            assert_eq!(std::fs::read_dir(&dir).unwrap().count(), 0);
            let mut out = vec![];
            for (k, r) in rows().iter().enumerate().rev() {
                spill.read(at[k], &mut out).unwrap();
                assert_eq!(&out, r, "row {k}");
            }
            assert_eq!(spill.held(), 0);
        }
        std::fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn a_row_the_file_cannot_take_is_held() {
        let dir = std::env::temp_dir().join(format!("vtb-spill-full-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let mut spill = RowSpill::in_folder(&dir).unwrap();
        let first = spill.push(b"abc");
        // A file that refuses writes, as a full disk does.
        if let Store::File { file, .. } = &mut spill.store {
            *file.get_mut().unwrap() = File::open(std::env::current_exe().unwrap()).unwrap();
        }
        let second = spill.push(b"defg");
        assert_eq!(second, RowAt::Held(0));
        let mut out = vec![];
        spill.read(second, &mut out).unwrap();
        assert_eq!(out, b"defg");
        assert!(matches!(first, RowAt::Stored { offset: 0, len: 3 }));
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
