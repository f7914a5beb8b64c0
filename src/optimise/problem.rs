//! The optimisation problem: what is minimised (sites, weights, law, magnitude or measure), which
//! angles move, which one is solved to keep the posture closed, what is held fixed, and the
//! feasibility of a posture (closed, nothing below the surface, inside the joint ranges and the
//! bounds, the heel approaching the surface).

use super::bounds::StrikeBounds;
use crate::error::{Error, Result};
use crate::impulse::measure::joint_measure;
use crate::impulse::{ImpactSystem, Law, Site, evaluate_law};
use crate::posture::{Posture, PostureAngle, close_posture, outside_joint_range};
use crate::scenario::Scenario;
use nalgebra::Vector2;

/// What is minimised at each site.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Measure {
    /// The impulse's magnitude under the law, N·s.
    Impulse,
    /// The impulse measure of eq (25), |det Sⱼ| (dimensionless; independent of the law).
    ImpulseMeasure,
}

impl Measure {
    /// The command-line / JSON name.
    pub fn name(self) -> &'static str {
        match self {
            Measure::Impulse => "impulse",
            Measure::ImpulseMeasure => "measure",
        }
    }
    /// The unit of the objective's value.
    pub fn unit(self) -> &'static str {
        match self {
            Measure::Impulse => "N·s",
            Measure::ImpulseMeasure => "1",
        }
    }
}

/// The objective: Σ weight · (magnitude or measure) over the sites.
#[derive(Debug, Clone, PartialEq)]
pub struct Objective {
    /// Sites with their weights (> 0).
    pub sites: Vec<(Site, f64)>,
    /// The contact law the impulses are computed with.
    pub law: Law,
    /// Magnitude or eq (25) measure.
    pub measure: Measure,
}

/// What is held fixed while the posture changes.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Keep {
    /// The scenario's heel velocity relative to the surface, as given.
    HeelVelocity,
    /// The velocity of a walker whose hip moves forward at `speed_m_per_s` (relative to the
    /// surface) while the front leg turns rigidly about the hip at `leg_rate_rad_per_s`
    /// (CCW +): v_heel = (v − ω r_y, ω r_x), r = heel − hip. Both are fitted to the scenario's
    /// heel velocity at its own posture.
    WalkingSpeed {
        speed_m_per_s: f64,
        leg_rate_rad_per_s: f64,
    },
}

/// Smallest forward reach of the heel ahead of the hip, m, for which [`Keep::WalkingSpeed`] can
/// be fitted (the leg rate is v_y / r_x).
pub const MIN_HEEL_REACH_M: f64 = 0.01;

impl Keep {
    /// The walker fitted to `scenario` (see [`Keep::WalkingSpeed`]); an error if the heel is not
    /// ahead of the hip by at least [`MIN_HEEL_REACH_M`].
    pub fn walking_speed(scenario: &Scenario) -> Result<Keep> {
        let p = scenario.posture.points(&scenario.model);
        let r = p.front_heel - p.hip;
        let v = scenario.relative_heel_velocity();
        if r.x < MIN_HEEL_REACH_M {
            return Err(Error::Argument {
                argument: "keep".into(),
                value: "walking_speed".into(),
                reason: format!(
                    "the front heel is {:.4} m ahead of the hip in {}; the leg's rate about the \
                     hip cannot be fitted (needs at least {MIN_HEEL_REACH_M} m)",
                    r.x,
                    scenario.file.display()
                ),
            });
        }
        let rate = v.y / r.x;
        Ok(Keep::WalkingSpeed {
            speed_m_per_s: v.x + rate * r.y,
            leg_rate_rad_per_s: rate,
        })
    }

    /// The command-line / JSON name.
    pub fn name(self) -> &'static str {
        match self {
            Keep::HeelVelocity => "heel_velocity",
            Keep::WalkingSpeed { .. } => "walking_speed",
        }
    }
}

/// Why a posture is not feasible, with a size that grows with the violation (rad or m) so a
/// search can be steered back.
#[derive(Debug, Clone, PartialEq)]
pub struct Infeasible {
    /// What is wrong, for messages.
    pub reason: String,
    /// How far from feasible (rad, or m for depths and heel heights).
    pub violation: f64,
}

