//! One case of an expanded study: its name and values, what the report reads of its
//! model ([`CaseFacts`]), and how to build that model again.
//!
//! A model is about 1 KB; a study at the 100,000-case limit held every one of them,
//! 100 MB, for the whole run. The expansion now builds each model, checks it, keeps its
//! facts and drops it; the runner builds it again from the study's base and the case's
//! grid point when the case runs (about 50 µs against milliseconds of simulation), by the
//! same code and so to the same bits.

use super::grid::DesignedCases;
use super::params::AxisValue;
use crate::model::hslm::Hslm;
use crate::model::observation::PeakWindow;
use crate::model::settings::InitialState;
use crate::response::columns::Needs;
use crate::solve::checks::Warning;
use crate::solve::deck_band::BridgeFrequencies;
use crate::solve::{BatchKey, ValidCase};
use std::collections::{HashMap, HashSet};
use std::sync::Arc;

/// One case of a study, ready to run.
#[derive(Debug, Clone)]
pub struct StudyCase {
    /// Position in the expansion order.
    pub index: usize,
    /// What the tables, charts and summary read of the case's model: shared by the cases
    /// that have the same ([`SharedFacts`]).
    pub facts: Arc<CaseFacts>,
    /// FNV-1a of the model's JSON and vtb's version ([`model_fingerprint`]; written out by
    /// [`super::fingerprint::case_fingerprint`]).
    pub fingerprint: u64,
    /// The digest of the case's [`BatchKey`]; `None` for a case that runs alone.
    pub batch_key: Option<u64>,
    /// The study's design and this case's point in it: the model, built again on demand.
    recipe: Recipe,
}

#[derive(Debug, Clone)]
struct Recipe {
    cases: Arc<DesignedCases>,
    point: GridPoint,
}

/// A case's point in its study's design, and what its name is made of.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
struct GridPoint {
    /// The point (which is the case's index).
    point: u32,
    /// The case's index, after its name when another case's name is the same.
    suffix: Option<u32>,
}

impl GridPoint {
    fn name(&self, cases: &DesignedCases) -> String {
        let name = cases.design.case_name(self.point as usize);
        match self.suffix {
            Some(index) => format!("{name} #{index}"),
            None => name,
        }
    }
}

/// A list of cases of one study by their grid points: what a table's `case` and
/// parameter columns are made from when they are read (16 bytes a row, shared by all of
/// them), instead of a name and a value per column each (at the 100,000-case limit,
/// names made of many axes were tens of MB, and each parameter column 0.8 MB).
#[derive(Clone)]
pub struct CaseGrid {
    grid: Option<Arc<DesignedCases>>,
    points: Arc<[GridPoint]>,
}

impl CaseGrid {
    /// The grid points of `cases` (of one study), in their order.
    pub fn of(cases: &[StudyCase]) -> Self {
        Self {
            grid: cases.first().map(|c| Arc::clone(&c.recipe.cases)),
            points: cases.iter().map(|c| c.recipe.point).collect(),
        }
    }

    pub fn len(&self) -> usize {
        self.points.len()
    }

    pub fn is_empty(&self) -> bool {
        self.points.is_empty()
    }

    /// The cases `rows` of the list, as a list of their own.
    pub fn pick(&self, rows: impl IntoIterator<Item = usize>) -> Self {
        Self { grid: self.grid.clone(), points: rows.into_iter().map(|r| self.points[r]).collect() }
    }

    /// The name of case `r` of the list; `None` past its end.
    pub fn name(&self, r: usize) -> Option<String> {
        Some(self.points.get(r)?.name(self.grid.as_deref()?))
    }

    /// Case `r`'s value of study column `column` (`None` where it does not set it, or
    /// past the end).
    pub fn value(&self, r: usize, column: usize) -> Option<AxisValue> {
        let (p, cases) = (self.points.get(r)?, self.grid.as_deref()?);
        cases.design.value(p.point as usize, column)
    }
}

/// The names of a list of cases of one study, each made when it is read.
#[derive(Clone)]
pub struct CaseNames(CaseGrid);

impl CaseNames {
    /// The names of the cases of `cases`, in their order.
    pub fn of(cases: &CaseGrid) -> Self {
        Self(cases.clone())
    }

    pub fn len(&self) -> usize {
        self.0.len()
    }

    pub fn is_empty(&self) -> bool {
        self.0.is_empty()
    }

    /// The name of case `r` of the list; `None` past its end.
    pub fn get(&self, r: usize) -> Option<String> {
        self.0.name(r)
    }

    /// The names of `rows`, as a list of their own.
    pub fn pick(&self, rows: impl IntoIterator<Item = usize>) -> Self {
        Self(self.0.pick(rows))
    }

