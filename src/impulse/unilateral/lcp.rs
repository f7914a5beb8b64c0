//! The inelastic frictional impact of all constraints together, as a small complementarity
//! problem solved exactly by enumerating its modes.
//!
//! Conditions (rows of [`super::constraint`], v⁺ = v + W λ): a unilateral contact has
//! 0 ≤ λ_n ⊥ v_n⁺ ≥ 0 and Coulomb friction with maximal dissipation, |λ_t| ≤ μ λ_n with λ_t = ∓μ λ_n
//! when v_t⁺ ≷ 0; a pin has v⁺ = 0; a limit has 0 ≤ λ ⊥ v⁺ ≥ 0. A mode fixes each contact
//! (separate, stick, slide either way, pinned) and each limit (free, active); its equalities are
//! one linear solve, its inequalities are then checked. Modes are tried in order of a preference
//! rank (what the pre-impact velocities suggest first), so the usual impact is found at the first
//! or second try, and every mode is tried before "no mode fits" is reported.

use super::constraint::{Contact, Hold, MAX_CONTACTS, MAX_LIMITS, MAX_ROWS, RowVector, Rows};
use nalgebra::SMatrix;

/// Relative tolerance of the inequality checks, of the stage's impulse and velocity scales.
pub const TOLERANCE: f64 = 1e-9;

/// What a contact does in the inelastic stage.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ContactMode {
    /// No impulse; the point leaves the surface (or stays at rest on it with zero impulse).
    Separate,
    /// The point stops (normal and tangential relative velocity zero), inside the cone.
    Stick,
    /// The point stops in the normal direction and slips towards +x; friction −μ λ_n.
    SlideForward,
    /// The point stops in the normal direction and slips towards −x; friction +μ λ_n.
    SlideBackward,
    /// Frictionless (μ = 0): the point stops in the normal direction.
    Frictionless,
    /// A bilateral pin: the point stops.
    Pinned,
}

/// What a joint limit does in the inelastic stage.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum LimitMode {
    /// No impulse; the joint leaves its stop.
    Free,
    /// The joint stops at its stop.
    Active,
}

/// One mode of every contact and limit.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Mode {
    pub contacts: [ContactMode; MAX_CONTACTS],
    pub limits: [LimitMode; MAX_LIMITS],
}

/// The solution of one inelastic stage.
#[derive(Debug, Clone, Copy)]
pub struct Solution {
    /// Row impulses, N·s (N·m·s for limits).
    pub impulse: RowVector,
    /// Row velocities after the stage.
    pub velocity: RowVector,
    /// The mode found.
    pub mode: Mode,
    /// Largest complementarity residual (natural map, in each row's impulse unit).
    pub residual: f64,
    /// Modes tried, the one found included.
    pub tried: usize,
}

/// One constraint's option in a mode.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Choice {
    Contact(ContactMode),
    Limit(LimitMode),
}

const COMPONENTS: usize = MAX_CONTACTS + MAX_LIMITS;

/// Each constraint's choices, most likely first, from the row velocities `v` before the stage.
fn choices(
    contacts: &[Contact],
    limits: usize,
    v: &RowVector,
) -> [([Choice; 4], usize); COMPONENTS] {
    use ContactMode::*;
    let mut out = [([Choice::Contact(Separate); 4], 0); COMPONENTS];
    for (c, contact) in contacts.iter().enumerate() {
        let approaching = v[2 * c] <= 0.0;
        // Friction opposes the slip before the impact first.
        let (first, second) = if v[2 * c + 1] > 0.0 {
            (SlideForward, SlideBackward)
        } else {
            (SlideBackward, SlideForward)
        };
        let list: &[ContactMode] = match (contact.hold, contact.friction > 0.0, approaching) {
            (Hold::Pinned, _, _) => &[Pinned],
            (_, true, true) => &[Stick, first, second, Separate],
            (_, true, false) => &[Separate, Stick, first, second],
            (_, false, true) => &[Frictionless, Separate],
            (_, false, false) => &[Separate, Frictionless],
        };
        for (k, &m) in list.iter().enumerate() {
            out[c].0[k] = Choice::Contact(m);
        }
        out[c].1 = list.len();
    }
    for l in 0..limits {
        // Free first even when approaching: where the LCP has several solutions (sliding
        // friction can couple a limit to itself) the limit acts only if the impact needs it.
        out[contacts.len() + l] = (
            [
                Choice::Limit(LimitMode::Free),
                Choice::Limit(LimitMode::Active),
                Choice::Limit(LimitMode::Active),
                Choice::Limit(LimitMode::Active),
            ],
            2,
        );
    }
    out
}

