//! The walking [`Runner`]: one walk per run (`heelstrike simulate` with the run's surface, speed,
//! restitution and duration), summarised per law over the run's heel strikes.

use super::grid::RunSpec;
use super::runner::{
    CODE_VERSION, LawSummary, RunOutcome, RunStatus, Runner, SideSplit, Stat, describe_input,
};
use crate::error::Result;
use crate::impulse::{JOINTS, Law};
use crate::posture::Side;
use crate::sim::setup::{StepSettings, WalkArgs, walk_options};
use crate::sim::summary::{StartUp, median};
use crate::sim::{FirstContact, Status, StrikeRecord, walk};
use std::path::{Path, PathBuf};

/// Walks every run with one gait and body. Only settled heel strikes (first contact `heel` or
/// `both`, after the start-up of [`StartUp::DEFAULT`]) are summarised; start-up and toe strikes
/// are counted in `run.json` but not here.
#[derive(Debug, Clone)]
pub struct WalkRunner {
    pub gait: PathBuf,
    pub model: PathBuf,
    pub friction: f64,
    pub step: StepSettings,
    /// Write each run's `run.mcap` (not part of [`Runner::describe`]: the log changes no
    /// result, so a sweep resumed with or without `--no-mcap` is the same sweep).
    pub mcap: bool,
}

impl WalkRunner {
    /// The runner with the `simulate` defaults for this gait and model.
    pub fn new(gait: &Path, model: &Path) -> WalkRunner {
        WalkRunner {
            gait: gait.to_path_buf(),
            model: model.to_path_buf(),
            friction: 0.8,
            step: StepSettings::DEFAULT,
            mcap: true,
        }
    }

    /// The same runner writing (`true`) or not writing each run's `run.mcap`.
    pub fn with_mcap(mut self, mcap: bool) -> WalkRunner {
        self.mcap = mcap;
        self
    }

    /// The walk options of `spec` (loading and checking the gait, the model and the start
    /// posture).
    fn options(&self, spec: &RunSpec) -> Result<crate::sim::WalkOptions> {
        walk_options(&WalkArgs {
            speed_m_per_s: Some(spec.speed_m_per_s),
            restitution: Some(spec.restitution),
            friction: self.friction,
            step: self.step,
            mcap: self.mcap,
            ..WalkArgs::new(&self.gait, &self.model, spec.surface, spec.duration_s)
        })
    }

    /// The same runner with other step settings (e.g. [`StepSettings::FAST`]).
    pub fn with_step(mut self, step: StepSettings) -> WalkRunner {
        self.step = step;
        self
    }
}

/// Whether a strike record's first contact, by its name in `strikes.jsonl` (`heel`, `ball` or
/// `both`), makes it a heel strike ([`FirstContact::is_heel_strike`]).
pub fn is_heel_strike(first_contact: &str) -> bool {
    first_contact != FirstContact::Ball.name()
}

/// Name of the summary row of the engine's own impulses (its heel contact impulse and the
/// internal impulses from the segments' momentum changes).
pub const MEASURED: &str = "measured";

/// Per-law summary of the settled heel strikes (`start_up` left out): mean and spread of the
/// impulse magnitudes, each side's median, and the largest relative difference between the
/// engine's heel impulse and the law's; then a [`MEASURED`] row with the engine's own.
pub fn summarise(strikes: &[StrikeRecord], laws: &[Law], start_up: StartUp) -> Vec<LawSummary> {
    let settled: Vec<StrikeRecord> = strikes
        .iter()
        .filter(|s| start_up.is_settled(s.index, s.time_s))
        .cloned()
        .collect();
    let left_out = strikes.len() - settled.len();
    let mut rows = summarise_laws(&settled, laws);
    if let Some(measured) = summarise_engine(&settled) {
        rows.push(measured);
    }
    for row in &mut rows {
        let magnitude = |s: &StrikeRecord| match row.law.as_str() {
            MEASURED => Some(s.engine_heel_impulse_magnitude_n_s()),
            law => s.laws.get(law).map(|r| r.magnitude),
        };
        let side_median = |foot: Side| {
            median(
                settled
                    .iter()
                    .filter(|s| s.foot == foot && s.first_contact.is_heel_strike())
                    .filter_map(magnitude)
                    .collect(),
            )
        };
        row.sides = Some(SideSplit {
            start_up_strikes: left_out,
            right_median_n_s: side_median(Side::Right),
            left_median_n_s: side_median(Side::Left),
        });
    }
    rows
}

/// The engine's own impulses over the heel strikes.
fn summarise_engine(strikes: &[StrikeRecord]) -> Option<LawSummary> {
    let heel: Vec<&StrikeRecord> = strikes
        .iter()
        .filter(|s| s.first_contact.is_heel_strike() && !s.engine_internal.is_empty())
        .collect();
    let stat =
        |f: &dyn Fn(&StrikeRecord) -> f64| Stat::of(&heel.iter().map(|s| f(s)).collect::<Vec<_>>());
    Some(LawSummary {
        law: MEASURED.to_string(),
        strikes: heel.len(),
        external: stat(&|s| s.engine_heel_impulse_magnitude_n_s())?,
        external_normal: stat(&|s| s.engine_heel_impulse[1])?,
        external_tangential: stat(&|s| s.engine_heel_impulse[0])?,
        joints: JOINTS.map(|j| stat(&|s| s.engine_internal[j]).unwrap_or(Stat::single(f64::NAN))),
        heel_error_max_fraction: None,
        sides: None,
    })
}

