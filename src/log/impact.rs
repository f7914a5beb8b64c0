//! `/impacts`: one message per heel strike: the closed-form impulses under every law, what the
//! engine did, and how far the two are apart. Every key names its unit (serde renames of the
//! fields; an object's unit, e.g. `external_n_s`, covers its `x`, `y` and `magnitude`).

use super::topic::{LogMessage, Topic};
use crate::impulse::analysis::LawOutcome;
use crate::impulse::{ImpactSystem, Law, Regime, evaluate_law};
use nalgebra::Vector2;
use serde::{Deserialize, Serialize};

/// A 2-vector, world frame (velocity m/s).
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct Vec2 {
    pub x: f64,
    pub y: f64,
}

impl From<Vector2<f64>> for Vec2 {
    fn from(v: Vector2<f64>) -> Vec2 {
        Vec2 { x: v.x, y: v.y }
    }
}

/// An impulse, world frame, N·s, with its magnitude.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct Impulse {
    pub x: f64,
    pub y: f64,
    pub magnitude: f64,
}

impl From<Vector2<f64>> for Impulse {
    fn from(v: Vector2<f64>) -> Impulse {
        Impulse {
            x: v.x,
            y: v.y,
            magnitude: v.norm(),
        }
    }
}

/// The internal impulse at every joint (what the inner segment exerts on the outer one), N·s;
/// the roles of `crate::impulse::JOINTS`.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct JointImpulses {
    pub support_contact: Impulse,
    pub support_ankle: Impulse,
    pub support_knee: Impulse,
    pub support_hip: Impulse,
    pub front_hip: Impulse,
    pub front_knee: Impulse,
    pub front_ankle: Impulse,
}

impl JointImpulses {
    /// From impulses in `JOINTS` order.
    pub fn from_array(v: &[Vector2<f64>; 7]) -> JointImpulses {
        JointImpulses {
            support_contact: v[0].into(),
            support_ankle: v[1].into(),
            support_knee: v[2].into(),
            support_hip: v[3].into(),
            front_hip: v[4].into(),
            front_knee: v[5].into(),
            front_ankle: v[6].into(),
        }
    }
}

/// What one law predicts.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct LawImpulses {
    /// External impulse on the heel, N·s (`external_n_s`).
    #[serde(rename = "external_n_s")]
    pub external: Impulse,
    /// `not_applicable`, `stick`, `slide` or `ill_posed`.
    pub regime: RegimeName,
    /// Internal impulse at every joint, N·s (`internal_n_s`).
    #[serde(rename = "internal_n_s")]
    pub internal: JointImpulses,
}

/// A [`Regime`] as logged.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum RegimeName {
    #[default]
    NotApplicable,
    Stick,
    Slide,
    IllPosed,
}

impl From<Regime> for RegimeName {
    fn from(r: Regime) -> RegimeName {
        match r {
            Regime::NotApplicable => RegimeName::NotApplicable,
            Regime::Stick => RegimeName::Stick,
            Regime::Slide => RegimeName::Slide,
            Regime::IllPosed => RegimeName::IllPosed,
        }
    }
}

impl From<&LawOutcome> for LawImpulses {
    fn from(o: &LawOutcome) -> LawImpulses {
        LawImpulses {
            external: o.external.vector.into(),
            regime: o.external.regime.into(),
            internal: JointImpulses::from_array(&o.internal),
        }
    }
}

/// Every closed-form law at one strike.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct ImpactLaws {
    pub paper: LawImpulses,
    pub normal: LawImpulses,
    pub stick: LawImpulses,
    pub coulomb: LawImpulses,
    pub engine: LawImpulses,
}

impl ImpactLaws {
    /// Evaluates every law on `system` for heel velocity `v_rel` relative to the surface (m/s),
    /// restitution `e` and friction `mu`.
    pub fn evaluate(system: &ImpactSystem, v_rel: Vector2<f64>, e: f64, mu: f64) -> ImpactLaws {
        ImpactLaws::from_outcomes(|l| evaluate_law(system, l, v_rel, e, mu))
    }

    /// The laws from their outcomes, `outcome(law)` called once per law.
    pub fn from_outcomes(outcome: impl Fn(Law) -> LawOutcome) -> ImpactLaws {
        let law = |l: Law| LawImpulses::from(&outcome(l));
        ImpactLaws {
            paper: law(Law::Paper),
            normal: law(Law::Normal),
            stick: law(Law::Stick),
            coulomb: law(Law::Coulomb),
            engine: law(Law::Engine),
        }
    }

    /// One law's impulses.
    pub fn get(&self, law: Law) -> &LawImpulses {
        match law {
            Law::Paper => &self.paper,
            Law::Normal => &self.normal,
            Law::Stick => &self.stick,
            Law::Coulomb => &self.coulomb,
            Law::Engine => &self.engine,
        }
    }
}

/// What the engine did at a strike.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct EngineImpulses {
    /// Heel contact impulse integrated over the impact window, N·s (`external_n_s`).
    #[serde(rename = "external_n_s")]
    pub external: Impulse,
    /// Joint impulses from the segments' momentum change over the window, N·s (`internal_n_s`).
    #[serde(rename = "internal_n_s")]
    pub internal: JointImpulses,
    /// Length of the impact window, s (`window_s`).
    #[serde(rename = "window_s")]
    pub window: f64,
}

/// The engine against the law it follows.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct CrossCheck {
    /// The law compared with (normally `engine`).
    pub law: String,
    /// |engine − law| / |law| of the external impulse, a fraction (`relative_error_fraction`).
    #[serde(rename = "relative_error_fraction")]
    pub relative_error: f64,
}

/// One heel strike.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct ImpactMessage {
    /// Strike number in the run, from 0.
    pub strike: u32,
    /// Simulated time of the strike, s (`time_s`).
    #[serde(rename = "time_s")]
    pub time: f64,
    /// `right` or `left`: the striking foot.
    pub foot: String,
    /// `ground`, `belt_kinematic` or `belt_inertial`.
    pub surface: String,
    /// Belt mass, kg; 0 unless `belt_inertial`.
    pub belt_mass_kg: f64,
    /// Coefficient of restitution and Coulomb friction coefficient of the heel contact.
    pub restitution: f64,
    pub friction: f64,
    /// Heel velocity relative to the surface just before impact, world axes, m/s
    /// (`heel_velocity_relative_m_per_s`).
    #[serde(rename = "heel_velocity_relative_m_per_s")]
    pub heel_velocity_relative: Vec2,
    pub laws: ImpactLaws,
    pub engine: EngineImpulses,
    pub cross_check: CrossCheck,
}

impl LogMessage for ImpactMessage {
    const TOPIC: Topic = Topic::Impacts;
}
