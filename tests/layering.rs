//! The folders of `src/` import one another in one direction only.
//!
//! Reads every `crate::` path in `src/` (in `use` lines and in code, `crate::{a, b}`
//! groups included) and draws an arrow from the file's folder (or root file: `cli`,
//! `signal`) to the folder it names. Fails on any cycle between folders, and on any
//! arrow that points up the layer list below, which is the architecture in one place:
//! a folder may use what stands below it, never what stands above. Inside every folder
//! the same holds for its parts (its files and sub-folders, `mod.rs` aside): no two of
//! them import each other, directly or around a circle.

use std::collections::{BTreeMap, BTreeSet};
use std::path::{Path, PathBuf};

/// Lowest first. A folder imports only folders of lower layers (or of its own layer,
/// if no cycle results; there are none today).
const LAYERS: &[&[&str]] = &[
    &["linalg", "signal"],
    &["model"],
    &["response"],
    &["multibody", "fe"],
    &["solve"],
    &["study"],
    &["report"],
    &["run"],
    &["cli"],
    &["app"],
];

fn rust_files(dir: &Path, out: &mut Vec<PathBuf>) {
    for entry in std::fs::read_dir(dir).expect("src/ is readable") {
        let path = entry.expect("a folder entry").path();
        if path.is_dir() {
            rust_files(&path, out);
        } else if path.extension().is_some_and(|e| e == "rs") {
            out.push(path);
        }
    }
}

/// The folder (or root file) `file` belongs to; `None` for the crate root files.
fn unit_of(src: &Path, file: &Path) -> Option<String> {
    let rel = file.strip_prefix(src).ok()?;
    let mut parts = rel.components();
    let first = parts.next()?.as_os_str().to_string_lossy().into_owned();
    if parts.next().is_some() {
        return Some(first);
    }
    let stem = first.trim_end_matches(".rs").to_string();
    (stem != "lib" && stem != "main").then_some(stem)
}

/// The top-level names that `crate::` paths in `text` start with.
fn crate_names(text: &str) -> BTreeSet<String> {
    let ident = |s: &str| s.chars().take_while(|c| c.is_alphanumeric() || *c == '_').collect::<String>();
    let mut names = BTreeSet::new();
    let code: String = text.lines().filter(|l| !l.trim_start().starts_with("//")).collect::<Vec<_>>().join("\n");
    for (at, _) in code.match_indices("crate::") {
        let rest = &code[at + "crate::".len()..];
        if let Some(group) = rest.strip_prefix('{') {
            // The items of the group at its top level: `crate::{a::X, b, c::{D, E}}`.
            let (mut depth, mut item_start) = (0usize, true);
            for (i, c) in group.char_indices() {
                match c {
                    '{' => depth += 1,
                    '}' if depth == 0 => break,
                    '}' => depth -= 1,
                    ',' if depth == 0 => item_start = true,
                    c if item_start && !c.is_whitespace() => {
                        names.insert(ident(&group[i..]));
                        item_start = false;
                    }
                    _ => {}
                }
            }
        } else {
            names.insert(ident(rest));
        }
    }
    names
}

fn arrows() -> BTreeMap<String, BTreeSet<String>> {
    let src = Path::new(env!("CARGO_MANIFEST_DIR")).join("src");
    let mut files = vec![];
    rust_files(&src, &mut files);
    let units: BTreeSet<String> = files.iter().filter_map(|f| unit_of(&src, f)).collect();
    let mut graph: BTreeMap<String, BTreeSet<String>> = BTreeMap::new();
    for f in &files {
        let Some(from) = unit_of(&src, f) else { continue };
        let text = std::fs::read_to_string(f).expect("a source file is text");
        let targets = graph.entry(from.clone()).or_default();
        for name in crate_names(&text) {
            if name != from && units.contains(&name) {
                targets.insert(name);
            }
        }
    }
    graph
}

