//! Inverse dynamics `r(q, qdot, qddot) = M(q) qddot + h(q, qdot)` without forming M.
//!
//! Every Lagrange term of `mass_bias.rs` has the form `x_j . (W xddot_b)` with the bias
//! acceleration `xddot_b = Jdot qdot`; since `M_jk qddot_k = x_j . (W x_k) qddot_k`, the sum
//! `M qddot + h` is the same expression with the *full* acceleration `J qddot + Jdot qdot` in
//! place of the bias: the bias from the closed-form rates (`rates.rs`) plus the pose columns
//! times qddot (the same as the second-order dual number seeded along
//! `s -> q + s qdot + s^2/2 qddot`, [`Geometry::pose_motion`]). The cost is
//! O(n) in the number of coordinates (forming M is O(n^2)), which makes it the cheap way to the
//! state Jacobian: at fixed torques, `d qddot/dx = -M^-1 dr/dx` at `qddot = qddot(x)`, one
//! factorization of M for all columns. Generic over the scalar like the rest of the physics.

use nalgebra::{Matrix3, Vector3};

use super::inertia::{ElasticData, MassData};
use super::jacobians::PoseTangent;
use super::kinematics::{Geometry, FRAME_LINK1, FRAME_LINK2, LINK_FRAMES};
use super::mass_bias::Terms;
use super::scalar::{c, Real};
use super::spec::MAX_MODES_PER_FIELD;
use super::support::{Bits, Support};

/// Writes `r = M(q) qdd + h(q, qd)` (generalized forces, SI per coordinate) into `out`
/// (length dof), using the column and dual scratch of `t` (its M and force fields are left
/// unchanged).
#[allow(clippy::too_many_arguments)]
pub fn inverse_dynamics<S: Real>(
    geo: &Geometry,
    md: &MassData,
    ed: &ElasticData,
    gravity: f64,
    q: &[S],
    qd: &[S],
    qdd: &[S],
    t: &mut Terms<S>,
    out: &mut [S],
) {
    inverse_dynamics_at(geo, md, ed, gravity, q, qd, qdd, t, out, false);
}

