//! The `heelstrike` command line: parses arguments and calls into the library.

use clap::{Parser, Subcommand, ValueEnum};
use heelstrike::error::{Error, Result};
use heelstrike::jobs::paper::{self, PaperOptions};
use heelstrike::jobs::sweep::{self, SweepOptions};
use heelstrike::jobs::{
    CrosscheckOptions, FiguresOptions, ImpulseOptions, MergeOptions, WinterModelOptions,
};
use heelstrike::sim::setup::{StepSettings, WalkArgs, surface_named, walk_options};
use heelstrike::sim::walk::Coarse;
use heelstrike::sim::{walk, walk_report};
use std::path::PathBuf;
use std::process::ExitCode;

#[derive(Parser)]
#[command(
    name = "heelstrike",
    version,
    about = "Impulses at heel strike, ground vs treadmill (So, Yi & Han 2008). \
             With no command: the paper's comparison on the built-in defaults."
)]
struct Cli {
    #[command(subcommand)]
    command: Option<Command>,
}

#[derive(Subcommand)]
enum Command {
    /// Walks the body for a while on a surface; analyses every heel strike.
    Simulate {
        /// Walking controller parameters.
        #[arg(long, default_value = "gaits/walk.toml")]
        gait: PathBuf,
        /// Body model.
        #[arg(long, default_value = "models/so2008.toml")]
        model: PathBuf,
        /// ground, belt_kinematic or belt_inertial.
        #[arg(long, default_value = "ground")]
        surface: String,
        /// Walking speed relative to the surface (the belt runs at −speed), m/s [default: the gait's].
        #[arg(long)]
        speed: Option<f64>,
        /// Simulated time, s.
        #[arg(long, default_value_t = 10.0)]
        duration: f64,
        /// Belt mass for belt_inertial, kg.
        #[arg(long, default_value_t = 20.0)]
        belt_mass: f64,
        /// Heel restitution [default: 0.8 ground, 0.68 treadmill].
        #[arg(long)]
        restitution: Option<f64>,
        /// Coulomb friction of the foot contacts.
        #[arg(long, default_value_t = 0.8)]
        friction: f64,
        /// Time step around heel strikes, s [default: 5e-4].
        #[arg(long)]
        dt: Option<f64>,
        /// Solver substeps per step around heel strikes [default: 4; --fastest: 2].
        #[arg(long)]
        substeps: Option<usize>,
        /// Relax (unbiased) sweeps per substep around heel strikes [default: 8; --fastest: 4].
        #[arg(long)]
        relax: Option<usize>,
        /// Steps away from heel strikes: `M,S,R` = M × dt with S substeps of R relax sweeps, or
        /// `none` [default: 2,4,4; --fast: 3,2,1, and 2,2,1 over the first second unless
        /// --coarse is given; --fastest: 8,1,1].
        #[arg(long)]
        coarse: Option<String>,
        /// The fast step preset (fewer steps and sweeps, larger cross-check error;
        /// docs/benchmarks.md); --dt, --substeps, --relax, --coarse, --damping override it.
        #[arg(long)]
        fast: bool,
        /// The fastest step preset: 4 ms steps away from strikes, for gaits tuned for them
        /// (gaits/walk_fastest.toml; the default gait falls); overridden as --fast.
        #[arg(long, conflicts_with = "fast")]
        fastest: bool,
        /// Knee and ankle damping: in the PD torques, or the engine's implicit joint dampers
        /// (stable at long steps) [default: explicit; --fast, --fastest: implicit].
        #[arg(long, value_enum)]
        damping: Option<Damping>,
        /// Steps over which the engine's heel impulse is integrated at a strike.
        #[arg(long, default_value_t = 1)]
        window_steps: usize,
        /// Output folder (run.json, strikes.jsonl).
        #[arg(long, default_value = "output/simulate")]
        out: PathBuf,
        /// Print the controller's state every 20 ms to stderr.
        #[arg(long)]
        trace: bool,
        /// Do not write the MCAP log (`run.mcap`).
        #[arg(long)]
        no_mcap: bool,
        /// Step the engine on a fixed grid even when a heel lands late in a step (without the
        /// short aligning step before each impact).
        #[arg(long)]
        no_impact_alignment: bool,
    },
    /// Closed-form impulse analysis of one heel-strike scenario.
    Impulse(ImpulseOptions),
    /// Cross-checks one heel strike in the physics engine against the closed form.
    Crosscheck(CrosscheckOptions),
    /// Writes a body model generated from Winter's anthropometric table (TOML, to stdout or --out).
    WinterModel(WinterModelOptions),
    /// Draws the figures, PNG and SVG: the closed-form ones (Figs 6, 7, 8 and the belt-mass
    /// study), and, if the walks folder holds walks, Fig 8 from the walks and Fig 10.
    Figures(FiguresOptions),
    /// The paper's ground-versus-treadmill comparison (the default job).
    Paper(PaperOptions),
    /// A batch sweep over speeds, surfaces, belt masses and restitutions, in parallel, one folder
    /// per run and a summary table (docs/sweeps.md). Until walking exists each run is the
    /// closed-form analysis of one heel strike (status `closed_form_only`), not a walking run.
    Sweep {
        #[command(flatten)]
        options: SweepOptions,
        /// `--runner walk` with `simulate --fast`'s step preset.
        #[arg(long)]
        fast: bool,
        /// `--runner walk` with `simulate --fastest`'s step preset.
        #[arg(long, conflicts_with = "fast")]
        fastest: bool,
    },
    /// Joins the summaries of sweep folders (shards of one grid) into one.
    Merge(MergeOptions),
}

