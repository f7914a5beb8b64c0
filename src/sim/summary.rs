//! A walk's summary (`run.json`) from its finished [`WalkData`], and the terminal report.

use super::second::SecondImpacts;
use super::setup::StepSettings;
use super::state::SIDES;
use super::strike::{AGREEMENT_TOLERANCE, Disagreement, StrikeRecord};
use super::support::{SupportOutcome, UNILATERAL, UNILATERAL_RIGID};
use super::walk::{WalkData, WalkOptions};
use crate::engine::{SegmentId, World};
use crate::impulse::JOINTS;
use crate::impulse::Law;
use crate::posture::{PostureAngle, Side};
use crate::realism::{Agreement, GrfShape, Reference, agreement, grf_shape, normalise};
use crate::scenario::Surface;
use crate::sim::torque::JointValues;
use nalgebra::Vector2;
use serde::Serialize;
use std::collections::BTreeMap;
use std::fmt::Write;

/// Largest excursion past a joint limit per joint kind over a run, at the ends of steps, rad
/// (0: every hip, knee and ankle stayed within its range).
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize)]
pub struct LimitExcursion {
    pub hip: f64,
    pub knee: f64,
    pub ankle: f64,
}

impl LimitExcursion {
    /// Takes in the excursions at the end of the step just taken.
    pub(super) fn add(&mut self, world: &World) {
        let past = world.limit_excursions();
        for side in SIDES {
            self.hip = self.hip.max(past[SegmentId::Thigh(side).index()]);
            self.knee = self.knee.max(past[SegmentId::Shank(side).index()]);
            self.ankle = self.ankle.max(past[SegmentId::Foot(side).index()]);
        }
    }
}

/// How a run ended.
#[derive(Debug, Clone, PartialEq, Serialize)]
#[serde(rename_all = "snake_case", tag = "status")]
pub enum Status {
    Completed,
    /// `fall_time_s`: simulated time of the fall, s.
    Fell {
        #[serde(rename = "fall_time_s")]
        time_s: f64,
        cause: String,
    },
}

/// Joint-angle agreement with Winter's normal gait over the run's cycles.
#[derive(Debug, Clone, Serialize)]
pub struct Realism {
    pub cycles: usize,
    /// Per joint (`hip`, `knee`, `ankle`), RMS difference in degrees and correlation.
    pub joints: BTreeMap<String, Agreement>,
    /// Per joint, the simulated mean curve at 0, 2, …, 100 % of the cycle, clinical degrees.
    #[serde(rename = "curves_deg")]
    pub curves: BTreeMap<String, Vec<f64>>,
}

/// `run.json`.
#[derive(Debug, Clone, Serialize)]
pub struct RunSummary {
    #[serde(flatten)]
    pub status: Status,
    pub simulated_s: f64,
    /// Mean COM speed along x relative to the surface (to a belt at its set speed) over the
    /// second half of the run, m/s.
    #[serde(rename = "mean_com_speed_relative_m_per_s")]
    pub mean_speed_m_per_s: f64,
    /// COM x displacement from the start, world frame, m: on the ground the distance walked; on
    /// a treadmill (whose deck is fixed in the world) the drift from the start position.
    pub com_displacement_world_m: f64,
    /// COM x displacement from the start relative to the surface material, m: the distance
    /// walked on it (on the ground the same as the world one; on a belt, along the belt).
    pub com_displacement_relative_m: f64,
    pub strikes: usize,
    /// Strikes whose heel impulse is within 2 % of the `engine` law.
    pub strikes_within_2_percent: usize,
    /// The other strikes, each with its cause.
    pub strikes_outside_2_percent: Vec<Disagreement>,
    /// Median over heel strikes of |engine − `engine` law| / |`engine` law| of the internal
    /// impulse, per site, a fraction.
    #[serde(rename = "internal_error_median_fraction")]
    pub internal_error_median: BTreeMap<String, f64>,
    /// Share of heel strikes whose internal impulse is within [`SITE_AGREEMENT_TOLERANCE`] of the
    /// `engine` law, per site, a fraction.
    #[serde(rename = "internal_within_5_percent_fraction")]
    pub internal_within_5_percent: BTreeMap<String, f64>,
    /// Steps per minute over the settled strikes (both legs, first to last settled strike);
    /// NaN (`null`) with fewer than two.
    pub cadence_steps_per_min: f64,
    /// The start-up rule, and the settled strikes' statistics per side.
    pub settled: Settled,
    /// Largest |torque| applied at any hip, knee and ankle over the run (explicit torque plus
    /// any implicit damper's), N·m: within the gait's limits unless a damper added to them.
    pub peak_joint_torque_n_m: JointValues,
    /// The applied torques after the start-up (from the first settled strike): 10 ms-mean and
    /// raw peaks and the time on the clamps (`sim::torque`); absent without settled strikes.
    pub settled_torque: Option<crate::sim::torque::SettledTorque>,
    /// Over the right-heel cycles that begin at a settled strike.
    pub realism: Option<Realism>,
    /// Vertical ground reaction under the right foot over its stances that begin at a settled
    /// strike, in body weights.
    pub vertical_grf: Option<GrfShape>,
    pub settings: RunSettings,
    /// The strikes' later impacts: the foot landing again after the heel strike.
    pub second_impacts: SecondImpacts,
    /// The settled heel strikes against the pinned `engine` law and the walking laws
    /// `unilateral` and `unilateral_rigid`, every site.
    pub settled_cross_check: SettledCrossCheck,
}

