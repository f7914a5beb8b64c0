//! The one input-checking layer: the documented ranges of every number a file or a flag gives
//! (docs/decisions.md, "Input ranges"), the checks that name the file or argument, the field
//! and the value, serde helpers for fixed-length arrays, and the `clap` parsers of numeric flags.

use crate::error::{Error, Result};
use serde::{Deserialize, Deserializer};
use std::ops::RangeInclusive;
use std::path::Path;

/// Standing height, m: the shortest and tallest adults on record (0.55 m, 2.72 m), rounded out.
pub const HEIGHT_M: RangeInclusive<f64> = 0.5..=2.75;
/// Whole-body mass, kg: a small child to the heaviest walking adults.
pub const BODY_MASS_KG: RangeInclusive<f64> = 10.0..=300.0;
/// Heel and belt velocity components, m/s (a heel lands at 1–3 m/s; treadmills run ≤ 7 m/s).
pub const VELOCITY_M_PER_S: f64 = 20.0;
/// Walking speed, m/s (walking is below ~2.5 m/s; the walker is tried up to this).
pub const SPEED_M_PER_S: RangeInclusive<f64> = 0.05..=10.0;
/// Inertial belt mass, kg (treadmill belts and rollers weigh 5–200 kg; the belt-mass study
/// runs to 1e6 kg to show the driven-belt limit).
pub const BELT_MASS_KG: RangeInclusive<f64> = 0.01..=1.0e9;
/// Coulomb friction coefficient (rubber on dry concrete ≈ 1).
pub const FRICTION: RangeInclusive<f64> = 0.0..=10.0;
/// Coefficient of restitution.
pub const RESTITUTION: RangeInclusive<f64> = 0.0..=1.0;
/// Simulated time of one walk, s (one hour).
pub const DURATION_S: RangeInclusive<f64> = 0.001..=3600.0;
/// Engine time step, s.
pub const DT_S: RangeInclusive<f64> = 1.0e-6..=0.01;
/// Natural frequency of the contacts' softness, Hz.
pub const CONTACT_FREQUENCY_HZ: RangeInclusive<f64> = 1.0..=10000.0;
/// A fixed touchdown margin of a walk's steps, m (`StepSettings::touchdown_margin_m`).
pub const TOUCHDOWN_MARGIN_M: RangeInclusive<f64> = 0.001..=0.05;
/// Solver substeps per step, and relax sweeps per substep.
pub const SOLVER_ITERATIONS: RangeInclusive<u64> = 1..=64;
/// Steps of an impact window.
pub const WINDOW_STEPS: RangeInclusive<u64> = 1..=100;
/// Cut-off of a marker low-pass filter, Hz (gait kinematics: 4–10 Hz; it must also be below
/// the trial's Nyquist frequency, checked with the trial).
pub const CUTOFF_HZ: RangeInclusive<f64> = 0.5..=50.0;
/// Parallel runs of a sweep.
pub const JOBS: RangeInclusive<u64> = 1..=1024;

/// `Ok` if `v` is finite and within `range`, else [`Error::Invalid`] naming `file` and `field`;
/// `unit` is appended to the bounds in the message.
pub fn require_in(
    file: &Path,
    field: &str,
    v: f64,
    range: &RangeInclusive<f64>,
    unit: &str,
) -> Result<()> {
    if v.is_finite() && range.contains(&v) {
        return Ok(());
    }
    Err(Error::invalid(file, field, shown(v), within(range, unit)))
}

/// A number for a message: as written for ordinary sizes, `1e300` style for huge or tiny ones.
pub fn shown(v: f64) -> String {
    if v != 0.0 && v.is_finite() && !(1e-6..1e15).contains(&v.abs()) {
        format!("{v:e}")
    } else {
        v.to_string()
    }
}

