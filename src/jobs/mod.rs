//! The command-line jobs: one function per `heelstrike` subcommand, each taking one options
//! struct (a `clap::Args`, so its defaults are written once, in its field attributes, and
//! [`Default`] parses an empty command line).
//!
//! - [`paper`]: the main job, `heelstrike paper` (and `heelstrike` alone);
//! - [`sweep`]: `heelstrike sweep`;
//! - [`merge`], [`impulse`], [`crosscheck`], [`figures`], [`winter_model`]: the others.
//!
//! `heelstrike simulate` calls [`crate::sim::walk`] directly.

pub mod optimise;
pub mod paper;
pub mod sweep;
pub mod trial;
pub mod tune;

use crate::crosscheck::{CrossCheckOptions, crosscheck_table};
use crate::engine::SupportHold;
use crate::error::{Error, Result};
use crate::impulse::analyse;
use crate::model::Model;
use crate::report::analysis_table;
use crate::scenario::Scenario;
use crate::sweep::manifest::MANIFEST;
use std::path::{Path, PathBuf};

/// The options of a `clap::Args` struct given no arguments: its defaults.
pub(crate) fn defaults<T: clap::Args + clap::FromArgMatches>(name: &'static str) -> T {
    let command = T::augment_args(clap::Command::new(name).no_binary_name(true));
    let matches = command.get_matches_from(std::iter::empty::<String>());
    T::from_arg_matches(&matches).expect("the defaults parse")
}

/// `Ok` if `dir` can be an output folder: it, or the nearest of its parents that exists, is a
/// folder; else [`Error::Argument`] for `argument` saying which path is a file.
pub fn check_out_folder(argument: &str, dir: &Path) -> Result<()> {
    let existing = dir.ancestors().find(|p| p.exists());
    match existing {
        Some(p) if !p.as_os_str().is_empty() && !p.is_dir() => Err(Error::Argument {
            argument: argument.into(),
            value: dir.display().to_string(),
            reason: format!("{} is a file, not a folder", p.display()),
        }),
        _ => Ok(()),
    }
}

/// Writes `text` to `file`.
pub fn write_text(file: &Path, text: &str) -> Result<()> {
    std::fs::write(file, text).map_err(|source| Error::Write {
        file: file.to_path_buf(),
        source,
    })
}

/// Writes `value` to `file` as pretty JSON (no final newline).
pub fn write_json(file: &Path, value: &impl serde::Serialize) -> Result<()> {
    let text = serde_json::to_string_pretty(value).expect("analysis serialises");
    write_text(file, &text)
}

/// `heelstrike impulse`: closed-form impulse analysis of one heel-strike scenario.
#[derive(Debug, Clone, clap::Args)]
pub struct ImpulseOptions {
    /// Scenario file (gaits/*.toml).
    pub scenario: PathBuf,
    /// Also write the full analysis as JSON to this file.
    #[arg(long)]
    pub json: Option<PathBuf>,
}

/// Prints the analysis table of the scenario (and writes its JSON if asked).
pub fn impulse(o: &ImpulseOptions) -> Result<()> {
    let analysis = analyse(&Scenario::load(&o.scenario)?);
    print!("{}", analysis_table(&analysis));
    match &o.json {
        Some(file) => write_json(file, &analysis),
        None => Ok(()),
    }
}

/// Support hold of the cross-check.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum Support {
    /// A revolute joint at the ball (bilateral, as the closed form).
    Pin,
    /// A unilateral contact with the surface's friction (rows against the `unilateral` law).
    Contact,
}