/// The settings echoed into `run.json`.
#[derive(Debug, Clone, Serialize)]
pub struct RunSettings {
    pub model: String,
    /// The body's mass, kg.
    pub body_mass_kg: f64,
    pub gait: String,
    pub surface: Surface,
    pub speed_m_per_s: f64,
    pub duration_s: f64,
    pub restitution: f64,
    pub friction: f64,
    /// The walk's step settings, their fields inline (see [`StepSettings`]).
    #[serde(flatten)]
    pub step: StepSettings,
    /// Share of the simulated time stepped at the engine's own settings (1 without `coarse`).
    pub fine_time_fraction: f64,
    pub window_steps: usize,
    /// The factors the gait's gains and clamps were scaled by for this body (a gait with
    /// `[body]` on another body), else absent.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub body_scale: Option<crate::gait::BodyScale>,
    /// The speed the body started moving at, m/s: `speed_m_per_s`, or the nearer end of the
    /// gait's `[start]` band ([`crate::gait::Start`]).
    pub start_speed_m_per_s: f64,
    /// Time over which the controller's target went from the start speed to `speed_m_per_s`,
    /// s (0 when the walk started at its speed).
    pub start_ramp_s: f64,
}

impl RunSummary {
    /// The summary of a finished walk.
    pub(super) fn of(d: &WalkData, o: &WalkOptions) -> RunSummary {
        let simulated_s = d.world.time_s();
        let half = simulated_s / 2.0;
        let second_half: Vec<&(f64, f64)> =
            d.com_track.iter().filter(|(t, _)| *t >= half).collect();
        let mean_speed = match (second_half.first(), second_half.last()) {
            (Some(a), Some(b)) if b.0 > a.0 => (b.1 - a.1) / (b.0 - a.0) - d.surface_speed,
            _ => f64::NAN,
        };
        let world = d.com_track.last().map(|(_, x)| x - d.com0_x).unwrap_or(0.0);
        let strikes = &d.strikes;
        let samples: Vec<StrikeSample> = strikes.iter().map(StrikeSample::of).collect();
        let settled = Settled::of(&samples, StartUp::DEFAULT);
        // The controller's accepted strike times come one step after the pre-impact state of
        // the same strike: every one from the first settled record's time on is settled.
        let from = settled.settled_from_s.unwrap_or(f64::INFINITY);
        let settled_torque = settled
            .settled_from_s
            .and_then(|from| d.torque_trace.settled(from));
        let after =
            |times: &[f64]| -> Vec<f64> { times.iter().copied().filter(|&t| t >= from).collect() };
        let right = after(&d.strike_times[0]);
        let mut all: Vec<f64> = d.strike_times.iter().flat_map(|t| after(t)).collect();
        all.sort_by(f64::total_cmp);
        let weight = o.model.total_mass() * crate::engine::settings::GRAVITY_M_PER_S2;
        RunSummary {
            status: d.status.clone(),
            simulated_s,
            mean_speed_m_per_s: mean_speed,
            com_displacement_world_m: world,
            com_displacement_relative_m: world - d.surface_travel_m,
            strikes: strikes.len(),
            strikes_within_2_percent: strikes
                .iter()
                .filter(|s| s.engine_law_error <= AGREEMENT_TOLERANCE)
                .count(),
            strikes_outside_2_percent: strikes
                .iter()
                .filter_map(|s| s.disagreement(o.friction))
                .collect(),
            internal_error_median: internal_error_median(strikes),
            internal_within_5_percent: internal_within(strikes, SITE_AGREEMENT_TOLERANCE),
            cadence_steps_per_min: cadence(&all),
            settled,
            peak_joint_torque_n_m: d.torque_trace.peak(),
            settled_torque,
            realism: realism(&d.reference, &d.samples, &right),
            vertical_grf: grf_shape(&d.right_grf, &right, &all, weight),
            settings: RunSettings::of(d, o),
            second_impacts: SecondImpacts::of(strikes, &d.second_impacts, d.unanalysed, d.dt),
            settled_cross_check: SettledCrossCheck::of(strikes),
        }
    }
}

