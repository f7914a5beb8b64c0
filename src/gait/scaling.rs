//! A gait's gains and torque clamps carried over to another body (`[body]` in a gait file).
//!
//! A gait is tuned on one body, its reference. Walking another body with the same numbers
//! asks a 40 kg, 1.5 m walker for the torques of an 82 kg, 1.81 m one. With `[body]` the
//! controller scales, by dimensional analysis at the same gravity:
//! - the leg joints' stiffness kp and every torque clamp by M·L (a torque against the body's
//!   weight, τ ~ M g L);
//! - the leg joints' damping kd by M·L^1.5 (τ / ω with ω ~ √(g / L));
//! - the torso's kp and kd by the trunk's moment of inertia about the hip (the same trunk
//!   natural frequency and damping ratio: the trunk is what the torso controller turns);
//! - the balance feedback's c_d (rad/m) by L₀ / L (the same thigh angle for the same
//!   COM-to-ankle distance in leg lengths).
//!
//! M is the body's mass, L its leg length (hip → knee → ankle → sole), subscript 0 the
//! reference's. Timings, speeds, angles and c_v are not scaled: a gait gives them for walking
//! speeds in m/s, which are the user's. The reference body's own gait is unchanged to the bit.

use super::params::{Gait, Pd};
use crate::error::{Result, require_positive};
use crate::model::Model;
use serde::{Deserialize, Serialize};
use std::path::Path;

/// The body a gait's gains and clamps were set for.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ReferenceBody {
    /// Whole-body mass, kg.
    pub mass_kg: f64,
    /// Hip joint to the sole, straight leg, m.
    pub leg_length_m: f64,
    /// The trunk's moment of inertia about the hip joint, kg·m².
    pub trunk_inertia_at_hip_kg_m2: f64,
}

impl ReferenceBody {
    /// The reference numbers of `model`.
    pub fn of(model: &Model) -> ReferenceBody {
        let t = &model.trunk;
        let com = t.com_fraction * t.length_m;
        ReferenceBody {
            mass_kg: model.total_mass(),
            leg_length_m: model.thigh.length_m + model.shank.length_m + model.foot.ankle_height_m,
            trunk_inertia_at_hip_kg_m2: t.inertia_kg_m2 + t.mass_kg * com * com,
        }
    }

    /// The `[body]` table: every number > 0.
    pub fn check(&self, file: &Path) -> Result<()> {
        require_positive(file, "body.mass_kg", self.mass_kg)?;
        require_positive(file, "body.leg_length_m", self.leg_length_m)?;
        require_positive(
            file,
            "body.trunk_inertia_at_hip_kg_m2",
            self.trunk_inertia_at_hip_kg_m2,
        )
    }
}

/// The factors that carry a gait from its reference body to another.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct BodyScale {
    /// kp and torque clamps of the leg joints: M·L ÷ M₀·L₀.
    pub stiffness: f64,
    /// kd of the leg joints: M·L^1.5 ÷ M₀·L₀^1.5.
    pub damping: f64,
    /// Torso kp and kd: I ÷ I₀ (trunk about the hip).
    pub torso: f64,
    /// Balance c_d: L₀ ÷ L.
    pub placement: f64,
}

impl BodyScale {
    /// From `reference` to `body`.
    pub fn between(reference: &ReferenceBody, body: &ReferenceBody) -> BodyScale {
        let mass = body.mass_kg / reference.mass_kg;
        let leg = body.leg_length_m / reference.leg_length_m;
        BodyScale {
            stiffness: mass * leg,
            damping: mass * leg.powf(1.5),
            torso: body.trunk_inertia_at_hip_kg_m2 / reference.trunk_inertia_at_hip_kg_m2,
            placement: 1.0 / leg,
        }
    }
}

impl Gait {
    /// This gait for `model`: with a `[body]` reference, gains, clamps and c_d scaled
    /// ([`BodyScale`]); without one, unchanged. The reference body's gait is returned as is.
    pub fn for_body(&self, model: &Model) -> Gait {
        match self.body_scale(model) {
            Some(s) => self.scaled(&s),
            None => self.clone(),
        }
    }

    /// The factors that carry this gait to `model`: `None` without a `[body]` reference or
    /// when `model` is the reference.
    pub fn body_scale(&self, model: &Model) -> Option<BodyScale> {
        let reference = self.body?;
        let body = ReferenceBody::of(model);
        (body != reference).then(|| BodyScale::between(&reference, &body))
    }

