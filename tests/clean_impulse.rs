//! The impulsive part of a walking heel strike, measured cleanly: a fork of the engine world
//! steps bitwise as its original; the strike − reference difference of a pair of forks vanishes
//! where nothing impacts (while the window's sums do not), does not depend on the window's
//! length, and its two routes to the support impulse (contacts, momentum balance) agree.

use heelstrike::crosscheck::roles::internal_impulses;
use heelstrike::engine::{FootPoint, SegmentId, World};
use heelstrike::impulse::JOINTS;
use heelstrike::posture::Side;
use heelstrike::scenario::Surface;
use heelstrike::sim::setup::{WalkArgs, walk_options};
use heelstrike::sim::state::segment_momenta;
use heelstrike::sim::summary::StartUp;
use heelstrike::sim::walk::walk_forks;
use heelstrike::sim::window::{CleanImpulse, StepKind, StrikeFork, clean_impulse_steps};
use heelstrike::sim::{StrikeRecord, WalkOptions};
use nalgebra::Vector2;
use std::path::Path;

fn options(duration_s: f64) -> WalkOptions {
    walk_options(&WalkArgs::new(
        Path::new("gaits/walk.toml"),
        Path::new("models/so2008.toml"),
        Surface::Ground,
        duration_s,
    ))
    .expect("options")
}

/// The settled strikes' forks of a walk on the ground (after the start-up every summary drops):
/// from rest, the first strikes change the held support ball's friction force for good (at the
/// default gait's first, its tangential-to-normal ratio goes from 0.12 in the reference to
/// −0.03), and the pair drifts apart by about 0.06 N·s a step (docs/engine.md, "Contact
/// stiffness"), so the window's own effect is measured after the start-up.
fn settled_strikes(duration_s: f64) -> (Vec<StrikeRecord>, Vec<StrikeFork>) {
    let (records, forks) = strikes(duration_s);
    let settled: Vec<StrikeFork> = forks
        .into_iter()
        .filter(|f| StartUp::DEFAULT.is_settled(f.index, records[f.index].time_s))
        .collect();
    assert!(settled.len() >= 3, "{} settled strikes", settled.len());
    (records, settled)
}

/// The heel strikes of a short walk on the ground, with the world before each impact step.
fn strikes(duration_s: f64) -> (Vec<StrikeRecord>, Vec<StrikeFork>) {
    let (outcome, forks) = walk_forks(&options(duration_s)).expect("walks");
    assert!(
        forks.len() >= 3,
        "{} strikes in {duration_s} s",
        forks.len()
    );
    for f in &forks {
        assert!(outcome.strikes[f.index].first_contact.is_heel_strike());
    }
    (outcome.strikes, forks)
}

/// Every bit of the state a step reads and writes that the program sees: generalized velocity,
/// segment poses, every foot point's contact impulse and the clock.
fn state_bits(world: &World) -> Vec<u64> {
    let mut bits: Vec<u64> = world
        .generalized_velocity()
        .iter()
        .map(|v| v.to_bits())
        .collect();
    for s in SegmentId::ALL {
        let c = world.com_world(s);
        bits.extend([c.x, c.y, world.segment_angle(s)].map(f64::to_bits));
    }
    for side in [Side::Right, Side::Left] {
        for p in FootPoint::ALL {
            let f = world.contact_impulse(side, p).on_body;
            bits.extend([f.x, f.y].map(f64::to_bits));
        }
    }
    bits.push(world.time_s().to_bits());
    bits
}

#[test]
fn a_fork_stepped_beside_its_original_stays_bitwise_equal_through_a_strike() {
    let (records, forks) = strikes(2.0);
    let f = &forks[0];
    let mut original = f.before.fork();
    let mut fork = original.fork();
    // The fork the walk kept reproduces the walk's impact step to the bit.
    f.first.take(&mut original);
    f.first.take(&mut fork);
    let heel = original.contact_impulse(f.front, FootPoint::Heel).on_body;
    assert_eq!(
        [heel.x, heel.y],
        records[f.index].engine_heel_impulse_raw,
        "the impact step in the fork is the walk's"
    );
    assert!(heel.y > 1.0, "an impact: {heel:?} N·s");
    for step in 0..100 {
        assert_eq!(state_bits(&original), state_bits(&fork), "step {step}");
        // Walk-like actuation: new torques every step, from the state, alike in both.
        for (k, s) in SegmentId::ALL.into_iter().enumerate().skip(1) {
            let tau = -20.0 * original.segment_velocity(s).1 + k as f64;
            original.set_joint_torque(s, tau);
            fork.set_joint_torque(s, tau);
        }
        StepKind::Regular.take(&mut original);
        StepKind::Regular.take(&mut fork);
    }
    assert_eq!(state_bits(&original), state_bits(&fork), "after 100 steps");
}

/// The window's sums as the walk takes them (raw): each segment's momentum change less its
/// weight, and the striking foot's contact impulse, after `steps` steps of `world` (the first
/// `first`).
fn raw_internal(world: &World, first: StepKind, front: Side, steps: usize) -> [Vector2<f64>; 7] {
    let mut w = world.fork();
    let before = segment_momenta(&w);
    let t0 = w.time_s();
    let mut foot = Vector2::zeros();
    for k in 0..steps {
        let kind = if k == 0 { first } else { StepKind::Regular };
        kind.take(&mut w);
        foot += FootPoint::ALL
            .iter()
            .map(|&p| w.contact_impulse(front, p).on_body)
            .sum::<Vector2<f64>>();
    }
    let g = w.settings().gravity_m_per_s2;
    let after = segment_momenta(&w);
    let change: [Vector2<f64>; 7] = std::array::from_fn(|i| {
        let m = w.model().inertial(SegmentId::ALL[i].kind()).mass;
        after[i] - before[i] - m * g * (w.time_s() - t0)
    });
    internal_impulses(&change, front, foot)
}

