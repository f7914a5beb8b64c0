//! A walk: the controller drives the engine body for a set time on a surface; every heel strike is
//! analysed as it happens; the run ends completed or fallen.
//!
//! The shape of a step is MuJoCo's (`mj_step` over `mjData`): the walk's scratch state is one
//! [`WalkData`], and each step runs its stages in order: [`WalkData::sense`],
//! [`WalkData::close_window`], [`WalkData::watch_contacts`], [`WalkData::accept_strike`],
//! [`WalkData::record`], the fall check, [`WalkData::choose_step`], [`WalkData::actuate`],
//! [`WalkData::advance`]. A strike's record is written to `strikes.jsonl` when its impact window
//! closes, a later contact's (`super::second`) to `second_impacts.jsonl`; `run.json` is
//! [`RunSummary::of`] the finished data.

use super::log::{WalkLog, impact_message};
use super::second::{ContactWatch, Unanalysed, is_flutter};
use super::setup::StepSettings;
use super::state::{
    SIDES, body_state, centre_of_mass, foot_normal_impulse, foot_point_velocity, posture_of,
    segment_momenta,
};
use super::strike::{PreImpact, StrikeRecord};
use super::support::SupportState;
use super::window::{ImpactWindow, StepKind, StrikeFork};
use crate::crosscheck::initial::min_energy_world_velocity;
use crate::engine::{EngineSettings, FootPoint, SegmentId, SurfaceSpec, World};
use crate::error::{Error, Result};
use crate::gait::{BodyState, Controller, Gait, JointTorques, LegMode};
use crate::impulse::Law;
use crate::model::Model;
use crate::posture::{Posture, Side};
use crate::realism::{REFERENCE_FILE, Reference};
use crate::scenario::Surface;
use nalgebra::{DVector, Vector2};
use std::io::Write;
use std::path::{Path, PathBuf};

pub use super::setup::{Coarse, WarmUp};
pub use super::summary::{LimitExcursion, Realism, RunSettings, RunSummary, Status, walk_report};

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
    /// Steps at strikes and away from them, damping, impact alignment.
    pub step: StepSettings,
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
}

impl WalkOptions {
    /// The engine's settings (those of the strike steps).
    pub fn engine(&self) -> EngineSettings {
        self.step.engine()
    }

    /// The gait as this walk runs it: its fields given over speed read at the target speed,
    /// then its gains and clamps scaled to the body (`gait::scaling`).
    pub fn walked_gait(&self) -> Result<Gait> {
        self.walked_gait_at(self.speed_m_per_s)
    }

    /// The gait as the controller walks it with a target speed of `speed` (m/s), as
    /// [`WalkOptions::walked_gait`] at the walk's own.
    pub fn walked_gait_at(&self, speed: f64) -> Result<Gait> {
        Ok(self.gait.at_speed(speed)?.for_body(&self.model))
    }

    /// The speed the body starts moving at, m/s: the walk's, brought into the gait's `[start]`
    /// band ([`crate::gait::Start`]).
    pub fn start_speed(&self) -> f64 {
        self.gait
            .start
            .map_or(self.speed_m_per_s, |s| s.speed(self.speed_m_per_s))
    }

    /// The time over which the controller's target goes from the start speed to the walk's,
    /// s: the gait's `ramp_s` when the walk starts at another speed, else 0.
    pub fn start_ramp_s(&self) -> f64 {
        match self.gait.start {
            Some(s) if self.start_speed() != self.speed_m_per_s => s.ramp_s,
            _ => 0.0,
        }
    }

    /// The controller's target speed from a heel strike at `time_s` on, m/s: the start's ramp,
    /// then the walk's speed.
    pub fn target_speed_at(&self, time_s: f64) -> f64 {
        self.gait.start.map_or(self.speed_m_per_s, |s| {
            s.speed_at(self.speed_m_per_s, time_s)
        })
    }
}

/// The result of a walk.
#[derive(Debug, Clone)]
pub struct WalkOutcome {
    pub summary: RunSummary,
    /// The first impacts (heel strikes).
    pub strikes: Vec<StrikeRecord>,
    /// The later impacts of the strikes (`sim::second`), in order.
    pub second_impacts: Vec<StrikeRecord>,
    /// How far past its range any joint went (not in `run.json`).
    pub limit_excursion_rad: LimitExcursion,
}

