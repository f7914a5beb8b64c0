//! The sweep grid: lists of speeds, surfaces, belt masses and restitutions, expanded into an
//! ordered list of runs.

use crate::error::{Error, Result};
pub use crate::scenario::SurfaceKind;
use crate::scenario::{Surface, default_restitution};
use serde::{Deserialize, Serialize};
use std::path::PathBuf;

/// What to sweep. [`SweepGrid::runs`] expands it into runs, in this order: surfaces as listed;
/// within `belt_inertial`, belt masses as listed; then speeds as listed; then restitutions as
/// listed.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SweepGrid {
    /// Walking (ground) or belt speeds, m/s, each finite and > 0.
    pub speeds_m_per_s: Vec<f64>,
    /// Surface kinds, no duplicates.
    pub surfaces: Vec<SurfaceKind>,
    /// Belt masses for `belt_inertial`, kg, each finite and > 0. Must be non-empty exactly when
    /// `surfaces` holds `belt_inertial`.
    pub belt_masses_kg: Vec<f64>,
    /// Heel restitution coefficients, each in [0, 1]; `None` = the paper's per surface
    /// ([`default_restitution`]).
    pub restitutions: Option<Vec<f64>>,
    /// Simulated time per run, s, finite and > 0.
    pub duration_s: f64,
    /// Motion-capture trials (C3D files): when any are listed, the grid is one run per trial and
    /// restitution (the default: the ground's), and speeds, surfaces and belt masses are not
    /// swept (a trial's speed is measured, the surface is its force plates: `ground`).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub trials: Vec<PathBuf>,
}

/// One run of a sweep: everything a [`super::Runner`] needs to know.
#[derive(Debug, Clone, PartialEq)]
pub struct RunSpec {
    /// Position in the grid's run list (0-based); shards and summaries use this order.
    pub index: usize,
    /// Stable, human-readable, filesystem-safe name, e.g. `belt_inertial-m20kg-v1.20-e0.68`:
    /// only `[a-z0-9._-]`; distinct values always give distinct ids.
    pub id: String,
    /// The surface, with the belt mass for an inertial belt.
    pub surface: Surface,
    /// Walking speed on the ground, or belt speed on a treadmill, m/s.
    pub speed_m_per_s: f64,
    /// Heel restitution coefficient.
    pub restitution: f64,
    /// Simulated time, s.
    pub duration_s: f64,
    /// The trial (C3D file) of a trial run; its speed and length are measured (the outcome's),
    /// so `speed_m_per_s` and `duration_s` are NaN here.
    pub trial: Option<PathBuf>,
}

impl RunSpec {
    /// The surface kind of this run.
    pub fn surface_kind(&self) -> SurfaceKind {
        self.surface.kind()
    }

    /// The belt mass, kg, for an inertial belt; `None` otherwise.
    pub fn belt_mass_kg(&self) -> Option<f64> {
        self.surface.belt_mass_kg()
    }
}

/// `x` with at least `decimals` decimals, or with as many as it takes to read back as `x`.
/// Injective on finite values: the label always parses back to exactly `x`.
fn label(x: f64, decimals: usize) -> String {
    let short = format!("{x:.decimals$}");
    if short.parse::<f64>() == Ok(x) {
        short
    } else {
        format!("{x}")
    }
}

pub(crate) fn argument(argument: &str, value: impl ToString, reason: impl Into<String>) -> Error {
    Error::Argument {
        argument: argument.to_string(),
        value: value.to_string(),
        reason: reason.into(),
    }
}

fn list_text(values: &[f64]) -> String {
    values
        .iter()
        .map(|v| v.to_string())
        .collect::<Vec<_>>()
        .join(",")
}

/// Checks a list of numbers: non-empty, each finite and within `ok`, no duplicates.
fn check_list(name: &str, values: &[f64], ok: impl Fn(f64) -> bool, range: &str) -> Result<()> {
    if values.is_empty() {
        return Err(argument(name, "(empty)", "list at least one value"));
    }
    for (i, &v) in values.iter().enumerate() {
        if !v.is_finite() || !ok(v) {
            return Err(argument(name, v, format!("each value must be {range}")));
        }
        if values[..i].contains(&v) {
            return Err(argument(
                name,
                list_text(values),
                format!("{v} is listed twice"),
            ));
        }
    }
    Ok(())
}