/// A heel-strike optimisation problem.
#[derive(Debug, Clone)]
pub struct Problem {
    /// The starting strike (surface, velocities, e, μ).
    pub scenario: Scenario,
    /// What is minimised.
    pub objective: Objective,
    /// What is held fixed.
    pub keep: Keep,
    /// The angles the search moves directly (the solved one not among them).
    pub free: Vec<PostureAngle>,
    /// The angle solved to keep the front heel on the surface.
    pub solved: PostureAngle,
    /// Bounds on every angle.
    pub bounds: StrikeBounds,
}

/// How far a point may sit below the surface in the optimiser, m: tighter than the scenarios'
/// 1e-9 m, so that an optimum on the surface does not gain by sinking into that tolerance.
pub const DEPTH_TOLERANCE_M: f64 = 1e-13;

/// Closing-solve tolerance on the heel height, m.
const CLOSE_TOLERANCE_M: f64 = 1e-15;

impl Problem {
    /// The closed posture with the free angles at `x` (rad, [`Problem::free`] order), the other
    /// angles at the scenario's, and the solved one found by Newton's method from the
    /// scenario's value; bounds are not checked here.
    pub fn posture_at(&self, x: &[f64]) -> std::result::Result<Posture, Infeasible> {
        let mut p = self.scenario.posture;
        for (&which, &value) in self.free.iter().zip(x) {
            *p.angle_mut(which) = value;
        }
        let model = &self.scenario.model;
        let height = |p: &Posture| p.points(model).front_heel.y;
        let step = 1e-7;
        for _ in 0..40 {
            let h = height(&p);
            if h.abs() <= CLOSE_TOLERANCE_M {
                return Ok(p);
            }
            let mut plus = p;
            let mut minus = p;
            *plus.angle_mut(self.solved) += step;
            *minus.angle_mut(self.solved) -= step;
            let slope = (height(&plus) - height(&minus)) / (2.0 * step);
            let next = *p.angle_mut(self.solved) - h / slope;
            if !next.is_finite() || next.abs() > std::f64::consts::FRAC_PI_2 {
                break;
            }
            let previous = *p.angle_mut(self.solved);
            *p.angle_mut(self.solved) = next;
            if (next - previous).abs() < 1e-16 {
                return self.accept_closure(p);
            }
        }
        self.accept_closure(p)
    }

    /// `p` if its heel is on the surface to 1e-12 m; else the reference closing solve's answer.
    fn accept_closure(&self, p: Posture) -> std::result::Result<Posture, Infeasible> {
        let model = &self.scenario.model;
        let h = p.points(model).front_heel.y;
        if h.abs() <= 1e-12 {
            return Ok(p);
        }
        close_posture(model, p, Some(self.solved)).map_err(|problem| Infeasible {
            reason: problem.to_string(),
            violation: 1.0 + h.abs(),
        })
    }

    /// The posture's problems beyond closure: a point below the surface, a joint outside the
    /// model's range, an angle outside the bounds, a heel not approaching the surface.
    pub fn check(&self, p: &Posture) -> std::result::Result<(), Infeasible> {
        let model = &self.scenario.model;
        if let Err(problem) = close_posture(model, *p, None) {
            let depth = p
                .points(model)
                .named()
                .iter()
                .map(|(_, q)| -q.y)
                .fold(0.0, f64::max);
            return Err(Infeasible {
                reason: problem.to_string(),
                violation: depth,
            });
        }
        let (deepest, depth) = p
            .points(model)
            .named()
            .into_iter()
            .filter(|(n, _)| *n != "support_ball" && *n != "front_heel")
            .map(|(n, q)| (n, -q.y))
            .fold(("", f64::NEG_INFINITY), |a, b| if b.1 > a.1 { b } else { a });
        if depth > DEPTH_TOLERANCE_M {
            return Err(Infeasible {
                reason: format!("{deepest} is {depth:.3e} m below the surface"),
                violation: depth,
            });
        }
        let mut worst: Option<Infeasible> = None;
        for which in PostureAngle::ALL {
            let mut q = *p;
            let value = *q.angle_mut(which);
            let [lo, hi] = self.bounds.of(which);
            let outside = (lo - value).max(value - hi);
            if outside > 1e-12 && worst.as_ref().is_none_or(|w| outside > w.violation) {
                worst = Some(Infeasible {
                    reason: format!(
                        "{} = {:.3}° is outside its bounds [{:.2}°, {:.2}°] ({})",
                        which.field(),
                        value.to_degrees(),
                        lo.to_degrees(),
                        hi.to_degrees(),
                        self.bounds.file.display()
                    ),
                    violation: outside,
                });
            }
        }
        if let Some(w) = worst {
            return Err(w);
        }
        if let Some((field, deg, [lo, hi])) = outside_joint_range(model, p) {
            return Err(Infeasible {
                reason: format!("{field} = {deg:.2}° is outside the model's range [{lo}°, {hi}°]"),
                violation: 1e-3,
            });
        }
        let v = self.relative_heel_velocity(p);
        if v.y >= 0.0 {
            return Err(Infeasible {
                reason: format!("the heel does not approach the surface (v_y = {:.4} m/s)", v.y),
                violation: v.y + 1e-3,
            });
        }
        Ok(())
    }

