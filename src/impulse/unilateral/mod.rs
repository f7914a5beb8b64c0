//! The `unilateral` impact law: one impact of the floating body (base free, see [`body`]) with
//! every contact a unilateral Coulomb contact (or a bilateral pin) and every joint at a stop a
//! unilateral limit, resolved as the engine resolves an impact (docs/unilateral.md):
//!
//! 1. inelastic: all contacts and limits together, the complementarity problem of [`lcp`]
//!    solved exactly by its modes;
//! 2. restitution, rapier's end-of-step pass: each bouncy contact in turn (in the order given)
//!    gets a normal impulse that brings its normal velocity to −e·v_n⁻, the other contacts and the
//!    limits passive (pins held or passive, [`PinsInRestitution`]), its total normal impulse kept
//!    non-negative;
//! 3. settle, the next step: if the restitution pass left a contact or limit approaching (or a
//!    passive pin moving), the inelastic stage again from there (no contact is new any more).
//!
//! Outputs are in the closed form's conventions: impulses on the body, world frame, N·s; internal
//! impulses at the sites of [`crate::impulse::Site::JOINTS`], on the outer segment of the
//! support-rooted chain, the support foot's contacts together as `support_contact`.

pub mod body;
pub mod constraint;
pub mod lcp;

use crate::error::{Error, Result};
use crate::impulse::Role;
use crate::impulse::internal::{Accumulation, outboard_impulses};
use crate::model::Model;
use crate::scenario::Surface;
use body::{BELT_X, TRUNK_X};
use constraint::{MAX_CONTACTS, MAX_LIMITS, RowVector, Rows, preload_rows};
use lcp::{Solution, TOLERANCE};
use nalgebra::{SMatrix, Vector2};

pub use body::{Coordinates, FloatingBody, FloatingJoint, FloatingState};
pub use constraint::{Contact, Hold, Limit, Stop};
pub use lcp::{ContactMode, LimitMode, Mode};

/// How a pinned contact acts in the restitution pass.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum PinsInRestitution {
    /// Held, as a joint of the mechanism: with the support pinned the law is the closed form's
    /// `engine` law exactly.
    Held,
    /// Passive, as rapier's impulse-joint pin is (the settle stage then stops it).
    Passive,
}

/// The surface and the passes' options.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Options {
    /// The surface (an inertial belt adds its x to the coordinates).
    pub surface: Surface,
    /// The driven belt's speed along x, m/s (velocities are world; used on a driven belt only).
    pub belt_speed_m_per_s: f64,
    /// Pins in the restitution pass; [`PinsInRestitution::Held`] by default.
    pub pins: PinsInRestitution,
}

impl Options {
    /// Options on `surface` with a belt at rest and pins held.
    pub fn on(surface: Surface) -> Options {
        Options {
            surface,
            belt_speed_m_per_s: 0.0,
            pins: PinsInRestitution::Held,
        }
    }
}

/// One contact's impulses and velocities (x tangential, y normal; impulses on the body, N·s;
/// velocities relative to the surface, m/s).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ContactImpulse {
    /// World position of the point, m.
    pub point: Vector2<f64>,
    /// Total impulse of the three stages (the impulsive part: the standing impulse left out).
    pub impulse: Vector2<f64>,
    /// The contact's standing impulse over the impact ([`Contact::preload`]).
    pub standing: Vector2<f64>,
    /// The inelastic stage's impulse.
    pub inelastic: Vector2<f64>,
    /// The restitution pass's normal impulse.
    pub restitution: f64,
    /// The settle stage's impulse.
    pub settle: Vector2<f64>,
    pub velocity_before: Vector2<f64>,
    /// After the inelastic stage.
    pub velocity_inelastic: Vector2<f64>,
    pub velocity_after: Vector2<f64>,
    /// The inelastic stage's mode of this contact.
    pub mode: ContactMode,
}

/// One joint limit's impulse (away from its stop, N·m·s) and rate away from the stop (rad/s).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LimitImpulse {
    pub limit: Limit,
    /// Total impulse of the stages (≥ 0).
    pub impulse: f64,
    pub inelastic: f64,
    pub settle: f64,
    pub rate_before: f64,
    /// After the inelastic stage.
    pub rate_inelastic: f64,
    pub rate_after: f64,
    /// The inelastic stage's mode of this limit.
    pub mode: LimitMode,
}

