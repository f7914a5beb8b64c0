//! Treadmill ÷ ground impulse at the support knee and ankle against the belt's effective mass m_B
//! (belt, rollers and motor inertia reflected to the belt), with the driven belt (m_B → ∞) as the
//! limit. The paper gives no belt mass; its conclusion (treadmill > ground at the support leg)
//! depends on it, and this study shows where it holds.

use crate::error::{Error, Result};
use crate::impulse::{ImpactSystem, JOINTS, Law, evaluate_law};
use crate::scenario::{Scenario, Surface};

/// Internal impulse magnitude of one law at one joint of a scenario, N·s.
pub fn joint_impulse(scenario: &Scenario, law: Law, joint: &str) -> Result<f64> {
    let j = JOINTS
        .iter()
        .position(|&n| n == joint)
        .ok_or_else(|| Error::Argument {
            argument: "joint".into(),
            value: joint.into(),
            reason: format!("unknown joint; known: {}", JOINTS.join(", ")),
        })?;
    scenario.validate()?;
    let system = ImpactSystem::new(&scenario.model, &scenario.posture, scenario.surface);
    let out = evaluate_law(
        &system,
        law,
        scenario.relative_heel_velocity(),
        scenario.restitution,
        scenario.friction,
    );
    Ok(out.internal[j].norm())
}

/// `treadmill` on a belt of `mass_kg` (its velocities, e and friction kept).
pub fn on_belt(treadmill: &Scenario, mass_kg: f64) -> Scenario {
    let mut s = treadmill.clone();
    s.surface = Surface::BeltInertial { mass_kg };
    s
}

/// `treadmill` on a driven belt (infinite inertia).
pub fn on_driven_belt(treadmill: &Scenario) -> Scenario {
    let mut s = treadmill.clone();
    s.surface = Surface::BeltKinematic;
    s
}

/// Treadmill ÷ ground ratio of one joint under one law, against belt mass.
#[derive(Debug, Clone)]
pub struct JointRatio {
    pub law: Law,
    /// A name from `JOINTS`.
    pub joint: &'static str,
    /// One per mass of the study (dimensionless).
    pub ratio: Vec<f64>,
    /// The driven-belt ratio, the limit m_B → ∞.
    pub driven: f64,
    /// The ground impulse the ratios divide by, N·s.
    pub ground_n_s: f64,
    /// Belt masses (kg) within the study's range where the ratio crosses 1, in increasing order:
    /// below the first crossing (if the ratio falls with mass) the treadmill loads the joint
    /// more than the ground.
    pub crossings_kg: Vec<f64>,
    /// The first mass at or above the study's lightest where the ratio crosses 1, searched up to
    /// [`SEARCH_LIMIT_KG`] (so also beyond the study's heaviest); `None` if it never does.
    pub first_crossing_kg: Option<f64>,
}

/// How far (kg) [`JointRatio::first_crossing_kg`] is searched.
pub const SEARCH_LIMIT_KG: f64 = 1e6;

/// The belt-mass study.
#[derive(Debug, Clone)]
pub struct BeltMassStudy {
    /// Belt masses, kg, increasing.
    pub masses_kg: Vec<f64>,
    /// One per (law, joint) asked for, laws outermost.
    pub ratios: Vec<JointRatio>,
}

impl BeltMassStudy {
    /// The curve of one law at one joint.
    pub fn get(&self, law: Law, joint: &str) -> Option<&JointRatio> {
        self.ratios
            .iter()
            .find(|r| r.law == law && r.joint == joint)
    }
}

/// `n` masses from `lo` to `hi` (kg), equally spaced in log m.
pub fn log_spaced(lo: f64, hi: f64, n: usize) -> Vec<f64> {
    match n {
        0 => Vec::new(),
        1 => vec![lo],
        _ => {
            let (a, b) = (lo.ln(), hi.ln());
            (0..n)
                .map(|i| (a + (b - a) * i as f64 / (n - 1) as f64).exp())
                .collect()
        }
    }
}

