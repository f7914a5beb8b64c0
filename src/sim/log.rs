//! The MCAP log of a walk: `/joints` every 5 ms, `/contacts` and `/force_plate` as means over each
//! 1 ms, `/scene` and `/tf` every 20 ms, `/impacts` once per heel strike (at its pre-impact time), log
//! time = simulated time. Written as `run.mcap.tmp` and renamed when the walk ends.

use super::state::{SIDES, posture_of};
use super::strike::StrikeRecord;
use crate::engine::{FootPoint, SegmentId, World};
use crate::error::Result;
use crate::impulse::Law;
use crate::log::impact::{CrossCheck, EngineImpulses, Vec2};
use crate::log::{
    ContactPoint, ContactsMessage, ForcePlateMessage, ImpactMessage, JointImpulses, JointState,
    JointsMessage, McapLog,
    scene::{ArrowKind, SceneArrow, SceneStyle, StickFigure, SurfaceView, scene_update},
    tf::{frame_transforms, posture_frames},
};
use crate::posture::Side;
use nalgebra::Vector2;
use std::path::{Path, PathBuf};

/// Sample period of `/contacts` and `/force_plate`, s (the paper's force platform).
pub const SAMPLE_PERIOD_S: f64 = 1e-3;
/// Period of `/joints`, s (200 Hz is smooth at gait frequencies; at 1 kHz it was half the log).
pub const JOINTS_PERIOD_S: f64 = 5e-3;
/// Period of `/scene` and `/tf`, s.
pub const SCENE_PERIOD_S: f64 = 0.02;

/// A walk's log.
pub struct WalkLog {
    log: McapLog,
    /// Sample, joints and scene periods begun so far (⌊t / period⌋ at the last call).
    samples: u64,
    joints: u64,
    scenes: u64,
    /// Contact impulses since the last sample.
    period: PeriodSum,
}

/// Periods of `period_s` begun by time `t_s` (a step ending within 1 ns of a boundary counts as
/// reaching it).
fn periods(t_s: f64, period_s: f64) -> u64 {
    ((t_s + 1e-9) / period_s).floor() as u64
}

impl WalkLog {
    /// Opens `dir/run.mcap` (as `run.mcap.tmp` until [`WalkLog::finish`]).
    pub fn create(dir: &Path) -> Result<WalkLog> {
        Ok(WalkLog {
            log: McapLog::create(dir.join("run.mcap"))?,
            samples: 0,
            joints: 0,
            scenes: 0,
            period: PeriodSum::default(),
        })
    }

    /// Called after every engine step (the walk's short lead and impact steps too); writes the
    /// samples whose period ended in the step.
    pub fn after_step(&mut self, world: &World) -> Result<()> {
        let t = world.time_s();
        self.period.add(world);
        let (samples, scenes) = (periods(t, SAMPLE_PERIOD_S), periods(t, SCENE_PERIOD_S));
        let joint_samples = periods(t, JOINTS_PERIOD_S);
        if joint_samples > self.joints {
            self.joints = joint_samples;
            self.log.write(t, &joints(world))?;
        }
        if samples > self.samples {
            self.samples = samples;
            let (contacts, plate) = self.period.messages();
            self.period = PeriodSum::default();
            self.log.write(t, &contacts)?;
            self.log.write(t, &plate)?;
        }
        if scenes > self.scenes {
            self.scenes = scenes;
            let model = world.model();
            let posture = posture_of(world, Side::Right);
            let ball = world.foot_point_world(Side::Left, FootPoint::Ball);
            let offset = [ball.x, ball.y];
            let figure = StickFigure::from_posture(&posture.points(model), Side::Right, offset);
            let dt = world.last_step_s();
            let arrows: Vec<SceneArrow> = SIDES
                .iter()
                .flat_map(|&side| FootPoint::ALL.map(move |p| (side, p)))
                .filter_map(|(side, point)| {
                    let c = world.contact_impulse(side, point);
                    (c.normal > 0.0).then(|| {
                        let at = world.foot_point_world(side, point);
                        let f = c.on_body / dt;
                        SceneArrow {
                            kind: ArrowKind::GroundReaction,
                            tail: [at.x, at.y],
                            value: [f.x, f.y],
                        }
                    })
                })
                .collect();
            let hip = world.point_world(SegmentId::Trunk, Vector2::zeros()).x;
            let surface = SurfaceView {
                surface: world.surface_kind(),
                x_range: [hip - 1.5, hip + 1.5],
                belt_position: world.surface_velocity().x * t,
            };
            let update = scene_update(t, &figure, &surface, &arrows, &SceneStyle::default())?;
            self.log.write(t, &update)?;
            let frames = posture_frames(model, &posture, Side::Right, offset);
            self.log.write(t, &frame_transforms(t, &frames)?)?;
        }
        Ok(())
    }

    /// Logs a finished strike on `/impacts` at its pre-impact time.
    pub fn impact(&mut self, message: &ImpactMessage) -> Result<()> {
        self.log.write(message.time, message)
    }

