//! The belt drive of an inertial belt: a PI speed servo acting on the belt body as an external
//! force, evaluated once per step from the belt velocity at the step's start, and its parameters.

/// The belt speed servo of a `belt_inertial` surface: a PI drive on the belt velocity,
/// F = c·(v_set − v) + k·∫(v_set − v) dt, with c = 2ζω·m_B and k = ω²·m_B (a critically damped
/// speed loop for ζ = 1). It is evaluated once per step from the state at the step's start and
/// applied as a constant force over the step: its impulse over a step is at most
/// c·|v_set − v|·dt, which vanishes with dt, so it cannot act impulsively.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DriveSettings {
    /// Natural frequency of the speed loop, Hz.
    pub bandwidth_hz: f64,
    /// Damping ratio of the speed loop.
    pub damping_ratio: f64,
}

impl Default for DriveSettings {
    /// 2 Hz, critically damped: a belt speed dip recovers in roughly 0.1–0.2 s, within a stance.
    fn default() -> Self {
        DriveSettings {
            bandwidth_hz: 2.0,
            damping_ratio: 1.0,
        }
    }
}

/// A PI belt speed servo.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BeltDrive {
    /// Set belt velocity along x, m/s.
    pub set_speed_m_per_s: f64,
    /// Proportional gain c = 2ζω·m_B, N·s/m.
    pub gain_n_s_per_m: f64,
    /// Integral gain k = ω²·m_B, N/m.
    pub integral_gain_n_per_m: f64,
    /// ∫(v_set − v) dt so far, m.
    pub integral_m: f64,
}

impl BeltDrive {
    /// The drive of a belt of `mass_kg` held at `set_speed_m_per_s`.
    pub fn new(settings: DriveSettings, mass_kg: f64, set_speed_m_per_s: f64) -> BeltDrive {
        let omega = std::f64::consts::TAU * settings.bandwidth_hz;
        BeltDrive {
            set_speed_m_per_s,
            gain_n_s_per_m: 2.0 * settings.damping_ratio * omega * mass_kg,
            integral_gain_n_per_m: omega * omega * mass_kg,
            integral_m: 0.0,
        }
    }

    /// Drive force for the coming step (N, along x) from the belt velocity at its start, and
    /// advances the integral by `dt_s`.
    pub fn force(&mut self, belt_speed_m_per_s: f64, dt_s: f64) -> f64 {
        let error = self.set_speed_m_per_s - belt_speed_m_per_s;
        let force = self.gain_n_s_per_m * error + self.integral_gain_n_per_m * self.integral_m;
        self.integral_m += error * dt_s;
        force
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn no_force_at_set_speed_and_restoring_below_it() {
        let mut drive = BeltDrive::new(DriveSettings::default(), 20.0, -1.2);
        assert_eq!(drive.force(-1.2, 1e-3), 0.0);
        // Belt slowed (less negative): the drive pushes it back towards −x.
        assert!(drive.force(-1.1, 1e-3) < 0.0);
    }
}
