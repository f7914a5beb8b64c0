//! Closed-form parameter studies: the data behind the speed and belt-mass figures, computed from
//! the paper's model alone (no engine).
//!
//! - [`speed`]: impulse at every site against belt (walking) speed, ground vs treadmill (Fig 8);
//! - [`belt_mass`]: support knee and ankle impulse, treadmill ÷ ground, against belt mass, with the
//!   driven belt as the limit (the figure the paper lacks);
//! - [`support`]: treadmill ÷ ground at every site under the pinned laws and `unilateral` (with
//!   and without the body's weight on the support ball).

pub mod belt_mass;
pub mod speed;
pub mod support;

pub use belt_mass::{BeltMassStudy, JointRatio, belt_mass_study, joint_impulse, log_spaced};
pub use speed::{SITES, SpeedSweep, at_speed, speed_sweep};