    /// The heel velocity relative to the surface just before impact at posture `p`, m/s.
    pub fn relative_heel_velocity(&self, p: &Posture) -> Vector2<f64> {
        match self.keep {
            Keep::HeelVelocity => self.scenario.relative_heel_velocity(),
            Keep::WalkingSpeed {
                speed_m_per_s,
                leg_rate_rad_per_s,
            } => {
                let points = p.points(&self.scenario.model);
                let r = points.front_heel - points.hip;
                Vector2::new(
                    speed_m_per_s - leg_rate_rad_per_s * r.y,
                    leg_rate_rad_per_s * r.x,
                )
            }
        }
    }

    /// The objective at a closed posture `p` (bounds not checked), N·s or dimensionless.
    pub fn value_of(&self, p: &Posture) -> f64 {
        let per_site = self.site_values(p);
        self.objective
            .sites
            .iter()
            .map(|&(site, w)| w * per_site[site_index(site)])
            .sum()
    }

    /// Every site's magnitude (or measure) at a closed posture `p`, [`Site::ALL`] order; the
    /// front heel's measure is 1 by definition (the external impulse is itself).
    pub fn site_values(&self, p: &Posture) -> [f64; 8] {
        let s = &self.scenario;
        let system = ImpactSystem::new(&s.model, p, s.surface);
        match self.objective.measure {
            Measure::Impulse => {
                let v = self.relative_heel_velocity(p);
                let out = evaluate_law(&system, self.objective.law, v, s.restitution, s.friction);
                let mut values = [0.0; 8];
                values[0] = out.external.vector.norm();
                for (slot, f) in values[1..].iter_mut().zip(&out.internal) {
                    *slot = f.norm();
                }
                values
            }
            Measure::ImpulseMeasure => {
                let mut values = [1.0; 8];
                for (slot, s_j) in values[1..].iter_mut().zip(&system.internal_map) {
                    *slot = joint_measure(s_j);
                }
                values
            }
        }
    }

    /// The objective with the free angles at `x` (rad): the closed posture's value if it is
    /// feasible, else why not.
    pub fn feasible_value(&self, x: &[f64]) -> std::result::Result<(Posture, f64), Infeasible> {
        let p = self.posture_at(x)?;
        self.check(&p)?;
        Ok((p, self.value_of(&p)))
    }

    /// The free angles' [lower, upper] bounds, rad.
    pub fn free_bounds(&self) -> Vec<[f64; 2]> {
        self.free.iter().map(|&a| self.bounds.of(a)).collect()
    }

    /// The free angles of `p`, rad.
    pub fn free_values(&self, p: &Posture) -> Vec<f64> {
        let mut q = *p;
        self.free.iter().map(|&a| *q.angle_mut(a)).collect()
    }

    /// The scenario at posture `p`: its posture, solved angle and (with
    /// [`Keep::WalkingSpeed`]) heel velocity replaced.
    pub fn scenario_at(&self, p: &Posture) -> Scenario {
        let mut s = self.scenario.clone();
        s.posture = *p;
        s.solved = Some(self.solved);
        s.heel_velocity = self.relative_heel_velocity(p) + s.belt_velocity;
        s
    }
}

/// Index of `site` in [`Site::ALL`].
pub fn site_index(site: Site) -> usize {
    Site::ALL
        .iter()
        .position(|&s| s == site)
        .expect("every site is in ALL")
}
