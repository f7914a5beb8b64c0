//! The search: seeded particle swarms (argmin's `ParticleSwarm`) from several seeds, each best
//! point refined locally ([`super::refine`]), and the best checked by its first-order
//! conditions.

use super::problem::Problem;
use super::refine::{FirstOrder, first_order, refine};
use crate::error::{Error, Result};
use crate::posture::Posture;
use argmin::core::{CostFunction, Executor, State};
use argmin::solver::particleswarm::ParticleSwarm;
use rand_xoshiro::Xoshiro256PlusPlus;
use rand_xoshiro::rand_core::SeedableRng;
use std::sync::atomic::{AtomicUsize, Ordering};

/// How the search is run.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct SearchSettings {
    /// Seed of the first swarm; swarm k uses `seed + k`.
    pub seed: u64,
    /// Independent swarms (starts).
    pub starts: usize,
    /// Particles per swarm.
    pub particles: usize,
    /// Iterations per swarm.
    pub iterations: u64,
}

impl Default for SearchSettings {
    fn default() -> Self {
        SearchSettings {
            seed: 16,
            starts: 4,
            particles: 24,
            iterations: 60,
        }
    }
}

/// The swarms' cost of an infeasible posture: this plus a multiple of its violation.
const PENALTY: f64 = 1e6;

/// The search's answer.
#[derive(Debug, Clone)]
pub struct SearchResult {
    /// The free angles at the optimum, rad.
    pub x: Vec<f64>,
    /// The closed optimal posture.
    pub posture: Posture,
    /// The objective there.
    pub value: f64,
    /// Its first-order conditions.
    pub first_order: FirstOrder,
    /// The refined value from each start (swarms, then the scenario's posture if feasible).
    pub start_values: Vec<f64>,
    /// Objective evaluations made.
    pub evaluations: usize,
}

/// argmin's view of the problem: the penalised objective over the free angles.
struct SwarmCost<'a> {
    problem: &'a Problem,
    evaluations: &'a AtomicUsize,
}

impl CostFunction for SwarmCost<'_> {
    type Param = Vec<f64>;
    type Output = f64;
    fn cost(&self, x: &Vec<f64>) -> std::result::Result<f64, argmin::core::Error> {
        self.evaluations.fetch_add(1, Ordering::Relaxed);
        Ok(match self.problem.feasible_value(x) {
            Ok((_, value)) => value,
            Err(why) => PENALTY * (1.0 + why.violation.min(1e3)),
        })
    }
}

/// Runs the swarms and refines their best points; an error if no feasible posture is found.
pub fn search(problem: &Problem, settings: &SearchSettings) -> Result<SearchResult> {
    let evaluations = AtomicUsize::new(0);
    let bounds = problem.free_bounds();
    let lower: Vec<f64> = bounds.iter().map(|b| b[0]).collect();
    let upper: Vec<f64> = bounds.iter().map(|b| b[1]).collect();
    let mut starts = Vec::new();
    for k in 0..settings.starts as u64 {
        let rng = Xoshiro256PlusPlus::seed_from_u64(settings.seed.wrapping_add(k));
        let solver = ParticleSwarm::new((lower.clone(), upper.clone()), settings.particles)
            .with_rng_generator(rng);
        let cost = SwarmCost {
            problem,
            evaluations: &evaluations,
        };
        let result = Executor::new(cost, solver)
            .configure(|state| state.max_iters(settings.iterations))
            .run()
            .map_err(|e| Error::Engine(format!("particle swarm: {e}")))?;
        if let Some(best) = result.state().get_best_param() {
            starts.push(best.position.clone());
        }
    }
    let own = problem.free_values(&problem.scenario.posture);
    starts.push(own);
    let mut refined = Vec::new();
    let mut nearest: Option<String> = None;
    for x in starts {
        match problem.feasible_value(&x) {
            Ok((_, value)) => refined.push(refine(problem, x, value, &evaluations)),
            Err(why) => nearest = nearest.or(Some(why.reason)),
        }
    }
    let start_values: Vec<f64> = refined.iter().map(|r| r.1).collect();
    let Some((x, value)) = refined.into_iter().min_by(|a, b| a.1.total_cmp(&b.1)) else {
        return Err(no_feasible(problem, settings, nearest));
    };
    let (posture, _) = problem
        .feasible_value(&x)
        .map_err(|why| no_feasible(problem, settings, Some(why.reason)))?;
    let first_order =
        first_order(problem, &x, value).map_err(|why| no_feasible(problem, settings, Some(why)))?;
    Ok(SearchResult {
        x,
        posture,
        value,
        first_order,
        start_values,
        evaluations: evaluations.into_inner(),
    })
}

/// The error of a search that found no feasible posture.
fn no_feasible(problem: &Problem, settings: &SearchSettings, reason: Option<String>) -> Error {
    Error::Posture {
        file: problem.bounds.file.clone(),
        reason: format!(
            "no feasible posture within these bounds ({} swarms of {} particles searched the {}; \
             {} solved): the best found: {}",
            settings.starts,
            settings.particles,
            problem
                .free
                .iter()
                .map(|a| a.field())
                .collect::<Vec<_>>()
                .join(", "),
            problem.solved.field(),
            reason.unwrap_or_else(|| "none".into())
        ),
    }
}
