//! A walk: the controller drives the engine body for a set time on a surface; every heel strike is
//! analysed as it happens; the run ends completed or fallen.

use super::log::{WalkLog, impact_message};
use super::state::{
    SIDES, body_state, centre_of_mass, foot_normal_impulse, foot_point_velocity, posture_of,
    segment_momenta,
};
use super::strike::{AGREEMENT_TOLERANCE, Disagreement, PreImpact, StrikeRecord, analyse_strike};
use crate::crosscheck::roles::internal_impulses;
use crate::engine::{EngineSettings, FootPoint, SegmentId, SurfaceSpec, World};
use crate::error::{Error, Result};
use crate::gait::{Controller, Gait, LegMode};
use crate::impulse::{JOINTS, Law};
use crate::model::Model;
use crate::posture::{Posture, Side};
use crate::realism::{Agreement, GrfShape, Reference, agreement, grf_shape, normalise};
use crate::scenario::Surface;
use nalgebra::{DMatrix, DVector, Vector2};
use serde::Serialize;
use std::collections::BTreeMap;
use std::io::Write;
use std::path::Path;

/// Everything a walk needs.
#[derive(Debug, Clone)]
pub struct WalkOptions {
    pub model: Model,
    pub gait: Gait,
    pub surface: Surface,
    /// Walking speed relative to the surface (the belt runs at −speed), m/s.
    pub speed_m_per_s: f64,
    /// Simulated time, s.
    pub duration_s: f64,
    pub restitution: f64,
    pub friction: f64,
    pub engine: EngineSettings,
    /// Starting posture (double support, right heel just down), e.g. the default heel strike.
    pub start: Posture,
    /// Laws evaluated at every strike.
    pub laws: Vec<Law>,
    /// Steps of the engine's impact window at a strike.
    pub window_steps: usize,
    /// Print the controller's state every 20 ms to stderr.
    pub trace: bool,
    /// Write `run.mcap` into the output folder.
    pub mcap: bool,
    /// Bring a falling heel to the surface with a short step before its impact step, so that the
    /// engine's impact begins at the start of a step (see `docs/engine.md`).
    pub align_impacts: bool,
    /// Longer, cheaper steps away from heel strikes; `None`: every step at `engine`.
    pub coarse: Option<Coarse>,
    /// Other coarse steps over the walk's first moments (with `coarse` only).
    pub warm_up: Option<WarmUp>,
    /// Knee and ankle damping as the engine's implicit joint dampers (see
    /// `Controller::set_implicit_damping`); the logged torques include the dampers'.
    pub implicit_damping: bool,
}

/// Steps away from heel strikes: `multiple` × the engine's dt with their own solver sweeps.
/// A step is taken at the engine's own settings instead while a foot that carried no load in
/// the last step has its heel or ball within [`NEAR_SURFACE_M`] of the surface, and through a
/// strike's impact window, so every impact step is at the engine's settings.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Coarse {
    pub multiple: u32,
    pub substeps: usize,
    pub relax_iterations: usize,
}

/// The start of a walk (from rest into the gait) with its own coarse steps, in place of
/// `WalkOptions::coarse` until `duration_s`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct WarmUp {
    pub duration_s: f64,
    pub coarse: Coarse,
}

/// Height of an unloaded foot point above the surface below which steps are fine when it moves
/// down (or is within 1 mm), m.
pub const NEAR_SURFACE_M: f64 = 0.005;

/// Whether a foot that may strike next (`feet`), unloaded in the last step, has its heel or
/// ball within `margin` of the surface and moving towards it, or within 1 mm.
fn touchdown_near(world: &World, feet: &[Side], margin: f64) -> bool {
    feet.iter().any(|&side| {
        foot_normal_impulse(world, side) <= 0.0
            && FootPoint::ALL.iter().any(|&p| {
                let y = world.contact_sphere_lowest_point(side, p).y;
                y < 0.001 || (y < margin && foot_point_velocity(world, side, p).y < 0.0)
            })
    })
}

/// Largest |joint torque| per joint kind over a run, N·m.
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize)]
pub struct PeakTorque {
    pub hip: f64,
    pub knee: f64,
    pub ankle: f64,
}

impl PeakTorque {
    fn add(&mut self, world: &World) {
        for side in SIDES {
            self.hip = self
                .hip
                .max(world.joint_torque(SegmentId::Thigh(side)).abs());
            self.knee = self
                .knee
                .max(world.joint_torque(SegmentId::Shank(side)).abs());
            self.ankle = self
                .ankle
                .max(world.joint_torque(SegmentId::Foot(side)).abs());
        }
    }
}

