//! Simulated time in seconds → MCAP log time (ns) and Foxglove `time` stamps.

use crate::error::{Error, Result};
use serde::{Deserialize, Serialize};

/// Simulated time `t_s` (s, ≥ 0, finite) as nanoseconds, rounded to the nearest.
pub fn log_time_ns(t_s: f64) -> Result<u64> {
    if !t_s.is_finite() || t_s < 0.0 || t_s * 1e9 > u64::MAX as f64 {
        return Err(Error::Argument {
            argument: "log time".into(),
            value: t_s.to_string(),
            reason: "simulated time must be finite, ≥ 0 s and below 584 years".into(),
        });
    }
    Ok((t_s * 1e9).round() as u64)
}

/// A Foxglove `time`: whole seconds and nanoseconds.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub struct Timestamp {
    pub sec: u32,
    pub nsec: u32,
}

impl Timestamp {
    /// From log time, ns.
    pub fn from_ns(ns: u64) -> Timestamp {
        Timestamp {
            sec: (ns / 1_000_000_000) as u32,
            nsec: (ns % 1_000_000_000) as u32,
        }
    }
}

/// A Foxglove `duration`; zero means "until replaced".
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
pub struct Duration {
    pub sec: i32,
    pub nsec: u32,
}
