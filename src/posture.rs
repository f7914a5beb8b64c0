//! Heel-strike postures: clinical joint angles → segment angles and world points, and the closing
//! solve that puts the support ball and the front heel on the surface together.
//!
//! Clinical angles (rad here, degrees in files): trunk lean forward +, hip flexion +, knee flexion +,
//! ankle dorsiflexion +. Segment angles follow the frames of [`crate::model`]:
//! θ_trunk = −lean, θ_thigh = θ_trunk + hip, θ_shank = θ_thigh − knee, θ_foot = θ_shank + ankle.
//! The support ball sits at the world origin on the surface line y = 0.

use crate::model::Model;
use crate::tree::rotation;
use nalgebra::Vector2;
use serde::{Deserialize, Serialize};

/// Which leg.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Side {
    Right,
    Left,
}

impl Side {
    /// The other leg.
    pub fn other(self) -> Side {
        match self {
            Side::Right => Side::Left,
            Side::Left => Side::Right,
        }
    }
    /// The name written in files and messages (`right`, `left`), as serde writes it.
    pub fn name(self) -> &'static str {
        match self {
            Side::Right => "right",
            Side::Left => "left",
        }
    }
    /// Name suffix used in segment and joint names (`_r`, `_l`).
    pub fn suffix(self) -> &'static str {
        match self {
            Side::Right => "_r",
            Side::Left => "_l",
        }
    }
}

/// The seven clinical angles of a heel-strike posture, rad.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Posture {
    /// Trunk lean from vertical, forward +.
    pub trunk_lean: f64,
    pub front_hip: f64,
    pub front_knee: f64,
    pub front_ankle: f64,
    pub support_hip: f64,
    pub support_knee: f64,
    pub support_ankle: f64,
}

/// The seven angles by name, for the closing solve and for messages.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum PostureAngle {
    TrunkLean,
    FrontHip,
    FrontKnee,
    FrontAnkle,
    SupportHip,
    SupportKnee,
    SupportAnkle,
}

impl PostureAngle {
    /// All seven, in file order.
    pub const ALL: [PostureAngle; 7] = [
        PostureAngle::TrunkLean,
        PostureAngle::FrontHip,
        PostureAngle::FrontKnee,
        PostureAngle::FrontAnkle,
        PostureAngle::SupportHip,
        PostureAngle::SupportKnee,
        PostureAngle::SupportAnkle,
    ];
    /// Field name in scenario files.
    pub fn field(self) -> &'static str {
        match self {
            PostureAngle::TrunkLean => "trunk_lean_deg",
            PostureAngle::FrontHip => "front_hip_deg",
            PostureAngle::FrontKnee => "front_knee_deg",
            PostureAngle::FrontAnkle => "front_ankle_deg",
            PostureAngle::SupportHip => "support_hip_deg",
            PostureAngle::SupportKnee => "support_knee_deg",
            PostureAngle::SupportAnkle => "support_ankle_deg",
        }
    }
}

impl Posture {
    /// The posture of seven clinical angles in [`PostureAngle::ALL`] order (trunk lean, front
    /// hip, knee, ankle, support hip, knee, ankle), rad; not closed.
    pub fn from_radians(r: [f64; 7]) -> Posture {
        Posture {
            trunk_lean: r[0],
            front_hip: r[1],
            front_knee: r[2],
            front_ankle: r[3],
            support_hip: r[4],
            support_knee: r[5],
            support_ankle: r[6],
        }
    }

    /// Mutable access to one angle by name.
    pub fn angle_mut(&mut self, which: PostureAngle) -> &mut f64 {
        match which {
            PostureAngle::TrunkLean => &mut self.trunk_lean,
            PostureAngle::FrontHip => &mut self.front_hip,
            PostureAngle::FrontKnee => &mut self.front_knee,
            PostureAngle::FrontAnkle => &mut self.front_ankle,
            PostureAngle::SupportHip => &mut self.support_hip,
            PostureAngle::SupportKnee => &mut self.support_knee,
            PostureAngle::SupportAnkle => &mut self.support_ankle,
        }
    }

    /// The posture whose segment angles are `a` (inverse of [`Posture::segment_angles`]).
    pub fn from_segment_angles(a: &SegmentAngles) -> Posture {
        Posture {
            trunk_lean: -a.trunk,
            front_hip: a.front_thigh - a.trunk,
            front_knee: a.front_thigh - a.front_shank,
            front_ankle: a.front_foot - a.front_shank,
            support_hip: a.support_thigh - a.trunk,
            support_knee: a.support_thigh - a.support_shank,
            support_ankle: a.support_foot - a.support_shank,
        }
    }