/// Steps per minute from sorted strike times of both legs, s: 60 × intervals ÷ their span
/// (NaN with fewer than two strikes).
pub fn cadence(sorted_times: &[f64]) -> f64 {
    match (sorted_times.first(), sorted_times.last()) {
        (Some(a), Some(b)) if b > a => 60.0 * (sorted_times.len() - 1) as f64 / (b - a),
        _ => f64::NAN,
    }
}

/// When a walk's start-up ends: strikes before `min_time_s`, and the first `min_strikes`
/// strikes in any case, are start-up; every later strike is settled.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct StartUp {
    /// s.
    pub min_time_s: f64,
    pub min_strikes: usize,
}

impl StartUp {
    /// The rule of every walk summary: the first 4 s and at least the first 4 strikes (two per
    /// leg); from rest the default gait's strikes settle within about 4 s at 0.8–1.6 m/s
    /// (docs/walking.md, "Settled strikes").
    pub const DEFAULT: StartUp = StartUp {
        min_time_s: 4.0,
        min_strikes: 4,
    };

    /// Whether strike number `index` (from 0) at `time_s` is settled.
    pub fn is_settled(&self, index: usize, time_s: f64) -> bool {
        index >= self.min_strikes && time_s >= self.min_time_s
    }
}

/// What the settled statistics need of one strike.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StrikeSample {
    /// Index of the strike in the run (from 0).
    pub index: usize,
    /// Pre-impact time, s.
    pub time_s: f64,
    pub foot: Side,
    /// Whether the heel landed (alone or with the ball).
    pub heel_first: bool,
    /// Magnitude of the engine's heel contact impulse over the impact window, N·s.
    pub heel_impulse_n_s: f64,
    /// Striking heel velocity relative to the surface [forward, vertical], m/s.
    pub heel_velocity_m_per_s: [f64; 2],
    /// Striking knee flexion at contact, degrees.
    pub knee_deg: f64,
}

impl StrikeSample {
    /// The sample of a walk's strike record.
    pub fn of(s: &StrikeRecord) -> StrikeSample {
        StrikeSample {
            index: s.index,
            time_s: s.time_s,
            foot: s.foot,
            heel_first: s.first_contact.is_heel_strike(),
            heel_impulse_n_s: s.engine_heel_impulse_magnitude_n_s(),
            heel_velocity_m_per_s: s.heel_velocity_m_per_s,
            knee_deg: s
                .posture_deg
                .get(PostureAngle::FrontKnee.field())
                .copied()
                .unwrap_or(f64::NAN),
        }
    }
}

/// Medians over one group of settled strikes (NaN, `null` in JSON, for none). Heel impulse,
/// velocity and knee are over the heel-first strikes only.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct SideStats {
    pub strikes: usize,
    pub heel_first: usize,
    pub heel_impulse_median_n_s: f64,
    /// [forward, vertical], relative to the surface, m/s.
    pub heel_velocity_median_m_per_s: [f64; 2],
    /// Knee flexion of the striking leg, degrees.
    pub knee_at_contact_median_deg: f64,
}

/// Left and right median heel impulses further apart than this fraction of their mean are
/// asymmetric (issue 14's 5 %).
pub const ASYMMETRY_LIMIT_FRACTION: f64 = 0.05;