/// "must be a finite number in [lo, hi] unit".
pub fn within(range: &RangeInclusive<f64>, unit: &str) -> String {
    let unit = if unit.is_empty() {
        String::new()
    } else {
        format!(" {unit}")
    };
    format!(
        "must be a finite number in [{}, {}]{unit}",
        range.start(),
        range.end()
    )
}

/// `Ok` if both components of `v` are finite and at most `limit` in size (m/s).
pub fn require_velocity(file: &Path, field: &str, v: [f64; 2], limit: f64) -> Result<()> {
    if v.iter().all(|x| x.is_finite() && x.abs() <= limit) {
        return Ok(());
    }
    Err(Error::invalid(
        file,
        field,
        format!("[{}, {}]", shown(v[0]), shown(v[1])),
        format!("each component must be finite and within ±{limit} m/s"),
    ))
}

/// Deserialises exactly two numbers (`[x, y]`, `[lower, upper]`): a third is an error, where
/// `[f64; 2]` alone would drop it.
pub fn pair<'de, D: Deserializer<'de>>(d: D) -> std::result::Result<[f64; 2], D::Error> {
    let v = Vec::<f64>::deserialize(d)?;
    to_pair::<D::Error>(&v)
}

/// As [`pair`], for an optional field.
pub fn optional_pair<'de, D: Deserializer<'de>>(
    d: D,
) -> std::result::Result<Option<[f64; 2]>, D::Error> {
    match Option::<Vec<f64>>::deserialize(d)? {
        Some(v) => to_pair::<D::Error>(&v).map(Some),
        None => Ok(None),
    }
}

/// As [`pair`], for every point of a curve (`[[x, y], …]`).
pub fn pairs<'de, D: Deserializer<'de>>(d: D) -> std::result::Result<Vec<[f64; 2]>, D::Error> {
    let v = Vec::<Vec<f64>>::deserialize(d)?;
    v.iter().map(|p| to_pair::<D::Error>(p)).collect()
}

/// As [`pairs`], for an optional curve.
pub fn optional_pairs<'de, D: Deserializer<'de>>(
    d: D,
) -> std::result::Result<Option<Vec<[f64; 2]>>, D::Error> {
    match Option::<Vec<Vec<f64>>>::deserialize(d)? {
        Some(v) => v
            .iter()
            .map(|p| to_pair::<D::Error>(p))
            .collect::<std::result::Result<_, _>>()
            .map(Some),
        None => Ok(None),
    }
}

fn to_pair<E: serde::de::Error>(v: &[f64]) -> std::result::Result<[f64; 2], E> {
    match v {
        [a, b] => Ok([*a, *b]),
        _ => Err(E::custom(format!(
            "expected exactly 2 numbers, found {}: {v:?}",
            v.len()
        ))),
    }
}

/// What kind of heelstrike file `text` looks like, from its top-level tables: "a scenario",
/// "a gait" or "a body model"; `None` when it looks like none of them.
pub fn file_kind(text: &str) -> Option<&'static str> {
    let table: toml::Table = toml::from_str(text).ok()?;
    let has = |key: &str| table.contains_key(key);
    if has("impact") && has("posture") {
        Some("a scenario (like gaits/paper_*.toml)")
    } else if has("trunk") && has("foot") {
        Some("a body model (like models/*.toml)")
    } else if has("balance") || has("gains") || has("states") {
        Some("a gait (like gaits/walk*.toml)")
    } else {
        None
    }
}

/// The parse error of `file`, told as "this is X, not Y" when the file is another kind of
/// heelstrike file than `expected` (e.g. "a scenario").
pub fn parse_error(file: &Path, text: &str, expected: &str, message: String) -> Error {
    let message = match file_kind(text) {
        Some(kind) if !kind.starts_with(expected) => {
            format!("this is {kind}, not {expected} file")
        }
        _ if text.trim().is_empty() => "the file is empty".to_string(),
        _ => message,
    };
    Error::Parse {
        file: file.to_path_buf(),
        message,
    }
}

