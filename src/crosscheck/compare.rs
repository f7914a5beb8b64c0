//! Engine against closed form: one row per quantity.

use super::experiment::EngineMeasurement;
use super::law::LawReport;
use crate::impulse::analysis::LawResult;
use crate::impulse::{JOINTS, Law};
use nalgebra::Vector2;
use serde::Serialize;
use std::collections::BTreeMap;

/// One compared quantity.
#[derive(Debug, Clone, Serialize)]
pub struct Row {
    /// What is compared (and against which law).
    pub quantity: String,
    /// Closed-form value (N·s or m/s; for vector rows the magnitude).
    pub closed_form: f64,
    /// Engine value (for vector rows the magnitude).
    pub engine: f64,
    /// (engine − closed form) / |closed form| for scalar rows (for a velocity whose closed-form
    /// value is zero, / the heel's approach speed); |engine − closed form| / |closed form|
    /// (vector difference) for vector rows.
    #[serde(rename = "relative_error_fraction")]
    pub relative_error: f64,
}

fn scalar(quantity: impl Into<String>, closed_form: f64, engine: f64) -> Row {
    Row {
        quantity: quantity.into(),
        closed_form,
        engine,
        relative_error: (engine - closed_form) / closed_form.abs(),
    }
}

/// A velocity row: the error is relative to the closed-form value, or to the heel's approach
/// speed `scale` where that value is (nearly) zero (e.g. −e·v_n for e = 0).
fn velocity(quantity: impl Into<String>, closed_form: f64, engine: f64, scale: f64) -> Row {
    let denominator = if closed_form.abs() > 1e-3 * scale {
        closed_form.abs()
    } else {
        scale
    };
    Row {
        quantity: quantity.into(),
        closed_form,
        engine,
        relative_error: (engine - closed_form) / denominator,
    }
}

fn vector(quantity: impl Into<String>, closed_form: Vector2<f64>, engine: Vector2<f64>) -> Row {
    Row {
        quantity: quantity.into(),
        closed_form: closed_form.norm(),
        engine: engine.norm(),
        relative_error: (engine - closed_form).norm() / closed_form.norm(),
    }
}

/// Below this fraction of the heel impulse a law's impulse counts as zero (a lifted support
/// ball: exactly zero under `unilateral`).
pub const NEGLIGIBLE_FRACTION: f64 = 1e-2;

/// A vector row whose error is relative to the law's value, or to the heel impulse `heel` (the
/// impact's scale) where the law's value is below [`NEGLIGIBLE_FRACTION`] of it.
fn vector_scaled(
    quantity: impl Into<String>,
    closed_form: Vector2<f64>,
    engine: Vector2<f64>,
    heel: f64,
) -> Row {
    let denominator = if closed_form.norm() >= NEGLIGIBLE_FRACTION * heel {
        closed_form.norm()
    } else {
        heel
    };
    Row {
        quantity: quantity.into(),
        closed_form: closed_form.norm(),
        engine: engine.norm(),
        relative_error: (engine - closed_form).norm() / denominator,
    }
}

fn v(a: [f64; 2]) -> Vector2<f64> {
    Vector2::new(a[0], a[1])
}

/// What a law says of the impact, in the engine measurement's terms (world frame, on the body).
#[derive(Debug, Clone)]
pub struct Reference {
    /// The law's name in the rows (`engine law`, `unilateral`).
    pub law: String,
    /// Heel impulse, N·s.
    pub heel: Vector2<f64>,
    /// Heel velocity relative to the surface after the impact, m/s.
    pub heel_velocity_after_relative: Vector2<f64>,
    /// The support foot's contact impulse, N·s.
    pub support: Vector2<f64>,
    /// Internal impulse at every site of `JOINTS`, N·s.
    pub internal: BTreeMap<String, Vector2<f64>>,
}

impl Reference {
    /// The reference of a closed-form law result named `law`.
    pub fn of_law(law: &str, result: &LawResult) -> Reference {
        Reference {
            law: law.into(),
            heel: v(result.external.vector),
            heel_velocity_after_relative: v(result.heel_velocity_after_relative),
            support: v(result.internal["support_contact"].vector),
            internal: JOINTS
                .iter()
                .map(|j| (j.to_string(), v(result.internal[*j].vector)))
                .collect(),
        }
    }

    /// The reference of a `unilateral` law report.
    pub fn of_unilateral(law: &str, report: &LawReport) -> Reference {
        Reference {
            law: law.into(),
            heel: v(report.heel_impulse),
            heel_velocity_after_relative: v(report.heel_velocity_after_relative),
            support: v(report.internal["support_contact"]),
            internal: JOINTS
                .iter()
                .map(|j| (j.to_string(), v(report.internal[*j])))
                .collect(),
        }
    }
}

