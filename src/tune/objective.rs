//! The objective: what a scenario's walk showed ([`Observed`]) scored against weighted
//! [`Target`]s. Every term is 0 when its target is met and grows with the distance from it, in
//! units of a stated scale (so a term of 1 is one scale outside).

use super::target::{Target, TargetKind};
use crate::gait::Gait;
use crate::scenario::Surface;
use crate::sim::torque::{JointValues, SettledTorque};
use crate::sim::{RunSummary, Status};

/// A term whose number the walk did not produce (no settled strike, no full stance) counts this.
pub const MISSING: f64 = 10.0;

/// Scales of the terms: heel velocity m/s, knee degrees, GRF body weights, Winter RMS degrees and
/// correlation (the others are relative to their tolerance).
pub const HEEL_SCALE_M_PER_S: f64 = 0.05;
pub const KNEE_SCALE_DEG: f64 = 2.5;
pub const GRF_SCALE_BW: f64 = 0.05;
pub const WINTER_RMS_SCALE_DEG: f64 = 1.0;
pub const WINTER_R_SCALE: f64 = 0.05;

/// What one scenario's walk showed, over its settled strikes. NaN: not known.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct Observed {
    /// Speed asked for, m/s.
    pub speed_m_per_s: f64,
    /// Simulated time asked for, s.
    pub duration_s: f64,
    /// Time of the fall, s; `Some(0)` for a walk that could not run; `None`: completed.
    pub fall_time_s: Option<f64>,
    pub mean_speed_m_per_s: f64,
    /// On a treadmill, the COM's world-frame displacement over the walk (the drift on the
    /// deck), m; 0 on the ground.
    pub drift_m: f64,
    pub cadence_steps_per_min: f64,
    pub settled_strikes: usize,
    pub heel_first_fraction: f64,
    pub heel_vertical_median_m_per_s: f64,
    pub knee_at_contact_median_deg: f64,
    /// First peak, valley, second peak, BW.
    pub grf_bw: [f64; 3],
    /// Peak |torque| per body mass at hip, knee, ankle, N·m/kg.
    pub torque_n_m_per_kg: [f64; 3],
    /// Peak |torque| over the gait's limit at hip, knee, ankle.
    pub torque_of_limit: [f64; 3],
    /// After the start-up: peak |10 ms mean torque| per body mass, N·m/kg, and the share of the
    /// time on a clamp, at hip, knee, ankle.
    pub settled_torque_n_m_per_kg: [f64; 3],
    pub settled_at_clamp_fraction: [f64; 3],
    pub heel_impulse_asymmetry_fraction: f64,
    /// Share of all the walk's strikes whose heel impulse is within 2 % of the `engine` law.
    pub cross_check_fraction: f64,
    /// RMS (degrees) and correlation against Winter at hip, knee, ankle.
    pub winter: [[f64; 2]; 3],
}

impl Observed {
    /// A walk that could not run (an invalid candidate): scored as a fall at 0 s.
    pub fn failed(speed_m_per_s: f64, duration_s: f64) -> Observed {
        let nan3 = [f64::NAN; 3];
        Observed {
            speed_m_per_s,
            duration_s,
            fall_time_s: Some(0.0),
            mean_speed_m_per_s: f64::NAN,
            drift_m: f64::NAN,
            cadence_steps_per_min: f64::NAN,
            settled_strikes: 0,
            heel_first_fraction: f64::NAN,
            heel_vertical_median_m_per_s: f64::NAN,
            knee_at_contact_median_deg: f64::NAN,
            grf_bw: nan3,
            torque_n_m_per_kg: nan3,
            torque_of_limit: nan3,
            settled_torque_n_m_per_kg: nan3,
            settled_at_clamp_fraction: nan3,
            heel_impulse_asymmetry_fraction: f64::NAN,
            cross_check_fraction: f64::NAN,
            winter: [[f64::NAN; 2]; 3],
        }
    }