/// Height of an unloaded foot point above the surface below which the walk checks for a
/// touchdown before each step (and keeps the engine's own dampers in steps at the strike
/// settings), m.
pub const NEAR_SURFACE_M: f64 = 0.005;

/// Height of an unloaded foot point below which steps are at the strike settings whatever its
/// velocity, m.
pub const TOUCHDOWN_FLOOR_M: f64 = 0.001;

/// Coarse steps ahead within which a foot point moving down would come to
/// [`TOUCHDOWN_FLOOR_M`] for the coming step to be at the strike settings.
pub const TOUCHDOWN_LOOKAHEAD_STEPS: f64 = 3.0;

/// Whether a foot that may strike next (`feet`), unloaded in the last step, has its heel or
/// ball within [`TOUCHDOWN_FLOOR_M`] of the surface, or moving down and either below
/// `fixed_margin_m` (when given) or fast enough to come within [`TOUCHDOWN_FLOOR_M`] in
/// [`TOUCHDOWN_LOOKAHEAD_STEPS`] coarse steps of `coarse_step_s` (below [`NEAR_SURFACE_M`]).
fn touchdown_near(
    world: &World,
    feet: &[Side],
    coarse_step_s: f64,
    fixed_margin_m: Option<f64>,
) -> bool {
    feet.iter().any(|&side| {
        foot_normal_impulse(world, side) <= 0.0
            && FootPoint::ALL.iter().any(|&p| {
                let y = world.contact_sphere_lowest_point(side, p).y;
                if y < TOUCHDOWN_FLOOR_M {
                    return true;
                }
                let down = -foot_point_velocity(world, side, p).y;
                down > 0.0
                    && match fixed_margin_m {
                        Some(margin) => y < margin,
                        None => {
                            y < NEAR_SURFACE_M
                                && y < TOUCHDOWN_FLOOR_M
                                    + TOUCHDOWN_LOOKAHEAD_STEPS * down * coarse_step_s
                        }
                    }
            })
    })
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

/// The state of `world` with each leg as the striking one (segment momenta only when `near`: a
/// foot near the surface).
fn pre_impact_of(world: &World, near: bool) -> [PreImpact; 2] {
    let momenta = if near {
        segment_momenta(world)
    } else {
        [Vector2::zeros(); 7]
    };
    SIDES.map(|front| {
        let support = front.other();
        PreImpact {
            time_s: world.time_s(),
            front,
            posture: posture_of(world, front),
            heel_velocity: foot_point_velocity(world, front, FootPoint::Heel),
            segment_momentum: momenta,
            support_heel_loaded: world.contact_impulse(support, FootPoint::Heel).normal > 0.0,
            support_ball_loaded: world.contact_impulse(support, FootPoint::Ball).normal > 0.0,
            // The surface is the line y = 0.
            heel_gap_m: world.contact_sphere_lowest_point(front, FootPoint::Heel).y,
            support: near.then(|| SupportState::read(world, front, &posture_of(world, front))),
        }
    })
}

/// A later contact's landing stepped again at the strike settings, from `before` (the world
/// before the walk's landing step, of `walk_step_s`, and how that step was taken): an aligned
/// impact step as the walk took it, else steps of dt with the impact alignment of a strike,
/// until the foot of `leg` carries load, at most one step past the walk's. The pre-impact
/// state and the world before the landing step (with how it was taken), and the world after
/// it; None when the foot does not land there. A landing the walk stepped at the strike
/// settings is the walk's own, bit for bit.
fn landing_at_strike_settings(
    before: &(World, StepKind),
    leg: usize,
    walk_step_s: f64,
    o: &WalkOptions,
) -> Option<(PreImpact, (World, StepKind), World)> {
    let (start, kind) = before;
    let (side, dt) = (SIDES[leg], o.step.dt_s);
    let mut world = start.fork();
    if o.step.coarse.is_some() {
        world.set_stepping(1, o.step.substeps, o.step.relax_iterations);
    }
    let mut aligned = Some(*kind).filter(|k| *k != StepKind::Regular);
    for _ in 0..=(walk_step_s / dt).round() as usize {
        let kind = aligned.take().unwrap_or_else(|| align(&mut world, side, o));
        let pre = pre_impact_of(&world, true)[leg];
        let fork = (world.fork(), kind);
        kind.take(&mut world);
        if foot_normal_impulse(&world, side) > 0.0 {
            return Some((pre, fork, world));
        }
    }
    None
}

/// The coming step of `world` for a heel of `side` that may touch within it: a short lead step
/// taken now and an aligned impact step, as [`WalkData::lead_step`] does; else a regular step.
fn align(world: &mut World, side: Side, o: &WalkOptions) -> StepKind {
    let dt = o.step.dt_s;
    let touch = o.step.align_impacts && foot_normal_impulse(world, side) <= 0.0;
    let Some(f) = touch
        .then(|| heel_touch_fraction(world, side, dt))
        .flatten()
    else {
        return StepKind::Regular;
    };
    let lead = f * dt - ALIGNED_FRACTION * IMPACT_STEP_FRACTION * dt;
    if lead > 0.0 {
        world.step_short(lead);
    }
    StepKind::Impact(IMPACT_STEP_FRACTION * dt)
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
    let model = world.model();
    let right_heel = world.point_jacobian(SegmentId::Foot(Side::Right), model.heel_local());
    let left_ball = world.point_jacobian(SegmentId::Foot(Side::Left), model.ball_local());
    let trunk = world.com_jacobian(SegmentId::Trunk).rows(0, 2).into_owned();
    min_energy_world_velocity(
        world,
        &[
            (right_heel, Vector2::zeros()),
            (left_ball, Vector2::zeros()),
            (trunk, Vector2::new(speed, 0.0)),
        ],
        world.surface_velocity(),
        "starting velocity constraints are singular",
    )
}

/// `strikes.jsonl` (or `second_impacts.jsonl`): one line per impact, written when its impact
/// window closes.
struct StrikesFile {
    path: PathBuf,
    file: std::fs::File,
}

impl StrikesFile {
    fn create(dir: &Path, name: &str) -> Result<StrikesFile> {
        let path = dir.join(name);
        let file = std::fs::File::create(&path).map_err(|source| Error::Write {
            file: path.clone(),
            source,
        })?;
        Ok(StrikesFile { path, file })
    }

    fn write(&mut self, record: &StrikeRecord) -> Result<()> {
        let line = serde_json::to_string(record).expect("strike serialises") + "\n";
        self.file
            .write_all(line.as_bytes())
            .map_err(|source| Error::Write {
                file: self.path.clone(),
                source,
            })
    }
}

/// The output folder `dir` created, with its MCAP log (when `mcap`), `strikes.jsonl` and
/// `second_impacts.jsonl`.
type OutputFiles = (Option<WalkLog>, Option<(StrikesFile, StrikesFile)>);

fn output_files(dir: &Path, mcap: bool) -> Result<OutputFiles> {
    std::fs::create_dir_all(dir).map_err(|source| Error::Write {
        file: dir.to_path_buf(),
        source,
    })?;
    let log = if mcap {
        Some(WalkLog::create(dir)?)
    } else {
        None
    };
    let strikes = StrikesFile::create(dir, "strikes.jsonl")?;
    let second = StrikesFile::create(dir, "second_impacts.jsonl")?;
    Ok((log, Some((strikes, second))))
}

/// The scratch state of a walk, filled stage by stage (the stages in [`walk`]'s loop are the
/// `WalkData` methods; each field says which stage fills it). Times in s, positions in m.
pub(super) struct WalkData {
    pub world: World,
    /// Winter's normal gait, read before the walk so that a broken file is an error rather than
    /// a run without its realism block (set by `new`).
    pub reference: Reference,
    controller: Controller,
    /// The engine's (strike) time step, s.
    pub dt: f64,
    /// Surface velocity along x (a belt runs at −speed), m/s.
    pub surface_speed: f64,
    /// Whole-body COM x at the start, m.
    pub com0_x: f64,
    /// Right hip height at the start, m (the fall check).
    start_hip_height_m: f64,
    /// Engine ticks between samples (5 ms) and trace lines (20 ms).
    sample_every: u64,
    trace_every: u64,
    /// Engine ticks at the last `sense`; None before the first.
    last_ticks: Option<u64>,
    /// A sample and a trace line are due in this step (`sense`).
    sample_due: bool,
    trace_due: bool,
    /// The controller's view of the body after the last step, with touchdowns (`sense`).
    state: BodyState,
    /// How long both feet have been down, s (`record`).
    stalled_s: f64,
    /// The strike whose impact window is open (`accept_strike`, `close_window`).
    window: Option<ImpactWindow>,
    /// The pre-impact state with each leg as the striking one, taken before the last step
    /// (`advance`); None before the first step.
    previous: Option<[PreImpact; 2]>,
    /// A fork of the world before the last step, with how that step was taken, when an unloaded
    /// foot was near the surface (`advance`): the impulsive part of a strike is measured from it.
    before: Option<(World, StepKind)>,
    /// The fork before every strike's impact step, kept when asked (`accept_strike`).
    forks: Option<Vec<StrikeFork>>,
    /// Every strike whose window has closed (`close_window`).
    pub strikes: Vec<StrikeRecord>,
    /// Times of the strikes the controller accepted, per leg, s (`accept_strike`).
    pub strike_times: [Vec<f64>; 2],
    /// An unloaded foot is within [`NEAR_SURFACE_M`] of the surface (`choose_step`).
    near: bool,
    /// The coming step's coarse settings, None: at the strike settings (`choose_step`).
    coarse_step: Option<Coarse>,
    /// (time, COM x) every 5 ms (`record`).
    pub com_track: Vec<(f64, f64)>,
    /// How far the surface material has moved along x, up to the last step and up to the last
    /// `com_track` sample, m (`record`; 0 on the ground, −speed·t on the driven belt).
    surface_x_m: f64,
    pub surface_travel_m: f64,
    /// (time, [right, left] [hip, knee, ankle] clinical degrees) every 5 ms (`record`).
    pub samples: Vec<(f64, [[f64; 3]; 2])>,
    /// (time, right foot's vertical force, N) after every engine step (`advance`).
    pub right_grf: Vec<(f64, f64)>,
    /// The applied torques in 10 ms bins, with each step's peak (`advance`).
    pub torque_trace: crate::sim::torque::TorqueTrace,
    pub limit_excursion: LimitExcursion,
    /// Steps taken at the strike settings' dt (`advance`).
    pub fine_ticks: u64,
    /// Completed, or the fall (the fall check, `advance`).
    pub status: Status,
    log: Option<WalkLog>,
    strikes_file: Option<StrikesFile>,
    /// Each leg's struck foot, watched for later contacts (`watch_contacts`, `accept_strike`).
    watches: [Option<ContactWatch>; 2],
    /// Every later impact whose window has closed, and those not analysed (`watch_contacts`).
    pub second_impacts: Vec<StrikeRecord>,
    pub unanalysed: Unanalysed,
    second_file: Option<StrikesFile>,
    /// Whether struck feet are watched for later contacts (`walk`: yes).
    detect_later: bool,
    /// Whether the controller's target speed is still on the start's ramp.
    ramping: bool,
}

impl WalkData {
    /// The body at the start posture, moving at the walk's speed, and the controller at the
    /// gait's start; the output folder (when given) with an empty `strikes.jsonl`.
    fn new(o: &WalkOptions, out: Option<&Path>) -> Result<WalkData> {
        let surface_speed = belt_speed(o.surface, o.speed_m_per_s);
        let spec = SurfaceSpec {
            kind: o.surface,
            belt_speed_m_per_s: surface_speed,
            restitution: o.restitution,
            friction: o.friction,
        };
        let mut world = World::new(&o.model, &o.start, Side::Right, &spec, &o.engine())?;
        let start_speed = o.start_speed();
        world.set_generalized_velocity(&start_velocity(&world, start_speed)?)?;
        let (com0, _) = centre_of_mass(&world);
        let hip = world.point_world(SegmentId::Thigh(Side::Right), Vector2::zeros());
        // The position hold is for a treadmill deck only.
        let hold_x = (o.surface != Surface::Ground).then_some(com0.x);
        let gait = o.walked_gait()?;
        let mut controller = Controller::new(&o.walked_gait_at(start_speed)?, start_speed, hold_x);
        controller.set_phase(0, 0.0, LegMode::Stance);
        let (log, files) = match out {
            Some(dir) => output_files(dir, o.mcap)?,
            None => (None, None),
        };
        let (strikes_file, second_file) = files.unzip();
        let dt = o.step.dt_s;
        let every = |period_s: f64| ((period_s / dt).round() as u64).max(1);
        let reference = Reference::load(Path::new(REFERENCE_FILE))?;
        Ok(WalkData {
            reference,
            state: body_state(&world),
            world,
            controller,
            dt,
            surface_speed,
            com0_x: com0.x,
            start_hip_height_m: hip.y,
            sample_every: every(0.005),
            trace_every: every(0.02),
            last_ticks: None,
            sample_due: false,
            trace_due: false,
            stalled_s: 0.0,
            window: None,
            previous: None,
            before: None,
            forks: None,
            strikes: Vec::new(),
            strike_times: [Vec::new(), Vec::new()],
            near: false,
            coarse_step: None,
            com_track: Vec::new(),
            surface_x_m: 0.0,
            surface_travel_m: 0.0,
            samples: Vec::new(),
            // Grown as the walk goes: nothing reserved in proportion to the duration asked.
            right_grf: Vec::new(),
            torque_trace: crate::sim::torque::TorqueTrace::new(&gait.torque_limits),
            limit_excursion: LimitExcursion::default(),
            fine_ticks: 0,
            status: Status::Completed,
            log,
            strikes_file,
            watches: [None, None],
            second_impacts: Vec::new(),
            unanalysed: Unanalysed::default(),
            second_file,
            detect_later: true,
            ramping: o.start_ramp_s() > 0.0,
        })
    }

    /// Reads the body after the last step: the controller's state with each foot's touchdown
    /// (loaded in the last step), and whether a sample or trace period ended.
    fn sense(&mut self) {
        let ticks = self.world.ticks();
        let due = |every: u64| {
            self.last_ticks
                .is_none_or(|last| ticks / every > last / every)
        };
        (self.sample_due, self.trace_due) = (due(self.sample_every), due(self.trace_every));
        self.last_ticks = Some(ticks);
        self.state = body_state(&self.world);
        for (leg, side) in SIDES.into_iter().enumerate() {
            self.state.legs[leg].touchdown = foot_normal_impulse(&self.world, side) > 0.0;
        }
    }

    /// Adds the last step to the open impact window; closes it when it has its steps.
    fn close_window(&mut self, o: &WalkOptions) -> Result<()> {
        if let Some(window) = self.window.as_mut() {
            window.add_step(&self.world);
            if window.steps >= o.window_steps {
                self.finish_strike(o)?;
            }
        }
        Ok(())
    }

    /// A struck foot that lands again after a step without load (`sim::second`): the landing
    /// is stepped again at the strike settings in a fork of the world before the walk's step
    /// ([`landing_at_strike_settings`]; the walk itself is not changed) and analysed there like
    /// a strike, its record written to `second_impacts.jsonl`. A watch ends after its longest
    /// delay or when its leg leaves stance.
    fn watch_contacts(&mut self, o: &WalkOptions) -> Result<()> {
        for (leg, side) in SIDES.into_iter().enumerate() {
            let Some(watch) = self.watches[leg].as_mut() else {
                continue;
            };
            if watch.expired(self.world.time_s()) || self.controller.mode(leg) != LegMode::Stance {
                self.watches[leg] = None;
                continue;
            }
            let Some(impact) = watch.step(self.state.legs[leg].touchdown) else {
                continue;
            };
            let first = watch.first_index;
            let u = &mut self.unanalysed;
            let Some(before) = self.before.as_ref() else {
                u.no_fork += 1;
                continue;
            };
            let step_s = self.world.last_step_s();
            let Some((pre, fork, mut world)) = landing_at_strike_settings(before, leg, step_s, o)
            else {
                u.not_landed += 1;
                continue;
            };
            if is_flutter(pre.heel_velocity.y) {
                let heel = world.contact_impulse(side, FootPoint::Heel).on_body.norm();
                u.flutters += 1;
                u.flutter_heel_impulse_max_n_s = u.flutter_heel_impulse_max_n_s.max(heel);
                continue;
            }
            if step_s > 1.5 * o.step.dt_s {
                u.restepped += 1;
            }
            let mut window = ImpactWindow::open(first, &pre, &world, Some(&fork), o.window_steps)
                .later(impact, first);
            while window.steps < o.window_steps {
                StepKind::Regular.take(&mut world);
                window.add_step(&world);
            }
            let mut record = window.close(&world, o);
            record.walk_step_s = Some(step_s);
            if let Some(watch) = self.watches[leg].as_mut() {
                watch.count();
            }
            if let Some(file) = self.second_file.as_mut() {
                file.write(&record)?;
            }
            self.second_impacts.push(record);
        }
        Ok(())
    }

    /// The open window's strike, complete: logged on `/impacts`, written to `strikes.jsonl`.
    fn finish_strike(&mut self, o: &WalkOptions) -> Result<()> {
        let Some(window) = self.window.take() else {
            return Ok(());
        };
        let record = window.close(&self.world, o);
        if let Some(log) = self.log.as_mut() {
            let window_s = self.world.time_s() - record.time_s;
            let message = impact_message(&self.world, &record, window_s, o.restitution, o.friction);
            log.impact(&message)?;
        }
        if let Some(file) = self.strikes_file.as_mut() {
            file.write(&record)?;
        }
        self.strikes.push(record);
        Ok(())
    }

    /// A strike the controller takes from the sensed state opens an impact window on the
    /// pre-impact state before the last step (unless a window is still open).
    fn accept_strike(&mut self, o: &WalkOptions) -> Result<()> {
        let Some(strike) = self.controller.update(&self.state) else {
            return Ok(());
        };
        self.strike_times[strike.leg].push(strike.time);
        if self.ramping {
            let speed = o.target_speed_at(strike.time);
            self.controller.retarget(&o.walked_gait_at(speed)?, speed);
            self.ramping = speed != o.speed_m_per_s;
        }
        if let (Some(pre), None) = (&self.previous, &self.window) {
            if let (Some(forks), Some((before, first))) = (self.forks.as_mut(), &self.before) {
                forks.push(StrikeFork {
                    index: self.strikes.len(),
                    before: before.fork(),
                    first: *first,
                    front: pre[strike.leg].front,
                });
            }
            let index = self.strikes.len();
            if self.detect_later {
                self.watches[strike.leg] = Some(ContactWatch::new(index, pre[strike.leg].time_s));
            }
            let window = ImpactWindow::open(
                index,
                &pre[strike.leg],
                &self.world,
                self.before.as_ref(),
                o.window_steps,
            );
            let full = window.steps >= o.window_steps;
            self.window = Some(window);
            if full {
                self.finish_strike(o)?;
            }
        }
        Ok(())
    }

    /// How long both feet have been down; the 5 ms COM and joint-angle samples.
    fn record(&mut self) {
        let world = &self.world;
        let both_down = SIDES.iter().all(|&s| foot_normal_impulse(world, s) > 0.0);
        self.stalled_s = if both_down {
            self.stalled_s + world.last_step_s()
        } else {
            0.0
        };
        self.surface_x_m += world.surface_velocity().x * world.last_step_s();
        if self.sample_due {
            let state = &self.state;
            let (com, _) = centre_of_mass(world);
            self.com_track.push((state.time, com.x));
            self.surface_travel_m = self.surface_x_m;
            let legs = [0, 1].map(|l| {
                let s = &state.legs[l];
                [
                    s.hip.to_degrees(),
                    -s.knee.to_degrees(),
                    s.ankle.to_degrees(),
                ]
            });
            self.samples.push((state.time, legs));
        }
    }

    /// Whether the body has fallen (the status says how).
    fn fell(&mut self) -> bool {
        let Some(cause) = fall_cause(&self.world, self.stalled_s, self.start_hip_height_m) else {
            return false;
        };
        self.status = Status::Fell {
            time_s: self.world.time_s(),
            cause,
        };
        true
    }

    /// The coming step: coarse (`coarse_step` Some) or at the strike settings. A step is at the
    /// strike settings while a foot the controller would take as striking after it is about to
    /// touch down (`touchdown_near`), through an impact window, off the coarse grid and at the
    /// end.
    fn choose_step(&mut self, o: &WalkOptions) {
        let world = &self.world;
        // A strike needs an unloaded foot near the surface; only then are the touchdown
        // prediction and the pre-impact momenta needed.
        // (A height check only: it runs every step, `touchdown_near` would add a Jacobian.)
        self.near = SIDES.into_iter().enumerate().any(|(leg, side)| {
            !self.state.legs[leg].touchdown
                && FootPoint::ALL
                    .iter()
                    .any(|&p| world.contact_sphere_lowest_point(side, p).y < NEAR_SURFACE_M)
        });
        self.coarse_step = o.step.coarse.and_then(|c| {
            let c = match o.step.warm_up {
                Some(w) if world.time_s() < w.duration_s => w.coarse,
                _ => c,
            };
            let m = u64::from(c.multiple);
            let fine = self.window.is_some()
                || !world.ticks().is_multiple_of(m)
                || world.time_s() + (m as f64 + 0.5) * self.dt > o.duration_s
                || touchdown_near(
                    world,
                    &self.may_strike(m),
                    m as f64 * self.dt,
                    o.step.touchdown_margin_m,
                );
            (!fine).then_some(c)
        });
    }

    /// The feet whose touchdown after a coarse step of `m` × dt the controller would take as a
    /// strike.
    fn may_strike(&self, m: u64) -> Vec<Side> {
        let last = self
            .strike_times
            .iter()
            .flatten()
            .fold(0.0_f64, |a, &b| a.max(b));
        let soon =
            self.world.time_s() + 2.0 * m as f64 * self.dt >= last + self.controller.min_swing_s();
        (0..2)
            .filter(|&l| soon && self.controller.mode(l) == LegMode::Swing)
            .map(|l| SIDES[l])
            .collect()
    }

    /// The controller's torques and dampers into the engine, and the chosen step's settings.
    fn actuate(&mut self, o: &WalkOptions) {
        // Implicit knee and ankle dampers only in steps that cannot hold a strike's impact (nor
        // lie in an impact window): in an impact step they would act on the impact, as a
        // joint-space inertia of dt·kd, which the closed form does not have. Strikes are struck
        // in steps at the strike settings, so a coarse step keeps its dampers even with a foot
        // near the surface (a lifting trailing foot: with its dampers explicit there, 1.5 ms
        // steps fell within 1 s, docs/benchmarks.md).
        self.controller.set_implicit_damping(
            o.step.implicit_damping
                && self.window.is_none()
                && !(self.near && self.coarse_step.is_none()),
        );
        let torques = self.controller.torques(&self.state);
        if o.trace && self.trace_due {
            eprintln!(
                "{}",
                trace_line(&self.world, &self.controller, &self.state, &torques)
            );
        }
        let world = &mut self.world;
        for (leg, side) in SIDES.into_iter().enumerate() {
            world.set_joint_torque(SegmentId::Thigh(side), torques.legs[leg][0]);
            world.set_joint_torque(SegmentId::Shank(side), torques.legs[leg][1]);
            world.set_joint_torque(SegmentId::Foot(side), torques.legs[leg][2]);
            world.set_joint_damping(SegmentId::Shank(side), torques.damping[leg][1]);
            world.set_joint_damping(SegmentId::Foot(side), torques.damping[leg][2]);
        }
        if o.step.coarse.is_some() {
            match self.coarse_step {
                Some(c) => world.set_stepping(c.multiple, c.substeps, c.relax_iterations),
                None => world.set_stepping(1, o.step.substeps, o.step.relax_iterations),
            }
        }
    }

    /// Steps the engine: a short lead step first when a heel is to be struck in an aligned
    /// impact step, the pre-impact state, then the step; records every step taken.
    fn advance(&mut self, o: &WalkOptions) -> Result<()> {
        let impact_step = o.step.align_impacts && self.near && self.lead_step()?;
        self.previous = Some(self.pre_impact());
        let kind = if impact_step {
            StepKind::Impact(IMPACT_STEP_FRACTION * self.dt)
        } else {
            if self.world.step_s() == self.dt {
                self.fine_ticks += 1;
            }
            StepKind::Regular
        };
        // Only a step with a foot near the surface can hold a strike.
        self.before = self.near.then(|| (self.world.fork(), kind));
        kind.take(&mut self.world);
        self.record_step()
    }

    /// Event location: a heel that would touch within the coming step is first brought to the
    /// surface by a short lead step, then struck in a short impact step that begins with the
    /// contact (see `heel_touch_fraction` and docs/engine.md). Whether the next step is that
    /// impact step.
    fn lead_step(&mut self) -> Result<bool> {
        let next = self.world.step_s();
        let touch = SIDES
            .into_iter()
            .enumerate()
            .filter(|&(leg, _)| !self.state.legs[leg].touchdown)
            .filter_map(|(_, side)| heel_touch_fraction(&self.world, side, next))
            .fold(None, |a: Option<f64>, f| Some(a.map_or(f, |a| a.min(f))));
        let Some(f) = touch else {
            return Ok(false);
        };
        let lead = f * next - ALIGNED_FRACTION * IMPACT_STEP_FRACTION * self.dt;
        if lead > 0.0 {
            self.world.step_short(lead);
            self.record_step()?;
        }
        Ok(true)
    }

    /// The state before the coming step with each leg as the striking one (segment momenta only
    /// with a foot near the surface: no strike can follow otherwise).
    fn pre_impact(&self) -> [PreImpact; 2] {
        pre_impact_of(&self.world, self.near)
    }

    /// After every engine step: the right foot's vertical force sample, the torque and
    /// limit-excursion peaks and the log.
    fn record_step(&mut self) -> Result<()> {
        let world = &self.world;
        self.right_grf.push((
            world.time_s(),
            foot_normal_impulse(world, Side::Right) / world.last_step_s(),
        ));
        self.torque_trace.add(world, world.last_step_s());
        self.limit_excursion.add(world);
        if let Some(log) = self.log.as_mut() {
            log.after_step(world)?;
        }
        Ok(())
    }

    /// Whether the last step diverged (the status says so).
    fn diverged(&mut self) -> bool {
        if self
            .world
            .generalized_velocity()
            .iter()
            .all(|v| v.is_finite())
        {
            return false;
        }
        self.status = Status::Fell {
            time_s: self.world.time_s(),
            cause: "the simulation diverged".into(),
        };
        true
    }
}

/// The `--trace` line: leg modes, trunk pitch, COM, joint angles (clinical degrees),
/// torques (N·m) and foot loads (N).
fn trace_line(
    world: &World,
    controller: &Controller,
    state: &BodyState,
    torques: &JointTorques,
) -> String {
    let (com, comv) = centre_of_mass(world);
    let [r, l] = &state.legs;
    format!(
        "t {:.3} modes {:?}/{:?} trunk {:.1} com ({:.2},{:.2}) v {:.2} R[h {:.0} k {:.0} a {:.0}] L[h {:.0} k {:.0} a {:.0}] tau R{:?} L{:?} load {:.0}/{:.0}",
        state.time,
        controller.mode(0),
        controller.mode(1),
        -state.trunk_angle.to_degrees(),
        com.x,
        com.y,
        comv.x,
        r.hip.to_degrees(),
        -r.knee.to_degrees(),
        r.ankle.to_degrees(),
        l.hip.to_degrees(),
        -l.knee.to_degrees(),
        l.ankle.to_degrees(),
        torques.legs[0].map(|t| t.round()),
        torques.legs[1].map(|t| t.round()),
        r.load_n,
        l.load_n,
    )
}

/// Runs a walk; writes `strikes.jsonl` (as strikes complete) and `run.json` into `out` when
/// given.
pub fn walk(o: &WalkOptions, out: Option<&Path>) -> Result<WalkOutcome> {
    run(o, out, false, true).map(|(outcome, _)| outcome)
}

/// Runs a walk as [`walk`] without watching for later contacts (`sim::second`): the walk as it
/// was before they were detected, for comparison.
pub fn walk_first_impacts_only(o: &WalkOptions, out: Option<&Path>) -> Result<WalkOutcome> {
    run(o, out, false, false).map(|(outcome, _)| outcome)
}

/// Runs a walk as [`walk`] (no files) and keeps, for every strike, the world before its impact
/// step: the impulsive part can be measured again from it over any window.
pub fn walk_forks(o: &WalkOptions) -> Result<(WalkOutcome, Vec<StrikeFork>)> {
    run(o, None, true, true)
}

fn run(
    o: &WalkOptions,
    out: Option<&Path>,
    keep_forks: bool,
    detect_later: bool,
) -> Result<(WalkOutcome, Vec<StrikeFork>)> {
    let mut d = WalkData::new(o, out)?;
    d.detect_later = detect_later;
    if keep_forks {
        d.forks = Some(Vec::new());
    }
    // Short lead and impact steps move the clock off the dt grid: run until the duration.
    while d.world.time_s() < o.duration_s - 0.5 * d.dt {
        d.sense();
        d.close_window(o)?;
        d.watch_contacts(o)?;
        d.accept_strike(o)?;
        d.record();
        if d.fell() {
            break;
        }
        d.choose_step(o);
        d.actuate(o);
        d.advance(o)?;
        if d.diverged() {
            break;
        }
    }
    // A window the run's end cut short.
    d.finish_strike(o)?;
    let summary = RunSummary::of(&d, o);
    if let Some(dir) = out {
        let run = dir.join("run.json");
        let text = serde_json::to_string_pretty(&summary).expect("summary serialises");
        std::fs::write(&run, text).map_err(|source| Error::Write { file: run, source })?;
    }
    if let Some(log) = d.log.take() {
        log.finish()?;
    }
    let outcome = WalkOutcome {
        summary,
        strikes: d.strikes,
        second_impacts: d.second_impacts,
        limit_excursion_rad: d.limit_excursion,
    };
    Ok((outcome, d.forks.unwrap_or_default()))
}