/// `heelstrike crosscheck`: one heel strike in the physics engine against the closed form.
#[derive(Debug, Clone, clap::Args)]
pub struct CrosscheckOptions {
    /// Scenario file (gaits/*.toml).
    pub scenario: PathBuf,
    /// Time steps, s, each in [1e-6, 0.01] (comma-separated).
    #[arg(
        long,
        value_delimiter = ',',
        default_value = "1e-3,5e-4,2.5e-4,1e-4",
        allow_negative_numbers = true,
        value_parser = crate::input::dt_arg
    )]
    pub dt: Vec<f64>,
    /// How the support ball is held.
    #[arg(long, value_enum, default_value_t = Support::Pin)]
    pub support: Support,
    /// Impact window, steps from the impact step on, 1 to 100.
    #[arg(long, default_value_t = 2, allow_negative_numbers = true, value_parser = clap::builder::RangedU64ValueParser::<usize>::new().range(1..=100))]
    pub window_steps: usize,
    /// Solver substeps per step, 1 to 64 [default: the engine's, 4].
    #[arg(long, allow_negative_numbers = true, value_parser = clap::builder::RangedU64ValueParser::<usize>::new().range(1..=64))]
    pub substeps: Option<usize>,
    /// Relax (unbiased) sweeps per substep, 1 to 64 [default: the engine's, 8].
    #[arg(long, allow_negative_numbers = true, value_parser = clap::builder::RangedU64ValueParser::<usize>::new().range(1..=64))]
    pub relax: Option<usize>,
    /// Natural frequency of the heel's (and a contact support's) softness, Hz, in [1, 10000]
    /// [default: rapier's, 60; walks use 120] (docs/engine.md, "Contact stiffness").
    #[arg(long, allow_negative_numbers = true, value_parser = crate::input::contact_hz_arg)]
    pub contact_hz: Option<f64>,
    /// Also write the cross-check as JSON to this file.
    #[arg(long)]
    pub json: Option<PathBuf>,
}

/// Prints the cross-check table (and writes its JSON if asked).
pub fn crosscheck(o: &CrosscheckOptions) -> Result<()> {
    let scenario = Scenario::load(&o.scenario)?;
    let mut options = CrossCheckOptions {
        dts_s: o.dt.clone(),
        window_steps: o.window_steps,
        ..Default::default()
    };
    let settings = &mut options.settings;
    settings.substeps = o.substeps.unwrap_or(settings.substeps);
    settings.relax_iterations = o.relax.unwrap_or(settings.relax_iterations);
    settings.contact_frequency_hz = o.contact_hz.unwrap_or(settings.contact_frequency_hz);
    settings.support = match o.support {
        Support::Pin => SupportHold::Pin,
        Support::Contact => SupportHold::Surface,
    };
    let check = crate::crosscheck::crosscheck(&scenario, &options)?;
    print!("{}", crosscheck_table(&check));
    match &o.json {
        Some(file) => write_json(file, &check),
        None => Ok(()),
    }
}

/// `heelstrike winter-model`: a body model from Winter's anthropometric table.
#[derive(Debug, Clone, clap::Args)]
pub struct WinterModelOptions {
    /// Standing height, m, in [0.5, 2.75] (segment lengths from Winter's table).
    #[arg(long, allow_negative_numbers = true, value_parser = crate::input::height_arg,
          required_unless_present = "lengths", conflicts_with = "lengths")]
    pub height: Option<f64>,
    /// Body mass, kg, in [10, 300].
    #[arg(long, allow_negative_numbers = true, value_parser = crate::input::body_mass_arg)]
    pub mass: f64,
    /// Measured segment lengths instead of a height: a TOML file with `trunk_m`, `thigh_m`,
    /// `shank_m`, `foot_m`, `ankle_height_m`, `heel_behind_ankle_m` (a trial's `lengths.toml`).
    #[arg(long)]
    pub lengths: Option<PathBuf>,
    /// Output file (default: stdout).
    #[arg(long)]
    pub out: Option<PathBuf>,
}

/// Writes the model as TOML, with a header line saying how it was made.
pub fn winter_model(o: &WinterModelOptions) -> Result<()> {
    let mass = o.mass;
    let (model, how) = match (o.height, &o.lengths) {
        (Some(height), _) => (
            crate::model::winter_model(height, mass)?,
            format!("--height {height} --mass {mass}"),
        ),
        (None, Some(file)) => {
            let text = crate::error::read_text(file)?;
            let lengths: crate::model::BodyLengths = toml::from_str(&text).map_err(|e| {
                crate::input::parse_error(file, &text, "segment lengths", e.to_string())
            })?;
            let model = crate::model::winter_model_measured(mass, &lengths, file)?;
            (model, format!("--lengths {} --mass {mass}", file.display()))
        }
        (None, None) => unreachable!("clap requires --height or --lengths"),
    };
    let text = toml::to_string_pretty(&model).expect("a model serialises");
    let text = format!("# Generated by `heelstrike winter-model {how}`.\n{text}");
    match &o.out {
        Some(file) => {
            write_text(file, &text)?;
            eprintln!("wrote {} ({})", file.display(), model.name);
            Ok(())
        }
        None => {
            print!("{text}");
            Ok(())
        }
    }
}

