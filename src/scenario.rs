//! Impact scenarios (`gaits/*.toml`): one heel strike, as a posture, a surface and the velocities
//! just before impact.

use crate::error::{Error, Result, read_text};
use crate::impulse::Law;
use crate::input::{
    BELT_MASS_KG, FRICTION, RESTITUTION, VELOCITY_M_PER_S, parse_error, require_in,
    require_velocity,
};
use crate::model::Model;
use crate::posture::{Posture, PostureAngle, Side, close_posture, outside_joint_range};
use nalgebra::Vector2;
use serde::{Deserialize, Serialize};
use std::path::{Path, PathBuf};

/// The surface the heel strikes (and the support ball stands on).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case", tag = "kind")]
pub enum Surface {
    /// Fixed ground.
    Ground,
    /// A belt driven at constant velocity: infinite inertia.
    BeltKinematic,
    /// A belt body of `mass_kg` on a free, frictionless prismatic DoF along x; the motor does not
    /// act within the impact.
    BeltInertial { mass_kg: f64 },
}

impl Surface {
    /// The file / command-line name of the surface kind.
    pub fn name(&self) -> &'static str {
        self.kind().name()
    }

    /// The kind of surface, without the belt mass.
    pub fn kind(&self) -> SurfaceKind {
        match self {
            Surface::Ground => SurfaceKind::Ground,
            Surface::BeltKinematic => SurfaceKind::BeltKinematic,
            Surface::BeltInertial { .. } => SurfaceKind::BeltInertial,
        }
    }

    /// The belt mass, kg, of an inertial belt; `None` otherwise.
    pub fn belt_mass_kg(&self) -> Option<f64> {
        match *self {
            Surface::BeltInertial { mass_kg } => Some(mass_kg),
            _ => None,
        }
    }
}

/// The paper's coefficient of restitution on the ground (So, Yi & Han 2008, §5).
pub const GROUND_RESTITUTION: f64 = 0.8;
/// The paper's coefficient of restitution on the treadmill, used for every belt model.
pub const TREADMILL_RESTITUTION: f64 = 0.68;

/// The paper's restitution on `surface`: 0.8 on the ground, 0.68 on any belt.
pub fn default_restitution(surface: Surface) -> f64 {
    match surface {
        Surface::Ground => GROUND_RESTITUTION,
        Surface::BeltKinematic | Surface::BeltInertial { .. } => TREADMILL_RESTITUTION,
    }
}

/// A [`Surface`]'s kind, as named in files and on the command line (`ground`, `belt_kinematic`,
/// `belt_inertial`); an inertial belt's mass is given apart (a sweep's `belt_masses_kg`, a
/// scenario's `belt_mass_kg`, `--belt-mass`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum SurfaceKind {
    /// Fixed ground.
    Ground,
    /// A belt driven at constant velocity (infinite inertia).
    BeltKinematic,
    /// A belt body of finite mass on a free prismatic DoF.
    BeltInertial,
}

impl SurfaceKind {
    /// Every kind, in the default order.
    pub const ALL: [SurfaceKind; 3] = [
        SurfaceKind::Ground,
        SurfaceKind::BeltKinematic,
        SurfaceKind::BeltInertial,
    ];

    /// What a name must be, for error messages.
    pub const EXPECTED: &'static str = "must be ground, belt_kinematic or belt_inertial";