fn summarise_laws(strikes: &[StrikeRecord], laws: &[Law]) -> Vec<LawSummary> {
    let heel: Vec<&StrikeRecord> = strikes
        .iter()
        .filter(|s| s.first_contact.is_heel_strike())
        .collect();
    if heel.is_empty() {
        return Vec::new();
    }
    laws.iter()
        .filter_map(|law| {
            let rows: Vec<_> = heel
                .iter()
                .filter_map(|s| s.laws.get(law.name()).map(|r| (s, r)))
                .collect();
            let stat = |f: &dyn Fn(&crate::sim::strike::LawRecord) -> f64| {
                Stat::of(&rows.iter().map(|(_, r)| f(r)).collect::<Vec<_>>())
            };
            let external = stat(&|r| r.magnitude)?;
            let error = rows
                .iter()
                .map(|(s, r)| {
                    let e = nalgebra::Vector2::from(s.engine_heel_impulse);
                    let c = nalgebra::Vector2::from(r.external);
                    (e - c).norm() / c.norm()
                })
                .fold(0.0_f64, f64::max);
            Some(LawSummary {
                law: law.name().to_string(),
                strikes: rows.len(),
                external,
                external_normal: stat(&|r| r.external[1])?,
                external_tangential: stat(&|r| r.external[0])?,
                joints: JOINTS.map(|j| stat(&|r| r.internal[j]).unwrap_or(Stat::single(f64::NAN))),
                heel_error_max_fraction: Some(error),
                sides: None,
            })
        })
        .collect()
}

impl Runner for WalkRunner {
    /// Every input that changes a run: the files' contents, μ and the whole [`StepSettings`].
    fn describe(&self) -> String {
        let step = &self.step;
        let coarse = step.coarse.map_or("none".to_string(), |c| {
            format!("{},{},{}", c.multiple, c.substeps, c.relax_iterations)
        });
        // Written only when there is one, so the default's description is as before.
        let warm_up = step.warm_up.map_or(String::new(), |w| {
            let c = w.coarse;
            format!(
                " warm_up={},{},{},{}",
                w.duration_s, c.multiple, c.substeps, c.relax_iterations
            )
        });
        let damping = if step.implicit_damping {
            "implicit"
        } else {
            "explicit"
        };
        // Every preset pairs explicit damping with CCD on and every limit always enabled, and
        // implicit damping with CCD off and limits near their stops only: the two are written
        // only when they depart from that pairing (and alignment only when off), so that the
        // presets' descriptions, and the sweeps they began, are as before.
        let implicit = step.implicit_damping;
        let on_off = |b: bool| if b { "on" } else { "off" };
        let ccd = (step.ccd == implicit).then(|| format!(" ccd={}", on_off(step.ccd)));
        let limits = (step.limits_near_only != implicit).then(|| {
            let near = if step.limits_near_only {
                "near"
            } else {
                "always"
            };
            format!(" limits={near}")
        });
        let align = (!step.align_impacts).then_some(" align_impacts=off");
        // Sweeps begun before the spheres sat on the sole have no such word, so they do not
        // resume with it.
        let spheres = if step.spheres_at_start_placement {
            ""
        } else {
            " spheres=sole"
        };
        format!(
            "walking gait={} model={} friction={} dt={} substeps={} relax={} coarse={coarse} \
             damping={damping}{warm_up}{}{}{}{spheres} version={CODE_VERSION}",
            describe_input(&self.gait),
            describe_input(&self.model),
            self.friction,
            step.dt_s,
            step.substeps,
            step.relax_iterations,
            ccd.unwrap_or_default(),
            limits.unwrap_or_default(),
            align.unwrap_or_default(),
        )
    }

    /// Loads the walk options of the first run on each surface kind (the gait, the model and
    /// the start posture are read and checked there; the grid's numbers are checked by
    /// [`super::SweepGrid::validate`]).
    fn check(&self, runs: &[RunSpec]) -> Result<()> {
        let mut seen = Vec::new();
        for spec in runs {
            let kind = spec.surface_kind();
            if !seen.contains(&kind) {
                seen.push(kind);
                self.options(spec)?;
            }
        }
        Ok(())
    }

    fn run(&self, spec: &RunSpec, dir: &Path) -> Result<RunOutcome> {
        let options = self.options(spec)?;
        let outcome = walk(&options, Some(dir))?;
        let status = match outcome.summary.status {
            Status::Completed => RunStatus::Completed,
            Status::Fell { time_s, cause } => RunStatus::Fell { cause, time_s },
        };
        Ok(RunOutcome {
            status,
            laws: summarise(&outcome.strikes, &options.laws, StartUp::DEFAULT),
            note: String::new(),
            measured: None,
        })
    }
}