/// Largest excursion past a joint limit per joint kind over a run, at the ends of steps, rad
/// (0: every hip, knee and ankle stayed within its range).
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize)]
pub struct LimitExcursion {
    pub hip: f64,
    pub knee: f64,
    pub ankle: f64,
}

impl LimitExcursion {
    fn add(&mut self, world: &World) {
        let past = world.limit_excursions();
        for side in SIDES {
            self.hip = self.hip.max(past[SegmentId::Thigh(side).index()]);
            self.knee = self.knee.max(past[SegmentId::Shank(side).index()]);
            self.ankle = self.ankle.max(past[SegmentId::Foot(side).index()]);
        }
    }
}

/// After every step: the right foot's vertical force sample, the torque and limit-excursion
/// peaks and the log.
fn record_step(
    world: &World,
    right_grf: &mut Vec<(f64, f64)>,
    peaks: &mut (PeakTorque, LimitExcursion),
    log: &mut Option<WalkLog>,
) -> Result<()> {
    right_grf.push((
        world.time_s(),
        foot_normal_impulse(world, Side::Right) / world.last_step_s(),
    ));
    peaks.0.add(world);
    peaks.1.add(world);
    if let Some(log) = log.as_mut() {
        log.after_step(world)?;
    }
    Ok(())
}

/// How a run ended.
#[derive(Debug, Clone, PartialEq, Serialize)]
#[serde(rename_all = "snake_case", tag = "status")]
pub enum Status {
    Completed,
    Fell { time_s: f64, cause: String },
}

/// Joint-angle agreement with Winter's normal gait over the run's cycles.
#[derive(Debug, Clone, Serialize)]
pub struct Realism {
    pub cycles: usize,
    /// Per joint (`hip`, `knee`, `ankle`), RMS difference in degrees and correlation.
    pub joints: std::collections::BTreeMap<String, Agreement>,
    /// Per joint, the simulated mean curve at 0, 2, …, 100 % of the cycle, clinical degrees.
    pub curves: std::collections::BTreeMap<String, Vec<f64>>,
}

/// `run.json`.
#[derive(Debug, Clone, Serialize)]
pub struct RunSummary {
    #[serde(flatten)]
    pub status: Status,
    pub simulated_s: f64,
    /// Mean COM speed relative to the surface over the second half of the run, m/s.
    pub mean_speed_m_per_s: f64,
    /// Mean COM x drift in the world over the run (treadmill deck position), m.
    pub drift_m: f64,
    pub strikes: usize,
    /// Strikes whose heel impulse is within 2 % of the `engine` law.
    pub strikes_within_2_percent: usize,
    /// The other strikes, each with its cause.
    pub strikes_outside_2_percent: Vec<Disagreement>,
    /// Median over heel strikes of |engine − `engine` law| / |`engine` law| of the internal
    /// impulse, per site.
    pub internal_error_median: BTreeMap<String, f64>,
    pub cadence_steps_per_min: f64,
    /// Largest |torque| applied at any hip, knee and ankle over the run (explicit torque plus
    /// any implicit damper's), N·m: within the gait's limits unless a damper added to them.
    pub peak_joint_torque_n_m: PeakTorque,
    pub realism: Option<Realism>,
    /// Vertical ground reaction under the right foot over its stances, in body weights.
    pub vertical_grf: Option<GrfShape>,
    pub settings: RunSettings,
}

/// The settings echoed into `run.json`.
#[derive(Debug, Clone, Serialize)]
pub struct RunSettings {
    pub model: String,
    pub gait: String,
    pub surface: Surface,
    pub speed_m_per_s: f64,
    pub duration_s: f64,
    pub restitution: f64,
    pub friction: f64,
    pub dt_s: f64,
    pub substeps: usize,
    pub relax_iterations: usize,
    pub coarse: Option<Coarse>,
    /// Written only when there is one.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub warm_up: Option<WarmUp>,
    pub implicit_damping: bool,
    /// The engine's continuous collision detection; written only when off.
    #[serde(skip_serializing_if = "is_true")]
    pub ccd: bool,
    /// Each joint limit enabled only near its stop (`EngineSettings::limits_near_only`); written
    /// only when on.
    #[serde(skip_serializing_if = "is_false")]
    pub limits_near_only: bool,
    /// Share of the simulated time stepped at the engine's own settings (1 without `coarse`).
    pub fine_time_fraction: f64,
    pub window_steps: usize,
}

/// The result of a walk.
#[derive(Debug, Clone)]
pub struct WalkOutcome {
    pub summary: RunSummary,
    pub strikes: Vec<StrikeRecord>,
    /// How far past its range any joint went (not in `run.json`).
    pub limit_excursion_rad: LimitExcursion,
}

