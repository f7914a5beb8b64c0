//! `heelstrike simulate`: its command-line arguments (the step options as one flattened
//! [`StepArgs`]) and the command.

use super::Status;
use super::setup::{StepSettings, WalkArgs, surface_named, walk_options};
use super::walk::{walk, walk_report};
use crate::error::{Error, Result};
use clap::{Args, ValueEnum};
use std::path::PathBuf;

/// Knee and ankle damping of a walk.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum Damping {
    /// −kd·θ̇ in the joint torques, held over each step.
    Explicit,
    /// The engine's joint dampers, integrated implicitly.
    Implicit,
}

/// The step options of a walk: a preset and its overrides.
#[derive(Debug, Clone, Args)]
pub struct StepArgs {
    /// Time step around heel strikes, s, in [1e-6, 5e-3] [default: 5e-4].
    #[arg(long, allow_negative_numbers = true, value_parser = crate::input::dt_arg)]
    pub dt: Option<f64>,
    /// Solver substeps per step around heel strikes, 1 to 64 [default: 4; --fastest: 2].
    #[arg(long, allow_negative_numbers = true, value_parser = clap::builder::RangedU64ValueParser::<usize>::new().range(1..=64))]
    pub substeps: Option<usize>,
    /// Relax (unbiased) sweeps per substep around heel strikes, 1 to 64 [default: 8;
    /// --fastest: 4].
    #[arg(long, allow_negative_numbers = true, value_parser = clap::builder::RangedU64ValueParser::<usize>::new().range(1..=64))]
    pub relax: Option<usize>,
    /// Steps away from heel strikes: `M,S,R` = M × dt with S substeps of R relax sweeps, or
    /// `none` [default: 2,3,2; --fast: 3,2,1, and 2,2,1 over the first second unless
    /// --coarse is given; --fastest: 8,1,1].
    #[arg(long)]
    pub coarse: Option<String>,
    /// The fast step preset (fewer steps and sweeps, larger cross-check error;
    /// docs/benchmarks.md); --dt, --substeps, --relax, --coarse, --damping override it.
    #[arg(long)]
    pub fast: bool,
    /// The fastest step preset: 4 ms steps away from strikes, for gaits tuned for them
    /// (gaits/walk_fastest.toml; the default gait falls); overridden as --fast.
    #[arg(long, conflicts_with = "fast")]
    pub fastest: bool,
    /// Knee and ankle damping: in the PD torques, or the engine's implicit joint dampers
    /// (stable at long steps) [default: explicit; --fast, --fastest: implicit].
    #[arg(long, value_enum)]
    pub damping: Option<Damping>,
    /// Natural frequency of every contact's softness, Hz, in [1, 10000] [default: 120; rapier's
    /// own is 60 against a fixed body] (docs/engine.md, "Contact stiffness").
    #[arg(long, allow_negative_numbers = true, value_parser = crate::input::contact_hz_arg)]
    pub contact_hz: Option<f64>,
    /// Steps at the strike settings while a swing foot point moving down is below this height,
    /// m, in [0.001, 0.05] (the rule until 2026-12-24, at 0.005) [default: while it could come
    /// within 1 mm in three coarse steps] (docs/benchmarks.md, "Step settings").
    #[arg(long, allow_negative_numbers = true, value_parser = crate::input::touchdown_margin_arg)]
    pub touchdown_margin: Option<f64>,
    /// Centre the contact spheres as the start posture has each foot, so that the two feet
    /// touch at different points (the rule until 2026-12-24) [default: on the sole]
    /// (docs/engine.md, "Contact points in walks").
    #[arg(long)]
    pub spheres_at_start_placement: bool,
    /// Step the engine on a fixed grid even when a heel lands late in a step (without the
    /// short aligning step before each impact).
    #[arg(long)]
    pub no_impact_alignment: bool,
}

