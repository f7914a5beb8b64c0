//! The whole cross-check of one scenario over a list of time steps.

use super::compare::{Reference, Row, rows, rows_against};
use super::experiment::{EngineMeasurement, Xy, measure};
use super::law::{LawReport, unilateral_law};
use crate::engine::{EngineSettings, SupportHold};
use crate::error::{Error, Result};
use crate::impulse::analysis::LawResult;
use crate::impulse::{Law, Regime, Site, analyse};
use crate::scenario::{Scenario, Surface};
use nalgebra::Vector2;
use serde::Serialize;
use std::collections::BTreeMap;

/// A support ball moving off (or along) its surface faster than this fraction of the heel's
/// approach speed just after the impact has lifted (slid).
pub const LIFT_FRACTION: f64 = 1e-3;

/// What to run.
#[derive(Debug, Clone, PartialEq)]
pub struct CrossCheckOptions {
    /// Time steps, s.
    pub dts_s: Vec<f64>,
    /// Impact window, steps from the impact step on.
    pub window_steps: usize,
    /// Engine settings (the time step is taken from `dts_s`, gravity is forced off).
    pub settings: EngineSettings,
}

impl Default for CrossCheckOptions {
    /// 1, 0.5, 0.25 and 0.1 ms; a two-step window (the impact step, then the step in which the
    /// support hold absorbs the restitution pass's effect on the support ball); pinned support.
    fn default() -> Self {
        CrossCheckOptions {
            dts_s: vec![1e-3, 5e-4, 2.5e-4, 1e-4],
            window_steps: 2,
            settings: EngineSettings {
                gravity_m_per_s2: Vector2::zeros(),
                support: SupportHold::Pin,
                ..Default::default()
            },
        }
    }
}

/// How the experiment was run.
#[derive(Debug, Clone, Serialize)]
pub struct Method {
    pub gravity: String,
    pub support_hold: String,
    pub window_steps: usize,
    pub substeps: usize,
    pub pgs_iterations: usize,
    pub relax_iterations: usize,
    pub contact_radius_m: f64,
    pub velocity_initialisation: String,
    pub drift_correction: String,
}

/// The support ball on a unilateral contact with the surface's friction instead of the pin, for
/// comparison with the bilateral hold of the main run.
#[derive(Debug, Clone, Serialize)]
pub struct Unilateral {
    pub support_friction: f64,
    #[serde(rename = "heel_impulse_n_s")]
    pub heel_impulse: Xy,
    #[serde(rename = "support_impulse_n_s")]
    pub support_impulse: Xy,
    #[serde(rename = "support_ball_velocity_after_relative_m_per_s")]
    pub support_ball_velocity_after_relative: Xy,
    /// The ball left its surface.
    pub lifts: bool,
    /// The ball slid along its surface.
    pub slides: bool,
    /// The ball moved into its surface: the solver found no consistent unilateral contact
    /// solution (seen with high support friction, where holding the ball would need a pull).
    pub sinks: bool,
}

/// The cross-check at one time step.
#[derive(Debug, Clone, Serialize)]
pub struct Entry {
    pub dt_s: f64,
    /// Every closed-form law, laid out as the `impulse` command's `laws`.
    pub closed_form: BTreeMap<String, LawResult>,
    pub engine: EngineMeasurement,
    /// The same impact with a unilateral support contact instead of the pin, when the main run
    /// pins the support.
    pub unilateral_support: Option<Unilateral>,
    /// The engine against the law of its support: the `engine` law with the support pinned,
    /// `unilateral` with a contact support.
    pub comparison: Vec<Row>,
    /// The engine against the other law: `unilateral` with the support pinned (equal to the
    /// `engine` law), the pinned `engine` law with a contact support.
    pub comparison_other: Vec<Row>,
}