/// The settled strikes' statistics: the start-up excluded, each side apart and both together.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Settled {
    pub start_up: StartUp,
    /// Strikes left out as start-up.
    pub start_up_strikes: usize,
    /// Pre-impact time of the first settled strike, s; `None` when none settled.
    pub settled_from_s: Option<f64>,
    pub both: SideStats,
    pub right: SideStats,
    pub left: SideStats,
    /// |right − left| ÷ their mean, of the median heel impulses, a fraction.
    pub heel_impulse_asymmetry_fraction: f64,
    /// The asymmetry is above [`ASYMMETRY_LIMIT_FRACTION`].
    pub asymmetric: bool,
}

/// The median of the finite values of `v` (NaN for none).
pub(crate) fn median(mut v: Vec<f64>) -> f64 {
    v.retain(|x| x.is_finite());
    if v.is_empty() {
        return f64::NAN;
    }
    v.sort_by(f64::total_cmp);
    let n = v.len();
    if !n.is_multiple_of(2) {
        v[n / 2]
    } else {
        0.5 * (v[n / 2 - 1] + v[n / 2])
    }
}

impl SideStats {
    /// The medians of `strikes`.
    pub fn of(strikes: &[&StrikeSample]) -> SideStats {
        let heel: Vec<&&StrikeSample> = strikes.iter().filter(|s| s.heel_first).collect();
        let m = |f: &dyn Fn(&StrikeSample) -> f64| median(heel.iter().map(|s| f(s)).collect());
        SideStats {
            strikes: strikes.len(),
            heel_first: heel.len(),
            heel_impulse_median_n_s: m(&|s| s.heel_impulse_n_s),
            heel_velocity_median_m_per_s: [
                m(&|s| s.heel_velocity_m_per_s[0]),
                m(&|s| s.heel_velocity_m_per_s[1]),
            ],
            knee_at_contact_median_deg: m(&|s| s.knee_deg),
        }
    }
}

impl Settled {
    /// The statistics of the strikes of `strikes` that `rule` counts as settled.
    pub fn of(strikes: &[StrikeSample], rule: StartUp) -> Settled {
        let settled: Vec<&StrikeSample> = strikes
            .iter()
            .filter(|s| rule.is_settled(s.index, s.time_s))
            .collect();
        let side = |foot: Side| {
            let s: Vec<&StrikeSample> =
                settled.iter().copied().filter(|s| s.foot == foot).collect();
            SideStats::of(&s)
        };
        let (right, left) = (side(Side::Right), side(Side::Left));
        let (r, l) = (right.heel_impulse_median_n_s, left.heel_impulse_median_n_s);
        let asymmetry = (r - l).abs() / (0.5 * (r + l));
        Settled {
            start_up: rule,
            start_up_strikes: strikes.len() - settled.len(),
            settled_from_s: settled.iter().map(|s| s.time_s).reduce(f64::min),
            both: SideStats::of(&settled),
            right,
            left,
            heel_impulse_asymmetry_fraction: asymmetry,
            asymmetric: asymmetry > ASYMMETRY_LIMIT_FRACTION,
        }
    }
}

impl RunSettings {
    fn of(d: &WalkData, o: &WalkOptions) -> RunSettings {
        let simulated_s = d.world.time_s();
        RunSettings {
            model: o.model.name.clone(),
            body_mass_kg: o.model.total_mass(),
            gait: o.gait.description.clone(),
            surface: o.surface,
            speed_m_per_s: o.speed_m_per_s,
            duration_s: o.duration_s,
            restitution: o.restitution,
            friction: o.friction,
            step: o.step,
            fine_time_fraction: if simulated_s > 0.0 {
                d.fine_ticks as f64 * d.dt / simulated_s
            } else {
                1.0
            },
            window_steps: o.window_steps,
            body_scale: o.gait.body_scale(&o.model),
            start_speed_m_per_s: o.start_speed(),
            start_ramp_s: o.start_ramp_s(),
        }
    }
}

/// Median internal-impulse error per site over the strikes the heel began (toe strikes left out).
fn internal_error_median(strikes: &[StrikeRecord]) -> BTreeMap<String, f64> {
    JOINTS
        .iter()
        .filter_map(|&j| {
            let e = site_errors(strikes, j);
            (!e.is_empty()).then(|| (j.to_string(), e[e.len() / 2]))
        })
        .collect()
}

