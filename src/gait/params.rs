//! Walking-controller parameters as data (`gaits/walk*.toml`).
//!
//! The controller is SIMBICON's finite-state machine: PD targets per state and joint, a torso held
//! upright in the world frame through the stance hip(s), and balance feedback on the swing hip;
//! optional curves over the time since a strike or a lift-off replace a state's constant
//! knee and ankle targets.

use super::path::{self, GaitValue};
use crate::error::{Error, Result, read_text, require_non_negative, require_positive};
use serde::{Deserialize, Serialize};
use std::path::Path;

/// The "file" of an error in a gait built in code, not read from a file (and so not checked).
const UNCHECKED_GAIT: &str = "the gait (unchecked)";

/// Why a field table's path is refused when it leads to no number.
const NO_NUMBER: &str = "names no number of the gait (a path like states.early.swing_hip_deg or \
                         states.curves.stance_knee_deg[1][1])";

/// A curve over time: `[seconds, value]` pairs, times strictly increasing.
pub type Curve = Vec<[f64; 2]>;

/// Proportional and derivative gain of one joint.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Pd {
    /// N·m/rad.
    pub kp: f64,
    /// N·m·s/rad.
    pub kd: f64,
}

/// Walking-controller parameters.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Gait {
    /// What this gait is.
    #[serde(default)]
    pub description: String,
    /// Walking speed the gait is made for, m/s (`--speed` overrides).
    pub speed_m_per_s: f64,
    /// Forward lean of the trunk held by the torso controller, degrees.
    pub trunk_lean_deg: f64,
    /// SIMBICON's walking states.
    pub states: States,
    /// Gains.
    pub gains: Gains,
    /// Torque limits, N·m (symmetric).
    pub torque_limits: TorqueLimits,
    /// Balance feedback.
    pub balance: Balance,
    /// The body the gains and clamps are for; on another body they scale
    /// ([`super::scaling`]). Without it they are used as written on every body.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub body: Option<super::scaling::ReferenceBody>,
    /// The speeds a walk starts at and the ramp to its own ([`super::start`]). Without it a
    /// walk starts at its speed.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub start: Option<super::start::Start>,
}

/// SIMBICON's walking states: after a heel strike the new swing leg is in `early` for
/// `early_s`, then in `late` until its foot touches down (no sooner than `min_swing_s` after the
/// strike), which is the next strike; with a `terminal` state, `late` lasts `late_s` and
/// `terminal` runs until the touchdown. Angles are clinical degrees (hip flexion +, knee flexion +,
/// ankle dorsiflexion +); the swing hip is a world-frame thigh angle, the others are relative.
/// With `push_off_s` > 0 the trailing leg first pushes off in double support and the swing's
/// times (`early_s`, `late_s`, `min_swing_s`) count from its lift-off.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct States {
    /// Duration of the early-swing state, s.
    pub early_s: f64,
    /// A swing-foot contact counts as a strike only this long after the last strike, s.
    pub min_swing_s: f64,
    /// Speed regulation on the swing-hip target: + k·(v − v_d), rad per m/s.
    #[serde(default)]
    pub speed_gain: f64,
    /// Speed regulation on the trunk lean: forward lean + k·(v_d − v), rad per m/s.
    #[serde(default)]
    pub lean_gain: f64,
    /// Integral speed regulation on the trunk lean: + k·∫(v_d − v) dt, rad per m.
    #[serde(default)]
    pub lean_integral_gain: f64,
    /// Largest lean change from the speed regulation, degrees.
    #[serde(default)]
    pub max_lean_change_deg: f64,
    pub early: StateTargets,
    pub late: StateTargets,
    /// Optional terminal swing: entered `late_s` after the early state ends, until touchdown.
    #[serde(default)]
    pub terminal: Option<StateTargets>,
    /// Duration of the late state when a terminal state follows, s.
    #[serde(default)]
    pub late_s: f64,
    /// Optional targets as curves over the time since the last heel strike; when given they
    /// replace the states' constant targets of the same joints.
    #[serde(default)]
    pub curves: Option<StateCurves>,
    /// Double support (pre-swing), s: after a heel strike the trailing leg stays down this long as
    /// a loaded push-off leg with the `push_off` targets, then lifts into the early swing. The
    /// swing states (`early_s`, `late_s`) and `min_swing_s` then run from the lift-off. 0 (the
    /// default): the trailing leg swings at the strike.
    #[serde(default)]
    pub push_off_s: f64,
    /// The swing hip's target ramps from the swing thigh's world angle at the lift-off to the
    /// state's target over this long after the lift-off (on the states' clock, so stretched by
    /// the speed's time scale), s. 0 (the default): it steps to the target at the lift-off, as
    /// in SIMBICON. The walk's first swing, from the start's posture, steps.
    #[serde(default)]
    pub swing_hip_ramp_s: f64,
    /// Targets of the trailing leg in double support (required when `push_off_s` > 0).
    #[serde(default)]
    pub push_off: Option<PushOffTargets>,
    /// Tables over the walk's target speed (`[states.by_speed]`): how the states' timing and
    /// the foot placement change with speed.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub by_speed: Option<BySpeed>,
}

