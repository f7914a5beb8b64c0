//! The optimisation problem: what is minimised (sites, weights, law, magnitude or measure), which
//! angles move, which one is solved to keep the posture closed, what is held fixed, and the
//! feasibility of a posture (closed, nothing below the surface, inside the joint ranges and the
//! bounds, the heel approaching the surface).

use super::bounds::StrikeBounds;
use crate::error::{Error, Result};
use crate::impulse::{FastSystem, Law, Site};
use crate::posture::{Posture, PostureAngle, PosturePoints, close_posture, outside_joint_range};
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
    /// The heel velocity of a walker at `speed_m_per_s` (docs/optimise.md): the hip vaults over
    /// the support leg, on a circle about the support ball, with forward velocity
    /// `speed_m_per_s` (so v_hip = v · (1, −x_h / y_h), hip at (x_h, y_h) from the ball), and
    /// the front leg turns rigidly about the hip at `leg_rate_rad_per_s` (CCW +):
    /// v_heel = v_hip + ω ẑ × (heel − hip). Both are fitted to the scenario's heel velocity at
    /// its own posture, then held while the posture changes.
    WalkingSpeed {
        speed_m_per_s: f64,
        leg_rate_rad_per_s: f64,
    },
}

/// The hip's height above the support ball below which [`Keep::WalkingSpeed`] is refused, m.
pub const MIN_HIP_HEIGHT_M: f64 = 0.1;

/// The walker's heel velocity relative to the surface at posture points `p` (see
/// [`Keep::WalkingSpeed`]), m/s.
pub fn walker_heel_velocity(p: &PosturePoints, speed: f64, leg_rate: f64) -> Vector2<f64> {
    let hip = p.hip - p.support_ball;
    let r = p.front_heel - p.hip;
    let v_hip = Vector2::new(speed, -speed * hip.x / hip.y);
    v_hip + leg_rate * Vector2::new(-r.y, r.x)
}

impl Keep {
    /// The walker fitted to `scenario` (see [`Keep::WalkingSpeed`]): the 2×2 linear solve of
    /// v_heel = (v − ω r_y, −v x_h / y_h + ω r_x) for (v, ω); an error if the hip is not above
    /// the support ball or the solve is singular.
    pub fn walking_speed(scenario: &Scenario) -> Result<Keep> {
        let p = scenario.posture.points(&scenario.model);
        let hip = p.hip - p.support_ball;
        let r = p.front_heel - p.hip;
        let v = scenario.relative_heel_velocity();
        let refuse = |why: String| Error::Argument {
            argument: "keep".into(),
            value: "walking_speed".into(),
            reason: format!("{why} in {}", scenario.file.display()),
        };
        if hip.y < MIN_HIP_HEIGHT_M {
            return Err(refuse(format!(
                "the hip is {:.3} m above the support ball (needs at least {MIN_HIP_HEIGHT_M} m)",
                hip.y
            )));
        }
        let slope = hip.x / hip.y;
        let a = nalgebra::Matrix2::new(1.0, -r.y, -slope, r.x);
        let solved = a.lu().solve(&v).filter(|_| a.determinant().abs() > 1e-6);
        let Some(fit) = solved else {
            return Err(refuse(
                "the walker's speed and leg rate cannot be fitted to the heel velocity".into(),
            ));
        };
        Ok(Keep::WalkingSpeed {
            speed_m_per_s: fit.x,
            leg_rate_rad_per_s: fit.y,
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
    /// model's range, a varied angle outside the bounds, a heel not approaching the surface.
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
            .fold(
                ("", f64::NEG_INFINITY),
                |a, b| if b.1 > a.1 { b } else { a },
            );
        if depth > DEPTH_TOLERANCE_M {
            return Err(Infeasible {
                reason: format!("{deepest} is {depth:.3e} m below the surface"),
                violation: depth,
            });
        }
        let mut worst: Option<Infeasible> = None;
        for which in self.varied() {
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
        self.check_approach(p)
    }

    /// The heel approaching the surface, within the bounds' approach speeds when the walking
    /// speed is held.
    fn check_approach(&self, p: &Posture) -> std::result::Result<(), Infeasible> {
        let approach = -self.relative_heel_velocity(p).y;
        if approach <= 0.0 {
            return Err(Infeasible {
                reason: format!(
                    "the heel does not approach the surface (v_y = {:.4} m/s)",
                    -approach
                ),
                violation: 1e-3 - approach,
            });
        }
        if let Keep::WalkingSpeed { .. } = self.keep {
            let [lo, hi] = self.bounds.heel_approach_m_per_s;
            if approach < lo || approach > hi {
                return Err(Infeasible {
                    reason: format!(
                        "the walker's heel approaches at {approach:.4} m/s, outside \
                         heel_approach_m_per_s [{lo}, {hi}] ({})",
                        self.bounds.file.display()
                    ),
                    violation: (lo - approach).max(approach - hi),
                });
            }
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
            } => walker_heel_velocity(
                &p.points(&self.scenario.model),
                speed_m_per_s,
                leg_rate_rad_per_s,
            ),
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
        let system = FastSystem::new(&s.model, p, s.surface);
        match self.objective.measure {
            Measure::Impulse => {
                let v = self.relative_heel_velocity(p);
                let (external, internal) =
                    system.impulses(self.objective.law, v, s.restitution, s.friction);
                let mut values = [0.0; 8];
                values[0] = external.vector.norm();
                for (slot, f) in values[1..].iter_mut().zip(&internal) {
                    *slot = f.norm();
                }
                values
            }
            Measure::ImpulseMeasure => {
                let mut values = [1.0; 8];
                values[1..].copy_from_slice(&system.measures().joints);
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

    /// The varied angles: the free ones, then the solved one (the others keep the scenario's
    /// values and are not held to the bounds).
    pub fn varied(&self) -> impl Iterator<Item = PostureAngle> + '_ {
        self.free
            .iter()
            .copied()
            .chain(std::iter::once(self.solved))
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
