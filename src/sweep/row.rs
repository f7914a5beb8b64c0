//! One row of `summary.csv`: one run and one law. The columns, and the conversion of a run's
//! outcome into rows.

use super::grid::{RunSpec, SurfaceKind};
use super::runner::{LawSummary, RunOutcome, RunStatus, Stat};
use crate::error::{Error, Result};
use crate::impulse::JOINTS;
use std::path::Path;

/// The status of a row.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum RowStatus {
    /// The simulation ran its whole duration.
    Completed,
    /// The walker fell (cause and time in `cause`, `fall_time_s`).
    Fell,
    /// No walking simulated: the closed-form analysis of one heel strike.
    ClosedFormOnly,
    /// The runner returned an error or panicked (message in `cause`).
    Failed,
    /// Listed by `merge` only: the run is in the grid but in none of the merged folders.
    Missing,
}

impl RowStatus {
    /// Every status.
    pub const ALL: [RowStatus; 5] = [
        RowStatus::Completed,
        RowStatus::Fell,
        RowStatus::ClosedFormOnly,
        RowStatus::Failed,
        RowStatus::Missing,
    ];

    /// The name in the `status` column.
    pub fn name(self) -> &'static str {
        match self {
            RowStatus::Completed => "completed",
            RowStatus::Fell => "fell",
            RowStatus::ClosedFormOnly => "closed_form_only",
            RowStatus::Failed => "failed",
            RowStatus::Missing => "missing",
        }
    }

    /// Parses a `status` cell.
    pub fn from_name(name: &str) -> Option<RowStatus> {
        RowStatus::ALL.into_iter().find(|s| s.name() == name)
    }
}

/// One row of the summary, typed. Empty cells are `None`.
#[derive(Debug, Clone, PartialEq)]
pub struct SummaryRow {
    /// The run's id (its folder under `runs/`).
    pub id: String,
    /// Surface kind.
    pub surface: SurfaceKind,
    /// Speed, m/s.
    pub speed_m_per_s: f64,
    /// Belt mass for `belt_inertial`, kg.
    pub belt_mass_kg: Option<f64>,
    /// Heel restitution coefficient.
    pub restitution: f64,
    /// Simulated time asked for, s.
    pub duration_s: f64,
    /// Law name; empty on a row that stands for a whole run (failed, missing, no strikes).
    pub law: String,
    /// How the run ended.
    pub status: RowStatus,
    /// The fall's cause, the failure's message, or a note; may be empty.
    pub cause: String,
    /// Simulated time of a fall, s.
    pub fall_time_s: Option<f64>,
    /// Heel strikes summarised.
    pub strikes: Option<usize>,
    /// External impulse magnitude, N·s.
    pub external: Option<Stat>,
    /// External impulse, normal component, N·s.
    pub external_normal: Option<Stat>,
    /// External impulse, tangential component, N·s.
    pub external_tangential: Option<Stat>,
    /// Internal impulse magnitude per site, [`JOINTS`] order, N·s.
    pub joints: [Option<Stat>; JOINTS.len()],
    /// Largest over the run's heel strikes of |engine heel impulse − law's| / |law's|, a
    /// fraction (0.01 = 1 %; column `heel_error_max_fraction`).
    pub heel_error_max_fraction: Option<f64>,
    /// A walk's strikes left out as start-up (column `start_up_strikes`).
    pub start_up_strikes: Option<usize>,
    /// Median external impulse magnitude over the right and the left heel strikes, N·s
    /// (columns `external_right_median_n_s`, `external_left_median_n_s`).
    pub external_right_median: Option<f64>,
    pub external_left_median: Option<f64>,
}

/// Left and right median heel impulses further apart than this fraction of their mean mark a
/// row asymmetric (issue 14's 5 %).
pub const ASYMMETRY_LIMIT_FRACTION: f64 = 0.05;

/// Whether a column holds text or numbers (empty = missing, `null` in JSON).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ColumnKind {
    /// A string.
    Text,
    /// A number.
    Number,
}