/// The `clap` parser of an `f64` flag within `range` (the flag's name is added by clap).
fn number_in(
    text: &str,
    range: &RangeInclusive<f64>,
    unit: &str,
) -> std::result::Result<f64, String> {
    let v: f64 = text
        .trim()
        .parse()
        .map_err(|_| format!("`{text}` is not a number"))?;
    if v.is_finite() && range.contains(&v) {
        Ok(v)
    } else {
        Err(within(range, unit))
    }
}

/// Parses a walking or belt speed flag, m/s ([`SPEED_M_PER_S`]).
pub fn speed_arg(text: &str) -> std::result::Result<f64, String> {
    number_in(text, &SPEED_M_PER_S, "m/s")
}

/// Parses a duration flag, s ([`DURATION_S`]).
pub fn duration_arg(text: &str) -> std::result::Result<f64, String> {
    number_in(text, &DURATION_S, "s")
}

/// Parses a time-step flag, s ([`DT_S`]).
pub fn dt_arg(text: &str) -> std::result::Result<f64, String> {
    number_in(text, &DT_S, "s")
}

/// Parses a contact-frequency flag, Hz ([`CONTACT_FREQUENCY_HZ`]).
pub fn contact_hz_arg(text: &str) -> std::result::Result<f64, String> {
    number_in(text, &CONTACT_FREQUENCY_HZ, "Hz")
}

/// Parses a touchdown-margin flag, m ([`TOUCHDOWN_MARGIN_M`]).
pub fn touchdown_margin_arg(text: &str) -> std::result::Result<f64, String> {
    number_in(text, &TOUCHDOWN_MARGIN_M, "m")
}

/// Parses a belt-mass flag, kg ([`BELT_MASS_KG`]).
pub fn belt_mass_arg(text: &str) -> std::result::Result<f64, String> {
    number_in(text, &BELT_MASS_KG, "kg")
}

/// Parses a restitution flag ([`RESTITUTION`]).
pub fn restitution_arg(text: &str) -> std::result::Result<f64, String> {
    number_in(text, &RESTITUTION, "")
}

/// Parses a friction flag ([`FRICTION`]).
pub fn friction_arg(text: &str) -> std::result::Result<f64, String> {
    number_in(text, &FRICTION, "")
}

/// Parses a filter cut-off flag, Hz ([`CUTOFF_HZ`]).
pub fn cutoff_arg(text: &str) -> std::result::Result<f64, String> {
    number_in(text, &CUTOFF_HZ, "Hz")
}

/// Parses a height flag, m ([`HEIGHT_M`]).
pub fn height_arg(text: &str) -> std::result::Result<f64, String> {
    number_in(text, &HEIGHT_M, "m").map_err(|e| format!("{e} (a height in metres, not cm)"))
}

/// Parses a body-mass flag, kg ([`BODY_MASS_KG`]).
pub fn body_mass_arg(text: &str) -> std::result::Result<f64, String> {
    number_in(text, &BODY_MASS_KG, "kg")
}

/// `Ok` if `v` is finite and within `range`, else [`Error::Argument`] naming `argument`.
pub fn require_arg_in(
    argument: &str,
    v: f64,
    range: &RangeInclusive<f64>,
    unit: &str,
) -> Result<()> {
    if v.is_finite() && range.contains(&v) {
        return Ok(());
    }
    Err(Error::Argument {
        argument: argument.into(),
        value: shown(v),
        reason: within(range, unit),
    })
}

/// `Ok` if the count `v` is within `range`, else [`Error::Argument`] naming `argument`.
pub fn require_count_in(argument: &str, v: usize, range: &RangeInclusive<u64>) -> Result<()> {
    if range.contains(&(v as u64)) {
        return Ok(());
    }
    Err(Error::Argument {
        argument: argument.into(),
        value: v.to_string(),
        reason: format!(
            "must be a whole number in [{}, {}]",
            range.start(),
            range.end()
        ),
    })
}
