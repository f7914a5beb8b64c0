//! Local refinement and the first-order check. The refinement is a projected Newton method on the
//! box of the free angles (finite-difference gradient and Hessian). When the search ends on a
//! constraint beyond the box (a point of the body reaching the surface, as the front ball of a
//! flat-footed landing, or the solved angle at its bound), that constraint is made an equality by
//! solving one more free angle for it, and Newton runs again on the angles left. The check is the
//! Karush–Kuhn–Tucker condition: the gradient, less the active constraints' gradients times
//! their multipliers (≥ 0), projected onto the box, relative to the objective.

use super::problem::{Keep, Problem};
use crate::posture::{Posture, PostureAngle};
use nalgebra::{DMatrix, DVector};
use std::sync::atomic::{AtomicUsize, Ordering};

/// Step of the central differences of gradients, rad.
pub const GRADIENT_STEP_RAD: f64 = 1e-5;
/// Step of the second differences of the Hessian, rad.
const HESSIAN_STEP_RAD: f64 = 1e-4;
/// Newton stops once the projected gradient is below this, relative (per rad).
const POLISH_TOLERANCE: f64 = 1e-11;
/// A free angle within this of a bound (rad) counts as on it.
const ON_BOUND_RAD: f64 = 1e-12;
/// A constraint within this of zero (m or rad) counts as active.
pub const ACTIVE_TOLERANCE: f64 = 1e-7;

/// A constraint c ≥ 0 beyond the box of the free angles.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Constraint {
    /// The height of a named point above the surface, m.
    Height(&'static str),
    /// The solved angle above its lower bound, rad.
    SolvedAboveLower,
    /// The solved angle below its upper bound, rad.
    SolvedBelowUpper,
    /// The walker's heel approach speed above its lower bound, m/s (walking speed held).
    ApproachAboveLower,
    /// The walker's heel approach speed below its upper bound, m/s (walking speed held).
    ApproachBelowUpper,
}

impl Constraint {
    /// Its value at posture `p` (≥ 0 when met).
    pub fn value(self, problem: &Problem, p: &Posture) -> f64 {
        let mut q = *p;
        let solved = *q.angle_mut(problem.solved);
        let [lo, hi] = problem.bounds.of(problem.solved);
        match self {
            Constraint::Height(name) => p
                .points(&problem.scenario.model)
                .named()
                .iter()
                .find(|(n, _)| *n == name)
                .map_or(f64::INFINITY, |(_, v)| v.y),
            Constraint::SolvedAboveLower => solved - lo,
            Constraint::SolvedBelowUpper => hi - solved,
            Constraint::ApproachAboveLower | Constraint::ApproachBelowUpper => {
                let approach = -problem.relative_heel_velocity(p).y;
                let [lo, hi] = problem.bounds.heel_approach_m_per_s;
                if self == Constraint::ApproachAboveLower {
                    approach - lo
                } else {
                    hi - approach
                }
            }
        }
    }

    /// For messages and `optimum.json`.
    pub fn describe(self, problem: &Problem) -> String {
        let solved = problem.solved.field();
        match self {
            Constraint::Height(name) => format!("{name} on the surface"),
            Constraint::SolvedAboveLower => format!("{solved} at its lower bound"),
            Constraint::SolvedBelowUpper => format!("{solved} at its upper bound"),
            Constraint::ApproachAboveLower => "heel approach at its lower bound".into(),
            Constraint::ApproachBelowUpper => "heel approach at its upper bound".into(),
        }
    }
}

/// The constraints met with equality (within [`ACTIVE_TOLERANCE`]) at `p`.
pub fn active_constraints(problem: &Problem, p: &Posture) -> Vec<Constraint> {
    let points = p.points(&problem.scenario.model).named();
    let approach = match problem.keep {
        Keep::HeelVelocity => vec![],
        Keep::WalkingSpeed { .. } => {
            vec![
                Constraint::ApproachAboveLower,
                Constraint::ApproachBelowUpper,
            ]
        }
    };
    points
        .iter()
        .map(|(n, _)| *n)
        .filter(|n| *n != "support_ball" && *n != "front_heel")
        .map(Constraint::Height)
        .chain([Constraint::SolvedAboveLower, Constraint::SolvedBelowUpper])
        .chain(approach)
        .filter(|c| c.value(problem, p) < ACTIVE_TOLERANCE)
        .collect()
}