/// Most guesses of the pivoting search before the full enumeration.
const PIVOTS: usize = 8;

/// The inelastic stage from row velocities `v`: the pivoting search ([`pivoting`]), then, if it
/// cycles or runs out, every mode in preference order ([`enumerate`]); the first solution that
/// meets every condition, or the number of modes tried when none does. A solution with active
/// limits is then tried with them all free ([`released`]).
pub fn inelastic(rows: &Rows<'_>, contacts: &[Contact], v: &RowVector) -> Result<Solution, usize> {
    let found = match pivoting(rows, contacts, v) {
        Ok(s) => Ok(s),
        Err(pivots) => enumerate(rows, contacts, v)
            .map_err(|n| n + pivots)
            .map(|mut s| {
                s.tried += pivots;
                s
            }),
    };
    found.map(|s| released(rows, contacts, v, s))
}

/// `found` with every active limit freed, if that mode also meets every condition, else `found`.
/// With sliding friction the problem can have two solutions with the same contact modes, one
/// with a limit at rest on its stop and one with it leaving the stop; the search may meet
/// either first, and a limit is to act only when the impact needs it.
fn released(rows: &Rows<'_>, contacts: &[Contact], v: &RowVector, found: Solution) -> Solution {
    let limits = &found.mode.limits[..rows.limits];
    if !limits.contains(&LimitMode::Active) {
        return found;
    }
    let mut mode = found.mode;
    mode.limits = [LimitMode::Free; MAX_LIMITS];
    match candidate(rows, contacts, v, &mode, &Scales::of(rows, v)) {
        Some(c) if c.admissible => c.solution(found.tried + 1),
        _ => found,
    }
}

/// Guess and correct: from the likely mode, each failed candidate's violations give the next
/// guess ([`PIVOTS`] at most, stopping on a repeat); the solves made when nothing fits.
pub fn pivoting(rows: &Rows<'_>, contacts: &[Contact], v: &RowVector) -> Result<Solution, usize> {
    let options = choices(contacts, rows.limits, v);
    let scales = Scales::of(rows, v);
    let first: [Choice; COMPONENTS] = std::array::from_fn(|k| options[k].0[0]);
    let mut mode = mode_of(&first, rows);
    let mut seen = [mode; PIVOTS];
    for step in 0..PIVOTS {
        let Some(c) = candidate(rows, contacts, v, &mode, &scales) else {
            return Err(step + 1);
        };
        if c.admissible {
            return Ok(c.solution(step + 1));
        }
        seen[step] = mode;
        mode = corrected(rows, contacts, &mode, &c);
        if seen[..=step].contains(&mode) {
            return Err(step + 1);
        }
    }
    Err(PIVOTS)
}

/// Every mode in order of the summed preference rank of its choices: the first that fits, or
/// the number tried.
pub fn enumerate(rows: &Rows<'_>, contacts: &[Contact], v: &RowVector) -> Result<Solution, usize> {
    let n = rows.contacts + rows.limits;
    let options = choices(contacts, rows.limits, v);
    let scales = Scales::of(rows, v);
    let max_total: usize = options[..n].iter().map(|o| o.1 - 1).sum();
    let mut tried = 0;
    for total in 0..=max_total {
        let mut rank = [0usize; COMPONENTS];
        loop {
            if rank[..n].iter().sum::<usize>() == total {
                tried += 1;
                let picks: [Choice; COMPONENTS] = std::array::from_fn(|k| options[k].0[rank[k]]);
                let mode = mode_of(&picks, rows);
                if let Some(c) = candidate(rows, contacts, v, &mode, &scales)
                    && c.admissible
                {
                    return Ok(c.solution(tried));
                }
            }
            if !advance(&mut rank[..n], &options[..n]) {
                break;
            }
        }
    }
    Err(tried)
}

