//! JSON of the frequent messages (`/joints`, `/contacts`, `/force_plate`) written straight into
//! the log's buffer: the same bytes as `serde_json::to_writer` (field order, shortest round-trip
//! numbers, `null` for non-finite values), without its per-key escaping (tested against it).

use super::contacts::{ContactPoint, ContactsMessage};
use super::force_plate::ForcePlateMessage;
use super::joints::{JointState, JointsMessage};
use serde_json::ser::{CompactFormatter, Formatter};

/// Appends `"key":` (the key needs no escaping).
fn key(out: &mut Vec<u8>, first: bool, k: &str) {
    if !first {
        out.push(b',');
    }
    out.push(b'"');
    out.extend_from_slice(k.as_bytes());
    out.extend_from_slice(b"\":");
}

/// Appends a number as serde_json does.
fn number(out: &mut Vec<u8>, v: f64) {
    if v.is_finite() {
        CompactFormatter
            .write_f64(out, v)
            .expect("writing to a Vec cannot fail");
    } else {
        out.extend_from_slice(b"null");
    }
}

fn boolean(out: &mut Vec<u8>, v: bool) {
    out.extend_from_slice(if v { b"true" } else { b"false" });
}

fn joint(out: &mut Vec<u8>, j: &JointState) {
    out.push(b'{');
    key(out, true, "angle_deg");
    number(out, j.angle);
    key(out, false, "rate_deg_per_s");
    number(out, j.velocity);
    key(out, false, "torque_n_m");
    number(out, j.torque);
    out.push(b'}');
}

/// `/joints`.
pub fn joints(out: &mut Vec<u8>, m: &JointsMessage) {
    out.push(b'{');
    for (i, (k, j)) in [
        ("hip_r", &m.hip_r),
        ("knee_r", &m.knee_r),
        ("ankle_r", &m.ankle_r),
        ("hip_l", &m.hip_l),
        ("knee_l", &m.knee_l),
        ("ankle_l", &m.ankle_l),
    ]
    .into_iter()
    .enumerate()
    {
        key(out, i == 0, k);
        joint(out, j);
    }
    key(out, false, "trunk_lean_deg");
    number(out, m.trunk_lean);
    out.push(b'}');
}

fn point(out: &mut Vec<u8>, c: &ContactPoint) {
    out.push(b'{');
    key(out, true, "active");
    boolean(out, c.active);
    key(out, false, "force_x_n");
    number(out, c.force_x);
    key(out, false, "force_y_n");
    number(out, c.force_y);
    out.push(b'}');
}

/// `/contacts`.
pub fn contacts(out: &mut Vec<u8>, m: &ContactsMessage) {
    out.push(b'{');
    for (i, (k, c)) in [
        ("heel_r", &m.heel_r),
        ("ball_r", &m.ball_r),
        ("heel_l", &m.heel_l),
        ("ball_l", &m.ball_l),
    ]
    .into_iter()
    .enumerate()
    {
        key(out, i == 0, k);
        point(out, c);
    }
    out.push(b'}');
}

/// `/force_plate`.
pub fn force_plate(out: &mut Vec<u8>, m: &ForcePlateMessage) {
    out.push(b'{');
    key(out, true, "force_x_n");
    number(out, m.force_x);
    key(out, false, "force_y_n");
    number(out, m.force_y);
    key(out, false, "loaded");
    boolean(out, m.loaded);
    key(out, false, "cop_x_m");
    number(out, m.cop_x);
    key(out, false, "sample_period_s");
    number(out, m.sample_period);
    out.push(b'}');
}
