//! The human body as one rapier multibody: a free trunk root (its rigid-body origin at the trunk
//! COM, which the free root needs to integrate without drift), revolute hips, knees and ankles with
//! the model's anatomical limits, and a small contact sphere at each foot's heel and ball.
//!
//! Rigid-body frames: the trunk's is the trunk segment frame moved to the trunk COM; every other
//! segment's is its model segment frame (origin at the proximal joint). Joint coordinates are
//! relative angles, child minus parent, rad.

use super::convert::{to_glam, to_na};
use super::foot_point::FootPoint;
use super::material::ContactMaterial;
use super::placement::Placement;
use super::segment::SegmentId;
use super::settings::SphereCentre;
use crate::error::{Error, Result};
use crate::model::{Model, SegmentKind};
use crate::posture::Side;
use crate::tree::rotation;
use nalgebra::Vector2;
use rapier2d_f64::prelude::*;

/// Handles of the body's rapier objects.
#[derive(Debug, Clone)]
pub struct HumanBody {
    /// Rigid body of each segment, [`SegmentId::ALL`] order.
    pub bodies: [RigidBodyHandle; 7],
    /// Multibody link id of each segment.
    pub links: [usize; 7],
    /// Contact sphere colliders: `[side][point]`, right side first, heel first.
    pub contacts: [[ColliderHandle; 2]; 2],
    /// Offset from the segment frame to the rigid-body frame, segment frame, m
    /// (minus the trunk COM for the trunk, zero otherwise).
    pub frame_offset: [Vector2<f64>; 7],
}

fn side_index(side: Side) -> usize {
    match side {
        Side::Right => 0,
        Side::Left => 1,
    }
}

fn point_index(point: FootPoint) -> usize {
    match point {
        FootPoint::Heel => 0,
        FootPoint::Ball => 1,
    }
}

/// Inserts one dynamic rigid body per segment at its placement pose ([`SegmentId::ALL`] order);
/// returns the handles and each segment's frame offset (minus the trunk COM for the trunk), m.
fn insert_segments(
    physics: &mut PhysicsWorld,
    model: &Model,
    placement: &Placement,
) -> ([RigidBodyHandle; 7], [Vector2<f64>; 7]) {
    let mut bodies = Vec::with_capacity(7);
    let mut frame_offset = [Vector2::zeros(); 7];
    for segment in SegmentId::ALL {
        let inertial = model.inertial(segment.kind());
        let pose = placement.pose(segment);
        let (offset, local_com) = match segment {
            SegmentId::Trunk => (-inertial.com, Vector2::zeros()),
            _ => (Vector2::zeros(), inertial.com),
        };
        frame_offset[segment.index()] = offset;
        let body_origin = pose.origin - rotation(pose.angle) * offset;
        let rb = RigidBodyBuilder::dynamic()
            .pose(Pose::new(to_glam(body_origin), pose.angle))
            .additional_mass_properties(MassProperties::new(
                to_glam(local_com),
                inertial.mass,
                inertial.inertia,
            ))
            .can_sleep(false)
            .build();
        bodies.push(physics.bodies.insert(rb));
    }
    (bodies.try_into().expect("seven segments"), frame_offset)
}

/// Inserts the massless contact sphere (radius m) of each foot's heel and ball, centred `radius`
/// above its model point as `centre` says; `[side][point]` handles.
fn insert_contacts(
    physics: &mut PhysicsWorld,
    model: &Model,
    placement: &Placement,
    bodies: &[RigidBodyHandle; 7],
    radius: f64,
    centre: SphereCentre,
    material: impl Fn(Side, FootPoint) -> ContactMaterial,
) -> [[ColliderHandle; 2]; 2] {
    let mut contacts = [[ColliderHandle::invalid(); 2]; 2];
    for side in [Side::Right, Side::Left] {
        let foot = SegmentId::Foot(side);
        let angle = placement.pose(foot).angle;
        for point in FootPoint::ALL {
            let local = match point {
                FootPoint::Heel => model.heel_local(),
                FootPoint::Ball => model.ball_local(),
            };
            let up_local = match centre {
                // World up, expressed in the foot frame at this placement.
                SphereCentre::StartPlacement => rotation(-angle) * Vector2::y(),
                SphereCentre::Sole => Vector2::y(),
            };
            let centre_local = local + up_local * radius;
            let m = material(side, point);
            let collider = ColliderBuilder::ball(radius)
                .translation(to_glam(centre_local))
                .density(0.0)
                .friction(m.friction)
                .friction_combine_rule(CoefficientCombineRule::Max)
                .restitution(m.restitution)
                .restitution_combine_rule(CoefficientCombineRule::Max)
                .build();
            contacts[side_index(side)][point_index(point)] = physics.colliders.insert_with_parent(
                collider,
                bodies[foot.index()],
                &mut physics.bodies,
            );
        }
    }
    contacts
}

