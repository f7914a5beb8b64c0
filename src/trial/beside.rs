//! Simulation beside measurement: the shipped trials' heel strikes beside the simulated walks' at
//! the nearest speed (heel velocity at contact, knee angle, cadence, speed, vertical GRF shape).
//! The main job prints this table; it is how the walking is judged.

use super::report::TrialAnalysis;
use crate::error::{Error, Result};
use crate::realism::{GrfShape, grf_shape};
use crate::sim::summary::StartUp;
use std::fmt::Write;
use std::path::Path;

/// Mean and population standard deviation of a quantity over strikes.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Spread {
    pub mean: f64,
    pub std: f64,
}

impl Spread {
    /// Of `v`; `None` for no values.
    fn of(v: &[f64]) -> Option<Spread> {
        let s = crate::sweep::Stat::of(v)?;
        Some(Spread {
            mean: s.mean,
            std: s.std,
        })
    }
}

/// One row of the table: a trial or a simulated walk.
#[derive(Debug, Clone)]
pub struct GaitFacts {
    /// The trial's file name, or the walk's run id.
    pub source: String,
    pub speed_m_per_s: Option<f64>,
    pub cadence_steps_per_min: Option<f64>,
    /// Heel strikes summarised.
    pub strikes: usize,
    /// Heel velocity just before contact, forward and up, m/s.
    pub heel_forward_m_per_s: Option<Spread>,
    pub heel_up_m_per_s: Option<Spread>,
    /// Striking knee flexion at contact, deg.
    pub knee_deg: Option<Spread>,
    /// Vertical GRF shape over whole stances, BW.
    pub grf: Option<GrfShape>,
}

/// A trial's facts: its strikes (all detections) and its plate stances' GRF shape.
pub fn trial_facts(a: &TrialAnalysis) -> GaitFacts {
    let r = &a.report;
    let heel = |i: usize| -> Vec<f64> {
        r.strikes
            .iter()
            .map(|s| s.heel_velocity_m_per_s[i])
            .collect()
    };
    let knee: Vec<f64> = r
        .strikes
        .iter()
        .filter_map(|s| s.posture_deg.get("front_knee_deg").copied())
        .collect();
    GaitFacts {
        source: file_name(&r.file),
        speed_m_per_s: r.speed_m_per_s,
        cadence_steps_per_min: r.cadence_steps_per_min,
        strikes: r.strikes.len(),
        heel_forward_m_per_s: Spread::of(&heel(0)),
        heel_up_m_per_s: Spread::of(&heel(1)),
        knee_deg: Spread::of(&knee),
        grf: plate_grf(a),
    }
}

/// The GRF shape of the trial's plate stances: each plate's vertical force (below the contact
/// threshold read as 0, the unloaded plate's baseline) from each plate strike on it.
fn plate_grf(a: &TrialAnalysis) -> Option<GrfShape> {
    let r = &a.report;
    let weight_n = r.subject.mass_kg * crate::engine::GRAVITY_M_PER_S2;
    let all: Vec<f64> = r.strikes.iter().map(|s| s.time_s).collect();
    let mut shapes = Vec::new();
    for (k, series) in a.plates.iter().enumerate() {
        let own: Vec<f64> = r
            .strikes
            .iter()
            .filter(|s| s.plate == Some(k))
            .map(|s| s.time_s)
            .collect();
        let trace: Vec<(f64, f64)> = series
            .force_n
            .iter()
            .enumerate()
            .map(|(i, f)| {
                let fz = if f[2] > r.threshold_n { f[2] } else { 0.0 };
                (a.trial.analog_time_s(i), fz)
            })
            .collect();
        if let Some(s) = grf_shape(&trace, &own, &all, weight_n) {
            shapes.push(s);
        }
    }
    combine(&shapes)
}

/// Stance-weighted mean of several shapes.
fn combine(shapes: &[GrfShape]) -> Option<GrfShape> {
    let n: usize = shapes.iter().map(|s| s.stances).sum();
    if n == 0 {
        return None;
    }
    let mean = |f: fn(&GrfShape) -> f64| {
        shapes.iter().map(|s| f(s) * s.stances as f64).sum::<f64>() / n as f64
    };
    Some(GrfShape {
        stances: n,
        first_peak_bw: mean(|s| s.first_peak_bw),
        valley_bw: mean(|s| s.valley_bw),
        second_peak_bw: mean(|s| s.second_peak_bw),
        two_humped: shapes.iter().map(|s| s.two_humped).sum(),
        stance_s: mean(|s| s.stance_s),
    })
}

