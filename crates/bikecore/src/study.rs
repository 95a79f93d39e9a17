//! The study table: one row of stability indexes per parameter set of a batch, as the
//! grids and factorial studies report it.
//!
//! A study evaluates [`crate::indexes::indexes`] for many parameter sets of one model
//! kind ([`ModelKind`]) and lays the results out as columns: the index columns
//! [`INDEX_COLUMNS`] (the areas, the self-stability range, the first speed where weave
//! stabilises and whether wobble is ever unstable), then the numerical bookkeeping
//! (`tolerance`, `n_solves`), all together [`STUDY_COLUMNS`]; a failed parameter set gives
//! a row of NaN and its message. The critical speeds come in long form ([`StudyEvents`]),
//! one entry per event, keyed by run. The Python package takes the column names from here.

use crate::critical::Crossing;
use crate::indexes::Indexes;
use crate::Result;

/// The model kinds a study (or a face) can evaluate.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum ModelKind {
    /// The Whipple-Carvallo benchmark model (no tyres, rigid front): 4 states.
    Whipple,
    /// The extended model with tyres and front-frame twist compliance: 12 states.
    Extended,
    /// The extended model with tyres and a rigid front frame: 10 states.
    Rigid,
}

impl ModelKind {
    /// Every kind, in the order of [`ModelKind::NAMES`].
    pub const ALL: [ModelKind; 3] = [ModelKind::Whipple, ModelKind::Extended, ModelKind::Rigid];

    /// The names of the kinds as the Python API and the command line spell them.
    pub const NAMES: [&'static str; 3] = ["whipple", "extended", "rigid"];

    /// The name of this kind (an element of [`ModelKind::NAMES`]).
    pub const fn name(self) -> &'static str {
        match self {
            ModelKind::Whipple => Self::NAMES[0],
            ModelKind::Extended => Self::NAMES[1],
            ModelKind::Rigid => Self::NAMES[2],
        }
    }

    /// The kind called `name`, if any.
    pub fn from_name(name: &str) -> Option<ModelKind> {
        Self::ALL.into_iter().find(|k| k.name() == name)
    }

    /// Whether the kind has tyres (and so needs tyre parameters and a steering damper).
    pub const fn has_tyres(self) -> bool {
        !matches!(self, ModelKind::Whipple)
    }

    /// Whether the kind has the front-frame twist joint (and so needs a compliance).
    pub const fn has_compliance(self) -> bool {
        matches!(self, ModelKind::Extended)
    }
}

/// The index columns of a study row, in report order: `weave_area`, `capsize_area`,
/// `wobble_area` (NaN where the model has no such mode), `self_stability_area`,
/// `self_stability_range`, `weave_speed` (first speed where weave stabilises, NaN if
/// none) and `wobble_unstable` (1.0 / 0.0, NaN without wobble).
pub const INDEX_COLUMNS: [&str; 7] = [
    "weave_area",
    "capsize_area",
    "wobble_area",
    "self_stability_area",
    "self_stability_range",
    "weave_speed",
    "wobble_unstable",
];

/// Every numeric column of a study row: [`INDEX_COLUMNS`], then `tolerance` (largest
/// relative error estimate of the areas) and `n_solves` (eigenvalue solves used).
pub const STUDY_COLUMNS: [&str; 9] = [
    INDEX_COLUMNS[0],
    INDEX_COLUMNS[1],
    INDEX_COLUMNS[2],
    INDEX_COLUMNS[3],
    INDEX_COLUMNS[4],
    INDEX_COLUMNS[5],
    INDEX_COLUMNS[6],
    "tolerance",
    "n_solves",
];

/// The values of one study row in the order of [`STUDY_COLUMNS`].
///
/// `weave_speed` is the speed of the first `weave` event that stabilises; `n_solves` is
/// the solve count as a float so that every column has one type.
pub fn study_row(ix: &Indexes) -> [f64; STUDY_COLUMNS.len()] {
    let nan = f64::NAN;
    let weave_speed = ix
        .critical
        .iter()
        .find(|e| e.name == "weave" && e.crossing == Crossing::Stabilises)
        .map_or(nan, |e| e.speed);
    [
        ix.weave_area.unwrap_or(nan),
        ix.capsize_area.unwrap_or(nan),
        ix.wobble_area.unwrap_or(nan),
        ix.self_stability_area,
        ix.self_stability_range,
        weave_speed,
        ix.wobble_unstable
            .map_or(nan, |u| if u { 1.0 } else { 0.0 }),
        ix.tolerance,
        ix.solves as f64,
    ]
}