/// Joins each segment to its parent with a revolute multibody joint at the model's anatomical
/// limits (joint coordinate = child angle − parent angle, rad).
fn insert_joints(
    physics: &mut PhysicsWorld,
    model: &Model,
    bodies: &[RigidBodyHandle; 7],
    frame_offset: &[Vector2<f64>; 7],
) -> Result<()> {
    let limits = model.joint_limits;
    for segment in SegmentId::ALL {
        let Some(parent) = segment.parent() else {
            continue;
        };
        // Anchor of the proximal joint in the parent's rigid-body frame.
        let anchor = match parent.kind() {
            SegmentKind::Trunk => frame_offset[parent.index()],
            kind => model.distal_local(kind),
        };
        // Hip flexion +, knee flexion −, ankle dorsiflexion +.
        let [lo, hi] = match segment.kind() {
            SegmentKind::Thigh => limits.hip_deg,
            SegmentKind::Shank => [-limits.knee_deg[1], -limits.knee_deg[0]],
            SegmentKind::Foot => limits.ankle_deg,
            SegmentKind::Trunk => unreachable!("the trunk has no proximal joint"),
        };
        let joint = RevoluteJointBuilder::new()
            .local_anchor1(to_glam(anchor))
            .local_anchor2(Vector::ZERO)
            .limits([lo.to_radians(), hi.to_radians()])
            .contacts_enabled(false)
            .build();
        physics
            .multibody_joints
            .insert(bodies[parent.index()], bodies[segment.index()], joint, true)
            .ok_or_else(|| {
                Error::Engine(format!(
                    "cannot attach {} to {} in the multibody",
                    segment.name(),
                    parent.name()
                ))
            })?;
    }
    Ok(())
}

impl HumanBody {
    /// Builds the multibody in `physics` at `placement`, at rest. `radius` is the contact sphere
    /// radius (m); each sphere is centred `radius` above its model point as `centre` says.
    pub fn build(
        physics: &mut PhysicsWorld,
        model: &Model,
        placement: &Placement,
        radius: f64,
        centre: SphereCentre,
        material: impl Fn(Side, FootPoint) -> ContactMaterial,
    ) -> Result<HumanBody> {
        let (bodies, frame_offset) = insert_segments(physics, model, placement);
        let contacts =
            insert_contacts(physics, model, placement, &bodies, radius, centre, material);
        insert_joints(physics, model, &bodies, &frame_offset)?;
        let links = bodies.map(|h| {
            physics
                .multibody_joints
                .rigid_body_link(h)
                .expect("every segment is a multibody link")
                .id
        });
        let body = HumanBody {
            bodies,
            links,
            contacts,
            frame_offset,
        };
        body.configure(physics, placement);
        body.check_placement(physics, placement)?;
        Ok(body)
    }

    /// Sets the multibody's coordinates to `placement`: the root pose from the trunk's rigid
    /// body, the joint angles from the placement; no self-contacts, no DOF damping.
    fn configure(&self, physics: &mut PhysicsWorld, placement: &Placement) {
        let mut displacement = vec![0.0; self.multibody(physics).ndofs()];
        for segment in SegmentId::ALL {
            if let Some(q) = placement.joint_angle(segment) {
                let link = self
                    .multibody(physics)
                    .link(self.links[segment.index()])
                    .expect("link exists");
                displacement[link.assembly_id()] = q;
            }
        }
        // Rapier computes mass properties lazily (at the next step); the multibody's Jacobians
        // need them now.
        for h in self.bodies {
            let PhysicsWorld {
                bodies: rb_set,
                colliders,
                ..
            } = &mut *physics;
            rb_set[h].recompute_mass_properties_from_colliders(colliders);
        }
        let mb = self.multibody_mut(physics);
        mb.set_self_contacts_enabled(false);
        mb.damping_mut().fill(0.0);
        mb.apply_displacements(&displacement);
        let PhysicsWorld {
            bodies: rb_set,
            multibody_joints,
            ..
        } = physics;
        let index = multibody_joints
            .rigid_body_link(self.bodies[0])
            .expect("root link")
            .multibody;
        let mb = multibody_joints
            .get_multibody_mut(index)
            .expect("the body's multibody");
        mb.forward_kinematics(rb_set, true);
        // rapier2d 0.36 keeps a free root's angle in its joint coordinate, which taking the root
        // pose from the rigid body leaves at 0 (only the rotation cache is set): the first
        // integration would rebuild the rotation from that coordinate and turn the trunk back to
        // upright. Set the coordinate to the trunk's angle explicitly.
        let mut root_angle = vec![0.0; mb.ndofs()];
        root_angle[2] = placement.pose(SegmentId::Trunk).angle - mb.root().joint().coords()[2];
        mb.apply_displacements(&root_angle);
        mb.forward_kinematics(rb_set, false);
        mb.update_rigid_bodies(rb_set, true);
    }

