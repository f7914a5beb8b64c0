//! The walking controller: per-leg stance/swing state machine, PD tracking of the gait's curves,
//! torso control through the stance hip(s), balance feedback on the swing hip. Engine-free: it maps
//! a [`BodyState`] to [`JointTorques`].
//!
//! Joint coordinates are the relative angles of the engine's tree (rad, CCW +):
//! hip = θ_thigh − θ_trunk (= hip flexion), knee = θ_shank − θ_thigh (= −knee flexion),
//! ankle = θ_foot − θ_shank (= ankle dorsiflexion). A torque τ acts on the child segment and −τ on
//! the parent, about the joint.

use super::params::{Gait, Pd, PushOffTargets, StateTargets, sample};

/// Right = 0, left = 1.
pub const LEGS: [usize; 2] = [0, 1];

/// What the controller reads of one leg.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct LegState {
    /// Relative joint angles (rad) and rates (rad/s), see the module doc.
    pub hip: f64,
    pub hip_rate: f64,
    pub knee: f64,
    pub knee_rate: f64,
    pub ankle: f64,
    pub ankle_rate: f64,
    /// World angle (rad) and rate (rad/s) of the thigh.
    pub thigh_angle: f64,
    pub thigh_rate: f64,
    /// Ankle x in the surface frame, m.
    pub ankle_x: f64,
    /// Vertical contact force on this foot in the last step, N.
    pub load_n: f64,
    /// True on the step at which the heel (or ball) of this foot first takes load after a swing.
    pub touchdown: bool,
}

/// What the controller reads of the body.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct BodyState {
    /// Simulated time, s.
    pub time: f64,
    /// Trunk world angle (rad, CCW +; forward lean is negative) and rate (rad/s).
    pub trunk_angle: f64,
    pub trunk_rate: f64,
    /// Centre of mass x and x-velocity relative to the surface, m and m/s.
    pub com_x: f64,
    pub com_vx: f64,
    /// Right, left.
    pub legs: [LegState; 2],
}

/// Joint torques per leg, N·m, on the child about the joint (CCW +).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct JointTorques {
    /// [hip, knee, ankle] for right, left: the explicit torques.
    pub legs: [[f64; 3]; 2],
    /// [hip, knee, ankle] for right, left: the joint dampers the engine must apply over the
    /// step, N·m·s/rad (all 0 unless damping is implicit, see
    /// [`Controller::set_implicit_damping`]).
    pub damping: [[f64; 3]; 2],
}

/// Whether a leg carries the body or swings.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum LegMode {
    Stance,
    Swing,
}

/// A heel strike the controller accepted.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Strike {
    /// Leg index (0 right, 1 left).
    pub leg: usize,
    /// s.
    pub time: f64,
}

/// The controller's state.
#[derive(Debug, Clone)]
pub struct Controller {
    gait: Gait,
    /// Target speed relative to the surface, m/s.
    speed: f64,
    /// Where the COM is held on a treadmill (surface-frame x of the deck centre), m.
    hold_x: Option<f64>,
    mode: [LegMode; 2],
    /// Time of the last strike (start of the current swing), s.
    last_strike: f64,
    /// In double support (`states.push_off_s` > 0): the trailing leg, which pushes off until it
    /// lifts into the swing.
    push_off_leg: Option<usize>,
    /// ∫(v_d − v) dt of the integral speed regulation, m; and the time it was last updated, s.
    speed_integral: f64,
    last_time: Option<f64>,
    /// Knee and ankle damping left to the engine's implicit joint dampers.
    implicit_damping: bool,
    /// The factor on the states' times and the curves' time axes at this speed
    /// (`[states.by_speed]`, else 1).
    time_scale: f64,
    /// Added to every swing state's swing-hip target at this speed, rad.
    swing_hip_offset: f64,
    /// The swing thigh's world angle at its lift-off, rad, where `states.swing_hip_ramp_s`
    /// starts the swing hip's target; `None` before the first lift-off.
    lift_off_thigh: Option<f64>,
}

impl Controller {
    /// A controller for `gait` at `speed` (m/s relative to the surface). `hold_x` (world x, m)
    /// enables the treadmill position hold. Set the start with [`Controller::set_phase`].
    pub fn new(gait: &Gait, speed: f64, hold_x: Option<f64>) -> Controller {
        let mut controller = Controller {
            time_scale: 1.0,
            swing_hip_offset: 0.0,
            gait: gait.clone(),
            speed,
            hold_x,
            mode: [LegMode::Stance, LegMode::Stance],
            last_strike: 0.0,
            push_off_leg: None,
            speed_integral: 0.0,
            last_time: None,
            implicit_damping: false,
            lift_off_thigh: None,
        };
        controller.retarget(gait, speed);
        controller
    }