/// The objective as Newton sees it: optionally with free angle `tie.1` solved so that
/// constraint `tie.0` holds with equality.
struct Local<'a> {
    problem: &'a Problem,
    tie: Option<(Constraint, usize)>,
}

impl Local<'_> {
    /// `x` with the tied angle solved (Newton, finite-difference slope); `None` if it fails.
    fn expand(&self, x: &[f64]) -> Option<Vec<f64>> {
        let Some((c, d)) = self.tie else {
            return Some(x.to_vec());
        };
        let mut y = x.to_vec();
        let at = |y: &[f64]| {
            self.problem
                .posture_at(y)
                .ok()
                .map(|p| c.value(self.problem, &p))
        };
        for _ in 0..40 {
            let v = at(&y)?;
            if v.abs() <= 1e-15 {
                return Some(y);
            }
            let (mut plus, mut minus) = (y.clone(), y.clone());
            plus[d] += 1e-7;
            minus[d] -= 1e-7;
            let slope = (at(&plus)? - at(&minus)?) / 2e-7;
            let next = y[d] - v / slope;
            if !next.is_finite() {
                return None;
            }
            let moved = (next - y[d]).abs();
            y[d] = next;
            if moved < 1e-16 {
                break;
            }
        }
        (at(&y)?.abs() <= 1e-12).then_some(y)
    }

    /// The objective through the closure only (no bounds), for differences.
    fn raw(&self, x: &[f64]) -> Option<f64> {
        let y = self.expand(x)?;
        let p = self.problem.posture_at(&y).ok()?;
        Some(self.problem.value_of(&p))
    }

    /// The expanded point and its objective, if feasible (the tied angle inside its box too).
    fn feasible(&self, x: &[f64]) -> Option<(Vec<f64>, f64)> {
        let y = self.expand(x)?;
        if let Some((_, d)) = self.tie {
            let [lo, hi] = self.problem.bounds.of(self.problem.free[d]);
            if y[d] < lo || y[d] > hi {
                return None;
            }
        }
        let (_, v) = self.problem.feasible_value(&y).ok()?;
        Some((y, v))
    }
}

/// Central-difference gradient of `f` along the coordinates `along` of `x` (0 elsewhere).
fn gradient_of(f: &dyn Fn(&[f64]) -> Option<f64>, x: &[f64], along: &[usize]) -> Option<Vec<f64>> {
    let h = GRADIENT_STEP_RAD;
    let mut g = vec![0.0; x.len()];
    for &i in along {
        let (mut plus, mut minus) = (x.to_vec(), x.to_vec());
        plus[i] += h;
        minus[i] -= h;
        g[i] = (f(&plus)? - f(&minus)?) / (2.0 * h);
    }
    Some(g)
}

/// The Hessian of `f` over the coordinates `free` of `x` by second differences.
fn hessian_of(
    f: &dyn Fn(&[f64]) -> Option<f64>,
    x: &[f64],
    free: &[usize],
) -> Option<DMatrix<f64>> {
    let h = HESSIAN_STEP_RAD;
    let n = free.len();
    let mut m = DMatrix::zeros(n, n);
    let at = |i: usize, si: f64, j: usize, sj: f64| {
        let mut y = x.to_vec();
        y[i] += si;
        y[j] += sj;
        f(&y)
    };
    for a in 0..n {
        for b in a..n {
            let (i, j) = (free[a], free[b]);
            let v = (at(i, h, j, h)? - at(i, h, j, -h)? - at(i, -h, j, h)? + at(i, -h, j, -h)?)
                / (4.0 * h * h);
            m[(a, b)] = v;
            m[(b, a)] = v;
        }
    }
    Some(m)
}

