//! The engine world: the body of a [`Model`] placed at a posture on a surface, stepped by rapier.
//! Everything it returns is nalgebra and SI; no rapier type leaves the engine module.

use super::body::HumanBody;
use super::contact::{ContactImpulse, contact_impulse};
use super::convert::{to_glam, to_na};
use super::conveyor::ConveyorHooks;
use super::drive::BeltDrive;
use super::foot_point::FootPoint;
use super::jacobian;
use super::layout::Layout;
use super::material::ContactMaterial;
use super::placement::Placement;
use super::segment::SegmentId;
use super::settings::{EngineSettings, LIMIT_SAFETY_RAD};
use super::spec::SurfaceSpec;
use super::support_hold::SupportHold;
use super::surface::SurfaceBodies;
use super::validate::{check_posture, check_settings};
use crate::error::{Error, Result};
use crate::model::Model;
use crate::posture::{Posture, Side};
use crate::scenario::{Scenario, Surface};
use nalgebra::{DMatrix, DVector, Vector2};
use rapier2d_f64::prelude::*;

/// Index of a revolute joint's angle in rapier's joint coordinates and limits (2-D: x, y, angle).
const ANGLE: usize = 2;

/// A body on a surface in rapier.
pub struct World {
    physics: PhysicsWorld,
    hooks: ConveyorHooks,
    body: HumanBody,
    surface: SurfaceBodies,
    drive: Option<BeltDrive>,
    layout: Layout,
    model: Model,
    front: Side,
    settings: EngineSettings,
    /// Time in units of `settings.dt_s` (no accumulated rounding), plus `short_steps_s`.
    ticks: u64,
    /// Total length of the short steps taken by [`World::step_short`], s.
    short_steps_s: f64,
    /// Length of the next step in units of `settings.dt_s`.
    multiple: u32,
    /// Length of the last step, s.
    last_step_s: f64,
    last_drive_impulse: f64,
    /// Torque on each segment about its proximal joint (−τ on the parent), N·m, [`SegmentId::ALL`]
    /// order (the trunk's entry is unused); held until changed.
    joint_torques: [f64; 7],
    /// Implicit viscous damping at each segment's proximal joint, N·m·s/rad (rapier's multibody
    /// DOF damping), [`SegmentId::ALL`] order; held until changed.
    joint_damping: [f64; 7],
    /// The damping torque each joint applied over the last step (mean), N·m.
    damping_torques: [f64; 7],
}

/// The surface's contact material must be usable: 0 ≤ e ≤ 1, finite μ ≥ 0.
fn check_material(surface: &SurfaceSpec) -> Result<()> {
    if !(0.0..=1.0).contains(&surface.restitution) || !surface.friction.is_finite() {
        return Err(Error::Engine(format!(
            "contact material e = {}, μ = {}: need 0 ≤ e ≤ 1 and a finite μ ≥ 0",
            surface.restitution, surface.friction
        )));
    }
    if surface.friction < 0.0 {
        return Err(Error::Engine(format!(
            "friction μ = {} must be ≥ 0",
            surface.friction
        )));
    }
    Ok(())
}

/// An empty rapier world with the gravity, time step and solver sweeps of `settings`.
fn physics_with(settings: &EngineSettings) -> PhysicsWorld {
    let mut physics = PhysicsWorld::new();
    physics.gravity = to_glam(settings.gravity_m_per_s2);
    let params = &mut physics.integration_parameters;
    params.dt = settings.dt_s;
    params.num_solver_iterations = settings.substeps;
    params.num_internal_pgs_iterations = settings.pgs_iterations;
    params.num_internal_stabilization_iterations = settings.relax_iterations;
    params.friction_in_bias_pass = settings.friction_in_bias_pass;
    params.contact_recycling = settings.contact_recycling;
    if !settings.ccd {
        params.max_ccd_substeps = 0;
    }
    // One contact stiffness for every surface, the settings': rapier softens a contact between
    // two dynamic bodies (the inertial belt's link and a foot) by `contact_softness` (30 Hz) and
    // one with a fixed body by `static_contact_softness` (60 Hz), both softer than a strike's
    // rigid law assumes (docs/engine.md, "Contact stiffness").
    params.static_contact_softness.natural_frequency = settings.contact_frequency_hz;
    params.contact_softness = params.static_contact_softness;
    physics
}

