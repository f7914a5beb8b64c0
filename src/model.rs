//! Body models as data: the 7-link planar human (trunk, two thighs, two shanks, two feet).
//!
//! A model file (`models/*.toml`) gives one set of segment parameters for the trunk and one for each
//! leg segment (both legs are the same), the foot's contact geometry and the anatomical joint ranges.
//! Loading validates every value once; afterwards a [`Model`] is read-only.
//!
//! Segment frames (used everywhere downstream): the origin is the segment's proximal joint (the hip
//! for the trunk and the thigh, the knee for the shank, the ankle for the foot), and at a segment
//! angle of 0 the body stands upright: the trunk points up (+y), thigh and shank point down (−y),
//! the foot's sole is horizontal, `ankle_height_m` below the ankle, toes towards +x.

use crate::error::{Error, Result, read_text, require_non_negative, require_positive};
use crate::input::{BODY_MASS_KG, HEIGHT_M, parse_error, require_in};
use nalgebra::Vector2;
use serde::{Deserialize, Serialize};
use std::path::Path;

/// Inertial parameters of one segment, SI units.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Segment {
    /// Joint-to-joint length, m (for the foot: ankle joint to the ball, see [`Foot`]).
    pub length_m: f64,
    /// Mass, kg.
    pub mass_kg: f64,
    /// Moment of inertia about the centre of mass, kg·m².
    pub inertia_kg_m2: f64,
    /// Centre of mass as a fraction of `length_m` from the proximal joint, in [0, 1].
    pub com_fraction: f64,
}

/// The foot: inertial parameters plus the two contact points on the sole.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Foot {
    /// Distance from the ankle joint to the ball (metatarsal head) on the sole, m.
    pub length_m: f64,
    /// Mass, kg.
    pub mass_kg: f64,
    /// Moment of inertia about the centre of mass, kg·m².
    pub inertia_kg_m2: f64,
    /// Centre of mass as a fraction of the ankle→ball line from the ankle, in [0, 1].
    pub com_fraction: f64,
    /// Height of the ankle joint above the sole, m.
    pub ankle_height_m: f64,
    /// Distance of the heel contact point behind the ankle, along the sole, m.
    pub heel_behind_ankle_m: f64,
}

/// Anatomical joint ranges in clinical degrees (hip flexion +, knee flexion +, ankle dorsiflexion +).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct JointLimits {
    /// Hip [extension limit, flexion limit], degrees.
    #[serde(deserialize_with = "crate::input::pair")]
    pub hip_deg: [f64; 2],
    /// Knee [hyperextension limit, flexion limit], degrees.
    #[serde(deserialize_with = "crate::input::pair")]
    pub knee_deg: [f64; 2],
    /// Ankle [plantarflexion limit, dorsiflexion limit], degrees.
    #[serde(deserialize_with = "crate::input::pair")]
    pub ankle_deg: [f64; 2],
}

/// A validated body model.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Model {
    /// Human-readable name.
    pub name: String,
    /// Where the numbers come from.
    #[serde(default)]
    pub source: String,
    /// Standing height, m (informative; used by generated models).
    pub height_m: f64,
    /// Head, arms and trunk, one rigid segment above the hip.
    pub trunk: Segment,
    /// Thigh, hip to knee.
    pub thigh: Segment,
    /// Shank, knee to ankle.
    pub shank: Segment,
    /// Foot, ankle to ball, with its contact points.
    pub foot: Foot,
    /// Anatomical joint ranges.
    pub joint_limits: JointLimits,
}

/// The four kinds of segment; both legs share the leg kinds.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum SegmentKind {
    Trunk,
    Thigh,
    Shank,
    Foot,
}

impl SegmentKind {
    /// Anatomical name without a side: `trunk`, `thigh`, `shank`, `foot`.
    pub fn name(self) -> &'static str {
        match self {
            SegmentKind::Trunk => "trunk",
            SegmentKind::Thigh => "thigh",
            SegmentKind::Shank => "shank",
            SegmentKind::Foot => "foot",
        }
    }
}

/// Inertial parameters of one segment in its own frame.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Inertial {
    /// Mass, kg.
    pub mass: f64,
    /// Inertia about the centre of mass, kg·m².
    pub inertia: f64,
    /// Centre of mass in the segment frame, m.
    pub com: Vector2<f64>,
}

impl Model {
    /// Reads and validates a model file.
    pub fn load(file: &Path) -> Result<Model> {
        let text = read_text(file)?;
        Self::from_toml(&text, file)
    }

    /// Parses and validates model TOML; `file` is only used in error messages.
    pub fn from_toml(text: &str, file: &Path) -> Result<Model> {
        let model: Model = toml::from_str(text)
            .map_err(|e| parse_error(file, text, "a body model", e.to_string()))?;
        model.validate(file)?;
        Ok(model)
    }