/// Tables over the target speed, `[m/s, value]` points, speeds strictly increasing, linear in
/// between and held beyond the ends. A walk reads them once, at its target speed.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct BySpeed {
    /// A factor on the states' times (`early_s`, `late_s`, `push_off_s`) and on the time axis
    /// of every curve: > 1 a slower rhythm, a lower cadence. Not on `min_swing_s` (a guard
    /// against a foot that scuffs, not a phase).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub time_scale: Option<Curve>,
    /// Degrees added to the swing-hip target of every swing state: a longer (+) or shorter
    /// step.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub swing_hip_offset_deg: Option<Curve>,
    /// Any other number of the gait as a table over speed (`[[states.by_speed.fields]]`): at
    /// its target speed a walk uses the table's value in place of the field's
    /// ([`Gait::at_speed`]), before the time scale and the swing-hip offset apply.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub fields: Vec<FieldTable>,
}

/// One gait field (a [`super::path`], `states.early.swing_hip_deg`) as a table over speed.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FieldTable {
    /// The field's path in the gait file.
    pub path: String,
    /// `[m/s, value]` points in the field's unit, speeds strictly increasing.
    #[serde(deserialize_with = "crate::input::pairs")]
    pub table: Curve,
}

impl BySpeed {
    /// (time factor, swing-hip offset in rad) at `speed` (m/s).
    pub fn at(&self, speed: f64) -> (f64, f64) {
        let k = self.time_scale.as_ref().map_or(1.0, |c| sample(c, speed));
        let hip = self
            .swing_hip_offset_deg
            .as_ref()
            .map_or(0.0, |c| sample(c, speed).to_radians());
        (k, hip)
    }

    /// Each table: at least one point, speeds in (0, 10] m/s strictly increasing, factors in
    /// [0.25, 4], offsets within ±45°. The field tables' values are checked with the whole gait
    /// ([`Gait::validate`]).
    fn check(&self, file: &Path) -> Result<()> {
        for (i, f) in self.fields.iter().enumerate() {
            check_speeds(
                file,
                &format!("states.by_speed.fields[{i}].table"),
                &f.table,
            )?;
        }
        let tables = [
            (
                "states.by_speed.time_scale",
                &self.time_scale,
                0.25,
                4.0,
                "a factor in [0.25, 4]",
            ),
            (
                "states.by_speed.swing_hip_offset_deg",
                &self.swing_hip_offset_deg,
                -45.0,
                45.0,
                "an angle within ±45°",
            ),
        ];
        for (field, table, lo, hi, what) in tables {
            let Some(t) = table else { continue };
            check_speeds(file, field, t)?;
            for (i, p) in t.iter().enumerate() {
                if !(p[1].is_finite() && (lo..=hi).contains(&p[1])) {
                    return Err(Error::invalid(
                        file,
                        format!("{field}[{i}][1]"),
                        p[1],
                        format!("must be {what}"),
                    ));
                }
            }
        }
        Ok(())
    }
}

/// A table over speed: at least one point, speeds in (0, 10] m/s strictly increasing.
fn check_speeds(file: &Path, field: &str, t: &Curve) -> Result<()> {
    if t.is_empty() {
        return Err(Error::invalid(
            file,
            field,
            "0 points",
            "give at least one [m/s, value] point",
        ));
    }
    for (i, p) in t.iter().enumerate() {
        let faster = i == 0 || p[0] > t[i - 1][0];
        if !(p[0].is_finite() && p[0] > 0.0 && p[0] <= 10.0 && faster) {
            let why = "speeds must be in (0, 10] m/s and increase strictly";
            return Err(Error::invalid(file, format!("{field}[{i}][0]"), p[0], why));
        }
    }
    Ok(())
}