    /// The file / command-line name.
    pub fn name(self) -> &'static str {
        match self {
            SurfaceKind::Ground => "ground",
            SurfaceKind::BeltKinematic => "belt_kinematic",
            SurfaceKind::BeltInertial => "belt_inertial",
        }
    }

    /// Parses a name (the one surface-name parser).
    pub fn from_name(name: &str) -> Option<SurfaceKind> {
        SurfaceKind::ALL.into_iter().find(|k| k.name() == name)
    }

    /// Parses the value `name` of command-line argument `argument`; the error names both.
    pub fn from_argument(argument: &str, name: &str) -> Result<SurfaceKind> {
        SurfaceKind::from_name(name).ok_or_else(|| Error::Argument {
            argument: argument.into(),
            value: name.into(),
            reason: SurfaceKind::EXPECTED.into(),
        })
    }

    /// The surface of this kind; `belt_mass_kg` (kg) is used by `belt_inertial` only, which
    /// needs one (`None` is returned without it).
    pub fn surface(self, belt_mass_kg: Option<f64>) -> Option<Surface> {
        match self {
            SurfaceKind::Ground => Some(Surface::Ground),
            SurfaceKind::BeltKinematic => Some(Surface::BeltKinematic),
            SurfaceKind::BeltInertial => {
                belt_mass_kg.map(|mass_kg| Surface::BeltInertial { mass_kg })
            }
        }
    }
}

/// A fully specified heel strike, validated and with its posture closed.
#[derive(Debug, Clone, PartialEq)]
pub struct Scenario {
    /// The scenario file (for messages), or a description.
    pub file: PathBuf,
    /// The body.
    pub model: Model,
    /// Which leg strikes.
    pub front: Side,
    /// The closed posture, rad.
    pub posture: Posture,
    /// The angle that was solved to close the posture, if any.
    pub solved: Option<PostureAngle>,
    /// Surface model.
    pub surface: Surface,
    /// Heel velocity just before impact, world frame, m/s.
    pub heel_velocity: Vector2<f64>,
    /// Belt velocity (x only), world frame, m/s; zero on the ground.
    pub belt_velocity: Vector2<f64>,
    /// Coefficient of restitution of the heel contact, in [0, 1].
    pub restitution: f64,
    /// Coulomb friction coefficient of the heel contact, ≥ 0.
    pub friction: f64,
    /// Laws to evaluate, in report order.
    pub laws: Vec<Law>,
}