/// The material of each foot's contact spheres: the surface's, except the support ball's
/// friction under [`SupportHold::Friction`].
fn foot_materials(
    surface: &SurfaceSpec,
    hold: SupportHold,
    support: Side,
) -> impl Fn(Side, FootPoint) -> ContactMaterial {
    let surface_material = ContactMaterial {
        friction: surface.friction,
        restitution: surface.restitution,
    };
    move |side: Side, point: FootPoint| match (hold, side, point) {
        (SupportHold::Friction(mu), s, FootPoint::Ball) if s == support => ContactMaterial {
            friction: mu,
            restitution: surface_material.restitution,
        },
        _ => surface_material,
    }
}

/// The driven belt's contact hooks (the conveyor velocity); none on other surfaces.
fn conveyor_hooks(surface: &SurfaceSpec, bodies: &SurfaceBodies) -> ConveyorHooks {
    match surface.kind {
        Surface::BeltKinematic => ConveyorHooks {
            belt: Some(bodies.collider),
            velocity: Vector::new(surface.belt_speed_m_per_s, 0.0),
        },
        _ => ConveyorHooks::none(),
    }
}

/// The inertial belt's speed drive; none on other surfaces.
fn belt_drive(surface: &SurfaceSpec, settings: &EngineSettings) -> Option<BeltDrive> {
    match surface.kind {
        Surface::BeltInertial { mass_kg } => Some(BeltDrive::new(
            settings.drive,
            mass_kg,
            surface.belt_speed_m_per_s,
        )),
        _ => None,
    }
}

/// Pins the support ball to the surface with a revolute joint (on the driven belt, to a
/// kinematic carrier moving with it) and takes the ball's contact sphere out of contacts.
fn pin_support_ball(
    physics: &mut PhysicsWorld,
    body: &HumanBody,
    model: &Model,
    support: Side,
    surface: &SurfaceSpec,
    bodies: &SurfaceBodies,
) {
    let ball_world = body.point_world(physics, SegmentId::Foot(support), model.ball_local());
    let (anchor_body, anchor_local) = match surface.kind {
        Surface::Ground => (bodies.fixed, ball_world),
        Surface::BeltKinematic => {
            let carrier = physics.bodies.insert(
                RigidBodyBuilder::kinematic_velocity_based()
                    .translation(to_glam(ball_world))
                    .linvel(Vector::new(surface.belt_speed_m_per_s, 0.0))
                    .build(),
            );
            (carrier, Vector2::zeros())
        }
        Surface::BeltInertial { .. } => (
            bodies.belt.expect("an inertial belt has a body"),
            ball_world,
        ),
    };
    let joint = RevoluteJointBuilder::new()
        .local_anchor1(to_glam(anchor_local))
        .local_anchor2(to_glam(model.ball_local()))
        .contacts_enabled(false)
        .build();
    body.set_contact_enabled(physics, support, FootPoint::Ball, false);
    physics.impulse_joints.insert(
        anchor_body,
        body.bodies[SegmentId::Foot(support).index()],
        joint,
        true,
    );
}

/// The generalized coordinates: the trunk's three, each joint's angle at its multibody index,
/// then the belt's position when `with_belt`.
fn coordinate_layout(body: &HumanBody, physics: &PhysicsWorld, with_belt: bool) -> Layout {
    let mb = body.multibody(physics);
    let mut names = vec!["trunk_vx".to_string(), "trunk_vy".into(), "trunk_w".into()];
    names.resize(mb.ndofs(), String::new());
    let mut joint = [None; 7];
    for segment in SegmentId::ALL {
        if let Some(name) = segment.joint_name() {
            let link = mb.link(body.links[segment.index()]).expect("link exists");
            names[link.assembly_id()] = name;
            joint[segment.index()] = Some(link.assembly_id());
        }
    }
    let human_dof = names.len();
    let belt = with_belt.then(|| {
        names.push("belt_x".into());
        human_dof
    });
    Layout {
        names,
        joint,
        belt,
        human_dof,
    }
}

impl World {
    /// Builds the world of a scenario (posture, front leg and surface), at rest.
    pub fn from_scenario(scenario: &Scenario, settings: &EngineSettings) -> Result<World> {
        World::new(
            &scenario.model,
            &scenario.posture,
            scenario.front,
            &SurfaceSpec::of(scenario),
            settings,
        )
    }