/// A cycle through `graph`, if there is one, as the folders on it.
fn find_cycle(graph: &BTreeMap<String, BTreeSet<String>>) -> Option<Vec<String>> {
    fn visit(
        n: &str,
        graph: &BTreeMap<String, BTreeSet<String>>,
        path: &mut Vec<String>,
        done: &mut BTreeSet<String>,
    ) -> Option<Vec<String>> {
        if let Some(k) = path.iter().position(|p| p == n) {
            let mut cycle = path[k..].to_vec();
            cycle.push(n.to_string());
            return Some(cycle);
        }
        if done.contains(n) {
            return None;
        }
        path.push(n.to_string());
        for next in graph.get(n).into_iter().flatten() {
            if let Some(c) = visit(next, graph, path, done) {
                return Some(c);
            }
        }
        path.pop();
        done.insert(n.to_string());
        None
    }
    let mut done = BTreeSet::new();
    graph.keys().find_map(|n| visit(n, graph, &mut vec![], &mut done))
}

#[test]
fn the_scanner_reads_paths_and_groups() {
    let names = crate_names(
        "use crate::model::Case;\nuse crate::{fe::Mesh, linalg::{A, B}, solve};\n// crate::app in a comment\nlet x = crate::signal::f();",
    );
    let want: BTreeSet<String> = ["model", "fe", "linalg", "solve", "signal"].iter().map(|s| s.to_string()).collect();
    assert_eq!(names, want);
    let cyclic: BTreeMap<String, BTreeSet<String>> = [
        ("a".to_string(), ["b".to_string()].into()),
        ("b".to_string(), ["c".to_string()].into()),
        ("c".to_string(), ["a".to_string()].into()),
    ]
    .into();
    assert_eq!(find_cycle(&cyclic), Some(vec!["a".into(), "b".into(), "c".into(), "a".into()]));
}

#[test]
fn no_import_cycle_between_folders() {
    let graph = arrows();
    assert!(graph.len() >= 10, "the scan found the folders of src/: {graph:?}");
    if let Some(cycle) = find_cycle(&graph) {
        panic!("folders import each other in a cycle: {}", cycle.join(" -> "));
    }
}

#[test]
fn imports_point_down_the_layers() {
    let layer_of = |n: &str| LAYERS.iter().position(|l| l.contains(&n));
    let mut wrong = vec![];
    for (from, targets) in arrows() {
        let Some(a) = layer_of(&from) else {
            wrong.push(format!("`{from}` is in no layer of tests/layering.rs: place it"));
            continue;
        };
        for to in targets {
            match layer_of(&to) {
                Some(b) if b < a || (b == a && from != to) => {}
                _ => wrong.push(format!("{from} (layer {a}) imports {to}, which is not below it")),
            }
        }
    }
    assert!(wrong.is_empty(), "{}", wrong.join("\n"));
}

/// The module path of a file of `src/`: `report/table/rows.rs` -> `[report, table, rows]`,
/// `report/table/mod.rs` -> `[report, table]`.
fn module_of(src: &Path, file: &Path) -> Vec<String> {
    let rel = file.strip_prefix(src).expect("a file of src/");
    let mut parts: Vec<String> = rel.components().map(|c| c.as_os_str().to_string_lossy().into_owned()).collect();
    let last = parts.pop().unwrap_or_default();
    let stem = last.trim_end_matches(".rs");
    if stem != "mod" && stem != "lib" {
        parts.push(stem.to_string());
    }
    parts
}

