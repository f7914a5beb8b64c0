//! `/force_plate`: the paper's force platform under the walkway or the treadmill: total ground
//! reaction force and centre of pressure, one message per sample (1 ms in the paper).

use super::topic::{LogMessage, Topic};
use serde::{Deserialize, Serialize};

/// One force-platform sample.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct ForcePlateMessage {
    /// Total force of the surface on the body, world x, N.
    pub force_x: f64,
    /// Total force of the surface on the body, world y, N.
    pub force_y: f64,
    /// Whether any foot is loaded (the centre of pressure is defined).
    pub loaded: bool,
    /// Centre of pressure along the surface, world x, m (0 when unloaded).
    pub cop_x: f64,
    /// Force × sample period, as the paper's Fig 10 plots it, N·s.
    pub impulse_x: f64,
    pub impulse_y: f64,
    /// Sample period, s.
    pub sample_period: f64,
}

impl LogMessage for ForcePlateMessage {
    const TOPIC: Topic = Topic::ForcePlate;

    fn write_json(&self, out: &mut Vec<u8>) -> serde_json::Result<()> {
        super::json::force_plate(out, self);
        Ok(())
    }
}