    /// Builds the body at `posture` (support ball at the world origin, the surface the line
    /// y = 0) with `front` as the striking leg, at rest.
    ///
    /// Errors: a posture with any joint, foot point or the trunk top below the surface (a segment
    /// through it), a joint outside its anatomical range, or settings and surfaces the engine
    /// cannot run.
    pub fn new(
        model: &Model,
        posture: &Posture,
        front: Side,
        surface: &SurfaceSpec,
        settings: &EngineSettings,
    ) -> Result<World> {
        check_settings(settings)?;
        check_posture(model, posture)?;
        check_material(surface)?;
        let support = front.other();
        let mut physics = physics_with(settings);
        let placement = Placement::new(model, posture, front);
        let body = HumanBody::build(
            &mut physics,
            model,
            &placement,
            settings.contact_radius_m,
            settings.sphere_centre,
            foot_materials(surface, settings.support, support),
        )?;
        let surface_bodies =
            SurfaceBodies::build(&mut physics, surface.kind, surface.belt_speed_m_per_s)?;
        if settings.support == SupportHold::Pin {
            pin_support_ball(
                &mut physics,
                &body,
                model,
                support,
                surface,
                &surface_bodies,
            );
        }
        let layout = coordinate_layout(&body, &physics, surface_bodies.belt.is_some());
        let mut world = World {
            hooks: conveyor_hooks(surface, &surface_bodies),
            drive: belt_drive(surface, settings),
            physics,
            body,
            surface: surface_bodies,
            layout,
            model: model.clone(),
            front,
            settings: *settings,
            ticks: 0,
            short_steps_s: 0.0,
            multiple: 1,
            last_step_s: settings.dt_s,
            last_drive_impulse: 0.0,
            joint_torques: [0.0; 7],
            joint_damping: [0.0; 7],
            damping_torques: [0.0; 7],
        };
        world.refresh();
        Ok(world)
    }

    /// A copy of the whole world that steps on its own: every rapier set (bodies, colliders,
    /// joints, multibodies, islands, broad and narrow phase with the contacts' solver state),
    /// the actuation held for the next step, the belt drive's integral and the clock. The
    /// pipelines are workspace only and start fresh; a fork stepped beside its original stays
    /// bitwise equal to it (`tests/clean_impulse.rs`).
    pub fn fork(&self) -> World {
        let p = &self.physics;
        let physics = PhysicsWorld {
            gravity: p.gravity,
            integration_parameters: p.integration_parameters,
            physics_pipeline: PhysicsPipeline::new(),
            collision_pipeline: CollisionPipeline::new(),
            islands: p.islands.clone(),
            broad_phase: p.broad_phase.clone(),
            narrow_phase: p.narrow_phase.clone(),
            bodies: p.bodies.clone(),
            colliders: p.colliders.clone(),
            impulse_joints: p.impulse_joints.clone(),
            multibody_joints: p.multibody_joints.clone(),
            soft_bodies: p.soft_bodies.clone(),
            ccd_solver: CCDSolver::new(),
        };
        World {
            physics,
            hooks: self.hooks,
            body: self.body.clone(),
            surface: self.surface.clone(),
            drive: self.drive,
            layout: self.layout.clone(),
            model: self.model.clone(),
            front: self.front,
            settings: self.settings,
            ticks: self.ticks,
            short_steps_s: self.short_steps_s,
            multiple: self.multiple,
            last_step_s: self.last_step_s,
            last_drive_impulse: self.last_drive_impulse,
            joint_torques: self.joint_torques,
            joint_damping: self.joint_damping,
            damping_torques: self.damping_torques,
        }
    }

    /// Recomputes link poses and body Jacobians from the multibody coordinates.
    fn refresh(&mut self) {
        let PhysicsWorld {
            bodies,
            multibody_joints,
            ..
        } = &mut self.physics;
        for handle in [Some(self.body.bodies[0]), self.surface.belt]
            .into_iter()
            .flatten()
        {
            let link = *multibody_joints
                .rigid_body_link(handle)
                .expect("a multibody link");
            multibody_joints
                .get_multibody_mut(link.multibody)
                .expect("a multibody")
                .forward_kinematics(bodies, false);
        }
    }

