//! `heelstrike sweep`: a batch sweep over speeds, surfaces, belt masses and restitutions, from
//! command-line values ([`SweepOptions`]) to a [`crate::sweep::run_sweep`] and its report.

use super::available_jobs;
use crate::error::{Error, Result};
use crate::scenario::SurfaceKind;
use crate::sim::setup::StepSettings;
use crate::sweep::manifest::{Manifest, Superseded, remove_replaced, set_aside};
use crate::sweep::trial::TrialRunner;
use crate::sweep::walking::WalkRunner;
use crate::sweep::{
    ClosedFormRunner, Progress, RunSpec, Runner, Shard, SweepGrid, SweepReport, run_sweep,
};
use std::path::{Path, PathBuf};

/// Belt masses swept when `belt_inertial` is and none are given, kg.
pub const DEFAULT_BELT_MASSES_KG: [f64; 4] = [5.0, 20.0, 50.0, 200.0];

/// What each run of a sweep is.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum RunnerKind {
    /// A walking simulation (`simulate`'s defaults).
    Walk,
    /// The closed-form analysis of one heel strike.
    ClosedForm,
    /// A motion-capture trial (`--trials`), analysed as `heelstrike trial` does.
    Trial,
}

/// Options of `heelstrike sweep` (the step preset comes apart, as a [`StepSettings`]).
#[derive(Debug, Clone, PartialEq, clap::Args)]
pub struct SweepOptions {
    /// Speeds, m/s, each in [0.05, 10] (walking speed on the ground, belt speed on a treadmill).
    #[arg(
        long,
        value_delimiter = ',',
        allow_negative_numbers = true,
        default_value = "0.8,1.0,1.2,1.4,1.6",
        value_parser = crate::input::speed_arg
    )]
    pub speeds: Vec<f64>,
    /// Surfaces: ground, belt_kinematic, belt_inertial.
    #[arg(
        long,
        value_delimiter = ',',
        default_value = "ground,belt_kinematic,belt_inertial"
    )]
    pub surfaces: Vec<String>,
    /// Belt masses for belt_inertial, kg, each in [0.01, 1e9] [default: 5,20,50,200 when belt_inertial is swept].
    #[arg(
        long = "belt-mass",
        value_delimiter = ',',
        allow_negative_numbers = true,
        value_parser = crate::input::belt_mass_arg
    )]
    pub belt_mass: Option<Vec<f64>>,
    /// Heel restitution coefficients, each in [0, 1] [default: the paper's, 0.8 ground, 0.68 treadmill].
    #[arg(
        long,
        value_delimiter = ',',
        allow_negative_numbers = true,
        value_parser = crate::input::restitution_arg
    )]
    pub restitution: Option<Vec<f64>>,
    /// Simulated time per run, s, in [0.001, 3600].
    #[arg(
        long,
        default_value_t = 60.0,
        allow_negative_numbers = true,
        value_parser = crate::input::duration_arg
    )]
    pub duration: f64,
    /// Runs at a time, 1 to 1024 [default: the number of cores].
    #[arg(long, allow_negative_numbers = true, value_parser = clap::builder::RangedU64ValueParser::<usize>::new().range(1..=1024))]
    pub jobs: Option<usize>,
    /// Run only shard K of N of the grid (runs with index % N = K − 1), e.g. 3/8.
    #[arg(long)]
    pub shard: Option<String>,
    /// Output folder (a restart with the same arguments resumes it).
    #[arg(long, default_value = "output/sweep")]
    pub out: PathBuf,
    /// Heel-strike posture for the closed-form runs.
    #[arg(long, default_value = "gaits/default_strike.toml")]
    pub scenario: PathBuf,
    /// Testing only: sleep this long in each run, ms.
    #[arg(long, hide = true, default_value_t = 0)]
    pub delay_ms: u64,
    /// What each run is: `walk` (a walking simulation, `simulate`'s defaults) or
    /// `closed-form` (the closed-form analysis of one heel strike).
    #[arg(long, value_enum, default_value = "closed-form")]
    pub runner: RunnerKind,
    /// Walking controller for `--runner walk`.
    #[arg(long, default_value = "gaits/walk.toml")]
    pub gait: PathBuf,
    /// Body model for `--runner walk`.
    #[arg(long, default_value = "models/so2008.toml")]
    pub model: PathBuf,
    /// `--runner walk`: do not write each run's MCAP log (`run.mcap`).
    #[arg(long)]
    pub no_mcap: bool,
    /// `--runner trial`: the C3D files, one run each (e.g. `--trials data/*.c3d`).
    #[arg(long, num_args = 1..)]
    pub trials: Vec<PathBuf>,
    /// `--runner trial`: marker map (default: Plug-in-Gait and Helen Hayes names).
    #[arg(long)]
    pub markers: Option<PathBuf>,
    /// `--runner trial`: heel friction coefficient of the closed form, in [0, 10].
    #[arg(long, default_value_t = crate::trial::report::DEFAULT_FRICTION, allow_negative_numbers = true,
          value_parser = crate::input::friction_arg)]
    pub friction: f64,
    /// `--runner trial`: cut-off of the markers' zero-lag low-pass, Hz, in [0.5, 50].
    #[arg(long, default_value_t = crate::trial::filter::DEFAULT_CUTOFF_HZ,
          allow_negative_numbers = true, value_parser = crate::input::cutoff_arg)]
    pub cutoff: f64,
    /// Move a folder of the same grid left by another version or other inputs aside to
    /// `<out>.superseded-<k>` and keep it (default: replace it once the new runs have finished).
    #[arg(long)]
    pub keep_superseded: bool,
}

impl Default for SweepOptions {
    /// The defaults of `heelstrike sweep`.
    fn default() -> Self {
        super::defaults("sweep")
    }
}

