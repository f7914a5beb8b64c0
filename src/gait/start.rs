//! How a walk starts (`[start]` in a gait file): the speeds a gait can start walking at, and
//! the ramp from there to a walk's speed.
//!
//! A walk starts in the start posture moving at a speed (`sim::walk`). A gait tuned on one
//! body starts at every speed it walks at on that body, but not on every other body: at
//! 1.6 m/s, Winter-proportioned bodies of 1.5–1.81 m fall within 1.1 s of the start, and the
//! 2.0 m one at 0.8 m/s within 3.1 s, though each walks 60 s at those speeds once going
//! (docs/walking.md, "Starting at another speed"). With `[start]` a walk whose speed is outside
//! `speeds_m_per_s` starts at the nearer end of that band, and the controller's target speed
//! goes linearly to the walk's over `ramp_s`, changed at each heel strike so that a step is
//! walked at one speed. A walk within the band starts at its own speed, as without `[start]`.
use crate::error::{Error, Result};
use serde::{Deserialize, Serialize};
use std::path::Path;

/// The longest ramp, s: half the walk summaries' start-up (the first 4 s,
/// `sim::summary::StartUp::DEFAULT`), so that every strike of the ramp is a start-up strike
/// and the walk has two seconds at its own speed before the settled strikes.
pub const MAX_RAMP_S: f64 = 2.0;

/// The `[start]` table.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Start {
    /// [slowest, fastest] speed a walk starts at, m/s relative to the surface.
    pub speeds_m_per_s: [f64; 2],
    /// Time over which the target speed goes from the start's to the walk's, s.
    pub ramp_s: f64,
}

impl Start {
    /// The speed a walk at `speed` (m/s) starts at: `speed`, brought into the band.
    pub fn speed(&self, speed: f64) -> f64 {
        speed.clamp(self.speeds_m_per_s[0], self.speeds_m_per_s[1])
    }

    /// The controller's target speed from a heel strike at `time_s` on, for a walk at `speed`
    /// (m/s): linear from the start's speed at 0 s to `speed` at `ramp_s`, and `speed` itself,
    /// to the bit, from then on.
    pub fn speed_at(&self, speed: f64, time_s: f64) -> f64 {
        let share = time_s / self.ramp_s;
        if share >= 1.0 {
            return speed;
        }
        let from = self.speed(speed);
        from + share.max(0.0) * (speed - from)
    }

    /// Speeds in (0, 10] m/s, the slowest first; the ramp in (0, [`MAX_RAMP_S`]] s.
    pub fn check(&self, file: &Path) -> Result<()> {
        let [slowest, fastest] = self.speeds_m_per_s;
        for (i, v) in [slowest, fastest].into_iter().enumerate() {
            if !(v.is_finite() && v > 0.0 && v <= 10.0) {
                let field = format!("start.speeds_m_per_s[{i}]");
                return Err(Error::invalid(file, field, v, "must be in (0, 10] m/s"));
            }
        }
        if fastest < slowest {
            let why = format!("the fastest start is below the slowest ({slowest} m/s)");
            return Err(Error::invalid(
                file,
                "start.speeds_m_per_s[1]",
                fastest,
                why,
            ));
        }
        if !(self.ramp_s > 0.0 && self.ramp_s <= MAX_RAMP_S) {
            let why = format!(
                "must be in (0, {MAX_RAMP_S}] s: the ramp ends within the walk's start-up, \
                 half of its first 4 s"
            );
            return Err(Error::invalid(file, "start.ramp_s", self.ramp_s, why));
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const START: Start = Start {
        speeds_m_per_s: [1.0, 1.2],
        ramp_s: 2.0,
    };

    /// Within the band a walk starts at its speed; outside, at the nearer end, and the ramp
    /// reaches the walk's speed exactly at its end and stays there.
    #[test]
    fn a_walk_starts_in_the_band_and_ramps_to_its_speed() {
        assert_eq!(START.speed(1.1), 1.1);
        assert_eq!(START.speed(0.8), 1.0);
        assert_eq!(START.speed(1.6), 1.2);
        assert_eq!(START.speed_at(1.6, 0.0), 1.2);
        assert!((START.speed_at(1.6, 1.0) - 1.4).abs() < 1e-12);
        assert!((START.speed_at(0.8, 0.5) - 0.95).abs() < 1e-12);
        for t in [2.0, 2.5, 60.0] {
            assert_eq!(START.speed_at(1.6, t), 1.6);
            assert_eq!(START.speed_at(0.8, t), 0.8);
        }
        for t in [0.0, 0.7, 3.0] {
            assert_eq!(START.speed_at(1.1, t), 1.1);
        }
    }

    /// Each bad value is named with the field.
    #[test]
    fn a_bad_start_names_its_field() {
        let file = Path::new("gait.toml");
        let bad = [
            ([0.0, 1.2], 2.0, "start.speeds_m_per_s[0]"),
            ([1.0, f64::NAN], 2.0, "start.speeds_m_per_s[1]"),
            ([1.0, 11.0], 2.0, "start.speeds_m_per_s[1]"),
            ([1.2, 1.0], 2.0, "start.speeds_m_per_s[1]"),
            ([1.0, 1.2], 0.0, "start.ramp_s"),
            ([1.0, 1.2], 2.5, "start.ramp_s"),
        ];
        for (speeds, ramp_s, field) in bad {
            let start = Start {
                speeds_m_per_s: speeds,
                ramp_s,
            };
            let e = start.check(file).expect_err(field).to_string();
            assert!(e.contains(field) && e.contains("gait.toml"), "{e}");
        }
        START.check(file).expect("the default's start");
    }
}