    /// Every name, in order.
    pub fn iter(&self) -> impl ExactSizeIterator<Item = String> + '_ {
        (0..self.len()).map(|r| self.get(r).unwrap_or_default())
    }
}

impl std::fmt::Debug for CaseNames {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_list().entries(self.iter().take(20)).finish()
    }
}

impl PartialEq for CaseNames {
    /// Name by name.
    fn eq(&self, other: &Self) -> bool {
        self.len() == other.len() && self.iter().eq(other.iter())
    }
}

/// One study column's values over a list of cases of the study, each made when it is
/// read.
#[derive(Clone)]
pub struct CaseValues {
    cases: CaseGrid,
    column: usize,
}

impl CaseValues {
    /// Study column `column`'s values in `cases`.
    pub fn of(cases: &CaseGrid, column: usize) -> Self {
        Self { cases: cases.clone(), column }
    }

    pub fn len(&self) -> usize {
        self.cases.len()
    }

    pub fn is_empty(&self) -> bool {
        self.cases.is_empty()
    }

    /// Case `r`'s value (`None` where it does not set it, or past the end).
    pub fn get(&self, r: usize) -> Option<AxisValue> {
        self.cases.value(r, self.column)
    }

    /// The values of `rows`, as a list of their own.
    pub fn pick(&self, rows: impl IntoIterator<Item = usize>) -> Self {
        Self { cases: self.cases.pick(rows), column: self.column }
    }

    /// Every value, in order.
    pub fn iter(&self) -> impl ExactSizeIterator<Item = Option<AxisValue>> + '_ {
        (0..self.len()).map(|r| self.get(r))
    }
}

impl std::fmt::Debug for CaseValues {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_list().entries(self.iter().take(20)).finish()
    }
}

impl PartialEq for CaseValues {
    /// Value by value.
    fn eq(&self, other: &Self) -> bool {
        self.len() == other.len() && self.iter().eq(other.iter())
    }
}

const _: () = assert!(std::mem::size_of::<GridPoint>() == 12);

/// What the report reads of a case's model, kept for every case of a study.
#[derive(Debug, Clone, PartialEq)]
pub struct CaseFacts {
    pub speed_m_per_s: f64,
    /// The run's time step (s).
    pub time_step_s: f64,
    /// Where the rail's signals are observed (m along the track).
    pub rail_point_m: f64,
    /// Where the bridge's signals are observed, if there is a bridge.
    pub bridge_point_m: Option<f64>,
    /// The bending frequencies of the beam under the bridge point.
    pub bridge_frequencies: Option<BridgeFrequencies>,
    pub hslm: Option<Hslm>,
    pub peak_window: PeakWindow,
    /// `observation.approach_m` (m).
    pub approach_m: f64,
    pub initial_state: InitialState,
    /// How the EN-band deck acceleration is taken (`observation.en_band`).
    pub en_band: crate::model::observation::EnBand,
    /// `run.verify`: the case is solved a second time, finer, if it is in the sample.
    pub verify: Option<crate::model::verify::Verify>,
    /// The row of `model::preset::PAPER_TABLE1` if the model is the paper's preset
    /// unchanged ([`CaseFacts::paper_table1`]).
    paper_table1_row: Option<u8>,
    /// The checks' warnings.
    pub warnings: Vec<Warning>,
    /// What the model lacks of [`NEEDS`], one bit each: the peak columns it cannot give
    /// a value.
    lacks: u8,
}

/// The [`Needs`] a model may lack, in the order of [`CaseFacts::lacks`].
const NEEDS: [Needs; 4] = [Needs::Bridge, Needs::CarBody, Needs::Track, Needs::Vehicle];

impl CaseFacts {
    /// The facts of a checked model.
    pub fn of(valid: &ValidCase) -> Self {
        let case = valid.case();
        Self {
            speed_m_per_s: case.run.speed_m_per_s,
            time_step_s: valid.run_time_step_s(),
            rail_point_m: case.rail_point_m(),
            bridge_point_m: case.bridge_point_m(),
            bridge_frequencies: crate::solve::deck_band::bridge_frequencies_hz(case),
            hslm: case.train.hslm,
            peak_window: case.observation.peak_window,
            approach_m: case.observation.approach_m,
            initial_state: case.run.initial_state,
            en_band: case.observation.en_band,
            verify: case.run.verify,
            paper_table1_row: crate::model::preset::paper_table1_row(case).and_then(|r| u8::try_from(r).ok()),
            warnings: valid.warnings().to_vec(),
            lacks: NEEDS.iter().enumerate().filter(|(_, n)| n.check(case).is_err()).map(|(k, _)| 1 << k).sum(),
        }
    }