    /// From now on, walk `gait` at `speed` (m/s relative to the surface): its targets, gains
    /// and speed tables; the state machine, the speed integral and the position hold go on.
    /// A walk's start ramps the speed with it ([`crate::gait::Start`]).
    pub fn retarget(&mut self, gait: &Gait, speed: f64) {
        (self.time_scale, self.swing_hip_offset) = gait
            .states
            .by_speed
            .as_ref()
            .map_or((1.0, 0.0), |b| b.at(speed));
        self.gait = gait.clone();
        self.speed = speed;
    }

    /// From now on (`true`), leave the −kd·θ̇ of the knee PDs and the swing ankle's PD to the
    /// engine: the torques omit it and [`JointTorques::damping`] gives the dampers. A free foot
    /// is the segment whose explicit damper a long step destabilises (2·I/kd ≈ 0.9 ms at
    /// kd = 30 N·m·s/rad). Where the PD saturates its torque limit, the torque is the limit and
    /// no damper is asked for, as with explicit damping. The stance ankle (the gait is sensitive
    /// to its damping: with an implicit damper the default gait falls within 5 s) and the hips
    /// (damped on world-frame rates) keep their damping in the torques.
    pub fn set_implicit_damping(&mut self, implicit: bool) {
        self.implicit_damping = implicit;
    }

    /// A knee or ankle PD on (θd, θ̇d), τ = kp (θd − θ) + kd (θ̇d − θ̇) clamped at ±`max`:
    /// (explicit torque, engine damper). With implicit damping and the PD inside its limit, the
    /// −kd θ̇ is the damper's.
    /// `damper`: whether the engine may damp this joint.
    fn joint_pd(
        &self,
        gains: Pd,
        target: [f64; 2],
        angle: f64,
        rate: f64,
        max: f64,
        damper: bool,
    ) -> (f64, f64) {
        let spring = gains.kp * (target[0] - angle) + gains.kd * target[1];
        let tau = spring - gains.kd * rate;
        if self.implicit_damping && damper && tau.abs() < max {
            (spring.clamp(-max, max), gains.kd)
        } else {
            (tau.clamp(-max, max), 0.0)
        }
    }

    /// A leg's knee and ankle PDs into `out`: `gains` and `targets` (each [angle rad, rate
    /// rad/s], joint signs) for [knee, ankle]. The knee's damping may go to the engine; the
    /// ankle's only when `ankle_damper` (its foot is up).
    fn knee_and_ankle(
        &self,
        out: &mut JointTorques,
        leg: usize,
        l: &LegState,
        gains: [Pd; 2],
        targets: [[f64; 2]; 2],
        ankle_damper: bool,
    ) {
        let lim = &self.gait.torque_limits;
        (out.legs[leg][1], out.damping[leg][1]) = self.joint_pd(
            gains[0],
            targets[0],
            l.knee,
            l.knee_rate,
            lim.knee_n_m,
            true,
        );
        (out.legs[leg][2], out.damping[leg][2]) = self.joint_pd(
            gains[1],
            targets[1],
            l.ankle,
            l.ankle_rate,
            lim.ankle_n_m,
            ankle_damper,
        );
    }

    /// `states.min_swing_s` of the gait this controller walks, s.
    pub fn min_swing_s(&self) -> f64 {
        self.gait.states.min_swing_s
    }

    /// Mode of a leg.
    pub fn mode(&self, leg: usize) -> LegMode {
        self.mode[leg]
    }

    /// Puts `leg` in `mode` and the other leg in the opposite mode, as if `leg` had struck at
    /// `time` (initial conditions).
    pub fn set_phase(&mut self, leg: usize, time: f64, mode: LegMode) {
        self.mode[leg] = mode;
        // One leg swings at a time: the other takes the opposite mode.
        self.mode[1 - leg] = match mode {
            LegMode::Stance => LegMode::Swing,
            LegMode::Swing => LegMode::Stance,
        };
        self.last_strike = time;
        self.push_off_leg = None;
        self.lift_off_thigh = None;
    }

    /// The trailing leg while it pushes off in double support.
    pub fn push_off_leg(&self) -> Option<usize> {
        self.push_off_leg
    }

    /// Time since the swing leg lifted off: since the last strike, less the double support.
    fn swing_time(&self, time: f64) -> f64 {
        time - self.last_strike - self.push_off_s()
    }

    /// The double support at this speed, s.
    fn push_off_s(&self) -> f64 {
        self.gait.states.push_off_s.max(0.0) * self.time_scale
    }

    /// Whether the swing leg is in SIMBICON's late (foot-placement) state.
    fn late(&self, time: f64) -> bool {
        self.swing_time(time) >= self.gait.states.early_s * self.time_scale
    }

