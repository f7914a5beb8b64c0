//! The engine body is the model's body: the inertia matrix and point Jacobians assembled from
//! rapier's multibody equal those of a `tree::Tree` built from the model in the engine's own
//! coordinates, and the coordinate-free heel Delassus matrix (support ball held) equals the
//! closed form's.

use heelstrike::engine::{EngineSettings, FootPoint, Placement, SegmentId, SupportHold, World};
use heelstrike::impulse::ImpactSystem;
use heelstrike::model::{Model, SegmentKind};
use heelstrike::posture::Side;
use heelstrike::scenario::{Scenario, Surface};
use heelstrike::tree::{JointKind, Tree, TreeBody};
use nalgebra::{DMatrix, DVector, Vector2};
use std::path::Path;

const TOL: f64 = 1e-10;

fn scenario(file: &str) -> Scenario {
    Scenario::load(Path::new(file)).expect("scenario loads")
}

fn settings() -> EngineSettings {
    EngineSettings {
        gravity_m_per_s2: Vector2::zeros(),
        support: SupportHold::Pin,
        ..Default::default()
    }
}

/// The floating-base tree in the engine's coordinates: trunk COM x, y (prismatic, massless
/// carriers), trunk angle (revolute about the COM), then the legs with relative joint angles.
/// Returns the tree, its q, and for every tree coordinate the engine coordinate it stands for.
fn engine_tree(
    world: &World,
    model: &Model,
    placement: &Placement,
) -> (Tree, DVector<f64>, Vec<usize>) {
    let layout = world.layout();
    let massless = |name: &str, parent: Option<usize>, axis: Vector2<f64>| TreeBody {
        name: name.into(),
        parent,
        joint: JointKind::Prismatic(axis),
        parent_anchor: Vector2::zeros(),
        child_anchor: Vector2::zeros(),
        mass: 0.0,
        inertia: 0.0,
        com: Vector2::zeros(),
    };
    let mut bodies = vec![
        massless("x", None, Vector2::x()),
        massless("y", Some(0), Vector2::y()),
    ];
    let trunk = model.inertial(SegmentKind::Trunk);
    let trunk_pose = placement.pose(SegmentId::Trunk);
    let com = trunk_pose.origin + heelstrike::tree::rotation(trunk_pose.angle) * trunk.com;
    let mut q = vec![com.x, com.y, trunk_pose.angle];
    let mut engine_index = vec![0, 1, 2];
    bodies.push(TreeBody {
        name: "trunk".into(),
        parent: Some(1),
        joint: JointKind::Revolute,
        parent_anchor: Vector2::zeros(),
        child_anchor: trunk.com,
        mass: trunk.mass,
        inertia: trunk.inertia,
        com: trunk.com,
    });
    let mut tree_index = std::collections::HashMap::new();
    tree_index.insert(SegmentId::Trunk, 2usize);
    for segment in SegmentId::ALL.into_iter().skip(1) {
        let parent = segment.parent().expect("a leg segment has a parent");
        let inertial = model.inertial(segment.kind());
        let parent_anchor = match parent.kind() {
            SegmentKind::Trunk => Vector2::zeros(),
            kind => model.distal_local(kind),
        };
        tree_index.insert(segment, bodies.len());
        bodies.push(TreeBody {
            name: segment.name(),
            parent: Some(tree_index[&parent]),
            joint: JointKind::Revolute,
            parent_anchor,
            child_anchor: Vector2::zeros(),
            mass: inertial.mass,
            inertia: inertial.inertia,
            com: inertial.com,
        });
        q.push(placement.joint_angle(segment).expect("a joint angle"));
        engine_index.push(layout.joint_of(segment).expect("an engine coordinate"));
    }
    (Tree { bodies }, DVector::from_vec(q), engine_index)
}

fn tree_index_of(tree: &Tree, segment: SegmentId) -> usize {
    tree.index(&segment.name()).expect("segment in tree")
}

/// Reorders a tree matrix's columns (and rows, for square ones) into engine order.
fn to_engine_columns(m: &DMatrix<f64>, engine_index: &[usize], n: usize) -> DMatrix<f64> {
    let mut out = DMatrix::zeros(m.nrows(), n);
    for (t, &e) in engine_index.iter().enumerate() {
        out.set_column(e, &m.column(t));
    }
    out
}

