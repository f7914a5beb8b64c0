//! The `heelstrike` command line: parses arguments and calls into the library.

use clap::{Parser, Subcommand};
use heelstrike::error::Result;
use heelstrike::jobs::optimise::{self, OptimiseOptions};
use heelstrike::jobs::paper::{self, PaperOptions};
use heelstrike::jobs::sweep::{self, SweepOptions};
use heelstrike::jobs::trial::{self, TrialOptions};
use heelstrike::jobs::tune::{self, TuneOptions};
use heelstrike::jobs::{
    CrosscheckOptions, FiguresOptions, ImpulseOptions, MergeOptions, WinterModelOptions,
};
use heelstrike::sim::{SimulateArgs, StepArgs, simulate};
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
    Simulate(SimulateArgs),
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
    /// per run and a summary table (docs/sweeps.md). Each run is a walk with `--runner walk`, or
    /// with `--runner closed-form` (the default, quick) the closed-form analysis of one heel
    /// strike at that speed and surface (status `closed_form_only`), not a walking run.
    Sweep {
        #[command(flatten)]
        options: SweepOptions,
        /// The step options of `--runner walk`, as `simulate`'s.
        #[command(flatten)]
        step: StepArgs,
    },
    /// Joins the summaries of sweep folders (shards of one grid) into one.
    Merge(MergeOptions),
    /// A motion-capture trial (C3D): every heel strike found (plates, events, markers), the
    /// closed form at each from the subject's measured posture and heel velocity, held against
    /// the force plate's measured impulse (docs/trials.md).
    Trial(TrialOptions),
    /// The heel-strike posture within human bounds that minimises the impulses at chosen sites
    /// (docs/optimise.md): optimum.json, the analysis at the optimum and figures.
    Optimise(OptimiseOptions),
    /// A seeded, reproducible search of gait parameters (CMA-ES, or a coordinate search); the
    /// objective (parameters with bounds, scenarios, weighted targets) is the recipe file
    /// (docs/walking.md, "Tuning").
    Tune(TuneOptions),
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    match run(cli) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {e}");
            ExitCode::from(e.exit_code())
        }
    }
}

fn run(cli: Cli) -> Result<()> {
    match cli
        .command
        .unwrap_or_else(|| Command::Paper(PaperOptions::default()))
    {
        Command::Simulate(args) => simulate(&args),
        Command::Impulse(o) => heelstrike::jobs::impulse(&o),
        Command::Crosscheck(o) => heelstrike::jobs::crosscheck(&o),
        Command::WinterModel(o) => heelstrike::jobs::winter_model(&o),
        Command::Figures(o) => heelstrike::jobs::figures(&o),
        Command::Paper(o) => paper::run(&o),
        Command::Sweep { options, step } => sweep::run(&options, step.settings()?),
        Command::Merge(o) => heelstrike::jobs::merge(&o),
        Command::Trial(o) => trial::run(&o),
        Command::Optimise(o) => optimise::run(&o),
        Command::Tune(o) => tune::run(&o),
    }
}
