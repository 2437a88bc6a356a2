//! Study files: grid order and size, units, and the refusals, each naming file, line
//! and key.

use std::path::Path;
use vtb::study::{AxisValue, Study, StudyError};

fn study(text: &str) -> Result<Study, StudyError> {
    Study::from_text(Path::new("grid.toml"), text)
}

const BASE: &str = "[base]\npreset = \"paper\"\nrun.element_length_m = 0.5\n";

#[test]
fn two_by_three_by_two_in_nested_loop_order() {
    let text = format!(
        "{BASE}
[[axis]]
name = \"irregularity\"
values = [\"smooth\", \"dip\"]
[[axis]]
name = \"speed_kmh\"
range = {{ start = 100, stop = 200, step = 50 }}
[[axis]]
name = \"layout.spans.0.damping_ratio\"
values = [0.01, 0.02]
"
    );
    let s = study(&text).unwrap();
    assert_eq!(s.cases.len(), 12);
    assert_eq!(s.columns, ["irregularity", "speed_kmh", "layout.spans.0.damping_ratio"]);
    // Last axis fastest.
    let row =
        |i: usize| s.cases[i].values().iter().map(|v| v.clone().unwrap().to_string()).collect::<Vec<_>>().join(" ");
    assert_eq!(row(0), "smooth 100 0.01");
    assert_eq!(row(1), "smooth 100 0.02");
    assert_eq!(row(2), "smooth 150 0.01");
    assert_eq!(row(5), "smooth 200 0.02");
    assert_eq!(row(6), "dip 100 0.01");
    assert_eq!(row(11), "dip 200 0.02");
    for (i, c) in s.cases.iter().enumerate() {
        assert_eq!(c.index, i);
    }
    let c = &s.cases[7].model().unwrap();
    assert!((c.run.speed_m_per_s - 100.0 / 3.6).abs() < 1e-12);
    assert_eq!(c.layout.spans[0].damping(), 0.02);
    assert_eq!(c.irregularities.dips.len(), 1);
    assert_eq!(c.run.element_length_m, 0.5);
}

#[test]
fn ranges_are_built_by_index_and_keep_their_decimals() {
    let s = study(&format!("{BASE}[[axis]]\nname = \"dip_depth_mm\"\nrange = {{ start = 0.1, stop = 2.0, step = 0.1 }}\n[[axis]]\nname = \"irregularity\"\nvalues = [\"dip\"]\n")).unwrap();
    let v: Vec<String> = s.cases.iter().map(|c| c.value(0).unwrap().to_string()).collect();
    assert_eq!(v.len(), 20);
    assert_eq!(v[6], "0.7");
    assert_eq!(v[19], "2");
}

#[test]
fn kmh_and_ms_give_the_same_case() {
    let kmh = study(&format!("{BASE}[[axis]]\nname = \"speed_kmh\"\nvalues = [72]\n")).unwrap();
    let ms = study(&format!("{BASE}[[axis]]\nname = \"speed_ms\"\nvalues = [20.0]\n")).unwrap();
    assert_eq!(kmh.cases[0].model().unwrap(), ms.cases[0].model().unwrap());
}

#[test]
fn explicit_cases_times_axes() {
    let text = format!(
        "{BASE}
[[case]]
name = \"a\"
irregularity = \"smooth\"
[[case]]
name = \"b\"
irregularity = \"void\"
void_length_m = 0.5
[[axis]]
name = \"speed_ms\"
values = [20, 30, 40]
"
    );
    let s = study(&text).unwrap();
    let names: Vec<String> = s.cases.iter().map(|c| c.name()).collect();
    assert_eq!(
        names,
        ["a speed_ms=20", "a speed_ms=30", "a speed_ms=40", "b speed_ms=20", "b speed_ms=30", "b speed_ms=40"]
    );
    assert_eq!(s.cases[4].model().unwrap().irregularities.voids[0].length_m, 0.5);
    assert_eq!(s.cases[4].value(1), Some(AxisValue::Number(0.5)));
    assert_eq!(s.cases[1].value(1), None);
}

fn refusal(text: &str) -> String {
    let e = study(text).unwrap_err().to_string();
    assert!(e.starts_with("grid.toml"), "the message names the file: {e}");
    e
}

#[test]
fn bad_studies_are_refused_with_file_line_and_key() {
    let e = refusal("[base]\npreset = \"paper\"\nspede = 3\n");
    assert!(e.contains("unknown") && e.contains("spede"), "{e}");
    let e = refusal("[base]\nvehicle.car_body_mas_kg = 1\n");
    assert!(e.contains("grid.toml:2") && e.contains("car_body_mas_kg"), "{e}");
    let e = refusal(&format!("{BASE}[[axis]]\nname = \"speed_ms\"\nvalues = []\n"));
    assert!(e.contains("speed_ms") && e.contains("at least one value"), "{e}");
    let e = refusal(&format!(
        "{BASE}[[axis]]\nname = \"speed_ms\"\nvalues = [1]\n[[axis]]\nname = \"speed_ms\"\nvalues = [2]\n"
    ));
    assert!(e.contains("given twice"), "{e}");
    let e = refusal(&format!("{BASE}[[axis]]\nname = \"speed_ms\"\nrange = {{ start = 20, stop = 30, step = 0 }}\n"));
    assert!(e.contains("grid.toml:") && e.contains("must be nonzero"), "{e}");
    let e = refusal(&format!("{BASE}[[axis]]\nname = \"speed_ms\"\nrange = {{ start = 20, stop = 30, step = -1 }}\n"));
    assert!(e.contains("sign of stop - start"), "{e}");
    let e = refusal(&format!(
        "{BASE}[[axis]]\nname = \"speed_ms\"\nrange = {{ start = 1, stop = 1000, step = 0.01 }}\n[[axis]]\nname = \"dip_depth_mm\"\nrange = {{ start = 1, stop = 100, step = 1 }}\n"
    ));
    assert!(e.contains("more than the 100000 allowed"), "{e}");
    let e = refusal(&format!("{BASE}[[axis]]\nname = \"irregularity\"\nvalues = [\"bump\"]\n"));
    assert!(e.contains("unknown irregularity `bump`"), "{e}");
    let e = refusal(&format!("{BASE}[[bound]]\ncolumn = \"bridge_acc\"\nmax = 3.5\n"));
    assert!(e.contains("unknown peak column `bridge_acc`"), "{e}");
    // A case that expands but is unphysical is refused before anything runs.
    let e = refusal(&format!("{BASE}[[axis]]\nname = \"vehicle.car_body_mass_kg\"\nvalues = [40000, -1]\n"));
    assert!(
        e.contains("grid.toml:5:8") && e.contains("1 of 2 cases: 1]") && e.contains("vehicle.car_body_mass_kg = -1"),
        "{e}"
    );
}

/// A study keeps no model (`study::case`): each case's is built again when it runs. Built
/// again, it must be the model the expansion checked and took the case's facts from, bit
/// for bit (the case holds the fingerprint of the model's JSON).
#[test]
fn every_shipped_case_builds_again_to_the_model_its_facts_came_from() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("studies");
    let (mut checked, mut copies) = (0, 0);
    for entry in std::fs::read_dir(&dir).unwrap() {
        let path = entry.unwrap().path();
        if path.extension().is_none_or(|e| e != "toml") {
            continue;
        }
        let s = Study::load(&path).unwrap();
        // Cases with equal facts share one copy.
        let shared: std::collections::HashSet<*const vtb::study::CaseFacts> =
            s.cases.iter().map(|c| std::sync::Arc::as_ptr(&c.facts)).collect();
        let distinct: std::collections::HashSet<String> = s.cases.iter().map(|c| format!("{:?}", c.facts)).collect();
        assert_eq!(shared.len(), distinct.len(), "{}: one copy of each distinct facts", path.display());
        copies += shared.len();
        for c in &s.cases {
            let model = c.model().unwrap();
            assert_eq!(vtb::study::CaseFacts::of(&model), *c.facts, "{}: case {}", path.display(), c.name());
            assert_eq!(vtb::study::model_fingerprint(&model), c.fingerprint, "{}: case {}", path.display(), c.name());
        }
        checked += s.cases.len();
    }
    assert!(checked > 1000, "{checked} cases");
    // Speeds, trains and time steps differ between cases; dip depths, void lengths and
    // random samples do not change what the report reads (807 copies for 2,495 cases).
    assert!(2 * copies < checked, "{copies} copies of the facts for {checked} cases");
}