    /// Advances one step of [`World::step_s`]: belt drive force from the current belt velocity, then
    /// rapier's step.
    pub fn step(&mut self) {
        let dt = self.step_s();
        self.advance(dt);
        self.ticks += u64::from(self.multiple);
    }

    /// Advances one step of `dt_s` off the tick grid (about the next step's length or less), with the current
    /// solver settings. The walk uses it to bring a falling heel to the surface at the end of a
    /// step, so that its impact begins at the start of the next one instead of within its last
    /// substep (docs/engine.md).
    pub fn step_short(&mut self, dt_s: f64) {
        debug_assert!(dt_s > 0.0);
        self.physics.integration_parameters.dt = dt_s;
        self.advance(dt_s);
        self.physics.integration_parameters.dt = self.step_s();
        self.short_steps_s += dt_s;
    }

    /// A short step (as [`World::step_short`]) taken as an impact step: with
    /// `impact_relax_iterations` relax sweeps, enough for a sliding heel whose friction sweep
    /// converges slowly (μ·|K_nt|/K_nn near 1).
    pub fn step_impact(&mut self, dt_s: f64) {
        let params = &mut self.physics.integration_parameters;
        let relax = params.num_internal_stabilization_iterations;
        params.num_internal_stabilization_iterations = self.settings.impact_relax_iterations;
        self.step_short(dt_s);
        self.physics
            .integration_parameters
            .num_internal_stabilization_iterations = relax;
    }

    fn advance(&mut self, dt: f64) {
        self.last_drive_impulse = 0.0;
        if let (Some(drive), Some(belt)) = (self.drive.as_mut(), self.surface.belt) {
            let v = self
                .surface
                .belt_multibody(&self.physics)
                .map(|mb| mb.generalized_velocity()[0])
                .unwrap_or(0.0);
            let force = drive.force(v, dt);
            let rb = &mut self.physics.bodies[belt];
            rb.reset_forces(false);
            rb.add_force(Vector::new(force, 0.0), true);
            self.last_drive_impulse = force * dt;
        }
        for handle in self.body.bodies {
            self.physics.bodies[handle].reset_torques(false);
        }
        for segment in SegmentId::ALL {
            let tau = self.joint_torques[segment.index()];
            if let (Some(parent), true) = (segment.parent(), tau != 0.0) {
                self.physics.bodies[self.body.bodies[segment.index()]].add_torque(tau, true);
                self.physics.bodies[self.body.bodies[parent.index()]].add_torque(-tau, true);
            }
        }
        if self.settings.limits_near_only {
            self.enable_limits_near(dt);
        }
        let damped = self.joint_damping.iter().any(|&d| d != 0.0);
        let before = if damped {
            self.joint_coordinates()
        } else {
            [0.0; 7]
        };
        // rapier's last substep runs the multibody's forward kinematics at the final coordinates,
        // so link poses and body Jacobians are current here (a second pass changed no bit).
        self.physics.step_with_events(&self.hooks, &());
        self.last_step_s = dt;
        // A DOF damper applies −d·v⁺ in every substep (v⁺ the substep's final velocity) and the
        // coordinate advances by h·v⁺, so its impulse over the step is −d·Δq whatever the substeps.
        self.damping_torques = if damped {
            let after = self.joint_coordinates();
            std::array::from_fn(|i| -self.joint_damping[i] * (after[i] - before[i]) / dt)
        } else {
            [0.0; 7]
        };
    }

    /// [`EngineSettings::limits_near_only`]: enables each joint's limit for a step of `dt` while
    /// the joint is within [`LIMIT_SAFETY_RAD`] + |q̇|·dt of either end of its range (or past it),
    /// and disables it otherwise. Only the limit bit changes: rapier rebuilds its joint rows every
    /// step from these bits, and a disabled limit is simply not built.
    fn enable_limits_near(&mut self, dt: f64) {
        let links = self.body.links;
        let joints = self.layout.joint;
        let mb = self.body.multibody_mut(&mut self.physics);
        for (link, dof) in links.into_iter().zip(joints) {
            let Some(dof) = dof else { continue };
            let qd = mb.generalized_velocity()[dof];
            let joint = &mut mb.link_mut(link).expect("link exists").joint;
            let q = joint.coords()[ANGLE];
            let limits = joint.data.limits[ANGLE];
            let margin = LIMIT_SAFETY_RAD + qd.abs() * dt;
            let near = q - limits.min < margin || limits.max - q < margin;
            joint.data.limit_axes.set(JointAxesMask::ANG_X, near);
        }
    }