    /// What `s` (a walk of `gait`, scaled to the walk's body) showed.
    pub fn of(s: &RunSummary, gait: &Gait) -> Observed {
        let mass_kg = s.settings.body_mass_kg;
        let settled = &s.settled;
        let t = s.peak_joint_torque_n_m;
        let peaks = [t.hip, t.knee, t.ankle];
        let l = gait.torque_limits;
        let limits = [l.hip_n_m, l.knee_n_m, l.ankle_n_m];
        let grf = s.vertical_grf.as_ref().map_or([f64::NAN; 3], |g| {
            [g.first_peak_bw, g.valley_bw, g.second_peak_bw]
        });
        let joint = |name: &str| {
            s.realism
                .as_ref()
                .and_then(|r| r.joints.get(name))
                .map_or([f64::NAN; 2], |a| [a.rms, a.correlation])
        };
        let strikes = settled.both.strikes;
        let settled_torque = |f: fn(&SettledTorque) -> JointValues| {
            s.settled_torque
                .as_ref()
                .map_or([f64::NAN; 3], |t| f(t).as_array())
        };
        Observed {
            speed_m_per_s: s.settings.speed_m_per_s,
            duration_s: s.settings.duration_s,
            fall_time_s: match s.status {
                Status::Completed => None,
                Status::Fell { time_s, .. } => Some(time_s),
            },
            mean_speed_m_per_s: s.mean_speed_m_per_s,
            drift_m: match s.settings.surface {
                Surface::Ground => 0.0,
                _ => s.com_displacement_world_m,
            },
            cadence_steps_per_min: s.cadence_steps_per_min,
            settled_strikes: strikes,
            heel_first_fraction: settled.both.heel_first as f64 / strikes as f64,
            heel_vertical_median_m_per_s: settled.both.heel_velocity_median_m_per_s[1],
            knee_at_contact_median_deg: settled.both.knee_at_contact_median_deg,
            grf_bw: grf,
            torque_n_m_per_kg: peaks.map(|p| p / mass_kg),
            torque_of_limit: [0, 1, 2].map(|k| peaks[k] / limits[k]),
            settled_torque_n_m_per_kg: settled_torque(|t| t.peak_10ms_n_m).map(|p| p / mass_kg),
            settled_at_clamp_fraction: settled_torque(|t| t.at_clamp_fraction),
            heel_impulse_asymmetry_fraction: settled.heel_impulse_asymmetry_fraction,
            cross_check_fraction: s.strikes_within_2_percent as f64 / s.strikes as f64,
            winter: [joint("hip"), joint("knee"), joint("ankle")],
        }
    }
}

/// How far `x` lies outside [lo, hi], in units of `scale`; [`MISSING`] for NaN.
pub fn band(x: f64, lo: f64, hi: f64, scale: f64) -> f64 {
    if x.is_nan() {
        return MISSING;
    }
    (lo - x).max(x - hi).max(0.0) / scale
}

/// Cadence of human walking at `v` m/s, steps/min: √(60 v / 0.0063) (Grieve & Gear 1966).
pub fn human_cadence(v: f64) -> f64 {
    (60.0 * v / 0.0063).sqrt()
}

/// The vertical-GRF bands at speed `v`: (peaks, valley), BW.
pub fn grf_bands(v: f64) -> ([f64; 2], [f64; 2]) {
    if v <= 0.9 {
        ([0.95, 1.2], [0.7, 0.95])
    } else if v > 1.4 {
        ([1.05, 1.45], [0.45, 0.8])
    } else {
        ([1.0, 1.3], [0.6, 0.85])
    }
}

