//! Treadmill ÷ ground (T/G) impulse at every site under four support laws, on the paper's cases
//! and over the belt-speed study's speeds: what the paper's support-leg claim owes to its
//! bilateral pin.
//!
//! Laws (columns):
//! - `engine, pinned`: the closed form's `engine` law (coupled inelastic Coulomb stage, then a
//!   normal-only restitution pass), support ball pinned;
//! - `paper, pinned`: the paper's law as printed (eqs 10, 12 apart, (1 + e) on both);
//! - `unilateral`: the `unilateral` law, support ball a loaded (not new) unilateral Coulomb
//!   contact with the scenario's μ, the heel a new one with its μ and e; impulsive: no standing
//!   impulse (the rigid-impact limit);
//! - `unilateral + weight`: the same with the body's weight on the support ball over the walking
//!   engine's strike window ([`ENGINE_WINDOW_S`]) as its standing impulse.
//!
//! The pre-impact velocity field is the closed form's (minimum kinetic energy with the heel's
//! relative velocity and the support ball at rest), in the surface's frame.

use crate::engine::GRAVITY_M_PER_S2;
use crate::error::Result;
use crate::figures::numbers::{Numbers, surface_key};
use crate::impulse::unilateral::{Contact, FloatingState, Options, Unilateral, unilateral};
use crate::impulse::{FastSystem, Law, Role};
use crate::scenario::{Scenario, Surface};
use nalgebra::Vector2;
use std::fmt::Write;

use super::speed::{SITES, at_speed};

/// The walking engine's strike window at its default preset, s: the aligned 0.1 ms impact step
/// and one 0.5 ms step after it (docs/engine.md, "The impulsive part of a walking strike").
pub const ENGINE_WINDOW_S: f64 = 6e-4;

/// One support law of the study.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum SupportLaw {
    EnginePinned,
    PaperPinned,
    Unilateral,
    UnilateralWeight,
}

impl SupportLaw {
    /// The four laws, in column order.
    pub const ALL: [SupportLaw; 4] = [
        SupportLaw::EnginePinned,
        SupportLaw::PaperPinned,
        SupportLaw::Unilateral,
        SupportLaw::UnilateralWeight,
    ];

    /// Key in `figures.json`.
    pub fn key(self) -> &'static str {
        match self {
            SupportLaw::EnginePinned => "engine_pinned",
            SupportLaw::PaperPinned => "paper_pinned",
            SupportLaw::Unilateral => "unilateral",
            SupportLaw::UnilateralWeight => "unilateral_weight",
        }
    }

    /// Column label.
    pub fn label(self) -> &'static str {
        match self {
            SupportLaw::EnginePinned => "engine, pinned",
            SupportLaw::PaperPinned => "paper, pinned",
            SupportLaw::Unilateral => "unilateral",
            SupportLaw::UnilateralWeight => "unilateral + weight",
        }
    }
}

/// The standing impulse on the support ball under [`SupportLaw::UnilateralWeight`], N·s: the
/// body's weight over [`ENGINE_WINDOW_S`], normal (y) only.
pub fn standing_impulse(scenario: &Scenario) -> Vector2<f64> {
    Vector2::new(
        0.0,
        scenario.model.total_mass() * GRAVITY_M_PER_S2 * ENGINE_WINDOW_S,
    )
}

/// The `unilateral` law for `scenario`: heel and support ball unilateral, the ball carrying
/// `standing` (N·s) over the impact; the closed form's pre-impact velocity field.
pub fn unilateral_impact(scenario: &Scenario, standing: Vector2<f64>) -> Result<Unilateral> {
    let model = &scenario.model;
    let system = FastSystem::new(model, &scenario.posture, scenario.surface);
    let v_rel = scenario.relative_heel_velocity();
    let chain = system.pre_impact_velocity(v_rel);
    let state = FloatingState::pinned(model, &scenario.posture, chain.as_slice())?;
    let (mu, e) = (scenario.friction, scenario.restitution);
    let contacts = [
        Contact::unilateral(Role::FrontFoot, model.heel_local(), mu, e, true),
        Contact::unilateral(Role::SupportFoot, model.ball_local(), mu, e, false)
            .with_preload(standing),
    ];
    unilateral(
        model,
        &state,
        &contacts,
        &[],
        &Options::on(scenario.surface),
    )
}