/// The `unilateral` law at one impact.
#[derive(Debug, Clone)]
pub struct Unilateral {
    contacts: [ContactImpulse; MAX_CONTACTS],
    limits: [LimitImpulse; MAX_LIMITS],
    contact_count: usize,
    limit_count: usize,
    /// Generalised velocity before and after, in the input's frame ([`Coordinates`] order).
    pub velocity_before: Coordinates,
    pub velocity_after: Coordinates,
    pub velocity_jump: Coordinates,
    /// Internal impulses at [`crate::impulse::Site::JOINTS`], N·s, summed from the front foot
    /// inwards (momentum changes less external impulses outboard).
    pub internal: [Vector2<f64>; 7],
    /// The same from the support contacts' impulses outwards (equal by momentum balance).
    pub internal_from_support: [Vector2<f64>; 7],
    /// Total impulse of the support foot's contacts, N·s.
    pub support_contact: Vector2<f64>,
    /// Total impulse of the front foot's contacts (the striking heel's), N·s.
    pub front_external: Vector2<f64>,
    /// Kinetic energy of body and belt in the surface's frame, J.
    pub kinetic_energy_before: f64,
    pub kinetic_energy_after: f64,
    /// The inelastic stage's mode, and the settle stage's if it ran.
    pub inelastic_mode: Mode,
    pub settle_mode: Option<Mode>,
    /// Largest complementarity residual of the inelastic and settle stages (N·s, N·m·s).
    pub residual: f64,
    /// Modes tried by the two stages.
    pub modes_tried: usize,
}

impl Unilateral {
    /// Every contact's result, in the order given.
    pub fn contacts(&self) -> &[ContactImpulse] {
        &self.contacts[..self.contact_count]
    }

    /// Every limit's result, in the order given.
    pub fn limits(&self) -> &[LimitImpulse] {
        &self.limits[..self.limit_count]
    }
}

/// The `unilateral` law: the impact of `state` with `contacts` and `limits`.
pub fn unilateral(
    model: &Model,
    state: &FloatingState,
    contacts: &[Contact],
    limits: &[Limit],
    options: &Options,
) -> Result<Unilateral> {
    validate(state, contacts, limits, options)?;
    let body = FloatingBody::new(model, state, options.surface)?;
    let rows = Rows::new(&body, contacts, limits);
    let mut qd = state.velocity;
    if options.surface == Surface::BeltKinematic {
        qd[TRUNK_X] -= options.belt_speed_m_per_s;
    }
    let v0 = rows.velocity(&qd);
    let standing = preload_rows(contacts);
    let inelastic = stage(&rows, contacts, &v0, &standing, "inelastic")?;
    let restitution = restitution_pass(
        &rows,
        contacts,
        &v0,
        &inelastic.impulse,
        &standing,
        options.pins,
    );
    let v2 = v0 + rows.response(&(inelastic.impulse + restitution));
    let carried = preloaded_rows(contacts, &(standing + inelastic.impulse + restitution));
    let settle = if needs_settling(&rows, contacts, &v0, &v2, &carried) {
        Some(stage(&rows, contacts, &v2, &carried, "settle")?)
    } else {
        None
    };
    Ok(assemble(
        &body,
        &rows,
        contacts,
        limits,
        state,
        &qd,
        [&inelastic, &restitution_only(restitution, &v2)],
        settle.as_ref(),
    ))
}

/// One complementarity stage from row velocities `v`, the preloaded contacts' conditions holding
/// for `carried` + the stage's impulse: solved for that total from the velocity `carried` would
/// leave, v − W·carried, and returned as the stage's own impulse (velocities are v + W λ).
fn stage(
    rows: &Rows<'_>,
    contacts: &[Contact],
    v: &RowVector,
    carried: &RowVector,
    name: &str,
) -> Result<Solution> {
    let shifted = v - rows.response(carried);
    let mut solution = lcp::inelastic(rows, contacts, &shifted).map_err(|n| no_mode(name, n))?;
    solution.impulse -= carried;
    Ok(solution)
}