/// The unweighted term of target `t` for `o`.
pub fn term(t: &Target, o: &Observed) -> f64 {
    let v = o.speed_m_per_s;
    match t.kind {
        TargetKind::Cadence => {
            let tol = t.get("tolerance_fraction");
            let ratio = o.cadence_steps_per_min / human_cadence(v);
            band(ratio, 1.0 - tol, 1.0 + tol, tol)
        }
        TargetKind::HeelVerticalVelocity => {
            let above = t.get("scaled_above_m_per_s");
            let k = if v > above { v / above } else { 1.0 };
            let (lo, hi) = (k * t.get("min_m_per_s"), k * t.get("max_m_per_s"));
            band(o.heel_vertical_median_m_per_s, lo, hi, HEEL_SCALE_M_PER_S)
        }
        TargetKind::KneeAtContact => band(
            o.knee_at_contact_median_deg,
            t.get("min_deg"),
            t.get("max_deg"),
            KNEE_SCALE_DEG,
        ),
        TargetKind::HeelFirst => {
            let min = t.get("min_fraction");
            band(o.heel_first_fraction, min, 1.0, (1.0 - min).max(0.01))
        }
        TargetKind::Grf => {
            let (peaks, valley) = grf_bands(v);
            let [first, low, second] = o.grf_bw;
            band(first, peaks[0], peaks[1], GRF_SCALE_BW)
                + band(low, valley[0], valley[1], GRF_SCALE_BW)
                + band(second, peaks[0], peaks[1], GRF_SCALE_BW)
        }
        TargetKind::Torque => torque_term(t, o),
        TargetKind::SettledTorque => settled_torque_term(t, o),
        TargetKind::Symmetry => {
            let max = t.get("max_fraction");
            band(o.heel_impulse_asymmetry_fraction, 0.0, max, max)
        }
        TargetKind::Speed => {
            let tol = t.get("tolerance_fraction");
            band(o.mean_speed_m_per_s / v, 1.0 - tol, 1.0 + tol, tol)
        }
        TargetKind::Drift => {
            // Linear in the walk's length, never scaled down: conservative for a position hold
            // that bounds the drift. (|d| × max(T, duration)) ÷ duration, in this order: the
            // arithmetic of the searches that used it.
            let scaled = o.drift_m.abs() * t.get("scaled_to_s").max(o.duration_s) / o.duration_s;
            let max = t.get("max_m");
            band(scaled, 0.0, max, max)
        }
        TargetKind::CrossCheck => {
            let min = t.get("min_fraction");
            band(o.cross_check_fraction, min, 1.0, (1.0 - min).max(0.01))
        }
        TargetKind::Winter => winter_term(t, o),
        TargetKind::Fall => o
            .fall_time_s
            .map_or(0.0, |t| 1.0 + (o.duration_s - t).max(0.0) / o.duration_s),
    }
}

/// Per joint: the peak per kg above its limit (relative to the limit), plus a ramp from 0 at
/// `clamp_fraction` of the gait's clamp to 1 at the clamp.
fn torque_term(t: &Target, o: &Observed) -> f64 {
    let clamp = t.get("clamp_fraction");
    let on_clamp =
        |k: usize| band(o.torque_of_limit[k], 0.0, clamp, (1.0 - clamp).max(1e-3)).min(1.0);
    joint_torque_terms(t, &o.torque_n_m_per_kg, on_clamp)
}

/// Per joint after the start-up: the peak 10 ms mean per kg above its limit (relative to the
/// limit), plus the share of the time on a clamp above `max_at_clamp_fraction`, in percent of
/// the time, at most 1.
fn settled_torque_term(t: &Target, o: &Observed) -> f64 {
    let max_at_clamp = t.get("max_at_clamp_fraction");
    let on_clamp =
        |k: usize| band(o.settled_at_clamp_fraction[k], 0.0, max_at_clamp, 0.01).min(1.0);
    joint_torque_terms(t, &o.settled_torque_n_m_per_kg, on_clamp)
}

/// Σ over hip, knee, ankle of the peak per kg above the target's limit (relative to the limit)
/// plus the joint's clamp term.
fn joint_torque_terms(
    t: &Target,
    peaks_n_m_per_kg: &[f64; 3],
    on_clamp: impl Fn(usize) -> f64,
) -> f64 {
    let limits = [
        t.get("hip_n_m_per_kg"),
        t.get("knee_n_m_per_kg"),
        t.get("ankle_n_m_per_kg"),
    ];
    (0..3)
        .map(|k| band(peaks_n_m_per_kg[k], 0.0, limits[k], limits[k]) + on_clamp(k))
        .sum()
}

/// Per joint: RMS above its limit and correlation below its limit, at speeds in the target's
/// range (0 elsewhere).
fn winter_term(t: &Target, o: &Observed) -> f64 {
    let v = o.speed_m_per_s;
    if v < t.get("min_speed_m_per_s") || v > t.get("max_speed_m_per_s") {
        return 0.0;
    }
    o.winter
        .iter()
        .map(|[rms, r]| {
            band(*rms, 0.0, t.get("max_rms_deg"), WINTER_RMS_SCALE_DEG)
                + band(*r, t.get("min_r"), 1.0, WINTER_R_SCALE)
        })
        .sum()
}