/// The next guess from a failed candidate: a contact that would approach is stopped, a stuck one
/// that pulls or leaves the cone slides the way its friction pushed, a sliding one that pulls is
/// released, one whose slip reverses sticks; a limit that would be crossed acts, one that pulls
/// is released.
fn corrected(rows: &Rows<'_>, contacts: &[Contact], mode: &Mode, c: &Candidate) -> Mode {
    use ContactMode::*;
    let (p, u, tol_p, tol_v) = (&c.impulse, &c.velocity, c.tol_p, c.tol_v);
    let mut next = *mode;
    for (k, contact) in contacts.iter().enumerate() {
        let (n, t) = (2 * k, 2 * k + 1);
        let active = if contact.friction > 0.0 {
            Stick
        } else {
            Frictionless
        };
        next.contacts[k] = match mode.contacts[k] {
            Separate if u[n] < -tol_v => active,
            // A stuck contact that pulls or leaves the cone slides the way its friction pushed.
            Stick if p[t].abs() > contact.friction * p[n] + tol_p => {
                if p[t] > 0.0 {
                    SlideBackward
                } else {
                    SlideForward
                }
            }
            SlideForward | SlideBackward | Frictionless if p[n] < -tol_p => Separate,
            SlideForward if u[t] < -tol_v => Stick,
            SlideBackward if u[t] > tol_v => Stick,
            same => same,
        };
    }
    for l in 0..rows.limits {
        let r = 2 * rows.contacts + l;
        next.limits[l] = match mode.limits[l] {
            LimitMode::Free if u[r] < -tol_v => LimitMode::Active,
            LimitMode::Active if p[r] < -tol_p => LimitMode::Free,
            same => same,
        };
    }
    next
}

/// Next rank vector in mixed radix; false after the last.
fn advance(rank: &mut [usize], options: &[([Choice; 4], usize)]) -> bool {
    for (r, o) in rank.iter_mut().zip(options) {
        *r += 1;
        if *r < o.1 {
            return true;
        }
        *r = 0;
    }
    false
}

fn mode_of(picks: &[Choice; COMPONENTS], rows: &Rows<'_>) -> Mode {
    let mut mode = Mode {
        contacts: [ContactMode::Separate; MAX_CONTACTS],
        limits: [LimitMode::Free; MAX_LIMITS],
    };
    for (c, pick) in picks[..rows.contacts].iter().enumerate() {
        if let Choice::Contact(m) = pick {
            mode.contacts[c] = *m;
        }
    }
    for (l, pick) in picks[rows.contacts..rows.contacts + rows.limits]
        .iter()
        .enumerate()
    {
        if let Choice::Limit(m) = pick {
            mode.limits[l] = *m;
        }
    }
    mode
}

/// Impulse and velocity scales of a stage, for the relative tolerances.
struct Scales {
    impulse: f64,
    velocity: f64,
}

impl Scales {
    fn of(rows: &Rows<'_>, v: &RowVector) -> Scales {
        let (mut impulse, mut velocity) = (0.0_f64, 0.0_f64);
        for r in 0..rows.used() {
            velocity = velocity.max(v[r].abs());
            impulse = impulse.max(v[r].abs() / rows.delassus[(r, r)]);
        }
        Scales { impulse, velocity }
    }
}

/// An unknown of a mode: its equation row, and its impulse as coefficients on rows a and b.
#[derive(Clone, Copy)]
struct Unknown {
    equation: usize,
    a: usize,
    b: usize,
    coefficient_b: f64,
}