/// How far a site's engine internal impulse may be from the `engine` law and count as agreeing
/// (the per-joint cross-check's criterion), a fraction.
pub const SITE_AGREEMENT_TOLERANCE: f64 = 0.05;

/// The report's lines on the internal impulses against the `engine` law (none without strikes).
fn internal_report(s: &RunSummary) -> String {
    let mut out = String::new();
    if s.internal_error_median.is_empty() {
        return out;
    }
    let sites: Vec<String> = s
        .internal_error_median
        .iter()
        .map(|(j, e)| format!("{j} {:.1} %", 100.0 * e))
        .collect();
    out += &format!(
        "  internal impulses, engine vs law (median): {}\n",
        sites.join(", ")
    );
    let within: Vec<String> = s
        .internal_within_5_percent
        .iter()
        .map(|(j, f)| format!("{j} {:.0} %", 100.0 * f))
        .collect();
    out += &format!(
        "  strikes within 5 % of the law, per site: {}\n",
        within.join(", ")
    );
    out
}

/// The report's lines on the settled strikes against each law: the heel within 2 % and every
/// site within 5 % (share of strikes, median error), and what the support did.
fn settled_cross_check_report(c: &SettledCrossCheck) -> String {
    let mut out = String::new();
    if c.strikes == 0 {
        return out;
    }
    let _ = writeln!(
        out,
        "  settled heel strikes against each law: within 5 % (median error) per site"
    );
    for (name, a) in &c.laws {
        let sites: Vec<String> = JOINTS
            .iter()
            .map(|&j| {
                let within = a.internal_within_5_percent_fraction.get(j).copied();
                let median = a.internal_error_median_fraction.get(j).copied();
                // A law whose impulse at a site vanishes (a lifted support) has no relative error.
                let median = match median.unwrap_or(f64::NAN) {
                    m if m > 10.0 => "> 1000 %".to_string(),
                    m => format!("{:.1} %", 100.0 * m),
                };
                format!("{j} {:.0} % ({median})", 100.0 * within.unwrap_or(f64::NAN))
            })
            .collect();
        let failed = if a.failed > 0 {
            format!(", {} failed", a.failed)
        } else {
            String::new()
        };
        let _ = writeln!(
            out,
            "    {name} ({} strikes{failed}): heel within 2 % {:.0} % ({:.2} %); {}",
            a.strikes,
            100.0 * a.heel_within_2_percent_fraction,
            100.0 * a.heel_error_median_fraction,
            sites.join(", ")
        );
        if a.support.values().any(|&n| n > 0) {
            let support: Vec<String> = a
                .support
                .iter()
                .filter(|(_, n)| **n > 0)
                .map(|(k, n)| format!("{k} {n}"))
                .collect();
            let _ = writeln!(out, "      support foot: {}", support.join(", "));
        }
    }
    out
}

/// The heel strikes' finite relative errors at site `site`, sorted.
fn site_errors(strikes: &[StrikeRecord], site: &str) -> Vec<f64> {
    let mut e: Vec<f64> = strikes
        .iter()
        .filter(|s| s.first_contact.is_heel_strike())
        .filter_map(|s| s.engine_internal_error.get(site).copied())
        .filter(|e| e.is_finite())
        .collect();
    e.sort_by(f64::total_cmp);
    e
}

/// Per site, the share of heel strikes whose internal impulse error is at most `tolerance`.
pub fn internal_within(strikes: &[StrikeRecord], tolerance: f64) -> BTreeMap<String, f64> {
    JOINTS
        .iter()
        .filter_map(|&j| {
            let e = site_errors(strikes, j);
            let within = e.iter().filter(|&&x| x <= tolerance).count();
            (!e.is_empty()).then(|| (j.to_string(), within as f64 / e.len() as f64))
        })
        .collect()
}