    /// How far each segment's proximal joint is past its limit now, rad (0 inside its range;
    /// the trunk's entry 0), [`SegmentId::ALL`] order.
    pub fn limit_excursions(&self) -> [f64; 7] {
        let mb = self.body.multibody(&self.physics);
        let mut out = [0.0; 7];
        for (i, dof) in self.layout.joint.iter().enumerate() {
            if dof.is_some() {
                let joint = mb.link(self.body.links[i]).expect("link exists").joint();
                let q = joint.coords()[ANGLE];
                let limits = joint.data.limits[ANGLE];
                out[i] = (limits.min - q).max(q - limits.max).max(0.0);
            }
        }
        out
    }

    /// Whether each segment's proximal joint limit is enabled (the trunk's entry false),
    /// [`SegmentId::ALL`] order.
    pub fn limits_enabled(&self) -> [bool; 7] {
        let mb = self.body.multibody(&self.physics);
        std::array::from_fn(|i| {
            self.layout.joint[i].is_some()
                && mb
                    .link(self.body.links[i])
                    .expect("link exists")
                    .joint()
                    .data
                    .limit_axes
                    .contains(JointAxesMask::ANG_X)
        })
    }

    /// From the next step on: steps of `multiple` × `dt_s` with `substeps` substeps of
    /// `relax_iterations` relax sweeps (the settings' values: `1, substeps, relax_iterations`).
    pub fn set_stepping(&mut self, multiple: u32, substeps: usize, relax_iterations: usize) {
        let multiple = multiple.max(1);
        self.multiple = multiple;
        let params = &mut self.physics.integration_parameters;
        params.dt = self.settings.dt_s * f64::from(multiple);
        params.num_solver_iterations = substeps.max(1);
        params.num_internal_stabilization_iterations = relax_iterations;
    }

    /// Length of the next step, s.
    pub fn step_s(&self) -> f64 {
        self.settings.dt_s * f64::from(self.multiple)
    }

    /// Length of the last step taken, s (the contact impulses are over it).
    pub fn last_step_s(&self) -> f64 {
        self.last_step_s
    }

    /// Time in units of the settings' `dt_s`, short steps left out.
    pub fn ticks(&self) -> u64 {
        self.ticks
    }

    /// Sets the joint torques applied from the next step on: τ (N·m, CCW +) on the segment about
    /// its proximal joint and −τ on its parent, as an explicit, exactly known actuation.
    pub fn set_joint_torque(&mut self, segment: SegmentId, torque_n_m: f64) {
        self.joint_torques[segment.index()] = torque_n_m;
    }

    /// The torque at a segment's proximal joint over the last step, N·m (on the segment, −τ on
    /// its parent): the explicit torque ([`World::set_joint_torque`]) plus the mean torque of the
    /// joint's implicit damping ([`World::set_joint_damping`]).
    pub fn joint_torque(&self, segment: SegmentId) -> f64 {
        self.joint_torques[segment.index()] + self.damping_torques[segment.index()]
    }

    /// Sets a viscous damper at a segment's proximal joint from the next step on, N·m·s/rad:
    /// τ = −d·θ̇ integrated implicitly by rapier (its multibody DOF damping, backward Euler), so
    /// stable at any step for a light segment where an explicit −d·θ̇ held over a step is not
    /// (a free foot: 2·I/d ≈ 0.9 ms at d = 30). The torque it applied is known after each step
    /// ([`World::joint_torque`]). No-op for the trunk.
    pub fn set_joint_damping(&mut self, segment: SegmentId, damping_n_m_s: f64) {
        let Some(dof) = self.layout.joint_of(segment) else {
            return;
        };
        self.joint_damping[segment.index()] = damping_n_m_s;
        self.body.multibody_mut(&mut self.physics).damping_mut()[dof] = damping_n_m_s;
    }

    /// Each segment's proximal joint coordinate (the trunk's entry 0), rad.
    fn joint_coordinates(&self) -> [f64; 7] {
        let mb = self.body.multibody(&self.physics);
        SegmentId::ALL.map(|s| match s.parent() {
            Some(_) => mb
                .link(self.body.links[s.index()])
                .map_or(0.0, |l| l.joint().coords()[2]),
            None => 0.0,
        })
    }

