//! The `heelstrike` command line: parses arguments and calls into the library.

use clap::{Parser, Subcommand, ValueEnum};
use heelstrike::crosscheck::{CrossCheckOptions, crosscheck, crosscheck_table};
use heelstrike::engine::SupportHold;
use heelstrike::error::{Error, Result};
use heelstrike::figures;
use heelstrike::impulse::analyse;
use heelstrike::model::{Model, winter_model};
use heelstrike::report::{analysis_table, paper_comparison};
use heelstrike::scenario::Scenario;
use heelstrike::sim::setup::StepSettings;
use heelstrike::sim::{SimulateArgs, simulate};
use heelstrike::sweep::manifest::MANIFEST;
use heelstrike::sweep::paper::walking_comparison;
use heelstrike::sweep::walking::WalkRunner;
use heelstrike::sweep::{
    ClosedFormRunner, Progress, Shard, SurfaceKind, SweepGrid, merge, run_sweep,
};
use std::path::{Path, PathBuf};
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
    Impulse {
        /// Scenario file (gaits/*.toml).
        scenario: PathBuf,
        /// Also write the full analysis as JSON to this file.
        #[arg(long)]
        json: Option<PathBuf>,
    },
    /// Cross-checks one heel strike in the physics engine against the closed form.
    Crosscheck {
        /// Scenario file (gaits/*.toml).
        scenario: PathBuf,
        /// Time steps, s (comma-separated).
        #[arg(long, value_delimiter = ',', default_values_t = [1e-3, 5e-4, 2.5e-4, 1e-4])]
        dt: Vec<f64>,
        /// How the support ball is held.
        #[arg(long, value_enum, default_value_t = Support::Pin)]
        support: Support,
        /// Impact window, steps from the impact step on.
        #[arg(long, default_value_t = 2)]
        window_steps: usize,
        /// Solver substeps per step.
        #[arg(long)]
        substeps: Option<usize>,
        /// Relax (unbiased) sweeps per substep.
        #[arg(long)]
        relax: Option<usize>,
        /// Also write the cross-check as JSON to this file.
        #[arg(long)]
        json: Option<PathBuf>,
    },
    /// Writes a body model generated from Winter's anthropometric table (TOML, to stdout or --out).
    WinterModel {
        /// Standing height, m.
        #[arg(long)]
        height: f64,
        /// Body mass, kg.
        #[arg(long)]
        mass: f64,
        /// Output file (default: stdout).
        #[arg(long)]
        out: Option<PathBuf>,
    },
    /// Draws the figures, PNG and SVG: the closed-form ones (Figs 6, 7, 8 and the belt-mass
    /// study), and, if the walks folder holds walks, Fig 8 from the walks and Fig 10.
    Figures {
        /// Ground scenario.
        #[arg(long, default_value = "gaits/paper_ground.toml")]
        ground: PathBuf,
        /// Treadmill scenario.
        #[arg(long, default_value = "gaits/paper_treadmill.toml")]
        treadmill: PathBuf,
        /// A walking sweep folder (`heelstrike paper` writes output/paper/walking).
        #[arg(long, default_value = "output/paper/walking")]
        walks: PathBuf,
        /// Body model of the walks (for body weights).
        #[arg(long, default_value = "models/so2008.toml")]
        model: PathBuf,
        /// Output folder.
        #[arg(long, default_value = figures::DEFAULT_OUT)]
        out: PathBuf,
    },
    /// The paper's ground-versus-treadmill comparison (the default job).
    Paper {
        /// Ground scenario.
        #[arg(long, default_value = "gaits/paper_ground.toml")]
        ground: PathBuf,
        /// Treadmill scenario (driven belt; inertial belts are derived from it).
        #[arg(long, default_value = "gaits/paper_treadmill.toml")]
        treadmill: PathBuf,
        /// Output folder.
        #[arg(long, default_value = "output/paper")]
        out: PathBuf,
    },
    /// A batch sweep over speeds, surfaces, belt masses and restitutions, in parallel, one folder
    /// per run and a summary table (docs/sweeps.md). Until walking exists each run is the
    /// closed-form analysis of one heel strike (status `closed_form_only`), not a walking run.
    Sweep {
        /// Speeds, m/s (walking speed on the ground, belt speed on a treadmill).
        #[arg(
            long,
            value_delimiter = ',',
            allow_negative_numbers = true,
            default_values_t = [0.8, 1.0, 1.2, 1.4, 1.6]
        )]
        speeds: Vec<f64>,
        /// Surfaces: ground, belt_kinematic, belt_inertial.
        #[arg(
            long,
            value_delimiter = ',',
            default_value = "ground,belt_kinematic,belt_inertial"
        )]
        surfaces: Vec<String>,
        /// Belt masses for belt_inertial, kg [default: 5,20,50,200 when belt_inertial is swept].
        #[arg(
            long = "belt-mass",
            value_delimiter = ',',
            allow_negative_numbers = true
        )]
        belt_mass: Option<Vec<f64>>,
        /// Heel restitution coefficients [default: the paper's, 0.8 ground, 0.68 treadmill].
        #[arg(long, value_delimiter = ',', allow_negative_numbers = true)]
        restitution: Option<Vec<f64>>,
        /// Simulated time per run, s.
        #[arg(long, default_value_t = 60.0, allow_negative_numbers = true)]
        duration: f64,
        /// Runs at a time [default: the number of cores].
        #[arg(long)]
        jobs: Option<usize>,
        /// Run only shard K of N of the grid (runs with index % N = K − 1), e.g. 3/8.
        #[arg(long)]
        shard: Option<String>,
        /// Output folder (a restart with the same arguments resumes it).
        #[arg(long, default_value = "output/sweep")]
        out: PathBuf,
        /// Heel-strike posture for the closed-form runs.
        #[arg(long, default_value = "gaits/default_strike.toml")]
        scenario: PathBuf,
        /// Testing only: sleep this long in each run, ms.
        #[arg(long, hide = true, default_value_t = 0)]
        delay_ms: u64,
        /// What each run is: `walk` (a walking simulation, `simulate`'s defaults) or
        /// `closed-form` (the closed-form analysis of one heel strike).
        #[arg(long, default_value = "closed-form")]
        runner: String,
        /// Walking controller for `--runner walk`.
        #[arg(long, default_value = "gaits/walk.toml")]
        gait: PathBuf,
        /// Body model for `--runner walk`.
        #[arg(long, default_value = "models/so2008.toml")]
        model: PathBuf,
        /// `--runner walk` with `simulate --fast`'s step preset.
        #[arg(long)]
        fast: bool,
        /// `--runner walk` with `simulate --fastest`'s step preset.
        #[arg(long, conflicts_with = "fast")]
        fastest: bool,
    },
    /// Joins the summaries of sweep folders (shards of one grid) into one.
    Merge {
        /// Sweep folders, e.g. sweep/shard-*.
        #[arg(required = true)]
        dirs: Vec<PathBuf>,
        /// Output folder.
        #[arg(long)]
        out: PathBuf,
    },
}