/// The unknowns of a mode (at most [`MAX_ROWS`]).
fn unknowns(rows: &Rows<'_>, contacts: &[Contact], mode: &Mode) -> ([Unknown; MAX_ROWS], usize) {
    let none = Unknown {
        equation: 0,
        a: 0,
        b: 0,
        coefficient_b: 0.0,
    };
    let mut list = [none; MAX_ROWS];
    let mut k = 0;
    let mut push = |equation, b, coefficient_b| {
        list[k] = Unknown {
            equation,
            a: equation,
            b,
            coefficient_b,
        };
        k += 1;
    };
    for (c, contact) in contacts.iter().enumerate() {
        let (n, t) = (2 * c, 2 * c + 1);
        match mode.contacts[c] {
            ContactMode::Separate => {}
            ContactMode::Stick | ContactMode::Pinned => {
                push(n, n, 0.0);
                push(t, t, 0.0);
            }
            ContactMode::SlideForward => push(n, t, -contact.friction),
            ContactMode::SlideBackward => push(n, t, contact.friction),
            ContactMode::Frictionless => push(n, n, 0.0),
        }
    }
    for l in 0..rows.limits {
        if mode.limits[l] == LimitMode::Active {
            let row = 2 * rows.contacts + l;
            push(row, row, 0.0);
        }
    }
    (list, k)
}

/// One mode's solution of its equalities, with its tolerances and whether it meets the
/// inequalities.
struct Candidate {
    impulse: RowVector,
    velocity: RowVector,
    mode: Mode,
    tol_p: f64,
    tol_v: f64,
    admissible: bool,
    residual: f64,
}

impl Candidate {
    fn solution(&self, tried: usize) -> Solution {
        Solution {
            impulse: self.impulse,
            velocity: self.velocity,
            mode: self.mode,
            residual: self.residual,
            tried,
        }
    }
}

/// Solves a mode's equalities and checks its inequalities; `None` for a singular mode.
fn candidate(
    rows: &Rows<'_>,
    contacts: &[Contact],
    v: &RowVector,
    mode: &Mode,
    scales: &Scales,
) -> Option<Candidate> {
    let (list, k) = unknowns(rows, contacts, mode);
    let w = &rows.delassus;
    let mut a = SMatrix::<f64, MAX_ROWS, MAX_ROWS>::zeros();
    let mut rhs = RowVector::zeros();
    for (e, ue) in list[..k].iter().enumerate() {
        rhs[e] = -v[ue.equation];
        for (u, uu) in list[..k].iter().enumerate() {
            let mut value = w[(ue.equation, uu.a)];
            if uu.b != uu.a {
                value += uu.coefficient_b * w[(ue.equation, uu.b)];
            }
            a[(e, u)] = value;
        }
    }
    let x = solve_dense(&mut a, &mut rhs, k)?;
    let mut impulse = RowVector::zeros();
    for (u, uu) in list[..k].iter().enumerate() {
        impulse[uu.a] += x[u];
        if uu.b != uu.a {
            impulse[uu.b] += uu.coefficient_b * x[u];
        }
    }
    let used = rows.used();
    let mut velocity = *v;
    for r in 0..used {
        for uu in &list[..k] {
            velocity[r] += w[(r, uu.a)] * impulse[uu.a];
            if uu.b != uu.a {
                velocity[r] += w[(r, uu.b)] * impulse[uu.b];
            }
        }
    }
    let tol_p = TOLERANCE * scales.impulse.max(impulse.amax());
    let tol_v = TOLERANCE * scales.velocity.max(velocity.rows(0, used).amax());
    let admissible = admissible(rows, contacts, mode, &impulse, &velocity, tol_p, tol_v);
    let residual = if admissible {
        residual(rows, contacts, &impulse, &velocity)
    } else {
        f64::INFINITY
    };
    Some(Candidate {
        impulse,
        velocity,
        mode: *mode,
        tol_p,
        tol_v,
        admissible,
        residual,
    })
}

