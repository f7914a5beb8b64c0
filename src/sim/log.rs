//! The MCAP log of a walk: `/joints`, `/contacts` and `/force_plate` every 1 ms, `/scene` and `/tf`
//! every 20 ms, `/impacts` once per heel strike (at its pre-impact time), log time = simulated
//! time. Written as `run.mcap.tmp` and renamed when the walk ends.

use super::state::{SIDES, posture_of};
use super::strike::StrikeRecord;
use crate::crosscheck::roles::outboard_segments;
use crate::engine::{FootPoint, SegmentId, World};
use crate::error::Result;
use crate::impulse::{ImpactSystem, JOINTS, Law};
use crate::log::impact::{CrossCheck, EngineImpulses, Vec2};
use crate::log::{
    ContactPoint, ContactsMessage, ForcePlateMessage, ImpactLaws, ImpactMessage, JointImpulses,
    JointState, JointsMessage, McapLog,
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
    /// Periods in units of the world's base step.
    sample_every: u64,
    scene_every: u64,
    /// World ticks at the last call.
    ticks: u64,
}

impl WalkLog {
    /// Opens `dir/run.mcap` (as `run.mcap.tmp` until [`WalkLog::finish`]).
    pub fn create(dir: &Path, dt_s: f64) -> Result<WalkLog> {
        let every = |period: f64| ((period / dt_s).round() as u64).max(1);
        Ok(WalkLog {
            log: McapLog::create(dir.join("run.mcap"))?,
            sample_every: every(SAMPLE_PERIOD_S),
            scene_every: every(SCENE_PERIOD_S),
            ticks: 0,
        })
    }

    /// Called after every engine step; writes the samples whose period ended in the step.
    pub fn after_step(&mut self, world: &World) -> Result<()> {
        let (before, now) = (self.ticks, world.ticks());
        self.ticks = now;
        let crossed = |every: u64| now / every > before / every;
        let t = world.time_s();
        if crossed(self.sample_every) {
            self.log.write(t, &joints(world))?;
            let (contacts, plate) = contacts(world);
            self.log.write(t, &contacts)?;
            self.log.write(t, &plate)?;
        }
        if crossed(self.scene_every) {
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

/// Force at every foot point and the force-platform sample (total force and centre of pressure).
fn contacts(world: &World) -> (ContactsMessage, ForcePlateMessage) {
    let dt = world.last_step_s();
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

/// Linear momentum of every segment, [`SegmentId::ALL`] order, N·s.
pub fn segment_momenta(world: &World) -> [Vector2<f64>; 7] {
    SegmentId::ALL.map(|s| world.model().inertial(s.kind()).mass * world.segment_velocity(s).0)
}

/// The closed-form side of a strike's `/impacts` message, evaluated at its pre-impact state.
pub struct PendingImpact {
    pub laws: ImpactLaws,
    /// Segment momenta at the pre-impact state, N·s.
    pub momenta: [Vector2<f64>; 7],
}

impl PendingImpact {
    /// Evaluates every law at the strike's pre-impact posture and heel velocity.
    pub fn new(
        world: &World,
        pre: &super::strike::PreImpact,
        restitution: f64,
        friction: f64,
        momenta: [Vector2<f64>; 7],
    ) -> PendingImpact {
        let system = ImpactSystem::new(world.model(), &pre.posture, world.surface_kind());
        PendingImpact {
            laws: ImpactLaws::evaluate(&system, pre.heel_velocity, restitution, friction),
            momenta,
        }
    }

    /// The message once the strike's window (`window_s`, s) has ended in `world`. The engine's
    /// joint impulses are the momentum change of the segments outboard of each site minus the
    /// heel impulse and their weight over the window (so the support side carries the weight
    /// the support foot took in the window).
    pub fn message(
        &self,
        world: &World,
        record: &StrikeRecord,
        window_s: f64,
        restitution: f64,
        friction: f64,
    ) -> ImpactMessage {
        let after = segment_momenta(world);
        let heel = Vector2::from(record.engine_heel_impulse);
        let g = world.settings().gravity_m_per_s2;
        let internal: [Vector2<f64>; 7] = std::array::from_fn(|i| {
            outboard_segments(JOINTS[i], record.foot)
                .iter()
                .map(|s| {
                    let m = world.model().inertial(s.kind()).mass;
                    after[s.index()] - self.momenta[s.index()] - m * g * window_s
                })
                .sum::<Vector2<f64>>()
                - heel
        });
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
            laws: self.laws,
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
}