/// A simulated walk's facts from its run folder (`run.json`, `strikes.jsonl`): settled heel
/// strikes only (after the start-up of [`StartUp::DEFAULT`]; a ball first contact is a toe
/// strike, a landing after a bounce is not a strike).
pub fn walk_facts(run: &Path) -> Result<GaitFacts> {
    let read = |name: &str| {
        let file = run.join(name);
        std::fs::read_to_string(&file).map_err(|source| Error::Read { file, source })
    };
    let json: serde_json::Value =
        serde_json::from_str(&read("run.json")?).map_err(|e| Error::Parse {
            file: run.join("run.json"),
            message: e.to_string(),
        })?;
    let (mut fwd, mut up, mut knee) = (Vec::new(), Vec::new(), Vec::new());
    for line in read("strikes.jsonl")?.lines() {
        let Ok(s) = serde_json::from_str::<serde_json::Value>(line) else {
            continue;
        };
        let index = s["index"].as_u64().map_or(0, |i| i as usize);
        let time_s = s["time_s"].as_f64().unwrap_or(0.0);
        let first_impact = s["impact"].as_str().is_none_or(|i| i == "first");
        if s["first_contact"] == "ball"
            || !first_impact
            || !StartUp::DEFAULT.is_settled(index, time_s)
        {
            continue;
        }
        let v = &s["heel_velocity_relative_m_per_s"];
        if let (Some(x), Some(y)) = (v[0].as_f64(), v[1].as_f64()) {
            fwd.push(x);
            up.push(y);
        }
        if let Some(k) = s["posture_deg"]["front_knee_deg"].as_f64() {
            knee.push(k);
        }
    }
    let grf = serde_json::from_value::<GrfShape>(json["vertical_grf"].clone()).ok();
    Ok(GaitFacts {
        source: file_name(run),
        speed_m_per_s: json["mean_com_speed_relative_m_per_s"].as_f64(),
        cadence_steps_per_min: json["cadence_steps_per_min"].as_f64(),
        strikes: fwd.len(),
        heel_forward_m_per_s: Spread::of(&fwd),
        heel_up_m_per_s: Spread::of(&up),
        knee_deg: Spread::of(&knee),
        grf,
    })
}

fn file_name(p: &Path) -> String {
    p.file_name().map_or_else(
        || p.display().to_string(),
        |n| n.to_string_lossy().into_owned(),
    )
}

/// The table: each trial, then the simulated ground walk nearest its speed.
pub fn beside_table(rows: &[(GaitFacts, Option<GaitFacts>)]) -> String {
    let mut s = String::from(
        "Measured heel strikes (shipped trials) beside the simulated walks on the ground at the \
         nearest speed\n",
    );
    let _ = writeln!(
        s,
        "  {:<30} {:>6} {:>8} {:>4} {:>13} {:>13} {:>11}  {:>22}",
        "source",
        "m/s",
        "steps/mn",
        "n",
        "heel fwd m/s",
        "heel up m/s",
        "knee°",
        "GRF peak/valley/peak BW"
    );
    for (trial, walk) in rows {
        line(&mut s, trial);
        match walk {
            Some(w) => line(&mut s, w),
            None => {
                let _ = writeln!(s, "  {:<30} (no simulated walk near this speed)", "");
            }
        }
    }
    s
}

fn line(s: &mut String, f: &GaitFacts) {
    let num = |v: Option<f64>, d: usize| v.map_or("n/a".into(), |v| format!("{v:.d$}"));
    let spread = |v: Option<Spread>, d: usize| {
        v.map_or("n/a".into(), |v| format!("{:.d$}±{:.d$}", v.mean, v.std))
    };
    let grf = f.grf.as_ref().map_or("n/a".into(), |g| {
        format!(
            "{:.2}/{:.2}/{:.2} ({})",
            g.first_peak_bw, g.valley_bw, g.second_peak_bw, g.stances
        )
    });
    let _ = writeln!(
        s,
        "  {:<30} {:>6} {:>8} {:>4} {:>13} {:>13} {:>11}  {:>22}",
        f.source,
        num(f.speed_m_per_s, 2),
        num(f.cadence_steps_per_min, 1),
        f.strikes,
        spread(f.heel_forward_m_per_s, 2),
        spread(f.heel_up_m_per_s, 2),
        spread(f.knee_deg, 1),
        grf
    );
}
