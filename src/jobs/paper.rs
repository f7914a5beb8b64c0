//! The main job (`heelstrike paper`, and `heelstrike` with no command): the paper's
//! ground-versus-treadmill comparison, closed form then walks, with its figures.
//!
//! Writes into `out`: `closed_form_comparison.txt`, `closed_form_ground.json`,
//! `closed_form_treadmill.json`, `support_laws.txt` ([`crate::study::support`]),
//! `walking_comparison.txt`, `walking_every_joint.txt` (every
//! site against each law, [`crate::report::walks_every_joint`]), `walking/` (a sweep folder,
//! [`crate::sweep::paper`]), `figures/`, and the shipped trials: `trials/<name>/` (as
//! `heelstrike trial` writes them) and `trials_vs_walks.txt` (their heel strikes beside the
//! simulated walks').

use super::{available_jobs, write_json, write_text};
use crate::error::{Error, Result};
use crate::figures;
use crate::impulse::analyse;
use crate::model::Model;
use crate::report::paper_comparison;
use crate::scenario::Scenario;
use crate::study::support::{
    study_speeds, support_numbers, support_study, support_summary, support_table,
};
use crate::sweep::SweepReport;
use crate::sweep::manifest::Superseded;
use crate::sweep::paper::{paper_grid, walking_comparison};
use crate::sweep::run::run_folder;
use crate::sweep::runner::Runner;
use crate::sweep::walking::WalkRunner;
use std::path::PathBuf;

/// Options of the main job.
#[derive(Debug, Clone, PartialEq, clap::Args)]
pub struct PaperOptions {
    /// Ground scenario.
    #[arg(long, default_value = "gaits/paper_ground.toml")]
    pub ground: PathBuf,
    /// Treadmill scenario (driven belt; inertial belts are derived from it).
    #[arg(long, default_value = "gaits/paper_treadmill.toml")]
    pub treadmill: PathBuf,
    /// Walking controller of the walks.
    #[arg(long, default_value = "gaits/walk.toml")]
    pub gait: PathBuf,
    /// Body model of the walks.
    #[arg(long, default_value = "models/so2008.toml")]
    pub model: PathBuf,
    /// Motion-capture trials whose heel strikes are set beside the simulated walks' (the
    /// shipped ones are built in).
    #[arg(long, num_args = 1.., default_values = crate::builtin::SHIPPED_TRIALS)]
    pub trials: Vec<PathBuf>,
    /// Output folder.
    #[arg(long, default_value = "output/paper")]
    pub out: PathBuf,
    /// Move walks left in `<out>/walking` by another version, gait or model aside to
    /// `walking.superseded-<k>` and keep them (default: replace them once the new walks have
    /// finished).
    #[arg(long)]
    pub keep_superseded: bool,
}

impl Default for PaperOptions {
    /// The defaults of `heelstrike paper`.
    fn default() -> Self {
        super::defaults("paper")
    }
}

/// Runs the main job: prints both comparison tables and writes the files listed above;
/// [`Error::RunsFailed`] (exit code 4) at the end if any walk failed (a fall is a result).
pub fn run(o: &PaperOptions) -> Result<()> {
    super::check_out_folder("out", &o.out)?;
    let ground = Scenario::load(&o.ground)?;
    let treadmill = Scenario::load(&o.treadmill)?;
    // The walks' gait, model and start posture are checked before anything is computed.
    WalkRunner::new(&o.gait, &o.model).check(&paper_grid().runs()?)?;
    closed_form(o, &ground, &treadmill)?;
    let report = walks(o)?;
    let trials_failed = trials_beside_walks(o)?;
    eprintln!("wrote {}", o.out.display());
    if report.failed.is_empty() && trials_failed.is_empty() {
        return Ok(());
    }
    for (id, message) in report.failed.iter().chain(&trials_failed) {
        eprintln!("  failed {id}: {message}");
    }
    Err(Error::RunsFailed {
        failed: report.failed.len() + trials_failed.len(),
        runs: report.runs + o.trials.len(),
        summary: o.out.join("walking").join(crate::sweep::table::SUMMARY_CSV),
    })
}

