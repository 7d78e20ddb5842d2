//! One row of a run's time series (contract section 7, the columns that exist so far).

/// Outputs at one sample time, SI units, radians.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Sample {
    /// Time (s).
    pub t: f64,
    /// Joint angles theta1, theta2 (rad).
    pub theta: [f64; 2],
    /// Joint rates (rad/s).
    pub dtheta: [f64; 2],
    /// Tip deflections w1(l1), w2(l2) (m).
    pub w_tip: [f64; 2],
    /// Tip twists eta1(l1), eta2(l2) (rad).
    pub eta_tip: [f64; 2],
    /// End-effector (payload CG) position (m).
    pub ee: [f64; 3],
    /// Distance of the end-effector from where the rigid arm would put it (m).
    pub ee_dev: f64,
    /// Joint torques (N m).
    pub tau: [f64; 2],
    /// Total energy T + V (J).
    pub energy: f64,
}

impl Sample {
    /// Column names, in the order of [`Sample::values`].
    pub const COLUMNS: [&'static str; 16] = [
        "t", "theta1", "theta2", "dtheta1", "dtheta2", "w1_tip", "w2_tip", "eta1_tip", "eta2_tip",
        "ee_x", "ee_y", "ee_z", "ee_dev", "tau1", "tau2", "energy",
    ];

    /// Units of each column.
    pub const UNITS: [&'static str; 16] = [
        "s", "rad", "rad", "rad/s", "rad/s", "m", "m", "rad", "rad", "m", "m", "m", "m", "N m",
        "N m", "J",
    ];

    /// The row's values in column order.
    pub fn values(&self) -> [f64; 16] {
        [
            self.t,
            self.theta[0],
            self.theta[1],
            self.dtheta[0],
            self.dtheta[1],
            self.w_tip[0],
            self.w_tip[1],
            self.eta_tip[0],
            self.eta_tip[1],
            self.ee[0],
            self.ee[1],
            self.ee[2],
            self.ee_dev,
            self.tau[0],
            self.tau[1],
            self.energy,
        ]
    }
}