/// The summary's columns in order, with their kind. Units are in the names (`_m_per_s`, `_kg`,
/// `_s`, `_n_s` = N·s, `_fraction` = a ratio, 0.01 = 1 %).
pub fn columns() -> Vec<(String, ColumnKind)> {
    use ColumnKind::{Number, Text};
    let mut cols: Vec<(String, ColumnKind)> = [
        ("id", Text),
        ("surface", Text),
        ("speed_m_per_s", Number),
        ("belt_mass_kg", Number),
        ("restitution", Number),
        ("duration_s", Number),
        ("law", Text),
        ("status", Text),
        ("cause", Text),
        ("fall_time_s", Number),
        ("strikes", Number),
    ]
    .into_iter()
    .map(|(n, k)| (n.to_string(), k))
    .collect();
    let stat_names = ["external", "external_normal", "external_tangential"]
        .into_iter()
        .chain(JOINTS);
    for name in stat_names {
        cols.push((format!("{name}_mean_n_s"), Number));
        cols.push((format!("{name}_std_n_s"), Number));
    }
    for name in [
        "heel_error_max_fraction",
        "start_up_strikes",
        "external_right_median_n_s",
        "external_left_median_n_s",
        "external_asymmetry_fraction",
    ] {
        cols.push((name.to_string(), Number));
    }
    cols
}

/// The header line's cells.
pub fn header() -> Vec<String> {
    columns().into_iter().map(|(n, _)| n).collect()
}

/// A finite number, or `None`.
fn finite(x: f64) -> Option<f64> {
    x.is_finite().then_some(x)
}

fn finite_stat(s: Stat) -> Option<Stat> {
    Some(Stat {
        mean: finite(s.mean)?,
        std: finite(s.std)?,
    })
}

fn cell(x: Option<f64>) -> String {
    x.map(|x| x.to_string()).unwrap_or_default()
}

impl SummaryRow {
    /// A row for `spec` with nothing but the run's settings and `status`.
    pub fn bare(spec: &RunSpec, status: RowStatus, cause: impl Into<String>) -> SummaryRow {
        SummaryRow {
            id: spec.id.clone(),
            surface: spec.surface_kind(),
            speed_m_per_s: spec.speed_m_per_s,
            belt_mass_kg: spec.belt_mass_kg(),
            restitution: spec.restitution,
            duration_s: spec.duration_s,
            law: String::new(),
            status,
            cause: cause.into(),
            fall_time_s: None,
            strikes: None,
            external: None,
            external_normal: None,
            external_tangential: None,
            joints: [None; JOINTS.len()],
            heel_error_max_fraction: None,
            start_up_strikes: None,
            external_right_median: None,
            external_left_median: None,
        }
    }

    /// |right − left| ÷ their mean of the median heel impulses, a fraction (column
    /// `external_asymmetry_fraction`); `None` unless both sides are known.
    pub fn external_asymmetry_fraction(&self) -> Option<f64> {
        let (r, l) = (self.external_right_median?, self.external_left_median?);
        finite((r - l).abs() / (0.5 * (r + l)))
    }

    /// Whether the left and right median heel impulses are more than
    /// [`ASYMMETRY_LIMIT_FRACTION`] apart.
    pub fn asymmetric(&self) -> bool {
        self.external_asymmetry_fraction()
            .is_some_and(|a| a > ASYMMETRY_LIMIT_FRACTION)
    }

    /// The rows of one run's outcome: one per law, or one with an empty law if it has none.
    /// Non-finite numbers become empty cells.
    pub fn of_outcome(spec: &RunSpec, outcome: &RunOutcome) -> Vec<SummaryRow> {
        let (status, cause, fall_time_s) = match &outcome.status {
            RunStatus::Completed => (RowStatus::Completed, outcome.note.clone(), None),
            RunStatus::ClosedFormOnly => (RowStatus::ClosedFormOnly, outcome.note.clone(), None),
            RunStatus::Fell { cause, time_s } => (RowStatus::Fell, cause.clone(), finite(*time_s)),
        };
        let bare = SummaryRow::bare(spec, status, cause);
        let base = SummaryRow {
            fall_time_s,
            strikes: Some(0),
            speed_m_per_s: outcome
                .measured
                .map_or(bare.speed_m_per_s, |m| m.speed_m_per_s),
            duration_s: outcome.measured.map_or(bare.duration_s, |m| m.duration_s),
            ..bare
        };
        if outcome.laws.is_empty() {
            return vec![base];
        }
        outcome
            .laws
            .iter()
            .map(|l: &LawSummary| SummaryRow {
                law: l.law.clone(),
                strikes: Some(l.strikes),
                external: finite_stat(l.external),
                external_normal: finite_stat(l.external_normal),
                external_tangential: finite_stat(l.external_tangential),
                joints: l.joints.map(finite_stat),
                heel_error_max_fraction: l.heel_error_max_fraction.and_then(finite),
                start_up_strikes: l.sides.map(|s| s.start_up_strikes),
                external_right_median: l.sides.and_then(|s| finite(s.right_median_n_s)),
                external_left_median: l.sides.and_then(|s| finite(s.left_median_n_s)),
                ..base.clone()
            })
            .collect()
    }

