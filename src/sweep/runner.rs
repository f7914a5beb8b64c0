//! The one thing a sweep needs from a simulation: run one [`RunSpec`] and summarise it.

use super::grid::RunSpec;
use crate::error::Result;
use crate::impulse::JOINTS;
use std::path::Path;

/// Mean and spread of one impulse over a run's heel strikes, N·s.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Stat {
    /// Mean, N·s.
    pub mean: f64,
    /// Population standard deviation (divided by the number of strikes), N·s; 0 for one strike.
    pub std: f64,
}

impl Stat {
    /// Mean and population standard deviation of `samples`, N·s, summed in the given order (so
    /// the same samples always give the same bits). `None` for no samples.
    pub fn of(samples: &[f64]) -> Option<Stat> {
        if samples.is_empty() {
            return None;
        }
        let n = samples.len() as f64;
        let mean = samples.iter().sum::<f64>() / n;
        let var = samples.iter().map(|x| (x - mean) * (x - mean)).sum::<f64>() / n;
        Some(Stat {
            mean,
            std: var.sqrt(),
        })
    }

    /// One sample: the value with zero spread.
    pub fn single(value: f64) -> Stat {
        Stat {
            mean: value,
            std: 0.0,
        }
    }
}

/// One contact law's summary over a run's heel strikes: one row of `summary.csv`.
#[derive(Debug, Clone, PartialEq)]
pub struct LawSummary {
    /// Law name (`paper`, `normal`, `stick`, `coulomb`, `engine`, or the engine's own, e.g.
    /// `measured`).
    pub law: String,
    /// Number of heel strikes summarised.
    pub strikes: usize,
    /// Magnitude of the external heel impulse on the body, N·s.
    pub external: Stat,
    /// Its normal component (+y, on the body), N·s.
    pub external_normal: Stat,
    /// Its tangential component (+x, on the body), N·s.
    pub external_tangential: Stat,
    /// Magnitude of the internal impulse at each site, in [`JOINTS`] order (`support_contact`,
    /// `support_ankle`, `support_knee`, `support_hip`, `front_hip`, `front_knee`,
    /// `front_ankle`), N·s.
    pub joints: [Stat; JOINTS.len()],
    /// Largest over the run's heel strikes of |engine heel impulse − this law's| / |this law's|,
    /// a fraction (0.01 = 1 %); `None` where no engine ran.
    pub heel_error_max_fraction: Option<f64>,
    /// Left and right apart, for walks (settled strikes only); `None` elsewhere.
    pub sides: Option<SideSplit>,
}

/// A walk's start-up and its settled strikes' median external heel impulse per side.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SideSplit {
    /// Strikes of the run left out as start-up (`sim::summary::StartUp::DEFAULT`).
    pub start_up_strikes: usize,
    /// Median over the right and the left heel strikes of the impulse magnitude, N·s (NaN for
    /// none).
    pub right_median_n_s: f64,
    pub left_median_n_s: f64,
}

/// How a run ended.
#[derive(Debug, Clone, PartialEq)]
pub enum RunStatus {
    /// The simulation ran its whole duration.
    Completed,
    /// The walker fell; the strikes before the fall are summarised.
    Fell {
        /// What happened, e.g. `trunk pitch 62° beyond 45°`.
        cause: String,
        /// Simulated time of the fall, s.
        time_s: f64,
    },
    /// No walking was simulated: the closed-form analysis of one heel strike only.
    ClosedFormOnly,
}

impl RunStatus {
    /// The name written in the `status` column.
    pub fn name(&self) -> &'static str {
        match self {
            RunStatus::Completed => "completed",
            RunStatus::Fell { .. } => "fell",
            RunStatus::ClosedFormOnly => "closed_form_only",
        }
    }
}

/// What a runner returns for one run: how it ended, and one summary per law.
#[derive(Debug, Clone, PartialEq)]
pub struct RunOutcome {
    /// How the run ended.
    pub status: RunStatus,
    /// One entry per law, in the order the rows should appear (may be empty, e.g. a fall before
    /// the first strike: the run then gets one row with an empty `law`).
    pub laws: Vec<LawSummary>,
    /// A note for the `cause` column when the run did not fall (e.g. what a closed-form-only
    /// run is); empty for none.
    pub note: String,
    /// What was measured rather than asked for (a trial's speed and length), written in the
    /// `speed_m_per_s` and `duration_s` columns in place of the spec's; `None` for simulations.
    pub measured: Option<MeasuredRun>,
}

/// A measured run's speed and duration (a motion-capture trial).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MeasuredRun {
    /// Mean forward speed, m/s (NaN where it could not be measured).
    pub speed_m_per_s: f64,
    /// Length of the recording, s.
    pub duration_s: f64,
}

/// What a runner's description records of an input file: its path, and a CRC-32 of its
/// contents, so that a sweep resumes only with the same inputs (an edited gait is another sweep);
/// `built-in` before the CRC when the file is absent and its built-in default was used
/// ([`crate::input`]).
/// The crate version goes with it in the descriptions ([`CODE_VERSION`]); a code change within a
/// version is not seen.
pub fn describe_input(file: &Path) -> String {
    match crate::builtin::read_bytes(file) {
        Ok((bytes, crate::builtin::Source::File)) => {
            format!("{} (crc32 {:08x})", file.display(), crc32fast::hash(&bytes))
        }
        Ok((bytes, crate::builtin::Source::BuiltIn)) => format!(
            "{} (built-in, crc32 {:08x})",
            file.display(),
            crc32fast::hash(&bytes)
        ),
        Err(_) => format!("{} (unreadable)", file.display()),
    }
}

/// The program version recorded in runner descriptions.
pub const CODE_VERSION: &str = env!("CARGO_PKG_VERSION");

/// Runs one point of a sweep. Implementations must be deterministic (the same spec gives the
/// same outcome, whatever thread runs it) for the summary to be bit-identical across runs.
///
/// `dir` is a fresh, empty folder for this run's files (MCAP logs, strike records, …). It is
/// `runs/<id>.partial/` and is renamed to `runs/<id>/` after `run` returns, so do not keep paths
/// into it. The sweep itself writes `rows.csv` and `timing.json` into it afterwards: do not use
/// those names. An `Err` or a panic is recorded as a failed run with its message, and the sweep
/// goes on.
pub trait Runner: Sync {
    /// Everything besides the [`RunSpec`] that decides the outcome: the kind of runner and its
    /// inputs (e.g. `walking gait=gaits/walk.toml model=models/so2008.toml`). Recorded in
    /// `sweep.json`; a folder is resumed only by a sweep with the same description, grid and
    /// shard, and only shards with the same description are merged.
    fn describe(&self) -> String;

    /// Runs `spec`, writing its files into `dir`.
    fn run(&self, spec: &RunSpec, dir: &Path) -> Result<RunOutcome>;

    /// Loads and checks the runner's inputs for `runs` before any starts (so bad input files
    /// are one error, not every run failed). The default checks nothing.
    fn check(&self, runs: &[RunSpec]) -> Result<()> {
        let _ = runs;
        Ok(())
    }
}