/// One posture angle in a file: degrees, or the word "solve".
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(untagged)]
enum AngleSpec {
    Degrees(f64),
    Word(String),
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct PostureFile {
    trunk_lean_deg: AngleSpec,
    front_hip_deg: AngleSpec,
    front_knee_deg: AngleSpec,
    front_ankle_deg: AngleSpec,
    support_hip_deg: AngleSpec,
    support_knee_deg: AngleSpec,
    support_ankle_deg: AngleSpec,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct ImpactFile {
    surface: String,
    #[serde(deserialize_with = "crate::input::pair")]
    heel_velocity_m_per_s: [f64; 2],
    #[serde(default, deserialize_with = "crate::input::pair")]
    belt_velocity_m_per_s: [f64; 2],
    belt_mass_kg: Option<f64>,
    restitution: f64,
    friction: f64,
    #[serde(default = "default_laws")]
    laws: Vec<String>,
}

fn default_laws() -> Vec<String> {
    Law::ALL.iter().map(|l| l.name().to_string()).collect()
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct ScenarioFile {
    /// Free text for the reader of the file; not used.
    #[serde(default, rename = "description")]
    _description: String,
    model: String,
    front: Side,
    posture: PostureFile,
    impact: ImpactFile,
}

impl Scenario {
    /// Reads, validates and closes a scenario file. The model path is tried relative to the
    /// scenario file, then relative to the repository root (the current directory).
    pub fn load(file: &Path) -> Result<Scenario> {
        let text = read_text(file)?;
        let raw: ScenarioFile = toml::from_str(&text)
            .map_err(|e| parse_error(file, &text, "a scenario", e.to_string()))?;
        let model = load_model(file, &raw.model)?;
        let (posture, solved) = posture_from_file(file, &raw.posture)?;
        let posture = close_posture(&model, posture, solved).map_err(|problem| Error::Posture {
            file: file.to_path_buf(),
            reason: problem.to_string(),
        })?;
        check_joint_ranges(file, &model, &posture)?;
        let imp = &raw.impact;
        let scenario = Scenario {
            file: file.to_path_buf(),
            model,
            front: raw.front,
            posture,
            solved,
            surface: surface_from_file(file, imp)?,
            heel_velocity: Vector2::from(imp.heel_velocity_m_per_s),
            belt_velocity: Vector2::from(imp.belt_velocity_m_per_s),
            restitution: imp.restitution,
            friction: imp.friction,
            laws: laws_from_file(file, &imp.laws)?,
        };
        scenario.validate()?;
        Ok(scenario)
    }

    /// This scenario with `needed` laws appended where missing (for reports that need them).
    pub fn with_laws(&self, needed: &[Law]) -> Scenario {
        let mut s = self.clone();
        for law in needed {
            if !s.laws.contains(law) {
                s.laws.push(*law);
            }
        }
        s
    }

    /// Checks the impact values against the ranges of [`crate::input`]; errors name the field
    /// and the value.
    pub fn validate(&self) -> Result<()> {
        let file = &self.file;
        let (heel, belt) = (self.heel_velocity, self.belt_velocity);
        let shown = |v: Vector2<f64>| format!("[{}, {}]", v.x, v.y);
        let heel_field = "impact.heel_velocity_m_per_s";
        let belt_field = "impact.belt_velocity_m_per_s";
        require_velocity(file, heel_field, [heel.x, heel.y], VELOCITY_M_PER_S)?;
        require_velocity(file, belt_field, [belt.x, belt.y], VELOCITY_M_PER_S)?;
        if belt.y != 0.0 {
            return Err(Error::invalid(
                file,
                belt_field,
                shown(belt),
                "a belt moves along x only: the y component must be 0",
            ));
        }
        if self.surface == Surface::Ground && belt.x != 0.0 {
            return Err(Error::invalid(
                file,
                belt_field,
                shown(belt),
                "the ground does not move: use surface = \"belt_kinematic\" for a moving belt",
            ));
        }
        let approach = heel.y - belt.y;
        if approach >= 0.0 {
            return Err(Error::invalid(
                file,
                heel_field,
                shown(heel),
                format!(
                    "the heel must approach the surface: its normal velocity relative to the \
                     surface is {approach} m/s, not < 0"
                ),
            ));
        }
        self.validate_contact()
    }

    /// The belt mass, restitution, friction and laws.
    fn validate_contact(&self) -> Result<()> {
        let file = &self.file;
        if let Surface::BeltInertial { mass_kg } = self.surface {
            require_in(
                file,
                "impact.belt_mass_kg",
                mass_kg,
                &BELT_MASS_KG,
                "kg (use belt_kinematic for an infinite one)",
            )?;
        }
        require_in(
            file,
            "impact.restitution",
            self.restitution,
            &RESTITUTION,
            "",
        )?;
        require_in(file, "impact.friction", self.friction, &FRICTION, "")?;
        if self.laws.is_empty() {
            return Err(Error::invalid(
                file,
                "impact.laws",
                "[]",
                "list at least one law",
            ));
        }
        Ok(())
    }

    /// Heel velocity relative to the surface just before impact, m/s.
    pub fn relative_heel_velocity(&self) -> Vector2<f64> {
        self.heel_velocity - self.belt_velocity
    }
}

/// The model named by the scenario `file` (field `model`), loaded and validated.
fn load_model(file: &Path, named: &str) -> Result<Model> {
    if named.trim().is_empty() {
        return Err(Error::invalid(
            file,
            "model",
            "\"\"",
            "must name a model file (models/*.toml)",
        ));
    }
    let model_path = resolve(file, named)
        .filter(|p| p.is_file() || crate::builtin::built_in(p).is_some())
        .ok_or_else(|| {
            Error::invalid(
                file,
                "model",
                format!("\"{named}\""),
                "no such file relative to this file or to the current directory",
            )
        })?;
    Model::load(&model_path)
}

/// The posture angles of the file, rad (0 for the one to solve), and which one is solved.
fn posture_from_file(file: &Path, p: &PostureFile) -> Result<(Posture, Option<PostureAngle>)> {
    let mut posture = Posture {
        trunk_lean: 0.0,
        front_hip: 0.0,
        front_knee: 0.0,
        front_ankle: 0.0,
        support_hip: 0.0,
        support_knee: 0.0,
        support_ankle: 0.0,
    };
    let specs = [
        &p.trunk_lean_deg,
        &p.front_hip_deg,
        &p.front_knee_deg,
        &p.front_ankle_deg,
        &p.support_hip_deg,
        &p.support_knee_deg,
        &p.support_ankle_deg,
    ];
    let mut solved = None;
    for (which, spec) in PostureAngle::ALL.into_iter().zip(specs) {
        let field = format!("posture.{}", which.field());
        match spec {
            AngleSpec::Degrees(deg) => {
                if !deg.is_finite() || deg.abs() > 180.0 {
                    return Err(Error::invalid(
                        file,
                        field,
                        deg,
                        "must be a finite angle within ±180°",
                    ));
                }
                *posture.angle_mut(which) = deg.to_radians();
            }
            AngleSpec::Word(word) if word == "solve" => {
                if let Some(first) = solved {
                    return Err(Error::invalid(
                        file,
                        field,
                        "\"solve\"",
                        format!(
                            "only one angle may be \"solve\"; posture.{} is already",
                            PostureAngle::field(first)
                        ),
                    ));
                }
                solved = Some(which);
            }
            AngleSpec::Word(word) => {
                return Err(Error::invalid(
                    file,
                    field,
                    format!("\"{word}\""),
                    "must be a number of degrees or \"solve\"",
                ));
            }
        }
    }
    Ok((posture, solved))
}

/// Every joint of the closed posture inside the model's anatomical range (the same check the
/// engine makes, so `impulse` and `crosscheck` accept the same postures).
fn check_joint_ranges(file: &Path, model: &Model, posture: &Posture) -> Result<()> {
    match outside_joint_range(model, posture) {
        None => Ok(()),
        Some((field, deg, [lo, hi])) => Err(Error::invalid(
            file,
            field,
            format!("{deg:.2}°"),
            format!(
                "outside the model's joint range [{lo}°, {hi}°] (model {})",
                model.name
            ),
        )),
    }
}

/// The surface of the `[impact]` table.
fn surface_from_file(file: &Path, imp: &ImpactFile) -> Result<Surface> {
    let kind = SurfaceKind::from_name(&imp.surface).ok_or_else(|| {
        Error::invalid(
            file,
            "impact.surface",
            format!("\"{}\"", imp.surface),
            "must be \"ground\", \"belt_kinematic\" or \"belt_inertial\"",
        )
    })?;
    kind.surface(imp.belt_mass_kg).ok_or_else(|| {
        Error::invalid(
            file,
            "impact.belt_mass_kg",
            "(missing)",
            "required for surface = \"belt_inertial\"",
        )
    })
}

/// The laws named in `impact.laws`: known and each named once.
fn laws_from_file(file: &Path, names: &[String]) -> Result<Vec<Law>> {
    let mut laws = Vec::new();
    for name in names {
        let law = Law::from_name(name).ok_or_else(|| {
            Error::invalid(
                file,
                "impact.laws",
                format!("\"{name}\""),
                "unknown law; known: paper, normal, stick, coulomb, engine",
            )
        })?;
        if laws.contains(&law) {
            return Err(Error::invalid(
                file,
                "impact.laws",
                format!("\"{name}\""),
                "named twice",
            ));
        }
        laws.push(law);
    }
    Ok(laws)
}

/// Resolves a path named inside `file`: relative to the file's folder, else to the current directory.
pub fn resolve(file: &Path, named: &str) -> Option<PathBuf> {
    let named = Path::new(named);
    if named.is_absolute() {
        return named.exists().then(|| named.to_path_buf());
    }
    let beside = file.parent().map(|d| d.join(named));
    match beside {
        Some(p) if crate::builtin::exists(&p) => Some(p),
        _ => crate::builtin::exists(named).then(|| named.to_path_buf()),
    }
}