/// Projected Newton on `local` from the feasible `x` (objective `value`): Newton steps on the
/// movable angles not held by a bound (a gradient step where the Hessian is not positive
/// definite), projected onto the box, halved until the objective falls and the point stays
/// feasible.
fn newton_box(
    local: &Local,
    mut x: Vec<f64>,
    mut value: f64,
    evaluations: &AtomicUsize,
) -> (Vec<f64>, f64) {
    let bounds = local.problem.free_bounds();
    let tied = local.tie.map(|t| t.1);
    let movable: Vec<usize> = (0..x.len()).filter(|&i| Some(i) != tied).collect();
    let f = |y: &[f64]| local.raw(y);
    for _ in 0..60 {
        let Some(g) = gradient_of(&f, &x, &movable) else {
            break;
        };
        let free: Vec<usize> = movable
            .iter()
            .copied()
            .filter(|&i| !pushes_out(x[i], g[i], bounds[i]))
            .collect();
        let largest = free.iter().map(|&i| g[i].abs()).fold(0.0, f64::max);
        if free.is_empty() || largest / value.abs() < POLISH_TOLERANCE {
            break;
        }
        let g_free = DVector::from_iterator(free.len(), free.iter().map(|&i| g[i]));
        let newton = hessian_of(&f, &x, &free)
            .and_then(|h| h.cholesky())
            .map(|c| -c.solve(&g_free));
        let step = newton.unwrap_or_else(|| -&g_free * (0.01 / largest));
        evaluations.fetch_add(
            4 * free.len() * free.len() + 2 * movable.len(),
            Ordering::Relaxed,
        );
        let mut t = 1.0;
        let mut improved = false;
        while t > 1e-12 {
            let mut y = x.clone();
            for (k, &i) in free.iter().enumerate() {
                y[i] = (x[i] + t * step[k]).clamp(bounds[i][0], bounds[i][1]);
            }
            evaluations.fetch_add(1, Ordering::Relaxed);
            if let Some((y, v)) = local.feasible(&y)
                && v < value
            {
                (x, value) = (y, v);
                improved = true;
                break;
            }
            t *= 0.5;
        }
        if !improved {
            break;
        }
    }
    (x, value)
}

/// True if `x` sits on a bound of `[lo, hi]` that gradient `g` pushes against.
fn pushes_out(x: f64, g: f64, [lo, hi]: [f64; 2]) -> bool {
    (x <= lo + ON_BOUND_RAD && g > 0.0) || (x >= hi - ON_BOUND_RAD && g < 0.0)
}

/// A free angle within this of a bound (rad) is put on it when a constraint is tied.
const SNAP_RAD: f64 = 1e-7;
/// How much worse (relative) the point on the bounds may be and still be taken: what a point
/// held 1e-13 m below the surface can gain.
const SNAP_WORSENING: f64 = 1e-9;

/// Refines the feasible `x` (objective `value`): Newton on the box, then, while a constraint
/// beyond the box is active, Newton with that constraint tied (the free angle away from its
/// bounds that moves it most solved for it, the angles within [`SNAP_RAD`] of a bound put on
/// it), then Newton on the box again in case the constraint lets go.
pub fn refine(
    problem: &Problem,
    x: Vec<f64>,
    value: f64,
    evaluations: &AtomicUsize,
) -> (Vec<f64>, f64) {
    let plain = Local { problem, tie: None };
    let (mut x, mut value) = newton_box(&plain, x, value, evaluations);
    let bounds = problem.free_bounds();
    for _ in 0..4 {
        let Ok(p) = problem.posture_at(&x) else {
            break;
        };
        let Some(&c) = active_constraints(problem, &p).first() else {
            break;
        };
        let near_bound =
            |i: usize, x: &[f64]| x[i] < bounds[i][0] + SNAP_RAD || x[i] > bounds[i][1] - SNAP_RAD;
        let slope = constraint_gradient(problem, c, &x);
        let Some(d) = (0..x.len())
            .filter(|&i| !near_bound(i, &x))
            .max_by(|&a, &b| slope[a].abs().total_cmp(&slope[b].abs()))
            .filter(|&d| slope[d].abs() > 1e-9)
        else {
            break;
        };
        let tied = Local {
            problem,
            tie: Some((c, d)),
        };
        let mut snapped = x.clone();
        for i in (0..x.len()).filter(|&i| i != d && near_bound(i, &x)) {
            snapped[i] = if x[i] < bounds[i][0] + SNAP_RAD {
                bounds[i][0]
            } else {
                bounds[i][1]
            };
        }
        let start = match tied.feasible(&snapped) {
            Some((y, v)) if v <= value * (1.0 + SNAP_WORSENING) => (y, v),
            _ => (x.clone(), value),
        };
        let (x2, v2) = newton_box(&tied, start.0, start.1, evaluations);
        let (x3, v3) = newton_box(&plain, x2.clone(), v2, evaluations);
        let (x_new, v_new) = if v3 < v2 { (x3, v3) } else { (x2, v2) };
        if v_new > value || x_new == x {
            break;
        }
        (x, value) = (x_new, v_new);
    }
    (x, value)
}