/// The trailing (push-off) leg in double support, clinical degrees. Its hip tracks a world-frame
/// thigh angle with the swing-hip gains scaled by `hip_gain_scale`; the front leg's stance hip holds
/// the torso, less the `torso_share` of the torso torque that the trailing hip applies.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PushOffTargets {
    /// World-frame thigh angle target, degrees (flexion +).
    pub hip_deg: f64,
    /// Knee flexion target, degrees.
    pub knee_deg: f64,
    /// Ankle dorsiflexion target, degrees (push-off: negative, plantarflexion).
    pub ankle_deg: f64,
    /// Factor on the swing-hip gains for the trailing hip (0: no thigh tracking).
    #[serde(default = "one")]
    pub hip_gain_scale: f64,
    /// Fraction of the torso torque applied through the trailing hip, in [0, 1].
    #[serde(default)]
    pub torso_share: f64,
}

fn one() -> f64 {
    1.0
}

/// Targets over the time since the last heel strike, which is the start of the stance leg's stance
/// and of the swing leg's swing: `[seconds, clinical degrees]` pairs, times strictly increasing
/// from 0, linear in between and held after the last point. With them the stance leg can flex its
/// knee in loading response, extend it in mid-stance and flex it again before the swing, and the
/// swing ankle can plantarflex at lift-off and come back to neutral, instead of one target per
/// state.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct StateCurves {
    /// Stance knee flexion target, degrees.
    #[serde(deserialize_with = "crate::input::pairs")]
    pub stance_knee_deg: Curve,
    /// Stance ankle dorsiflexion target, degrees.
    #[serde(deserialize_with = "crate::input::pairs")]
    pub stance_ankle_deg: Curve,
    /// Swing ankle dorsiflexion target, degrees (without it, the states' `swing_ankle_deg`); over
    /// the time since the lift-off, which is the strike without a push-off phase.
    #[serde(default, deserialize_with = "crate::input::optional_pairs")]
    pub swing_ankle_deg: Option<Curve>,
    /// Swing knee flexion target, degrees (without it, the states' `swing_knee_deg`); over the
    /// time since the lift-off, as `swing_ankle_deg`.
    #[serde(default, deserialize_with = "crate::input::optional_pairs")]
    pub swing_knee_deg: Option<Curve>,
}

/// Targets and balance gains of one SIMBICON state (degrees, clinical conventions).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct StateTargets {
    /// rad/m.
    pub c_d: f64,
    /// rad per m/s.
    pub c_v: f64,
    pub swing_hip_deg: f64,
    pub swing_knee_deg: f64,
    pub swing_ankle_deg: f64,
    pub stance_knee_deg: f64,
    pub stance_ankle_deg: f64,
}

/// PD gains per joint and for the torso.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Gains {
    pub torso: Pd,
    pub swing_hip: Pd,
    pub knee: Pd,
    pub ankle: Pd,
    /// Swing knee's own gains in the state machine (without them, `knee`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub swing_knee: Option<Pd>,
    /// Swing ankle's own gains in the state machine (without them, `ankle`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub swing_ankle: Option<Pd>,
    /// Stance (front) knee's own gains in the state machine (without them, `knee`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub stance_knee: Option<Pd>,
    /// Stance (front) ankle's own gains in the state machine (without them, `ankle`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub stance_ankle: Option<Pd>,
}

impl Gains {
    /// The stance (front) leg's [knee, ankle] gains in the state machine: its own, else the
    /// shared ones.
    pub fn stance_knee_ankle(&self) -> [Pd; 2] {
        [
            self.stance_knee.unwrap_or(self.knee),
            self.stance_ankle.unwrap_or(self.ankle),
        ]
    }

    /// The swing leg's [knee, ankle] gains in the state machine: its own, else the shared ones.
    pub fn swing_knee_ankle(&self) -> [Pd; 2] {
        [
            self.swing_knee.unwrap_or(self.knee),
            self.swing_ankle.unwrap_or(self.ankle),
        ]
    }
}

/// Symmetric torque limits, N·m.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TorqueLimits {
    pub hip_n_m: f64,
    pub knee_n_m: f64,
    pub ankle_n_m: f64,
}

/// SIMBICON-style balance feedback on the swing-hip target:
/// θ_d = θ_ref + c_d·d + c_v·(v − v_d), with d the horizontal distance from the stance ankle to the
/// centre of mass and v the COM velocity, both relative to the surface; and a slow position hold for
/// the treadmill, v_d = v_target + k_x·(x₀ − x_COM), saturated at ±`max_position_correction_m_per_s`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Balance {
    /// rad/m.
    pub c_d: f64,
    /// rad per m/s.
    pub c_v: f64,
    /// 1/s.
    pub position_gain_per_s: f64,
    /// m/s.
    pub max_position_correction_m_per_s: f64,
}

impl Gait {
    /// Reads and validates a gait file.
    pub fn load(file: &Path) -> Result<Gait> {
        let text = read_text(file)?;
        let gait: Gait = toml::from_str(&text)
            .map_err(|e| crate::input::parse_error(file, &text, "a gait", e.to_string()))?;
        gait.validate(file)?;
        Ok(gait)
    }