fn is_true(b: &bool) -> bool {
    *b
}

fn is_false(b: &bool) -> bool {
    !*b
}

/// The surface's velocity for a walk at `speed`: the belt runs backwards.
fn belt_speed(surface: Surface, speed: f64) -> f64 {
    match surface {
        Surface::Ground => 0.0,
        Surface::BeltKinematic | Surface::BeltInertial { .. } => -speed,
    }
}

/// The minimum-kinetic-energy starting velocity with both feet at rest on the surface and the
/// trunk COM moving at `speed` relative to it (engine coordinates).
fn start_velocity(world: &World, speed: f64) -> Result<DVector<f64>> {
    let layout = world.layout();
    let h = layout.human_dof;
    let model = world.model();
    let surface_v = world.surface_velocity();
    let mut rows = Vec::new();
    let mut b = Vec::new();
    for (side, local) in [
        (Side::Right, model.heel_local()),
        (Side::Left, model.ball_local()),
    ] {
        rows.push(world.point_jacobian(SegmentId::Foot(side), local));
        b.extend([0.0, 0.0]);
    }
    rows.push(world.com_jacobian(SegmentId::Trunk).rows(0, 2).into_owned());
    b.extend([speed, 0.0]);
    let mut a = DMatrix::zeros(6, h);
    for (k, r) in rows.iter().enumerate() {
        a.view_mut((2 * k, 0), (2, h)).copy_from(&r.columns(0, h));
    }
    let m = world.mass_matrix().view((0, 0), (h, h)).into_owned();
    let minv_at = m
        .cholesky()
        .ok_or_else(|| Error::Engine("inertia matrix not positive definite".into()))?
        .solve(&a.transpose());
    let lambda = (&a * &minv_at)
        .lu()
        .solve(&DVector::from_vec(b))
        .ok_or_else(|| Error::Engine("starting velocity constraints are singular".into()))?;
    let mut qd = DVector::zeros(layout.dof());
    qd.rows_mut(0, h).copy_from(&(minv_at * lambda));
    qd[0] += surface_v.x;
    if let Some(belt) = layout.belt {
        qd[belt] = surface_v.x;
    }
    Ok(qd)
}

/// Contact impulse of the last step on a foot's heel and ball together, on the body, N·s.
fn foot_impulse(world: &World, side: Side) -> Vector2<f64> {
    FootPoint::ALL
        .iter()
        .map(|&p| world.contact_impulse(side, p).on_body)
        .sum()
}

/// The engine's side of a strike, summed over its impact window.
struct ImpactWindow {
    /// Index of the strike record.
    index: usize,
    front: Side,
    /// Pre-impact time, s, and segment momenta ([`SegmentId::ALL`] order), N·s.
    start_s: f64,
    start_momentum: [Vector2<f64>; 7],
    /// Contact impulses on the striking heel, the whole striking foot and the support foot, N·s.
    heel: Vector2<f64>,
    front_foot: Vector2<f64>,
    support: Vector2<f64>,
    steps: usize,
}

impl ImpactWindow {
    fn open(index: usize, pre: &PreImpact) -> ImpactWindow {
        ImpactWindow {
            index,
            front: pre.front,
            start_s: pre.time_s,
            start_momentum: pre.segment_momentum,
            heel: Vector2::zeros(),
            front_foot: Vector2::zeros(),
            support: Vector2::zeros(),
            steps: 0,
        }
    }

    /// Adds the contact impulses of the step just taken.
    fn add_step(&mut self, world: &World) {
        self.heel += world.contact_impulse(self.front, FootPoint::Heel).on_body;
        self.front_foot += foot_impulse(world, self.front);
        self.support += foot_impulse(world, self.front.other());
        self.steps += 1;
    }

    /// Fills in the record: the engine's heel and support impulses and its internal impulse at
    /// every site by impulsive Newton–Euler on the segments' momentum changes (each segment's
    /// weight over the window taken out; joint torques carry no linear impulse).
    fn close(&self, world: &World, record: &mut StrikeRecord) {
        let elapsed = world.time_s() - self.start_s;
        let gravity = world.settings().gravity_m_per_s2;
        let now = segment_momenta(world);
        let change: [Vector2<f64>; 7] = std::array::from_fn(|i| {
            let mass = world.model().inertial(SegmentId::ALL[i].kind()).mass;
            now[i] - self.start_momentum[i] - mass * gravity * elapsed
        });
        let internal = internal_impulses(&change, self.front, self.front_foot);
        record.engine_support_impulse = [self.support.x, self.support.y];
        record.finish(self.heel, self.steps, &internal);
    }
}