/// `impulse` on the rows of preloaded contacts, zero elsewhere: what the settle stage's
/// conditions add to (a contact without a standing impulse is held step by step, as rapier
/// clamps each step's impulse).
fn preloaded_rows(contacts: &[Contact], impulse: &RowVector) -> RowVector {
    let mut out = RowVector::zeros();
    for (c, contact) in contacts.iter().enumerate() {
        if contact.preloaded() {
            out[2 * c] = impulse[2 * c];
            out[2 * c + 1] = impulse[2 * c + 1];
        }
    }
    out
}

/// The restitution increments as a stage (its velocity after it; no mode of its own).
fn restitution_only(impulse: RowVector, velocity: &RowVector) -> Solution {
    Solution {
        impulse,
        velocity: *velocity,
        mode: Mode {
            contacts: [ContactMode::Separate; MAX_CONTACTS],
            limits: [LimitMode::Free; MAX_LIMITS],
        },
        residual: 0.0,
        tried: 0,
    }
}

fn no_mode(stage: &str, tried: usize) -> Error {
    Error::Impact {
        what: format!("{stage} stage"),
        reason: format!(
            "no mode of the contacts and limits meets the complementarity conditions \
             ({tried} modes checked)"
        ),
    }
}

/// Rapier's end-of-step restitution pass: for each bouncy contact that approached and took an
/// impulse in the inelastic stage, in order, the normal impulse that brings its normal velocity
/// to −e·v_n⁻ (unilateral contacts and limits passive; held pins react), its total (standing
/// impulse included) kept ≥ 0.
fn restitution_pass(
    rows: &Rows<'_>,
    contacts: &[Contact],
    v0: &RowVector,
    inelastic: &RowVector,
    standing: &RowVector,
    pins: PinsInRestitution,
) -> RowVector {
    let mut pinned = [0usize; 2 * MAX_CONTACTS];
    let mut held = 0;
    if pins == PinsInRestitution::Held {
        for (c, contact) in contacts.iter().enumerate() {
            if contact.hold == Hold::Pinned {
                pinned[held] = 2 * c;
                pinned[held + 1] = 2 * c + 1;
                held += 2;
            }
        }
    }
    let mut added = RowVector::zeros();
    for (c, contact) in contacts.iter().enumerate() {
        let n = 2 * c;
        if !contact.bouncy() || v0[n] >= 0.0 || standing[n] + inelastic[n] <= 0.0 {
            continue;
        }
        let target = -contact.restitution * v0[n];
        let current = v0[n] + rows.response(&(inelastic + added))[n];
        let (k_eff, reaction) = held_reaction(rows, &pinned[..held], n);
        let delta = ((target - current) / k_eff).max(-(standing[n] + inelastic[n] + added[n]));
        added[n] += delta;
        for (i, &p) in pinned[..held].iter().enumerate() {
            added[p] += reaction[i] * delta;
        }
    }
    added
}

/// The effective inverse mass of row `n` with the `pinned` rows held, W_nn + W_nP y, and the
/// pins' impulses per unit impulse at `n`, y = −W_PP⁻¹ W_Pn.
fn held_reaction(rows: &Rows<'_>, pinned: &[usize], n: usize) -> (f64, RowVector) {
    let w = &rows.delassus;
    if pinned.is_empty() {
        return (w[(n, n)], RowVector::zeros());
    }
    let mut a = SMatrix::zeros();
    let mut rhs = RowVector::zeros();
    for (i, &p) in pinned.iter().enumerate() {
        rhs[i] = -w[(p, n)];
        for (j, &q) in pinned.iter().enumerate() {
            a[(i, j)] = w[(p, q)];
        }
    }
    match lcp::solve_dense(&mut a, &mut rhs, pinned.len()) {
        Some(y) => {
            let k = w[(n, n)]
                + pinned
                    .iter()
                    .enumerate()
                    .map(|(i, &p)| w[(n, p)] * y[i])
                    .sum::<f64>();
            (k, y)
        }
        None => (w[(n, n)], RowVector::zeros()),
    }
}