    /// Checks every value, table by table; the error names the field and the value. A field
    /// given as a table over speed is checked with the whole gait at each of its table's
    /// speeds: every check of a value is a bound or an order between values, which holds
    /// between two points if it holds at both (keep it so: a check that did not would need
    /// the speeds between points too).
    pub fn validate(&self, file: &Path) -> Result<()> {
        self.check_values(file)?;
        self.check_field_tables(file)
    }

    /// This gait as a walk at `speed` (m/s) uses it: each `[[states.by_speed.fields]]` field
    /// set to its table's value there (linear between points, held beyond the ends). Every
    /// path of a validated gait leads to a number; an unchecked gait's error names the
    /// entry.
    pub fn at_speed(&self, speed: f64) -> Result<Gait> {
        let fields = self.states.by_speed.iter().flat_map(|b| &b.fields);
        if fields.clone().next().is_none() {
            return Ok(self.clone());
        }
        let unchecked = |field: String, value: &dyn std::fmt::Display, why: &str| {
            Error::invalid(UNCHECKED_GAIT, field, value, why)
        };
        let mut value = GaitValue::of(self);
        for (i, f) in fields.enumerate() {
            let field = format!("states.by_speed.fields[{i}]");
            check_speeds(
                Path::new(UNCHECKED_GAIT),
                &format!("{field}.table"),
                &f.table,
            )?;
            value
                .set(&f.path, sample(&f.table, speed))
                .ok_or_else(|| unchecked(format!("{field}.path"), &f.path, NO_NUMBER))?;
        }
        value
            .gait()
            .map_err(|e| unchecked("states.by_speed.fields".into(), &speed, &e))
    }

    /// `[[states.by_speed.fields]]`: each path names a number of the gait outside
    /// `states.by_speed` and `[body]`, once; the gait at each table speed is valid, and an
    /// error there names the table that gives the invalid value.
    fn check_field_tables(&self, file: &Path) -> Result<()> {
        let Some(fields) = self.states.by_speed.as_ref().map(|b| &b.fields) else {
            return Ok(());
        };
        let value = GaitValue::of(self);
        for (i, f) in fields.iter().enumerate() {
            let field = format!("states.by_speed.fields[{i}].path");
            let reserved = ["states.by_speed", "body", "speed_m_per_s", "start"]
                .iter()
                .any(|r| f.path == *r || f.path.starts_with(&format!("{r}.")));
            if reserved {
                let why = "a table over speed cannot set the speed tables, the [body] reference, \
                           the gait's speed or its [start]";
                return Err(Error::invalid(file, field, &f.path, why));
            }
            if value.get(&f.path).is_none() {
                return Err(Error::invalid(file, field, &f.path, NO_NUMBER));
            }
            if fields[..i].iter().any(|g| path::same(&g.path, &f.path)) {
                let why = "the field has a table already";
                return Err(Error::invalid(file, field, &f.path, why));
            }
        }
        for (i, f) in fields.iter().enumerate() {
            for (j, p) in f.table.iter().enumerate() {
                let Err(e) = self.at_speed(p[0])?.check_values(file) else {
                    continue;
                };
                let Error::Invalid {
                    field,
                    value,
                    reason,
                    ..
                } = e
                else {
                    return Err(e);
                };
                let what = format!("{field} = {value}: {reason}");
                // The table that gives the invalid field, if another does.
                let giver = fields.iter().position(|g| path::same(&g.path, &field));
                return Err(match giver {
                    Some(k) if k != i => Error::invalid(
                        file,
                        format!("states.by_speed.fields[{k}].table"),
                        sample(&fields[k].table, p[0]),
                        format!(
                            "at {} m/s (a point of states.by_speed.fields[{i}]) it makes the \
                             gait invalid: {what}",
                            p[0]
                        ),
                    ),
                    _ => Error::invalid(
                        file,
                        format!("states.by_speed.fields[{i}].table[{j}][1]"),
                        p[1],
                        format!("at {} m/s the gait is invalid: {what}", p[0]),
                    ),
                });
            }
        }
        Ok(())
    }

    /// Every value as written, table by table.
    fn check_values(&self, file: &Path) -> Result<()> {
        self.check_cycle(file)?;
        self.states.check(file)?;
        self.gains.check(file)?;
        self.torque_limits.check(file)?;
        if let Some(body) = &self.body {
            body.check(file)?;
        }
        if let Some(start) = &self.start {
            start.check(file)?;
        }
        self.balance.check(file)
    }