/// The critical speeds of a study in long form: entry `k` is event `k` of run `run[k]`.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct StudyEvents {
    /// The run (row of the study) the event belongs to.
    pub run: Vec<i64>,
    /// The mode's name (`weave`, `capsize`, `wobble`, ...).
    pub mode: Vec<String>,
    /// The critical speed [m/s].
    pub speed: Vec<f64>,
    /// What happens as the speed increases ([`Crossing::as_str`]).
    pub direction: Vec<&'static str>,
}

/// A study laid out as columns: one row per parameter set.
#[derive(Debug, Clone, PartialEq)]
pub struct StudyTable {
    /// The columns, in the order of [`STUDY_COLUMNS`], each with one value per run.
    pub columns: Vec<Vec<f64>>,
    /// Per run: the error message of a failed run, empty if it succeeded.
    pub errors: Vec<String>,
    /// Every critical speed of every run that succeeded.
    pub events: StudyEvents,
}

impl StudyTable {
    /// The table of the per-run results `results` (the output of
    /// [`crate::indexes::indexes_batch`]): a failed run gives NaN in every column.
    pub fn new(results: &[Result<Indexes>]) -> Self {
        let n = results.len();
        let mut columns: Vec<Vec<f64>> = STUDY_COLUMNS
            .iter()
            .map(|_| Vec::with_capacity(n))
            .collect();
        let mut errors = Vec::with_capacity(n);
        let mut events = StudyEvents::default();
        for (run, r) in results.iter().enumerate() {
            match r {
                Ok(ix) => {
                    for (c, v) in columns.iter_mut().zip(study_row(ix)) {
                        c.push(v);
                    }
                    errors.push(String::new());
                    for e in &ix.critical {
                        events.run.push(run as i64);
                        events.mode.push(e.name.clone());
                        events.speed.push(e.speed);
                        events.direction.push(e.crossing.as_str());
                    }
                }
                Err(e) => {
                    for c in columns.iter_mut() {
                        c.push(f64::NAN);
                    }
                    errors.push(e.to_string());
                }
            }
        }
        StudyTable {
            columns,
            errors,
            events,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::indexes::{indexes, IndexOptions};
    use crate::whipple::Canonical;
    use crate::{Bicycle, BikestabError};

    #[test]
    fn kinds_round_trip_through_their_names() {
        for k in ModelKind::ALL {
            assert_eq!(ModelKind::from_name(k.name()), Some(k));
        }
        assert_eq!(ModelKind::from_name("Whipple"), None);
        assert!(ModelKind::Extended.has_compliance() && !ModelKind::Rigid.has_compliance());
        assert!(ModelKind::Rigid.has_tyres() && !ModelKind::Whipple.has_tyres());
    }

    #[test]
    fn index_columns_lead_the_study_columns() {
        assert_eq!(STUDY_COLUMNS[..INDEX_COLUMNS.len()], INDEX_COLUMNS);
    }

    #[test]
    fn benchmark_row_matches_its_indexes_and_a_failure_is_a_nan_row() {
        let ss = Canonical::new(&Bicycle::benchmark()).unwrap().state_space();
        let opts = IndexOptions {
            v_min: 0.0,
            v_max: 10.0,
            ..Default::default()
        };
        let ix = indexes(&ss, &opts).unwrap();
        let failed = BikestabError::Numerical("no convergence".into());
        let t = StudyTable::new(&[Ok(ix.clone()), Err(failed.clone())]);
        // The benchmark's weave stabilises at 4.29 m/s (Meijaard et al. 2007, Table 2).
        let weave = t.columns[5][0];
        assert!((weave - 4.292_382_7).abs() < 1e-6, "weave speed {weave}");
        assert_eq!(t.columns[3][0], ix.self_stability_area);
        assert!(
            t.columns[2][0].is_nan() && t.columns[6][0].is_nan(),
            "Whipple has no wobble"
        );
        assert!(t.columns.iter().all(|c| c[1].is_nan()));
        assert_eq!(t.errors, vec![String::new(), failed.to_string()]);
        assert_eq!(t.events.run.len(), ix.critical.len());
        assert!(t.events.run.iter().all(|&r| r == 0));
    }
}