#[test]
fn without_an_impact_the_impulsive_part_vanishes_and_the_sums_do_not() {
    let (_, forks) = strikes(3.0);
    for f in &forks {
        let impact = f.clean_steps(2)[1];
        // Two steps after the impact step the heel has bounced off (e = 0.8): a window with
        // the striking foot's contacts present but nothing to impact.
        let mut after = f.before.fork();
        f.first.take(&mut after);
        StepKind::Regular.take(&mut after);
        StepKind::Regular.take(&mut after);
        assert_eq!(after.contact_impulse(f.front, FootPoint::Heel).normal, 0.0);
        let quiet = clean_impulse_steps(&after, StepKind::Regular, f.front, 2)[1];
        let raw = raw_internal(&after, StepKind::Regular, f.front, 2);
        // And the striking foot with its contacts removed before the impact step.
        let mut removed = f.before.fork();
        for p in FootPoint::ALL {
            removed.set_contact_enabled(f.front, p, false);
        }
        let none = clean_impulse_steps(&removed, f.first, f.front, 2)[1];
        let raw_none = raw_internal(&removed, f.first, f.front, 2);
        for (k, joint) in JOINTS.iter().enumerate() {
            let scale = impact.internal[k].norm();
            for (what, c) in [("after the bounce", quiet), ("heel removed", none)] {
                assert!(
                    c.internal[k].norm() < 0.01 * scale,
                    "strike {} {joint} {what}: {:.2e} against the impact's {scale:.4} N·s",
                    f.index,
                    c.internal[k].norm()
                );
            }
            assert!(none.heel.norm() == 0.0 && none.support.norm() < 0.01 * scale);
            // The window's sums keep the support's weight-bearing (≈ 800 N × 0.5 ms) and the
            // torques: at the support contact they are as large as the impact's own impulse.
            if *joint == "support_contact" {
                for r in [raw[k], raw_none[k]] {
                    assert!(r.norm() > 0.3 * scale, "{joint}: raw {:.4}", r.norm());
                }
            }
        }
    }
}

/// |a − b| / |b| per site, the heel first.
fn changes(a: &CleanImpulse, b: &CleanImpulse) -> Vec<(String, f64)> {
    let mut out = vec![(
        "front_heel".into(),
        (a.heel - b.heel).norm() / b.heel.norm(),
    )];
    for (k, joint) in JOINTS.iter().enumerate() {
        let d = (a.internal[k] - b.internal[k]).norm() / b.internal[k].norm();
        out.push((joint.to_string(), d));
    }
    out
}

#[test]
fn doubling_or_halving_the_window_changes_the_impulsive_part_by_under_one_percent() {
    let (records, forks) = settled_strikes(6.5);
    let mut worst = 0.0_f64;
    for f in &forks {
        // The impact step, then the default window's 1 step, doubled to 2 (`window_steps`).
        // (Doubled again, to 4, the post-impact divergence of the pair reaches 1.1 % at the
        // support knee: docs/engine.md.)
        let steps = f.clean_steps(3);
        let (one, two) = (&steps[1], &steps[2]);
        for (site, d) in changes(one, two).into_iter().chain(changes(two, one)) {
            worst = worst.max(d);
            assert!(d < 0.01, "strike {} {site}: {:.3} %", f.index, 100.0 * d);
        }
        // The record holds the default window's (1 step after the impact step).
        let r = &records[f.index];
        assert!(r.engine_clean);
        assert_eq!(r.engine_heel_impulse, [one.heel.x, one.heel.y]);
        for (k, joint) in JOINTS.iter().enumerate() {
            assert_eq!(r.engine_internal[*joint], one.internal[k].norm(), "{joint}");
        }
    }
    println!("largest change with the window: {:.3} %", 100.0 * worst);
}

#[test]
fn the_impact_step_alone_misses_the_supports_share() {
    // rapier's restitution pass leaves the support out: its share of the impact arrives in the
    // next step, which is why the pair runs one step past the impact step.
    let (_, forks) = settled_strikes(6.5);
    for f in &forks {
        let steps = f.clean_steps(2);
        let (alone, settled) = (steps[0].internal[0].norm(), steps[1].internal[0].norm());
        assert!(alone < 0.6 * settled, "{alone:.4} vs {settled:.4} N·s");
        assert!(
            (steps[0].heel - steps[1].heel).norm() == 0.0,
            "the heel is done"
        );
    }
}

#[test]
fn the_support_impulse_from_contacts_and_from_the_momentum_balance_agree() {
    let (_, forks) = strikes(3.0);
    for f in &forks {
        let c = f.clean_steps(2)[1];
        let balance = c.internal[0];
        let d = (c.support - balance).norm();
        // The engine's own linear-momentum error across an impact (docs/engine.md: 0.00093 N·s
        // for a 1.32 N·s impact at 0.5 ms) is what separates them.
        assert!(
            d < 0.002,
            "strike {}: contacts {:?} vs balance {:?}",
            f.index,
            c.support,
            balance
        );
        assert!(d < 0.02 * balance.norm() && balance.norm() > 0.02);
    }
}
