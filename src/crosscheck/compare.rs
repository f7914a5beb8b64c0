//! Engine against closed form: one row per quantity.

use super::experiment::EngineMeasurement;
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

fn v(a: [f64; 2]) -> Vector2<f64> {
    Vector2::new(a[0], a[1])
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