/// The cross-check of one scenario.
#[derive(Debug, Clone, Serialize)]
pub struct CrossCheck {
    pub scenario: String,
    pub surface: Surface,
    pub restitution: f64,
    pub friction: f64,
    pub heel_velocity_relative_m_per_s: Xy,
    pub method: Method,
    /// The closed form's support impulse under the `engine` law, N·s, and whether it pulls the
    /// ball down (negative normal part), which a unilateral contact cannot do.
    #[serde(rename = "closed_form_support_impulse_n_s")]
    pub closed_form_support_impulse: Xy,
    pub closed_form_support_pulls: bool,
    /// μ·|K_nt|/K_nn of the heel's Delassus matrix K: how much of the normal impulse a sliding
    /// friction impulse undoes through the normal–tangential coupling, the factor by which
    /// rapier's normal-then-friction sweep contracts per relax sweep on a sliding contact
    /// (alternating). At 1 or above the sweep diverges: see [`friction_sweep_ratio`].
    pub friction_sweep_ratio: f64,
    /// The `unilateral` law for this impact and support hold (pinned, or unilateral with the
    /// support's μ), from the engine's pre-impact state.
    pub unilateral_law: LawReport,
    /// The largest difference between `unilateral` with the support pinned and the `engine` law
    /// (heel, support contact, every joint), relative to the largest impulse of the set.
    #[serde(rename = "unilateral_pinned_vs_engine_law_fraction")]
    pub unilateral_pinned_vs_engine_law: f64,
    /// Notes for the reader: the paper law's difference, the support hold, the regime.
    pub notes: Vec<String>,
    pub entries: Vec<Entry>,
}

/// μ·|K_nt|/K_nn for a heel Delassus matrix `k` (rows and columns t, n) and friction `mu`.
///
/// Rapier solves a contact's normal row, then its friction row clamped to μ times the normal
/// impulse just found. On a sliding contact (F_t = σμF_n on the cone) the friction impulse
/// changes the normal velocity by K_nt·F_t, which the next normal solve takes out of (or adds
/// to) F_n: the error of F_n is multiplied by μ·|K_nt|/K_nn per sweep, alternating in sign when
/// the friction lifts the heel (σ·K_nt > 0, the heel-strike case: friction backwards, heel
/// pushed up). Below 1 the sweeps converge; at 1 or above they diverge and end on a clamp —
/// zero impulse, or the inelastic normal impulse with the friction that stops the heel —
/// depending on the sweep count's parity.
pub fn friction_sweep_ratio(k: &[[f64; 2]; 2], mu: f64) -> f64 {
    mu * k[1][0].abs() / k[1][1]
}

/// The note on rapier's restitution pass and the window.
const RESTITUTION_NOTE: &str = "rapier's end-of-step restitution pass drives only the bouncing \
    contacts: the support is not re-solved in it, so the restitution impulse uses the heel's \
    normal mobility with the support free, and the support hold takes up the ball's resulting \
    velocity in the next step (hence the two-step window)";