/// Right-leg joint angles over the run's right-heel cycles against Winter's reference.
fn realism(
    reference: &Reference,
    samples: &[(f64, [[f64; 3]; 2])],
    right_strikes: &[f64],
) -> Option<Realism> {
    let times: Vec<f64> = samples.iter().map(|s| s.0).collect();
    let cycles = right_strikes.windows(2).count();
    let mut joints = BTreeMap::new();
    let mut curves = BTreeMap::new();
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

/// A few lines for the terminal about a finished walk.
pub fn walk_report(o: &super::walk::WalkOutcome) -> String {
    let s = &o.summary;
    let status = match &s.status {
        Status::Completed => "completed".to_string(),
        Status::Fell { time_s, cause } => format!("fell at {time_s:.3} s: {cause}"),
    };
    // On the ground the world and relative displacements are one; on a treadmill the world one
    // is the drift on the deck.
    let walked = match s.settings.surface {
        Surface::Ground => format!(
            "walked {:.3} m (COM, world frame)",
            s.com_displacement_world_m
        ),
        _ => format!(
            "walked {:.3} m along the belt, drift on the deck {:.3} m (COM, world frame)",
            s.com_displacement_relative_m, s.com_displacement_world_m
        ),
    };
    let mut out = format!(
        "{} on {} at {:.2} m/s for {:.1} s: {status}\n\
         mean speed {:.3} m/s relative to the surface (second half), {}\n\
         {walked}\n\
         strikes {} ({} within 2 % of the engine law)\n",
        s.settings.gait,
        s.settings.surface.name(),
        s.settings.speed_m_per_s,
        s.simulated_s,
        s.mean_speed_m_per_s,
        if s.cadence_steps_per_min.is_finite() {
            format!(
                "cadence {:.0} steps/min (settled strikes)",
                s.cadence_steps_per_min
            )
        } else {
            "no cadence (fewer than two settled strikes)".to_string()
        },
        s.strikes,
        s.strikes_within_2_percent
    );
    out += &walked_gait_report(&s.settings);
    out += &internal_report(s);
    out += &settled_cross_check_report(&s.settled_cross_check);
    let mut causes: BTreeMap<&str, usize> = Default::default();
    for d in &s.strikes_outside_2_percent {
        *causes.entry(d.cause).or_default() += 1;
    }
    for (cause, n) in causes {
        out += &format!("  {n} outside 2 %: {cause}\n");
    }
    out += &settled_report(&s.settled);
    out += &s.second_impacts.report();
    out += &torque_report(s);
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
                "  {joint}: RMS {:.1}° r {:.2} vs Winter ({} cycle{})\n",
                a.rms,
                a.correlation,
                r.cycles,
                if r.cycles == 1 { "" } else { "s" }
            );
        }
    }
    out
}

/// The report's lines on how the gait was walked: the start's ramp and the body's scaling (each
/// only when it applied).
fn walked_gait_report(settings: &RunSettings) -> String {
    let mut out = String::new();
    if settings.start_ramp_s > 0.0 {
        out += &format!(
            "started at {:.2} m/s, the target ramped to {:.2} m/s over {:.1} s (the gait's [start])\n",
            settings.start_speed_m_per_s, settings.speed_m_per_s, settings.start_ramp_s
        );
    }
    if let Some(b) = &settings.body_scale {
        out += &format!(
            "gait scaled to this body: leg kp and clamps ×{:.3}, kd ×{:.3}, torso ×{:.3}, c_d ×{:.3}\n",
            b.stiffness, b.damping, b.torso, b.placement
        );
    }
    out
}

/// The settled joint torques' report line (empty without settled strikes).
fn torque_report(s: &RunSummary) -> String {
    let Some(t) = &s.settled_torque else {
        return String::new();
    };
    let kg = s.settings.body_mass_kg;
    let (p, c) = (&t.peak_10ms_n_m, &t.at_clamp_fraction);
    format!(
        "  joint torques after the start-up (10 ms means): peaks hip {:.0}, knee {:.0}, ankle {:.0} N·m \
         ({:.2} / {:.2} / {:.2} N·m/kg); on the clamp {:.1} / {:.1} / {:.1} % of the time\n",
        p.hip,
        p.knee,
        p.ankle,
        p.hip / kg,
        p.knee / kg,
        p.ankle / kg,
        100.0 * c.hip,
        100.0 * c.knee,
        100.0 * c.ankle
    )
}

