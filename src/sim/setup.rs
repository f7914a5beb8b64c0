//! Building a walk's options from files and command-line values, with the argument checks.

use super::walk::WalkOptions;
use crate::engine::{EngineSettings, SphereCentre, WALK_CONTACT_FREQUENCY_HZ};
use crate::error::{Error, Result};
use crate::gait::Gait;
use crate::impulse::Law;
use crate::model::Model;
use crate::posture::close_posture;
use crate::scenario::{Scenario, Surface};
use serde::Serialize;
use std::path::Path;
use std::str::FromStr;

/// The starting posture of every walk: the default heel strike (double support, right heel down).
pub const START_POSTURE: &str = "gaits/default_strike.toml";

pub use crate::scenario::default_restitution;

/// A surface from its command-line name (`--surface`), with `--belt-mass` for an inertial belt.
pub fn surface_named(name: &str, belt_mass_kg: f64) -> Result<Surface> {
    use crate::scenario::SurfaceKind;
    let kind = SurfaceKind::from_argument("surface", name)?;
    if kind == SurfaceKind::BeltInertial {
        positive("belt-mass", belt_mass_kg)?;
    }
    Ok(kind
        .surface(Some(belt_mass_kg))
        .expect("every kind is built with a mass"))
}

fn positive(argument: &str, v: f64) -> Result<()> {
    if !v.is_finite() || v <= 0.0 {
        return Err(Error::Argument {
            argument: argument.into(),
            value: v.to_string(),
            reason: "must be a finite number > 0".into(),
        });
    }
    Ok(())
}

/// Steps away from heel strikes: `multiple` × the engine's dt with their own solver sweeps.
/// A step is taken at the engine's own settings instead while a foot that carried no load in
/// the last step has its heel or ball within [`NEAR_SURFACE_M`](super::walk::NEAR_SURFACE_M)
/// of the surface, and through a strike's impact window, so every impact step is at the
/// engine's settings.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Coarse {
    pub multiple: u32,
    pub substeps: usize,
    pub relax_iterations: usize,
}

/// The text form of [`Coarse`] steps, for messages.
pub const COARSE_FORMAT: &str = "M,S,R (three integers ≥ 1)";

impl FromStr for Coarse {
    type Err = Error;

    /// `M,S,R`: M × dt with S substeps of R relax sweeps, three integers ≥ 1 (`none`, no coarse
    /// steps, is [`StepSettings`]'s business: see `StepArgs`).
    fn from_str(text: &str) -> Result<Coarse> {
        let bad = || Error::Argument {
            argument: "coarse".into(),
            value: text.into(),
            reason: format!("must be none or {COARSE_FORMAT}"),
        };
        let v: Vec<usize> = text
            .split(',')
            .map(|x| x.trim().parse::<usize>().map_err(|_| bad()))
            .collect::<Result<_>>()?;
        match v[..] {
            [m, s, r] if m >= 1 && s >= 1 && r >= 1 => Ok(Coarse {
                multiple: u32::try_from(m).map_err(|_| bad())?,
                substeps: s,
                relax_iterations: r,
            }),
            _ => Err(bad()),
        }
    }
}

/// The start of a walk (from rest into the gait) with its own coarse steps, in place of
/// `StepSettings::coarse` until `duration_s`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct WarmUp {
    /// s.
    pub duration_s: f64,
    pub coarse: Coarse,
}