/// Support hold of the cross-check.
#[derive(Clone, Copy, ValueEnum)]
enum Support {
    /// A revolute joint at the ball (bilateral, as the closed form).
    Pin,
    /// A unilateral contact with the surface's friction.
    Contact,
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
    match cli.command.unwrap_or(Command::Paper {
        ground: "gaits/paper_ground.toml".into(),
        treadmill: "gaits/paper_treadmill.toml".into(),
        out: "output/paper".into(),
    }) {
        Command::Simulate(args) => simulate(&args),
        Command::Impulse { scenario, json } => {
            let scenario = Scenario::load(&scenario)?;
            let analysis = analyse(&scenario);
            print!("{}", analysis_table(&analysis));
            if let Some(file) = json {
                write_json(&file, &analysis)?;
            }
            Ok(())
        }
        Command::Crosscheck {
            scenario,
            dt,
            support,
            window_steps,
            substeps,
            relax,
            json,
        } => {
            let scenario = Scenario::load(&scenario)?;
            let mut options = CrossCheckOptions {
                dts_s: dt,
                window_steps,
                ..Default::default()
            };
            if let Some(n) = substeps {
                options.settings.substeps = n;
            }
            if let Some(n) = relax {
                options.settings.relax_iterations = n;
            }
            options.settings.support = match support {
                Support::Pin => SupportHold::Pin,
                Support::Contact => SupportHold::Surface,
            };
            let check = crosscheck(&scenario, &options)?;
            print!("{}", crosscheck_table(&check));
            if let Some(file) = json {
                write_json(&file, &check)?;
            }
            Ok(())
        }
        Command::WinterModel { height, mass, out } => {
            let model = winter_model(height, mass)?;
            let text = toml::to_string_pretty(&model).expect("a model serialises");
            let text = format!(
                "# Generated by `heelstrike winter-model --height {height} --mass {mass}`.\n{text}"
            );
            match out {
                Some(file) => write_text(&file, &text),
                None => {
                    print!("{text}");
                    Ok(())
                }
            }
        }
        Command::Figures {
            ground,
            treadmill,
            walks,
            model,
            out,
        } => {
            let ground = Scenario::load(&ground)?;
            let treadmill = Scenario::load(&treadmill)?;
            let mut files = figures::closed_form_figures(&ground, &treadmill, &out)?;
            if walks.join(MANIFEST).is_file() {
                let weight = figures::walks::body_weight_n(&Model::load(&model)?);
                files.extend(figures::walk_figures(&walks, weight, &out)?);
            } else {
                eprintln!(
                    "no walks in {} (no {MANIFEST}): the walk figures (Fig 8 from walks, Fig 10) \
                     are drawn by `heelstrike paper`, or from a folder given with --walks",
                    walks.display()
                );
            }
            for file in files {
                eprintln!("wrote {}", file.display());
            }
            Ok(())
        }
        Command::Paper {
            ground,
            treadmill,
            out,
        } => {
            let ground = Scenario::load(&ground)?;
            let treadmill = Scenario::load(&treadmill)?;
            let table = paper_comparison(&ground, &treadmill);
            print!("{table}");
            std::fs::create_dir_all(&out).map_err(|source| Error::Write {
                file: out.clone(),
                source,
            })?;
            write_text(&out.join("closed_form_comparison.txt"), &table)?;
            write_json(&out.join("closed_form_ground.json"), &analyse(&ground))?;
            write_json(
                &out.join("closed_form_treadmill.json"),
                &analyse(&treadmill),
            )?;
            figures::closed_form_figures(&ground, &treadmill, &out.join("figures"))?;
            let jobs = std::thread::available_parallelism().map_or(1, std::num::NonZeroUsize::get);
            let model = Path::new("models/so2008.toml");
            let walking = walking_comparison(
                Path::new("gaits/walk.toml"),
                model,
                &out.join("walking"),
                jobs,
            )?;
            print!("\n{walking}");
            write_text(&out.join("walking_comparison.txt"), &walking)?;
            let weight = figures::walks::body_weight_n(&Model::load(model)?);
            figures::walk_figures(&out.join("walking"), weight, &out.join("figures"))?;
            eprintln!("wrote {}", out.display());
            Ok(())
        }
        Command::Sweep {
            speeds,
            surfaces,
            belt_mass,
            restitution,
            duration,
            jobs,
            shard,
            out,
            scenario,
            delay_ms,
            runner,
            gait,
            model,
            fast,
            fastest,
        } => {
            let surfaces = surfaces
                .iter()
                .map(|name| {
                    SurfaceKind::from_name(name).ok_or_else(|| Error::Argument {
                        argument: "surfaces".into(),
                        value: name.clone(),
                        reason: "must be ground, belt_kinematic or belt_inertial".into(),
                    })
                })
                .collect::<Result<Vec<_>>>()?;
            let belt_masses_kg = match belt_mass {
                Some(m) => m,
                None if surfaces.contains(&SurfaceKind::BeltInertial) => {
                    vec![5.0, 20.0, 50.0, 200.0]
                }
                None => Vec::new(),
            };
            let grid = SweepGrid {
                speeds_m_per_s: speeds,
                surfaces,
                belt_masses_kg,
                restitutions: restitution,
                duration_s: duration,
            };
            let shard = shard.as_deref().map(Shard::parse).transpose()?;
            let jobs = jobs.unwrap_or_else(|| {
                std::thread::available_parallelism().map_or(1, std::num::NonZeroUsize::get)
            });
            grid.validate()?;
            let report = match runner.as_str() {
                "closed-form" => {
                    let runner = ClosedFormRunner::load(&scenario)?
                        .with_delay(std::time::Duration::from_millis(delay_ms));
                    eprintln!(
                        "sweep: closed-form analysis of one heel strike per run (status \
                         closed_form_only); `--runner walk` simulates walking"
                    );
                    run_sweep(&grid, &runner, &out, jobs, shard, Progress::Auto)?
                }
                "walk" => {
                    let runner = WalkRunner::new(&gait, &model)
                        .with_step(StepSettings::preset(fast, fastest));
                    run_sweep(&grid, &runner, &out, jobs, shard, Progress::Auto)?
                }
                other => {
                    return Err(Error::Argument {
                        argument: "runner".into(),
                        value: other.into(),
                        reason: "must be walk or closed-form".into(),
                    });
                }
            };
            eprintln!(
                "sweep: {} runs ({} resumed, {} run now) in {:.2} s, {} failed, {} fell; {}",
                report.runs,
                report.resumed,
                report.ran,
                report.wall_s,
                report.failed.len(),
                report.fell.len(),
                out.join("summary.csv").display()
            );
            for (id, message) in &report.failed {
                eprintln!("  failed {id}: {message}");
            }
            Ok(())
        }
        Command::Merge { dirs, out } => {
            let report = merge(&dirs, &out)?;
            eprintln!(
                "merge: {} of {} runs from {} folders into {}",
                report.present,
                report.runs,
                dirs.len(),
                out.join("summary.csv").display()
            );
            if !report.missing.is_empty() {
                eprintln!(
                    "merge: {} missing (status `missing` in the summary): {}",
                    report.missing.len(),
                    report.missing.join(", ")
                );
            }
            Ok(())
        }
    }
}

fn write_text(file: &Path, text: &str) -> Result<()> {
    std::fs::write(file, text).map_err(|source| Error::Write {
        file: file.to_path_buf(),
        source,
    })
}

fn write_json(file: &Path, value: &impl serde::Serialize) -> Result<()> {
    let text = serde_json::to_string_pretty(value).expect("analysis serialises");
    write_text(file, &text)
}
