//! The joint torques of a walk's settled part, as a force plate's inverse dynamics would see
//! them: 10 ms means (the same bins as the vertical GRF's, `realism::grf_shape`), the raw
//! per-step peak beside them, and how long each joint sat on its clamp.
//!
//! Human peak moments (about 1.0 / 0.8 / 1.5 N·m/kg at hip / knee / ankle in normal walking)
//! come from inverse dynamics on marker and plate data low-passed at a few Hz; a PD's one-step
//! spike at a heel strike (kd × a rate jump of several rad/s) has no counterpart there. The
//! whole-run raw peak stays in `run.json` as `peak_joint_torque_n_m`.

use crate::engine::{SegmentId, World};
use crate::gait::params::TorqueLimits;
use crate::sim::state::SIDES;
use serde::Serialize;

/// Length of a bin, s.
const BIN_S: f64 = 0.01;

/// A |torque| counts as on its clamp within this fraction of it.
const AT_CLAMP_FRACTION: f64 = 1e-6;

/// One 10 ms bin: per joint kind [hip, knee, ankle] and side (right, left).
#[derive(Debug, Clone, Copy, Default)]
struct Bin {
    /// Start, s.
    start_s: f64,
    /// ∫ τ dt, N·m·s, [side][joint].
    impulse: [[f64; 3]; 2],
    /// Time covered, s.
    span_s: f64,
    /// Largest |τ| of a step, N·m, [joint].
    peak: [f64; 3],
    /// Time with a |τ| at its clamp, s, [joint] (either side).
    at_clamp_s: [f64; 3],
}

/// The torques of every step, binned as they come.
#[derive(Debug, Clone)]
pub struct TorqueTrace {
    /// The clamps the walk's controller applies, N·m, [hip, knee, ankle].
    clamps: [f64; 3],
    bins: Vec<Bin>,
}

impl TorqueTrace {
    /// A trace for a controller clamping at `limits`.
    pub fn new(limits: &TorqueLimits) -> TorqueTrace {
        TorqueTrace {
            clamps: [limits.hip_n_m, limits.knee_n_m, limits.ankle_n_m],
            bins: Vec::new(),
        }
    }

    /// Takes in the step just taken (its applied torques held over its `step_s`, ending at the
    /// world's time).
    pub fn add(&mut self, world: &World, step_s: f64) {
        let start = world.time_s() - step_s;
        let index = (start / BIN_S + 1e-9).floor().max(0.0);
        if self
            .bins
            .last()
            .is_none_or(|b| b.start_s < index * BIN_S - 1e-12)
        {
            self.bins.push(Bin {
                start_s: index * BIN_S,
                ..Bin::default()
            });
        }
        let bin = self.bins.last_mut().expect("pushed");
        bin.span_s += step_s;
        let mut clamped = [false; 3];
        for (s, side) in SIDES.into_iter().enumerate() {
            let torques = [
                world.joint_torque(SegmentId::Thigh(side)),
                world.joint_torque(SegmentId::Shank(side)),
                world.joint_torque(SegmentId::Foot(side)),
            ];
            for (j, tau) in torques.into_iter().enumerate() {
                bin.impulse[s][j] += tau * step_s;
                bin.peak[j] = bin.peak[j].max(tau.abs());
                clamped[j] |= tau.abs() >= self.clamps[j] * (1.0 - AT_CLAMP_FRACTION);
            }
        }
        for (time, clamped) in bin.at_clamp_s.iter_mut().zip(clamped) {
            if clamped {
                *time += step_s;
            }
        }
    }

    /// Largest |torque| of a step over the whole walk, N·m.
    pub fn peak(&self) -> JointValues {
        JointValues::from_array(std::array::from_fn(|j| {
            self.bins.iter().map(|b| b.peak[j]).fold(0.0, f64::max)
        }))
    }

    /// The statistics of the bins that start at or after `from_s` (the settled part); `None`
    /// when there is none.
    pub fn settled(&self, from_s: f64) -> Option<SettledTorque> {
        let bins: Vec<&Bin> = self
            .bins
            .iter()
            .filter(|b| b.start_s >= from_s - 1e-12 && b.span_s > 0.0)
            .collect();
        if bins.is_empty() {
            return None;
        }
        let span: f64 = bins.iter().map(|b| b.span_s).sum();
        let per_joint = |f: &dyn Fn(&Bin, usize) -> f64, fold: fn(f64, f64) -> f64| JointValues {
            hip: bins.iter().map(|b| f(b, 0)).fold(0.0, fold),
            knee: bins.iter().map(|b| f(b, 1)).fold(0.0, fold),
            ankle: bins.iter().map(|b| f(b, 2)).fold(0.0, fold),
        };
        let mean_peak = |b: &Bin, j: usize| {
            (0..2)
                .map(|s| (b.impulse[s][j] / b.span_s).abs())
                .fold(0.0, f64::max)
        };
        let at_clamp = per_joint(&|b, j| b.at_clamp_s[j], |a, x| a + x);
        Some(SettledTorque {
            from_s,
            peak_10ms_n_m: per_joint(&mean_peak, f64::max),
            peak_n_m: per_joint(&|b, j| b.peak[j], f64::max),
            at_clamp_fraction: JointValues::from_array(at_clamp.as_array().map(|t| t / span)),
            clamp_n_m: JointValues::from_array(self.clamps),
        })
    }
}

/// Hip, knee and ankle values (either side).
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize)]
pub struct JointValues {
    pub hip: f64,
    pub knee: f64,
    pub ankle: f64,
}

impl JointValues {
    /// From `[hip, knee, ankle]`.
    pub fn from_array([hip, knee, ankle]: [f64; 3]) -> JointValues {
        JointValues { hip, knee, ankle }
    }

    /// `[hip, knee, ankle]`.
    pub fn as_array(&self) -> [f64; 3] {
        [self.hip, self.knee, self.ankle]
    }
}

/// The applied joint torques after the start-up.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct SettledTorque {
    /// Start of the settled part (the first settled strike), s.
    pub from_s: f64,
    /// Largest |10 ms mean| of either side's torque, N·m.
    pub peak_10ms_n_m: JointValues,
    /// Largest |torque| of a step, N·m.
    pub peak_n_m: JointValues,
    /// Share of the settled time during which either side sat on its clamp.
    pub at_clamp_fraction: JointValues,
    /// The clamps the controller applied (the gait's, scaled to the body), N·m.
    pub clamp_n_m: JointValues,
}
