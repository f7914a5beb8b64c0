//! The `unilateral` law's input from the engine's pre-impact state of a walking strike: the
//! floating state in the law's coordinates, the contacts (the striking heel, every loaded point
//! of the support foot with its standing impulse) and the joints at a stop; and the two walking
//! laws evaluated on it (docs/engine.md, "Every joint in walks").

use super::strike::LawRecord;
use crate::engine::{FootPoint, SegmentId, World};
use crate::error::Result;
use crate::impulse::unilateral::{
    Contact, ContactMode, FloatingBody, FloatingJoint, FloatingState, Limit, LimitMode, Options,
    Stop, Unilateral,
    body::{BELT_X, Coordinates, TRUNK_ANGLE, TRUNK_X, TRUNK_Y},
    constraint::{RowVector, Rows},
    unilateral,
};
use crate::impulse::{JOINTS, Regime, Role};
use crate::model::Model;
use crate::posture::{Posture, Side};
use crate::scenario::Surface;
use crate::tree::rotation;
use nalgebra::{DMatrix, DVector, Vector2};
use serde::Serialize;
use std::collections::BTreeMap;

/// A joint within this of a stop (or past it), and not moving away from it, is at the stop,
/// rad (0.1°; the engine's joints on a stop sit 0–0.02° past it, docs/engine.md).
pub const STOP_TOLERANCE_RAD: f64 = 1.75e-3;

/// The support foot's contact points in [`FootPoint::ALL`] order.
const POINTS: [FootPoint; 2] = FootPoint::ALL;

/// What the law needs of the engine just before a strike's impact step, with `front` striking.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SupportState {
    /// The floating body's state: posture (front = the striking leg), trunk COM, generalised
    /// velocity in the law's coordinates (world frame; the belt's x rate on an inertial belt).
    pub state: FloatingState,
    /// Contact impulse on the support foot's heel and ball in the step before ([`FootPoint::ALL`]
    /// order, on the body, world frame, N·s; zero where the point carried no load).
    pub support_impulse: [Vector2<f64>; 2],
    /// Length of that step, s.
    pub step_s: f64,
    /// Contact impulse on the support foot's heel and ball over the clean measurement's window
    /// in its reference fork (the window stepped without the striking foot's contacts: what
    /// the support carried with no impact), [`FootPoint::ALL`] order, N·s; `None` until the
    /// window is measured, or without a fork.
    pub window_support_impulse: Option<[Vector2<f64>; 2]>,
    /// The stop each joint is at, [`FloatingJoint::ALL`] order.
    pub stops: [Option<Stop>; 6],
    /// Height of the striking ball's contact sphere above the surface, m, and the ball's
    /// vertical velocity relative to it, m/s.
    pub front_ball_gap_m: f64,
    pub front_ball_vy_m_per_s: f64,
    /// The driven belt's velocity along x, m/s (0 elsewhere).
    pub belt_speed_m_per_s: f64,
    /// Where each foot point's contact sphere touches now (its lowest point), in the foot's
    /// frame, m: [front, support] × [`FootPoint::ALL`]. The spheres roll as the feet turn, so
    /// this is not the model's heel or ball point once a foot has turned from the angle its
    /// spheres sit at (flat in walks, `SphereCentre::Sole`; the engine's contact Jacobian is
    /// the touching point's, docs/engine.md).
    pub points_local: [[Vector2<f64>; 2]; 2],
}

/// The lowest point of a foot point's contact sphere in the foot's frame, m.
fn touching_point_local(world: &World, side: Side, point: FootPoint) -> Vector2<f64> {
    let foot = SegmentId::Foot(side);
    let p = world.contact_sphere_lowest_point(side, point);
    let ankle = world.point_world(foot, Vector2::zeros());
    rotation(-world.segment_angle(foot)) * (p - ankle)
}