/// Knee and ankle damping of a walk.
#[derive(Clone, Copy, ValueEnum)]
enum Damping {
    /// −kd·θ̇ in the joint torques, held over each step.
    Explicit,
    /// The engine's joint dampers, integrated implicitly.
    Implicit,
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    match run(cli) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {e}");
            ExitCode::FAILURE
        }
    }
}

fn run(cli: Cli) -> Result<()> {
    match cli
        .command
        .unwrap_or_else(|| Command::Paper(PaperOptions::default()))
    {
        Command::Simulate {
            gait,
            model,
            surface,
            speed,
            duration,
            belt_mass,
            restitution,
            friction,
            dt,
            substeps,
            relax,
            coarse,
            fast,
            fastest,
            damping,
            window_steps,
            out,
            trace,
            no_mcap,
            no_impact_alignment,
        } => {
            let mut options = walk_options(&WalkArgs {
                gait: &gait,
                model: &model,
                surface: surface_named(&surface, belt_mass)?,
                speed_m_per_s: speed,
                duration_s: duration,
                restitution,
                friction,
                step: step_settings(
                    step_preset(fast, fastest),
                    dt,
                    substeps,
                    relax,
                    coarse.as_deref(),
                    damping,
                )?,
                window_steps,
                trace,
                mcap: !no_mcap,
            })?;
            options.align_impacts = !no_impact_alignment;
            let outcome = walk(&options, Some(&out))?;
            print!("{}", walk_report(&outcome));
            eprintln!("wrote {}", out.display());
            Ok(())
        }
        Command::Impulse(o) => heelstrike::jobs::impulse(&o),
        Command::Crosscheck(o) => heelstrike::jobs::crosscheck(&o),
        Command::WinterModel(o) => heelstrike::jobs::winter_model(&o),
        Command::Figures(o) => heelstrike::jobs::figures(&o),
        Command::Paper(o) => paper::run(&o),
        Command::Sweep {
            options,
            fast,
            fastest,
        } => sweep::run(
            &options,
            step_settings(step_preset(fast, fastest), None, None, None, None, None)?,
        ),
        Command::Merge(o) => heelstrike::jobs::merge(&o),
    }
}

/// The step preset (`--fast`, `--fastest` or the default).
fn step_preset(fast: bool, fastest: bool) -> StepSettings {
    if fastest {
        StepSettings::FASTEST
    } else if fast {
        StepSettings::FAST
    } else {
        StepSettings::DEFAULT
    }
}

/// A step preset with any of its values overridden.
fn step_settings(
    preset: StepSettings,
    dt: Option<f64>,
    substeps: Option<usize>,
    relax: Option<usize>,
    coarse: Option<&str>,
    damping: Option<Damping>,
) -> Result<StepSettings> {
    // The preset's start steps belong to its coarse steps.
    let warm_up = if coarse.is_none() {
        preset.warm_up
    } else {
        None
    };
    let coarse = match coarse {
        None => preset.coarse,
        Some("none") => None,
        Some(text) => {
            let bad = || Error::Argument {
                argument: "coarse".into(),
                value: text.into(),
                reason: "must be none or M,S,R (three integers ≥ 1)".into(),
            };
            let v: Vec<usize> = text
                .split(',')
                .map(|x| x.trim().parse::<usize>().map_err(|_| bad()))
                .collect::<Result<_>>()?;
            match v[..] {
                [m, s, r] if m >= 1 && s >= 1 && r >= 1 => Some(Coarse {
                    multiple: u32::try_from(m).map_err(|_| bad())?,
                    substeps: s,
                    relax_iterations: r,
                }),
                _ => return Err(bad()),
            }
        }
    };
    Ok(StepSettings {
        dt_s: dt.unwrap_or(preset.dt_s),
        substeps: substeps.unwrap_or(preset.substeps),
        relax_iterations: relax.unwrap_or(preset.relax_iterations),
        coarse,
        warm_up,
        implicit_damping: match damping {
            None => preset.implicit_damping,
            Some(d) => matches!(d, Damping::Implicit),
        },
        ccd: preset.ccd,
        limits_near_only: preset.limits_near_only,
    })
}