/// The settled strikes' lines of [`walk_report`]: the start-up, then both legs together, or
/// each leg when they are asymmetric.
fn settled_report(s: &Settled) -> String {
    let rule = s.start_up;
    let mut out = format!(
        "  settled strikes: {} after a start-up of {} (the first {} s and at least {} strikes)\n",
        s.both.strikes, s.start_up_strikes, rule.min_time_s, rule.min_strikes
    );
    let line = |name: &str, g: &SideStats| {
        format!(
            "  {name}: heel impulse {:.2} N·s, heel velocity ({:+.2}, {:+.2}) m/s, knee {:.1}° \
             at contact (medians over {} heel-first of {})\n",
            g.heel_impulse_median_n_s,
            g.heel_velocity_median_m_per_s[0],
            g.heel_velocity_median_m_per_s[1],
            g.knee_at_contact_median_deg,
            g.heel_first,
            g.strikes
        )
    };
    if s.asymmetric {
        out += &format!(
            "  ASYMMETRIC: left and right median heel impulses {:.0} % apart\n",
            100.0 * s.heel_impulse_asymmetry_fraction
        );
        out += &line("right", &s.right);
        out += &line("left", &s.left);
    } else {
        out += &line("both legs", &s.both);
    }
    out
}

/// The settled heel strikes of a walk against one law.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct LawAgreement {
    /// Settled heel strikes at which the law resolved.
    pub strikes: usize,
    /// Settled heel strikes at which it failed (no mode fits; `law_failures` in the records).
    pub failed: usize,
    /// Share of the strikes whose engine heel impulse is within 2 % of the law's.
    pub heel_within_2_percent_fraction: f64,
    /// Median |engine − law| / |law| of the heel impulse, a fraction.
    pub heel_error_median_fraction: f64,
    /// Per site, the share of the strikes whose engine internal impulse is within 5 % of the
    /// law's, and the median relative error.
    pub internal_within_5_percent_fraction: BTreeMap<String, f64>,
    pub internal_error_median_fraction: BTreeMap<String, f64>,
    /// The law's own medians: the heel impulse magnitude (`front_heel`) and every site's, N·s.
    pub impulse_median_n_s: BTreeMap<String, f64>,
    /// How often the support foot was held, slid, partly lifted or lifted (walking laws only).
    pub support: BTreeMap<String, usize>,
}

/// `run.json`'s `settled_cross_check`: the settled heel strikes (the start-up rule of
/// [`StartUp::DEFAULT`]) against the pinned `engine` law and the walking laws, and the engine's
/// own medians.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SettledCrossCheck {
    /// Settled heel strikes.
    pub strikes: usize,
    /// The engine's clean impulses' medians: the heel's magnitude (`front_heel`) and every
    /// site's, N·s.
    pub engine_impulse_median_n_s: BTreeMap<String, f64>,
    /// By law name.
    pub laws: BTreeMap<String, LawAgreement>,
}

/// One settled strike's impulses under a law: heel and `JOINTS` vectors, N·s.
type LawVectors = (Vector2<f64>, [Vector2<f64>; 7]);

/// The engine law's vectors of a record, from its record (magnitudes and the internal vectors
/// are not kept for it: its errors are).
fn law_vectors(s: &StrikeRecord, law: &str) -> Option<LawVectors> {
    s.walking_vectors.get(law).copied()
}

impl SettledCrossCheck {
    /// The block of `strikes`.
    pub fn of(strikes: &[StrikeRecord]) -> SettledCrossCheck {
        let settled: Vec<&StrikeRecord> = strikes
            .iter()
            .filter(|s| s.first_contact.is_heel_strike())
            .filter(|s| StartUp::DEFAULT.is_settled(s.index, s.time_s))
            .collect();
        let engine_medians = site_medians(&settled, &|s| {
            Some(std::array::from_fn(|k| {
                if k == 0 {
                    s.engine_heel_impulse_magnitude_n_s()
                } else {
                    s.engine_internal_vectors[k - 1].norm()
                }
            }))
        });
        let mut laws = BTreeMap::new();
        laws.insert(Law::Engine.name().to_string(), engine_agreement(&settled));
        for name in [UNILATERAL, UNILATERAL_RIGID] {
            laws.insert(name.to_string(), walking_agreement(&settled, name));
        }
        SettledCrossCheck {
            strikes: settled.len(),
            engine_impulse_median_n_s: engine_medians,
            laws,
        }
    }
}