/// Time step and solver sweeps of a walk. Serialised into `run.json`'s settings (field order
/// as written there; `warm_up`, `ccd`, `limits_near_only` only when not the usual,
/// `align_impacts` not at all).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct StepSettings {
    /// Time step, s.
    pub dt_s: f64,
    /// Solver substeps per step.
    pub substeps: usize,
    /// Relax (unbiased) sweeps per substep; friction is solved in these.
    pub relax_iterations: usize,
    /// Longer, cheaper steps away from heel strikes (the values above hold at every strike).
    pub coarse: Option<Coarse>,
    /// Other coarse steps over the walk's start (used with `coarse` only); written only when
    /// there is one.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub warm_up: Option<WarmUp>,
    /// Knee and ankle damping as the engine's implicit joint dampers instead of explicit torques
    /// (`World::set_joint_damping`), at every step; the logged torques include the dampers'.
    pub implicit_damping: bool,
    /// The engine's continuous collision detection (`EngineSettings::ccd`); written only when
    /// off.
    #[serde(skip_serializing_if = "is_true")]
    pub ccd: bool,
    /// Each joint-limit constraint only while its joint is near the limit
    /// (`EngineSettings::limits_near_only`); written only when on.
    #[serde(skip_serializing_if = "is_false")]
    pub limits_near_only: bool,
    /// Bring a falling heel to the surface with a short step before its impact step, so that the
    /// engine's impact begins at the start of a step (see `docs/engine.md`). Not in `run.json`.
    #[serde(skip)]
    pub align_impacts: bool,
    /// Natural frequency of every contact's softness, Hz (`EngineSettings::contact_frequency_hz`).
    pub contact_frequency_hz: f64,
    /// A fixed height, m, below which a foot point moving down makes the coming step one at the
    /// strike settings (the rule of every preset until 2026-12-24, at 0.005 m); `None`: the
    /// point must be able to come within 1 mm in three coarse steps at its speed
    /// (`sim::walk::TOUCHDOWN_LOOKAHEAD_STEPS`). Written only when set.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub touchdown_margin_m: Option<f64>,
    /// Centre the contact spheres as the start placement has each foot
    /// ([`SphereCentre::StartPlacement`], every walk's rule until 2026-12-24, when the two feet
    /// touched at different points) instead of on the sole. Always written, so that a run's
    /// record says which.
    pub spheres_at_start_placement: bool,
}

fn is_true(b: &bool) -> bool {
    *b
}

fn is_false(b: &bool) -> bool {
    !*b
}

impl StepSettings {
    /// The step preset of `--fastest`, `--fast` or neither.
    pub fn preset(fast: bool, fastest: bool) -> StepSettings {
        if fastest {
            StepSettings::FASTEST
        } else if fast {
            StepSettings::FAST
        } else {
            StepSettings::DEFAULT
        }
    }

    /// The engine's settings for the strike steps (the coarse steps are set step by step).
    pub fn engine(&self) -> EngineSettings {
        EngineSettings {
            dt_s: self.dt_s,
            substeps: self.substeps,
            relax_iterations: self.relax_iterations,
            // A contact sphere's lowest point rolls with the foot, about r·(θ₀ − θ) from its
            // model point (`SphereCentre`): with 5 mm spheres centred at the start posture the
            // left heel (θ₀ −23°, striking at +11°) touched 2.7 mm from the model heel and its
            // strike impulse was 10–13 % off the closed form; 0.5 mm spheres leave 0.3 mm, and
            // centred on the sole (θ₀ = 0) both heels 0.17 mm at a 20° strike.
            contact_radius_m: 0.0005,
            sphere_centre: if self.spheres_at_start_placement {
                SphereCentre::StartPlacement
            } else {
                SphereCentre::Sole
            },
            contact_frequency_hz: self.contact_frequency_hz,
            ccd: self.ccd,
            limits_near_only: self.limits_near_only,
            ..EngineSettings::default()
        }
    }