/// Runs the study: for every law and joint, the ratio at every mass, the driven-belt limit and the
/// masses where the ratio crosses 1 (bisection in log m between samples that straddle 1).
pub fn belt_mass_study(
    ground: &Scenario,
    treadmill: &Scenario,
    masses_kg: &[f64],
    laws: &[Law],
    joints: &[&'static str],
) -> Result<BeltMassStudy> {
    if masses_kg.is_empty() || masses_kg.windows(2).any(|w| w[1] <= w[0]) {
        return Err(Error::Argument {
            argument: "belt masses".into(),
            value: format!("{masses_kg:?}"),
            reason: "must be a non-empty increasing list".into(),
        });
    }
    let mut ratios = Vec::new();
    for &law in laws {
        for &joint in joints {
            let ground_n_s = joint_impulse(ground, law, joint)?;
            if ground_n_s <= 0.0 {
                return Err(Error::Argument {
                    argument: "joint".into(),
                    value: joint.into(),
                    reason: format!("zero ground impulse under law `{}`: no ratio", law.name()),
                });
            }
            let ratio_at = |m: f64| -> Result<f64> {
                Ok(joint_impulse(&on_belt(treadmill, m), law, joint)? / ground_n_s)
            };
            let ratio = masses_kg
                .iter()
                .map(|&m| ratio_at(m))
                .collect::<Result<Vec<_>>>()?;
            let driven = joint_impulse(&on_driven_belt(treadmill), law, joint)? / ground_n_s;
            let mut crossings_kg = Vec::new();
            for k in 1..masses_kg.len() {
                let (r0, r1) = (ratio[k - 1] - 1.0, ratio[k] - 1.0);
                if r0 == 0.0 {
                    crossings_kg.push(masses_kg[k - 1]);
                } else if r0 * r1 < 0.0 {
                    crossings_kg.push(bisect_log(&ratio_at, masses_kg[k - 1], masses_kg[k], r0)?);
                }
            }
            if ratio.last() == Some(&1.0) {
                crossings_kg.push(masses_kg[masses_kg.len() - 1]);
            }
            let first_crossing_kg = first_crossing(&ratio_at, masses_kg[0])?;
            ratios.push(JointRatio {
                law,
                joint,
                ratio,
                driven,
                ground_n_s,
                crossings_kg,
                first_crossing_kg,
            });
        }
    }
    Ok(BeltMassStudy {
        masses_kg: masses_kg.to_vec(),
        ratios,
    })
}

/// The first mass ≥ `from` (kg) where ratio(m) − 1 changes sign, stepping by ×1.2 up to
/// [`SEARCH_LIMIT_KG`] and refining by bisection.
fn first_crossing(ratio_at: &impl Fn(f64) -> Result<f64>, from: f64) -> Result<Option<f64>> {
    let mut m = from;
    let mut f = ratio_at(m)? - 1.0;
    if f == 0.0 {
        return Ok(Some(m));
    }
    while m < SEARCH_LIMIT_KG {
        let next = (m * 1.2).min(SEARCH_LIMIT_KG);
        let g = ratio_at(next)? - 1.0;
        if g == 0.0 {
            return Ok(Some(next));
        }
        if f * g < 0.0 {
            return bisect_log(ratio_at, m, next, f).map(Some);
        }
        (m, f) = (next, g);
    }
    Ok(None)
}

/// The mass in [lo, hi] where ratio(m) = 1, given ratio(lo) − 1 = `f_lo` of opposite sign to
/// ratio(hi) − 1; bisection in log m to a relative width of 1e-9.
fn bisect_log(ratio_at: &impl Fn(f64) -> Result<f64>, lo: f64, hi: f64, f_lo: f64) -> Result<f64> {
    let (mut a, mut b, mut fa) = (lo.ln(), hi.ln(), f_lo);
    while b - a > 1e-9 {
        let m = 0.5 * (a + b);
        let fm = ratio_at(m.exp())? - 1.0;
        if fm == 0.0 {
            return Ok(m.exp());
        }
        if fa * fm < 0.0 {
            b = m;
        } else {
            a = m;
            fa = fm;
        }
    }
    Ok((0.5 * (a + b)).exp())
}
