//! Property test of the study parser and grid expansion: random and mutated study files
//! never panic; each gives either cases or an error naming the file.
//!
//! TEST GOAL: 5,000 mutants of the shipped and the bad study files, and 2,000 studies built
//! at random from the format's pieces, through `Study::from_text`. Reference: the
//! contract itself (no panic; `Ok` has 1..=MAX_CASES cases in index order; `Err` names
//! the file). A seeded xorshift generator makes every run the same; a failure prints
//! the offending text.

use std::panic::AssertUnwindSafe;
use std::path::Path;
use vtb::study::{MAX_CASES, Study};

/// xorshift64* (Vigna, 2016): a small, seeded, reproducible generator.
struct Rng(u64);

impl Rng {
    fn next(&mut self) -> u64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        self.0.wrapping_mul(0x2545_f491_4f6c_dd1d)
    }

    fn below(&mut self, n: usize) -> usize {
        (self.next() % n.max(1) as u64) as usize
    }

    fn pick<'a>(&mut self, items: &[&'a str]) -> &'a str {
        items[self.below(items.len())]
    }
}

const TOKENS: &[&str] = &[
    "=",
    "[",
    "]",
    "[[",
    "]]",
    "\"",
    ",",
    ".",
    "{",
    "}",
    "\n",
    " ",
    "#",
    "-1",
    "0",
    "1e309",
    "-0.0",
    "nan",
    "inf",
    "1e-300",
    "99999999999999999999",
    "true",
    "\"smooth\"",
    "\"\"",
    "[[axis]]",
    "[[case]]",
    "[[bound]]",
    "[base]",
    "name = \"speed_ms\"",
    "values = []",
    "values = [0]",
    "range = { start = 1, stop = 0, step = 0 }",
    "range = { start = 0, stop = 1e6, step = 1e-3 }",
    "preset = \"paper\"",
    "layout.spans = []",
    "train.count = 0",
    "run.time_step_s = 1e-12",
    "column = \"bridge_acc_ms2\"",
    "max = -1",
    "irregularity = \"dip\"",
    "layout.spans.0.length_m = 1e-9",
    "observation.extra_bridge_points_m = [1e9]",
    "é",
    "\u{0}",
];

fn mutate(rng: &mut Rng, text: &str) -> String {
    let mut s: Vec<char> = text.chars().collect();
    for _ in 0..1 + rng.below(4) {
        match rng.below(5) {
            0 if !s.is_empty() => {
                let at = rng.below(s.len());
                let len = (1 + rng.below(12)).min(s.len() - at);
                s.drain(at..at + len);
            }
            1 | 2 => {
                let at = rng.below(s.len() + 1);
                let token: Vec<char> = rng.pick(TOKENS).chars().collect();
                s.splice(at..at, token);
            }
            3 => {
                let lines: Vec<String> = s.iter().collect::<String>().lines().map(str::to_string).collect();
                if lines.len() > 1 {
                    let (a, b) = (rng.below(lines.len()), rng.below(lines.len()));
                    let mut lines = lines;
                    if rng.below(2) == 0 {
                        lines.swap(a, b);
                    } else {
                        let dup = lines[a].clone();
                        lines.insert(b, dup);
                    }
                    s = lines.join("\n").chars().collect();
                }
            }
            _ => {
                // Replace a digit run by an extreme number.
                if let Some(at) = (0..s.len()).map(|_| rng.below(s.len())).find(|&i| s[i].is_ascii_digit()) {
                    let end = (at..s.len()).find(|&i| !s[i].is_ascii_digit()).unwrap_or(s.len());
                    let token: Vec<char> =
                        rng.pick(&["0", "-5", "1e308", "3", "100001", "0.0000001"]).chars().collect();
                    s.splice(at..end, token);
                }
            }
        }
    }
    s.into_iter().collect()
}