    /// The default: 0.5 ms steps of 4 substeps of 8 relax sweeps at strikes, 1 ms steps of 3
    /// substeps of 2 sweeps away from them (docs/benchmarks.md: speed and cross-check).
    pub const DEFAULT: StepSettings = StepSettings {
        dt_s: 5e-4,
        substeps: 4,
        relax_iterations: 8,
        coarse: Some(Coarse {
            multiple: 2,
            substeps: 3,
            relax_iterations: 2,
        }),
        warm_up: None,
        implicit_damping: false,
        ccd: true,
        limits_near_only: false,
        align_impacts: true,
        contact_frequency_hz: WALK_CONTACT_FREQUENCY_HZ,
        touchdown_margin_m: None,
        spheres_at_start_placement: false,
    };
    /// `--fast`: as the default at strikes; away from them 1.5 ms steps of 2 substeps of 1 sweep
    /// (1 ms steps over the first second, the start from rest: 1.5 ms steps fell there at
    /// 1.6 m/s), with the knee and swing-ankle damping as the engine's implicit dampers in those
    /// steps (explicit, they need 3–4 substeps at 1 ms), the engine's continuous collision
    /// detection off (no bit of the walks changes), and each joint limit enabled only near its
    /// stop (no bit of the walks changes either). docs/benchmarks.md: speed and cross-check.
    pub const FAST: StepSettings = StepSettings {
        dt_s: 5e-4,
        substeps: 4,
        relax_iterations: 8,
        coarse: Some(Coarse {
            multiple: 3,
            substeps: 2,
            relax_iterations: 1,
        }),
        warm_up: Some(WarmUp {
            duration_s: 1.0,
            coarse: Coarse {
                multiple: 2,
                substeps: 2,
                relax_iterations: 1,
            },
        }),
        implicit_damping: true,
        ccd: false,
        limits_near_only: true,
        align_impacts: true,
        contact_frequency_hz: WALK_CONTACT_FREQUENCY_HZ,
        touchdown_margin_m: None,
        spheres_at_start_placement: false,
    };

    /// `--fastest`: 4 ms steps of 1 substep of 1 sweep away from strikes (from the start, no
    /// warm-up), and at strikes 0.5 ms steps of 2 substeps of 4 sweeps (the impact step as the
    /// default's); implicit knee and swing-ankle dampers, CCD off, joint limits near their stops
    /// only, as `--fast`. For gaits tuned for it: the default gait falls at such steps (its
    /// stance ankle's explicit damper, kd·H/I > 1 on an unloaded foot), and
    /// `gaits/walk_fastest.toml` walks. docs/benchmarks.md: speed and cross-check.
    pub const FASTEST: StepSettings = StepSettings {
        dt_s: 5e-4,
        substeps: 2,
        relax_iterations: 4,
        coarse: Some(Coarse {
            multiple: 8,
            substeps: 1,
            relax_iterations: 1,
        }),
        warm_up: None,
        implicit_damping: true,
        ccd: false,
        limits_near_only: true,
        align_impacts: true,
        contact_frequency_hz: WALK_CONTACT_FREQUENCY_HZ,
        touchdown_margin_m: None,
        spheres_at_start_placement: false,
    };
}

/// Command-line values of `heelstrike simulate`.
#[derive(Debug, Clone)]
pub struct WalkArgs<'a> {
    pub gait: &'a Path,
    pub model: &'a Path,
    pub surface: Surface,
    /// None: the gait's own speed.
    pub speed_m_per_s: Option<f64>,
    pub duration_s: f64,
    /// None: the paper's value for the surface.
    pub restitution: Option<f64>,
    pub friction: f64,
    pub step: StepSettings,
    pub window_steps: usize,
    /// Print the controller's state every 20 ms.
    pub trace: bool,
    /// Write `run.mcap` beside the run's records.
    pub mcap: bool,
}

impl<'a> WalkArgs<'a> {
    /// The `simulate` defaults for a walk of `duration_s` on `surface`: the gait's speed, the
    /// paper's restitution, μ 0.8, the default steps, a one-step impact window, no trace, no log.
    pub fn new(gait: &'a Path, model: &'a Path, surface: Surface, duration_s: f64) -> Self {
        WalkArgs {
            gait,
            model,
            surface,
            speed_m_per_s: None,
            duration_s,
            restitution: None,
            friction: 0.8,
            step: StepSettings::DEFAULT,
            window_steps: 1,
            trace: false,
            mcap: false,
        }
    }