/// Impulse magnitude at every site ([`SITES`] order: the heel, then `JOINTS`), N·s, of
/// `scenario` under `law`.
pub fn site_impulses(scenario: &Scenario, law: SupportLaw) -> Result<[f64; 8]> {
    scenario.validate()?;
    let pinned = |l: Law| {
        let system = FastSystem::new(&scenario.model, &scenario.posture, scenario.surface);
        let r = system.law_routes(
            l,
            scenario.relative_heel_velocity(),
            scenario.restitution,
            scenario.friction,
        );
        std::array::from_fn(|k| {
            if k == 0 {
                r.external.vector.norm()
            } else {
                r.internal[k - 1].norm()
            }
        })
    };
    let free = |standing| -> Result<[f64; 8]> {
        let u = unilateral_impact(scenario, standing)?;
        Ok(std::array::from_fn(|k| match k {
            0 => u.front_external.norm(),
            1 => u.support_contact.norm(),
            _ => u.internal[k - 1].norm(),
        }))
    };
    match law {
        SupportLaw::EnginePinned => Ok(pinned(Law::Engine)),
        SupportLaw::PaperPinned => Ok(pinned(Law::Paper)),
        SupportLaw::Unilateral => free(Vector2::zeros()),
        SupportLaw::UnilateralWeight => free(standing_impulse(scenario)),
    }
}

/// One law's impulses on both surfaces at one speed.
#[derive(Debug, Clone, PartialEq)]
pub struct LawRatios {
    pub law: SupportLaw,
    /// Impulse magnitudes, [`SITES`] order, N·s.
    pub ground: [f64; 8],
    pub treadmill: [f64; 8],
}

impl LawRatios {
    /// Treadmill ÷ ground at site `k` ([`SITES`] order); NaN where the ground impulse is zero.
    pub fn ratio(&self, k: usize) -> f64 {
        if self.ground[k] == 0.0 {
            f64::NAN
        } else {
            self.treadmill[k] / self.ground[k]
        }
    }
}

/// The speeds of the study, m/s: every other speed of the belt-speed study (Fig 8's 0.8–1.6).
pub fn study_speeds() -> Vec<f64> {
    crate::figures::speed::speeds()
        .into_iter()
        .step_by(2)
        .collect()
}

/// The treadmill surfaces of the study: the file's, then inertial belts of these masses (kg).
pub const BELT_MASSES_KG: [f64; 3] = [5.0, 20.0, 200.0];

/// One treadmill surface against the ground at one speed (`None`: as the files give it).
#[derive(Debug, Clone)]
pub struct Case {
    pub surface: Surface,
    pub speed_m_per_s: Option<f64>,
    /// One per law, [`SupportLaw::ALL`] order.
    pub laws: Vec<LawRatios>,
}

impl Case {
    /// The case's column of one law.
    pub fn law(&self, law: SupportLaw) -> &LawRatios {
        self.laws
            .iter()
            .find(|r| r.law == law)
            .expect("every law is in a case")
    }
}

/// The study: the paper's cases on each treadmill surface, then the same at each speed of the
/// belt-speed study.
#[derive(Debug, Clone)]
pub struct SupportStudy {
    pub ground_file: String,
    pub treadmill_file: String,
    /// The paper's velocities, e and μ: the treadmill file's surface, then the inertial belts.
    pub paper: Vec<Case>,
    /// By speed (paper's convention), for the same surfaces.
    pub by_speed: Vec<Case>,
}

/// All laws on `ground` and `treadmill`.
fn all_laws(ground: &Scenario, treadmill: &Scenario) -> Result<Vec<LawRatios>> {
    SupportLaw::ALL
        .iter()
        .map(|&law| {
            Ok(LawRatios {
                law,
                ground: site_impulses(ground, law)?,
                treadmill: site_impulses(treadmill, law)?,
            })
        })
        .collect()
}

/// The treadmill surfaces of the study for a `treadmill` scenario.
fn surfaces(treadmill: &Scenario) -> Vec<Surface> {
    let belts = BELT_MASSES_KG.map(|mass_kg| Surface::BeltInertial { mass_kg });
    std::iter::once(treadmill.surface)
        .chain(belts.into_iter().filter(|&b| b != treadmill.surface))
        .collect()
}

/// Runs the study on the paper's `ground` and `treadmill` cases (the treadmill also on the
/// inertial belts of [`BELT_MASSES_KG`]) and at `speeds_m_per_s` (the paper's convention,
/// [`at_speed`]).
pub fn support_study(
    ground: &Scenario,
    treadmill: &Scenario,
    speeds_m_per_s: &[f64],
) -> Result<SupportStudy> {
    let (mut paper, mut by_speed) = (Vec::new(), Vec::new());
    for surface in surfaces(treadmill) {
        let belt = Scenario {
            surface,
            ..treadmill.clone()
        };
        paper.push(Case {
            surface,
            speed_m_per_s: None,
            laws: all_laws(ground, &belt)?,
        });
        for &v in speeds_m_per_s {
            by_speed.push(Case {
                surface,
                speed_m_per_s: Some(v),
                laws: all_laws(&at_speed(ground, v)?, &at_speed(&belt, v)?)?,
            });
        }
    }
    Ok(SupportStudy {
        ground_file: ground.file.display().to_string(),
        treadmill_file: treadmill.file.display().to_string(),
        paper,
        by_speed,
    })
}

/// Index of a site in [`SITES`].
fn site(name: &str) -> usize {
    SITES
        .iter()
        .position(|&s| s == name)
        .expect("a site of SITES")
}