    /// Updates the state machine and returns the accepted heel strike, if any. SIMBICON
    /// transitions: the swing foot's touchdown (after `min_swing_s`) swaps the legs.
    pub fn update(&mut self, s: &BodyState) -> Option<Strike> {
        let st = &self.gait.states;
        let dt = self.last_time.map_or(0.0, |t| s.time - t);
        self.last_time = Some(s.time);
        if st.lean_integral_gain != 0.0 {
            // Anti-windup: the integral alone never asks for more than the largest lean change.
            let bound = st.max_lean_change_deg.to_radians() / st.lean_integral_gain.abs();
            self.speed_integral = (self.speed_integral + (self.desired_speed(s) - s.com_vx) * dt)
                .clamp(-bound, bound);
        }
        if let Some(trail) = self.push_off_leg {
            // End of double support: the trailing leg lifts into the early swing.
            if s.time - self.last_strike >= self.push_off_s() {
                self.push_off_leg = None;
                self.lift_off(trail, s);
            }
            return None;
        }
        let swing = LEGS.into_iter().find(|&l| self.mode[l] == LegMode::Swing)?;
        if s.legs[swing].touchdown && self.swing_time(s.time) >= st.min_swing_s {
            self.mode[swing] = LegMode::Stance;
            if self.push_off_s() > 0.0 {
                // Double support: the trailing leg stays down (in stance) and pushes off.
                self.push_off_leg = Some(1 - swing);
            } else {
                self.lift_off(1 - swing, s);
            }
            self.last_strike = s.time;
            return Some(Strike {
                leg: swing,
                time: s.time,
            });
        }
        None
    }

    /// `leg` lifts into the swing; its thigh's world angle starts the swing hip's ramp.
    fn lift_off(&mut self, leg: usize, s: &BodyState) {
        self.mode[leg] = LegMode::Swing;
        self.lift_off_thigh = Some(s.legs[leg].thigh_angle);
    }

    /// Forward trunk lean target (rad, positive forward) with the speed regulation.
    fn lean(&self, s: &BodyState) -> f64 {
        let base = self.gait.trunk_lean_deg.to_radians();
        let st = &self.gait.states;
        let max = st.max_lean_change_deg.to_radians();
        base + (st.lean_gain * (self.desired_speed(s) - s.com_vx)
            + st.lean_integral_gain * self.speed_integral)
            .clamp(-max, max)
    }

    /// Joint torques for the current state (call [`Controller::update`] first). SIMBICON
    /// torques: constant targets per state, swing hip in the world frame with balance feedback,
    /// torso through the stance hip.
    pub fn torques(&self, s: &BodyState) -> JointTorques {
        let g = &self.gait;
        let lim = &g.torque_limits;
        let targets = self.targets(s);
        let trunk_target = -self.lean(s);
        let torso =
            g.gains.torso.kp * (trunk_target - s.trunk_angle) - g.gains.torso.kd * s.trunk_rate;
        let swing = match self.push_off_leg {
            Some(trail) => trail,
            None if self.mode[0] == LegMode::Swing => 0,
            None => 1,
        };
        let stance = 1 - swing;
        let mut out = JointTorques::default();
        // The stance (front) leg's knee and ankle follow the stance curves, in single and double
        // support alike.
        self.knee_and_ankle(
            &mut out,
            stance,
            &s.legs[stance],
            g.gains.stance_knee_ankle(),
            [
                [-targets.stance_knee_deg.to_radians(), 0.0],
                [targets.stance_ankle_deg.to_radians(), 0.0],
            ],
            false,
        );
        let other_hip = match (self.push_off_leg, g.states.push_off.as_ref()) {
            (Some(trail), Some(po)) => self.push_off(&mut out, &s.legs[trail], trail, po, torso),
            _ => self.swing(&mut out, s, swing, &targets),
        };
        out.legs[stance][0] = (-torso - other_hip).clamp(-lim.hip_n_m, lim.hip_n_m);
        out
    }

    /// The targets of this instant: the state's, with the stance curves on the clock of the
    /// last strike (the stance leg's heel strike) and the swing curves on the swing's clock
    /// (the same without double support), degrees.
    fn targets(&self, s: &BodyState) -> Targets {
        let st = &self.gait.states;
        // On the curves' and states' own clock: real time ÷ the speed's time scale.
        let since = (s.time - self.last_strike) / self.time_scale;
        // The swing states run from the lift-off (the strike, without double support).
        let swing_since = self.swing_time(s.time) / self.time_scale;
        let state = match st.terminal {
            Some(terminal) if swing_since >= st.early_s + st.late_s => terminal,
            _ if self.late(s.time) => st.late,
            _ => st.early,
        };
        let curves = st.curves.as_ref();
        let (stance_knee_deg, stance_ankle_deg) = match curves {
            Some(c) => (
                sample(&c.stance_knee_deg, since),
                sample(&c.stance_ankle_deg, since),
            ),
            None => (state.stance_knee_deg, state.stance_ankle_deg),
        };
        let swing_ankle_deg = match curves.and_then(|c| c.swing_ankle_deg.as_ref()) {
            Some(c) => sample(c, swing_since),
            None => state.swing_ankle_deg,
        };
        let swing_knee_deg = match curves.and_then(|c| c.swing_knee_deg.as_ref()) {
            Some(c) => sample(c, swing_since),
            None => state.swing_knee_deg,
        };
        Targets {
            state,
            stance_knee_deg,
            stance_ankle_deg,
            swing_knee_deg,
            swing_ankle_deg,
        }
    }