    /// The segment velocity as the walking controller senses it: the link's rigid-body velocity,
    /// which rapier writes from the generalized velocity at the start of a step, so after a step
    /// it is the velocity one step earlier (a 0.5 ms sensing delay at the default dt). The gaits
    /// in `gaits/` were tuned with it; see `docs/walking.md` for what exact rates do.
    pub fn sensed_segment_velocity(&self, segment: SegmentId) -> (Vector2<f64>, f64) {
        let rb = &self.physics.bodies[self.body.bodies[segment.index()]];
        (to_na(rb.linvel()), rb.angvel())
    }

    /// COM velocity (m/s) and angular velocity (rad/s) of a segment, world frame, now: from the
    /// multibody's generalized velocity and the link's body Jacobian. (The link's rigid-body
    /// velocity is one step behind, and across an impact step it misses the impact.)
    pub fn segment_velocity(&self, segment: SegmentId) -> (Vector2<f64>, f64) {
        let multibody = self.body.multibody(&self.physics);
        let j = multibody.body_jacobian(self.body.links[segment.index()]);
        let v = j * multibody.generalized_velocity();
        (Vector2::new(v[0], v[1]), v[2])
    }

    /// The surface model.
    pub fn surface_kind(&self) -> Surface {
        self.surface.kind
    }

    /// Simulated time, s.
    pub fn time_s(&self) -> f64 {
        self.ticks as f64 * self.settings.dt_s + self.short_steps_s
    }

    /// The settings the world was built with.
    pub fn settings(&self) -> &EngineSettings {
        &self.settings
    }

    /// The striking leg.
    pub fn front(&self) -> Side {
        self.front
    }

    /// The model of the body.
    pub fn model(&self) -> &Model {
        &self.model
    }

    /// The generalized coordinate layout.
    pub fn layout(&self) -> &Layout {
        &self.layout
    }

    /// Generalized velocity (see [`Layout`]).
    pub fn generalized_velocity(&self) -> DVector<f64> {
        let mut qd = DVector::zeros(self.layout.dof());
        let human = self.body.multibody(&self.physics).generalized_velocity();
        qd.rows_mut(0, self.layout.human_dof).copy_from(&human);
        if let (Some(i), Some(mb)) = (self.layout.belt, self.surface.belt_multibody(&self.physics))
        {
            qd[i] = mb.generalized_velocity()[0];
        }
        qd
    }

    /// Sets the generalized velocity (see [`Layout`]).
    pub fn set_generalized_velocity(&mut self, qd: &DVector<f64>) -> Result<()> {
        if qd.len() != self.layout.dof() || !qd.iter().all(|v| v.is_finite()) {
            return Err(Error::Engine(format!(
                "generalized velocity: need {} finite values, got {}",
                self.layout.dof(),
                qd.len()
            )));
        }
        let human_dof = self.layout.human_dof;
        self.body
            .multibody_mut(&mut self.physics)
            .generalized_velocity_mut()
            .copy_from(&qd.rows(0, human_dof));
        if let (Some(i), Some(mb)) = (
            self.layout.belt,
            self.surface.belt_multibody_mut(&mut self.physics),
        ) {
            mb.generalized_velocity_mut()[0] = qd[i];
        }
        Ok(())
    }

    /// Joint-space inertia matrix in the engine's coordinates (block diagonal: body, belt),
    /// kg, kg·m, kg·m².
    pub fn mass_matrix(&self) -> DMatrix<f64> {
        let n = self.layout.dof();
        let mut m = DMatrix::zeros(n, n);
        let mb = self.body.multibody(&self.physics);
        let links = SegmentId::ALL.map(|s| {
            let inertial = self.model.inertial(s.kind());
            (self.body.links[s.index()], inertial.mass, inertial.inertia)
        });
        let h = self.layout.human_dof;
        m.view_mut((0, 0), (h, h))
            .copy_from(&jacobian::mass_matrix(mb, links));
        if let (Some(i), Some(mb), Some(link), Surface::BeltInertial { mass_kg }) = (
            self.layout.belt,
            self.surface.belt_multibody(&self.physics),
            self.surface.belt_link(&self.physics),
            self.surface.kind,
        ) {
            m[(i, i)] = jacobian::mass_matrix(mb, [(link, mass_kg, mass_kg)])[(0, 0)];
        }
        m
    }

