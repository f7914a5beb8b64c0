//! Builders of `/scene` messages: the stick figure, the surface and impulse / force arrows as one
//! `foxglove.SceneUpdate`.
//!
//! The sagittal plane (x forward, y up) is drawn as Foxglove's x–z plane (z up, the 3D panel's
//! default up axis): a point (x, y) becomes (x, 0, y).

use super::foxglove::{
    ArrowPrimitive, Color, LINE_LIST, LinePrimitive, Pose, Quaternion, SceneEntity, SceneUpdate,
    SpherePrimitive, Vector3,
};
use super::time::{Timestamp, log_time_ns};
use crate::error::Result;
use crate::posture::{PosturePoints, Side};
use crate::scenario::Surface;
use nalgebra::Vector2;

/// The world frame every scene entity is drawn in.
pub const WORLD_FRAME: &str = "world";

/// The sagittal point (x, y), m, in Foxglove's 3D frame.
pub fn to_3d(p: [f64; 2]) -> Vector3 {
    Vector3 {
        x: p[0],
        y: 0.0,
        z: p[1],
    }
}

/// The orientation of a sagittal angle `angle_rad` (CCW from +x in the x–y plane): a rotation
/// about Foxglove's y axis by −angle.
pub fn sagittal_rotation(angle_rad: f64) -> Quaternion {
    let half = -0.5 * angle_rad;
    Quaternion {
        x: 0.0,
        y: half.sin(),
        z: 0.0,
        w: half.cos(),
    }
}

/// One leg's points, world, m.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LegPoints {
    pub knee: [f64; 2],
    pub ankle: [f64; 2],
    pub heel: [f64; 2],
    pub ball: [f64; 2],
}

/// The body's points, world, m, by anatomical side.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StickFigure {
    pub trunk_top: [f64; 2],
    pub hip: [f64; 2],
    pub right: LegPoints,
    pub left: LegPoints,
}

fn arr(v: Vector2<f64>) -> [f64; 2] {
    [v.x, v.y]
}

impl StickFigure {
    /// From a heel-strike posture's points, with `front` the striking leg; `offset` (m) moves
    /// the figure (the posture has the support ball at the origin).
    pub fn from_posture(p: &PosturePoints, front: Side, offset: [f64; 2]) -> StickFigure {
        let o = Vector2::from(offset);
        let front_leg = LegPoints {
            knee: arr(p.front_knee + o),
            ankle: arr(p.front_ankle + o),
            heel: arr(p.front_heel + o),
            ball: arr(p.front_ball + o),
        };
        let support_leg = LegPoints {
            knee: arr(p.support_knee + o),
            ankle: arr(p.support_ankle + o),
            heel: arr(p.support_heel + o),
            ball: arr(p.support_ball + o),
        };
        let (right, left) = match front {
            Side::Right => (front_leg, support_leg),
            Side::Left => (support_leg, front_leg),
        };
        StickFigure {
            trunk_top: arr(p.trunk_top + o),
            hip: arr(p.hip + o),
            right,
            left,
        }
    }
}

/// The surface under the figure.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SurfaceView {
    pub surface: Surface,
    /// Extent drawn along x, m.
    pub x_range: [f64; 2],
    /// Belt travel so far, m (moves the belt's marks; 0 on the ground).
    pub belt_position: f64,
}

/// What an arrow shows, which sets its colour and scale.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ArrowKind {
    /// The heel's external impulse (N·s).
    ExternalImpulse,
    /// An internal joint impulse (N·s).
    InternalImpulse,
    /// A ground reaction force (N).
    GroundReaction,
}

/// An arrow at `tail` (m) of value `value` (N·s or N, by kind), world frame.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SceneArrow {
    pub kind: ArrowKind,
    pub tail: [f64; 2],
    pub value: [f64; 2],
}

/// Colours and scales of a scene.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SceneStyle {
    /// Arrow length per N·s of impulse, m. `0.1` by default.
    pub impulse_m_per_n_s: f64,
    /// Arrow length per N of force, m. `0.0005` by default (body weight ≈ 0.4 m).
    pub force_m_per_n: f64,
    /// Segment line width, m. `0.02` by default.
    pub thickness: f64,
}

impl Default for SceneStyle {
    fn default() -> SceneStyle {
        SceneStyle {
            impulse_m_per_n_s: 0.1,
            force_m_per_n: 0.0005,
            thickness: 0.02,
        }
    }
}

const RIGHT: Color = Color::rgb8(200, 100, 30);
const LEFT: Color = Color::rgb8(70, 110, 170);
const TRUNK: Color = Color::rgb8(60, 60, 60);
const GROUND: Color = Color::rgb8(120, 100, 80);
const BELT: Color = Color::rgb8(40, 40, 40);
const EXTERNAL: Color = Color::rgb8(200, 30, 30);
const INTERNAL: Color = Color::rgb8(30, 60, 200);
const REACTION: Color = Color::rgb8(30, 150, 60);

fn lines(points: Vec<Vector3>, color: Color, thickness: f64) -> LinePrimitive {
    LinePrimitive {
        kind: LINE_LIST,
        pose: Pose::default(),
        thickness,
        scale_invariant: false,
        points,
        color,
        colors: Vec::new(),
        indices: Vec::new(),
    }
}

