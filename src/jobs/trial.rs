//! `heelstrike trial FILE.c3d`: a motion-capture trial's heel strikes analysed
//! ([`crate::trial::analyse`]) and written into `--out`:
//!
//! ```text
//! trial.json             the analysis (the issue's contract: subject, speed, cadence, strikes)
//! trial_comparison.csv   per plate strike, law and restitution: predicted vs measured impulse
//! trial_comparison.txt   the table printed on the terminal
//! lengths.toml           the segment lengths measured on the markers (`winter-model --lengths`)
//! model.toml             the body the closed form used
//! trial.mcap             markers, fitted figure, plate forces, joint angles, strikes
//! figures/               trial_plate_strikes.{png,svg}, trial_fits.{png,svg}
//! ```

use super::{check_out_folder, write_json, write_text};
use crate::error::{Error, Result};
use crate::scenario::GROUND_RESTITUTION;
use crate::trial::report::{TrialAnalysis, TrialSettings, analyse};
use crate::trial::table::{comparison_csv, comparison_table};
use std::path::{Path, PathBuf};

/// Options of `heelstrike trial`.
#[derive(Debug, Clone, PartialEq, clap::Args)]
pub struct TrialOptions {
    /// The C3D file (`gaits/trials/*.c3d` are built in).
    pub file: PathBuf,
    /// Marker map: which labels are which landmark (default: Plug-in-Gait and Helen Hayes names).
    #[arg(long)]
    pub markers: Option<PathBuf>,
    /// Body mass, kg, in [10, 300] (default: the file's PROCESSING:Bodymass, else the plates).
    #[arg(long, allow_negative_numbers = true, value_parser = crate::input::body_mass_arg)]
    pub mass: Option<f64>,
    /// Body model (default: Winter's table on the lengths measured on the markers).
    #[arg(long)]
    pub model: Option<PathBuf>,
    /// Heel restitution of the closed form, in [0, 1] (every law is also evaluated at e = 0).
    #[arg(long, default_value_t = GROUND_RESTITUTION, allow_negative_numbers = true,
          value_parser = crate::input::restitution_arg)]
    pub restitution: f64,
    /// Heel friction coefficient of the closed form, in [0, 10].
    #[arg(long, default_value_t = crate::trial::report::DEFAULT_FRICTION, allow_negative_numbers = true,
          value_parser = crate::input::friction_arg)]
    pub friction: f64,
    /// Cut-off of the markers' zero-lag low-pass (4th-order Butterworth), Hz, in [0.5, 50].
    #[arg(long, default_value_t = crate::trial::filter::DEFAULT_CUTOFF_HZ, allow_negative_numbers = true,
          value_parser = crate::input::cutoff_arg)]
    pub cutoff: f64,
    /// Output folder [default: output/trial/<file stem>].
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Do not write the MCAP log.
    #[arg(long)]
    pub no_mcap: bool,
    /// Do not draw the figures.
    #[arg(long)]
    pub no_figures: bool,
}

impl TrialOptions {
    /// The settings of the analysis: every input file read and checked here.
    pub fn settings(&self) -> Result<TrialSettings> {
        TrialSettings::load(
            self.markers.as_deref(),
            self.model.as_deref(),
            self.mass,
            self.restitution,
            self.friction,
            self.cutoff,
        )
    }

    /// Which optional files to write.
    pub fn outputs(&self) -> TrialOutputs {
        TrialOutputs {
            mcap: !self.no_mcap,
            figures: !self.no_figures,
        }
    }

    /// The output folder.
    pub fn out_dir(&self) -> PathBuf {
        self.out.clone().unwrap_or_else(|| {
            let stem = self.file.file_stem().unwrap_or_default();
            Path::new("output/trial").join(stem)
        })
    }
}

/// Runs `heelstrike trial`: analyses the file, prints the comparison table, writes the files.
pub fn run(o: &TrialOptions) -> Result<()> {
    let out = o.out_dir();
    check_out_folder("out", &out)?;
    let settings = o.settings()?;
    let analysis = analyse(&o.file, &settings)?;
    let table = write_trial(&analysis, &out, o.outputs())?;
    print!("{table}");
    eprintln!("wrote {}", out.display());
    Ok(())
}

/// Which of a trial's optional files are written.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct TrialOutputs {
    /// `trial.mcap`.
    pub mcap: bool,
    /// `figures/`.
    pub figures: bool,
}

/// Writes every file of one analysed trial into `out`; the comparison table's text.
pub fn write_trial(a: &TrialAnalysis, out: &Path, o: TrialOutputs) -> Result<String> {
    std::fs::create_dir_all(out).map_err(|source| Error::Write {
        file: out.to_path_buf(),
        source,
    })?;
    write_json(&out.join("trial.json"), &a.report)?;
    let table = comparison_table(&a.report);
    write_text(&out.join("trial_comparison.txt"), &table)?;
    write_text(
        &out.join("trial_comparison.csv"),
        &comparison_csv(&a.report),
    )?;
    let lengths = toml::to_string_pretty(&a.report.subject.measured_lengths).expect("lengths");
    let header = format!(
        "# Segment lengths measured on the markers of {} (medians over the trial, m).\n",
        a.report.file.display()
    );
    write_text(&out.join("lengths.toml"), &(header + &lengths))?;
    let model = toml::to_string_pretty(&a.model).expect("a model serialises");
    write_text(
        &out.join("model.toml"),
        &format!("# {}\n{model}", a.report.subject.model),
    )?;
    if o.mcap {
        crate::trial::render::write_log(a, &out.join("trial.mcap"))?;
    }
    if o.figures {
        crate::trial::render::draw_figures(a, &out.join("figures"))?;
    }
    Ok(table)
}