/// Whether the restitution pass left a unilateral row approaching, a pin moving, or a preloaded
/// contact off its conditions on the `carried` totals (leaving or slipping while it still pushes
/// inside its cone).
fn needs_settling(
    rows: &Rows<'_>,
    contacts: &[Contact],
    v0: &RowVector,
    v2: &RowVector,
    carried: &RowVector,
) -> bool {
    let tol = TOLERANCE * v0.rows(0, rows.used()).amax();
    let tol_p = TOLERANCE * carried.amax();
    let contact_moves = contacts
        .iter()
        .enumerate()
        .any(|(c, contact)| match contact.hold {
            Hold::Unilateral if contact.preloaded() => {
                let (n, t) = (carried[2 * c], carried[2 * c + 1]);
                let pushes = n > tol_p;
                v2[2 * c] < -tol
                    || (pushes && v2[2 * c] > tol)
                    || (pushes
                        && v2[2 * c + 1].abs() > tol
                        && t.abs() < contact.friction * n - tol_p)
            }
            Hold::Unilateral => v2[2 * c] < -tol,
            Hold::Pinned => v2[2 * c].abs() > tol || v2[2 * c + 1].abs() > tol,
        });
    contact_moves || (0..rows.limits).any(|l| v2[2 * rows.contacts + l] < -tol)
}

/// Checks the input: sizes, finite values, friction and restitution ranges, distinct limits,
/// the belt coordinate.
fn validate(
    state: &FloatingState,
    contacts: &[Contact],
    limits: &[Limit],
    options: &Options,
) -> Result<()> {
    let bad = |what: String, reason: String| Err(Error::Impact { what, reason });
    if contacts.len() > MAX_CONTACTS || limits.len() > MAX_LIMITS {
        return bad(
            "constraints".into(),
            format!(
                "{} contacts and {} limits; at most {MAX_CONTACTS} and {MAX_LIMITS}",
                contacts.len(),
                limits.len()
            ),
        );
    }
    for (c, contact) in contacts.iter().enumerate() {
        let what = || format!("contact {c} ({})", contact.segment.name());
        if !(contact.point_local.x.is_finite() && contact.point_local.y.is_finite()) {
            return bad(what(), "the point is not finite".into());
        }
        if contact.hold == Hold::Unilateral {
            if !(contact.friction.is_finite() && contact.friction >= 0.0) {
                return bad(
                    what(),
                    format!("friction {} must be finite and ≥ 0", contact.friction),
                );
            }
            if !(0.0..=1.0).contains(&contact.restitution) {
                return bad(
                    what(),
                    format!("restitution {} must lie in [0, 1]", contact.restitution),
                );
            }
            let p = contact.preload;
            if !(p.x.is_finite() && p.y >= 0.0 && p.y.is_finite())
                || p.x.abs() > contact.friction * p.y * (1.0 + 1e-9)
            {
                return bad(
                    what(),
                    format!(
                        "preload ({}, {}) N·s must push (y ≥ 0) inside the friction cone \
                         |x| ≤ μ·y, μ = {}",
                        p.x, p.y, contact.friction
                    ),
                );
            }
        } else if contact.preloaded() {
            return bad(
                what(),
                "a pin carries no preload: it holds whatever the impact needs".into(),
            );
        }
    }
    for (l, limit) in limits.iter().enumerate() {
        if limits[..l].iter().any(|other| other.joint == limit.joint) {
            return bad(
                format!("limit {l}"),
                format!(
                    "{} is listed twice: a joint is at one stop",
                    limit.joint.name()
                ),
            );
        }
    }
    validate_state(state, options)
}

fn validate_state(state: &FloatingState, options: &Options) -> Result<()> {
    let bad = |what: &str, reason: String| {
        Err(Error::Impact {
            what: what.into(),
            reason,
        })
    };
    let p = &state.posture;
    let angles = [
        p.trunk_lean,
        p.front_hip,
        p.front_knee,
        p.front_ankle,
        p.support_hip,
        p.support_knee,
        p.support_ankle,
    ];
    if !angles.iter().all(|a| a.is_finite()) || !state.trunk_com.iter().all(|x| x.is_finite()) {
        return bad(
            "state",
            "the posture or the trunk position is not finite".into(),
        );
    }
    if !state.velocity.iter().all(|x| x.is_finite()) {
        return bad(
            "state",
            format!("the velocity {} is not finite", state.velocity.transpose()),
        );
    }
    let belted = matches!(options.surface, Surface::BeltInertial { .. });
    if !belted && state.velocity[BELT_X] != 0.0 {
        return bad(
            "state",
            format!(
                "belt rate {} m/s on {}: the belt coordinate moves on an inertial belt only",
                state.velocity[BELT_X],
                options.surface.name()
            ),
        );
    }
    if !options.belt_speed_m_per_s.is_finite() {
        return bad(
            "options",
            format!("belt speed {} m/s", options.belt_speed_m_per_s),
        );
    }
    Ok(())
}