    /// The top-level values: speed and trunk lean.
    fn check_cycle(&self, file: &Path) -> Result<()> {
        require_positive(file, "speed_m_per_s", self.speed_m_per_s)?;
        if !self.trunk_lean_deg.is_finite() || self.trunk_lean_deg.abs() > 45.0 {
            return Err(Error::invalid(
                file,
                "trunk_lean_deg",
                self.trunk_lean_deg,
                "must be within ±45°",
            ));
        }
        Ok(())
    }
}

impl States {
    /// The `[states]` table: times, lean feedback, each state's targets, the push-off phase and
    /// the stance and swing curves.
    fn check(&self, file: &Path) -> Result<()> {
        require_positive(file, "states.early_s", self.early_s)?;
        require_non_negative(file, "states.min_swing_s", self.min_swing_s)?;
        require_non_negative(file, "states.max_lean_change_deg", self.max_lean_change_deg)?;
        for (name, v) in [
            ("states.speed_gain", self.speed_gain),
            ("states.lean_gain", self.lean_gain),
            ("states.lean_integral_gain", self.lean_integral_gain),
        ] {
            check_finite(file, name, v)?;
        }
        require_non_negative(file, "states.late_s", self.late_s)?;
        if self.terminal.is_some() {
            require_positive(file, "states.late_s", self.late_s)?;
        }
        self.early.check(file, "early")?;
        self.late.check(file, "late")?;
        if let Some(t) = self.terminal {
            t.check(file, "terminal")?;
        }
        require_non_negative(file, "states.push_off_s", self.push_off_s)?;
        require_non_negative(file, "states.swing_hip_ramp_s", self.swing_hip_ramp_s)?;
        match &self.push_off {
            Some(po) => po.check(file)?,
            None if self.push_off_s > 0.0 => {
                return Err(Error::invalid(
                    file,
                    "states.push_off_s",
                    self.push_off_s,
                    "a double-support phase needs a [states.push_off] table of targets",
                ));
            }
            None => {}
        }
        if let Some(b) = &self.by_speed {
            b.check(file)?;
        }
        if let Some(sc) = &self.curves {
            sc.check(file)?;
        }
        Ok(())
    }
}

impl StateTargets {
    /// The `[states.STATE]` table: every feedback gain and target an angle within ±180°.
    fn check(&self, file: &Path, state: &str) -> Result<()> {
        for (name, v) in [
            ("c_d", self.c_d),
            ("c_v", self.c_v),
            ("swing_hip_deg", self.swing_hip_deg),
            ("swing_knee_deg", self.swing_knee_deg),
            ("swing_ankle_deg", self.swing_ankle_deg),
            ("stance_knee_deg", self.stance_knee_deg),
            ("stance_ankle_deg", self.stance_ankle_deg),
        ] {
            check_angle(file, format!("states.{state}.{name}"), v)?;
        }
        Ok(())
    }
}

impl PushOffTargets {
    /// The `[states.push_off]` table: targets within ±180°, a gain scale ≥ 0, a torso share in
    /// [0, 1].
    fn check(&self, file: &Path) -> Result<()> {
        for (name, v) in [
            ("hip_deg", self.hip_deg),
            ("knee_deg", self.knee_deg),
            ("ankle_deg", self.ankle_deg),
        ] {
            check_angle(file, format!("states.push_off.{name}"), v)?;
        }
        require_non_negative(file, "states.push_off.hip_gain_scale", self.hip_gain_scale)?;
        if !(0.0..=1.0).contains(&self.torso_share) {
            return Err(Error::invalid(
                file,
                "states.push_off.torso_share",
                self.torso_share,
                "must be a fraction in [0, 1]",
            ));
        }
        Ok(())
    }
}

impl StateCurves {
    /// The `[states.curves]` table: each curve over the time since the strike.
    fn check(&self, file: &Path) -> Result<()> {
        validate_time_curve(file, "states.curves.stance_knee_deg", &self.stance_knee_deg)?;
        validate_time_curve(
            file,
            "states.curves.stance_ankle_deg",
            &self.stance_ankle_deg,
        )?;
        if let Some(c) = &self.swing_ankle_deg {
            validate_time_curve(file, "states.curves.swing_ankle_deg", c)?;
        }
        if let Some(c) = &self.swing_knee_deg {
            validate_time_curve(file, "states.curves.swing_knee_deg", c)?;
        }
        Ok(())
    }
}

