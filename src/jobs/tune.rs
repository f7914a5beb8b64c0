//! `heelstrike tune RECIPE.toml`: a seeded CMA-ES (or coordinate) search of gait parameters
//! ([`crate::tune`]), written into `--out`:
//!
//! ```text
//! best_gait.toml    the best gait; its header says the command and seed that made it
//! generations.csv   per generation: best and median score, each target's term, the parameters
//! best.json         the best candidate: parameters, observations and terms per scenario
//! ```

use super::{available_jobs, check_out_folder};
use crate::error::{Error, Result};
use crate::gait::Gait;
use crate::tune::output::{GenerationsCsv, write_best};
use crate::tune::{Evaluator, Progress, Recipe, SearchRun, Searched, Step, search};
use std::path::{Path, PathBuf};

/// Options of `heelstrike tune`.
#[derive(Debug, Clone, PartialEq, clap::Args)]
pub struct TuneOptions {
    /// The recipe: free parameters, scenarios, targets, search settings (gaits/tune/*.toml).
    pub recipe: PathBuf,
    /// The start gait; the search's mean starts at its values.
    #[arg(long, default_value = "gaits/walk.toml")]
    pub gait: PathBuf,
    /// Body model.
    #[arg(long, default_value = "models/so2008.toml")]
    pub model: PathBuf,
    /// Seed of the search's random generator (CMA-ES; a coordinate search draws nothing).
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
    /// Candidates walked at a time, 1 to 1024 (no effect on the result) [default: the number of
    /// cores].
    #[arg(long, value_parser = clap::builder::RangedU64ValueParser::<usize>::new().range(1..=1024))]
    pub jobs: Option<usize>,
    /// Generations, 1 to 100000 [default: the recipe's].
    #[arg(long, value_parser = clap::builder::RangedU64ValueParser::<usize>::new().range(1..=100_000))]
    pub generations: Option<usize>,
    /// Output folder [default: output/tune/<recipe stem>].
    #[arg(long)]
    pub out: Option<PathBuf>,
}

impl TuneOptions {
    /// The output folder.
    pub fn out_dir(&self) -> PathBuf {
        self.out.clone().unwrap_or_else(|| {
            let stem = self
                .recipe
                .file_stem()
                .map_or("recipe".into(), |s| s.to_string_lossy());
            Path::new("output/tune").join(stem.as_ref())
        })
    }

    /// The command that reproduces the search: every option that changes the result.
    pub fn command(&self, generations: usize) -> String {
        format!(
            "heelstrike tune {} --gait {} --model {} --seed {} --generations {generations}",
            self.recipe.display(),
            self.gait.display(),
            self.model.display(),
            self.seed
        )
    }
}

/// Loads the recipe against the start gait, runs the search, writes its files; returns it.
pub fn tune(o: &TuneOptions) -> Result<Searched> {
    let out = o.out_dir();
    check_out_folder("--out", &out)?;
    let start = Gait::load(&o.gait)?;
    let recipe = Recipe::load(&o.recipe, &start)?;
    let generations = o.generations.unwrap_or(recipe.search.generations);
    let evaluator = Evaluator::new(recipe, &o.gait, &o.model)?;
    std::fs::create_dir_all(&out).map_err(|source| Error::Write {
        file: out.clone(),
        source,
    })?;
    let run = SearchRun {
        seed: o.seed,
        jobs: o.jobs.unwrap_or_else(available_jobs),
        generations,
    };
    let mut csv = GenerationsCsv::create(&out, &evaluator)?;
    let parameters = &evaluator.recipe.parameters;
    let searched = search(&evaluator, &run, |progress| match progress {
        Progress::Generation(g) => {
            eprintln!(
                "generation {:>3}: best {:.4}, median {:.4}, best so far {:.4} ({} walks)",
                g.index, g.best.score, g.median_score, g.best_so_far, g.evaluations
            );
            csv.push(g)
        }
        Progress::Step(s) => {
            eprintln!(
                "{}",
                step_line(s, parameters.len(), &parameters[s.parameter].path)
            );
            Ok(())
        }
    })?;
    let command = o.command(generations);
    write_best(&out, &evaluator, &searched, &command, o.seed)?;
    Ok(searched)
}

/// A coordinate search's line for one parameter tried:
/// `sweep <s>, <k> of <n> (<path>): + <score>, - <score>; current <score>`, then ` (moved)` if a
/// move was kept.
fn step_line(s: &Step, of: usize, path: &str) -> String {
    let score = |x: Option<f64>| {
        x.map_or("not walked (at its bound)".to_string(), |x| {
            format!("{x:.4}")
        })
    };
    format!(
        "sweep {}, {} of {of} ({path}): + {}, - {}; current {:.4}{}",
        s.sweep,
        s.parameter + 1,
        score(s.up),
        score(s.down),
        s.current,
        if s.kept { " (moved)" } else { "" }
    )
}

/// `heelstrike tune`: [`tune`], then a line on the best.
pub fn run(o: &TuneOptions) -> Result<()> {
    let s = tune(o)?;
    println!(
        "best score {:.4} (generation {} of {}; 0 is the start gait, score {:.4}); wrote {}",
        s.best.score,
        s.best_generation,
        s.generations.len() - 1,
        s.generations[0].best.score,
        o.out_dir().display()
    );
    Ok(())
}
