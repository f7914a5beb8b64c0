//! The [`Runner`] of `sweep --runner trial`: each run is one motion-capture trial analysed at one
//! restitution, written as `heelstrike trial` writes it, summarised per law over its strikes.

use super::grid::RunSpec;
use super::runner::{
    CODE_VERSION, LawSummary, MeasuredRun, RunOutcome, RunStatus, Runner, Stat, describe_input,
};
use crate::error::{Error, Result};
use crate::impulse::{JOINTS, Law};
use crate::jobs::trial::{TrialOutputs, write_trial};
use crate::trial::report::{TrialReport, TrialSettings, analyse};
use std::path::Path;

/// Analyses one trial per run with the shared settings (marker map, friction, cut-off; mass and
/// body per subject: from each file or its plates, and its markers); the run's restitution
/// replaces the settings'. A file that cannot be read or analysed is that run's failure: the
/// sweep reports it and goes on.
#[derive(Debug, Clone)]
pub struct TrialRunner {
    settings: TrialSettings,
    /// How the marker map was given, for [`Runner::describe`].
    markers: String,
    outputs: TrialOutputs,
}

impl TrialRunner {
    /// Reads and checks the marker map once (`None`: the built-in one).
    pub fn new(
        markers: Option<&Path>,
        friction: f64,
        cutoff_hz: f64,
        outputs: TrialOutputs,
    ) -> Result<TrialRunner> {
        let settings = TrialSettings::load(markers, None, None, 0.0, friction, cutoff_hz)?;
        let markers = markers.map_or("built-in".to_string(), describe_input);
        Ok(TrialRunner {
            settings,
            markers,
            outputs,
        })
    }
}

impl Runner for TrialRunner {
    fn describe(&self) -> String {
        let s = &self.settings;
        format!(
            "trial markers={} friction={} cutoff_hz={} mcap={} figures={} version={CODE_VERSION}",
            self.markers, s.friction, s.cutoff_hz, self.outputs.mcap, self.outputs.figures
        )
    }

    fn run(&self, spec: &RunSpec, dir: &Path) -> Result<RunOutcome> {
        let file = spec
            .trial
            .as_deref()
            .ok_or_else(|| Error::Engine(format!("run {} has no trial", spec.id)))?;
        let settings = TrialSettings {
            restitution: spec.restitution,
            ..self.settings.clone()
        };
        let analysis = analyse(file, &settings)?;
        write_trial(&analysis, dir, self.outputs)?;
        let r = &analysis.report;
        Ok(RunOutcome {
            status: RunStatus::Completed,
            laws: law_summaries(r),
            note: format!(
                "trial: {} strikes analysed ({} on plates), {} skipped",
                r.strikes.len(),
                r.strikes.iter().filter(|s| s.plate.is_some()).count(),
                r.skipped.len()
            ),
            measured: Some(MeasuredRun {
                speed_m_per_s: r.speed_m_per_s.unwrap_or(f64::NAN),
                duration_s: analysis.trial.duration_s(),
            }),
        })
    }
}

/// One summary per law over the trial's analysed strikes (at the run's restitution).
fn law_summaries(r: &TrialReport) -> Vec<LawSummary> {
    Law::ALL
        .iter()
        .map(|law| {
            let records: Vec<_> = r
                .strikes
                .iter()
                .filter_map(|s| s.laws.get(law.name()))
                .collect();
            let stat = |f: &dyn Fn(&crate::sim::strike::LawRecord) -> f64| {
                let v: Vec<f64> = records.iter().map(|r| f(r)).collect();
                Stat::of(&v).unwrap_or(Stat::single(f64::NAN))
            };
            LawSummary {
                law: law.name().to_string(),
                strikes: records.len(),
                external: stat(&|r| r.magnitude),
                external_normal: stat(&|r| r.external[1]),
                external_tangential: stat(&|r| r.external[0]),
                joints: JOINTS.map(|j| stat(&|r| r.internal[j])),
                heel_error_max_fraction: None,
                sides: None,
            }
        })
        .collect()
}