impl Gains {
    /// The `[gains]` table: every kp and kd given ≥ 0.
    fn check(&self, file: &Path) -> Result<()> {
        let required = [
            ("gains.torso", self.torso),
            ("gains.swing_hip", self.swing_hip),
            ("gains.knee", self.knee),
            ("gains.ankle", self.ankle),
        ];
        let per_role = [
            ("gains.swing_knee", self.swing_knee),
            ("gains.swing_ankle", self.swing_ankle),
            ("gains.stance_knee", self.stance_knee),
            ("gains.stance_ankle", self.stance_ankle),
        ];
        let given = per_role
            .into_iter()
            .filter_map(|(name, pd)| pd.map(|pd| (name, pd)));
        for (name, pd) in required.into_iter().chain(given) {
            require_non_negative(file, &format!("{name}.kp"), pd.kp)?;
            require_non_negative(file, &format!("{name}.kd"), pd.kd)?;
        }
        Ok(())
    }
}

impl TorqueLimits {
    /// The `[torque_limits]` table: every limit > 0, N·m.
    fn check(&self, file: &Path) -> Result<()> {
        require_positive(file, "torque_limits.hip_n_m", self.hip_n_m)?;
        require_positive(file, "torque_limits.knee_n_m", self.knee_n_m)?;
        require_positive(file, "torque_limits.ankle_n_m", self.ankle_n_m)
    }
}

impl Balance {
    /// The `[balance]` table: finite feedback gains, position gain and correction ≥ 0.
    fn check(&self, file: &Path) -> Result<()> {
        check_finite(file, "balance.c_d", self.c_d)?;
        check_finite(file, "balance.c_v", self.c_v)?;
        require_non_negative(
            file,
            "balance.position_gain_per_s",
            self.position_gain_per_s,
        )?;
        require_non_negative(
            file,
            "balance.max_position_correction_m_per_s",
            self.max_position_correction_m_per_s,
        )
    }
}

fn check_finite(file: &Path, field: &str, v: f64) -> Result<()> {
    if !v.is_finite() {
        return Err(Error::invalid(file, field, v, "must be finite"));
    }
    Ok(())
}

fn check_angle(file: &Path, field: String, v: f64) -> Result<()> {
    if !v.is_finite() || v.abs() > 180.0 {
        return Err(Error::invalid(
            file,
            field,
            v,
            "must be an angle within ±180°",
        ));
    }
    Ok(())
}

/// A curve over time since an event: at least one `[seconds, degrees]` point, the first at 0 s,
/// times strictly increasing, angles within ±180°.
fn validate_time_curve(file: &Path, field: &str, curve: &Curve) -> Result<()> {
    let first = curve.first().ok_or_else(|| {
        Error::invalid(
            file,
            field,
            "0 points",
            "a curve needs at least one [seconds, degrees] point",
        )
    })?;
    if first[0] != 0.0 {
        return Err(Error::invalid(
            file,
            format!("{field}[0][0]"),
            first[0],
            "the first point must be at 0 s",
        ));
    }
    for (i, w) in curve.windows(2).enumerate() {
        if w[1][0] <= w[0][0] || !w[1][0].is_finite() || w[0][0].is_nan() {
            return Err(Error::invalid(
                file,
                format!("{field}[{}]", i + 1),
                format!("[{}, {}]", w[1][0], w[1][1]),
                "times must increase strictly",
            ));
        }
    }
    for (i, p) in curve.iter().enumerate() {
        if !p[1].is_finite() || p[1].abs() > 180.0 {
            return Err(Error::invalid(
                file,
                format!("{field}[{i}][1]"),
                p[1],
                "must be an angle within ±180°",
            ));
        }
    }
    Ok(())
}

/// Linear interpolation of a curve at `x` (clamped to the curve's ends).
pub fn sample(curve: &Curve, x: f64) -> f64 {
    let first = curve[0];
    let last = curve[curve.len() - 1];
    if x <= first[0] {
        return first[1];
    }
    if x >= last[0] {
        return last[1];
    }
    let i = curve.partition_point(|p| p[0] <= x);
    let (a, b) = (curve[i - 1], curve[i]);
    a[1] + (b[1] - a[1]) * (x - a[0]) / (b[0] - a[0])
}

#[cfg(test)]
mod tests {
    use super::*;

    fn default_gait() -> Gait {
        Gait::load(Path::new("gaits/walk.toml")).expect("the default gait loads")
    }

    #[test]
    fn a_negative_swing_hip_ramp_is_rejected_by_name() {
        let mut gait = default_gait();
        gait.states.swing_hip_ramp_s = -0.05;
        let err = gait.validate(Path::new("g.toml")).unwrap_err().to_string();
        assert!(
            err.contains("g.toml")
                && err.contains("states.swing_hip_ramp_s")
                && err.contains("-0.05"),
            "{err}"
        );
    }