/// Why the body counts as fallen, if it does.
fn fall_cause(world: &World, stalled_s: f64, start_hip_height: f64) -> Option<String> {
    let model = world.model();
    let hip = world.point_world(SegmentId::Thigh(Side::Right), Vector2::zeros());
    if hip.y < 0.6 * start_hip_height {
        return Some(format!("hip down to {:.3} m", hip.y));
    }
    let pitch = world.segment_angle(SegmentId::Trunk);
    if pitch.abs() > 0.8 {
        return Some(format!("trunk pitched {:.1}°", -pitch.to_degrees()));
    }
    for side in SIDES {
        let knee = world.point_world(SegmentId::Shank(side), Vector2::zeros());
        if knee.y < 0.05 {
            return Some(format!("knee{} on the surface", side.suffix()));
        }
    }
    let top = world.point_world(SegmentId::Trunk, Vector2::new(0.0, model.trunk.length_m));
    if top.y < 0.3 {
        return Some("trunk on the surface".into());
    }
    if stalled_s > 1.5 {
        return Some(format!("both feet down for {stalled_s:.2} s (stalled)"));
    }
    None
}

/// Length of the impact step, as a fraction of dt. The engine resolves an impact within one step
/// whatever its length, but the step also carries dt of gravity and joint torques, whose share
/// on the heel (~1 % of the heel impulse at 0.5 ms) the closed form's instantaneous impact does
/// not have.
const IMPACT_STEP_FRACTION: f64 = 0.2;
/// Where in the impact step the aligned heel touches (its gap over |v_y| times the step): early,
/// because rapier cuts the friction impulse short of a contact that begins in the last substep.
const ALIGNED_FRACTION: f64 = 0.1;

/// Fraction of a step of `dt` after which the heel's contact sphere of a foot in the air reaches
/// the surface (the line y = 0) at its present vertical velocity; None if it does not within this
/// step or just after it (where the step's acceleration may still bring it down).
fn heel_touch_fraction(world: &World, side: Side, dt: f64) -> Option<f64> {
    let gap = world.contact_sphere_lowest_point(side, FootPoint::Heel).y;
    let v_y = foot_point_velocity(world, side, FootPoint::Heel).y;
    let fraction = gap / (-v_y * dt);
    (gap > 0.0 && v_y < 0.0 && fraction < 1.0 + ALIGNED_FRACTION).then_some(fraction)
}