fn check_scenario(file: &str) {
    let sc = scenario(file);
    let world = World::from_scenario(&sc, &settings()).expect("world builds");
    let model = &sc.model;
    let placement = Placement::new(model, &sc.posture, sc.front);
    let (tree, q, engine_index) = engine_tree(&world, model, &placement);
    let k = tree.kinematics(&q);
    let n = world.layout().dof();
    let h = world.layout().human_dof;

    // Inertia matrix.
    let m_tree = tree.mass_matrix(&k);
    let mut m_tree_engine = DMatrix::zeros(h, h);
    for (a, &ea) in engine_index.iter().enumerate() {
        for (b, &eb) in engine_index.iter().enumerate() {
            m_tree_engine[(ea, eb)] = m_tree[(a, b)];
        }
    }
    let m_engine = world.mass_matrix();
    let diff = (m_engine.view((0, 0), (h, h)) - &m_tree_engine).amax();
    assert!(
        diff <= TOL * m_tree.amax(),
        "{file}: mass matrix differs by {diff:e}"
    );

    // Point Jacobians of every foot point, every COM, and every segment's angular rate.
    for side in [Side::Right, Side::Left] {
        for (point, local) in [
            (FootPoint::Heel, model.heel_local()),
            (FootPoint::Ball, model.ball_local()),
        ] {
            let foot = SegmentId::Foot(side);
            let j_tree = tree.point_jacobian(&k, tree_index_of(&tree, foot), local);
            let j_tree = to_engine_columns(&j_tree, &engine_index, n);
            let j_engine = world.point_jacobian(foot, local);
            let diff = (&j_engine - &j_tree).amax();
            assert!(
                diff <= TOL,
                "{file}: {:?} {} Jacobian differs by {diff:e}",
                side,
                point.name()
            );
            let p_tree = tree.point_world(&k, tree_index_of(&tree, foot), local);
            assert!((world.point_world(foot, local) - p_tree).amax() <= TOL);
        }
    }
    for segment in SegmentId::ALL {
        let i = tree_index_of(&tree, segment);
        let com = tree.bodies[i].com;
        let j_tree = to_engine_columns(&tree.point_jacobian(&k, i, com), &engine_index, n);
        let w_tree = to_engine_columns(&tree.angular_jacobian(i), &engine_index, n);
        let j_engine = world.com_jacobian(segment);
        let diff = (j_engine.rows(0, 2) - &j_tree)
            .amax()
            .max((j_engine.rows(2, 1) - &w_tree).amax());
        assert!(
            diff <= TOL,
            "{file}: {} COM Jacobian differs by {diff:e}",
            segment.name()
        );
    }

    // Coordinate-free: heel Delassus matrix with the support ball held on its surface.
    let support = sc.front.other();
    let js = world.surface_jacobian();
    let jh = world.point_jacobian(SegmentId::Foot(sc.front), model.heel_local()) - &js;
    let jb = world.point_jacobian(SegmentId::Foot(support), model.ball_local()) - &js;
    let minv = m_engine.clone().try_inverse().expect("M invertible");
    let kbb = &jb * &minv * jb.transpose();
    let khb = &jh * &minv * jb.transpose();
    let khh = &jh * &minv * jh.transpose();
    let k_held = &khh - &khb * kbb.try_inverse().expect("K_bb invertible") * khb.transpose();
    let system = ImpactSystem::new(model, &sc.posture, sc.surface);
    let diff = (0..2)
        .flat_map(|r| (0..2).map(move |c| (r, c)))
        .map(|(r, c)| (k_held[(r, c)] - system.delassus[(r, c)]).abs())
        .fold(0.0, f64::max);
    assert!(
        diff <= TOL * system.delassus.amax(),
        "{file}: held-support heel Delassus differs by {diff:e}: engine {k_held}, closed form {}",
        system.delassus
    );
}

#[test]
fn ground_body_matches_the_closed_form() {
    check_scenario("gaits/paper_ground.toml");
}

#[test]
fn treadmill_body_matches_the_closed_form() {
    check_scenario("gaits/paper_treadmill.toml");
}