/// The engine segment carried by a joint of the floating body, `front` striking.
fn segment_of(joint: FloatingJoint, front: Side) -> SegmentId {
    let support = front.other();
    match joint {
        FloatingJoint::FrontHip => SegmentId::Thigh(front),
        FloatingJoint::FrontKnee => SegmentId::Shank(front),
        FloatingJoint::FrontAnkle => SegmentId::Foot(front),
        FloatingJoint::SupportHip => SegmentId::Thigh(support),
        FloatingJoint::SupportKnee => SegmentId::Shank(support),
        FloatingJoint::SupportAnkle => SegmentId::Foot(support),
    }
}

/// The stop a joint at coordinate `q` moving at `rate` is at, if any: within
/// [`STOP_TOLERANCE_RAD`] of an end of `range` (or past it) and not moving away.
pub fn stop_of(q: f64, rate: f64, range: [f64; 2]) -> Option<Stop> {
    if q <= range[0] + STOP_TOLERANCE_RAD && rate <= 0.0 {
        Some(Stop::Lower)
    } else if q >= range[1] - STOP_TOLERANCE_RAD && rate >= 0.0 {
        Some(Stop::Upper)
    } else {
        None
    }
}

impl SupportState {
    /// Reads the world before the impact step with `front` striking; `posture` is the world's
    /// posture with `front` as the striking leg.
    pub fn read(world: &World, front: Side, posture: &Posture) -> SupportState {
        let qd = world.generalized_velocity();
        let layout = world.layout();
        let mut velocity = Coordinates::zeros();
        if let Some(b) = layout.belt {
            velocity[BELT_X] = qd[b];
        }
        velocity[TRUNK_X] = qd[0];
        velocity[TRUNK_Y] = qd[1];
        velocity[TRUNK_ANGLE] = qd[2];
        let model = world.model();
        let q = FloatingJoint::angles(posture);
        let mut stops = [None; 6];
        for (k, joint) in FloatingJoint::ALL.into_iter().enumerate() {
            let dof = layout
                .joint_of(segment_of(joint, front))
                .expect("a leg segment has a joint");
            velocity[joint.coordinate()] = qd[dof];
            stops[k] = stop_of(q[k], qd[dof], joint.range(model));
        }
        let support = front.other();
        let loaded = |p| {
            let c = world.contact_impulse(support, p);
            if c.normal > 0.0 {
                c.on_body
            } else {
                Vector2::zeros()
            }
        };
        let ball_v = super::state::foot_point_velocity(world, front, FootPoint::Ball);
        SupportState {
            state: FloatingState {
                posture: *posture,
                trunk_com: world.com_world(SegmentId::Trunk),
                velocity,
            },
            support_impulse: POINTS.map(loaded),
            step_s: world.last_step_s(),
            window_support_impulse: None,
            stops,
            front_ball_gap_m: world.contact_sphere_lowest_point(front, FootPoint::Ball).y,
            front_ball_vy_m_per_s: ball_v.y,
            belt_speed_m_per_s: match world.surface_kind() {
                Surface::BeltKinematic => world.surface_velocity().x,
                _ => 0.0,
            },
            points_local: [front, support]
                .map(|side| POINTS.map(|p| touching_point_local(world, side, p))),
        }
    }

    /// Whether the striking ball reaches the surface within an impact step of `impact_step_s`
    /// at its present vertical velocity (then it is a contact of the impact too).
    pub fn front_ball_in_reach(&self, impact_step_s: f64) -> bool {
        self.front_ball_gap_m <= (-self.front_ball_vy_m_per_s * impact_step_s).max(0.0)
    }

    /// The standing impulse of support point `k` ([`FootPoint::ALL`] order) over a window of
    /// `window_s` (x tangential, y normal, N·s): what the point carried over the window in the
    /// clean measurement's reference fork, else its contact force in the step before × the
    /// window; brought inside the cone of friction `mu` where the engine's clamp left it a
    /// rounding outside.
    pub fn standing_impulse(&self, k: usize, window_s: f64, mu: f64) -> Vector2<f64> {
        let p = match self.window_support_impulse {
            Some(w) => w[k],
            None => self.support_impulse[k] * (window_s / self.step_s),
        };
        let limit = mu * p.y.max(0.0);
        Vector2::new(p.x.clamp(-limit, limit), p.y.max(0.0))
    }
}