    /// Checks every value; the error names the field and the value.
    pub fn validate(&self, file: &Path) -> Result<()> {
        let positive = |field: &str, v: f64| require_positive(file, field, v);
        let fraction = |field: &str, v: f64| -> Result<()> {
            if !v.is_finite() || !(0.0..=1.0).contains(&v) {
                return Err(Error::invalid(
                    file,
                    field,
                    v,
                    "centre of mass must lie on its segment: a fraction in [0, 1]",
                ));
            }
            Ok(())
        };
        positive("height_m", self.height_m)?;
        require_in(
            file,
            "height_m",
            self.height_m,
            &HEIGHT_M,
            "m (a height in metres)",
        )?;
        for (name, s) in [
            ("trunk", &self.trunk),
            ("thigh", &self.thigh),
            ("shank", &self.shank),
        ] {
            positive(&format!("{name}.length_m"), s.length_m)?;
            positive(&format!("{name}.mass_kg"), s.mass_kg)?;
            positive(&format!("{name}.inertia_kg_m2"), s.inertia_kg_m2)?;
            fraction(&format!("{name}.com_fraction"), s.com_fraction)?;
        }
        let f = &self.foot;
        positive("foot.length_m", f.length_m)?;
        positive("foot.mass_kg", f.mass_kg)?;
        positive("foot.inertia_kg_m2", f.inertia_kg_m2)?;
        fraction("foot.com_fraction", f.com_fraction)?;
        positive("foot.ankle_height_m", f.ankle_height_m)?;
        if f.ankle_height_m >= f.length_m {
            return Err(Error::invalid(
                file,
                "foot.ankle_height_m",
                f.ankle_height_m,
                format!(
                    "must be below foot.length_m = {} (the ball lies on the sole, that far from the ankle)",
                    f.length_m
                ),
            ));
        }
        require_non_negative(file, "foot.heel_behind_ankle_m", f.heel_behind_ankle_m)?;
        self.validate_plausible(file)?;
        let l = &self.joint_limits;
        for (name, [lo, hi]) in [
            ("joint_limits.hip_deg", l.hip_deg),
            ("joint_limits.knee_deg", l.knee_deg),
            ("joint_limits.ankle_deg", l.ankle_deg),
        ] {
            if !lo.is_finite() || !hi.is_finite() || lo >= hi || lo < -180.0 || hi > 180.0 {
                return Err(Error::invalid(
                    file,
                    name,
                    format!("[{lo}, {hi}]"),
                    "must be [lower, upper] with lower < upper, within ±180°",
                ));
            }
        }
        Ok(())
    }

    /// Human proportions: the body mass in [`BODY_MASS_KG`], no segment longer than the body
    /// is tall, and no inertia above m·L² (a segment's mass lies along its length, so
    /// I_com ≤ m·L²; a uniform rod has m·L²/12).
    fn validate_plausible(&self, file: &Path) -> Result<()> {
        let mass = self.total_mass();
        if !(mass.is_finite() && BODY_MASS_KG.contains(&mass)) {
            return Err(Error::invalid(
                file,
                "mass_kg (sum of the segments)",
                mass,
                format!(
                    "a body mass must lie in [{}, {}] kg",
                    BODY_MASS_KG.start(),
                    BODY_MASS_KG.end()
                ),
            ));
        }
        let f = &self.foot;
        let segments = [
            (
                "trunk",
                self.trunk.length_m,
                self.trunk.mass_kg,
                self.trunk.inertia_kg_m2,
            ),
            (
                "thigh",
                self.thigh.length_m,
                self.thigh.mass_kg,
                self.thigh.inertia_kg_m2,
            ),
            (
                "shank",
                self.shank.length_m,
                self.shank.mass_kg,
                self.shank.inertia_kg_m2,
            ),
            (
                "foot",
                f.length_m.max(f.heel_behind_ankle_m),
                f.mass_kg,
                f.inertia_kg_m2,
            ),
        ];
        for (name, length, mass, inertia) in segments {
            if length > self.height_m {
                return Err(Error::invalid(
                    file,
                    format!("{name}.length_m"),
                    length,
                    format!(
                        "longer than the body is tall (height_m = {})",
                        self.height_m
                    ),
                ));
            }
            if inertia > mass * length * length {
                return Err(Error::invalid(
                    file,
                    format!("{name}.inertia_kg_m2"),
                    inertia,
                    format!(
                        "above mass × length² = {:.4} kg·m²: no segment of this mass and \
                         length has it",
                        mass * length * length
                    ),
                ));
            }
        }
        Ok(())
    }