/// Runs the cross-check of `scenario` for every time step of `options`.
pub fn crosscheck(scenario: &Scenario, options: &CrossCheckOptions) -> Result<CrossCheck> {
    check_time_steps(&options.dts_s)?;
    let mut closed_scenario = scenario.clone();
    closed_scenario.laws = Law::ALL.to_vec();
    let analysis = analyse(&closed_scenario);
    let laws = analysis.laws;
    let sweep_ratio = friction_sweep_ratio(&analysis.delassus, scenario.friction);
    let sliding = laws[Law::Engine.name()].regime == Regime::Slide && scenario.friction > 0.0;
    let diagnose = |error: Error| match error {
        Error::Engine(message)
            if sliding && sweep_ratio >= 1.0 && message.starts_with("no impact") =>
        {
            divergent_sweep(sweep_ratio, &analysis.delassus)
        }
        other => other,
    };
    let v_rel = scenario.relative_heel_velocity();
    let support_cf = laws[Law::Engine.name()].internal[Site::SupportContact.name()].vector;
    let settings = EngineSettings {
        gravity_m_per_s2: Vector2::zeros(),
        ..options.settings
    };
    let engine_law = Reference::of_law("engine law", &laws[Law::Engine.name()]);
    let (report, uni, pinned_difference) = laws_of_support(scenario, &settings, &engine_law)?;
    let mut entries = Vec::new();
    for &dt in &options.dts_s {
        let run_settings = EngineSettings {
            dt_s: dt,
            ..settings
        };
        let engine = measure(scenario, &run_settings, options.window_steps).map_err(diagnose)?;
        let unilateral_support = match settings.support {
            SupportHold::Pin => {
                Some(unilateral(scenario, &run_settings, options.window_steps).map_err(diagnose)?)
            }
            SupportHold::Surface | SupportHold::Friction(_) => None,
        };
        let frictionless = scenario.friction == 0.0;
        let pinned_rows = rows(&laws, &engine, v_rel.y, scenario.restitution, frictionless);
        let law_rows = rows_against(&uni, &engine, v_rel.y, frictionless);
        let (comparison, comparison_other) = match settings.support {
            SupportHold::Pin => (pinned_rows, law_rows),
            SupportHold::Surface | SupportHold::Friction(_) => (law_rows, pinned_rows),
        };
        entries.push(Entry {
            dt_s: dt,
            closed_form: laws.clone(),
            engine,
            unilateral_support,
            comparison,
            comparison_other,
        });
    }
    let mut notes = law_notes(
        scenario,
        &laws,
        sliding,
        sweep_ratio,
        settings.relax_iterations,
    );
    notes.push(support_note(settings.support, support_cf, &entries, v_rel));
    notes.push(RESTITUTION_NOTE.into());
    Ok(CrossCheck {
        scenario: scenario.file.display().to_string(),
        surface: scenario.surface,
        restitution: scenario.restitution,
        friction: scenario.friction,
        heel_velocity_relative_m_per_s: [v_rel.x, v_rel.y],
        method: Method::of(scenario, &settings, options.window_steps),
        closed_form_support_impulse: support_cf,
        closed_form_support_pulls: support_cf[1] < 0.0,
        friction_sweep_ratio: sweep_ratio,
        unilateral_pinned_vs_engine_law: pinned_difference,
        unilateral_law: report,
        notes,
        entries,
    })
}

/// The `unilateral` law for the support of `settings` (its report and its reference for the
/// rows), and how far `unilateral` with a pinned support is from the `engine` law
/// (`engine_law`), relative to the largest impulse.
fn laws_of_support(
    scenario: &Scenario,
    settings: &EngineSettings,
    engine_law: &Reference,
) -> Result<(LawReport, Reference, f64)> {
    let pinned_hold = settings.support == SupportHold::Pin;
    let report = LawReport::of(
        &unilateral_law(scenario, settings, settings.support)?,
        pinned_hold,
    );
    let pinned = if pinned_hold {
        report.clone()
    } else {
        LawReport::of(&unilateral_law(scenario, settings, SupportHold::Pin)?, true)
    };
    let name = if pinned_hold {
        "unilateral, pinned"
    } else {
        "unilateral"
    };
    let uni = Reference::of_unilateral(name, &report);
    let difference = pinned_difference(
        &Reference::of_unilateral("unilateral, pinned", &pinned),
        engine_law,
    );
    Ok((report, uni, difference))
}

/// The largest |a − b| over the heel, the support contact and every joint, relative to the
/// largest impulse of the two sets.
fn pinned_difference(a: &Reference, b: &Reference) -> f64 {
    let pairs = [(a.heel, b.heel), (a.support, b.support)]
        .into_iter()
        .chain(a.internal.iter().map(|(j, f)| (*f, b.internal[j])));
    let (mut diff, mut scale) = (0.0_f64, 0.0_f64);
    for (x, y) in pairs {
        diff = diff.max((x - y).amax());
        scale = scale.max(x.amax()).max(y.amax());
    }
    diff / scale
}

