//! `/force_plate`: the paper's force platform under the walkway or the treadmill: total ground
//! reaction force and centre of pressure, one message per sample (1 ms in the paper). Every key
//! names its unit (serde renames of the fields).

use super::topic::{LogMessage, Topic};
use serde::{Deserialize, Serialize};

/// One force-platform sample.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct ForcePlateMessage {
    /// Mean total force of the surface on the body over the period, world x, N (`force_x_n`).
    #[serde(rename = "force_x_n")]
    pub force_x: f64,
    /// Mean total force of the surface on the body over the period, world y, N (`force_y_n`).
    #[serde(rename = "force_y_n")]
    pub force_y: f64,
    /// Whether any foot is loaded (the centre of pressure is defined).
    pub loaded: bool,
    /// Centre of pressure along the surface, world x, m; 0 when unloaded (`cop_x_m`).
    #[serde(rename = "cop_x_m")]
    pub cop_x: f64,
    /// Sample period, s (`sample_period_s`); force × period is the sample's impulse, N·s, as the
    /// paper's Fig 10 plots it.
    #[serde(rename = "sample_period_s")]
    pub sample_period: f64,
}

impl LogMessage for ForcePlateMessage {
    const TOPIC: Topic = Topic::ForcePlate;

    fn write_json(&self, out: &mut Vec<u8>) -> serde_json::Result<()> {
        super::json::force_plate(out, self);
        Ok(())
    }
}