    /// The default walk (`gaits/walk.toml` on `models/so2008.toml`) of `duration_s` on
    /// `surface` at `speed_m_per_s`, otherwise as [`WalkArgs::new`].
    pub fn default_walk(
        surface: Surface,
        duration_s: f64,
        speed_m_per_s: f64,
    ) -> WalkArgs<'static> {
        WalkArgs {
            speed_m_per_s: Some(speed_m_per_s),
            ..WalkArgs::new(
                Path::new("gaits/walk.toml"),
                Path::new("models/so2008.toml"),
                surface,
                duration_s,
            )
        }
    }
}

/// Checks the numbers of a walk against the ranges of [`crate::input`]; returns the
/// restitution (the given one or the surface's default).
fn check_walk_args(a: &WalkArgs, speed: f64) -> Result<f64> {
    use crate::input::{
        DT_S, DURATION_S, FRICTION, RESTITUTION, SOLVER_ITERATIONS, SPEED_M_PER_S, WINDOW_STEPS,
        require_arg_in, require_count_in,
    };
    require_arg_in("speed", speed, &SPEED_M_PER_S, "m/s")?;
    require_arg_in("duration", a.duration_s, &DURATION_S, "s")?;
    require_arg_in("dt", a.step.dt_s, &DT_S, "s")?;
    if a.step.dt_s > 0.005 {
        return Err(Error::Argument {
            argument: "dt".into(),
            value: a.step.dt_s.to_string(),
            reason: "explicit joint torques on the light foot need dt ≤ 5 ms (≤ 0.5 ms advised)"
                .into(),
        });
    }
    let restitution = a.restitution.unwrap_or(default_restitution(a.surface));
    require_arg_in("restitution", restitution, &RESTITUTION, "")?;
    require_arg_in("friction", a.friction, &FRICTION, "")?;
    require_count_in("substeps", a.step.substeps, &SOLVER_ITERATIONS)?;
    require_count_in("relax", a.step.relax_iterations, &SOLVER_ITERATIONS)?;
    require_count_in("window-steps", a.window_steps, &WINDOW_STEPS)?;
    if let Some(c) = a.step.coarse {
        require_count_in("coarse (M)", c.multiple as usize, &(1..=100))?;
        require_count_in("coarse (S)", c.substeps, &SOLVER_ITERATIONS)?;
        require_count_in("coarse (R)", c.relax_iterations, &SOLVER_ITERATIONS)?;
    }
    if let Surface::BeltInertial { mass_kg } = a.surface {
        require_arg_in("belt-mass", mass_kg, &crate::input::BELT_MASS_KG, "kg")?;
    }
    Ok(restitution)
}

/// Loads and checks everything a walk needs.
pub fn walk_options(a: &WalkArgs) -> Result<WalkOptions> {
    let model = Model::load(a.model)?;
    walk_options_on(a, model, &a.model.display().to_string())
}

/// As [`walk_options`], on `model` (named `model_label` in errors) instead of `a.model`.
pub fn walk_options_on(a: &WalkArgs, model: Model, model_label: &str) -> Result<WalkOptions> {
    let gait = Gait::load(a.gait)?;
    let speed = a.speed_m_per_s.unwrap_or(gait.speed_m_per_s);
    let restitution = check_walk_args(a, speed)?;
    let start = Scenario::load(Path::new(START_POSTURE))?;
    // The start file is closed on its own body; close its angles again on this one.
    let start_posture =
        close_posture(&model, start.posture, start.solved).map_err(|p| Error::Posture {
            file: START_POSTURE.into(),
            reason: format!("on {model_label}: {p}"),
        })?;
    Ok(WalkOptions {
        model,
        gait,
        surface: a.surface,
        speed_m_per_s: speed,
        duration_s: a.duration_s,
        restitution,
        friction: a.friction,
        step: a.step,
        start: start_posture,
        laws: Law::ALL.to_vec(),
        window_steps: a.window_steps,
        trace: a.trace,
        mcap: a.mcap,
    })
}
