//! Malformed and unphysical study files are refused with a message that says where and why.
//!
//! TEST GOAL: every file in `tests/bad_studies/` makes `vtb run FILE --dry-run` exit 2
//! (a usage error: nothing runs), never panic, and print each fragment its `# expect:`
//! lines name: the file, line and column of the place to edit, and what is wrong.
//! Reference: the files' own stated expectations (written for each mistake by hand).

mod common;
use std::path::Path;

#[test]
fn every_bad_study_is_refused_with_its_message() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/bad_studies");
    let mut files: Vec<_> = std::fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| e == "toml"))
        .collect();
    files.sort();
    assert!(files.len() >= 25, "at least 25 bad studies, found {}", files.len());
    let mut wrong = vec![];
    for file in &files {
        let text = std::fs::read_to_string(file).unwrap();
        let expected: Vec<&str> = text.lines().filter_map(|l| l.strip_prefix("# expect: ")).collect();
        assert!(!expected.is_empty(), "{} says what it expects", file.display());
        let o = common::bin::command()
            .args(["run", file.to_str().unwrap(), "--dry-run"])
            .current_dir(&dir)
            .output()
            .unwrap();
        let err = String::from_utf8_lossy(&o.stderr);
        let name = file.file_name().unwrap().to_string_lossy();
        if o.status.code() != Some(2) {
            wrong.push(format!("{name}: exit {:?}, expected 2\n{err}", o.status.code()));
        }
        if err.contains("panicked") || !o.stdout.is_empty() {
            wrong.push(format!("{name}: panicked or printed cases\n{err}"));
        }
        for fragment in expected {
            if !err.contains(fragment) {
                wrong.push(format!("{name}: message lacks `{fragment}`:\n{err}"));
            }
        }
    }
    assert!(wrong.is_empty(), "{}", wrong.join("\n\n"));
}