/// Every time step must be finite and in (0, 0.01] s, and at least one given.
fn check_time_steps(dts_s: &[f64]) -> Result<()> {
    if dts_s.is_empty() {
        return Err(Error::Argument {
            argument: "dt".into(),
            value: "[]".into(),
            reason: "give at least one time step".into(),
        });
    }
    for &dt in dts_s {
        if !dt.is_finite() || dt <= 0.0 || dt > 0.01 {
            return Err(Error::Argument {
                argument: "dt".into(),
                value: dt.to_string(),
                reason: "a time step in (0, 0.01] s".into(),
            });
        }
    }
    Ok(())
}

/// The error for an impact lost to a diverging normal-then-friction sweep
/// (μ·|K_nt|/K_nn = `sweep_ratio` ≥ 1 on the heel's Delassus matrix `k`).
fn divergent_sweep(sweep_ratio: f64, k: &[[f64; 2]; 2]) -> Error {
    Error::Engine(format!(
        "no impact: the heel touches the surface but carried no impulse in the first \
         step. The engine law slides here and μ·|K_nt|/K_nn = {sweep_ratio:.3} ≥ 1: \
         rapier's normal-then-friction sweep diverges on this contact (each friction \
         solve undoes more normal impulse than the normal solve put in), so no sweep \
         count resolves the impact, and an even count ends it with no heel impulse at \
         all. Lower μ below K_nn/|K_nt| = {:.3}, or give the heel a velocity at which it \
         sticks",
        k[1][1] / k[1][0].abs()
    ))
}

/// The same impact with the support ball on a unilateral contact (the surface's friction)
/// instead of the pin.
fn unilateral(
    scenario: &Scenario,
    pinned: &EngineSettings,
    window_steps: usize,
) -> Result<Unilateral> {
    let side = EngineSettings {
        support: SupportHold::Surface,
        ..*pinned
    };
    let m = measure(scenario, &side, window_steps)?;
    let v_rel = scenario.relative_heel_velocity();
    Ok(Unilateral {
        support_friction: scenario.friction,
        heel_impulse: m.heel_impulse,
        support_impulse: m.support_impulse,
        support_ball_velocity_after_relative: m.support_ball_velocity_after_relative,
        lifts: lifts(&m, v_rel),
        slides: slides(&m, v_rel),
        sinks: sinks(&m, v_rel),
    })
}

/// The notes on the laws: the paper law's difference from the engine law, the engine law's
/// regime, and on a sliding heel the sweep's convergence factor.
fn law_notes(
    scenario: &Scenario,
    laws: &BTreeMap<String, LawResult>,
    sliding: bool,
    sweep_ratio: f64,
    relax_iterations: usize,
) -> Vec<String> {
    let mut notes = Vec::new();
    let paper = &laws[Law::Paper.name()].external;
    let eng = &laws[Law::Engine.name()].external;
    notes.push(format!(
        "paper law (eq 10 normal, eq 12 tangential with (1+e), solved separately): ({:.4}, {:.4}) \
         N·s against the engine law's ({:.4}, {:.4}): the engine resolves a coupled inelastic \
         Coulomb impulse from the 2×2 heel matrix, then a normal-only restitution impulse; eq 12 \
         ignores the normal–tangential coupling and puts (1+e) on a no-slip tangential impulse, so \
         the paper's tangential impulse is not what any time-stepped contact produces",
        paper.tangential, paper.normal, eng.tangential, eng.normal
    ));
    notes.push(format!(
        "engine law regime at μ = {}: {:?}",
        scenario.friction,
        laws[Law::Engine.name()].regime
    ));
    if sliding {
        notes.push(format!(
            "the heel slides: rapier's normal-then-friction sweep converges on a sliding contact by \
             the factor μ·|K_nt|/K_nn = {sweep_ratio:.3} per relax sweep, alternating{}",
            if sweep_ratio >= 1.0 {
                " — at 1 or above it diverges and the engine cannot resolve this impact"
                    .to_string()
            } else {
                format!(
                    " ({relax_iterations} relax sweeps per substep here; on the default posture at \
                     μ = 0.8, ratio 0.62, 4 sweeps leave 1.5 % and 8 or more 0.2 %)"
                )
            }
        ));
    }
    notes
}