/// Runs a walk; writes `run.json` and `strikes.jsonl` into `out` when given.
pub fn walk(options: &WalkOptions, out: Option<&Path>) -> Result<WalkOutcome> {
    let o = options;
    let surface_speed = belt_speed(o.surface, o.speed_m_per_s);
    let spec = SurfaceSpec {
        kind: o.surface,
        belt_speed_m_per_s: surface_speed,
        restitution: o.restitution,
        friction: o.friction,
    };
    let mut world = World::new(&o.model, &o.start, Side::Right, &spec, &o.engine)?;
    let qd0 = start_velocity(&world, o.speed_m_per_s)?;
    world.set_generalized_velocity(&qd0)?;
    let (com0, _) = centre_of_mass(&world);
    let start_hip_height = world
        .point_world(SegmentId::Thigh(Side::Right), Vector2::zeros())
        .y;
    // The position hold is for a treadmill deck only.
    let hold_x = (o.surface != Surface::Ground).then_some(com0.x);
    let mut controller = Controller::new(&o.gait, o.speed_m_per_s, hold_x);
    if o.gait.states.is_some() {
        controller.set_phase(0, 0.0, 0.0, LegMode::Stance);
    } else {
        controller.set_phase(0, 0.0, 0.0, LegMode::Stance);
        controller.set_phase(1, 0.0, 50.0, LegMode::Stance);
    }

    let dt = o.engine.dt_s;
    let steps = (o.duration_s / dt).round() as u64;
    let mut fine_ticks = 0u64;
    let mut strikes: Vec<StrikeRecord> = Vec::new();
    // (record, heel impulse, support-foot impulse, steps)
    let mut pending: Option<ImpactWindow> = None;
    let mut previous: Option<[PreImpact; 2]> = None;
    let mut status = Status::Completed;
    let mut stalled_s = 0.0;
    let mut samples: Vec<(f64, [[f64; 3]; 2])> = Vec::new();
    let mut strike_times: [Vec<f64>; 2] = [Vec::new(), Vec::new()];
    let mut com_track: Vec<(f64, f64)> = Vec::new();
    let mut right_grf: Vec<(f64, f64)> = Vec::with_capacity(steps as usize);
    let mut peaks = (PeakTorque::default(), LimitExcursion::default());
    let mut log = match out {
        Some(dir) if o.mcap => {
            std::fs::create_dir_all(dir).map_err(|source| Error::Write {
                file: dir.to_path_buf(),
                source,
            })?;
            Some(WalkLog::create(dir)?)
        }
        _ => None,
    };
    let sample_every = ((0.005 / dt).round() as u64).max(1);
    let trace_every = ((0.02 / dt).round() as u64).max(1);
    // A period of `every` ticks ended in the last step.
    let mut last_ticks = 0u64;
    let mut first = true;

    let mut last_step_dt = dt;
    // Short lead and impact steps move the clock off the dt grid: run until the duration.
    while world.time_s() < o.duration_s - 0.5 * dt {
        let ticks = world.ticks();
        let due = |every: u64| first || ticks / every > last_ticks / every;
        let (sample_due, trace_due) = (due(sample_every), due(trace_every));
        first = false;
        last_ticks = ticks;
        let mut state = body_state(&world);
        for (leg, side) in SIDES.into_iter().enumerate() {
            state.legs[leg].touchdown = foot_normal_impulse(&world, side) > 0.0;
        }
        if let Some(window) = pending.as_mut() {
            window.add_step(&world);
            if window.steps >= o.window_steps {
                let index = window.index;
                window.close(&world, &mut strikes[index]);
                pending = None;
                log_impact(&mut log, &world, &strikes[index], o)?;
            }
        }
        if let Some(strike) = controller.update(&state) {
            let side = SIDES[strike.leg];
            strike_times[strike.leg].push(strike.time);
            if let (Some(pre), true) = (previous, pending.is_none()) {
                let index = strikes.len();
                let record = analyse_strike(
                    index,
                    &pre[strike.leg],
                    &o.model,
                    o.surface,
                    o.restitution,
                    o.friction,
                    &o.laws,
                );
                strikes.push(record);
                strikes[index].impact_step_s = last_step_dt;
                let heel = world.contact_impulse(side, FootPoint::Heel).normal > 0.0;
                let ball = world.contact_impulse(side, FootPoint::Ball).normal > 0.0;
                strikes[index].first_contact = match (heel, ball) {
                    (true, true) => "both",
                    (true, false) => "heel",
                    _ => "ball",
                }
                .into();
                let mut window = ImpactWindow::open(index, &pre[strike.leg]);
                window.add_step(&world);
                if o.window_steps <= 1 {
                    window.close(&world, &mut strikes[index]);
                    log_impact(&mut log, &world, &strikes[index], o)?;
                } else {
                    pending = Some(window);
                }
            }
        }
        let both_down = SIDES.iter().all(|&s| foot_normal_impulse(&world, s) > 0.0);
        stalled_s = if both_down {
            stalled_s + world.last_step_s()
        } else {
            0.0
        };
        if sample_due {
            let (com, _) = centre_of_mass(&world);
            com_track.push((state.time, com.x));
            let legs = [0, 1].map(|l| {
                let s = &state.legs[l];
                [
                    s.hip.to_degrees(),
                    -s.knee.to_degrees(),
                    s.ankle.to_degrees(),
                ]
            });
            samples.push((state.time, legs));
        }
        if let Some(cause) = fall_cause(&world, stalled_s, start_hip_height) {
            status = Status::Fell {
                time_s: world.time_s(),
                cause,
            };
            break;
        }
        // A strike needs an unloaded foot near the surface; only then are the touchdown
        // prediction and the pre-impact momenta needed.
        // (A height check only: it runs every step, `touchdown_near` would add a Jacobian.)
        let near = SIDES.into_iter().enumerate().any(|(leg, side)| {
            !state.legs[leg].touchdown
                && FootPoint::ALL
                    .iter()
                    .any(|&p| world.contact_sphere_lowest_point(side, p).y < NEAR_SURFACE_M)
        });
        // The next step: coarse (`Some`) or at the strike settings. A step is at the strike
        // settings while a foot the controller would take as striking after it is about to touch
        // down (`touchdown_near`), through an impact window, off the coarse grid and at the end.
        let coarse_step = o.coarse.and_then(|c| {
            let c = match o.warm_up {
                Some(w) if world.time_s() < w.duration_s => w.coarse,
                _ => c,
            };
            let m = u64::from(c.multiple);
            // The feet whose touchdown after this coarse step the controller would take as a strike.
            let feet: Vec<Side> = match &o.gait.states {
                Some(st) => {
                    let last = strike_times
                        .iter()
                        .flatten()
                        .fold(0.0_f64, |a, &b| a.max(b));
                    let soon = world.time_s() + 2.0 * m as f64 * dt >= last + st.min_swing_s;
                    (0..2)
                        .filter(|&l| soon && controller.mode(l) == LegMode::Swing)
                        .map(|l| SIDES[l])
                        .collect()
                }
                None => SIDES.to_vec(),
            };
            let fine = pending.is_some()
                || !ticks.is_multiple_of(m)
                || world.time_s() + (m as f64 + 0.5) * dt > o.duration_s
                || touchdown_near(&world, &feet, NEAR_SURFACE_M);
            (!fine).then_some(c)
        });
        // Implicit knee and ankle dampers only in steps that cannot hold a strike's impact (nor
        // lie in an impact window): in an impact step they would act on the impact, as a
        // joint-space inertia of dt·kd, which the closed form does not have. Strikes are struck
        // in steps at the strike settings, so a coarse step keeps its dampers even with a foot
        // near the surface (a lifting trailing foot: with its dampers explicit there, 1.5 ms
        // steps fell within 1 s, docs/benchmarks.md).
        controller.set_implicit_damping(
            o.implicit_damping && pending.is_none() && !(near && coarse_step.is_none()),
        );
        let torques = controller.torques(&state);
        if o.trace && trace_due {
            let (com, comv) = centre_of_mass(&world);
            eprintln!(
                "t {:.3} modes {:?}/{:?} pct {:.0}/{:.0} trunk {:.1} com ({:.2},{:.2}) v {:.2} R[h {:.0} k {:.0} a {:.0}] L[h {:.0} k {:.0} a {:.0}] tau R{:?} L{:?} load {:.0}/{:.0}",
                state.time,
                controller.mode(0),
                controller.mode(1),
                controller.percent(0, state.time),
                controller.percent(1, state.time),
                -state.trunk_angle.to_degrees(),
                com.x,
                com.y,
                comv.x,
                state.legs[0].hip.to_degrees(),
                -state.legs[0].knee.to_degrees(),
                state.legs[0].ankle.to_degrees(),
                state.legs[1].hip.to_degrees(),
                -state.legs[1].knee.to_degrees(),
                state.legs[1].ankle.to_degrees(),
                torques.legs[0].map(|t| t.round()),
                torques.legs[1].map(|t| t.round()),
                state.legs[0].load_n,
                state.legs[1].load_n,
            );
        }
        for (leg, side) in SIDES.into_iter().enumerate() {
            world.set_joint_torque(SegmentId::Thigh(side), torques.legs[leg][0]);
            world.set_joint_torque(SegmentId::Shank(side), torques.legs[leg][1]);
            world.set_joint_torque(SegmentId::Foot(side), torques.legs[leg][2]);
            world.set_joint_damping(SegmentId::Shank(side), torques.damping[leg][1]);
            world.set_joint_damping(SegmentId::Foot(side), torques.damping[leg][2]);
        }
        if o.coarse.is_some() {
            match coarse_step {
                Some(c) => world.set_stepping(c.multiple, c.substeps, c.relax_iterations),
                None => world.set_stepping(1, o.engine.substeps, o.engine.relax_iterations),
            }
        }
        let mut impact_step = false;
        if o.align_impacts && near {
            // Event location: a heel that would touch within the coming step is first brought to
            // the surface by a short lead step, then struck in a short impact step that begins
            // with the contact (see `heel_touch_fraction` and docs/engine.md).
            let next = world.step_s();
            let touch = SIDES
                .into_iter()
                .enumerate()
                .filter(|&(leg, _)| !state.legs[leg].touchdown)
                .filter_map(|(_, side)| heel_touch_fraction(&world, side, next))
                .fold(None, |a: Option<f64>, f| Some(a.map_or(f, |a| a.min(f))));
            if let Some(f) = touch {
                impact_step = true;
                let lead = f * next - ALIGNED_FRACTION * IMPACT_STEP_FRACTION * dt;
                if lead > 0.0 {
                    world.step_short(lead);
                    record_step(&world, &mut right_grf, &mut peaks, &mut log)?;
                }
            }
        }
        let momenta = if near {
            segment_momenta(&world)
        } else {
            [Vector2::zeros(); 7]
        };
        previous = Some(SIDES.map(|front| {
            let support = front.other();
            PreImpact {
                time_s: world.time_s(),
                front,
                posture: posture_of(&world, front),
                heel_velocity: foot_point_velocity(&world, front, FootPoint::Heel),
                segment_momentum: momenta,
                support_heel_loaded: world.contact_impulse(support, FootPoint::Heel).normal > 0.0,
                support_ball_loaded: world.contact_impulse(support, FootPoint::Ball).normal > 0.0,
                // The surface is the line y = 0.
                heel_gap_m: world.contact_sphere_lowest_point(front, FootPoint::Heel).y,
            }
        }));
        if impact_step {
            world.step_impact(IMPACT_STEP_FRACTION * dt);
        } else {
            if world.step_s() == dt {
                fine_ticks += 1;
            }
            world.step();
        }
        last_step_dt = world.last_step_s();
        record_step(&world, &mut right_grf, &mut peaks, &mut log)?;
        if !world.generalized_velocity().iter().all(|v| v.is_finite()) {
            status = Status::Fell {
                time_s: world.time_s(),
                cause: "the simulation diverged".into(),
            };
            break;
        }
    }
    if let Some(window) = pending {
        window.close(&world, &mut strikes[window.index]);
        log_impact(&mut log, &world, &strikes[window.index], o)?;
    }

    let simulated_s = world.time_s();
    let half = simulated_s / 2.0;
    let second_half: Vec<&(f64, f64)> = com_track.iter().filter(|(t, _)| *t >= half).collect();
    let mean_speed = match (second_half.first(), second_half.last()) {
        (Some(a), Some(b)) if b.0 > a.0 => (b.1 - a.1) / (b.0 - a.0) - surface_speed,
        _ => f64::NAN,
    };
    let drift = com_track.last().map(|(_, x)| x - com0.x).unwrap_or(0.0);
    let all_strikes: usize = strike_times.iter().map(Vec::len).sum();
    let cadence = if simulated_s > 0.0 {
        60.0 * all_strikes as f64 / simulated_s
    } else {
        0.0
    };
    let realism = realism(&samples, &strike_times[0]);
    let within = strikes
        .iter()
        .filter(|s| s.engine_law_error <= AGREEMENT_TOLERANCE)
        .count();
    let outside: Vec<Disagreement> = strikes
        .iter()
        .filter_map(|s| s.disagreement(o.friction))
        .collect();
    let summary = RunSummary {
        status,
        simulated_s,
        mean_speed_m_per_s: mean_speed,
        drift_m: drift,
        strikes: strikes.len(),
        strikes_within_2_percent: within,
        strikes_outside_2_percent: outside,
        internal_error_median: internal_error_median(&strikes),
        cadence_steps_per_min: cadence,
        peak_joint_torque_n_m: peaks.0,
        realism,
        vertical_grf: {
            let mut all: Vec<f64> = strike_times.iter().flatten().copied().collect();
            all.sort_by(f64::total_cmp);
            grf_shape(
                &right_grf,
                &strike_times[0],
                &all,
                o.model.total_mass() * 9.81,
            )
        },
        settings: RunSettings {
            model: o.model.name.clone(),
            gait: o.gait.description.clone(),
            surface: o.surface,
            speed_m_per_s: o.speed_m_per_s,
            duration_s: o.duration_s,
            restitution: o.restitution,
            friction: o.friction,
            dt_s: dt,
            substeps: o.engine.substeps,
            relax_iterations: o.engine.relax_iterations,
            coarse: o.coarse,
            warm_up: o.warm_up,
            implicit_damping: o.implicit_damping,
            ccd: o.engine.ccd,
            limits_near_only: o.engine.limits_near_only,
            fine_time_fraction: if simulated_s > 0.0 {
                fine_ticks as f64 * dt / simulated_s
            } else {
                1.0
            },
            window_steps: o.window_steps,
        },
    };
    if let Some(dir) = out {
        write_outputs(dir, &summary, &strikes)?;
    }
    if let Some(log) = log {
        log.finish()?;
    }
    Ok(WalkOutcome {
        summary,
        strikes,
        limit_excursion_rad: peaks.1,
    })
}

