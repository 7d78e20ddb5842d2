//! Physical outputs of a configuration: positions, tip deflections and twists.

use nalgebra::Vector3;

use super::dynamics::Dynamics;

/// What a configuration q looks like in physical units.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Observation {
    /// Link tip positions p1, p2 in the inertial frame (m).
    pub tips: [Vector3<f64>; 2],
    /// End-effector (payload CG) position pc (m).
    pub end_effector: Vector3<f64>,
    /// Where a rigid arm at the same joint angles would put the payload CG (m).
    pub rigid_end_effector: Vector3<f64>,
    /// Tip deflections w_i(l_i) along each link's z axis (m).
    pub tip_deflection: [f64; 2],
    /// Tip slopes w_i'(l_i) (rad).
    pub tip_slope: [f64; 2],
    /// Tip twists eta_i(l_i) (rad).
    pub tip_twist: [f64; 2],
}

impl Observation {
    /// Elastic deviation of the end-effector: |pc - pc_rigid| (m).
    pub fn deviation(&self) -> f64 {
        (self.end_effector - self.rigid_end_effector).norm()
    }
}

impl Dynamics {
    /// Observes configuration q.
    pub fn observe(&self, q: &[f64]) -> Observation {
        let g = &self.geometry;
        let pose = g.pose(q);
        let (s1, t1) = g.tip_angles(0, q);
        let (s2, t2) = g.tip_angles(1, q);
        Observation {
            tips: pose.tips,
            end_effector: pose.payload,
            rigid_end_effector: g.rigid_payload_position(q[0], q[1]),
            tip_deflection: [g.tip_deflection(0, q), g.tip_deflection(1, q)],
            tip_slope: [s1, s2],
            tip_twist: [t1, t2],
        }
    }
}