/// Which contacts the law was given, in order: its contact list's names.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ContactName {
    FrontHeel,
    FrontBall,
    SupportHeel,
    SupportBall,
}

impl ContactName {
    /// Name in `strikes.jsonl`.
    pub fn name(self) -> &'static str {
        match self {
            ContactName::FrontHeel => "front_heel",
            ContactName::FrontBall => "front_ball",
            ContactName::SupportHeel => "support_heel",
            ContactName::SupportBall => "support_ball",
        }
    }
}

/// The law's constraints at a strike: contacts (the striking heel first) with their names, and
/// the joints at a stop.
#[derive(Debug, Clone)]
pub struct LawInput {
    pub contacts: Vec<Contact>,
    pub names: Vec<ContactName>,
    pub limits: Vec<Limit>,
    pub options: Options,
}

impl LawInput {
    /// The constraints of `s` on `surface`: the striking heel (new, `mu`, `e`), the striking ball
    /// when it is within reach in the impact step, every loaded support point (not new) with its
    /// standing impulse over `window_s` (`None`: the rigid-impact limit, none), every joint at a
    /// stop.
    pub fn new(
        s: &SupportState,
        surface: Surface,
        (mu, e): (f64, f64),
        impact_step_s: f64,
        window_s: Option<f64>,
    ) -> LawInput {
        let [front, support] = s.points_local;
        let mut contacts = vec![Contact::unilateral(Role::FrontFoot, front[0], mu, e, true)];
        let mut names = vec![ContactName::FrontHeel];
        if s.front_ball_in_reach(impact_step_s) {
            contacts.push(Contact::unilateral(Role::FrontFoot, front[1], mu, e, true));
            names.push(ContactName::FrontBall);
        }
        for (k, point) in POINTS.into_iter().enumerate() {
            if s.support_impulse[k].y <= 0.0 {
                continue;
            }
            let mut c = Contact::unilateral(Role::SupportFoot, support[k], mu, e, false);
            if let Some(w) = window_s {
                c = c.with_preload(s.standing_impulse(k, w, mu));
            }
            contacts.push(c);
            names.push(match point {
                FootPoint::Heel => ContactName::SupportHeel,
                FootPoint::Ball => ContactName::SupportBall,
            });
        }
        let limits = FloatingJoint::ALL
            .into_iter()
            .zip(s.stops)
            .filter_map(|(joint, stop)| stop.map(|stop| Limit { joint, stop }))
            .collect();
        LawInput {
            contacts,
            names,
            limits,
            options: Options {
                belt_speed_m_per_s: s.belt_speed_m_per_s,
                ..Options::on(surface)
            },
        }
    }

    /// The same input without the striking foot's contacts (the engine's reference fork).
    pub fn reference(&self) -> LawInput {
        let keep: Vec<bool> = self
            .names
            .iter()
            .map(|n| !matches!(n, ContactName::FrontHeel | ContactName::FrontBall))
            .collect();
        let pick = |i: usize| keep[i];
        LawInput {
            contacts: (0..self.contacts.len())
                .filter(|&i| pick(i))
                .map(|i| self.contacts[i])
                .collect(),
            names: (0..self.names.len())
                .filter(|&i| pick(i))
                .map(|i| self.names[i])
                .collect(),
            limits: self.limits.clone(),
            options: self.options,
        }
    }

    /// The `unilateral` law of this input at `state`.
    pub fn evaluate(&self, model: &Model, state: &FloatingState) -> Result<Unilateral> {
        unilateral(model, state, &self.contacts, &self.limits, &self.options)
    }
}

/// The name of a contact mode in `strikes.jsonl`.
pub fn mode_name(mode: ContactMode) -> &'static str {
    match mode {
        ContactMode::Separate => "separate",
        ContactMode::Stick => "stick",
        ContactMode::SlideForward => "slide_forward",
        ContactMode::SlideBackward => "slide_backward",
        ContactMode::Frictionless => "frictionless",
        ContactMode::Pinned => "pinned",
    }
}

