//! Helpers shared by the integration tests: the textbook rigid two-link arm.
#![allow(dead_code)]

pub mod alloc_count;
pub mod rng;
pub mod snapshot;

use nalgebra::Matrix3;

/// A rigid two-link arm of uniform rods with an elbow hub, a tip mass and rotor inertias.
pub struct Arm {
    pub l1: f64,
    pub l2: f64,
    pub m1: f64,
    pub m2: f64,
    pub mh: f64,
    pub jh: f64,
    pub mp: f64,
    pub ip: Matrix3<f64>,
    pub j1: f64,
    pub j2: f64,
    pub g: f64,
}

/// Textbook M, Coriolis/centripetal and gravity terms (angles from +Y toward +Z).
pub fn textbook(a: &Arm, q: [f64; 2], qd: [f64; 2]) -> ([[f64; 2]; 2], [f64; 2], [f64; 2]) {
    let (s2, c2) = q[1].sin_cos();
    let ic = a.ip[(0, 0)];
    let big_a = a.m2 * a.l2 * a.l2 / 3.0 + a.mp * a.l2 * a.l2 + ic;
    let b = (a.m2 / 2.0 + a.mp) * a.l1 * a.l2;
    let m11 = a.m1 * a.l1 * a.l1 / 3.0
        + (a.mh + a.m2 + a.mp) * a.l1 * a.l1
        + a.jh
        + big_a
        + 2.0 * b * c2
        + a.j1;
    let m12 = big_a + b * c2;
    let m22 = big_a + a.j2;
    let cor = [
        -b * s2 * (2.0 * qd[0] * qd[1] + qd[1] * qd[1]),
        b * s2 * qd[0] * qd[0],
    ];
    let c1 = q[0].cos();
    let c12 = (q[0] + q[1]).cos();
    let g2 = a.g * (a.m2 / 2.0 + a.mp) * a.l2 * c12;
    let g1 = a.g * (a.m1 / 2.0 + a.mh + a.m2 + a.mp) * a.l1 * c1 + g2;
    ([[m11, m12], [m12, m22]], cor, [g1, g2])
}

/// Joint accelerations of the textbook arm under torques `tau`.
pub fn textbook_accel(a: &Arm, q: [f64; 2], qd: [f64; 2], tau: [f64; 2]) -> [f64; 2] {
    let (m, c, g) = textbook(a, q, qd);
    let r = [tau[0] - c[0] - g[0], tau[1] - c[1] - g[1]];
    let det = m[0][0] * m[1][1] - m[0][1] * m[1][0];
    [
        (m[1][1] * r[0] - m[0][1] * r[1]) / det,
        (m[0][0] * r[1] - m[1][0] * r[0]) / det,
    ]
}