    /// Segment angles of this posture.
    pub fn segment_angles(&self) -> SegmentAngles {
        let trunk = -self.trunk_lean;
        let support_thigh = trunk + self.support_hip;
        let support_shank = support_thigh - self.support_knee;
        let front_thigh = trunk + self.front_hip;
        let front_shank = front_thigh - self.front_knee;
        SegmentAngles {
            trunk,
            support_thigh,
            support_shank,
            support_foot: support_shank + self.support_ankle,
            front_thigh,
            front_shank,
            front_foot: front_shank + self.front_ankle,
        }
    }

    /// World points of this posture with the support ball at the origin.
    pub fn points(&self, model: &Model) -> PosturePoints {
        let a = self.segment_angles();
        let support_ball = Vector2::zeros();
        let support_ankle = support_ball - rotation(a.support_foot) * model.ball_local();
        let support_heel = support_ankle + rotation(a.support_foot) * model.heel_local();
        let support_knee =
            support_ankle - rotation(a.support_shank) * Vector2::new(0.0, -model.shank.length_m);
        let hip =
            support_knee - rotation(a.support_thigh) * Vector2::new(0.0, -model.thigh.length_m);
        let trunk_top = hip + rotation(a.trunk) * Vector2::new(0.0, model.trunk.length_m);
        let front_knee = hip + rotation(a.front_thigh) * Vector2::new(0.0, -model.thigh.length_m);
        let front_ankle =
            front_knee + rotation(a.front_shank) * Vector2::new(0.0, -model.shank.length_m);
        let front_heel = front_ankle + rotation(a.front_foot) * model.heel_local();
        let front_ball = front_ankle + rotation(a.front_foot) * model.ball_local();
        PosturePoints {
            hip,
            trunk_top,
            front_knee,
            front_ankle,
            front_heel,
            front_ball,
            support_knee,
            support_ankle,
            support_heel,
            support_ball,
        }
    }
}

/// Absolute segment angles, rad (CCW from the upright reference of [`crate::model`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SegmentAngles {
    pub trunk: f64,
    pub support_thigh: f64,
    pub support_shank: f64,
    pub support_foot: f64,
    pub front_thigh: f64,
    pub front_shank: f64,
    pub front_foot: f64,
}

/// World positions of the named points of a posture, m.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PosturePoints {
    pub hip: Vector2<f64>,
    pub trunk_top: Vector2<f64>,
    pub front_knee: Vector2<f64>,
    pub front_ankle: Vector2<f64>,
    pub front_heel: Vector2<f64>,
    pub front_ball: Vector2<f64>,
    pub support_knee: Vector2<f64>,
    pub support_ankle: Vector2<f64>,
    pub support_heel: Vector2<f64>,
    pub support_ball: Vector2<f64>,
}

impl PosturePoints {
    /// Every point by name, in report order.
    pub fn named(&self) -> [(&'static str, Vector2<f64>); 10] {
        [
            ("hip", self.hip),
            ("trunk_top", self.trunk_top),
            ("front_knee", self.front_knee),
            ("front_ankle", self.front_ankle),
            ("front_heel", self.front_heel),
            ("front_ball", self.front_ball),
            ("support_knee", self.support_knee),
            ("support_ankle", self.support_ankle),
            ("support_heel", self.support_heel),
            ("support_ball", self.support_ball),
        ]
    }
}

/// How far (m) a point may sit below the surface and still count as on it.
pub const SURFACE_TOLERANCE_M: f64 = 1e-9;

/// Why a posture cannot be used.
#[derive(Debug, Clone, PartialEq)]
pub enum PostureProblem {
    /// No value of the solved angle in its search range puts the front heel on the surface.
    CannotClose {
        angle: PostureAngle,
        closest_deg: f64,
        heel_height_m: f64,
    },
    /// With no angle to solve, the front heel is off the surface.
    NotClosed { heel_height_m: f64 },
    /// A point is below the surface.
    Penetrates { point: &'static str, depth_m: f64 },
}

impl std::fmt::Display for PostureProblem {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            PostureProblem::CannotClose {
                angle,
                closest_deg,
                heel_height_m,
            } => write!(
                f,
                "cannot be closed: no value of `{}` in [-90°, 90°] puts the support ball and the front \
                 heel on the surface together; the closest, {closest_deg:.2}°, leaves the heel {:.4} m {}",
                angle.field(),
                heel_height_m.abs(),
                if *heel_height_m > 0.0 {
                    "above it"
                } else {
                    "below it"
                }
            ),
            PostureProblem::NotClosed { heel_height_m } => write!(
                f,
                "the front heel is {:.4} m {} the surface with the support ball on it (set one angle \
                 to \"solve\")",
                heel_height_m.abs(),
                if *heel_height_m > 0.0 {
                    "above"
                } else {
                    "below"
                }
            ),
            PostureProblem::Penetrates { point, depth_m } => {
                write!(f, "{point} is {depth_m:.4} m below the surface")
            }
        }
    }
}

