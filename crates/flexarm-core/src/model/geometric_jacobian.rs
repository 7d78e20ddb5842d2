//! The pose Jacobian from the chain's rotation axes (exact, no dual numbers).
//!
//! The chain is six elementary rotations with angles
//! `alpha = [theta1, zeta1, eta1(l1), theta2, zeta2, eta2(l2)]` (all linear in q)
//! about the local axes x, x, y, x, x, y. Rotation k turns everything after it
//! about the spatial axis `s_k` through the pivot `c_k`:
//! `s = [e_X, R1 e_x, Rt1 e_y, R2 e_x, R2 e_x, R3 e_y]`, pivots `[0, p1, p1, p1, p2, p2]`.
//! So along alpha_k a carried point P moves by `s_k x (P - c_k)`, a carried vector v
//! by `s_k x v`, and a frame F gains the body-frame angular rate `F^T s_k`; the frames'
//! body rates are formed down the chain in body axes instead (`body_rates`:
//! `Omega_{k+1} = ROT_k^T Omega_k + alphadot_k e_k`, one elementary rotation per step, which
//! keeps the zeros of the local axes that `F^T s_k` would fill). The bending
//! coordinates d_ik also translate what follows: h_ik by `R_i e_z` and the link tip by
//! `phi_ik(l_i) R_i e_z`. Column j of the Jacobian sums these with the weights
//! `d alpha_k / d q_j`. The link objects' columns are given in their link's body axes:
//! a vector `R_i b` moves by `R_i (Omega_j x b)` (Omega_j the link frame's body rate per
//! unit q_j), so its body column `Omega_j x b` keeps the zeros of `b` (`b = e_y` for the
//! axis, `d e_z` for a bending vector), and only link 2's origin (p1) is turned from world
//! axes. `jacobians.rs` computes the same columns by dual numbers; a unit test checks that
//! the two agree.

use nalgebra::Vector3;

use super::jacobians::PoseTangent;
use super::kinematics::{Geometry, Pose, AXIS_FRAME, CHAIN, FRAME_DEPTH, LINK_FRAMES, MAX_OBJECTS};
use super::scalar::{c, Real};

impl Geometry {
    /// Fills `cols[j]` (j < dof) with the derivative of the pose along q_j (the link
    /// objects' in their link's body axes, see [`PoseTangent::objects`]).
    pub fn pose_columns<S: Real>(&self, pose: &Pose<S>, q: &[S], cols: &mut [PoseTangent<S>]) {
        let [r1, _, r2, _] = &pose.frames;
        let p1 = pose.tips[0];
        let (axes, pivots) = self.chain_axes(pose);
        let (ez1, ez2) = (r1.column(2).into_owned(), r2.column(2).into_owned());
        for (j, col) in cols.iter_mut().enumerate() {
            let da = self.angle_gradient(j);
            // Spatial angular velocity of everything after rotation k, per unit q_j.
            let mut w = [Vector3::zeros(); 7];
            for k in 0..6 {
                w[k + 1] = w[k] + axes[k] * c::<S>(da[k]);
            }
            // Linear velocity of the pivot-free part: sum_k da_k s_k x (P - c_k) = w x P - sum da_k s_k x c_k.
            let mut moment = [Vector3::zeros(); 7];
            for k in 0..6 {
                moment[k + 1] = moment[k] + (axes[k] * c::<S>(da[k])).cross(&pivots[k]);
            }
            let point = |depth: usize, p: &Vector3<S>| w[depth].cross(p) - moment[depth];
            let body = body_rates(&pose.trig, &da.map(c::<S>));
            for (omega, depth) in col.omega.iter_mut().zip(FRAME_DEPTH) {
                *omega = body[depth];
            }
            // The links' vectors in body axes turn at Omega_j: `R_i^T (w x R_i b) = Omega_j x b`.
            // Every used slot is written (the rotation part first), so the columns need no
            // clearing between evaluations.
            for (l, f) in LINK_FRAMES.into_iter().enumerate() {
                for a in 1..self.object_count(l) {
                    col.objects[l][a] = col.omega[f].cross(&pose.local[l][a]);
                }
            }
            // Translations by the bending coordinates (and, with stiffening, the change of
            // the foreshortening objects d_j d_k g and of the tip along the link axis).
            let shift1 =
                self.bending_shift(0, j, q, (&ez1, &pose.objects[0][1]), &mut col.objects[0]);
            let shift2 =
                self.bending_shift(1, j, q, (&ez2, &pose.objects[1][1]), &mut col.objects[1]);
            // Link 1's origin is fixed; link 2's is p1, carried by rotation 0.
            col.objects[0][0] = Vector3::zeros();
            col.objects[1][0] = r2.tr_mul(&(point(1, &p1) + shift1));
            col.payload = point(6, &pose.payload) + shift1 + shift2;
        }
    }

    /// The spatial axes `s_k` and pivots `c_k` of the six chain rotations at `pose`. Axis
    /// `s_k` is the local axis of rotation k in the frame it starts from, which is also the
    /// frame it ends in: whichever of the two [`Pose::frames`] holds.
    pub(crate) fn chain_axes<S: Real>(&self, pose: &Pose<S>) -> ([Vector3<S>; 6], [Vector3<S>; 6]) {
        let axes = std::array::from_fn(|k| {
            pose.frames[AXIS_FRAME[k]]
                .column(CHAIN[k].column())
                .into_owned()
        });
        let [p1, p2] = pose.tips;
        (axes, [Vector3::zeros(), p1, p1, p1, p2, p2])
    }