/// The note on the support hold: the pin and whether the closed form's support impulse
/// (`support_cf`, N·s) pulls, or whether the unilateral support lifted or slid.
fn support_note(
    hold: SupportHold,
    support_cf: Xy,
    entries: &[Entry],
    v_rel: Vector2<f64>,
) -> String {
    match hold {
        SupportHold::Pin => format!(
            "support ball pinned (revolute joint to the surface body), as the closed form holds it; \
             the pin's impulse is the body's total momentum change minus the heel impulse{}",
            if support_cf[1] < 0.0 {
                format!(
                    ". The closed form's support impulse pulls the ball down ({:.4} N·s normal): a \
                     unilateral contact cannot, see `unilateral_support`",
                    support_cf[1]
                )
            } else {
                String::new()
            }
        ),
        SupportHold::Surface | SupportHold::Friction(_) => {
            let lifted = entries.iter().any(|e| lifts(&e.engine, v_rel));
            let slid = entries.iter().any(|e| slides(&e.engine, v_rel));
            format!(
                "support ball on a unilateral contact{}{}",
                if lifted {
                    format!(
                        ": it lifted (the closed form's pinned support pulls it down by {:.4} \
                         N·s)",
                        support_cf[1]
                    )
                } else {
                    String::new()
                },
                if slid {
                    ": it slid; the comparison then holds for a different support than the closed \
                     form's pin"
                } else {
                    ""
                }
            )
        }
    }
}

impl Method {
    /// The method of a run at `settings` with a window of `window_steps`.
    fn of(scenario: &Scenario, settings: &EngineSettings, window_steps: usize) -> Method {
        let support_hold = match settings.support {
            SupportHold::Pin => "pin (revolute joint)".to_string(),
            SupportHold::Surface => format!("contact, μ = {}", scenario.friction),
            SupportHold::Friction(mu) => format!("contact, μ = {mu}"),
        };
        Method {
            gravity: "off (no weight in the window; the body starts in free flight at the \
                      scenario's velocity)"
                .into(),
            support_hold,
            window_steps,
            substeps: settings.substeps,
            pgs_iterations: settings.pgs_iterations,
            relax_iterations: settings.relax_iterations,
            contact_radius_m: settings.contact_radius_m,
            velocity_initialisation: "minimum kinetic energy in the surface frame with the heel's \
                                      relative velocity and the support ball at rest on the \
                                      surface, recomputed in engine coordinates"
                .into(),
            drift_correction: "every quantity read after the window (n steps) and after n + 1 \
                               steps and extrapolated back to the impact instant with its own \
                               post-impact rate: Q(0+) = Q(n) - n (Q(n+1) - Q(n))"
                .into(),
        }
    }
}

fn lifts(m: &EngineMeasurement, v_rel: Vector2<f64>) -> bool {
    m.support_ball_velocity_after_relative[1] > LIFT_FRACTION * v_rel.y.abs()
}

fn sinks(m: &EngineMeasurement, v_rel: Vector2<f64>) -> bool {
    m.support_ball_velocity_after_relative[1] < -LIFT_FRACTION * v_rel.y.abs()
}

fn slides(m: &EngineMeasurement, v_rel: Vector2<f64>) -> bool {
    m.support_ball_velocity_after_relative[0].abs() > LIFT_FRACTION * v_rel.y.abs()
}