    /// The row of a run that failed with `message`.
    pub fn failed(spec: &RunSpec, message: impl Into<String>) -> SummaryRow {
        SummaryRow::bare(spec, RowStatus::Failed, message)
    }

    /// The CSV cells, in [`columns`] order. Numbers are written in Rust's shortest round-trip
    /// form (`1.2`, `0`, `0.000001`; never an exponent), so reading them back gives the same bits.
    pub fn record(&self) -> Vec<String> {
        let mut r = vec![
            self.id.clone(),
            self.surface.name().to_string(),
            cell(finite(self.speed_m_per_s)),
            cell(self.belt_mass_kg),
            self.restitution.to_string(),
            cell(finite(self.duration_s)),
            self.law.clone(),
            self.status.name().to_string(),
            self.cause.clone(),
            cell(self.fall_time_s),
            self.strikes.map(|s| s.to_string()).unwrap_or_default(),
        ];
        let stats = [
            self.external,
            self.external_normal,
            self.external_tangential,
        ]
        .into_iter()
        .chain(self.joints);
        for s in stats {
            r.push(cell(s.map(|s| s.mean)));
            r.push(cell(s.map(|s| s.std)));
        }
        r.push(cell(self.heel_error_max_fraction));
        r.push(
            self.start_up_strikes
                .map(|s| s.to_string())
                .unwrap_or_default(),
        );
        r.push(cell(self.external_right_median));
        r.push(cell(self.external_left_median));
        r.push(cell(self.external_asymmetry_fraction()));
        r
    }

    /// Parses the cells of one CSV record (as [`SummaryRow::record`] writes them); `file` names
    /// the file in errors.
    pub fn from_record(file: &Path, record: &[String]) -> Result<SummaryRow> {
        let cols = header();
        if record.len() != cols.len() {
            return Err(Error::invalid(
                file,
                "row",
                record.join(","),
                format!("has {} cells, expected {}", record.len(), cols.len()),
            ));
        }
        let bad = |i: usize, why: &str| Error::invalid(file, cols[i].clone(), &record[i], why);
        let number = |i: usize| -> Result<Option<f64>> {
            if record[i].is_empty() {
                return Ok(None);
            }
            record[i]
                .parse::<f64>()
                .map(Some)
                .map_err(|_| bad(i, "not a number"))
        };
        let required = |i: usize| -> Result<f64> { number(i)?.ok_or_else(|| bad(i, "empty")) };
        let stat = |i: usize| -> Result<Option<Stat>> {
            Ok(match (number(i)?, number(i + 1)?) {
                (Some(mean), Some(std)) => Some(Stat { mean, std }),
                (None, None) => None,
                _ => return Err(bad(i, "mean and std must both be given or both empty")),
            })
        };
        let surface =
            SurfaceKind::from_name(&record[1]).ok_or_else(|| bad(1, "unknown surface"))?;
        let status = RowStatus::from_name(&record[7]).ok_or_else(|| bad(7, "unknown status"))?;
        let count = |i: usize| -> Result<Option<usize>> {
            if record[i].is_empty() {
                return Ok(None);
            }
            record[i]
                .parse::<usize>()
                .map(Some)
                .map_err(|_| bad(i, "not a count"))
        };
        let strikes = count(10)?;
        let error = 17 + 2 * JOINTS.len();
        let mut joints = [None; JOINTS.len()];
        for (j, slot) in joints.iter_mut().enumerate() {
            *slot = stat(17 + 2 * j)?;
        }
        Ok(SummaryRow {
            id: record[0].clone(),
            surface,
            // Empty for a trial whose speed or length is not known (a failed trial run).
            speed_m_per_s: number(2)?.unwrap_or(f64::NAN),
            belt_mass_kg: number(3)?,
            restitution: required(4)?,
            duration_s: number(5)?.unwrap_or(f64::NAN),
            law: record[6].clone(),
            status,
            cause: record[8].clone(),
            fall_time_s: number(9)?,
            strikes,
            external: stat(11)?,
            external_normal: stat(13)?,
            external_tangential: stat(15)?,
            joints,
            heel_error_max_fraction: number(error)?,
            start_up_strikes: count(error + 1)?,
            external_right_median: number(error + 2)?,
            external_left_median: number(error + 3)?,
        })
    }
}
