//! What CI reads from a run: the closing lines, `--quiet`, `--json`, `--junit`,
//! `--deny-warnings`; and the tables' form: case names that are text, warnings given once,
//! times without float noise, Parquet key-value metadata.
//!
//! TEST GOAL: the real binary on a small study with two bounds (one broken, one held) and
//! a study-wide time-step warning; the outputs are parsed (JSON by serde_json, the JUnit
//! XML by quick-xml, the tables by polars) and checked against the table itself.
//! Reference: README, "Verdicts for CI" (the JSON schema, the JUnit layout).

mod common;
use common::bin::{code, vtb};

use polars::prelude::*;
use std::path::{Path, PathBuf};
use std::process::Output;

fn err(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

/// Two irregularity types x two speeds; the rail bound is set between the second and the
/// third largest rail acceleration, so that two cases break it; the bridge bound holds.
const REST: &str = r#"
[[axis]]
name = "irregularity"
values = ["smooth", "dip"]
[[axis]]
name = "speed_ms"
values = [20, 30]
[[bound]]
column = "rail_acc_ms2"
max = RAIL_MAX
clause = "made-up limit for the test"
[[bound]]
column = "bridge_disp_mm"
max = 100.0
"#;

fn study(dir: &Path, rail_max: f64) -> PathBuf {
    let p = dir.join(format!("ci-{rail_max}.toml"));
    std::fs::write(&p, common::small_study("ci", &REST.replace("RAIL_MAX", &rail_max.to_string()))).unwrap();
    p
}

fn frame(path: &Path) -> DataFrame {
    ParquetReader::new(std::fs::File::open(path).unwrap()).finish().unwrap()
}

/// A limit that the two largest of `values` exceed and the others do not.
fn limit_between(values: &[f64]) -> f64 {
    let mut sorted = values.to_vec();
    sorted.sort_by(|a, b| b.total_cmp(a));
    assert!(sorted[1] > sorted[2], "{values:?}");
    0.5 * (sorted[1] + sorted[2])
}

const NAMES: [&str; 4] = ["smooth speed_ms=20", "smooth speed_ms=30", "dip speed_ms=20", "dip speed_ms=30"];

/// The rail accelerations of the four cases (in the order of [`NAMES`]), from a first run.
fn rail_accelerations(dir: &Path) -> Vec<f64> {
    let out = dir.join("probe");
    let o = vtb(&["run", study(dir, 1e9).to_str().unwrap(), "--out", out.to_str().unwrap(), "--quiet"]);
    assert_eq!(code(&o), 0, "{}", err(&o));
    frame(&out.join("peaks.parquet"))
        .column("rail_acc_ms2")
        .unwrap()
        .f64()
        .unwrap()
        .iter()
        .map(Option::unwrap)
        .collect()
}

#[test]
fn the_run_ends_with_one_line_per_bound_and_a_verdict() {
    let dir = common::scratch("ci", "lines");
    let rail = rail_accelerations(&dir);
    let limit = limit_between(&rail);
    let s = study(&dir, limit);
    let out = dir.join("out");
    let o = vtb(&["run", s.to_str().unwrap(), "--out", out.to_str().unwrap()]);
    assert_eq!(code(&o), 3, "{}", err(&o));
    let e = err(&o);
    let lines: Vec<&str> = e.lines().collect();
    let worst = NAMES[(0..4).max_by(|&a, &b| rail[a].total_cmp(&rail[b])).unwrap()];
    let rail_line = lines.iter().find(|l| l.starts_with("bound rail_acc_ms2")).expect("a line for the rail bound");
    assert!(
        rail_line.starts_with(&format!(
            "bound rail_acc_ms2 <= {limit} (made-up limit for the test): EXCEEDED in 2 of 4 cases, worst {worst} = "
        )),
        "{rail_line}"
    );
    let bridge_line =
        lines.iter().find(|l| l.starts_with("bound bridge_disp_mm")).expect("a line for the bridge bound");
    assert!(bridge_line.starts_with("bound bridge_disp_mm <= 100: ok, 4 cases checked, closest "), "{bridge_line}");
    assert!(
        lines.last().unwrap().starts_with("verdict: FAIL (bounds) (exit 3): ci: 4 cases, 1 of 2 bounds held"),
        "{e}"
    );
    // Nothing on stdout without --json; no line per violation.
    assert!(o.stdout.is_empty());
    assert!(!e.contains("bound exceeded: case"), "{e}");

    // --quiet: the verdict and nothing else, also when resuming a finished run.
    for extra in [&[][..], &["--resume"][..]] {
        let mut args = vec!["run", s.to_str().unwrap(), "--out", dir.to_str().unwrap(), "--quiet"];
        args[3] = out.to_str().unwrap();
        args.extend_from_slice(extra);
        let quiet = vtb(&args);
        assert_eq!(code(&quiet), 3);
        let q = err(&quiet);
        assert_eq!(q.lines().count(), 1, "{extra:?}: {q}");
        assert!(q.starts_with("verdict: FAIL (bounds) (exit 3)"), "{q}");
    }
}

#[test]
fn json_and_junit_say_what_the_table_says() {
    let dir = common::scratch("ci", "json");
    let rail = rail_accelerations(&dir);
    let limit = limit_between(&rail);
    let s = study(&dir, limit);
    let out = dir.join("out");
    let junit = dir.join("report.xml");
    let o = vtb(&[
        "run",
        s.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
        "--json",
        "--junit",
        junit.to_str().unwrap(),
    ]);
    assert_eq!(code(&o), 3, "{}", err(&o));
    let doc: serde_json::Value = serde_json::from_slice(&o.stdout).expect("stdout is one JSON document");
    assert_eq!(doc["schema"], "vtb-verdict/1");
    assert_eq!(doc["outcome"], "bound_exceeded");
    assert_eq!(doc["exit_code"], 3);
    assert_eq!(doc["study"], "ci");
    assert_eq!(doc["cases"], 4);
    let bounds = doc["bounds"].as_array().unwrap();
    assert_eq!(bounds.len(), 2);
    assert_eq!(bounds[0]["column"], "rail_acc_ms2");
    assert_eq!(bounds[0]["violations"], 2);
    assert_eq!(bounds[0]["passed"], false);
    assert_eq!(bounds[1]["passed"], true);
    assert_eq!(bounds[1]["checked"], 4);
    let violations = doc["violations"].as_array().unwrap();
    assert_eq!(violations.len(), 2);
    // Each violation's value is the table's, to the bit.
    let table = frame(&out.join("peaks.parquet"));
    let names: Vec<&str> = table.column("case").unwrap().str().unwrap().iter().map(Option::unwrap).collect();
    for v in violations {
        let row = names.iter().position(|n| *n == v["case"].as_str().unwrap()).expect("a case of the table");
        assert_eq!(v["value"].as_f64().unwrap(), rail[row]);
        assert_eq!(v["kind"], "above");
        assert_eq!(v["limit"].as_f64().unwrap(), limit);
        assert!(rail[row] > limit, "{}", names[row]);
    }
    assert_eq!(doc["failed_cases"].as_array().unwrap().len(), 0);
    let warnings = doc["warnings"].as_array().unwrap();
    assert!(warnings.iter().any(|w| w["kind"] == "coarse_for_frequency" && w["every_case"] == true), "{warnings:?}");
    for key in ["peaks_parquet", "peaks_csv", "summary", "manifest", "junit"] {
        let p = doc["outputs"][key].as_str().unwrap_or_else(|| panic!("outputs.{key}"));
        assert!(Path::new(p).is_file(), "{key}: {p}");
    }

    // The JUnit report: testsuites > testsuite > testcase, counts that add up, one failure
    // per violation, a passing case for the bound that held.
    let xml = std::fs::read_to_string(&junit).unwrap();
    let report = parse_junit(&xml);
    assert_eq!(report.root, "testsuites");
    assert_eq!(report.suites, 1);
    assert_eq!(report.testcases.len(), report.suite_tests, "tests= counts the test cases");
    assert_eq!(report.failures, 2);
    assert_eq!(report.suite_failures, 2);
    assert_eq!(report.total_tests, report.testcases.len());
    assert_eq!((report.errors, report.total_errors), (0, 0));
    assert!(report.testcases.iter().any(|(name, failed)| name == "bound 2: bridge_disp_mm <= 100" && !failed));
    let failed: Vec<&String> = report.testcases.iter().filter(|(_, f)| *f).map(|(n, _)| n).collect();
    assert_eq!(failed.len(), 2);
    for (row, name) in NAMES.iter().enumerate().filter(|(row, _)| rail[*row] > limit) {
        assert!(
            failed.iter().any(|n| **n == format!("bound 1: rail_acc_ms2 <= {limit} / case {name}")),
            "{row}: {failed:?}"
        );
    }

    // `vtb check` says the same, with the table's path among the outputs.
    let c = vtb(&["check", out.join("peaks.parquet").to_str().unwrap(), "--bounds", s.to_str().unwrap(), "--json"]);
    assert_eq!(code(&c), 3);
    let checked: serde_json::Value = serde_json::from_slice(&c.stdout).unwrap();
    assert_eq!(checked["violations"], doc["violations"]);
    assert_eq!(checked["bounds"], doc["bounds"]);
    assert_eq!(checked["warnings"], doc["warnings"], "the table is the study's: its warnings apply");

    // --dry-run has no verdict to print: refused with --json.
    let dry = vtb(&["run", s.to_str().unwrap(), "--dry-run", "--json"]);
    assert_eq!(code(&dry), 2);
    assert_eq!(serde_json::from_slice::<serde_json::Value>(&dry.stdout).unwrap()["outcome"], "error");
    // A bad argument too.
    let bad_arg = vtb(&["run", s.to_str().unwrap(), "--shard", "5/3", "--json"]);
    assert_eq!(code(&bad_arg), 2);
    assert_eq!(serde_json::from_slice::<serde_json::Value>(&bad_arg.stdout).unwrap()["outcome"], "error");

    // An input error is JSON too, with exit 2.
    let bad = vtb(&["check", "/no/such/peaks.parquet", "--bounds", s.to_str().unwrap(), "--json"]);
    assert_eq!(code(&bad), 2);
    let e: serde_json::Value = serde_json::from_slice(&bad.stdout).unwrap();
    assert_eq!(e["outcome"], "error");
    assert!(e["error"].as_str().unwrap().contains("/no/such/peaks.parquet"));
}

#[test]
fn deny_warnings_fails_a_run_that_would_pass() {
    let dir = common::scratch("ci", "deny");
    let s = study(&dir, 1e9);
    let o = vtb(&["run", s.to_str().unwrap(), "--out", dir.join("a").to_str().unwrap()]);
    assert_eq!(code(&o), 0, "{}", err(&o));
    assert!(err(&o).contains("warning: run.time_step_s"), "the study warns: {}", err(&o));
    let junit = dir.join("deny.xml");
    let denied = vtb(&[
        "run",
        s.to_str().unwrap(),
        "--out",
        dir.join("b").to_str().unwrap(),
        "--deny-warnings",
        "--quiet",
        "--junit",
        junit.to_str().unwrap(),
    ]);
    assert_eq!(code(&denied), 3, "{}", err(&denied));
    assert!(err(&denied).starts_with("verdict: FAIL (warnings denied) (exit 3)"), "{}", err(&denied));
    let report = parse_junit(&std::fs::read_to_string(&junit).unwrap());
    assert!(report.testcases.iter().any(|(n, f)| n == "warning coarse_for_frequency" && *f), "{:?}", report.testcases);
    // The same for `vtb check` on that table.
    let table = dir.join("a/peaks.parquet");
    assert_eq!(code(&vtb(&["check", table.to_str().unwrap(), "--bounds", s.to_str().unwrap(), "--deny-warnings"])), 3);
    assert_eq!(code(&vtb(&["check", table.to_str().unwrap(), "--bounds", s.to_str().unwrap()])), 0);
}

#[test]
fn tables_read_well_everywhere() {
    let dir = common::scratch("ci", "tables");
    let s = study(&dir, 1e9);
    let out = dir.join("out");
    let o = vtb(&["run", s.to_str().unwrap(), "--out", out.to_str().unwrap()]);
    assert_eq!(code(&o), 0, "{}", err(&o));

    // The case column is text when a reader infers the types of the CSV.
    let csv = CsvReadOptions::default()
        .with_has_header(true)
        .try_into_reader_with_file_path(Some(out.join("peaks.csv")))
        .unwrap()
        .finish()
        .unwrap();
    assert_eq!(csv.column("case").unwrap().dtype(), &DataType::String);
    let names: Vec<&str> = csv.column("case").unwrap().str().unwrap().iter().map(Option::unwrap).collect();
    assert_eq!(names, NAMES);

    // The study-wide time-step warning is given once (console, summary), not in every row.
    let warned = err(&o).matches("warning: run.time_step_s").count();
    assert_eq!(warned, 1, "{}", err(&o));
    let summary = std::fs::read_to_string(out.join("summary.md")).unwrap();
    assert_eq!(summary.matches("## Warnings").count(), 1);
    assert!(summary.contains("(every case)"), "{summary}");
    let messages: Vec<Option<&str>> = csv.column("message").unwrap().str().unwrap().iter().collect();
    assert!(messages.iter().all(|m| m.is_none_or(|m| !m.contains("run.time_step_s"))), "{messages:?}");

    // Peak times are step times (5 ms here) with no float noise: at most 3 decimals.
    let text = std::fs::read_to_string(out.join("peaks.csv")).unwrap();
    let header: Vec<&str> = text.lines().next().unwrap().split(',').collect();
    let times: Vec<usize> = (0..header.len()).filter(|&i| header[i].ends_with("_t_s")).collect();
    assert!(times.len() > 10);
    for line in text.lines().skip(1) {
        // The message column is empty here, so commas split the fields.
        let fields: Vec<&str> = line.split(',').collect();
        for &i in &times {
            let decimals = fields[i].split_once('.').map_or(0, |(_, d)| d.len());
            assert!(decimals <= 3, "{} = {} has float noise", header[i], fields[i]);
        }
    }

    // Parquet key-value metadata: version, study, fingerprint, each column's unit and words.
    let meta: Vec<(String, String)> =
        vtb::report::table::parquet::read_parquet_metadata(&out.join("peaks.parquet")).unwrap();
    let get = |k: &str| meta.iter().find(|(key, _)| key == k).map(|(_, v)| v.clone()).unwrap_or_else(|| panic!("{k}"));
    assert_eq!(get("vtb.version"), env!("CARGO_PKG_VERSION"));
    assert_eq!(get("vtb.study"), "ci");
    let study = vtb::study::Study::load(&s).unwrap();
    assert_eq!(get("vtb.study_fingerprint"), vtb::study::fingerprint::study_fingerprint(&study));
    let columns: serde_json::Value = serde_json::from_str(&get("vtb.columns")).unwrap();
    assert_eq!(columns["bridge_acc_ms2"]["unit"], "m/s²");
    assert_eq!(columns["contact_front_max_kn"]["unit"], "kN");
    assert_eq!(columns["speed_ms"]["unit"], "m/s");
    assert_eq!(columns["bridge_daf"]["unit"], "1");
    assert!(columns["rail_acc_ms2_t_s"]["description"].as_str().unwrap().starts_with("Time of the peak"));
    let width = frame(&out.join("peaks.parquet")).width();
    assert_eq!(columns.as_object().unwrap().len(), width, "every column is described");
}

#[test]
fn the_paper_study_shows_the_papers_values_beside_vtbs() {
    let dir = common::scratch("ci", "paper");
    let study = Path::new(env!("CARGO_MANIFEST_DIR")).join("studies/paper-table1.toml");
    let out = dir.join("out");
    let o = vtb(&["run", study.to_str().unwrap(), "--out", out.to_str().unwrap(), "--quiet"]);
    assert_eq!(code(&o), 0, "{}", err(&o));
    let summary = std::fs::read_to_string(out.join("summary.md")).unwrap();
    let section = &summary[summary.find("## Beside the paper's Table 1").expect("the paper's section")..];
    assert!(section.contains("[docs/paper-table1.md]"));
    // The paper's printed rail acceleration of type 2 (21.88 m/s²) beside vtb's value,
    // and their difference from the table.
    let table = frame(&out.join("peaks.parquet"));
    let rail = table.column("rail_acc_ms2").unwrap().f64().unwrap().get(1).unwrap();
    let diff = 100.0 * (rail - 21.88) / 21.88;
    let row = section.lines().find(|l| l.starts_with("| Rail acceleration")).unwrap();
    assert!(
        row.contains(&format!("| 21.88 | {} | {diff:+.1} %", vtb::report::table::number::significant(rail, 4))),
        "{row}"
    );
}

/// What the tests read from a JUnit report.
struct Junit {
    root: String,
    /// `tests=` and `errors=` of `<testsuites>`.
    total_tests: usize,
    total_errors: usize,
    errors: usize,
    suites: usize,
    suite_tests: usize,
    suite_failures: usize,
    failures: usize,
    /// Each test case's name and whether it holds a failure or an error.
    testcases: Vec<(String, bool)>,
}

/// Parses `xml` as a JUnit report, checking its nesting (testsuites > testsuite >
/// testcase > failure | error | system-out) on the way.
fn parse_junit(xml: &str) -> Junit {
    use quick_xml::events::Event;
    let mut reader = quick_xml::Reader::from_str(xml);
    let mut stack: Vec<String> = vec![];
    let mut j = Junit {
        root: String::new(),
        total_tests: 0,
        total_errors: 0,
        errors: 0,
        suites: 0,
        suite_tests: 0,
        suite_failures: 0,
        failures: 0,
        testcases: vec![],
    };
    let attr = |e: &quick_xml::events::BytesStart, name: &str| -> Option<String> {
        e.attributes()
            .flatten()
            .find(|a| a.key.as_ref() == name.as_bytes())
            .map(|a| a.unescape_value().unwrap().into_owned())
    };
    loop {
        let event = reader.read_event().expect("well-formed XML");
        let (start, empty) = match &event {
            Event::Start(e) => (Some(e.clone()), false),
            Event::Empty(e) => (Some(e.clone()), true),
            Event::End(_) => {
                stack.pop();
                (None, false)
            }
            Event::Eof => break,
            _ => (None, false),
        };
        let Some(e) = start else { continue };
        let name = String::from_utf8(e.name().as_ref().to_vec()).unwrap();
        let parent = stack.last().map(String::as_str);
        match (parent, name.as_str()) {
            (None, "testsuites") => {
                j.root = name.clone();
                j.total_tests = attr(&e, "tests").unwrap().parse().unwrap();
                j.total_errors = attr(&e, "errors").unwrap().parse().unwrap();
            }
            (Some("testsuites"), "testsuite") => {
                j.suites += 1;
                j.suite_tests += attr(&e, "tests").unwrap().parse::<usize>().unwrap();
                j.suite_failures += attr(&e, "failures").unwrap().parse::<usize>().unwrap();
            }
            (Some("testsuite"), "testcase") => {
                assert!(attr(&e, "classname").is_some(), "a testcase has a classname");
                j.testcases.push((attr(&e, "name").expect("a testcase has a name"), false));
            }
            (Some("testcase"), "failure" | "error") => {
                assert!(attr(&e, "message").is_some());
                j.failures += usize::from(name == "failure");
                j.errors += usize::from(name == "error");
                j.testcases.last_mut().unwrap().1 = true;
            }
            (Some("testcase"), "skipped") => {}
            (Some("testsuite"), "system-out") => {}
            (p, n) => panic!("<{n}> inside {p:?} is not JUnit"),
        }
        if !empty {
            stack.push(name);
        }
    }
    j
}

#[test]
fn the_readme_shows_the_shipped_paper_summary() {
    // The README's table is the committed output of the paper study, not a copy that drifts.
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let readme = std::fs::read_to_string(root.join("README.md")).unwrap();
    let summary = std::fs::read_to_string(root.join("results/paper-table1/summary.md")).unwrap();
    let start = summary.find("| response | type1-smooth").expect("the Table-1 layout");
    let table = &summary[start..start + summary[start..].find("\n\n").unwrap()];
    assert!(readme.contains(table), "README.md's paper table differs from results/paper-table1/summary.md");
    let chart = "results/speed-sweep/plots/bridge_acc_en_ms2_vs_speed_ms.png";
    assert!(readme.contains(chart) && root.join(chart).is_file(), "the README's chart is a shipped output");
}

#[test]
fn a_bound_on_a_statistic_without_samples_fails() {
    // No `sample` axis: there is no p95 to check, and that is not a pass. The study is
    // refused before any case runs (exit 2); a table without samples checked against a
    // study whose bound needs them fails that bound (exit 3).
    let dir = common::scratch("ci", "statistic");
    let s = dir.join("stat.toml");
    let axis = "[[axis]]\nname = \"speed_ms\"\nvalues = [20, 30]\n";
    let bound = "[[bound]]\ncolumn = \"car_body_acc_ms2\"\nstatistic = \"p95\"\nmax = 100.0\n";
    std::fs::write(&s, common::small_study("stat", &format!("{axis}{bound}"))).unwrap();
    let out = dir.join("out");
    let o = vtb(&["run", s.to_str().unwrap(), "--out", out.to_str().unwrap(), "--json"]);
    assert_eq!(code(&o), 2, "{}", err(&o));
    assert!(err(&o).contains("needs random-track samples") && !out.exists(), "{}", err(&o));
    let doc: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    assert_eq!((doc["outcome"].as_str(), doc["exit_code"].as_u64()), (Some("error"), Some(2)));
    // The same bound in a study with samples, on a table without them.
    let plain = dir.join("plain.toml");
    std::fs::write(&plain, common::small_study("stat", axis)).unwrap();
    assert_eq!(code(&vtb(&["run", plain.to_str().unwrap(), "--out", out.to_str().unwrap(), "--quiet"])), 0);
    let sampled = dir.join("sampled.toml");
    let random = "[random]\nspectrum = \"german_low\"\nseed = 1\nsamples = 3\n";
    let rest = format!("{random}[[axis]]\nname = \"irregularity\"\nvalues = [\"random\"]\n{bound}");
    std::fs::write(&sampled, common::small_study("stat", &rest)).unwrap();
    let table = out.join("peaks.parquet");
    let o = vtb(&["check", table.to_str().unwrap(), "--bounds", sampled.to_str().unwrap(), "--json"]);
    assert_eq!(code(&o), 3, "{}", err(&o));
    assert!(err(&o).contains("no random-track samples"), "{}", err(&o));
    let doc: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    assert_eq!(doc["violations"][0]["kind"], "missing");
    assert_eq!(doc["bounds"][0]["passed"], false);
}

#[test]
fn times_keep_a_step_that_is_not_a_round_number() {
    // 1.5625 ms (what max_advance_per_step gives at 20 m/s): every time in the table is a
    // whole number of steps, written with at most 7 decimals.
    let dir = common::scratch("ci", "step");
    let s = dir.join("step.toml");
    let text = common::small_study("step", "[[axis]]\nname = \"speed_ms\"\nvalues = [20]\n")
        .replace("[base]\n", "[base]\nrun.time_step_s = 0.0015625\n");
    std::fs::write(&s, text).unwrap();
    let out = dir.join("out");
    let o = vtb(&["run", s.to_str().unwrap(), "--out", out.to_str().unwrap(), "--quiet"]);
    assert!(matches!(code(&o), 0 | 3), "{}", err(&o));
    let table = frame(&out.join("peaks.parquet"));
    let dt = 0.0015625;
    for name in ["rail_acc_ms2_t_s", "bridge_disp_mm_t_s", "car_body_acc_ms2_t_s"] {
        let t = table.column(name).unwrap().f64().unwrap().get(0).unwrap();
        let k = (t / dt).round();
        assert_eq!(t, k * dt, "{name} = {t} is step {k}");
    }
}