fn leg_segments(hip: [f64; 2], leg: &LegPoints) -> Vec<Vector3> {
    [
        hip, leg.knee, leg.knee, leg.ankle, leg.ankle, leg.heel, leg.heel, leg.ball, leg.ball,
        leg.ankle,
    ]
    .into_iter()
    .map(to_3d)
    .collect()
}

/// A Foxglove arrow from `tail` along `vector` (both sagittal, m); `None` if too short to draw.
pub fn arrow(tail: [f64; 2], vector: [f64; 2], color: Color) -> Option<ArrowPrimitive> {
    let length = vector[0].hypot(vector[1]);
    if length < 1e-6 {
        return None;
    }
    let head_length = (0.25 * length).min(0.05);
    Some(ArrowPrimitive {
        pose: Pose {
            position: to_3d(tail),
            orientation: sagittal_rotation(vector[1].atan2(vector[0])),
        },
        shaft_length: length - head_length,
        shaft_diameter: 0.012,
        head_length,
        head_diameter: 0.035,
        color,
    })
}

/// The scene at simulated time `t_s` (s): entities `body` (segments and joints), `surface`
/// (ground line, or a belt with marks that travel with it) and `arrows`.
pub fn scene_update(
    t_s: f64,
    figure: &StickFigure,
    surface: &SurfaceView,
    arrows: &[SceneArrow],
    style: &SceneStyle,
) -> Result<SceneUpdate> {
    let stamp = Timestamp::from_ns(log_time_ns(t_s)?);
    Ok(SceneUpdate {
        deletions: Vec::new(),
        entities: vec![
            body_entity(stamp, figure, style),
            surface_entity(stamp, surface, style),
            arrows_entity(stamp, arrows, style),
        ],
    })
}

/// Entity `body`: the trunk and both legs as lines, the hip, knees and ankles as spheres.
fn body_entity(stamp: Timestamp, figure: &StickFigure, style: &SceneStyle) -> SceneEntity {
    let mut body = SceneEntity::new(stamp, WORLD_FRAME, "body");
    body.lines = vec![
        lines(
            vec![to_3d(figure.hip), to_3d(figure.trunk_top)],
            TRUNK,
            1.5 * style.thickness,
        ),
        lines(
            leg_segments(figure.hip, &figure.right),
            RIGHT,
            style.thickness,
        ),
        lines(
            leg_segments(figure.hip, &figure.left),
            LEFT,
            style.thickness,
        ),
    ];
    let joint = |p: [f64; 2], color: Color| SpherePrimitive {
        pose: Pose {
            position: to_3d(p),
            orientation: Quaternion::IDENTITY,
        },
        size: Vector3 {
            x: 0.04,
            y: 0.04,
            z: 0.04,
        },
        color,
    };
    body.spheres = vec![
        joint(figure.hip, TRUNK),
        joint(figure.right.knee, RIGHT),
        joint(figure.right.ankle, RIGHT),
        joint(figure.left.knee, LEFT),
        joint(figure.left.ankle, LEFT),
    ];
    body
}

/// Entity `surface`: the ground line, or the belt with marks every 0.1 m that travel with it.
fn surface_entity(stamp: Timestamp, surface: &SurfaceView, style: &SceneStyle) -> SceneEntity {
    let mut ground = SceneEntity::new(stamp, WORLD_FRAME, "surface");
    let [x0, x1] = surface.x_range;
    match surface.surface {
        Surface::Ground => {
            ground.lines = vec![lines(
                vec![to_3d([x0, 0.0]), to_3d([x1, 0.0])],
                GROUND,
                style.thickness,
            )];
        }
        Surface::BeltKinematic | Surface::BeltInertial { .. } => {
            let spacing = 0.1;
            let mut marks = Vec::new();
            let mut x = x0 + surface.belt_position.rem_euclid(spacing);
            while x <= x1 {
                marks.push(to_3d([x, 0.0]));
                marks.push(to_3d([x, -0.03]));
                x += spacing;
            }
            ground.lines = vec![
                lines(
                    vec![to_3d([x0, 0.0]), to_3d([x1, 0.0])],
                    BELT,
                    2.0 * style.thickness,
                ),
                lines(marks, GROUND, 0.5 * style.thickness),
            ];
        }
    }
    ground
}

/// Entity `arrows`: each arrow coloured and scaled by its kind.
fn arrows_entity(stamp: Timestamp, arrows: &[SceneArrow], style: &SceneStyle) -> SceneEntity {
    let mut shown = SceneEntity::new(stamp, WORLD_FRAME, "arrows");
    shown.arrows = arrows
        .iter()
        .filter_map(|a| {
            let (scale, color) = match a.kind {
                ArrowKind::ExternalImpulse => (style.impulse_m_per_n_s, EXTERNAL),
                ArrowKind::InternalImpulse => (style.impulse_m_per_n_s, INTERNAL),
                ArrowKind::GroundReaction => (style.force_m_per_n, REACTION),
            };
            arrow(a.tail, [a.value[0] * scale, a.value[1] * scale], color)
        })
        .collect();
    shown
}

/// [`scene_update`] as a JSON value.
pub fn scene_update_json(
    t_s: f64,
    figure: &StickFigure,
    surface: &SurfaceView,
    arrows: &[SceneArrow],
    style: &SceneStyle,
) -> Result<serde_json::Value> {
    let update = scene_update(t_s, figure, surface, arrows, style)?;
    Ok(serde_json::to_value(update).expect("a scene update serialises"))
}
