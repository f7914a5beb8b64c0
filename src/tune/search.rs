//! The search, by the recipe's `search.method`:
//!
//! - CMA-ES (the `cmaes` crate) over the recipe's parameters scaled to [0, 1] by their bounds,
//!   seeded, its candidates walked in parallel on a pool of `jobs` threads. Every candidate of a
//!   generation is drawn from the seeded generator before any is walked, and each walk is
//!   deterministic, so the result does not depend on the thread count.
//! - A coordinate (compass) search: one parameter at a time, both candidates ± a fixed step
//!   walked (in parallel), the better kept if it beats the current gait. It is what a person does
//!   probing one value at a time, made reproducible; no crate among the well-kept optimisers
//!   (argmin's solvers, `cmaes`) offers it, and it is a loop over [`Evaluator::evaluate`].

use super::evaluate::{BOUNDS_PENALTY, Candidate, Evaluator};
use super::recipe::Method;
use crate::error::{Error, Result};
use cmaes::{CMAESOptions, DVector};
use std::sync::Mutex;

/// What a search is asked to do.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct SearchRun {
    pub seed: u64,
    /// Threads that walk candidates (no effect on the result).
    pub jobs: usize,
    pub generations: usize,
}

/// One generation's line of `generations.csv`.
#[derive(Debug, Clone)]
pub struct Generation {
    /// From 1; 0 is the start gait.
    pub index: usize,
    /// Candidates walked so far.
    pub evaluations: usize,
    /// The generation's best candidate.
    pub best: Candidate,
    /// Median score of the generation.
    pub median_score: f64,
    /// Best score of the whole search so far.
    pub best_so_far: f64,
}

/// One parameter of a coordinate search's sweep, tried: what its two moves scored.
#[derive(Debug, Clone, PartialEq)]
pub struct Step {
    /// The sweep, from 1.
    pub sweep: usize,
    /// The parameter's place in the recipe's order, from 0.
    pub parameter: usize,
    /// The scores of the parameter moved up and down by the step (`None`: at its bound the move
    /// was clamped to where it started, so not walked).
    pub up: Option<f64>,
    pub down: Option<f64>,
    /// The current gait's score after this parameter (lower than before it if a move was kept).
    pub current: f64,
    /// A move was kept.
    pub kept: bool,
}