/// The inequalities of a mode, within the tolerances.
fn admissible(
    rows: &Rows<'_>,
    contacts: &[Contact],
    mode: &Mode,
    impulse: &RowVector,
    velocity: &RowVector,
    tol_p: f64,
    tol_v: f64,
) -> bool {
    let contacts_ok = contacts.iter().enumerate().all(|(c, contact)| {
        let (n, t) = (2 * c, 2 * c + 1);
        let pushes = impulse[n] >= -tol_p;
        match mode.contacts[c] {
            ContactMode::Separate => velocity[n] >= -tol_v,
            ContactMode::Stick => {
                pushes && impulse[t].abs() <= contact.friction * impulse[n] + tol_p
            }
            ContactMode::SlideForward => pushes && velocity[t] >= -tol_v,
            ContactMode::SlideBackward => pushes && velocity[t] <= tol_v,
            ContactMode::Frictionless => pushes,
            ContactMode::Pinned => true,
        }
    });
    let limits_ok = (0..rows.limits).all(|l| {
        let row = 2 * rows.contacts + l;
        match mode.limits[l] {
            LimitMode::Free => velocity[row] >= -tol_v,
            LimitMode::Active => impulse[row] >= -tol_p,
        }
    });
    contacts_ok && limits_ok
}

/// Largest natural-map residual of the complementarity conditions, in impulse units:
/// |λ − max(0, λ − v/W_rr)| for normals and limits, |λ_t − clamp(λ_t − v_t/W_tt, ±μ λ_n)| for
/// friction, |v|/W_rr for pinned rows. Zero exactly when every condition holds.
pub fn residual(
    rows: &Rows<'_>,
    contacts: &[Contact],
    impulse: &RowVector,
    velocity: &RowVector,
) -> f64 {
    let w = |r: usize| rows.delassus[(r, r)];
    let unilateral = |r: usize| (impulse[r] - (impulse[r] - velocity[r] / w(r)).max(0.0)).abs();
    let mut worst = 0.0_f64;
    for (c, contact) in contacts.iter().enumerate() {
        let (n, t) = (2 * c, 2 * c + 1);
        let r = match contact.hold {
            Hold::Pinned => (velocity[n] / w(n)).abs().max((velocity[t] / w(t)).abs()),
            Hold::Unilateral => {
                let bound = contact.friction * impulse[n].max(0.0);
                let projected = (impulse[t] - velocity[t] / w(t)).clamp(-bound, bound);
                unilateral(n).max((impulse[t] - projected).abs())
            }
        };
        worst = worst.max(r);
    }
    for l in 0..rows.limits {
        worst = worst.max(unilateral(2 * rows.contacts + l));
    }
    worst
}

/// Solves the leading k × k block of `a` x = `rhs` by Gaussian elimination with partial
/// pivoting; `None` when a pivot is negligible (a mode with dependent rows).
pub(super) fn solve_dense(
    a: &mut SMatrix<f64, MAX_ROWS, MAX_ROWS>,
    rhs: &mut RowVector,
    k: usize,
) -> Option<RowVector> {
    let scale = (0..k)
        .flat_map(|i| (0..k).map(move |j| (i, j)))
        .fold(0.0_f64, |m, (i, j)| m.max(a[(i, j)].abs()));
    for col in 0..k {
        let pivot = (col..k)
            .max_by(|&i, &j| a[(i, col)].abs().total_cmp(&a[(j, col)].abs()))
            .unwrap_or(col);
        if a[(pivot, col)].abs() <= 1e-12 * scale {
            return None;
        }
        if pivot != col {
            a.swap_rows(pivot, col);
            rhs.swap_rows(pivot, col);
        }
        for i in col + 1..k {
            let f = a[(i, col)] / a[(col, col)];
            for j in col..k {
                a[(i, j)] -= f * a[(col, j)];
            }
            rhs[i] -= f * rhs[col];
        }
    }
    let mut x = RowVector::zeros();
    for i in (0..k).rev() {
        let mut s = rhs[i];
        for j in i + 1..k {
            s -= a[(i, j)] * x[j];
        }
        x[i] = s / a[(i, i)];
    }
    Some(x)
}