/// The outputs from the stages' row impulses.
#[allow(clippy::too_many_arguments)]
fn assemble(
    body: &FloatingBody,
    rows: &Rows<'_>,
    contacts: &[Contact],
    limits: &[Limit],
    state: &FloatingState,
    qd: &Coordinates,
    [inelastic, restitution]: [&Solution; 2],
    settle: Option<&Solution>,
) -> Unilateral {
    let settle_impulse = settle.map_or(RowVector::zeros(), |s| s.impulse);
    let total = inelastic.impulse + restitution.impulse + settle_impulse;
    let v0 = rows.velocity(qd);
    let v_after = v0 + rows.response(&total);
    let jump = rows.jump(&total);
    let pair = |x: &RowVector, c: usize| Vector2::new(x[2 * c + 1], x[2 * c]);
    let contact_out = std::array::from_fn(|c| ContactImpulse {
        point: rows.points[c],
        impulse: pair(&total, c),
        standing: contacts.get(c).map_or(Vector2::zeros(), |k| k.preload),
        inelastic: pair(&inelastic.impulse, c),
        restitution: restitution.impulse[2 * c],
        settle: pair(&settle_impulse, c),
        velocity_before: pair(&v0, c),
        velocity_inelastic: pair(&inelastic.velocity, c),
        velocity_after: pair(&v_after, c),
        mode: inelastic.mode.contacts[c],
    });
    let limit_out = std::array::from_fn(|l| {
        let r = 2 * rows.contacts + l;
        LimitImpulse {
            limit: limits.get(l).copied().unwrap_or(Limit {
                joint: FloatingJoint::FrontHip,
                stop: Stop::Lower,
            }),
            impulse: total[r],
            inelastic: inelastic.impulse[r],
            settle: settle_impulse[r],
            rate_before: v0[r],
            rate_inelastic: inelastic.velocity[r],
            rate_after: v_after[r],
            mode: inelastic.mode.limits[l],
        }
    });
    let on = |role: Role| -> Vector2<f64> {
        (0..rows.contacts)
            .filter(|&c| contacts[c].segment == role)
            .map(|c| pair(&total, c))
            .sum()
    };
    let (internal, internal_from_support) = internal_impulses(body, &jump, contacts, &total);
    Unilateral {
        contacts: contact_out,
        limits: limit_out,
        contact_count: contacts.len(),
        limit_count: limits.len(),
        velocity_before: state.velocity,
        velocity_after: state.velocity + jump,
        velocity_jump: jump,
        internal,
        internal_from_support,
        support_contact: on(Role::SupportFoot),
        front_external: on(Role::FrontFoot),
        kinetic_energy_before: body.kinetic_energy(qd),
        kinetic_energy_after: body.kinetic_energy(&(qd + jump)),
        inelastic_mode: inelastic.mode,
        settle_mode: settle.map(|s| s.mode),
        residual: inelastic.residual.max(settle.map_or(0.0, |s| s.residual)),
        modes_tried: inelastic.tried + settle.map_or(0, |s| s.tried),
    }
}

/// Internal impulses of the support-rooted chain by impulsive Newton–Euler: from the front foot
/// inwards (the closed form's route) and from the support contacts outwards.
fn internal_impulses(
    body: &FloatingBody,
    jump: &Coordinates,
    contacts: &[Contact],
    total: &RowVector,
) -> ([Vector2<f64>; 7], [Vector2<f64>; 7]) {
    let mut external = [Vector2::zeros(); 7];
    for (c, contact) in contacts.iter().enumerate() {
        external[contact.segment as usize] += Vector2::new(total[2 * c + 1], total[2 * c]);
    }
    let momentum = body.momentum_change(jump);
    // The support foot's contacts are the chain's first site, not an external impulse on it.
    let change: [Vector2<f64>; 7] = std::array::from_fn(|k| {
        if k == 0 {
            momentum[0]
        } else {
            momentum[k] - external[k]
        }
    });
    let inwards = outboard_impulses(&change, Vector2::zeros(), Accumulation::Inwards);
    let mut outwards = [external[0]; 7];
    for i in 1..7 {
        outwards[i] = outwards[i - 1] - change[i - 1];
    }
    (inwards, outwards)
}