/// Medians of `front_heel` and every site of `values` (heel first, then `JOINTS`) over the
/// strikes where it is Some.
fn site_medians(
    strikes: &[&StrikeRecord],
    values: &dyn Fn(&StrikeRecord) -> Option<[f64; 8]>,
) -> BTreeMap<String, f64> {
    let all: Vec<[f64; 8]> = strikes.iter().filter_map(|s| values(s)).collect();
    if all.is_empty() {
        return BTreeMap::new();
    }
    std::iter::once("front_heel")
        .chain(JOINTS.iter().copied())
        .enumerate()
        .map(|(k, name)| (name.to_string(), median(all.iter().map(|v| v[k]).collect())))
        .collect()
}

/// A strike's heel error and per-site errors (`JOINTS` order), fractions.
type StrikeErrors = (f64, [f64; 7]);

/// The agreement from each strike's heel error and per-site errors (None: the law failed).
fn law_agreement(
    strikes: &[&StrikeRecord],
    errors: &dyn Fn(&StrikeRecord) -> Option<StrikeErrors>,
    impulses: &dyn Fn(&StrikeRecord) -> Option<[f64; 8]>,
) -> LawAgreement {
    let e: Vec<StrikeErrors> = strikes.iter().filter_map(|s| errors(s)).collect();
    let n = e.len();
    let share = |within: usize| {
        if n == 0 {
            f64::NAN
        } else {
            within as f64 / n as f64
        }
    };
    let per_site = |f: &dyn Fn(&[f64]) -> f64| -> BTreeMap<String, f64> {
        JOINTS
            .iter()
            .enumerate()
            .map(|(k, j)| {
                let v: Vec<f64> = e.iter().map(|x| x.1[k]).collect();
                (j.to_string(), f(&v))
            })
            .collect()
    };
    LawAgreement {
        strikes: n,
        failed: strikes.len() - n,
        heel_within_2_percent_fraction: share(
            e.iter().filter(|x| x.0 <= AGREEMENT_TOLERANCE).count(),
        ),
        heel_error_median_fraction: median(e.iter().map(|x| x.0).collect()),
        internal_within_5_percent_fraction: per_site(&|v| {
            share(v.iter().filter(|&&x| x <= SITE_AGREEMENT_TOLERANCE).count())
        }),
        internal_error_median_fraction: per_site(&|v| median(v.to_vec())),
        impulse_median_n_s: site_medians(strikes, impulses),
        support: BTreeMap::new(),
    }
}

/// Against the pinned `engine` law, from the records' errors.
fn engine_agreement(strikes: &[&StrikeRecord]) -> LawAgreement {
    let law = Law::Engine.name();
    law_agreement(
        strikes,
        &|s| {
            let e = &s.engine_internal_error;
            (s.laws.contains_key(law) && !s.engine_law_error.is_nan()).then(|| {
                let site = |k: usize| e.get(JOINTS[k]).copied().unwrap_or(f64::NAN);
                (s.engine_law_error, std::array::from_fn(site))
            })
        },
        &|s| {
            s.laws.get(law).map(|r| {
                std::array::from_fn(|k| match k {
                    0 => r.magnitude,
                    _ => r.internal.get(JOINTS[k - 1]).copied().unwrap_or(f64::NAN),
                })
            })
        },
    )
}

/// Against a walking law, from its vectors.
fn walking_agreement(strikes: &[&StrikeRecord], name: &str) -> LawAgreement {
    let rel = |a: Vector2<f64>, b: Vector2<f64>| (a - b).norm() / b.norm();
    let mut out = law_agreement(
        strikes,
        &|s| {
            let (h, internal) = law_vectors(s, name)?;
            let heel = Vector2::from(s.engine_heel_impulse);
            Some((
                rel(heel, h),
                std::array::from_fn(|k| rel(s.engine_internal_vectors[k], internal[k])),
            ))
        },
        &|s| {
            let (h, internal) = law_vectors(s, name)?;
            Some(std::array::from_fn(|k| match k {
                0 => h.norm(),
                _ => internal[k - 1].norm(),
            }))
        },
    );
    for outcome in SupportOutcome::ALL {
        let count = strikes
            .iter()
            .filter(|s| {
                s.unilateral_modes
                    .get(name)
                    .is_some_and(|m| m.support == outcome)
            })
            .count();
        out.support.insert(outcome.name().to_string(), count);
    }
    out
}
