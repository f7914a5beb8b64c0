//! The MCAP log of a walk: `/joints`, `/contacts` and `/force_plate` every 1 ms, `/scene` and `/tf`
//! every 20 ms, log time = simulated time. Written as `run.mcap.tmp` and renamed when the walk ends.

use super::state::{SIDES, posture_of};
use crate::engine::{FootPoint, SegmentId, World};
use crate::error::Result;
use crate::log::{
    ContactPoint, ContactsMessage, ForcePlateMessage, JointState, JointsMessage, McapLog,
    scene::{ArrowKind, SceneArrow, SceneStyle, StickFigure, SurfaceView, scene_update},
    tf::{frame_transforms, posture_frames},
};
use crate::posture::Side;
use nalgebra::Vector2;
use std::path::{Path, PathBuf};

/// Sample period of `/joints`, `/contacts` and `/force_plate`, s (the paper's force platform).
pub const SAMPLE_PERIOD_S: f64 = 1e-3;
/// Period of `/scene` and `/tf`, s.
pub const SCENE_PERIOD_S: f64 = 0.02;

/// A walk's log.
pub struct WalkLog {
    log: McapLog,
    sample_every: u64,
    scene_every: u64,
    steps: u64,
}

impl WalkLog {
    /// Opens `dir/run.mcap` (as `run.mcap.tmp` until [`WalkLog::finish`]).
    pub fn create(dir: &Path, dt_s: f64) -> Result<WalkLog> {
        let every = |period: f64| ((period / dt_s).round() as u64).max(1);
        Ok(WalkLog {
            log: McapLog::create(dir.join("run.mcap"))?,
            sample_every: every(SAMPLE_PERIOD_S),
            scene_every: every(SCENE_PERIOD_S),
            steps: 0,
        })
    }

    /// Called after every engine step.
    pub fn after_step(&mut self, world: &World) -> Result<()> {
        self.steps += 1;
        let t = world.time_s();
        if self.steps.is_multiple_of(self.sample_every) {
            self.log.write(t, &joints(world))?;
            let (contacts, plate) = contacts(world);
            self.log.write(t, &contacts)?;
            self.log.write(t, &plate)?;
        }
        if self.steps.is_multiple_of(self.scene_every) {
            let model = world.model();
            let posture = posture_of(world, Side::Right);
            let ball = world.foot_point_world(Side::Left, FootPoint::Ball);
            let offset = [ball.x, ball.y];
            let figure = StickFigure::from_posture(&posture.points(model), Side::Right, offset);
            let dt = world.settings().dt_s;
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

/// Force at every foot point and the force-platform sample (total force and centre of pressure).
fn contacts(world: &World) -> (ContactsMessage, ForcePlateMessage) {
    let dt = world.settings().dt_s;
    let point = |side: Side, p: FootPoint| {
        let c = world.contact_impulse(side, p);
        let at = world.foot_point_world(side, p);
        ContactPoint {
            active: c.normal > 0.0,
            force_x: c.on_body.x / dt,
            force_y: c.on_body.y / dt,
            x: at.x,
            y: at.y,
        }
    };
    let m = ContactsMessage {
        heel_r: point(Side::Right, FootPoint::Heel),
        ball_r: point(Side::Right, FootPoint::Ball),
        heel_l: point(Side::Left, FootPoint::Heel),
        ball_l: point(Side::Left, FootPoint::Ball),
    };
    let all = [m.heel_r, m.ball_r, m.heel_l, m.ball_l];
    let fx: f64 = all.iter().map(|c| c.force_x).sum();
    let fy: f64 = all.iter().map(|c| c.force_y).sum();
    let loaded = fy > 0.0;
    let cop_x = if loaded {
        all.iter().map(|c| c.x * c.force_y).sum::<f64>() / fy
    } else {
        0.0
    };
    let plate = ForcePlateMessage {
        force_x: fx,
        force_y: fy,
        loaded,
        cop_x,
        impulse_x: fx * SAMPLE_PERIOD_S,
        impulse_y: fy * SAMPLE_PERIOD_S,
        sample_period: SAMPLE_PERIOD_S,
    };
    (m, plate)
}