    /// Double support: the trailing leg `trail` pushes off (its hip in the world frame, minus a
    /// share of the torso torque); returns its hip torque, N·m, which the stance hip balances.
    fn push_off(
        &self,
        out: &mut JointTorques,
        tl: &LegState,
        trail: usize,
        po: &PushOffTargets,
        torso: f64,
    ) -> f64 {
        let g = &self.gait;
        let lim = &g.torque_limits;
        let hip_gains = Pd {
            kp: po.hip_gain_scale * g.gains.swing_hip.kp,
            kd: po.hip_gain_scale * g.gains.swing_hip.kd,
        };
        let trail_hip = (clamped_pd(
            hip_gains,
            po.hip_deg.to_radians(),
            tl.thigh_angle,
            tl.thigh_rate,
            lim.hip_n_m,
        ) - po.torso_share * torso)
            .clamp(-lim.hip_n_m, lim.hip_n_m);
        out.legs[trail][0] = trail_hip;
        // The trailing foot is down: its ankle damping stays in the torque, as the stance
        // ankle's does.
        self.knee_and_ankle(
            out,
            trail,
            tl,
            [g.gains.knee, g.gains.ankle],
            [
                [-po.knee_deg.to_radians(), 0.0],
                [po.ankle_deg.to_radians(), 0.0],
            ],
            false,
        );
        trail_hip
    }

    /// Single support: the swing hip places the foot (world-frame thigh target with SIMBICON's
    /// balance feedback and the speed regulation), the swing knee and ankle track their
    /// targets; returns the swing hip torque, N·m, which the stance hip balances.
    fn swing(&self, out: &mut JointTorques, s: &BodyState, swing: usize, t: &Targets) -> f64 {
        let g = &self.gait;
        let st = &g.states;
        let stance = 1 - swing;
        let v_d = self.desired_speed(s);
        let d = s.com_x - s.legs[stance].ankle_x;
        let sw = &s.legs[swing];
        let hip_t = t.state.swing_hip_deg.to_radians()
            + self.swing_hip_offset
            + t.state.c_d * d
            + t.state.c_v * s.com_vx
            + st.speed_gain * (s.com_vx - v_d);
        let hip_t = match self.lift_off_thigh {
            Some(lift_off) if st.swing_hip_ramp_s > 0.0 => {
                // The ramp on the states' clock. Kept in this form, to the last bit the
                // arithmetic of the search that first tuned it (gaits/tune/swing_ramp.toml).
                let ramp_s = st.swing_hip_ramp_s * self.time_scale;
                let share = (self.swing_time(s.time) / ramp_s).clamp(0.0, 1.0);
                lift_off + share * (hip_t - lift_off)
            }
            _ => hip_t,
        };
        let swing_hip = clamped_pd(
            g.gains.swing_hip,
            hip_t,
            sw.thigh_angle,
            sw.thigh_rate,
            g.torque_limits.hip_n_m,
        );
        out.legs[swing][0] = swing_hip;
        self.knee_and_ankle(
            out,
            swing,
            sw,
            g.gains.swing_knee_ankle(),
            [
                [-t.swing_knee_deg.to_radians(), 0.0],
                [t.swing_ankle_deg.to_radians(), 0.0],
            ],
            true,
        );
        swing_hip
    }

    /// Desired COM speed relative to the surface, with the treadmill position hold, m/s.
    fn desired_speed(&self, s: &BodyState) -> f64 {
        let b = &self.gait.balance;
        match self.hold_x {
            Some(x0) => {
                let correction = (b.position_gain_per_s * (x0 - s.com_x)).clamp(
                    -b.max_position_correction_m_per_s,
                    b.max_position_correction_m_per_s,
                );
                self.speed + correction
            }
            None => self.speed,
        }
    }
}

/// The knee and ankle targets of one instant and the state they come from, clinical degrees.
struct Targets {
    state: StateTargets,
    stance_knee_deg: f64,
    stance_ankle_deg: f64,
    swing_knee_deg: f64,
    swing_ankle_deg: f64,
}