/// Tolerance of the closing solve on the heel height, m.
const CLOSE_TOLERANCE_M: f64 = 1e-12;

/// Completes a posture: if `solve` names an angle, finds the value in [−90°, 90°] that puts the
/// front heel on the surface (y = 0) with the support ball at the origin, preferring among several
/// roots the one with no other point below the surface and then the smallest |angle|; then checks
/// that no point is below the surface.
pub fn close_posture(
    model: &Model,
    mut posture: Posture,
    solve: Option<PostureAngle>,
) -> Result<Posture, PostureProblem> {
    let heel_height = |p: &Posture| p.points(model).front_heel.y;
    match solve {
        None => {
            let h = heel_height(&posture);
            if h.abs() > 1e-6 {
                return Err(PostureProblem::NotClosed { heel_height_m: h });
            }
        }
        Some(which) => {
            let at = |value: f64| {
                let mut p = posture;
                *p.angle_mut(which) = value;
                p
            };
            let steps = 720;
            let lo = -std::f64::consts::FRAC_PI_2;
            let step = std::f64::consts::PI / steps as f64;
            let mut roots = Vec::new();
            let mut closest = (lo, heel_height(&at(lo)));
            let mut previous = closest;
            for s in 1..=steps {
                let x = lo + s as f64 * step;
                let h = heel_height(&at(x));
                if h.abs() < closest.1.abs() {
                    closest = (x, h);
                }
                if previous.1 == 0.0 {
                    roots.push(previous.0);
                } else if previous.1 * h < 0.0 {
                    roots.push(bisect(|v| heel_height(&at(v)), previous.0, x));
                }
                previous = (x, h);
            }
            let best = roots
                .iter()
                .map(|&r| (penetration(model, &at(r)).is_some(), r.abs(), r))
                .min_by(|a, b| a.partial_cmp(b).expect("finite angles"));
            match best {
                Some((_, _, root)) => posture = at(root),
                None => {
                    return Err(PostureProblem::CannotClose {
                        angle: which,
                        closest_deg: closest.0.to_degrees(),
                        heel_height_m: closest.1,
                    });
                }
            }
        }
    }
    match penetration(model, &posture) {
        Some(problem) => Err(problem),
        None => Ok(posture),
    }
}

/// The deepest point below the surface, if any (the support ball and front heel are on it).
fn penetration(model: &Model, posture: &Posture) -> Option<PostureProblem> {
    posture
        .points(model)
        .named()
        .into_iter()
        .filter(|(name, _)| *name != "support_ball" && *name != "front_heel")
        .map(|(name, p)| (name, -p.y))
        .filter(|&(_, depth)| depth > SURFACE_TOLERANCE_M)
        .max_by(|a, b| a.1.total_cmp(&b.1))
        .map(|(point, depth_m)| PostureProblem::Penetrates { point, depth_m })
}

/// Bisection for a sign change of `f` on [a, b].
fn bisect(f: impl Fn(f64) -> f64, mut a: f64, mut b: f64) -> f64 {
    let mut fa = f(a);
    for _ in 0..200 {
        let m = 0.5 * (a + b);
        let fm = f(m);
        if fm.abs() < CLOSE_TOLERANCE_M || (b - a) < 1e-15 {
            return m;
        }
        if fa * fm < 0.0 {
            b = m;
        } else {
            a = m;
            fa = fm;
        }
    }
    0.5 * (a + b)
}

/// The first joint of `posture` outside the model's anatomical range, as
/// (`posture.<field>`, angle in degrees, [lower, upper] in degrees); `None` when all are inside.
pub fn outside_joint_range(model: &Model, posture: &Posture) -> Option<(String, f64, [f64; 2])> {
    let limits = model.joint_limits;
    let checks = [
        (PostureAngle::FrontHip, posture.front_hip, limits.hip_deg),
        (
            PostureAngle::SupportHip,
            posture.support_hip,
            limits.hip_deg,
        ),
        (PostureAngle::FrontKnee, posture.front_knee, limits.knee_deg),
        (
            PostureAngle::SupportKnee,
            posture.support_knee,
            limits.knee_deg,
        ),
        (
            PostureAngle::FrontAnkle,
            posture.front_ankle,
            limits.ankle_deg,
        ),
        (
            PostureAngle::SupportAnkle,
            posture.support_ankle,
            limits.ankle_deg,
        ),
    ];
    checks.into_iter().find_map(|(which, angle, [lo, hi])| {
        let deg = angle.to_degrees();
        (!(lo..=hi).contains(&deg)).then(|| (format!("posture.{}", which.field()), deg, [lo, hi]))
    })
}