/// d c / d x over every free angle (central differences through the closure).
fn constraint_gradient(problem: &Problem, c: Constraint, x: &[f64]) -> Vec<f64> {
    let f = |y: &[f64]| problem.posture_at(y).ok().map(|p| c.value(problem, &p));
    let all: Vec<usize> = (0..x.len()).collect();
    gradient_of(&f, x, &all).unwrap_or_else(|| vec![0.0; x.len()])
}

/// The first-order (KKT) conditions at a point.
#[derive(Debug, Clone, PartialEq)]
pub struct FirstOrder {
    /// d objective / d angle of each free angle, per rad (central differences).
    pub gradient: Vec<f64>,
    /// max |gradient − Σ λ ∇c| over the angles not held by a bound, ÷ |objective| (per rad).
    pub projected_relative: f64,
    /// Free angles on a bound that the gradient pushes against, with "lower" or "upper".
    pub active: Vec<(PostureAngle, &'static str)>,
    /// Active constraints beyond the box with their multipliers λ ≥ 0 (objective per m or rad).
    pub constraints: Vec<(String, f64)>,
}

/// The first-order conditions at `x` with objective `value`; an error if the differences
/// cannot be taken.
pub fn first_order(problem: &Problem, x: &[f64], value: f64) -> Result<FirstOrder, String> {
    let raw = |y: &[f64]| problem.posture_at(y).ok().map(|p| problem.value_of(&p));
    let all: Vec<usize> = (0..x.len()).collect();
    let g = gradient_of(&raw, x, &all).ok_or("the gradient cannot be taken at the optimum")?;
    let p = problem.posture_at(x).map_err(|why| why.reason)?;
    let bounds = problem.free_bounds();
    let interior: Vec<usize> = all
        .iter()
        .copied()
        .filter(|&i| x[i] > bounds[i][0] + ON_BOUND_RAD && x[i] < bounds[i][1] - ON_BOUND_RAD)
        .collect();
    let mut active_c = active_constraints(problem, &p);
    let mut lambda = Vec::new();
    let mut residual = g.clone();
    for _ in 0..=active_c.len() {
        let grads: Vec<Vec<f64>> = active_c
            .iter()
            .map(|&c| constraint_gradient(problem, c, x))
            .collect();
        lambda = multipliers(&g, &grads, &interior);
        residual = g.clone();
        for (l, a) in lambda.iter().zip(&grads) {
            for i in 0..x.len() {
                residual[i] -= l * a[i];
            }
        }
        match lambda.iter().position(|&l| l < 0.0) {
            Some(k) => {
                active_c.remove(k);
            }
            None => break,
        }
    }
    let active: Vec<(PostureAngle, &'static str)> = all
        .iter()
        .filter(|&&i| pushes_out(x[i], residual[i], bounds[i]))
        .map(|&i| {
            let side = if x[i] <= bounds[i][0] + ON_BOUND_RAD {
                "lower"
            } else {
                "upper"
            };
            (problem.free[i], side)
        })
        .collect();
    let projected = all
        .iter()
        .filter(|&&i| !active.iter().any(|(a, _)| *a == problem.free[i]))
        .map(|&i| residual[i].abs())
        .fold(0.0, f64::max);
    Ok(FirstOrder {
        projected_relative: projected / value.abs().max(f64::MIN_POSITIVE),
        gradient: g,
        active,
        constraints: active_c
            .iter()
            .zip(&lambda)
            .map(|(c, l)| (c.describe(problem), *l))
            .collect(),
    })
}

/// Least-squares multipliers λ of g ≈ Σ λₖ aₖ over the coordinates `rows`.
fn multipliers(g: &[f64], grads: &[Vec<f64>], rows: &[usize]) -> Vec<f64> {
    if grads.is_empty() || rows.is_empty() {
        return vec![0.0; grads.len()];
    }
    let a = DMatrix::from_fn(rows.len(), grads.len(), |r, k| grads[k][rows[r]]);
    let b = DVector::from_iterator(rows.len(), rows.iter().map(|&i| g[i]));
    a.svd(true, true)
        .solve(&b, 1e-14)
        .map_or_else(|_| vec![0.0; grads.len()], |l| l.iter().copied().collect())
}