/// Median internal-impulse error per site over the strikes the heel began (toe strikes left out).
fn internal_error_median(strikes: &[StrikeRecord]) -> BTreeMap<String, f64> {
    JOINTS
        .iter()
        .filter_map(|&j| {
            let mut e: Vec<f64> = strikes
                .iter()
                .filter(|s| s.first_contact != "ball")
                .filter_map(|s| s.engine_internal_error.get(j).copied())
                .filter(|e| e.is_finite())
                .collect();
            e.sort_by(f64::total_cmp);
            (!e.is_empty()).then(|| (j.to_string(), e[e.len() / 2]))
        })
        .collect()
}

/// Writes the `/impacts` message of a strike whose window has just ended in `world`.
fn log_impact(
    log: &mut Option<WalkLog>,
    world: &World,
    record: &StrikeRecord,
    o: &WalkOptions,
) -> Result<()> {
    if let Some(log) = log.as_mut() {
        let window_s = world.time_s() - record.time_s;
        log.impact(&impact_message(
            world,
            record,
            window_s,
            o.restitution,
            o.friction,
        ))?;
    }
    Ok(())
}

/// Right-leg joint angles over the run's right-heel cycles against Winter's reference.
fn realism(samples: &[(f64, [[f64; 3]; 2])], right_strikes: &[f64]) -> Option<Realism> {
    let reference = Reference::load(Path::new("gaits/reference/winter_normal_gait.csv")).ok()?;
    let times: Vec<f64> = samples.iter().map(|s| s.0).collect();
    let cycles = right_strikes.windows(2).count();
    let mut joints = std::collections::BTreeMap::new();
    let mut curves = std::collections::BTreeMap::new();
    for (k, (name, refc)) in [
        ("hip", &reference.hip_deg),
        ("knee", &reference.knee_deg),
        ("ankle", &reference.ankle_deg),
    ]
    .into_iter()
    .enumerate()
    {
        let values: Vec<f64> = samples.iter().map(|s| s.1[0][k]).collect();
        let curve = normalise(&times, &values, right_strikes)?;
        joints.insert(name.to_string(), agreement(&curve, refc));
        curves.insert(name.to_string(), curve);
    }
    Some(Realism {
        cycles,
        joints,
        curves,
    })
}