    /// This gait with every gain, clamp and c_d multiplied by `s`.
    pub fn scaled(&self, s: &BodyScale) -> Gait {
        let mut g = self.clone();
        let leg = |pd: &mut Pd| {
            pd.kp *= s.stiffness;
            pd.kd *= s.damping;
        };
        let gains = &mut g.gains;
        for pd in [&mut gains.swing_hip, &mut gains.knee, &mut gains.ankle] {
            leg(pd);
        }
        for pd in [
            &mut gains.swing_knee,
            &mut gains.swing_ankle,
            &mut gains.stance_knee,
            &mut gains.stance_ankle,
        ]
        .into_iter()
        .flatten()
        {
            leg(pd);
        }
        gains.torso.kp *= s.torso;
        gains.torso.kd *= s.torso;
        let lim = &mut g.torque_limits;
        lim.hip_n_m *= s.stiffness;
        lim.knee_n_m *= s.stiffness;
        lim.ankle_n_m *= s.stiffness;
        let st = &mut g.states;
        let mut targets = vec![&mut st.early, &mut st.late];
        targets.extend(st.terminal.as_mut());
        for t in targets {
            t.c_d *= s.placement;
        }
        g.balance.c_d *= s.placement;
        g
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn so2008() -> Model {
        Model::load(Path::new("models/so2008.toml")).expect("model")
    }

    /// The reference's own gait is the gait, bit for bit; a gait without `[body]` is never
    /// scaled.
    #[test]
    fn the_reference_body_walks_the_gait_as_written() {
        let model = so2008();
        let mut gait = Gait::load(Path::new("gaits/walk.toml")).expect("gait");
        gait.body = None;
        let other = crate::model::winter_model(1.5, 45.0).expect("body");
        assert_eq!(gait.for_body(&other), gait);
        gait.body = Some(ReferenceBody::of(&model));
        assert_eq!(gait.for_body(&model), gait);
    }

    /// Twice the mass at the same lengths doubles every leg gain and clamp and leaves c_d;
    /// the torso follows the trunk's inertia about the hip.
    #[test]
    fn the_factors_follow_mass_leg_length_and_trunk_inertia() {
        let r = ReferenceBody {
            mass_kg: 80.0,
            leg_length_m: 0.9,
            trunk_inertia_at_hip_kg_m2: 6.0,
        };
        let heavy = ReferenceBody {
            mass_kg: 160.0,
            trunk_inertia_at_hip_kg_m2: 12.0,
            ..r
        };
        let s = BodyScale::between(&r, &heavy);
        assert_eq!(
            (s.stiffness, s.damping, s.torso, s.placement),
            (2.0, 2.0, 2.0, 1.0)
        );
        let long = ReferenceBody {
            leg_length_m: 1.8,
            ..r
        };
        let s = BodyScale::between(&r, &long);
        assert_eq!(s.stiffness, 2.0);
        assert!((s.damping - 2f64.powf(1.5)).abs() < 1e-15);
        assert_eq!(s.placement, 0.5);
        let gait = Gait::load(Path::new("gaits/walk.toml")).expect("gait");
        let g = gait.scaled(&s);
        assert_eq!(g.gains.knee.kp, 2.0 * gait.gains.knee.kp);
        assert_eq!(
            g.torque_limits.ankle_n_m,
            2.0 * gait.torque_limits.ankle_n_m
        );
        assert_eq!(g.states.late.c_d, 0.5 * gait.states.late.c_d);
        assert_eq!(g.gains.torso, gait.gains.torso);
        assert_eq!(g.trunk_lean_deg, gait.trunk_lean_deg);
        assert_eq!(g.states.early_s, gait.states.early_s);
    }

    /// A `[body]` with a number ≤ 0 is refused, naming the field and the value.
    #[test]
    fn a_bad_reference_names_its_field() {
        let text = std::fs::read_to_string("gaits/walk.toml").expect("gait");
        let text = text.split("\n[body]").next().expect("text").to_string();
        let text = format!(
            "{text}\n[body]\nmass_kg = 82.0\nleg_length_m = -0.9\ntrunk_inertia_at_hip_kg_m2 = 6.0\n"
        );
        let file = std::env::temp_dir().join("heelstrike-bad-body.toml");
        std::fs::write(&file, text).expect("writes");
        let e = Gait::load(&file).expect_err("refused").to_string();
        assert!(e.contains("body.leg_length_m") && e.contains("-0.9"), "{e}");
    }

    /// The reference numbers of the paper's body: 82 kg, leg 0.443 + 0.445 + 0.0706 m, trunk
    /// 0.1 + 56.252 × (0.626 × 0.521)² kg·m² about the hip.
    #[test]
    fn the_reference_of_the_papers_body() {
        let r = ReferenceBody::of(&so2008());
        assert!((r.mass_kg - 82.0).abs() < 1e-9, "{}", r.mass_kg);
        assert!((r.leg_length_m - 0.9586).abs() < 1e-12);
        let com: f64 = 0.626 * 0.521;
        assert!((r.trunk_inertia_at_hip_kg_m2 - (0.1 + 56.252 * com * com)).abs() < 1e-12);
    }
}
