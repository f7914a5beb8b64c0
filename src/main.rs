//! The `heelstrike` command line: parses arguments and calls into the library.

use clap::{Parser, Subcommand, ValueEnum};
use heelstrike::crosscheck::{CrossCheckOptions, crosscheck, crosscheck_table};
use heelstrike::engine::SupportHold;
use heelstrike::error::{Error, Result};
use heelstrike::impulse::analyse;
use heelstrike::model::winter_model;
use heelstrike::report::{analysis_table, paper_comparison};
use heelstrike::scenario::Scenario;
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
            eprintln!("wrote {}", out.display());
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