/// The walking laws' names in `strikes.jsonl` (`laws.<name>`): the support as the engine has it
/// (standing impulses over the clean measurement's window), and the rigid-impact limit (none).
pub const UNILATERAL: &str = "unilateral";
pub const UNILATERAL_RIGID: &str = "unilateral_rigid";

/// What a support foot did under a law (each loaded point's mode in the law's last stage).
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum SupportOutcome {
    /// Every loaded point sticks (or the foot carried no load).
    Held,
    /// A point slides, none lifts.
    Slides,
    /// Some points lift, not all.
    PartlyLifts,
    /// Every loaded point lifts.
    Lifts,
}

impl SupportOutcome {
    /// Every outcome, in order.
    pub const ALL: [SupportOutcome; 4] = [
        SupportOutcome::Held,
        SupportOutcome::Slides,
        SupportOutcome::PartlyLifts,
        SupportOutcome::Lifts,
    ];

    /// Name in `run.json`.
    pub fn name(self) -> &'static str {
        match self {
            SupportOutcome::Held => "held",
            SupportOutcome::Slides => "slides",
            SupportOutcome::PartlyLifts => "partly_lifts",
            SupportOutcome::Lifts => "lifts",
        }
    }
}

/// A walking law's modes at a strike (`strikes.jsonl`, `unilateral_modes.<law>`).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct LawModes {
    /// Each contact's mode in the inelastic stage, by name.
    pub contacts: BTreeMap<&'static str, &'static str>,
    /// Each contact's mode in the settle stage, if it ran.
    pub settle: Option<BTreeMap<&'static str, &'static str>>,
    /// Each joint at a stop: `active` if its limit acted in a stage, else `free`.
    pub limits: BTreeMap<&'static str, &'static str>,
    /// Each support point's standing impulse [x, y], N·s (zero: the rigid limit).
    #[serde(rename = "standing_n_s")]
    pub standing: BTreeMap<&'static str, [f64; 2]>,
    /// Each contact's velocity relative to the surface before the impact [x, y], m/s.
    #[serde(rename = "velocity_before_m_per_s")]
    pub velocity_before: BTreeMap<&'static str, [f64; 2]>,
    /// The support contacts' impulse of the impact (strike − reference) [x, y], N·s.
    #[serde(rename = "support_impulse_n_s")]
    pub support_impulse: [f64; 2],
    /// The support contacts' impulse in the reference (the law without the striking foot's
    /// contacts) [x, y], N·s: what the law's support does without an impact.
    #[serde(rename = "reference_support_n_s")]
    pub reference_support: [f64; 2],
    /// The engine's support points' velocity before the impact [x, y], m/s, taken out of the
    /// law's state (`without_support_creep`).
    #[serde(rename = "support_creep_m_per_s")]
    pub support_creep: BTreeMap<&'static str, [f64; 2]>,
    /// What the support foot did.
    pub support: SupportOutcome,
}

/// One walking law at a strike: its record, vectors and modes.
#[derive(Debug, Clone)]
pub struct WalkingLaw {
    pub record: LawRecord,
    /// The striking heel's impulse, N·s.
    pub heel: Vector2<f64>,
    /// Internal impulses at every site, `JOINTS` order, N·s.
    pub internal: [Vector2<f64>; 7],
    pub modes: LawModes,
}

fn regime_of(mode: ContactMode) -> Regime {
    match mode {
        ContactMode::Stick => Regime::Stick,
        ContactMode::SlideForward | ContactMode::SlideBackward => Regime::Slide,
        _ => Regime::NotApplicable,
    }
}