/// Every module path that `text` (the code of `module`, its tests left out) names:
/// `crate::a::b`, `super::b` and `self::b`, made absolute (a `mod.rs` is its folder's
/// module, so `super` from it and from a file beside it lead to different places).
fn named_paths(module: &[String], text: &str) -> Vec<Vec<String>> {
    let code = text.split("#[cfg(test)]").next().unwrap_or(text);
    let code: String = code.lines().filter(|l| !l.trim_start().starts_with("//")).collect::<Vec<_>>().join("\n");
    let ident = |s: &str| s.chars().take_while(|c| c.is_alphanumeric() || *c == '_').collect::<String>();
    let mut out = vec![];
    for (at, _) in code.char_indices() {
        let rest = &code[at..];
        let Some(head) = ["crate::", "super::", "self::"].into_iter().find(|h| rest.starts_with(h)) else { continue };
        let before = code[..at].chars().next_back();
        if before.is_some_and(|c| c.is_alphanumeric() || c == '_' || c == ':') {
            continue;
        }
        let mut path = module.to_vec();
        match head {
            "crate::" => path.clear(),
            "super::" => {
                path.pop();
            }
            _ => {}
        }
        // The path's names, up to the first piece that is more than a name.
        let mut names = vec![];
        for piece in rest[head.len()..].split("::") {
            let name = ident(piece);
            let whole = name.len() == piece.len();
            if !name.is_empty() {
                names.push(name);
            }
            if !whole {
                break;
            }
        }
        let mut names = names.into_iter().peekable();
        while names.peek().is_some_and(|s| s == "super") {
            path.pop();
            names.next();
        }
        path.extend(names);
        out.push(path);
    }
    out
}

/// For folder `folder` of `src/`: an arrow between two of its parts (its files but
/// `mod.rs`, and its sub-folders) when code in the first names the second.
fn part_arrows(src: &Path, folder: &[String], files: &[PathBuf]) -> BTreeMap<String, BTreeSet<String>> {
    let mut graph: BTreeMap<String, BTreeSet<String>> = BTreeMap::new();
    let parts: BTreeSet<String> = files
        .iter()
        .map(|f| module_of(src, f))
        .filter(|m| m.len() > folder.len() && m.starts_with(folder))
        .map(|m| m[folder.len()].clone())
        .collect();
    for f in files {
        let module = module_of(src, f);
        if module.len() <= folder.len() || !module.starts_with(folder) {
            continue;
        }
        let from = module[folder.len()].clone();
        let text = std::fs::read_to_string(f).expect("a source file is text");
        let targets = graph.entry(from.clone()).or_default();
        for path in named_paths(&module, &text) {
            if path.len() > folder.len() && path.starts_with(folder) {
                let to = &path[folder.len()];
                if *to != from && parts.contains(to) {
                    targets.insert(to.clone());
                }
            }
        }
    }
    graph
}

#[test]
fn the_part_scanner_makes_paths_absolute() {
    let module: Vec<String> = ["report", "table", "rows"].map(String::from).into();
    let paths = named_paths(
        &module,
        "use super::spill::RowAt;\nuse crate::report::verdict::bounds::X;\nlet y = self::inner::f();\nuse super::super::atomic;",
    );
    let want: Vec<Vec<String>> = [
        vec!["report", "table", "spill", "RowAt"],
        vec!["report", "verdict", "bounds", "X"],
        vec!["report", "table", "rows", "inner", "f"],
        vec!["report", "atomic"],
    ]
    .iter()
    .map(|p| p.iter().map(|s| s.to_string()).collect())
    .collect();
    assert_eq!(paths, want);
}

/// Inside every folder too, no two files (or sub-folders) import each other, directly
/// or around a circle: each folder is a stack of its parts.
#[test]
fn no_import_cycle_inside_a_folder() {
    let src = Path::new(env!("CARGO_MANIFEST_DIR")).join("src");
    let mut files = vec![];
    rust_files(&src, &mut files);
    let mut folders: BTreeSet<Vec<String>> = BTreeSet::new();
    for f in &files {
        let mut m = module_of(&src, f);
        m.pop();
        while !m.is_empty() {
            folders.insert(m.clone());
            m.pop();
        }
    }
    assert!(folders.contains(&vec!["report".to_string(), "table".to_string()]), "{folders:?}");
    let mut cycles = vec![];
    for folder in &folders {
        if let Some(cycle) = find_cycle(&part_arrows(&src, folder, &files)) {
            cycles.push(format!("in src/{}/: {}", folder.join("/"), cycle.join(" -> ")));
        }
    }
    assert!(cycles.is_empty(), "parts of a folder import each other in a cycle:\n{}", cycles.join("\n"));
}