impl SweepOptions {
    /// The grid of these options (not yet validated: [`SweepGrid::validate`]); a bad surface
    /// name is an error naming the argument and the value.
    pub fn grid(&self) -> Result<SweepGrid> {
        if self.runner == RunnerKind::Trial {
            return self.trial_grid();
        }
        if let Some(t) = self.trials.first() {
            return Err(Error::Argument {
                argument: "trials".into(),
                value: t.display().to_string(),
                reason: "trials are swept with `--runner trial`".into(),
            });
        }
        let surfaces = self
            .surfaces
            .iter()
            .map(|name| SurfaceKind::from_argument("surfaces", name))
            .collect::<Result<Vec<_>>>()?;
        let belt_masses_kg = match &self.belt_mass {
            Some(m) => m.clone(),
            None if surfaces.contains(&SurfaceKind::BeltInertial) => {
                DEFAULT_BELT_MASSES_KG.to_vec()
            }
            None => Vec::new(),
        };
        let grid = SweepGrid {
            speeds_m_per_s: self.speeds.clone(),
            surfaces,
            belt_masses_kg,
            restitutions: self.restitution.clone(),
            duration_s: self.duration,
            trials: Vec::new(),
        };
        Ok(grid)
    }

    /// The grid of `--runner trial`: the trials and restitutions (speeds, surfaces and belt
    /// masses are the trials' own).
    fn trial_grid(&self) -> Result<SweepGrid> {
        if self.trials.is_empty() {
            return Err(Error::Argument {
                argument: "trials".into(),
                value: "(none)".into(),
                reason: "`--runner trial` needs the C3D files, e.g. --trials data/*.c3d".into(),
            });
        }
        Ok(SweepGrid {
            speeds_m_per_s: Vec::new(),
            surfaces: vec![SurfaceKind::Ground],
            belt_masses_kg: Vec::new(),
            restitutions: self.restitution.clone(),
            duration_s: self.duration,
            trials: self.trials.clone(),
        })
    }
}

/// Runs the sweep (walks with `step` for `--runner walk`) and reports on stderr;
/// [`Error::RunsFailed`] (exit code 4) at the end if any run failed (a fallen walk is a result).
pub fn run(o: &SweepOptions, step: StepSettings) -> Result<()> {
    let grid = o.grid()?;
    let shard = o.shard.as_deref().map(Shard::parse).transpose()?;
    let jobs = o.jobs.unwrap_or_else(available_jobs);
    grid.validate()?;
    super::check_out_folder("out", &o.out)?;
    let report = match o.runner {
        RunnerKind::ClosedForm => {
            let runner = ClosedFormRunner::load(&o.scenario)?
                .with_delay(std::time::Duration::from_millis(o.delay_ms));
            eprintln!(
                "sweep: closed-form analysis of one heel strike per run (status \
                 closed_form_only); `--runner walk` simulates walking"
            );
            sweep_into(o, &grid, &runner, jobs, shard)?
        }
        RunnerKind::Walk => {
            let runner = WalkRunner::new(&o.gait, &o.model)
                .with_step(step)
                .with_mcap(!o.no_mcap);
            sweep_into(o, &grid, &runner, jobs, shard)?
        }
        RunnerKind::Trial => {
            let outputs = crate::jobs::trial::TrialOutputs {
                mcap: !o.no_mcap,
                figures: true,
            };
            let runner = TrialRunner::new(o.markers.as_deref(), o.friction, o.cutoff, outputs)?;
            sweep_into(o, &grid, &runner, jobs, shard)?
        }
    };
    print_report(&report, &o.out);
    if report.failed.is_empty() {
        return Ok(());
    }
    Err(Error::RunsFailed {
        failed: report.failed.len(),
        runs: report.runs,
        summary: o.out.join(crate::sweep::table::SUMMARY_CSV),
    })
}

/// Checks the runner's inputs, sets aside a folder of the same grid and shard from the same
/// kind of runner with other inputs or another version (replaced, or kept with
/// `--keep-superseded`), runs the sweep, then deletes what it replaced.
fn sweep_into<R: Runner>(
    o: &SweepOptions,
    grid: &SweepGrid,
    runner: &R,
    jobs: usize,
    shard: Option<Shard>,
) -> Result<SweepReport> {
    let specs: Vec<RunSpec> = grid
        .runs()?
        .into_iter()
        .filter(|s| shard.is_none_or(|sh| sh.contains(s.index)))
        .collect();
    runner.check(&specs)?;
    let description = runner.describe();
    let kind = |d: &str| d.split(' ').next().unwrap_or_default().to_string();
    let superseded = |m: Option<&Manifest>| {
        m.is_some_and(|m| {
            &m.grid == grid
                && m.shard == shard
                && m.runner != description
                && kind(&m.runner) == kind(&description)
        })
    };
    let policy = if o.keep_superseded {
        Superseded::Keep
    } else {
        Superseded::Replace
    };
    set_aside(&o.out, superseded, policy)?;
    let report = run_sweep(grid, runner, &o.out, jobs, shard, Progress::Auto)?;
    remove_replaced(&o.out)?;
    Ok(report)
}

/// The sweep's closing lines on stderr: counts, the summary's path, each failure.
fn print_report(report: &SweepReport, out: &Path) {
    eprintln!(
        "sweep: {} runs ({} resumed, {} run now) in {:.2} s, {} failed, {} fell; {}",
        report.runs,
        report.resumed,
        report.ran,
        report.wall_s,
        report.failed.len(),
        report.fell.len(),
        out.join(crate::sweep::table::SUMMARY_CSV).display()
    );
    for (id, message) in &report.failed {
        eprintln!("  failed {id}: {message}");
    }
}
