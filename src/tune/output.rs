//! The search's files: `best_gait.toml` (its header says the command that made it),
//! `generations.csv` (one line per generation: best, median, each target's term of the best)
//! and `best.json` (the best candidate's parameters, observations and terms per scenario).

use super::evaluate::{Candidate, Evaluator};
use super::search::{Generation, Searched};
use crate::error::{Error, Result};
use serde::Serialize;
use std::collections::BTreeMap;
use std::io::Write;
use std::path::Path;

/// The best gait's file name in the output folder.
pub const BEST_GAIT: &str = "best_gait.toml";
/// The per-generation table.
pub const GENERATIONS_CSV: &str = "generations.csv";
/// The best candidate's terms.
pub const BEST_JSON: &str = "best.json";

fn write_error(file: &Path) -> impl Fn(std::io::Error) -> Error + '_ {
    move |source| Error::Write {
        file: file.to_path_buf(),
        source,
    }
}

/// `generations.csv`, appended to one generation at a time (so a stopped search keeps them).
pub struct GenerationsCsv {
    file: std::path::PathBuf,
    out: std::fs::File,
    targets: Vec<&'static str>,
}

impl GenerationsCsv {
    /// Creates the file in `dir` with its header: generation (0: the start gait), evaluations, best_score,
    /// median_score, best_so_far_score, each target's weighted term of the generation's best
    /// (summed over scenarios), then each parameter of it.
    pub fn create(dir: &Path, e: &Evaluator) -> Result<GenerationsCsv> {
        let file = dir.join(GENERATIONS_CSV);
        let mut out = std::fs::File::create(&file).map_err(write_error(&file))?;
        let targets = e.target_names();
        let mut head = vec![
            "generation",
            "evaluations",
            "best_score",
            "median_score",
            "best_so_far_score",
        ]
        .into_iter()
        .map(String::from)
        .collect::<Vec<_>>();
        head.extend(targets.iter().map(|t| format!("{t}_term")));
        head.extend(e.recipe.parameters.iter().map(|p| p.path.clone()));
        writeln!(out, "{}", head.join(",")).map_err(write_error(&file))?;
        Ok(GenerationsCsv { file, out, targets })
    }

    /// Appends generation `g`.
    pub fn push(&mut self, g: &Generation) -> Result<()> {
        let totals = g.best.totals();
        let mut cells = vec![
            g.index.to_string(),
            g.evaluations.to_string(),
            g.best.score.to_string(),
            g.median_score.to_string(),
            g.best_so_far.to_string(),
        ];
        cells.extend(
            self.targets
                .iter()
                .map(|t| totals.get(t).copied().unwrap_or(0.0).to_string()),
        );
        cells.extend(g.best.values.iter().map(|v| v.to_string()));
        writeln!(self.out, "{}", cells.join(",")).map_err(write_error(&self.file))
    }
}

/// `best.json`.
#[derive(Serialize)]
struct BestJson<'a> {
    command: &'a str,
    seed: u64,
    generation: usize,
    score: f64,
    /// The start gait's score under the same recipe.
    start_score: f64,
    parameters: BTreeMap<&'a str, f64>,
    /// Target name → weighted term summed over the scenarios.
    totals: BTreeMap<&'static str, f64>,
    candidate: &'a Candidate,
}

/// Writes `best_gait.toml` and `best.json` for the search's best into `dir`.
pub fn write_best(dir: &Path, e: &Evaluator, s: &Searched, command: &str, seed: u64) -> Result<()> {
    let start_score = s.generations[0].best.score;
    let best = &s.best;
    let parameters: BTreeMap<&str, f64> = e
        .recipe
        .parameters
        .iter()
        .zip(&best.values)
        .map(|(p, v)| (p.path.as_str(), *v))
        .collect();
    let json = BestJson {
        command,
        seed,
        generation: s.best_generation,
        score: best.score,
        start_score,
        parameters: parameters.clone(),
        totals: best.totals(),
        candidate: best,
    };
    let file = dir.join(BEST_JSON);
    let text = serde_json::to_string_pretty(&json).expect("the best candidate serialises");
    std::fs::write(&file, text).map_err(write_error(&file))?;
    let mut gait = e
        .gait(&best.values)
        .map_err(|why| Error::invalid(&e.recipe.file, "parameters", "(the best candidate)", why))?;
    let stem = e
        .recipe
        .file
        .file_stem()
        .map_or("recipe".into(), |s| s.to_string_lossy());
    gait.description = format!("{} (tuned: {stem}, seed {seed})", gait.description);
    let mut text = format!(
        "# Made by: {command}\n# seed {seed}; best of generation {} of {} (0: the start gait), score \
         {:.4} (start gait {start_score:.4}); --jobs does not change the result.\n# Recipe: {}\n",
        s.best_generation,
        s.generations.len() - 1,
        best.score,
        e.recipe.description
    );
    for (path, v) in &parameters {
        text += &format!("#   {path} = {v}\n");
    }
    text += "\n";
    text += &toml::to_string(&gait).expect("a gait serialises");
    let file = dir.join(BEST_GAIT);
    std::fs::write(&file, text).map_err(write_error(&file))
}