impl StepArgs {
    /// The preset (`--fast`, `--fastest` or the default) with the values given overriding its
    /// own; an error for a bad `--coarse`.
    pub fn settings(&self) -> Result<StepSettings> {
        let preset = StepSettings::preset(self.fast, self.fastest);
        let (coarse, warm_up) = match self.coarse.as_deref() {
            None => (preset.coarse, preset.warm_up),
            // The preset's start steps belong to its coarse steps.
            Some("none") => (None, None),
            Some(text) => (Some(text.parse()?), None),
        };
        Ok(StepSettings {
            dt_s: self.dt.unwrap_or(preset.dt_s),
            substeps: self.substeps.unwrap_or(preset.substeps),
            relax_iterations: self.relax.unwrap_or(preset.relax_iterations),
            coarse,
            warm_up,
            implicit_damping: self
                .damping
                .map_or(preset.implicit_damping, |d| d == Damping::Implicit),
            align_impacts: !self.no_impact_alignment,
            contact_frequency_hz: self.contact_hz.unwrap_or(preset.contact_frequency_hz),
            touchdown_margin_m: self.touchdown_margin.or(preset.touchdown_margin_m),
            spheres_at_start_placement: self.spheres_at_start_placement,
            ..preset
        })
    }
}

/// The arguments of `heelstrike simulate`.
#[derive(Debug, Clone, Args)]
pub struct SimulateArgs {
    /// Walking controller parameters.
    #[arg(long, default_value = "gaits/walk.toml")]
    pub gait: PathBuf,
    /// Body model.
    #[arg(long, default_value = "models/so2008.toml")]
    pub model: PathBuf,
    /// ground, belt_kinematic or belt_inertial.
    #[arg(long, default_value = "ground")]
    pub surface: String,
    /// Walking speed relative to the surface (the belt runs at −speed), m/s, in [0.05, 10]
    /// [default: the gait's].
    #[arg(long, allow_negative_numbers = true, value_parser = crate::input::speed_arg)]
    pub speed: Option<f64>,
    /// Simulated time, s, in [0.001, 3600].
    #[arg(long, default_value_t = 10.0, allow_negative_numbers = true, value_parser = crate::input::duration_arg)]
    pub duration: f64,
    /// Belt mass for belt_inertial, kg, in [0.01, 1e9].
    #[arg(long, default_value_t = 20.0, allow_negative_numbers = true, value_parser = crate::input::belt_mass_arg)]
    pub belt_mass: f64,
    /// Heel restitution, in [0, 1] [default: 0.8 ground, 0.68 treadmill].
    #[arg(long, allow_negative_numbers = true, value_parser = crate::input::restitution_arg)]
    pub restitution: Option<f64>,
    /// Coulomb friction of the foot contacts, in [0, 10].
    #[arg(long, default_value_t = 0.8, allow_negative_numbers = true, value_parser = crate::input::friction_arg)]
    pub friction: f64,
    #[command(flatten)]
    pub step: StepArgs,
    /// Steps over which the engine's heel impulse is integrated at a strike, 1 to 100.
    #[arg(long, default_value_t = 1, allow_negative_numbers = true, value_parser = clap::builder::RangedU64ValueParser::<usize>::new().range(1..=100))]
    pub window_steps: usize,
    /// Output folder (run.json, strikes.jsonl).
    #[arg(long, default_value = "output/simulate")]
    pub out: PathBuf,
    /// Print the controller's state every 20 ms to stderr.
    #[arg(long)]
    pub trace: bool,
    /// Do not write the MCAP log (`run.mcap`).
    #[arg(long)]
    pub no_mcap: bool,
}

/// `heelstrike simulate`: one walk into `out`, and its report on stdout; [`Error::Fell`] (exit
/// code 3) when the walker fell.
pub fn simulate(a: &SimulateArgs) -> Result<()> {
    crate::jobs::check_out_folder("out", &a.out)?;
    let options = walk_options(&WalkArgs {
        gait: &a.gait,
        model: &a.model,
        surface: surface_named(&a.surface, a.belt_mass)?,
        speed_m_per_s: a.speed,
        duration_s: a.duration,
        restitution: a.restitution,
        friction: a.friction,
        step: a.step.settings()?,
        window_steps: a.window_steps,
        trace: a.trace,
        mcap: !a.no_mcap,
    })?;
    let outcome = walk(&options, Some(&a.out))?;
    print!("{}", walk_report(&outcome));
    eprintln!("wrote {}", a.out.display());
    match &outcome.summary.status {
        Status::Completed => Ok(()),
        Status::Fell { time_s, cause } => Err(Error::Fell {
            out: a.out.clone(),
            time_s: *time_s,
            cause: cause.clone(),
        }),
    }
}