impl WalkingLaw {
    /// The law's record from its result on `input` (`strike`) and on the same input without the
    /// striking foot's contacts (`reference`, None when nothing is left): the impulsive part of
    /// the strike as the engine's clean measurement defines it, strike − reference. The
    /// reference takes out what the support's contacts and the limits do without an impact
    /// (the engine's support point slides at 10–20 mm/s before the strikes with its friction
    /// inside the cone, and a held support stops it), as the engine's reference fork does.
    pub fn of(input: &LawInput, strike: &Unilateral, reference: Option<&Unilateral>) -> WalkingLaw {
        let contacts = strike.contacts();
        let heel = contacts[0];
        let by_name = |modes: &[ContactMode]| -> BTreeMap<&'static str, &'static str> {
            input
                .names
                .iter()
                .zip(modes)
                .map(|(n, &m)| (n.name(), mode_name(m)))
                .collect()
        };
        let inelastic = &strike.inelastic_mode.contacts[..contacts.len()];
        let last = strike.settle_mode.unwrap_or(strike.inelastic_mode).contacts;
        let is_support =
            |n: &ContactName| matches!(n, ContactName::SupportHeel | ContactName::SupportBall);
        let support: Vec<ContactMode> = input
            .names
            .iter()
            .zip(last)
            .filter(|(n, _)| is_support(n))
            .map(|(_, m)| m)
            .collect();
        let limits = strike
            .limits()
            .iter()
            .enumerate()
            .map(|(l, r)| {
                let settled = strike
                    .settle_mode
                    .is_some_and(|m| m.limits[l] == LimitMode::Active);
                let active = r.mode == LimitMode::Active || settled;
                (r.limit.joint.name(), if active { "active" } else { "free" })
            })
            .collect();
        let standing = input
            .names
            .iter()
            .zip(&input.contacts)
            .filter(|(n, _)| is_support(n))
            .map(|(n, c)| (n.name(), [c.preload.x, c.preload.y]))
            .collect();
        let velocity_before = input
            .names
            .iter()
            .zip(contacts)
            .map(|(n, c)| (n.name(), [c.velocity_before.x, c.velocity_before.y]))
            .collect();
        let base = reference.map_or([Vector2::zeros(); 7], |r| r.internal);
        let internal: [Vector2<f64>; 7] = std::array::from_fn(|k| strike.internal[k] - base[k]);
        let reference_support = reference.map_or(Vector2::zeros(), |r| r.support_contact);
        WalkingLaw {
            record: LawRecord {
                external: [heel.impulse.x, heel.impulse.y],
                magnitude: heel.impulse.norm(),
                regime: regime_of(heel.mode),
                internal: JOINTS
                    .iter()
                    .zip(&internal)
                    .map(|(j, v)| (j.to_string(), v.norm()))
                    .collect(),
            },
            heel: heel.impulse,
            internal,
            modes: LawModes {
                contacts: by_name(inelastic),
                settle: strike
                    .settle_mode
                    .map(|m| by_name(&m.contacts[..contacts.len()])),
                limits,
                standing,
                velocity_before,
                support_impulse: [internal[0].x, internal[0].y],
                reference_support: [reference_support.x, reference_support.y],
                support_creep: BTreeMap::new(),
                support: support_outcome(&support),
            },
        }
    }
}

/// What a support foot whose loaded points end in `modes` did.
fn support_outcome(modes: &[ContactMode]) -> SupportOutcome {
    let lifted = modes
        .iter()
        .filter(|&&m| m == ContactMode::Separate)
        .count();
    let slides = modes
        .iter()
        .any(|m| matches!(m, ContactMode::SlideForward | ContactMode::SlideBackward));
    match lifted {
        0 if slides => SupportOutcome::Slides,
        0 => SupportOutcome::Held,
        n if n == modes.len() => SupportOutcome::Lifts,
        _ => SupportOutcome::PartlyLifts,
    }
}