fn write_outputs(dir: &Path, summary: &RunSummary, strikes: &[StrikeRecord]) -> Result<()> {
    let err = |file: &Path, source| Error::Write {
        file: file.to_path_buf(),
        source,
    };
    std::fs::create_dir_all(dir).map_err(|e| err(dir, e))?;
    let run = dir.join("run.json");
    let text = serde_json::to_string_pretty(summary).expect("summary serialises");
    std::fs::write(&run, text).map_err(|e| err(&run, e))?;
    let file = dir.join("strikes.jsonl");
    let mut f = std::io::BufWriter::new(std::fs::File::create(&file).map_err(|e| err(&file, e))?);
    for s in strikes {
        let line = serde_json::to_string(s).expect("strike serialises");
        writeln!(f, "{line}").map_err(|e| err(&file, e))?;
    }
    f.flush().map_err(|e| err(&file, e))
}

/// A few lines for the terminal about a finished walk.
pub fn walk_report(o: &WalkOutcome) -> String {
    let s = &o.summary;
    let status = match &s.status {
        Status::Completed => "completed".to_string(),
        Status::Fell { time_s, cause } => format!("fell at {time_s:.3} s: {cause}"),
    };
    let mut out = format!(
        "{} on {} at {:.2} m/s for {:.1} s: {status}\n\
         mean speed {:.3} m/s (second half), drift {:.3} m, cadence {:.0} steps/min\n\
         strikes {} ({} within 2 % of the engine law)\n",
        s.settings.gait,
        s.settings.surface.name(),
        s.settings.speed_m_per_s,
        s.simulated_s,
        s.mean_speed_m_per_s,
        s.drift_m,
        s.cadence_steps_per_min,
        s.strikes,
        s.strikes_within_2_percent
    );
    if !s.internal_error_median.is_empty() {
        let sites: Vec<String> = s
            .internal_error_median
            .iter()
            .map(|(j, e)| format!("{j} {:.1} %", 100.0 * e))
            .collect();
        out += &format!(
            "  internal impulses, engine vs law (median): {}\n",
            sites.join(", ")
        );
    }
    let mut causes: BTreeMap<&str, usize> = Default::default();
    for d in &s.strikes_outside_2_percent {
        *causes.entry(d.cause).or_default() += 1;
    }
    for (cause, n) in causes {
        out += &format!("  {n} outside 2 %: {cause}\n");
    }
    if let Some(g) = &s.vertical_grf {
        out += &format!(
            "  vertical GRF (right stances, 10 ms means): first peak {:.2} BW, valley {:.2}, \
             second peak {:.2}; {} of {} two-humped; stance {:.2} s\n",
            g.first_peak_bw, g.valley_bw, g.second_peak_bw, g.two_humped, g.stances, g.stance_s
        );
    }
    if let Some(r) = &s.realism {
        for (joint, a) in &r.joints {
            out += &format!(
                "  {joint}: RMS {:.1}° r {:.2} vs Winter ({} cycles)\n",
                a.rms, a.correlation, r.cycles
            );
        }
    }
    out
}