    #[test]
    fn a_negative_push_off_time_is_rejected_by_name() {
        let mut gait = default_gait();
        let st = &mut gait.states;
        st.push_off_s = -0.1;
        st.push_off = Some(PushOffTargets {
            hip_deg: 10.0,
            knee_deg: 35.0,
            ankle_deg: -20.0,
            hip_gain_scale: 1.0,
            torso_share: 0.0,
        });
        let err = gait.validate(Path::new("g.toml")).unwrap_err().to_string();
        assert!(
            err.contains("states.push_off_s") && err.contains("-0.1"),
            "{err}"
        );
    }

    #[test]
    fn a_push_off_time_needs_push_off_targets() {
        let mut gait = default_gait();
        gait.states.push_off = None;
        gait.states.push_off_s = 0.1;
        let err = gait.validate(Path::new("g.toml")).unwrap_err().to_string();
        assert!(
            err.contains("states.push_off_s") && err.contains("[states.push_off]"),
            "{err}"
        );
    }

    /// `text` with `line` inserted after its first line that starts with `start`.
    fn after_line(text: &str, start: &str, line: &str) -> String {
        let mut out: Vec<&str> = text.lines().collect();
        let at = out.iter().position(|l| l.starts_with(start)).expect(start);
        out.insert(at + 1, line);
        out.join("\n")
    }

    #[test]
    fn per_role_gains_are_optional_and_checked_by_name() {
        assert_eq!(default_gait().gains.swing_knee, None);
        let text = std::fs::read_to_string("gaits/walk.toml").unwrap();
        let text = format!(
            "{text}\n[gains.swing_knee]\nkp = 80.0\nkd = 4.0\n\n[gains.swing_ankle]\nkp = 30.0\nkd = -1.0\n"
        );
        let gait: Gait = toml::from_str(&text).unwrap();
        assert_eq!(gait.gains.swing_knee, Some(Pd { kp: 80.0, kd: 4.0 }));
        let err = gait.validate(Path::new("g.toml")).unwrap_err().to_string();
        assert!(
            err.contains("gains.swing_ankle.kd") && err.contains("-1"),
            "{err}"
        );
        let mut gait = default_gait();
        gait.gains.stance_knee = Some(Pd {
            kp: f64::NAN,
            kd: 1.0,
        });
        let err = gait.validate(Path::new("g.toml")).unwrap_err().to_string();
        assert!(err.contains("gains.stance_knee.kp"), "{err}");
    }

    /// Field tables by (path, `[m/s, value]` points).
    type Tables<'a> = &'a [(&'a str, &'a [[f64; 2]])];

    /// The default gait with `fields` as its `[[states.by_speed.fields]]`.
    fn with_field_tables(fields: Tables) -> Gait {
        let mut gait = default_gait();
        gait.states.by_speed.as_mut().unwrap().fields = fields
            .iter()
            .map(|(path, table)| FieldTable {
                path: path.to_string(),
                table: table.to_vec(),
            })
            .collect();
        gait
    }

    /// At its target speed a walk's gait holds each field table's value (linear between
    /// points, held beyond the ends); every other number is as written.
    #[test]
    fn a_field_given_over_speed_reads_its_table_at_the_walks_speed() {
        // The default's numbers as written, without its own field tables.
        let base = with_field_tables(&[]);
        assert_eq!(base.at_speed(1.2).unwrap(), base);
        let tabled = with_field_tables(&[
            ("states.early.swing_hip_deg", &[[1.0, 20.0], [1.4, 16.0]]),
            ("states.curves.stance_knee_deg[1][1]", &[[1.2, 12.0]]),
        ]);
        tabled.validate(Path::new("g.toml")).unwrap();
        for (v, hip) in [
            (0.8, 20.0),
            (1.0, 20.0),
            (1.1, 19.0),
            (1.4, 16.0),
            (1.6, 16.0),
        ] {
            let mut g = tabled.at_speed(v).unwrap();
            let knee = &mut g.states.curves.as_mut().unwrap().stance_knee_deg[1][1];
            assert_eq!(*knee, 12.0, "at {v} m/s");
            *knee = base.states.curves.as_ref().unwrap().stance_knee_deg[1][1];
            let early = &mut g.states.early.swing_hip_deg;
            assert!((*early - hip).abs() < 1e-12, "at {v} m/s: {early}");
            *early = base.states.early.swing_hip_deg;
            g.states.by_speed = base.states.by_speed.clone();
            assert_eq!(g, base, "at {v} m/s");
        }
    }