/// `heelstrike figures`: the closed-form figures, and the walk figures if there are walks.
#[derive(Debug, Clone, clap::Args)]
pub struct FiguresOptions {
    /// Ground scenario.
    #[arg(long, default_value = "gaits/paper_ground.toml")]
    pub ground: PathBuf,
    /// Treadmill scenario.
    #[arg(long, default_value = "gaits/paper_treadmill.toml")]
    pub treadmill: PathBuf,
    /// A walking sweep folder (`heelstrike paper` writes output/paper/walking, the default;
    /// a folder given here must hold finished walks).
    #[arg(long)]
    pub walks: Option<PathBuf>,
    /// Body model of the walks (for body weights).
    #[arg(long, default_value = "models/so2008.toml")]
    pub model: PathBuf,
    /// Output folder.
    #[arg(long, default_value = crate::figures::DEFAULT_OUT)]
    pub out: PathBuf,
}

/// Where `heelstrike paper` writes its walks: the default of `figures --walks`.
pub const DEFAULT_WALKS: &str = "output/paper/walking";

/// Draws the figures and lists the files on stderr. The walk figures need finished walks: in a
/// folder given with `--walks` (else an error naming what is missing), or in
/// [`DEFAULT_WALKS`] (else they are skipped, saying so).
pub fn figures(o: &FiguresOptions) -> Result<()> {
    check_out_folder("out", &o.out)?;
    let ground = Scenario::load(&o.ground)?;
    let treadmill = Scenario::load(&o.treadmill)?;
    let walks = o.walks.clone().unwrap_or_else(|| DEFAULT_WALKS.into());
    let missing = missing_walks(&walks);
    if let (Some(_), Some(reason)) = (&o.walks, &missing) {
        return Err(Error::Argument {
            argument: "walks".into(),
            value: walks.display().to_string(),
            reason: reason.clone(),
        });
    }
    let mut files = crate::figures::closed_form_figures(&ground, &treadmill, &o.out)?;
    match missing {
        None => {
            let weight = crate::figures::walks::body_weight_n(&Model::load(&o.model)?);
            files.extend(crate::figures::walk_figures(&walks, weight, &o.out)?);
        }
        Some(reason) => eprintln!(
            "skipped the walk figures (Fig 8 from walks, Fig 10): {} {reason}; \
             `heelstrike paper` writes the walks there, or give a walking sweep with --walks",
            walks.display()
        ),
    }
    for file in files {
        eprintln!("wrote {}", file.display());
    }
    Ok(())
}

/// Why `dir` holds no walks to draw (`None` if it does): no such folder, no `sweep.json`, a
/// sweep of another runner, or no finished walk.
fn missing_walks(dir: &Path) -> Option<String> {
    if !dir.is_dir() {
        return Some("does not exist, or is not a folder".into());
    }
    let manifest = match crate::sweep::manifest::Manifest::load(dir) {
        Ok(m) => m,
        Err(e) => return Some(format!("is not a sweep folder ({e})")),
    };
    if !manifest.runner.starts_with("walking") {
        let kind = manifest.runner.split(' ').next().unwrap_or_default();
        return Some(format!(
            "holds a `{kind}` sweep, not walks (`sweep --runner walk` or `heelstrike paper` \
             writes walks)"
        ));
    }
    match crate::figures::walks::load_runs(dir) {
        Ok(runs) if runs.is_empty() => Some(format!(
            "holds no finished walk (no runs/<id>/strikes.jsonl of the {} runs of {MANIFEST})",
            manifest.runs.len()
        )),
        Ok(_) => None,
        Err(e) => Some(format!("cannot be read: {e}")),
    }
}

/// `heelstrike merge`: joins the summaries of sweep folders (shards of one grid) into one.
#[derive(Debug, Clone, clap::Args)]
pub struct MergeOptions {
    /// Sweep folders, e.g. sweep/shard-*.
    #[arg(required = true)]
    pub dirs: Vec<PathBuf>,
    /// Output folder.
    #[arg(long)]
    pub out: PathBuf,
}

/// Merges ([`crate::sweep::merge()`]) and reports on stderr.
pub fn merge(o: &MergeOptions) -> Result<()> {
    check_out_folder("out", &o.out)?;
    let report = crate::sweep::merge(&o.dirs, &o.out)?;
    eprintln!(
        "merge: {} of {} runs from {} folders into {}",
        report.present,
        report.runs,
        o.dirs.len(),
        o.out.join(crate::sweep::table::SUMMARY_CSV).display()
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

/// Threads to use when not told: the machine's.
pub fn available_jobs() -> usize {
    std::thread::available_parallelism().map_or(1, std::num::NonZeroUsize::get)
}
