//! A stand-in [`Runner`] until walking exists: the closed-form analysis of one heel strike at each
//! speed and surface. Its rows have status `closed_form_only` and say so in `cause`; they are not
//! walking results.

use super::grid::RunSpec;
use super::runner::{
    CODE_VERSION, LawSummary, RunOutcome, RunStatus, Runner, Stat, describe_input,
};
use super::table::write_atomic;
use crate::error::Result;
use crate::impulse::{JOINTS, analyse};
use crate::scenario::{Scenario, Surface};
use nalgebra::Vector2;
use std::path::{Path, PathBuf};
use std::time::Duration;

/// Normal heel velocity just before impact, relative to the surface, m/s (the paper's −0.15).
pub const HEEL_NORMAL_VELOCITY_M_PER_S: f64 = -0.15;

/// The note in every closed-form row's `cause` column.
pub const CLOSED_FORM_NOTE: &str =
    "closed-form analysis of one heel strike at this speed and surface; no walking simulated";

/// The analysis file each run writes (as `heelstrike impulse --json`).
pub const CLOSED_FORM_JSON: &str = "closed_form.json";

/// Evaluates the closed-form model for one heel strike per run, on the posture of a scenario
/// file. Ground: heel velocity (v, −0.15) m/s. Belts: heel (0, −0.15) m/s, belt (−v, 0) m/s.
/// Restitution from the run; friction and laws from the scenario.
#[derive(Debug, Clone)]
pub struct ClosedFormRunner {
    file: PathBuf,
    base: Scenario,
    delay: Duration,
}

impl ClosedFormRunner {
    /// Loads the posture (and friction, laws) from a scenario file, e.g.
    /// `gaits/default_strike.toml`.
    pub fn load(file: &Path) -> Result<ClosedFormRunner> {
        Ok(ClosedFormRunner {
            file: file.to_path_buf(),
            base: Scenario::load(file)?,
            delay: Duration::ZERO,
        })
    }

    /// Sleeps `delay` in every run after writing its files: slows a sweep down to exercise
    /// interrupting and resuming it. Does not change any result.
    pub fn with_delay(mut self, delay: Duration) -> ClosedFormRunner {
        self.delay = delay;
        self
    }

    /// The scenario of one run, validated.
    pub fn scenario(&self, spec: &RunSpec) -> Result<Scenario> {
        let mut s = self.base.clone();
        let v = spec.speed_m_per_s;
        s.surface = spec.surface;
        (s.heel_velocity, s.belt_velocity) = match spec.surface {
            Surface::Ground => (
                Vector2::new(v, HEEL_NORMAL_VELOCITY_M_PER_S),
                Vector2::zeros(),
            ),
            Surface::BeltKinematic | Surface::BeltInertial { .. } => (
                Vector2::new(0.0, HEEL_NORMAL_VELOCITY_M_PER_S),
                Vector2::new(-v, 0.0),
            ),
        };
        s.restitution = spec.restitution;
        s.validate()?;
        Ok(s)
    }
}

impl Runner for ClosedFormRunner {
    fn describe(&self) -> String {
        format!(
            "closed_form scenario={} version={CODE_VERSION}",
            describe_input(&self.file)
        )
    }

    fn run(&self, spec: &RunSpec, dir: &Path) -> Result<RunOutcome> {
        let scenario = self.scenario(spec)?;
        let analysis = analyse(&scenario);
        let text = serde_json::to_string_pretty(&analysis).expect("analysis serialises");
        write_atomic(&dir.join(CLOSED_FORM_JSON), text.as_bytes())?;
        let laws = scenario
            .laws
            .iter()
            .map(|law| {
                let r = &analysis.laws[law.name()];
                LawSummary {
                    law: law.name().to_string(),
                    strikes: 1,
                    external: Stat::single(r.external.magnitude),
                    external_normal: Stat::single(r.external.normal),
                    external_tangential: Stat::single(r.external.tangential),
                    joints: JOINTS.map(|j| Stat::single(r.internal[j].magnitude)),
                    heel_error_max_fraction: None,
                    sides: None,
                }
            })
            .collect();
        if !self.delay.is_zero() {
            std::thread::sleep(self.delay);
        }
        Ok(RunOutcome {
            status: RunStatus::ClosedFormOnly,
            laws,
            note: CLOSED_FORM_NOTE.to_string(),
            measured: None,
        })
    }
}