    /// Total body mass, kg.
    pub fn total_mass(&self) -> f64 {
        self.trunk.mass_kg + 2.0 * (self.thigh.mass_kg + self.shank.mass_kg + self.foot.mass_kg)
    }

    /// Ball (metatarsal head) contact point in the foot frame, m.
    pub fn ball_local(&self) -> Vector2<f64> {
        let f = &self.foot;
        Vector2::new(
            (f.length_m * f.length_m - f.ankle_height_m * f.ankle_height_m).sqrt(),
            -f.ankle_height_m,
        )
    }

    /// Heel contact point in the foot frame, m.
    pub fn heel_local(&self) -> Vector2<f64> {
        Vector2::new(-self.foot.heel_behind_ankle_m, -self.foot.ankle_height_m)
    }

    /// Distal joint of a segment in its own frame (knee for the thigh, ankle for the shank;
    /// the top of the trunk and the ball of the foot), m.
    pub fn distal_local(&self, kind: SegmentKind) -> Vector2<f64> {
        match kind {
            SegmentKind::Trunk => Vector2::new(0.0, self.trunk.length_m),
            SegmentKind::Thigh => Vector2::new(0.0, -self.thigh.length_m),
            SegmentKind::Shank => Vector2::new(0.0, -self.shank.length_m),
            SegmentKind::Foot => self.ball_local(),
        }
    }

    /// Mass, inertia and centre of mass (segment frame) of a segment.
    pub fn inertial(&self, kind: SegmentKind) -> Inertial {
        let (mass, inertia, com_fraction) = match kind {
            SegmentKind::Trunk => (
                self.trunk.mass_kg,
                self.trunk.inertia_kg_m2,
                self.trunk.com_fraction,
            ),
            SegmentKind::Thigh => (
                self.thigh.mass_kg,
                self.thigh.inertia_kg_m2,
                self.thigh.com_fraction,
            ),
            SegmentKind::Shank => (
                self.shank.mass_kg,
                self.shank.inertia_kg_m2,
                self.shank.com_fraction,
            ),
            SegmentKind::Foot => (
                self.foot.mass_kg,
                self.foot.inertia_kg_m2,
                self.foot.com_fraction,
            ),
        };
        Inertial {
            mass,
            inertia,
            com: self.distal_local(kind) * com_fraction,
        }
    }
}

/// Winter's anthropometric table (Biomechanics and Motor Control of Human Movement, 4th ed.,
/// Table 4.1 and Fig. 4.1): segment lengths as fractions of height, masses as fractions of body mass,
/// COM positions from the proximal end and radii of gyration about the COM as fractions of length.
///
/// Winter does not tabulate the foot's contact points; they are scaled with height from the
/// `so2008` subject (ankle→ball 0.2 m, heel 0.05 m behind the ankle at 1.81 m) and Winter's ankle
/// height 0.039·H.
pub fn winter_model(height_m: f64, mass_kg: f64) -> Result<Model> {
    let arg = |name: &str, v: f64, range: &std::ops::RangeInclusive<f64>, unit: &str| {
        if !v.is_finite() || v <= 0.0 {
            return Err(Error::Argument {
                argument: name.into(),
                value: v.to_string(),
                reason: "must be a finite number > 0".into(),
            });
        }
        if range.contains(&v) {
            return Ok(());
        }
        Err(Error::Argument {
            argument: name.into(),
            value: v.to_string(),
            reason: crate::input::within(range, unit),
        })
    };
    arg(
        "height",
        height_m,
        &HEIGHT_M,
        "m (a height in metres, not cm)",
    )?;
    arg("mass", mass_kg, &BODY_MASS_KG, "kg")?;
    let name = format!("Winter anthropometry, {height_m} m, {mass_kg} kg");
    build_winter(name, height_m, mass_kg, &BodyLengths::winter(height_m))
}

/// The lengths of a body's segments, m: what Winter's table gives for a height
/// ([`BodyLengths::winter`]), or what was measured on a subject (a C3D trial's markers).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct BodyLengths {
    /// Hip joint → shoulder, m.
    pub trunk_m: f64,
    /// Hip joint → knee joint, m.
    pub thigh_m: f64,
    /// Knee joint → ankle joint, m.
    pub shank_m: f64,
    /// Ankle joint → ball, along the sole, m (the model's `foot.length_m`).
    pub foot_m: f64,
    /// Ankle joint above the sole, m.
    pub ankle_height_m: f64,
    /// Heel contact point behind the ankle along the sole, m.
    pub heel_behind_ankle_m: f64,
}