/// [`inverse_dynamics`], reusing the pose and pose columns left in `t` by the previous
/// call when `same_q` (that call was at the same `q`, scalar parts and derivatives alike).
#[allow(clippy::too_many_arguments)]
pub(crate) fn inverse_dynamics_at<S: Real>(
    geo: &Geometry,
    md: &MassData,
    ed: &ElasticData,
    gravity: f64,
    q: &[S],
    qd: &[S],
    qdd: &[S],
    t: &mut Terms<S>,
    out: &mut [S],
    same_q: bool,
) {
    let n = t.dof();
    let support = geo.support();
    let (cols, motion) = t.scratch();
    if same_q {
        geo.rates_at_pose(q, qd, motion);
    } else {
        let trig = geo.angles(q).map(|a| a.sin_cos());
        geo.pose_rates_into(q, qd, &trig, motion);
        geo.pose_columns(&motion.pose, q, cols);
    }
    add_columns(geo, &support, cols, qdd, &mut motion.bias);
    let motion = &*motion;
    let acc = &motion.bias;
    let g = c::<S>(gravity);
    let lay = &geo.layout;
    for r in out.iter_mut().take(n) {
        *r = S::zero();
    }

    // Link translation, in the link's body axes (`mass_bias.rs`):
    // r_j += sum_a x_a,j . y_a, y_a = sum_b G_ab xddot_b + g G_a0 e_Z (gravity as the
    // acceleration g e_Z of every point).
    for (l, f) in LINK_FRAMES.into_iter().enumerate() {
        let na = geo.object_count(l);
        let gram = &md.link_gram[l];
        let up = motion.pose.frames[f].row(2).transpose();
        let mut y = [Vector3::<S>::zeros(); super::kinematics::MAX_OBJECTS];
        for a in 0..na {
            y[a] = up * c::<S>(gravity * gram[a][0]);
            for b in 0..na {
                y[a] += acc.objects[l][b] * c::<S>(gram[a][b]);
            }
        }
        for j in Bits(support.links[l]) {
            let mut s = S::zero();
            for (x, ya) in cols[j].objects[l][..na].iter().zip(&y[..na]) {
                s += x.dot(ya);
            }
            out[j] += s;
        }
    }

    // Point masses: housing at p1 (origin of link 2, in its body axes) and payload CG
    // (world axes), each with the vertical in its axes.
    let up2 = motion.pose.frames[FRAME_LINK2].row(2).transpose();
    for (mass, point, ddot, mask, up) in [
        (md.housing_mass, 0, acc.objects[1][0], support.links[0], up2),
        (
            md.payload_mass,
            1,
            acc.payload,
            support.payload,
            Vector3::z(),
        ),
    ] {
        for j in Bits(mask) {
            let x = if point == 0 {
                cols[j].objects[1][0]
            } else {
                cols[j].payload
            };
            out[j] += (x.dot(&ddot) + x.dot(&up) * g) * mass;
        }
    }

    // Rigid rotations: Omega_j . (I Omegadot + Omega x I Omega).
    for (f, inertia) in md.rigid_bodies() {
        if inertia == Matrix3::zeros() {
            continue; // a point mass: every term is 0
        }
        let i_s = inertia.map(c::<S>);
        let w = motion.velocity.omega[f];
        let euler = i_s * acc.omega[f] + w.cross(&(i_s * w));
        for j in Bits(support.frames[f]) {
            out[j] += cols[j].omega[f].dot(&euler);
        }
    }

    // Torsion: u = [Omega_y, adot_1..], T = 1/2 u^T Gt u;
    // r_j += U_j . (Gt udot) + Omega_j . (Omega x e_y) (Gt u)_0.
    for (l, f) in [(0, FRAME_LINK1), (1, FRAME_LINK2)] {
        let nt = lay.torsion[l];
        let gt = &md.torsion_gram[l];
        let w = motion.velocity.omega[f];
        let mut u = [S::zero(); MAX_MODES_PER_FIELD + 1];
        let mut ud = [S::zero(); MAX_MODES_PER_FIELD + 1];
        u[0] = w.y;
        ud[0] = acc.omega[f].y;
        for k in 0..nt {
            u[1 + k] = qd[lay.twist(l, k)];
            ud[1 + k] = qdd[lay.twist(l, k)];
        }
        let mut spin = S::zero();
        let mut gud = [S::zero(); MAX_MODES_PER_FIELD + 1];
        for a in 0..=nt {
            for b in 0..=nt {
                gud[a] += ud[b] * gt[a][b];
            }
            spin += u[a] * gt[0][a];
        }
        let gyro = w.cross(&Vector3::y());
        for j in Bits(support.frames[f]) {
            out[j] += cols[j].omega[f].y * gud[0] + cols[j].omega[f].dot(&gyro) * spin;
        }
        for k in 0..nt {
            out[lay.twist(l, k)] += gud[1 + k];
        }
    }

    // Reflected rotor and hub inertias, stiffness and damping.
    out[0] += qdd[0] * md.joint_inertia[0];
    out[1] += qdd[1] * md.joint_inertia[1];
    for l in 0..2 {
        for (count, stiff, first) in [
            (lay.bending[l], &ed.bending[l], lay.bend(l, 0)),
            (lay.torsion[l], &ed.torsion[l], lay.twist(l, 0)),
        ] {
            for j in 0..count {
                let mut f = S::zero();
                for k in 0..count {
                    f += q[first + k] * stiff[j][k];
                }
                out[first + j] += f;
            }
        }
    }
    for i in 0..n {
        out[i] += qd[i] * ed.damping[i];
    }
}

/// Turns the bias accelerations `acc` (at qddot = 0) into the full accelerations
/// `J qddot + Jdot qdot` by adding the pose columns times qddot, over each quantity's support.
fn add_columns<S: Real>(
    geo: &Geometry,
    support: &Support,
    cols: &[PoseTangent<S>],
    qdd: &[S],
    acc: &mut PoseTangent<S>,
) {
    for l in 0..2 {
        let na = geo.object_count(l);
        for j in Bits(support.links[l]) {
            for (x, col) in acc.objects[l][..na]
                .iter_mut()
                .zip(&cols[j].objects[l][..na])
            {
                *x += col * qdd[j];
            }
        }
    }
    for j in Bits(support.payload) {
        acc.payload += cols[j].payload * qdd[j];
    }
    for f in 0..4 {
        for j in Bits(support.frames[f]) {
            acc.omega[f] += cols[j].omega[f] * qdd[j];
        }
    }
}