/// Both walking laws at a strike, or why each failed.
#[derive(Debug, Clone)]
pub struct WalkingLaws {
    /// [`UNILATERAL`] and [`UNILATERAL_RIGID`], in that order.
    pub laws: [(&'static str, std::result::Result<WalkingLaw, String>); 2],
}

impl WalkingLaws {
    /// Both laws at `s` on `surface` with the heel's (μ, e), the impact step's length and the
    /// clean measurement's window (`steps_s`: s, s; the window is the standing impulses'
    /// duration), and the inertial belt's drive impulse over the window, strike − reference
    /// (`belt_drive`, N·s along x; given to the law as an impulse on the belt with the impact).
    pub fn at(
        model: &Model,
        s: &SupportState,
        surface: Surface,
        mu_e: (f64, f64),
        (impact_step_s, window_s): (f64, f64),
        belt_drive: f64,
    ) -> WalkingLaws {
        let preloaded = LawInput::new(s, surface, mu_e, impact_step_s, Some(window_s));
        // The support's rows, and so the creep taken out, do not depend on the standing impulses.
        let start = without_support_creep(model, s, &preloaded);
        let law = |window: Option<f64>| {
            let input = match window {
                Some(_) => preloaded.clone(),
                None => LawInput::new(s, surface, mu_e, impact_step_s, None),
            };
            let (state, creep) = start.clone()?;
            let mut struck = state;
            if let Surface::BeltInertial { mass_kg } = surface {
                struck.velocity[BELT_X] += belt_drive / mass_kg;
            }
            let strike = input.evaluate(model, &struck).map_err(|e| e.to_string())?;
            // With the support at rest and no joint at a stop the reference is no impulse at
            // all (to rounding): it is solved only when a limit may act without the impact.
            let reference = match input.limits.is_empty() {
                true => None,
                false => Some(input.reference().evaluate(model, &state).map_err(|e| {
                    format!("reference (without the striking foot's contacts): {e}")
                })?),
            };
            let mut law = WalkingLaw::of(&input, &strike, reference.as_ref());
            law.modes.support_creep = creep;
            Ok(law)
        };
        WalkingLaws {
            laws: [
                (UNILATERAL, law(Some(window_s))),
                (UNILATERAL_RIGID, law(None)),
            ],
        }
    }

    /// The law named `name`, if it resolved.
    pub fn get(&self, name: &str) -> Option<&WalkingLaw> {
        self.laws
            .iter()
            .find(|(n, _)| *n == name)
            .and_then(|(_, r)| r.as_ref().ok())
    }
}

/// The engine's state with its support points' pre-impact motion taken out, and that motion
/// per support point ([x, y] relative to the surface, m/s). The engine's loaded support point
/// creeps backwards at 10–20 mm/s before a strike with its friction well inside the cone (not
/// a Coulomb slip, which would sit on the cone), and it goes on creeping in the reference fork:
/// the impact does not stop it. A Coulomb contact in the law would stop it, and spend friction
/// on it. So the law starts from the state nearest the engine's in kinetic energy with the
/// support points at rest: q̇ + M⁻¹ Jₛᵀ λ, Wₛ λ = −vₛ (Jₛ the loaded support points' rows).
fn without_support_creep(
    model: &Model,
    s: &SupportState,
    input: &LawInput,
) -> std::result::Result<(FloatingState, BTreeMap<&'static str, [f64; 2]>), String> {
    let support: Vec<(ContactName, Contact)> = input
        .names
        .iter()
        .zip(&input.contacts)
        .filter(|(n, _)| matches!(n, ContactName::SupportHeel | ContactName::SupportBall))
        .map(|(n, c)| (*n, *c))
        .collect();
    let mut state = s.state;
    if support.is_empty() {
        return Ok((state, BTreeMap::new()));
    }
    let contacts: Vec<Contact> = support.iter().map(|(_, c)| *c).collect();
    let body =
        FloatingBody::new(model, &s.state, input.options.surface).map_err(|e| e.to_string())?;
    let rows = Rows::new(&body, &contacts, &[]);
    let mut qd = s.state.velocity;
    if input.options.surface == Surface::BeltKinematic {
        qd[TRUNK_X] -= input.options.belt_speed_m_per_s;
    }
    let v = rows.velocity(&qd);
    let n = rows.used();
    let w = DMatrix::from_fn(n, n, |i, j| rows.delassus[(i, j)]);
    let lambda = w
        .lu()
        .solve(&DVector::from_fn(n, |i, _| -v[i]))
        .ok_or("the support points' rows are singular")?;
    let mut impulse = RowVector::zeros();
    impulse.rows_mut(0, n).copy_from(&lambda);
    state.velocity += rows.jump(&impulse);
    let creep = support
        .iter()
        .enumerate()
        .map(|(c, (name, _))| (name.name(), [v[2 * c + 1], v[2 * c]]))
        .collect();
    Ok((state, creep))
}