/// What a search reports as it goes.
#[derive(Debug, Clone, Copy)]
pub enum Progress<'a> {
    /// A generation (a sweep of a coordinate search) has ended.
    Generation(&'a Generation),
    /// A coordinate search has tried one parameter (a sweep takes minutes; this says where it is).
    Step(&'a Step),
}

/// The search's result.
#[derive(Debug, Clone)]
pub struct Searched {
    pub generations: Vec<Generation>,
    /// The best candidate of the whole search (the start gait included), and its generation
    /// (0: the start gait).
    pub best: Candidate,
    pub best_generation: usize,
}

/// Parameter values of search point `x` (clamped to the bounds) and the out-of-bounds penalty.
fn values_of(e: &Evaluator, x: &DVector<f64>) -> (Vec<f64>, f64) {
    let mut penalty = 0.0;
    let values = e
        .recipe
        .parameters
        .iter()
        .zip(x.iter())
        .map(|(p, &u)| {
            let c = u.clamp(0.0, 1.0);
            penalty += (u - c) * (u - c);
            p.min + c * (p.max - p.min)
        })
        .collect();
    (values, BOUNDS_PENALTY * penalty)
}

/// Sorts a generation best first; ties broken by the values, so the order is the same however
/// the walks were scheduled.
fn sort(batch: &mut [Candidate]) {
    batch.sort_by(|a, b| {
        a.score.total_cmp(&b.score).then_with(|| {
            a.values
                .partial_cmp(&b.values)
                .unwrap_or(std::cmp::Ordering::Equal)
        })
    });
}

/// The pool of `jobs` threads the candidates walk on.
fn thread_pool(jobs: usize) -> Result<rayon::ThreadPool> {
    rayon::ThreadPoolBuilder::new()
        .num_threads(jobs)
        .build()
        .map_err(|err| Error::Argument {
            argument: "--jobs".into(),
            value: jobs.to_string(),
            reason: err.to_string(),
        })
}

/// Runs the search; `each` sees every generation (a sweep of a coordinate search) as it ends (to
/// write it at once) and, in a coordinate search, every parameter tried.
pub fn search(
    e: &Evaluator,
    run: &SearchRun,
    each: impl FnMut(Progress<'_>) -> Result<()>,
) -> Result<Searched> {
    match e.recipe.search.method {
        Method::CmaEs => cma_es(e, run, each),
        Method::Coordinate => coordinate(e, run, each),
    }
}

/// Generation 0: the start gait alone, so that the best is never worse than the start.
fn start_generation(e: &Evaluator) -> Generation {
    let start = e.evaluate(&e.start_values(), 0.0);
    Generation {
        index: 0,
        evaluations: 1,
        median_score: start.score,
        best_so_far: start.score,
        best: start,
    }
}

fn cma_es(
    e: &Evaluator,
    run: &SearchRun,
    mut each: impl FnMut(Progress<'_>) -> Result<()>,
) -> Result<Searched> {
    let r = &e.recipe;
    let mean: Vec<f64> = e
        .start_values()
        .iter()
        .zip(&r.parameters)
        .map(|(v, p)| (v - p.min) / (p.max - p.min))
        .collect();
    let walked: Mutex<Vec<Candidate>> = Mutex::new(Vec::new());
    let objective = |x: &DVector<f64>| {
        let (values, penalty) = values_of(e, x);
        let c = e.evaluate(&values, penalty);
        let score = c.score;
        walked.lock().expect("no walk panics").push(c);
        score
    };
    let mut cma = CMAESOptions::new(mean, r.search.sigma)
        .population_size(r.search.population.expect("checked for CMA-ES"))
        .max_generations(run.generations)
        .seed(run.seed)
        .tol_fun(0.0)
        .tol_fun_hist(0.0)
        .build(objective)
        .map_err(|err| {
            Error::invalid(&r.file, "search", format!("{err:?}"), "CMA-ES refused it")
        })?;
    let pool = thread_pool(run.jobs)?;
    let g0 = start_generation(e);
    each(Progress::Generation(&g0))?;
    let mut best: Option<(Candidate, usize)> = Some((g0.best.clone(), 0));
    let mut generations: Vec<Generation> = vec![g0];
    let mut evaluations = 1;
    for index in 1..=run.generations {
        let end = pool.install(|| cma.next_parallel());
        let mut batch = std::mem::take(&mut *walked.lock().expect("no walk panics"));
        if batch.is_empty() {
            break;
        }
        sort(&mut batch);
        evaluations += batch.len();
        if best.as_ref().is_none_or(|(b, _)| batch[0].score < b.score) {
            best = Some((batch[0].clone(), index));
        }
        let g = Generation {
            index,
            evaluations,
            median_score: batch[batch.len() / 2].score,
            best_so_far: best.as_ref().map_or(f64::NAN, |b| b.0.score),
            best: batch.swap_remove(0),
        };
        each(Progress::Generation(&g))?;
        generations.push(g);
        if end.is_some() {
            break;
        }
    }
    let (best, best_generation) =
        best.ok_or_else(|| Error::Engine("the search walked no candidate".into()))?;
    Ok(Searched {
        generations,
        best,
        best_generation,
    })
}

/// The two candidates of `current` with parameter `k` moved up and down by `sigma` of its range
/// (clamped to its bounds), walked in parallel; `None` where the clamp left it where it was.
fn moves(e: &Evaluator, current: &Candidate, k: usize) -> (Option<Candidate>, Option<Candidate>) {
    let p = &e.recipe.parameters[k];
    let step = e.recipe.search.sigma * (p.max - p.min);
    let moved_to = |to: f64| {
        let mut values = current.values.clone();
        values[k] = to.clamp(p.min, p.max);
        values
    };
    let (up, down) = (
        moved_to(current.values[k] + step),
        moved_to(current.values[k] - step),
    );
    rayon::join(
        || (up != current.values).then(|| e.evaluate(&up, 0.0)),
        || (down != current.values).then(|| e.evaluate(&down, 0.0)),
    )
}

/// The coordinate search: `run.generations` sweeps at most, each over the parameters in the
/// recipe's order. For each, the two candidates with it moved by ± `sigma` of its range (within
/// its bounds) are walked, and the better (the + one on a tie) becomes the current gait if it
/// scores below it. A sweep that keeps none ends the search. A sweep's record is its best
/// candidate (the current gait if it moved).
fn coordinate(
    e: &Evaluator,
    run: &SearchRun,
    mut each: impl FnMut(Progress<'_>) -> Result<()>,
) -> Result<Searched> {
    let r = &e.recipe;
    let pool = thread_pool(run.jobs)?;
    let g0 = start_generation(e);
    each(Progress::Generation(&g0))?;
    let mut current = g0.best.clone();
    let mut best_generation = 0;
    let mut evaluations = 1;
    let mut generations = vec![g0];
    for index in 1..=run.generations {
        let mut walked: Vec<Candidate> = Vec::new();
        let mut moved = false;
        for k in 0..r.parameters.len() {
            let (up, down) = pool.install(|| moves(e, &current, k));
            let (up_score, down_score) =
                (up.as_ref().map(|c| c.score), down.as_ref().map(|c| c.score));
            let tried: Vec<Candidate> = [up, down].into_iter().flatten().collect();
            evaluations += tried.len();
            let better = tried
                .iter()
                .min_by(|a, b| a.score.total_cmp(&b.score))
                .filter(|c| c.score < current.score)
                .cloned();
            walked.extend(tried);
            let kept = better.is_some();
            if let Some(c) = better {
                current = c;
                moved = true;
            }
            each(Progress::Step(&Step {
                sweep: index,
                parameter: k,
                up: up_score,
                down: down_score,
                current: current.score,
                kept,
            }))?;
        }
        sort(&mut walked);
        let median_score = walked.get(walked.len() / 2).map_or(f64::NAN, |c| c.score);
        if moved {
            best_generation = index;
        }
        let g = Generation {
            index,
            evaluations,
            median_score,
            best_so_far: current.score,
            best: if moved || walked.is_empty() {
                current.clone()
            } else {
                walked.swap_remove(0)
            },
        };
        each(Progress::Generation(&g))?;
        generations.push(g);
        if !moved {
            break;
        }
    }
    Ok(Searched {
        generations,
        best: current,
        best_generation,
    })
}