impl SweepGrid {
    /// Checks every argument; errors are [`Error::Argument`] naming the argument and the value.
    pub fn validate(&self) -> Result<()> {
        use crate::input::{BELT_MASS_KG, DURATION_S, RESTITUTION, SPEED_M_PER_S};
        let range = |r: &std::ops::RangeInclusive<f64>, unit: &str| {
            format!("in [{}, {}]{unit}", r.start(), r.end())
        };
        if !self.trials.is_empty() {
            return self.validate_trials();
        }
        check_list(
            "speeds",
            &self.speeds_m_per_s,
            |v| SPEED_M_PER_S.contains(&v),
            &range(&SPEED_M_PER_S, " m/s"),
        )?;
        if self.surfaces.is_empty() {
            return Err(argument("surfaces", "(empty)", "list at least one surface"));
        }
        for (i, s) in self.surfaces.iter().enumerate() {
            if self.surfaces[..i].contains(s) {
                return Err(argument(
                    "surfaces",
                    s.name(),
                    format!("{} is listed twice", s.name()),
                ));
            }
        }
        if self.surfaces.contains(&SurfaceKind::BeltInertial) {
            check_list(
                "belt-mass",
                &self.belt_masses_kg,
                |v| BELT_MASS_KG.contains(&v),
                &format!(
                    "{} (belt_kinematic is the infinite mass)",
                    range(&BELT_MASS_KG, " kg")
                ),
            )?;
        } else if !self.belt_masses_kg.is_empty() {
            return Err(argument(
                "belt-mass",
                list_text(&self.belt_masses_kg),
                "belt masses apply only to belt_inertial, which is not among the surfaces",
            ));
        }
        if let Some(es) = &self.restitutions {
            check_list(
                "restitution",
                es,
                |v| RESTITUTION.contains(&v),
                &range(&RESTITUTION, ""),
            )?;
        }
        crate::input::require_arg_in("duration", self.duration_s, &DURATION_S, "s")?;
        Ok(())
    }

    /// The runs, validated, in grid order (see [`SweepGrid`]). Deterministic: the same grid always
    /// gives the same list.
    pub fn runs(&self) -> Result<Vec<RunSpec>> {
        self.validate()?;
        if !self.trials.is_empty() {
            return Ok(self.trial_runs());
        }
        let mut runs = Vec::new();
        for &kind in &self.surfaces {
            let surfaces: Vec<(Surface, String)> = match kind {
                SurfaceKind::Ground => vec![(Surface::Ground, kind.name().to_string())],
                SurfaceKind::BeltKinematic => {
                    vec![(Surface::BeltKinematic, kind.name().to_string())]
                }
                SurfaceKind::BeltInertial => self
                    .belt_masses_kg
                    .iter()
                    .map(|&m| {
                        (
                            Surface::BeltInertial { mass_kg: m },
                            format!("{}-m{}kg", kind.name(), label(m, 0)),
                        )
                    })
                    .collect(),
            };
            for (surface, prefix) in surfaces {
                let default_e = [default_restitution(surface)];
                let es: &[f64] = self.restitutions.as_deref().unwrap_or(&default_e);
                for &v in &self.speeds_m_per_s {
                    for &e in es {
                        runs.push(RunSpec {
                            index: runs.len(),
                            id: format!("{prefix}-v{}-e{}", label(v, 2), label(e, 2)),
                            surface,
                            speed_m_per_s: v,
                            restitution: e,
                            duration_s: self.duration_s,
                            trial: None,
                        });
                    }
                }
            }
        }
        Ok(runs)
    }
}

impl SweepGrid {
    /// The restitutions of a trial grid: as listed, else the ground's.
    fn trial_restitutions(&self) -> Vec<f64> {
        let ground = [default_restitution(Surface::Ground)];
        self.restitutions.as_deref().unwrap_or(&ground).to_vec()
    }

    /// A trial grid: files listed once each, restitutions in [0, 1]; nothing else swept.
    fn validate_trials(&self) -> Result<()> {
        for (i, t) in self.trials.iter().enumerate() {
            if self.trials[..i].contains(t) {
                let name = t.display();
                return Err(argument("trials", &name, format!("{name} is listed twice")));
            }
        }
        if self.surfaces != [SurfaceKind::Ground] || !self.belt_masses_kg.is_empty() {
            return Err(argument(
                "surfaces",
                self.surfaces
                    .iter()
                    .map(|s| s.name())
                    .collect::<Vec<_>>()
                    .join(","),
                "a trial sweep is on the trials' force plates (ground) only",
            ));
        }
        let range = &crate::input::RESTITUTION;
        check_list(
            "restitution",
            &self.trial_restitutions(),
            |v| range.contains(&v),
            "in [0, 1]",
        )
    }

    /// One run per trial and restitution, in the listed order; ids
    /// `<k>-<file stem>-e<restitution>` (k: the trial's 1-based position, so two files of the same
    /// name in different folders stay apart), lower-case `[a-z0-9._-]`.
    fn trial_runs(&self) -> Vec<RunSpec> {
        let mut runs = Vec::new();
        for (k, trial) in self.trials.iter().enumerate() {
            let stem = trial.file_stem().unwrap_or_default().to_string_lossy();
            let safe: String = stem
                .to_lowercase()
                .chars()
                .map(|c| {
                    if c.is_ascii_alphanumeric() || c == '.' || c == '-' {
                        c
                    } else {
                        '_'
                    }
                })
                .collect();
            for e in self.trial_restitutions() {
                runs.push(RunSpec {
                    index: runs.len(),
                    id: format!("{:03}-{safe}-e{}", k + 1, label(e, 2)),
                    surface: Surface::Ground,
                    speed_m_per_s: f64::NAN,
                    restitution: e,
                    duration_s: f64::NAN,
                    trial: Some(trial.clone()),
                });
            }
        }
        runs
    }
}