#[test]
fn inertial_belt_body_matches_the_closed_form() {
    let mut sc = scenario("gaits/paper_treadmill.toml");
    sc.surface = Surface::BeltInertial { mass_kg: 20.0 };
    let world = World::from_scenario(&sc, &settings()).expect("world builds");
    let m = world.mass_matrix();
    let belt = world.layout().belt.expect("a belt coordinate");
    assert!((m[(belt, belt)] - 20.0).abs() <= TOL);
    assert_eq!(m.row(belt).iter().filter(|v| **v != 0.0).count(), 1);
    // The held-support Delassus matrix, belt included, equals the closed form's.
    let model = &sc.model;
    let js = world.surface_jacobian();
    let jh = world.point_jacobian(SegmentId::Foot(sc.front), model.heel_local()) - &js;
    let jb = world.point_jacobian(SegmentId::Foot(sc.front.other()), model.ball_local()) - &js;
    let minv = m.try_inverse().expect("M invertible");
    let kbb = &jb * &minv * jb.transpose();
    let khb = &jh * &minv * jb.transpose();
    let khh = &jh * &minv * jh.transpose();
    let k_held = &khh - &khb * kbb.try_inverse().expect("K_bb invertible") * khb.transpose();
    let system = ImpactSystem::new(model, &sc.posture, sc.surface);
    for r in 0..2 {
        for c in 0..2 {
            assert!(
                (k_held[(r, c)] - system.delassus[(r, c)]).abs() <= TOL * system.delassus.amax(),
                "inertial belt Delassus: engine {k_held}, closed form {}",
                system.delassus
            );
        }
    }
}

#[test]
fn contact_spheres_touch_at_the_model_points() {
    let sc = scenario("gaits/paper_ground.toml");
    let world = World::from_scenario(&sc, &settings()).expect("world builds");
    for side in [Side::Right, Side::Left] {
        for point in FootPoint::ALL {
            let lowest = world.contact_sphere_lowest_point(side, point);
            let model_point = world.foot_point_world(side, point);
            assert!(
                (lowest - model_point).amax() <= 1e-12,
                "{side:?} {}",
                point.name()
            );
        }
    }
}

/// The pre-impact velocity recomputed in engine coordinates is the closed form's: every segment's
/// COM and angular velocity agree (the closed form's are in the surface frame, so the belt
/// velocity is added).
#[test]
fn pre_impact_velocity_is_the_closed_forms() {
    for (file, surface) in [
        ("gaits/paper_ground.toml", None),
        ("gaits/paper_treadmill.toml", None),
        (
            "gaits/paper_treadmill.toml",
            Some(Surface::BeltInertial { mass_kg: 20.0 }),
        ),
    ] {
        let mut sc = scenario(file);
        if let Some(s) = surface {
            sc.surface = s;
        }
        let world = World::from_scenario(&sc, &settings()).expect("world builds");
        let qd = heelstrike::crosscheck::initial::pre_impact_velocity(
            &world,
            sc.relative_heel_velocity(),
            sc.belt_velocity,
        )
        .expect("velocity");
        let system = ImpactSystem::new(&sc.model, &sc.posture, sc.surface);
        let qd_closed = system.pre_impact_velocity(sc.relative_heel_velocity());
        for (i, role) in heelstrike::impulse::Role::ALL.into_iter().enumerate() {
            let segment = heelstrike::crosscheck::roles::chain(sc.front)[i];
            let closed_v = &system.com_jacobian[i] * &qd_closed;
            let closed_w = (&system.angular_jacobian[i] * &qd_closed)[0];
            let engine = world.com_jacobian(segment) * &qd;
            let dv = Vector2::new(engine[0], engine[1])
                - (Vector2::new(closed_v[0], closed_v[1]) + sc.belt_velocity);
            assert!(
                dv.amax() <= TOL && (engine[2] - closed_w).abs() <= TOL,
                "{file}: {} ({}) velocity differs: {dv:?}, ω {} vs {closed_w}",
                role.name(),
                segment.name(),
                engine[2]
            );
        }
    }
}

/// Regression: rapier2d 0.36 keeps a free root's angle in a joint coordinate that placing the root
/// from its rigid body leaves at 0, so a leaning trunk snapped upright at the first step and the
/// joints tore the body apart. A body at rest in a leaning posture, without gravity, must stay
/// where it was placed.
#[test]
fn leaning_trunk_keeps_its_angle_through_steps() {
    let sc = scenario("gaits/paper_ground.toml");
    assert!(
        sc.posture.trunk_lean.abs() > 0.05,
        "the default posture leans"
    );
    let mut s = settings();
    s.gravity_m_per_s2 = nalgebra::Vector2::zeros();
    let mut w = World::from_scenario(&sc, &s).expect("world");
    let n = w.layout().dof();
    w.set_generalized_velocity(&nalgebra::DVector::zeros(n))
        .expect("velocity");
    let before: Vec<f64> = SegmentId::ALL.iter().map(|&g| w.segment_angle(g)).collect();
    for _ in 0..20 {
        w.step();
    }
    for (g, a0) in SegmentId::ALL.iter().zip(before) {
        let a = w.segment_angle(*g);
        assert!(
            (a - a0).abs() < 1e-9,
            "{} turned from {a0} to {a}",
            g.name()
        );
    }
    assert!(w.generalized_velocity().amax() < 1e-9);
}