const AXES: &[&str] = &[
    "speed_ms",
    "speed_kmh",
    "irregularity",
    "dip_depth_mm",
    "dip_length_m",
    "dip_centre_m",
    "void_start_m",
    "void_length_m",
    "void_layer",
    "integrator",
    "train.count",
    "run.time_step_s",
    "run.element_length_m",
    "vehicle.car_body_mass_kg",
    "layout.spans.0.length_m",
    "layout.spans.0.continuous_with_next",
    "layout.spans.1.length_m",
    "track.support.stiffness_n_per_m2",
    "no.such.path",
    "speed",
];
const VALUES: &[&str] = &[
    "0",
    "1",
    "-1",
    "20",
    "27.78",
    "100",
    "1e9",
    "0.001",
    "2",
    "0.5",
    "\"smooth\"",
    "\"dip\"",
    "\"void\"",
    "\"dip_and_void\"",
    "\"pads\"",
    "\"wilson_theta\"",
    "\"bump\"",
    "true",
];

fn random_study(rng: &mut Rng) -> String {
    let mut s = String::from("[base]\npreset = \"paper\"\nrun.element_length_m = 0.5\n");
    for _ in 0..rng.below(3) {
        let k = rng.pick(AXES);
        if k.contains('.') {
            s.push_str(&format!("{k} = {}\n", rng.pick(VALUES)));
        }
    }
    for _ in 0..rng.below(3) {
        s.push_str(&format!("[[case]]\nname = \"c{}\"\n{} = {}\n", rng.below(3), rng.pick(AXES), rng.pick(VALUES)));
    }
    for _ in 0..rng.below(4) {
        s.push_str(&format!("[[axis]]\nname = \"{}\"\n", rng.pick(AXES)));
        if rng.below(3) == 0 {
            let (a, b, c) = (rng.pick(VALUES), rng.pick(VALUES), rng.pick(VALUES));
            s.push_str(&format!("range = {{ start = {a}, stop = {b}, step = {c} }}\n"));
        } else {
            let n = rng.below(4);
            let vals: Vec<&str> = (0..n).map(|_| rng.pick(VALUES)).collect();
            s.push_str(&format!("values = [{}]\n", vals.join(", ")));
        }
    }
    if rng.below(2) == 0 {
        let col = rng.pick(&["bridge_acc_ms2", "car_body_acc_ms2", "nope", "unloading_ratio"]);
        s.push_str(&format!("[[bound]]\ncolumn = \"{col}\"\nmax = {}\n", rng.pick(VALUES)));
    }
    s
}

/// Parses `text` and checks the contract; true if the study was accepted.
fn check(text: &str) -> bool {
    let got = std::panic::catch_unwind(AssertUnwindSafe(|| Study::from_text(Path::new("fuzz.toml"), text)));
    match got {
        Err(_) => panic!("Study::from_text panicked on:\n{text}"),
        Ok(Ok(study)) => {
            assert!((1..=MAX_CASES).contains(&study.cases.len()), "{} cases from:\n{text}", study.cases.len());
            assert!(study.cases.iter().enumerate().all(|(i, c)| c.index == i), "indices in order for:\n{text}");
            true
        }
        Ok(Err(e)) => {
            let msg = e.to_string();
            assert!(msg.starts_with("fuzz.toml"), "the error names the file: {msg}\nfor:\n{text}");
            false
        }
    }
}

#[test]
fn mutated_study_files_never_panic() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let mut seeds = vec![];
    for dir in ["studies", "tests/bad_studies"] {
        let mut files: Vec<_> = std::fs::read_dir(root.join(dir)).unwrap().map(|e| e.unwrap().path()).collect();
        files.sort();
        seeds.extend(files.into_iter().map(|p| std::fs::read_to_string(p).unwrap()));
    }
    let mut rng = Rng(0x9e37_79b9_7f4a_7c15);
    for i in 0..5000 {
        let seed = &seeds[i % seeds.len()];
        check(&mutate(&mut rng, seed));
    }
}

#[test]
fn random_study_files_never_panic() {
    let mut rng = Rng(0x0123_4567_89ab_cdef);
    let (mut ok, mut refused) = (0, 0);
    for _ in 0..4000 {
        if check(&random_study(&mut rng)) {
            ok += 1;
        } else {
            refused += 1;
        }
    }
    // Both outcomes occur, so the generator exercises expansion as well as refusals.
    assert!(ok > 100 && refused > 100, "{ok} accepted, {refused} refused");
}
