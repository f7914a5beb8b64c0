//! The measured subjects beside the optimum: at every plate strike of a C3D trial, the subject's
//! own posture (closed by the problem's solved angle) and heel velocity make a strike of the
//! same problem on the subject's body, and the optimiser runs from it. What is reported is where
//! the subject stands: the objective at their posture against the optimum for their body and
//! heel velocity, and each varied angle, measured against optimal.

use super::problem::Problem;
use super::search::{SearchSettings, search};
use super::spec::angle_name;
use crate::error::Result;
use crate::posture::PostureAngle;
use crate::scenario::{GROUND_RESTITUTION, Scenario};
use crate::trial::report::{TrialAnalysis, TrialSettings, TrialStrike, analyse};
use nalgebra::Vector2;
use serde::Serialize;
use std::collections::BTreeMap;

/// One measured strike beside its optimum.
#[derive(Debug, Clone, Serialize)]
pub struct SubjectStrike {
    pub file: String,
    pub foot: String,
    pub time_s: f64,
    /// The subject's mass, kg.
    pub mass_kg: f64,
    /// Measured heel velocity before contact, [forward, up], m/s.
    pub heel_velocity_m_per_s: [f64; 2],
    /// The solved angle's change that closes the measured posture (heel on the surface), deg.
    pub closing_change_deg: f64,
    /// The objective at the subject's closed posture and at the optimum for their body.
    pub subject_value: f64,
    pub optimum_value: f64,
    /// 100 · (subject − optimum) / optimum.
    pub excess_percent: f64,
    /// Each varied angle: [subject's, optimum's], deg.
    pub angles_deg: BTreeMap<String, [f64; 2]>,
    /// Varied angles of the subject's posture outside the bounds, with their values, deg.
    pub outside_bounds: BTreeMap<String, f64>,
    pub projected_gradient_relative: f64,
}

/// A strike that could not be placed beside an optimum, and why.
#[derive(Debug, Clone, Serialize)]
pub struct SkippedStrike {
    pub file: String,
    pub foot: String,
    pub time_s: f64,
    pub reason: String,
}

/// Every plate strike of the trials: placed, or skipped with the reason.
#[derive(Debug, Clone, Default, Serialize)]
pub struct SubjectsReport {
    pub strikes: Vec<SubjectStrike>,
    pub skipped: Vec<SkippedStrike>,
}

/// The plate strikes of `trial` beside the optimum of `problem` on each subject's body, with the
/// ground's restitution of the paper (the plates are fixed ground).
pub fn beside_trial(
    problem: &Problem,
    trial: &TrialAnalysis,
    settings: &SearchSettings,
    out: &mut SubjectsReport,
) {
    let file = trial.report.file.display().to_string();
    for strike in trial.report.strikes.iter().filter(|s| s.plate.is_some()) {
        let placed = place(problem, trial, strike, settings);
        match placed {
            Ok(mut s) => {
                s.file = file.clone();
                out.strikes.push(s);
            }
            Err(reason) => out.skipped.push(SkippedStrike {
                file: file.clone(),
                foot: strike.foot.name().into(),
                time_s: strike.time_s,
                reason,
            }),
        }
    }
}

fn place(
    problem: &Problem,
    trial: &TrialAnalysis,
    strike: &TrialStrike,
    settings: &SearchSettings,
) -> std::result::Result<SubjectStrike, String> {
    let measured = trial.kinematics.posture_at(strike.time_s, strike.foot)?;
    let [vx, vy] = strike.heel_velocity_m_per_s;
    let mut scenario: Scenario = problem.scenario.clone();
    scenario.file = trial.report.file.clone();
    scenario.model = trial.model.clone();
    scenario.posture = measured;
    scenario.heel_velocity = Vector2::new(vx, vy);
    scenario.belt_velocity = Vector2::zeros();
    scenario.surface = crate::scenario::Surface::Ground;
    scenario.restitution = GROUND_RESTITUTION;
    let subject = Problem {
        scenario,
        ..problem.clone()
    };
    let x = subject.free_values(&measured);
    let closed = subject.posture_at(&x).map_err(|why| why.reason)?;
    let subject_value = subject.value_of(&closed);
    let result = search(&subject, settings).map_err(|e| e.to_string())?;
    let varied: Vec<PostureAngle> = subject.varied().collect();
    let deg = |p: &crate::posture::Posture, a: PostureAngle| {
        let mut q = *p;
        q.angle_mut(a).to_degrees()
    };
    let (mut a, mut b) = (measured, closed);
    Ok(SubjectStrike {
        file: String::new(),
        foot: strike.foot.name().into(),
        time_s: strike.time_s,
        mass_kg: trial.report.subject.mass_kg,
        heel_velocity_m_per_s: [vx, vy],
        closing_change_deg: (b.angle_mut(subject.solved).to_degrees()
            - a.angle_mut(subject.solved).to_degrees()),
        subject_value,
        optimum_value: result.value,
        excess_percent: 100.0 * (subject_value - result.value) / result.value,
        angles_deg: varied
            .iter()
            .map(|&w| {
                let pair = [deg(&closed, w), deg(&result.posture, w)];
                (angle_name(w).to_string(), pair)
            })
            .collect(),
        outside_bounds: varied
            .iter()
            .filter(|&&w| {
                !subject
                    .bounds
                    .contains(w, deg(&closed, w).to_radians(), 1e-12)
            })
            .map(|&w| (angle_name(w).to_string(), deg(&closed, w)))
            .collect(),
        projected_gradient_relative: result.first_order.projected_relative,
    })
}

/// The trials' table for the terminal: one line per placed strike, then the skipped ones.
pub fn table(report: &SubjectsReport, unit: &str) -> String {
    let mut s = format!(
        "{:<14} {:<5} {:>7} {:>11} {:>11} {:>8}  varied angles, subject → optimum (deg)\n",
        "trial", "foot", "time_s", "subject", "optimum", "excess"
    );
    for r in &report.strikes {
        let stem = std::path::Path::new(&r.file)
            .file_name()
            .map_or(r.file.clone(), |n| n.to_string_lossy().into_owned());
        let angles: Vec<String> = r
            .angles_deg
            .iter()
            .map(|(n, [a, b])| format!("{n} {a:.1}→{b:.1}"))
            .collect();
        s += &format!(
            "{stem:<14} {:<5} {:>7.4} {:>7.4} {unit} {:>7.4} {unit} {:>7.1}%  {}\n",
            r.foot,
            r.time_s,
            r.subject_value,
            r.optimum_value,
            r.excess_percent,
            angles.join(", ")
        );
    }
    for k in &report.skipped {
        s += &format!(
            "skipped {} {} {:.4} s: {}\n",
            k.file, k.foot, k.time_s, k.reason
        );
    }
    s
}

/// Analyses each trial file with the default trial settings and places its plate strikes;
/// a trial that cannot be read is an error naming it.
pub fn beside_trials(
    problem: &Problem,
    files: &[std::path::PathBuf],
    settings: &SearchSettings,
) -> Result<SubjectsReport> {
    let mut out = SubjectsReport::default();
    let trial_settings = TrialSettings::defaults()?;
    for file in files {
        let trial = analyse(file, &trial_settings)?;
        beside_trial(problem, &trial, settings, &mut out);
    }
    Ok(out)
}
