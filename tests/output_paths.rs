//! Paths vtb writes outside its output folder (`--junit`) and the JSON stream on
//! stdout: checked before any case runs, never replacing what they must not (the study
//! file, the run's own files, a FIFO, a device), and a stdout that cannot take the
//! verdict is an error on stderr with exit 2, not a panic.

mod common;
use common::bin::{code, command, vtb};
use std::path::{Path, PathBuf};

fn scratch(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("vtb-paths-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

/// The paper's four cases, a copy of the shipped study in `dir`.
fn study_in(dir: &Path) -> PathBuf {
    let study = dir.join("s.toml");
    std::fs::copy(Path::new(env!("CARGO_MANIFEST_DIR")).join("studies/paper-table1.toml"), &study).unwrap();
    study
}

fn stderr(o: &std::process::Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

#[test]
fn junit_never_replaces_the_study_or_the_runs_own_files() {
    let dir = scratch("protected");
    let study = study_in(&dir);
    let text = std::fs::read(&study).unwrap();
    let out = dir.join("out");
    let s = study.to_str().unwrap();
    let o = vtb(&["run", s, "--out", out.to_str().unwrap(), "--junit", s, "--quiet"]);
    assert_eq!(code(&o), 2, "{}", stderr(&o));
    assert!(stderr(&o).contains("is the study file"), "{}", stderr(&o));
    assert_eq!(std::fs::read(&study).unwrap(), text, "the study file is untouched");
    assert!(!out.exists(), "refused before anything ran or was made");
    let csv = out.join("peaks.csv");
    let o = vtb(&["run", s, "--out", out.to_str().unwrap(), "--junit", csv.to_str().unwrap(), "--quiet"]);
    assert_eq!(code(&o), 2, "{}", stderr(&o));
    assert!(stderr(&o).contains("which this command uses itself"), "{}", stderr(&o));
    // `vtb check` protects its table and its study the same way.
    let o = vtb(&["run", s, "--out", out.to_str().unwrap(), "--quiet"]);
    assert_eq!(code(&o), 0, "{}", stderr(&o));
    let table = out.join("peaks.parquet");
    let bytes = std::fs::read(&table).unwrap();
    let o = vtb(&["check", table.to_str().unwrap(), "--bounds", s, "--junit", table.to_str().unwrap(), "--quiet"]);
    assert_eq!(code(&o), 2, "{}", stderr(&o));
    assert_eq!(std::fs::read(&table).unwrap(), bytes, "the table is untouched");
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn a_junit_path_that_cannot_be_written_is_refused_before_any_case_runs() {
    let dir = scratch("missing");
    let study = study_in(&dir);
    let out = dir.join("out");
    let junit = dir.join("no-such-folder/junit.xml");
    let o = vtb(&["run", study.to_str().unwrap(), "--out", out.to_str().unwrap(), "--junit", junit.to_str().unwrap()]);
    assert_eq!(code(&o), 2, "{}", stderr(&o));
    assert!(stderr(&o).contains("does not exist"), "{}", stderr(&o));
    assert!(!out.exists() && !junit.parent().unwrap().exists(), "nothing ran, no folder made");
    let o = vtb(&["run", study.to_str().unwrap(), "--out", out.to_str().unwrap(), "--junit", dir.to_str().unwrap()]);
    assert_eq!(code(&o), 2, "a folder is refused: {}", stderr(&o));
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn junit_into_a_fifo_or_stdout_is_a_stream() {
    let dir = scratch("fifo");
    let study = study_in(&dir);
    let fifo = dir.join("junit.fifo");
    assert!(std::process::Command::new("mkfifo").arg(&fifo).status().unwrap().success());
    let reader = {
        let fifo = fifo.clone();
        std::thread::spawn(move || std::fs::read_to_string(fifo).unwrap())
    };
    let out = dir.join("out");
    let o = vtb(&["run", study.to_str().unwrap(), "--out", out.to_str().unwrap(), "--junit", fifo.to_str().unwrap()]);
    assert_eq!(code(&o), 0, "{}", stderr(&o));
    let xml = reader.join().unwrap();
    assert!(xml.contains("<testsuites") && xml.contains("</testsuites>"), "{xml}");
    use std::os::unix::fs::FileTypeExt;
    assert!(std::fs::metadata(&fifo).unwrap().file_type().is_fifo(), "the FIFO is still a FIFO");
    let o = vtb(&["run", study.to_str().unwrap(), "--out", out.to_str().unwrap(), "--junit", "/dev/stdout", "--quiet"]);
    assert_eq!(code(&o), 0, "{}", stderr(&o));
    assert!(String::from_utf8_lossy(&o.stdout).contains("<testsuites"), "the report went to stdout");
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn a_stdout_that_cannot_take_the_json_is_an_error() {
    let dir = scratch("stdout");
    let study = study_in(&dir);
    let out = dir.join("out");
    let args = ["run", study.to_str().unwrap(), "--out", out.to_str().unwrap(), "--json", "--quiet"];
    let full = command().args(args).stdout(std::fs::File::create("/dev/full").unwrap()).output().unwrap();
    assert_eq!(code(&full), 2, "a full device: {}", stderr(&full));
    assert!(stderr(&full).contains("cannot write the JSON"), "{}", stderr(&full));
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn profile_and_plot_outputs_make_no_folder_and_replace_no_fifo() {
    let dir = scratch("profile");
    let study = study_in(&dir);
    let s = study.to_str().unwrap();
    let far = dir.join("not-made/p.csv");
    let o = vtb(&["profile", s, "--case", "0", "--out", far.to_str().unwrap()]);
    assert_eq!(code(&o), 2, "{}", stderr(&o));
    assert!(stderr(&o).contains("does not exist") && !far.parent().unwrap().exists(), "{}", stderr(&o));
    let fifo = dir.join("p.csv");
    assert!(std::process::Command::new("mkfifo").arg(&fifo).status().unwrap().success());
    let o = vtb(&["profile", s, "--case", "0", "--out", fifo.to_str().unwrap()]);
    assert_eq!(code(&o), 2, "{}", stderr(&o));
    use std::os::unix::fs::FileTypeExt;
    assert!(std::fs::metadata(&fifo).unwrap().file_type().is_fifo(), "the FIFO is still a FIFO");
    let o = vtb(&["profile", s, "--case", "0", "--out", dir.join("p2.csv").to_str().unwrap()]);
    assert_eq!(code(&o), 0, "a file in a folder that exists: {}", stderr(&o));
    let sweep = dir.join("sweep.toml");
    let text = "[base]\npreset = \"paper\"\n\n[[axis]]\nname = \"speed_ms\"\nvalues = [20, 30, 40]\n";
    std::fs::write(&sweep, text).unwrap();
    let out = dir.join("out");
    let o = vtb(&["run", sweep.to_str().unwrap(), "--out", out.to_str().unwrap(), "--quiet"]);
    assert_eq!(code(&o), 0, "{}", stderr(&o));
    let table = out.join("peaks.parquet");
    let far = dir.join("not-made/chart");
    let plot = |to: &Path| {
        vtb(&["plot", table.to_str().unwrap(), "--x", "speed_ms", "--y", "rail_acc_ms2", "--out", to.to_str().unwrap()])
    };
    let o = plot(&far);
    assert_eq!(code(&o), 2, "{}", stderr(&o));
    assert!(stderr(&o).contains("does not exist") && !far.parent().unwrap().exists(), "{}", stderr(&o));
    let o = plot(&dir.join("chart"));
    assert_eq!(code(&o), 0, "a chart in a folder that exists: {}", stderr(&o));
    assert!(dir.join("chart.png").is_file() && dir.join("chart.svg").is_file());
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn control_characters_of_a_study_never_reach_the_terminal_or_the_summary() {
    let dir = scratch("control");
    let study = dir.join("s.toml");
    let text = "name = \"ctl\"\ndescription = \"red \\u001B[31m here\"\n[base]\npreset = \"paper\"\n\n\
                [[bound]]\ncolumn = \"rail_acc_ms2\"\nmax = 1000.0\nclause = \"EN \\u001B]0;title\\u0007\"\n";
    std::fs::write(&study, text).unwrap();
    let out = dir.join("out");
    let o = vtb(&["run", study.to_str().unwrap(), "--out", out.to_str().unwrap()]);
    assert_eq!(code(&o), 0, "{}", stderr(&o));
    let summary = std::fs::read_to_string(out.join("summary.md")).unwrap();
    for (what, words) in [("stderr", stderr(&o)), ("summary.md", summary.clone())] {
        assert!(!words.contains('\u{1b}') && !words.contains('\u{7}'), "{what} holds a control character: {words:?}");
    }
    assert!(summary.contains("red \\u{1b}[31m here") && summary.contains("EN \\u{1b}]0;title\\u{7}"), "{summary}");
    let _ = std::fs::remove_dir_all(&dir);
}

/// Every file under `dir`, relative to it, sorted.
fn files_under(dir: &Path) -> Vec<String> {
    let mut out = vec![];
    let mut todo = vec![dir.to_path_buf()];
    while let Some(d) = todo.pop() {
        for e in std::fs::read_dir(&d).unwrap() {
            let p = e.unwrap().path();
            if p.is_dir() {
                todo.push(p);
            } else {
                out.push(p.strip_prefix(dir).unwrap().display().to_string());
            }
        }
    }
    out.sort();
    out
}

/// TEST GOAL: a run, a check, a profile and a plot write nothing but what the user
/// named: run in an empty folder with their own TMPDIR and HOME, the folder afterwards
/// holds the study, the output folder's files, the JUnit reports, the profile's and the
/// plot's files, and TMPDIR and HOME hold nothing (the atomic writes' temporary files are
/// renamed or removed, the run's progress records cleared).
#[test]
fn nothing_is_written_outside_the_named_folders_and_files() {
    let dir = scratch("nothing-else");
    let (tmp, home) = (dir.join("tmp"), dir.join("home"));
    std::fs::create_dir_all(&tmp).unwrap();
    std::fs::create_dir_all(&home).unwrap();
    let study = dir.join("s.toml");
    std::fs::write(&study, common::small_study("s", "[[axis]]\nname = \"speed_ms\"\nvalues = [20.0, 30.0]\n")).unwrap();
    let env = |c: &mut std::process::Command| {
        c.current_dir(&dir).env("TMPDIR", &tmp).env("HOME", &home);
    };
    let runs: [&[&str]; 4] = [
        &["run", "s.toml", "--out", "out", "--junit", "run.xml"],
        &["check", "out/peaks.parquet", "--bounds", "s.toml", "--junit", "check.xml"],
        &["profile", "s.toml", "--case", "0", "--out", "profile.csv"],
        &["plot", "out/peaks.parquet", "--x", "speed_ms", "--y", "bridge_disp_mm", "--out", "plot"],
    ];
    for args in runs {
        let mut c = command();
        c.args(args);
        env(&mut c);
        let o = c.output().unwrap();
        assert!(matches!(code(&o), 0 | 3), "{args:?}: {}", stderr(&o));
    }
    let files = files_under(&dir);
    let outside: Vec<&String> = files
        .iter()
        .filter(|f| {
            let named = ["s.toml", "run.xml", "check.xml", "profile.csv", "profile.parquet", "plot.png", "plot.svg"];
            !(f.starts_with("out/") || named.contains(&f.as_str()))
        })
        .collect();
    assert!(outside.is_empty(), "written outside what was named: {outside:?} (all: {files:?})");
    assert!(files.iter().any(|f| f == "out/peaks.parquet") && files.iter().any(|f| f == "profile.csv"), "{files:?}");
    assert!(!files.iter().any(|f| f.contains(".tmp") || f.contains("progress/")), "leftovers: {files:?}");
}

/// TEST GOAL: `--json` with stdout closed (`>&-`) is an error on stderr and exit 2 before
/// any case runs, not a verdict lost with exit 0; `> /dev/null` is the user's choice and
/// runs.
#[test]
fn json_on_a_closed_stdout_is_an_error() {
    let dir = scratch("closed-stdout");
    let study = dir.join("s.toml");
    std::fs::write(&study, common::small_study("s", "")).unwrap();
    let run = |redirect: &str| {
        let line = format!(
            "'{}' run '{}' --out '{}' --json {redirect}",
            common::bin::VTB,
            study.display(),
            dir.join("out").display()
        );
        std::process::Command::new("sh").args(["-c", &line]).output().unwrap()
    };
    let closed = run(">&-");
    assert_eq!(code(&closed), 2, "{}", stderr(&closed));
    assert!(stderr(&closed).contains("stdout is closed"), "{}", stderr(&closed));
    assert!(!dir.join("out").exists(), "nothing ran");
    let null = run("> /dev/null");
    assert_eq!(code(&null), 0, "{}", stderr(&null));
}