    /// COM velocity (rows x, y, m/s) and angular velocity (row ω, rad/s) Jacobian of a segment,
    /// 3 × dof, world frame.
    pub fn com_jacobian(&self, segment: SegmentId) -> DMatrix<f64> {
        let mut out = DMatrix::zeros(3, self.layout.dof());
        let j = jacobian::com_jacobian(
            self.body.multibody(&self.physics),
            self.body.links[segment.index()],
        );
        out.view_mut((0, 0), (3, self.layout.human_dof))
            .copy_from(&j);
        out
    }

    /// Velocity Jacobian (2 × dof, world frame) of a point given in a segment's model frame.
    pub fn point_jacobian(&self, segment: SegmentId, local: Vector2<f64>) -> DMatrix<f64> {
        let mut out = DMatrix::zeros(2, self.layout.dof());
        let j = jacobian::point_jacobian(
            self.body.multibody(&self.physics),
            self.body.links[segment.index()],
            self.com_world(segment),
            self.point_world(segment, local),
        );
        out.view_mut((0, 0), (2, self.layout.human_dof))
            .copy_from(&j);
        out
    }

    /// Velocity Jacobian (2 × dof) of the surface material under a foot: zero for the ground and
    /// for the driven belt (its velocity is a constant, not a coordinate), the belt coordinate
    /// along x for an inertial belt.
    pub fn surface_jacobian(&self) -> DMatrix<f64> {
        let mut out = DMatrix::zeros(2, self.layout.dof());
        if let Some(i) = self.layout.belt {
            out[(0, i)] = 1.0;
        }
        out
    }

    /// Velocity of the surface material, world frame, m/s.
    pub fn surface_velocity(&self) -> Vector2<f64> {
        match self.surface.kind {
            Surface::Ground => Vector2::zeros(),
            Surface::BeltKinematic => Vector2::new(self.surface.belt_speed, 0.0),
            Surface::BeltInertial { .. } => {
                let v = &self.surface_jacobian() * self.generalized_velocity();
                Vector2::new(v[0], v[1])
            }
        }
    }

    /// World position of a point given in a segment's model frame, m.
    pub fn point_world(&self, segment: SegmentId, local: Vector2<f64>) -> Vector2<f64> {
        self.body.point_world(&self.physics, segment, local)
    }

    /// World position of a segment's COM, m.
    pub fn com_world(&self, segment: SegmentId) -> Vector2<f64> {
        to_na(self.physics.bodies[self.body.bodies[segment.index()]].center_of_mass())
    }

    /// Segment angle, rad (CCW from upright).
    pub fn segment_angle(&self, segment: SegmentId) -> f64 {
        self.physics.bodies[self.body.bodies[segment.index()]]
            .rotation()
            .angle()
    }

    /// World position of a foot point (the model's heel or ball), m.
    pub fn foot_point_world(&self, side: Side, point: FootPoint) -> Vector2<f64> {
        let local = match point {
            FootPoint::Heel => self.model.heel_local(),
            FootPoint::Ball => self.model.ball_local(),
        };
        self.point_world(SegmentId::Foot(side), local)
    }

    /// Lowest point of a foot point's contact sphere, m (equals the model point at the posture
    /// the world was built at).
    pub fn contact_sphere_lowest_point(&self, side: Side, point: FootPoint) -> Vector2<f64> {
        self.body.contact_lowest_point(&self.physics, side, point)
    }

    /// Contact impulse of the last step between a foot point's sphere and the surface, on the
    /// body, world frame.
    pub fn contact_impulse(&self, side: Side, point: FootPoint) -> ContactImpulse {
        contact_impulse(
            &self.physics.narrow_phase,
            self.body.contact(side, point),
            self.surface.collider,
        )
    }

    /// Drive impulse applied to the belt over the last step (N·s along x; 0 without a belt body).
    pub fn last_drive_impulse(&self) -> f64 {
        self.last_drive_impulse
    }

    /// Enables or disables a foot point's contact sphere.
    pub fn set_contact_enabled(&mut self, side: Side, point: FootPoint, enabled: bool) {
        self.body
            .set_contact_enabled(&mut self.physics, side, point, enabled);
    }
}