/// The study as text: the paper's cases site by site on each treadmill surface, then the
/// support knee and ankle by speed.
pub fn support_table(s: &SupportStudy) -> String {
    let mut out = String::new();
    let _ = writeln!(
        out,
        "Treadmill ÷ ground impulse (T/G) by support law: {} vs {}",
        s.treadmill_file, s.ground_file
    );
    let _ = writeln!(
        out,
        "unilateral: support ball a unilateral Coulomb contact (scenario μ), impulsive; \
         + weight: body weight over the engine's {:.1} ms window on the ball \
         (cells: T/G, ground → treadmill impulse in N·s; — where the ground impulse is 0)",
        ENGINE_WINDOW_S * 1e3
    );
    for case in &s.paper {
        let _ = write!(out, "\n{:<16}", surface_key(case.surface));
        for law in SupportLaw::ALL {
            let _ = write!(out, "{:>21}", law.label());
        }
        let _ = writeln!(out);
        for (k, name) in SITES.iter().enumerate() {
            let _ = write!(out, "{name:<16}");
            for r in &case.laws {
                let _ = write!(out, "{:>21}", ratio_cell(r, k));
            }
            let _ = writeln!(out);
        }
    }
    for joint in ["support_knee", "support_ankle"] {
        let _ = write!(out, "\n{joint} T/G by speed\n{:<24}", "surface, m/s");
        for law in SupportLaw::ALL {
            let _ = write!(out, "{:>21}", law.label());
        }
        let _ = writeln!(out);
        for case in &s.by_speed {
            let v = case.speed_m_per_s.unwrap_or(f64::NAN);
            let _ = write!(
                out,
                "{:<24}",
                format!("{} {v:.2}", surface_key(case.surface))
            );
            for r in &case.laws {
                let _ = write!(out, "{:>21.3}", r.ratio(site(joint)));
            }
            let _ = writeln!(out);
        }
    }
    out
}

/// "T/G (ground → treadmill)" for one law at site `k`.
fn ratio_cell(r: &LawRatios, k: usize) -> String {
    let ratio = r.ratio(k);
    let shown = if ratio.is_finite() {
        format!("{ratio:.3}")
    } else {
        "—".into()
    };
    format!("{shown} ({:.3}→{:.3})", r.ground[k], r.treadmill[k])
}

/// A few lines for the terminal: the support knee and ankle T/G of the paper's cases by law, on
/// each treadmill surface.
pub fn support_summary(s: &SupportStudy) -> String {
    let mut out = String::from("support-leg T/G (knee, ankle) by support law, paper's cases:\n");
    for case in &s.paper {
        let cells: Vec<String> = case
            .laws
            .iter()
            .map(|r| {
                format!(
                    "{} {:.3}, {:.3}",
                    r.law.label(),
                    r.ratio(site("support_knee")),
                    r.ratio(site("support_ankle"))
                )
            })
            .collect();
        let _ = writeln!(
            out,
            "  {:<12} {}",
            surface_key(case.surface),
            cells.join("; ")
        );
    }
    out
}

/// The study's numbers for `figures.json` (stem `support_laws`):
/// `paper.SURFACE.LAW.SITE.ratio`, `.ground_n_s`, `.treadmill_n_s`;
/// `speed.SURFACE.V.LAW.SITE.ratio`, `.ground_n_s`, `.treadmill_n_s` (V with two decimals) at the
/// heel and the support knee and ankle; `standing_impulse_n_s` (the paper's ground case) and `window_ms`.
pub fn support_numbers(s: &SupportStudy, ground: &Scenario) -> Numbers {
    let mut n = Numbers::default();
    for case in &s.paper {
        let surface = surface_key(case.surface);
        for r in &case.laws {
            for (k, name) in SITES.iter().enumerate() {
                let key = format!("paper.{surface}.{}.{name}", r.law.key());
                n.put(format!("{key}.ratio"), r.ratio(k));
                n.put(format!("{key}.ground_n_s"), r.ground[k]);
                n.put(format!("{key}.treadmill_n_s"), r.treadmill[k]);
            }
        }
    }
    for case in &s.by_speed {
        let (surface, v) = (
            surface_key(case.surface),
            case.speed_m_per_s.unwrap_or(f64::NAN),
        );
        for r in &case.laws {
            for name in ["front_heel", "support_knee", "support_ankle"] {
                let (k, key) = (
                    site(name),
                    format!("speed.{surface}.{v:.2}.{}.{name}", r.law.key()),
                );
                n.put(format!("{key}.ratio"), r.ratio(k));
                n.put(format!("{key}.ground_n_s"), r.ground[k]);
                n.put(format!("{key}.treadmill_n_s"), r.treadmill[k]);
            }
        }
    }
    n.put("standing_impulse_n_s", standing_impulse(ground).y);
    n.put("window_ms", ENGINE_WINDOW_S * 1e3);
    n
}