    /// Whether the model gives columns of `needs` a value; if not, why not.
    pub fn meets(&self, needs: Needs) -> Result<(), &'static str> {
        match NEEDS.iter().position(|n| *n == needs) {
            Some(k) if self.lacks & (1 << k) != 0 => Err(needs.missing()),
            _ => Ok(()),
        }
    }

    /// The paper's Table 1 values, if the model is the paper's preset unchanged.
    pub fn paper_table1(&self) -> Option<[f64; 7]> {
        self.paper_table1_row.map(|r| crate::model::preset::PAPER_TABLE1[usize::from(r)].1)
    }
}

/// The warning texts that every one of `cases` has, word for word.
pub fn shared_warnings(cases: &[StudyCase]) -> HashSet<String> {
    let Some((first, rest)) = cases.split_first() else { return HashSet::new() };
    let mut shared: HashSet<String> = first.facts.warnings.iter().map(|w| w.to_string()).collect();
    for c in rest {
        if shared.is_empty() {
            break;
        }
        let mine: HashSet<String> = c.facts.warnings.iter().map(|w| w.to_string()).collect();
        shared.retain(|t| mine.contains(t));
    }
    shared
}

/// FNV-1a of a checked model's JSON and vtb's version: a record is reused only for the
/// same model.
pub fn model_fingerprint(valid: &ValidCase) -> u64 {
    let model = serde_json::to_string(valid.case()).unwrap_or_default();
    super::fingerprint::fnv1a(format!("vtb {}\n{model}", env!("CARGO_PKG_VERSION")).as_bytes())
}

/// Each distinct [`CaseFacts`] of a study once. Cases that differ only in what the report
/// does not read of them (a dip's depth, a pad's stiffness) share one: at the case limit
/// a copy each was about 12 MB (`docs/benchmarks.md`, "The table spilled").
#[derive(Debug, Default)]
pub(super) struct SharedFacts(HashMap<u64, Vec<Arc<CaseFacts>>>);

impl SharedFacts {
    /// The shared copy of `facts`.
    pub(super) fn share(&mut self, facts: CaseFacts) -> Arc<CaseFacts> {
        // Equal facts print alike; the print is only a hash, equality decides.
        let same = self.0.entry(super::fingerprint::fnv1a(format!("{facts:?}").as_bytes())).or_default();
        if let Some(shared) = same.iter().find(|f| ***f == facts) {
            return Arc::clone(shared);
        }
        let shared = Arc::new(facts);
        same.push(Arc::clone(&shared));
        shared
    }
}

impl StudyCase {
    pub(super) fn new(index: usize, valid: &ValidCase, facts: &mut SharedFacts, cases: &Arc<DesignedCases>) -> Self {
        // A study has at most `MAX_CASES` cases, so a point and an index fit in u32.
        let point = GridPoint { point: index as u32, suffix: None };
        let recipe = Recipe { cases: Arc::clone(cases), point };
        Self {
            index,
            facts: facts.share(CaseFacts::of(valid)),
            fingerprint: model_fingerprint(valid),
            batch_key: BatchKey::of(valid.case()).map(|k| k.digest()),
            recipe,
        }
    }

    /// The case's name: the explicit case's, then each axis's value (`dip_and_void
    /// speed_ms=37`), its index after it when another case's is the same. Made when
    /// asked for (a few microseconds), so that a study holds no names.
    pub fn name(&self) -> String {
        self.recipe.point.name(&self.recipe.cases)
    }

    /// Adds the case's index to its name, which another case has too.
    pub(super) fn tell_apart(&mut self) {
        self.recipe.point.suffix = Some(self.index as u32);
    }

    /// The case's value of study column `k` (`None` where the case does not set it).
    pub fn value(&self, k: usize) -> Option<AxisValue> {
        self.recipe.cases.design.value(self.recipe.point.point as usize, k)
    }

    /// One value per study column (`None` where this case does not set it).
    pub fn values(&self) -> Vec<Option<AxisValue>> {
        (0..self.recipe.cases.design.n_columns()).map(|k| self.value(k)).collect()
    }

    /// The case's model, checked: built again from the study's base and the case's
    /// values as the study's expansion built it. It cannot fail where the expansion
    /// passed; the error says so if it ever does.
    pub fn model(&self) -> Result<ValidCase, String> {
        self.recipe.cases.build(self.recipe.point.point as usize).map_err(|(message, _)| {
            format!("internal error: case {} no longer builds as the study was checked: {message}", self.name())
        })
    }
}