    /// Each case's gait is refused, the error holding every part and the file's name.
    fn assert_refused(cases: &[(Tables, &[&str])]) {
        for (fields, parts) in cases {
            let err = with_field_tables(fields)
                .validate(Path::new("g.toml"))
                .unwrap_err()
                .to_string();
            for part in parts.iter().chain(&["g.toml"]) {
                assert!(err.contains(part), "{part:?} not in {err}");
            }
        }
    }

    /// A field table's path is checked, and the error names the entry.
    #[test]
    fn field_table_paths_are_checked_by_name() {
        assert_refused(&[
            (
                &[("states.early.swing_hip", &[[1.2, 1.0]])],
                &[
                    "states.by_speed.fields[0].path",
                    "states.early.swing_hip",
                    "no number",
                ],
            ),
            (
                &[("description", &[[1.2, 1.0]])],
                &["states.by_speed.fields[0].path", "no number"],
            ),
            (
                &[("states.by_speed.time_scale[0][1]", &[[1.2, 1.0]])],
                &[
                    "states.by_speed.fields[0].path",
                    "cannot set the speed tables",
                ],
            ),
            (
                &[("body.mass_kg", &[[1.2, 70.0]])],
                &["states.by_speed.fields[0].path", "body.mass_kg"],
            ),
            (
                &[
                    ("states.early_s", &[[1.2, 0.2]]),
                    ("states.early_s", &[[1.4, 0.2]]),
                ],
                &["states.by_speed.fields[1].path", "has a table already"],
            ),
            // The same field written two ways.
            (
                &[
                    ("states.curves.stance_knee_deg[1][1]", &[[1.2, 10.0]]),
                    ("states.curves.stance_knee_deg[01][1]", &[[1.4, 12.0]]),
                ],
                &["states.by_speed.fields[1].path", "has a table already"],
            ),
        ]);
    }

    /// A field table's speeds and values are checked, and the error names the entry that gives
    /// the invalid value.
    #[test]
    fn field_table_points_are_checked_by_name() {
        assert_refused(&[
            (
                &[("states.early_s", &[])],
                &["states.by_speed.fields[0].table", "0 points"],
            ),
            (
                &[("states.early_s", &[[1.2, 0.2], [1.0, 0.2]])],
                &["states.by_speed.fields[0].table[1][0]", "increase strictly"],
            ),
            (
                &[("states.early_s", &[[1.0, 0.2], [1.2, -0.1]])],
                &[
                    "states.by_speed.fields[0].table[1][1]",
                    "-0.1",
                    "at 1.2 m/s",
                    "states.early_s",
                ],
            ),
            // A valid point of one table where another gives the invalid value: the other is
            // named.
            (
                &[
                    ("states.early.swing_hip_deg", &[[1.0, 20.0]]),
                    ("states.early_s", &[[1.4, -0.1]]),
                ],
                &[
                    "states.by_speed.fields[1].table",
                    "-0.1",
                    "a point of states.by_speed.fields[0]",
                ],
            ),
        ]);
    }

    /// A gait built in code is not checked: a bad table is an error naming it, not a panic.
    #[test]
    fn an_unchecked_gait_with_a_bad_table_is_an_error() {
        let bad_path = with_field_tables(&[("states.early.swing_hip", &[[1.2, 1.0]])]);
        let empty = with_field_tables(&[("states.early_s", &[])]);
        for (gait, part) in [
            (bad_path, "states.by_speed.fields[0].path"),
            (empty, "states.by_speed.fields[0].table"),
        ] {
            let err = gait.at_speed(1.2).unwrap_err().to_string();
            assert!(err.contains(part) && err.contains("unchecked"), "{err}");
        }
    }

    #[test]
    fn push_off_fields_are_optional_in_the_file() {
        // The default has a push-off phase; without its two optional fields they default.
        let text = std::fs::read_to_string("gaits/walk.toml").unwrap();
        let kept: Vec<&str> = text
            .lines()
            .filter(|l| !l.starts_with("hip_gain_scale") && !l.starts_with("torso_share"))
            .collect();
        let gait: Gait = toml::from_str(&kept.join("\n")).unwrap();
        gait.validate(Path::new("g.toml")).unwrap();
        let po = gait.states.push_off.unwrap();
        assert_eq!((po.hip_gain_scale, po.torso_share), (1.0, 0.0));
        assert!(gait.states.push_off_s > 0.0);
        // A gait with neither field has no push-off.
        let text = std::fs::read_to_string("gaits/walk_fastest.toml").unwrap();
        assert!(!text.contains("push_off"));
        let text = after_line(&text, "late_s = ", "push_off_s = 0.0");
        let gait: Gait = toml::from_str(&text).unwrap();
        gait.validate(Path::new("g.toml")).unwrap();
        assert!(gait.states.push_off.is_none() && gait.states.push_off_s == 0.0);
    }
}