/// τ = kp (θd − θ) − kd θ̇, clamped at ±`max`, N·m.
fn clamped_pd(gains: Pd, target: f64, angle: f64, rate: f64, max: f64) -> f64 {
    (gains.kp * (target - angle) - gains.kd * rate).clamp(-max, max)
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::path::Path;

    /// A mid-swing state of the right leg swinging, left in stance, rates on every joint.
    fn state(time: f64) -> BodyState {
        let leg = |hip: f64, knee: f64, ankle: f64, rate: f64| LegState {
            hip,
            hip_rate: rate,
            knee,
            knee_rate: -1.5 * rate,
            ankle,
            ankle_rate: 2.0 * rate,
            thigh_angle: hip - 0.05,
            thigh_rate: 0.8 * rate,
            ankle_x: 0.0,
            load_n: 0.0,
            touchdown: false,
        };
        BodyState {
            time,
            trunk_angle: -0.05,
            trunk_rate: 0.1,
            com_x: 0.1,
            com_vx: 1.2,
            legs: [leg(0.3, -0.6, 0.1, 1.0), leg(-0.1, -0.1, 0.15, -0.7)],
        }
    }

    /// Implicit damping moves −kd·θ̇ of the knees and the swing ankle out of the torque and into
    /// the damper, and changes nothing else; a saturated PD keeps its limit and gets no damper.
    #[test]
    fn implicit_damping_moves_the_damping_term_only() {
        for file in ["gaits/walk.toml", "gaits/walk_double_support.toml"] {
            let gait = Gait::load(Path::new(file)).expect("gait");
            let mut c = Controller::new(&gait, 1.2, None);
            c.mode = [LegMode::Swing, LegMode::Stance];
            let s = state(0.2);
            let explicit = c.torques(&s);
            c.set_implicit_damping(true);
            let implicit = c.torques(&s);
            assert_eq!(explicit.damping, [[0.0; 3]; 2]);
            let lim = [
                gait.torque_limits.hip_n_m,
                gait.torque_limits.knee_n_m,
                gait.torque_limits.ankle_n_m,
            ];
            let mut damped = 0;
            for leg in LEGS {
                let l = &s.legs[leg];
                let rates = [l.hip_rate, l.knee_rate, l.ankle_rate];
                for j in 0..3 {
                    let d = implicit.damping[leg][j];
                    let may = j == 1 || (j == 2 && c.mode[leg] == LegMode::Swing);
                    if d > 0.0 {
                        damped += 1;
                        assert!(may, "{file}: damper on leg {leg} joint {j}");
                        let total = implicit.legs[leg][j] - d * rates[j];
                        assert!(
                            (total - explicit.legs[leg][j]).abs() < 1e-9,
                            "{file} leg {leg} joint {j}: {total} vs {}",
                            explicit.legs[leg][j]
                        );
                    } else {
                        assert_eq!(implicit.legs[leg][j], explicit.legs[leg][j]);
                        if may {
                            assert_eq!(
                                explicit.legs[leg][j].abs(),
                                lim[j],
                                "unsaturated, undamped"
                            );
                        }
                    }
                }
            }
            assert!(damped >= 2, "{file}: {damped} dampers");
        }
    }

    use crate::gait::params::PushOffTargets;

    /// The default gait without its push-off phase (the push-off tests add their own) and its
    /// speed tables (they have their own test), so that times and targets read as written.
    fn default_gait() -> Gait {
        let mut gait = Gait::load(Path::new("gaits/walk.toml")).expect("the default gait loads");
        gait.states.by_speed = None;
        gait.states.push_off_s = 0.0;
        gait.states.push_off = None;
        gait
    }

    /// A controller for `gait` at 1.2 m/s on the ground, the right leg in stance from 0 s.
    fn started(gait: &Gait) -> Controller {
        let mut c = Controller::new(gait, 1.2, None);
        c.set_phase(0, 0.0, LegMode::Stance);
        c
    }

    fn with_push_off(mut gait: Gait, push_off_s: f64) -> Gait {
        let st = &mut gait.states;
        st.push_off_s = push_off_s;
        st.push_off = Some(PushOffTargets {
            hip_deg: 10.0,
            knee_deg: 35.0,
            ankle_deg: -20.0,
            hip_gain_scale: 0.5,
            torso_share: 0.0,
        });
        gait
    }

    /// A synthetic body: smoothly varying angles and rates, the given legs loaded.
    fn body(time: f64, down: [bool; 2]) -> BodyState {
        let leg = |phase: f64, down: bool| LegState {
            hip: 0.3 * (5.0 * time + phase).sin(),
            hip_rate: 1.5 * (5.0 * time + phase).cos(),
            knee: -0.4 * (3.0 * time + phase).sin().abs(),
            knee_rate: 0.7 * (3.0 * time + phase).cos(),
            ankle: 0.2 * (4.0 * time + phase).sin(),
            ankle_rate: 0.8 * (4.0 * time + phase).cos(),
            thigh_angle: 0.35 * (5.0 * time + phase).sin(),
            thigh_rate: 1.75 * (5.0 * time + phase).cos(),
            ankle_x: 1.2 * time + 0.1 * phase,
            load_n: if down { 400.0 } else { 0.0 },
            touchdown: down,
        };
        BodyState {
            time,
            trunk_angle: -0.05 + 0.02 * (7.0 * time).sin(),
            trunk_rate: 0.14 * (7.0 * time).cos(),
            com_x: 1.2 * time + 0.05,
            com_vx: 1.2 + 0.1 * (6.0 * time).sin(),
            legs: [leg(0.0, down[0]), leg(std::f64::consts::PI, down[1])],
        }
    }

    /// Runs both controllers over the same synthetic states, `steps` of 1 ms, the swing leg
    /// (of `a`) touching down in the last 50 ms of every `period_s`; `each` sees the time, both
    /// strikes, both torques and `a`.
    fn side_by_side(
        a: &mut Controller,
        b: &mut Controller,
        steps: usize,
        period_s: f64,
        mut each: impl FnMut(f64, [Option<Strike>; 2], [JointTorques; 2], &Controller),
    ) {
        for i in 0..steps {
            let time = i as f64 * 1e-3;
            let swing = LEGS.into_iter().find(|&l| a.mode(l) == LegMode::Swing);
            let mut down = [true, true];
            if let Some(l) = swing {
                down[l] = (time % period_s) > period_s - 0.05;
            }
            let s = body(time, down);
            let strikes = [a.update(&s), b.update(&s)];
            each(time, strikes, [a.torques(&s), b.torques(&s)], a);
        }
    }

    /// Runs both controllers over the same states (a touchdown every 0.45 s) and checks that
    /// every strike and torque agrees, bit for bit.
    fn agree(a: &mut Controller, b: &mut Controller) {
        side_by_side(a, b, 2000, 0.45, |time, [sa, sb], [ta, tb], a| {
            assert_eq!(sa, sb, "strike at {time} s");
            assert_eq!(ta, tb, "torques at {time} s");
            assert_eq!(a.push_off_leg(), None);
        });
    }

    #[test]
    fn without_push_off_the_torques_are_those_of_the_gait_without_the_field() {
        let gait = default_gait();
        assert_eq!(gait.states.push_off_s, 0.0);
        assert!(gait.states.push_off.is_none());
        // A push-off table with push_off_s = 0 is inactive.
        let zero = with_push_off(gait.clone(), 0.0);
        let (mut a, mut b) = (started(&gait), started(&zero));
        agree(&mut a, &mut b);
    }

    #[test]
    fn in_double_support_the_trailing_leg_gets_the_push_off_targets() {
        let gait = with_push_off(default_gait(), 0.1);
        let st = gait.states.clone();
        let po = st.push_off.unwrap();
        let mut c = started(&gait);
        assert_eq!((c.mode(0), c.mode(1)), (LegMode::Stance, LegMode::Swing));
        // The left foot strikes at 0.3 s: the right leg stays down and pushes off.
        let strike = c.update(&body(0.3, [true, true])).expect("a strike");
        assert_eq!((strike.leg, strike.time), (1, 0.3));
        assert_eq!(c.push_off_leg(), Some(0));
        assert_eq!((c.mode(0), c.mode(1)), (LegMode::Stance, LegMode::Stance));
        let s = body(0.35, [true, true]);
        assert_eq!(c.update(&s), None);
        let out = c.torques(&s);
        let (g, lim, r) = (&gait.gains, &gait.torque_limits, &s.legs[0]);
        let knee = (g.knee.kp * (-po.knee_deg.to_radians() - r.knee) - g.knee.kd * r.knee_rate)
            .clamp(-lim.knee_n_m, lim.knee_n_m);
        let ankle = (g.ankle.kp * (po.ankle_deg.to_radians() - r.ankle)
            - g.ankle.kd * r.ankle_rate)
            .clamp(-lim.ankle_n_m, lim.ankle_n_m);
        let hip = (po.hip_gain_scale
            * (g.swing_hip.kp * (po.hip_deg.to_radians() - r.thigh_angle)
                - g.swing_hip.kd * r.thigh_rate))
            .clamp(-lim.hip_n_m, lim.hip_n_m);
        let close = |a: f64, b: f64| (a - b).abs() <= 1e-9 * (1.0 + b.abs());
        assert!(
            out.legs[0]
                .iter()
                .zip([hip, knee, ankle])
                .all(|(&a, b)| close(a, b)),
            "{:?} vs {:?}",
            out.legs[0],
            [hip, knee, ankle]
        );
        // The front (left) leg: stance curves at 0.05 s since its strike; its hip holds the torso.
        let curves = st.curves.as_ref().unwrap();
        let l = &s.legs[1];
        let front_knee = (g.knee.kp
            * (-sample(&curves.stance_knee_deg, 0.05).to_radians() - l.knee)
            - g.knee.kd * l.knee_rate)
            .clamp(-lim.knee_n_m, lim.knee_n_m);
        assert!(close(out.legs[1][1], front_knee));
        let torso = g.torso.kp * (-c.lean(&s) - s.trunk_angle) - g.torso.kd * s.trunk_rate;
        assert_eq!(
            out.legs[1][0],
            (-torso - hip).clamp(-lim.hip_n_m, lim.hip_n_m)
        );
        // After push_off_s the right leg lifts into the early swing; the swing clock starts then.
        assert_eq!(c.update(&body(0.4, [true, true])), None);
        assert_eq!((c.mode(0), c.mode(1)), (LegMode::Swing, LegMode::Stance));
        assert_eq!(c.push_off_leg(), None);
        assert!(!c.late(0.4 + st.early_s - 1e-3) && c.late(0.4 + st.early_s + 1e-3));
        // A right contact before min_swing_s after the lift-off is no strike; after it, it is.
        assert_eq!(
            c.update(&body(0.4 + st.min_swing_s - 1e-3, [true, true])),
            None
        );
        let strike = c.update(&body(0.4 + st.min_swing_s + 1e-3, [true, true]));
        assert_eq!(strike.map(|s| s.leg), Some(0));
        assert_eq!(c.push_off_leg(), Some(1));
    }

    /// With `[states.curves] swing_knee_deg`, the swing knee tracks the curve in every state
    /// instead of the states' own targets.
    #[test]
    fn a_swing_knee_curve_replaces_the_states_targets() {
        let mut gait = Gait::load(Path::new("gaits/walk.toml")).expect("gait");
        let curves = gait.states.curves.as_mut().unwrap();
        curves.swing_knee_deg = Some(vec![[0.0, 40.0], [1.0, 40.0]]);
        let mut c = started(&gait);
        let (g, lim) = (&gait.gains.knee, gait.torque_limits.knee_n_m);
        let mut checked = 0;
        for i in 0..600 {
            let time = i as f64 * 1e-3;
            let mut s = BodyState {
                time,
                com_vx: 1.2,
                ..Default::default()
            };
            for (leg, l) in s.legs.iter_mut().enumerate() {
                l.knee = -0.3 - 0.1 * leg as f64;
                l.knee_rate = 0.5;
                l.touchdown = true;
                l.load_n = 400.0;
            }
            c.update(&s);
            let t = c.torques(&s);
            for leg in LEGS.into_iter().filter(|&l| c.mode(l) == LegMode::Swing) {
                let l = &s.legs[leg];
                let want =
                    (g.kp * (-40f64.to_radians() - l.knee) - g.kd * l.knee_rate).clamp(-lim, lim);
                assert_eq!(t.legs[leg][1], want, "swing knee at {time} s");
                checked += 1;
            }
        }
        assert!(checked > 100, "{checked} swing steps");
    }

    /// A speed's time scale k is the gait with every state time and curve time multiplied by
    /// k: two gaits, one with `[states.by_speed]`, one rewritten by hand, give the same strikes
    /// and torques over the same states; the swing-hip offset moves only the swing hip.
    #[test]
    fn a_speeds_time_scale_is_the_gait_with_its_times_stretched() {
        use crate::gait::params::BySpeed;
        let k = 1.25;
        let base = with_push_off(default_gait(), 0.08);
        let mut tabled = base.clone();
        tabled.states.by_speed = Some(BySpeed {
            time_scale: Some(vec![[0.8, 1.4], [1.6, 1.1]]),
            swing_hip_offset_deg: None,
            fields: vec![],
        });
        // 1.4 at 0.8 m/s to 1.1 at 1.6 m/s: 1.25 at 1.2 m/s.
        assert!((tabled.states.by_speed.as_ref().unwrap().at(1.2).0 - k).abs() < 1e-12);
        let mut stretched = base.clone();
        let st = &mut stretched.states;
        st.early_s *= k;
        st.late_s *= k;
        st.push_off_s *= k;
        st.swing_hip_ramp_s *= k;
        let c = st.curves.as_mut().unwrap();
        let swing_curves = [c.swing_knee_deg.as_mut(), c.swing_ankle_deg.as_mut()];
        let stance_curves = [Some(&mut c.stance_knee_deg), Some(&mut c.stance_ankle_deg)];
        for curve in stance_curves.into_iter().chain(swing_curves).flatten() {
            for p in curve.iter_mut() {
                p[0] *= k;
            }
        }
        let (mut a, mut b) = (started(&tabled), started(&stretched));
        let mut strikes = 0;
        side_by_side(&mut a, &mut b, 3000, 0.55, |time, [sa, sb], [ta, tb], _| {
            assert_eq!(sa, sb, "strike at {time} s");
            strikes += sa.is_some() as usize;
            for leg in LEGS {
                for j in 0..3 {
                    let (x, y) = (ta.legs[leg][j], tb.legs[leg][j]);
                    assert!(
                        (x - y).abs() <= 1e-9 * (1.0 + y.abs()),
                        "{time} s: {x} vs {y}"
                    );
                }
            }
        });
        assert!(strikes >= 4, "{strikes} strikes");
        // An offset of 5° changes the swing hip's target by 5°: its torque by kp × 5° unless
        // clamped, and nothing at the knees and ankles.
        let mut offset = base.clone();
        offset.states.by_speed = Some(BySpeed {
            time_scale: None,
            swing_hip_offset_deg: Some(vec![[1.2, 5.0]]),
            fields: vec![],
        });
        let (mut a, mut b) = (started(&base), started(&offset));
        let s = body(0.2, [true, false]);
        a.update(&s);
        b.update(&s);
        let (ta, tb) = (a.torques(&s), b.torques(&s));
        let swing = LEGS
            .into_iter()
            .find(|&l| a.mode(l) == LegMode::Swing)
            .unwrap();
        let kp = base.gains.swing_hip.kp;
        let want = ta.legs[swing][0] + kp * 5f64.to_radians();
        let lim = base.torque_limits.hip_n_m;
        assert!((tb.legs[swing][0] - want.clamp(-lim, lim)).abs() < 1e-9);
        assert_eq!(ta.legs[swing][1..], tb.legs[swing][1..]);
        assert_eq!(ta.legs[1 - swing][1..], tb.legs[1 - swing][1..]);
    }

    /// `states.swing_hip_ramp_s`: the swing hip's target starts at the thigh's angle at the
    /// lift-off and reaches the state's after the ramp, on the states' clock (with and without
    /// a double support and a time scale); the stance hip takes the difference back (it
    /// balances the swing hip), and nothing else changes. The walk's first swing, with no
    /// lift-off seen, steps.
    #[test]
    fn a_swing_hip_ramp_starts_at_the_lift_off_thigh_and_ends_at_the_states_target() {
        use crate::gait::params::BySpeed;
        // The default gait without its own ramp, as the reference.
        let mut unramped = default_gait();
        unramped.states.swing_hip_ramp_s = 0.0;
        let mut stretched = with_push_off(unramped.clone(), 0.05);
        stretched.states.by_speed = Some(BySpeed {
            time_scale: Some(vec![[1.2, 1.25]]),
            swing_hip_offset_deg: None,
            fields: vec![],
        });
        for (base, k, push_off_s) in [(unramped, 1.0, 0.0), (stretched, 1.25, 0.05)] {
            let ramp_s = 0.1;
            let mut ramped = base.clone();
            ramped.states.swing_hip_ramp_s = ramp_s;
            let (mut a, mut b) = (started(&base), started(&ramped));
            let s = body(0.05, [true, false]);
            a.update(&s);
            b.update(&s);
            assert_eq!(a.torques(&s), b.torques(&s), "the first swing steps");
            // The left foot touches down: a strike; the right leg lifts off, at once or after
            // its push-off, and no torque differs before.
            let strike = body(0.3, [true, true]);
            assert!(a.update(&strike).is_some() && b.update(&strike).is_some());
            let mut lift_off = (b.mode(0) == LegMode::Swing).then_some(strike.legs[0].thigh_angle);
            let mut time = 0.3;
            while lift_off.is_none() {
                time += 1e-3;
                let s = body(time, [false, true]);
                a.update(&s);
                b.update(&s);
                lift_off = (b.mode(0) == LegMode::Swing).then_some(s.legs[0].thigh_angle);
                if lift_off.is_none() {
                    assert_eq!(a.torques(&s), b.torques(&s), "{time} s: in the push-off");
                }
            }
            let lift_off = lift_off.unwrap();
            let lift_off_s = 0.3 + push_off_s * k;
            let g = base.gains.swing_hip;
            let lim = base.torque_limits.hip_n_m;
            for after in [0.0, 0.04, 0.1, 0.2] {
                let share = (after / ramp_s).min(1.0);
                let s = body(lift_off_s + after * k, [false, true]);
                a.update(&s);
                b.update(&s);
                let (ta, tb) = (a.torques(&s), b.torques(&s));
                let r = &s.legs[0];
                // The state's target, from the unramped PD (inside its limit here).
                assert!(ta.legs[0][0].abs() < lim);
                let target = r.thigh_angle + (ta.legs[0][0] + g.kd * r.thigh_rate) / g.kp;
                let ramp_target = lift_off + share * (target - lift_off);
                let want = clamped_pd(g, ramp_target, r.thigh_angle, r.thigh_rate, lim);
                assert!(
                    (tb.legs[0][0] - want).abs() < 1e-9,
                    "k {k}, {after} s: {tb:?} vs {want}"
                );
                let moved = tb.legs[0][0] - ta.legs[0][0];
                assert!((tb.legs[1][0] - (ta.legs[1][0] - moved)).abs() < 1e-9);
                assert_eq!(ta.legs[0][1..], tb.legs[0][1..]);
                assert_eq!(ta.legs[1][1..], tb.legs[1][1..]);
                if share == 1.0 {
                    assert!(moved.abs() < 1e-9, "k {k}, {after} s: the ramp is over");
                } else {
                    assert!(moved.abs() > 1.0, "k {k}, {after} s: {moved} N·m");
                }
            }
        }
    }
}