    /// What bending coordinate `j` (if it is one of link `link`'s) does to that link's
    /// objects in body axes (added to `objects`: `e_z` on its bending vector,
    /// `d(d_j d_k)/dq_j e_y` on its foreshortening objects) and to the link's tip in world
    /// axes (returned; `(ez, axis)` are the link's `R_i e_z` and `g_i`).
    fn bending_shift<S: Real>(
        &self,
        link: usize,
        j: usize,
        q: &[S],
        (ez, axis): (&Vector3<S>, &Vector3<S>),
        objects: &mut [Vector3<S>; MAX_OBJECTS],
    ) -> Vector3<S> {
        let lay = &self.layout;
        let nb = lay.bending[link];
        let mut shift = Vector3::zeros();
        for m in 0..nb {
            if lay.bend(link, m) != j {
                continue;
            }
            objects[2 + m].z += S::one();
            shift = ez * c::<S>(self.bend_tip[link][m]);
            for p in 0..self.pair_count(link) {
                let rate = self.pair_rate(link, p, m, q);
                objects[2 + nb + p].y += rate;
                shift += axis * (rate * self.foreshortening.tip[link][p]);
            }
        }
        shift
    }
}

/// Body-frame angular rates down the chain for the angle rates `ad`: entry `d` is the rate of
/// the frame after the first `d` rotations in its own axes (`[0, R1, .., R3]` at 1, 3, 4, 6),
/// by `Omega_{k+1} = ROT_k^T Omega_k + alphadot_k e_k`.
pub(crate) fn body_rates<S: Real>(trig: &[(S, S); 6], ad: &[S; 6]) -> [Vector3<S>; 7] {
    let mut w = [Vector3::zeros(); 7];
    for k in 0..6 {
        w[k + 1] = CHAIN[k].unturn(trig[k], &w[k]) + CHAIN[k].along(ad[k]);
    }
    w
}

/// The body-frame angular accelerations at zero angle accelerations that go with
/// [`body_rates`] `w`: `Omegadot_{k+1} = ROT_k^T Omegadot_k + Omega_{k+1} x alphadot_k e_k`
/// (the derivative of `ROT_k^T` turns `ROT_k^T Omega_k` about `-alphadot_k e_k`).
pub(crate) fn body_bias<S: Real>(
    trig: &[(S, S); 6],
    ad: &[S; 6],
    w: &[Vector3<S>; 7],
) -> [Vector3<S>; 7] {
    let mut a = [Vector3::zeros(); 7];
    for k in 0..6 {
        a[k + 1] = CHAIN[k].unturn(trig[k], &a[k]) + w[k + 1].cross(&CHAIN[k].along(ad[k]));
    }
    a
}

#[cfg(test)]
pub(crate) mod tests {
    use crate::model::arm::ArmModel;
    use crate::model::spec::{ModelKind, ModelSpec};
    use crate::params::presets;

    /// A generic configuration of `n` coordinates for the derivative checks: joint angles
    /// 0.7 and -0.6 rad, elastic coordinates of a few hundredths, no two alike.
    pub(crate) fn test_configuration(n: usize) -> Vec<f64> {
        (0..n)
            .map(|i| {
                if i < 2 {
                    0.7 - 1.3 * i as f64
                } else {
                    0.02 * (i as f64 - 4.0)
                }
            })
            .collect()
    }

    #[test]
    fn geometric_columns_equal_dual_number_columns() {
        let specs = ModelKind::ALL
            .into_iter()
            .map(|k| ModelSpec::new(k).with_modes(2))
            .chain([2, 3].map(|n| {
                ModelSpec::new(ModelKind::Tftfel)
                    .with_modes(n)
                    .with_stiffening(true)
            }));
        for spec in specs {
            let kind = spec.kind;
            let m = ArmModel::new(&presets::thesis(), &spec, [0.3, -0.4]).unwrap();
            let g = &m.dynamics.geometry;
            let n = m.dof();
            let q = test_configuration(n);
            let pose = g.pose(&q);
            let trig = g.angles(&q).map(|a| a.sin_cos());
            let mut cols = vec![super::PoseTangent::zero(); n];
            g.pose_columns(&pose, &q, &mut cols);
            let mut buf = vec![num_dual::Dual64::from(0.0); n];
            for (j, col) in cols.iter().enumerate() {
                let ad = g.pose_column(&q, &trig, j, &mut buf);
                let mut worst = (ad.payload - col.payload).norm();
                let mut scale = ad.payload.norm();
                for l in 0..2 {
                    for a in 0..g.object_count(l) {
                        worst = worst.max((ad.objects[l][a] - col.objects[l][a]).norm());
                        scale = scale.max(ad.objects[l][a].norm());
                    }
                }
                for f in 0..4 {
                    worst = worst.max((ad.omega[f] - col.omega[f]).norm());
                    scale = scale.max(ad.omega[f].norm());
                }
                // round-off relative to the column's largest entry (the foreshortening
                // objects of a third mode reach ~100 per unit coordinate)
                assert!(
                    worst < 1e-13 * scale.max(1.0),
                    "{kind} column {j}: {worst:e} of {scale:e}"
                );
            }
        }
    }
}