/// The trials analysed into `<out>/trials/<stem>/` and their heel strikes beside the simulated
/// ground walk nearest each trial's speed (`trials_vs_walks.txt`); the trials that failed, with
/// their messages (the others go on).
fn trials_beside_walks(o: &PaperOptions) -> Result<Vec<(String, String)>> {
    use crate::trial::beside::{beside_table, trial_facts, walk_facts};
    let settings = crate::trial::report::TrialSettings::defaults()?;
    let outputs = super::trial::TrialOutputs {
        mcap: true,
        figures: true,
    };
    let ground_walks: Vec<(f64, PathBuf)> = paper_grid()
        .runs()?
        .into_iter()
        .filter(|r| r.surface == crate::scenario::Surface::Ground)
        .map(|r| (r.speed_m_per_s, run_folder(&o.out.join("walking"), &r.id)))
        .collect();
    let (mut rows, mut failed) = (Vec::new(), Vec::new());
    for file in &o.trials {
        let stem = file
            .file_stem()
            .unwrap_or_default()
            .to_string_lossy()
            .into_owned();
        let analysed = crate::trial::report::analyse(file, &settings).and_then(|a| {
            super::trial::write_trial(&a, &o.out.join("trials").join(&stem), outputs)?;
            Ok(a)
        });
        let a = match analysed {
            Ok(a) => a,
            Err(e) => {
                failed.push((file.display().to_string(), e.to_string()));
                continue;
            }
        };
        let facts = trial_facts(&a);
        let nearest = facts.speed_m_per_s.and_then(|v| {
            ground_walks
                .iter()
                .min_by(|a, b| (a.0 - v).abs().total_cmp(&(b.0 - v).abs()))
        });
        rows.push((facts, nearest.and_then(|(_, dir)| walk_facts(dir).ok())));
    }
    let table = beside_table(&rows);
    print!("\n{table}");
    write_text(&o.out.join("trials_vs_walks.txt"), &table)?;
    Ok(failed)
}

/// The closed-form comparison: its table, both analyses and the closed-form figures.
fn closed_form(o: &PaperOptions, ground: &Scenario, treadmill: &Scenario) -> Result<()> {
    let table = paper_comparison(ground, treadmill);
    print!("{table}");
    std::fs::create_dir_all(&o.out).map_err(|source| Error::Write {
        file: o.out.clone(),
        source,
    })?;
    write_text(&o.out.join("closed_form_comparison.txt"), &table)?;
    write_json(&o.out.join("closed_form_ground.json"), &analyse(ground))?;
    write_json(
        &o.out.join("closed_form_treadmill.json"),
        &analyse(treadmill),
    )?;
    figures::closed_form_figures(ground, treadmill, &o.out.join("figures"))?;
    let support = support_study(ground, treadmill, &study_speeds())?;
    print!("\n{}", support_summary(&support));
    write_text(&o.out.join("support_laws.txt"), &support_table(&support))?;
    let numbers = support_numbers(&support, ground);
    figures::numbers::record(&o.out.join("figures"), "support_laws", numbers)?;
    Ok(())
}

/// The walks: the sweep, its comparison table and the walk figures; the sweep's report.
fn walks(o: &PaperOptions) -> Result<SweepReport> {
    let walking_dir = o.out.join("walking");
    let policy = if o.keep_superseded {
        Superseded::Keep
    } else {
        Superseded::Replace
    };
    let (table, report) =
        walking_comparison(&o.gait, &o.model, &walking_dir, available_jobs(), policy)?;
    print!("\n{table}");
    write_text(&o.out.join("walking_comparison.txt"), &table)?;
    let runs: Vec<(String, PathBuf)> = (paper_grid().runs()?.into_iter())
        .map(|r| (r.id.clone(), run_folder(&walking_dir, &r.id)))
        .collect();
    let every = crate::report::walks_every_joint(&runs);
    write_text(&o.out.join("walking_every_joint.txt"), &every)?;
    let weight = figures::walks::body_weight_n(&Model::load(&o.model)?);
    figures::walk_figures(&walking_dir, weight, &o.out.join("figures"))?;
    Ok(report)
}