/// The rows of one engine measurement against `reference`: the heel's impulse (normal,
/// tangential unless `frictionless`, vector), its velocity after, the support contact and every
/// internal impulse (vector rows relative to the law's value, or to the heel impulse where the
/// law's value is negligible). `approach`: the heel's normal velocity relative to the surface
/// before impact (< 0), for the velocity rows' scale.
pub fn rows_against(
    reference: &Reference,
    engine: &EngineMeasurement,
    approach: f64,
    frictionless: bool,
) -> Vec<Row> {
    let law = &reference.law;
    let heel = v(engine.heel_impulse);
    let scale = reference.heel.norm();
    let mut out = vec![scalar(
        format!("heel F_n ({law})"),
        reference.heel.y,
        heel.y,
    )];
    if !frictionless {
        out.push(scalar(
            format!("heel F_t ({law})"),
            reference.heel.x,
            heel.x,
        ));
        out.push(vector(format!("heel F ({law})"), reference.heel, heel));
    }
    let after = v(engine.heel_velocity_after_relative);
    out.push(velocity(
        format!("heel v_n after rel ({law})"),
        reference.heel_velocity_after_relative.y,
        after.y,
        approach.abs(),
    ));
    out.push(velocity(
        format!("heel v_t after rel ({law})"),
        reference.heel_velocity_after_relative.x,
        after.x,
        approach.abs(),
    ));
    out.push(vector_scaled(
        format!("support impulse ({law})"),
        reference.support,
        v(engine.support_impulse),
        scale,
    ));
    for joint in JOINTS {
        out.push(vector_scaled(
            format!("internal {joint} ({law})"),
            reference.internal[joint],
            v(engine.internal[joint]),
            scale,
        ));
    }
    if let Some(r) = engine.momentum_residual {
        out.push(Row {
            quantity: "engine momentum residual / |heel F|".into(),
            closed_form: 0.0,
            engine: v(r).norm(),
            relative_error: v(r).norm() / scale,
        });
        for joint in JOINTS {
            out.push(vector_scaled(
                format!("{joint} from support ({law})"),
                reference.internal[joint],
                v(engine.internal_from_support[joint]),
                scale,
            ));
        }
    }
    out
}

/// The comparison rows of one engine measurement against the closed-form laws (`laws` as the
/// `impulse` command reports them; `engine` must be present, `normal` and `paper` are used when
/// present). `approach` is the heel's normal velocity relative to the surface before impact (< 0),
/// `restitution` the scenario's e, `frictionless` whether μ = 0.
pub fn rows(
    laws: &BTreeMap<String, LawResult>,
    engine: &EngineMeasurement,
    approach: f64,
    restitution: f64,
    frictionless: bool,
) -> Vec<Row> {
    let mut out = Vec::new();
    let reference = &laws[Law::Engine.name()];
    let heel = v(engine.heel_impulse);
    out.push(scalar(
        "heel F_n (engine law)",
        reference.external.normal,
        heel.y,
    ));
    if !frictionless {
        out.push(scalar(
            "heel F_t (engine law)",
            reference.external.tangential,
            heel.x,
        ));
        out.push(vector(
            "heel F (engine law)",
            v(reference.external.vector),
            heel,
        ));
    }
    if frictionless && let Some(normal) = laws.get("normal") {
        out.push(scalar(
            "heel F_n (normal law, eq 10)",
            normal.external.normal,
            heel.y,
        ));
    }
    out.push(velocity(
        "heel v_n after rel (−e·v_n)",
        -restitution * approach,
        engine.heel_velocity_after_relative[1],
        approach.abs(),
    ));
    out.push(velocity(
        "heel v_t after rel (engine law)",
        reference.heel_velocity_after_relative[0],
        engine.heel_velocity_after_relative[0],
        approach.abs(),
    ));
    out.push(vector(
        "support impulse (engine law)",
        v(reference.internal["support_contact"].vector),
        v(engine.support_impulse),
    ));
    for joint in JOINTS {
        out.push(vector(
            format!("internal {joint} (engine law)"),
            v(reference.internal[joint].vector),
            v(engine.internal[joint]),
        ));
    }
    if let Some(paper) = laws.get("paper") {
        out.push(scalar(
            "heel F_n (paper law)",
            paper.external.normal,
            heel.y,
        ));
        out.push(scalar(
            "heel F_t (paper law)",
            paper.external.tangential,
            heel.x,
        ));
    }
    out
}