/// Winter's joint heights as fractions of standing height: hip, knee, ankle, shoulder.
const WINTER_HIP: f64 = 0.530;
const WINTER_KNEE: f64 = 0.285;
const WINTER_ANKLE: f64 = 0.039;
const WINTER_SHOULDER: f64 = 0.818;

impl BodyLengths {
    /// Winter's lengths for a standing height `height_m` (the foot's contact points scaled
    /// from the `so2008` subject, as [`winter_model`] says).
    pub fn winter(height_m: f64) -> BodyLengths {
        BodyLengths {
            trunk_m: (WINTER_SHOULDER - WINTER_HIP) * height_m,
            thigh_m: (WINTER_HIP - WINTER_KNEE) * height_m,
            shank_m: (WINTER_KNEE - WINTER_ANKLE) * height_m,
            foot_m: 0.2 / 1.81 * height_m,
            ankle_height_m: WINTER_ANKLE * height_m,
            heel_behind_ankle_m: 0.05 / 1.81 * height_m,
        }
    }

    /// The standing height Winter's table gives a body with this hip height (thigh + shank +
    /// ankle height = 0.530 H), m.
    pub fn winter_height_m(&self) -> f64 {
        (self.thigh_m + self.shank_m + self.ankle_height_m) / WINTER_HIP
    }

    /// The lengths by name (for messages and files).
    pub fn named(&self) -> [(&'static str, f64); 6] {
        [
            ("trunk_m", self.trunk_m),
            ("thigh_m", self.thigh_m),
            ("shank_m", self.shank_m),
            ("foot_m", self.foot_m),
            ("ankle_height_m", self.ankle_height_m),
            ("heel_behind_ankle_m", self.heel_behind_ankle_m),
        ]
    }
}

/// A Winter body of `mass_kg` with measured segment lengths: masses, centres of mass and radii of
/// gyration from Winter's table as fractions of mass and of each *measured* length. Its
/// `height_m` is [`BodyLengths::winter_height_m`]. `what` names the source in messages (a file).
pub fn winter_model_measured(mass_kg: f64, lengths: &BodyLengths, what: &Path) -> Result<Model> {
    require_in(what, "mass_kg", mass_kg, &BODY_MASS_KG, "kg")?;
    for (field, v) in lengths.named() {
        require_in(what, field, v, &MEASURED_LENGTH_M, "m")?;
    }
    let height_m = lengths.winter_height_m();
    require_in(
        what,
        "height_m (from the leg lengths)",
        height_m,
        &HEIGHT_M,
        "m",
    )?;
    let name = format!(
        "Winter anthropometry, {mass_kg:.1} kg, measured lengths (height {height_m:.3} m by Winter's hip height)"
    );
    build_winter(name, height_m, mass_kg, lengths)
}

/// Range a measured segment length may take, m: from a child's foot to a tall adult's trunk.
const MEASURED_LENGTH_M: std::ops::RangeInclusive<f64> = 0.005..=1.5;

/// The Winter body of the given lengths (see [`winter_model`] for the sources).
fn build_winter(name: String, height_m: f64, mass_kg: f64, l: &BodyLengths) -> Result<Model> {
    // Six decimals: µm, mg and 1e-6 kg·m² are far below what the table resolves.
    let round = |x: f64| (x * 1e6).round() / 1e6;
    let segment = |length_m: f64, mass_fraction: f64, com: f64, gyration: f64| {
        let mass = mass_fraction * mass_kg;
        Segment {
            length_m: round(length_m),
            mass_kg: round(mass),
            inertia_kg_m2: round(mass * (gyration * length_m).powi(2)),
            com_fraction: com,
        }
    };
    let foot_mass = 0.0145 * mass_kg;
    let model = Model {
        name,
        source:
            "Winter, Biomechanics and Motor Control of Human Movement, Table 4.1; foot contact \
                 points scaled from So, Yi & Han (2008)"
                .into(),
        height_m,
        trunk: segment(l.trunk_m, 0.678, 0.626, 0.496),
        thigh: segment(l.thigh_m, 0.100, 0.433, 0.323),
        shank: segment(l.shank_m, 0.0465, 0.433, 0.302),
        foot: Foot {
            length_m: round(l.foot_m),
            mass_kg: round(foot_mass),
            inertia_kg_m2: round(foot_mass * (0.475 * l.foot_m).powi(2)),
            com_fraction: 0.5,
            ankle_height_m: round(l.ankle_height_m),
            heel_behind_ankle_m: round(l.heel_behind_ankle_m),
        },
        joint_limits: JointLimits {
            hip_deg: [-30.0, 120.0],
            knee_deg: [-5.0, 140.0],
            ankle_deg: [-50.0, 30.0],
        },
    };
    model.validate(Path::new("<generated>"))?;
    Ok(model)
}
