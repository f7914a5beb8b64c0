//! A walk: the controller drives the engine body for a set time on a surface; every heel strike is
//! analysed as it happens; the run ends completed or fallen.

use super::log::{PendingImpact, WalkLog, segment_momenta};
use super::state::{
    SIDES, body_state, centre_of_mass, foot_normal_impulse, foot_point_velocity, posture_of,
};
use super::strike::{PreImpact, StrikeRecord, analyse_strike};
use crate::engine::{EngineSettings, FootPoint, SegmentId, SurfaceSpec, World};
use crate::error::{Error, Result};
use crate::gait::{Controller, Gait, LegMode};
use crate::impulse::Law;
use crate::model::Model;
use crate::posture::{Posture, Side};
use crate::realism::{Agreement, Reference, agreement, normalise};
use crate::scenario::Surface;
use nalgebra::{DMatrix, DVector, Vector2};
use serde::Serialize;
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
    /// Longer, cheaper steps away from heel strikes; `None`: every step at `engine`.
    pub coarse: Option<Coarse>,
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
    pub cadence_steps_per_min: f64,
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
    /// Share of the simulated time stepped at the engine's own settings (1 without `coarse`).
    pub fine_time_fraction: f64,
    pub window_steps: usize,
}

/// The result of a walk.
#[derive(Debug, Clone)]
pub struct WalkOutcome {
    pub summary: RunSummary,
    pub strikes: Vec<StrikeRecord>,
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
fn support_impulse(world: &World, side: Side) -> Vector2<f64> {
    FootPoint::ALL
        .iter()
        .map(|&p| world.contact_impulse(side, p).on_body)
        .sum()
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
    let mut pending: Option<(usize, Vector2<f64>, Vector2<f64>, usize)> = None;
    let mut previous: Option<[PreImpact; 2]> = None;
    // Segment momenta at `previous` and the strike whose `/impacts` message is pending (logs only).
    let mut momenta = [Vector2::zeros(); 7];
    let mut impact: Option<PendingImpact> = None;
    let mut status = Status::Completed;
    let mut stalled_s = 0.0;
    let mut samples: Vec<(f64, [[f64; 3]; 2])> = Vec::new();
    let mut strike_times: [Vec<f64>; 2] = [Vec::new(), Vec::new()];
    let mut com_track: Vec<(f64, f64)> = Vec::new();
    let mut right_grf: Vec<(f64, f64)> = Vec::with_capacity(steps as usize);
    let mut log = match out {
        Some(dir) if o.mcap => {
            std::fs::create_dir_all(dir).map_err(|source| Error::Write {
                file: dir.to_path_buf(),
                source,
            })?;
            Some(WalkLog::create(dir, dt)?)
        }
        _ => None,
    };
    let sample_every = ((0.005 / dt).round() as u64).max(1);
    let trace_every = ((0.02 / dt).round() as u64).max(1);
    // A period of `every` ticks ended in the last step.
    let mut last_ticks = 0u64;
    let mut first = true;

    while world.ticks() < steps {
        let ticks = world.ticks();
        let due = |every: u64| first || ticks / every > last_ticks / every;
        let (sample_due, trace_due) = (due(sample_every), due(trace_every));
        first = false;
        last_ticks = ticks;
        let mut state = body_state(&world);
        for (leg, side) in SIDES.into_iter().enumerate() {
            state.legs[leg].touchdown = foot_normal_impulse(&world, side) > 0.0;
        }
        if let Some((index, total, support, n)) = pending.as_mut() {
            let front = strikes[*index].foot;
            *total += world.contact_impulse(front, FootPoint::Heel).on_body;
            *support += support_impulse(&world, front.other());
            *n += 1;
            if *n >= o.window_steps {
                let (index, total, n) = (*index, *total, *n);
                strikes[index].engine_support_impulse = [support.x, support.y];
                strikes[index].finish(total, n);
                pending = None;
                log_impact(&mut log, &mut impact, &world, &strikes[index], o)?;
            }
        }
        if let Some(strike) = controller.update(&state) {
            let side = SIDES[strike.leg];
            strike_times[strike.leg].push(strike.time);
            if let (Some(pre), None) = (previous, pending) {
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
                if log.is_some() {
                    impact = Some(PendingImpact::new(
                        &world,
                        &pre[strike.leg],
                        o.restitution,
                        o.friction,
                        momenta,
                    ));
                }
                let heel = world.contact_impulse(side, FootPoint::Heel).normal > 0.0;
                let ball = world.contact_impulse(side, FootPoint::Ball).normal > 0.0;
                strikes[index].first_contact = match (heel, ball) {
                    (true, true) => "both",
                    (true, false) => "heel",
                    _ => "ball",
                }
                .into();
                let first = world.contact_impulse(side, FootPoint::Heel).on_body;
                let support = support_impulse(&world, side.other());
                if o.window_steps <= 1 {
                    strikes[index].engine_support_impulse = [support.x, support.y];
                    strikes[index].finish(first, 1);
                    log_impact(&mut log, &mut impact, &world, &strikes[index], o)?;
                } else {
                    pending = Some((index, first, support, 1));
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
        }
        if log.is_some() {
            momenta = segment_momenta(&world);
        }
        previous = Some(SIDES.map(|front| {
            let support = front.other();
            PreImpact {
                time_s: world.time_s(),
                front,
                posture: posture_of(&world, front),
                heel_velocity: foot_point_velocity(&world, front, FootPoint::Heel),
                support_heel_loaded: world.contact_impulse(support, FootPoint::Heel).normal > 0.0,
                support_ball_loaded: world.contact_impulse(support, FootPoint::Ball).normal > 0.0,
            }
        }));
        if let Some(c) = o.coarse {
            let m = u64::from(c.multiple);
            // The feet whose touchdown after this coarse step the controller would take as a strike.
            let feet: Vec<Side> = match o.gait.states {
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
                || ticks + m > steps
                || touchdown_near(&world, &feet, NEAR_SURFACE_M);
            if fine {
                world.set_stepping(1, o.engine.substeps, o.engine.relax_iterations);
            } else {
                world.set_stepping(c.multiple, c.substeps, c.relax_iterations);
            }
        }
        if world.step_s() == dt {
            fine_ticks += 1;
        }
        world.step();
        right_grf.push((
            world.time_s(),
            foot_normal_impulse(&world, Side::Right) / world.last_step_s(),
        ));
        if let Some(log) = log.as_mut() {
            log.after_step(&world)?;
        }
        if !world.generalized_velocity().iter().all(|v| v.is_finite()) {
            status = Status::Fell {
                time_s: world.time_s(),
                cause: "the simulation diverged".into(),
            };
            break;
        }
    }
    if let Some((index, total, support, n)) = pending {
        strikes[index].engine_support_impulse = [support.x, support.y];
        strikes[index].finish(total, n);
        log_impact(&mut log, &mut impact, &world, &strikes[index], o)?;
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
        .filter(|s| s.engine_law_error <= 0.02)
        .count();
    let summary = RunSummary {
        status,
        simulated_s,
        mean_speed_m_per_s: mean_speed,
        drift_m: drift,
        strikes: strikes.len(),
        strikes_within_2_percent: within,
        cadence_steps_per_min: cadence,
        realism,
        vertical_grf: grf_shape(&right_grf, &strike_times, o.model.total_mass() * 9.81),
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
    Ok(WalkOutcome { summary, strikes })
}

/// Writes the `/impacts` message of a strike whose window has just ended in `world`.
fn log_impact(
    log: &mut Option<WalkLog>,
    impact: &mut Option<PendingImpact>,
    world: &World,
    record: &StrikeRecord,
    o: &WalkOptions,
) -> Result<()> {
    if let (Some(log), Some(pending)) = (log.as_mut(), impact.take()) {
        let window_s = world.time_s() - record.time_s;
        log.impact(&pending.message(world, record, window_s, o.restitution, o.friction))?;
    }
    Ok(())
}

/// Right-leg joint angles over the run's right-heel cycles against Winter's reference.
fn realism(samples: &[(f64, [[f64; 3]; 2])], right_strikes: &[f64]) -> Option<Realism> {
    let reference = Reference::load(Path::new("gaits/reference/winter_normal_gait.csv")).ok()?;
    let times: Vec<f64> = samples.iter().map(|s| s.0).collect();
    let cycles = right_strikes.windows(2).count();
    let mut joints = std::collections::BTreeMap::new();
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
    }
    Some(Realism { cycles, joints })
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
    if let Some(g) = &s.vertical_grf {
        out += &format!(
            "  vertical GRF (right stances): first peak {:.2} BW, valley {:.2}, second peak {:.2}; \
             {} of {} two-humped\n",
            g.first_peak_bw, g.valley_bw, g.second_peak_bw, g.two_humped, g.stances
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

/// The shape of the vertical ground reaction force over a stance, mean over stances, body weights.
#[derive(Debug, Clone, Serialize)]
pub struct GrfShape {
    pub stances: usize,
    /// Largest force in the first half of the loaded stance (the impact transient, the first
    /// 20 ms after the strike, excluded), BW.
    pub first_peak_bw: f64,
    /// Smallest force between the two peaks, BW.
    pub valley_bw: f64,
    /// Largest force in the second half, BW.
    pub second_peak_bw: f64,
    /// Stances whose valley lies below both peaks (the two humps of walking).
    pub two_humped: usize,
}

/// Summarises the right foot's vertical force over each stance that begins at a right strike,
/// leaving out the impact transients (20 ms after every strike of either foot).
fn grf_shape(trace: &[(f64, f64)], strikes: &[Vec<f64>; 2], weight_n: f64) -> Option<GrfShape> {
    const TRANSIENT_S: f64 = 0.02;
    let in_transient = |t: f64| {
        strikes
            .iter()
            .flatten()
            .any(|&s| t >= s && t < s + TRANSIENT_S)
    };
    let smooth: Vec<(f64, f64)> = trace
        .iter()
        .map(|&(t, f)| (t, if in_transient(t) { f64::NAN } else { f }))
        .collect();
    let trace = &smooth[..];
    let mut shapes = Vec::new();
    for &t0 in &strikes[0] {
        let start = trace.partition_point(|(t, _)| *t < t0 + TRANSIENT_S);
        let end = trace[start..]
            .iter()
            .position(|(_, f)| *f <= 0.0)
            .map(|n| start + n)?;
        if end < start + 20 {
            continue;
        }
        let stance = &trace[start..end];
        let mid = stance.len() / 2;
        let max_at = |part: &[(f64, f64)]| {
            part.iter()
                .enumerate()
                .filter(|(_, p)| p.1.is_finite())
                .max_by(|a, b| a.1.1.total_cmp(&b.1.1))
                .map(|(i, p)| (i, p.1))
        };
        let (i1, p1) = max_at(&stance[..mid])?;
        let (i2, p2) = max_at(&stance[mid..])?;
        let valley = stance[i1..=mid + i2]
            .iter()
            .map(|p| p.1)
            .filter(|f| f.is_finite())
            .fold(f64::INFINITY, f64::min);
        shapes.push((p1 / weight_n, valley / weight_n, p2 / weight_n));
    }
    if shapes.is_empty() {
        return None;
    }
    let n = shapes.len() as f64;
    Some(GrfShape {
        stances: shapes.len(),
        first_peak_bw: shapes.iter().map(|s| s.0).sum::<f64>() / n,
        valley_bw: shapes.iter().map(|s| s.1).sum::<f64>() / n,
        second_peak_bw: shapes.iter().map(|s| s.2).sum::<f64>() / n,
        two_humped: shapes
            .iter()
            .filter(|s| s.1 < 0.97 * s.0 && s.1 < 0.97 * s.2)
            .count(),
    })
}