    /// The multibody must reproduce the placement: every segment frame within 1e-9 m and 1e-9 rad.
    fn check_placement(&self, physics: &PhysicsWorld, placement: &Placement) -> Result<()> {
        for segment in SegmentId::ALL {
            let want = placement.pose(segment);
            let got = self.segment_origin(physics, segment);
            let got_angle = physics.bodies[self.bodies[segment.index()]]
                .rotation()
                .angle();
            let angle_error = (got_angle - want.angle + std::f64::consts::PI)
                .rem_euclid(std::f64::consts::TAU)
                - std::f64::consts::PI;
            if (got - want.origin).amax() > 1e-9 || angle_error.abs() > 1e-9 {
                return Err(Error::Engine(format!(
                    "the multibody does not reproduce the posture at {}: frame at {got:?} vs \
                     {:?}, angle error {angle_error:e} rad",
                    segment.name(),
                    want.origin
                )));
            }
        }
        Ok(())
    }

    /// The multibody.
    pub fn multibody<'a>(&self, physics: &'a PhysicsWorld) -> &'a Multibody {
        let link = physics
            .multibody_joints
            .rigid_body_link(self.bodies[0])
            .expect("the trunk is the multibody root");
        &physics.multibody_joints[link.multibody]
    }

    /// The multibody, mutable.
    pub fn multibody_mut<'a>(&self, physics: &'a mut PhysicsWorld) -> &'a mut Multibody {
        let link = *physics
            .multibody_joints
            .rigid_body_link(self.bodies[0])
            .expect("the trunk is the multibody root");
        physics
            .multibody_joints
            .get_multibody_mut(link.multibody)
            .expect("the body's multibody")
    }

    /// Contact sphere collider of a foot point.
    pub fn contact(&self, side: Side, point: FootPoint) -> ColliderHandle {
        self.contacts[side_index(side)][point_index(point)]
    }

    /// World position of a point given in a segment's model frame, m.
    pub fn point_world(
        &self,
        physics: &PhysicsWorld,
        segment: SegmentId,
        local: Vector2<f64>,
    ) -> Vector2<f64> {
        let i = segment.index();
        let pose = physics.bodies[self.bodies[i]].position();
        to_na(pose.transform_point(to_glam(local + self.frame_offset[i])))
    }

    /// World position of a segment's frame origin, m.
    pub fn segment_origin(&self, physics: &PhysicsWorld, segment: SegmentId) -> Vector2<f64> {
        self.point_world(physics, segment, Vector2::zeros())
    }

    /// Lowest point of a contact sphere in the world, m.
    pub fn contact_lowest_point(
        &self,
        physics: &PhysicsWorld,
        side: Side,
        point: FootPoint,
    ) -> Vector2<f64> {
        let collider = &physics.colliders[self.contact(side, point)];
        let radius = collider.shape().as_ball().map(|b| b.radius).unwrap_or(0.0);
        let local = collider
            .position_wrt_parent()
            .map(|p| p.translation)
            .unwrap_or(Vector::ZERO);
        let body = &physics.bodies[self.bodies[SegmentId::Foot(side).index()]];
        to_na(body.position().transform_point(local)) - Vector2::new(0.0, radius)
    }

    /// Whether a contact sphere takes part in contacts.
    pub fn set_contact_enabled(
        &self,
        physics: &mut PhysicsWorld,
        side: Side,
        point: FootPoint,
        enabled: bool,
    ) {
        physics.colliders[self.contact(side, point)].set_enabled(enabled);
    }
}