    /// Finishes the log and renames it; returns its path.
    pub fn finish(self) -> Result<PathBuf> {
        self.log.finish()
    }
}

/// Joint angles (clinical degrees), rates (deg/s) and applied torques (N·m, + in the + angle
/// direction).
fn joints(world: &World) -> JointsMessage {
    let angle = |s| world.segment_angle(s);
    let rate = |s| world.segment_velocity(s).1;
    let state = |child: SegmentId, parent: SegmentId, sign: f64| JointState {
        angle: sign * (angle(child) - angle(parent)).to_degrees(),
        velocity: sign * (rate(child) - rate(parent)).to_degrees(),
        torque: sign * world.joint_torque(child),
    };
    let leg = |side: Side| {
        let (thigh, shank, foot) = (
            SegmentId::Thigh(side),
            SegmentId::Shank(side),
            SegmentId::Foot(side),
        );
        (
            state(thigh, SegmentId::Trunk, 1.0),
            state(shank, thigh, -1.0),
            state(foot, shank, 1.0),
        )
    };
    let (hip_r, knee_r, ankle_r) = leg(Side::Right);
    let (hip_l, knee_l, ankle_l) = leg(Side::Left);
    JointsMessage {
        hip_r,
        knee_r,
        ankle_r,
        hip_l,
        knee_l,
        ankle_l,
        trunk_lean: -angle(SegmentId::Trunk).to_degrees(),
    }
}

/// The foot contact points in message order.
const POINTS: [(Side, FootPoint); 4] = [
    (Side::Right, FootPoint::Heel),
    (Side::Right, FootPoint::Ball),
    (Side::Left, FootPoint::Heel),
    (Side::Left, FootPoint::Ball),
];

/// Contact impulses summed over the steps of one sample period, so that a sample is the mean
/// force over its period and an impact resolved within one short step is in the sample whatever
/// the step's length (the paper's force platform integrates the same way).
#[derive(Debug, Clone, Copy, Default)]
struct PeriodSum {
    /// Impulse on the body per contact point ([`POINTS`] order), N·s.
    impulse: [Vector2<f64>; 4],
    /// Whether the point carried load in any step of the period.
    active: [bool; 4],
    /// Σ x·J_y over the period and points, m·N·s (for the centre of pressure).
    moment: f64,
    /// Length of the period so far, s.
    elapsed_s: f64,
}

impl PeriodSum {
    /// Adds the contact impulses of the step just taken.
    fn add(&mut self, world: &World) {
        for (k, &(side, point)) in POINTS.iter().enumerate() {
            let c = world.contact_impulse(side, point);
            self.impulse[k] += c.on_body;
            self.active[k] |= c.normal > 0.0;
            self.moment += world.foot_point_world(side, point).x * c.on_body.y;
        }
        self.elapsed_s += world.last_step_s();
    }

    /// Mean force at every foot point and the force-platform sample over the period.
    fn messages(&self) -> (ContactsMessage, ForcePlateMessage) {
        let period = self.elapsed_s;
        let point = |k: usize| ContactPoint {
            active: self.active[k],
            force_x: self.impulse[k].x / period,
            force_y: self.impulse[k].y / period,
        };
        let m = ContactsMessage {
            heel_r: point(0),
            ball_r: point(1),
            heel_l: point(2),
            ball_l: point(3),
        };
        let total: Vector2<f64> = self.impulse.iter().sum();
        let loaded = total.y > 0.0;
        let plate = ForcePlateMessage {
            force_x: total.x / period,
            force_y: total.y / period,
            loaded,
            cop_x: if loaded { self.moment / total.y } else { 0.0 },
            sample_period: period,
        };
        (m, plate)
    }
}

/// A strike's `/impacts` message once its record is complete (its window, `window_s` s, has
/// ended): the closed form and the engine's heel and joint impulses are the record's.
pub fn impact_message(
    world: &World,
    record: &StrikeRecord,
    window_s: f64,
    restitution: f64,
    friction: f64,
) -> ImpactMessage {
    let heel = Vector2::from(record.engine_heel_impulse);
    let internal = record.engine_internal_vectors;
    let surface = world.surface_kind();
    ImpactMessage {
        strike: record.index as u32,
        time: record.time_s,
        foot: match record.foot {
            Side::Right => "right",
            Side::Left => "left",
        }
        .into(),
        surface: surface.name().into(),
        belt_mass_kg: match surface {
            crate::scenario::Surface::BeltInertial { mass_kg } => mass_kg,
            _ => 0.0,
        },
        restitution,
        friction,
        heel_velocity_relative: Vec2 {
            x: record.heel_velocity_m_per_s[0],
            y: record.heel_velocity_m_per_s[1],
        },
        laws: record.closed_form,
        engine: EngineImpulses {
            external: heel.into(),
            internal: JointImpulses::from_array(&internal),
            window: window_s,
        },
        cross_check: CrossCheck {
            law: Law::Engine.name().into(),
            relative_error: record.engine_law_error,
        },
    }
}
