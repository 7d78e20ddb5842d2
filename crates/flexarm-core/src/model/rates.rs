//! Rates and bias accelerations of the pose from the chain's rotation axes (exact, no
//! dual numbers).
//!
//! With the spatial axes `s_k` of the six chain rotations (`geometric_jacobian.rs`) and the
//! angle rates `alphadot = A qdot` (the angles are linear in q), everything after rotation k
//! turns with the spatial angular velocity `W_k = sum_{i<k} s_i alphadot_i`. Axis `s_i` is
//! fixed in the frame before rotation i, so `sdot_i = W_i x s_i`, and the angular
//! acceleration at qddot = 0 (the bias) is `A_k = sum_{i<k} (W_i x s_i) alphadot_i`. A body
//! frame F has the body rate `F^T W` and bias `F^T A` (the `W x W` part of `Rddot` is
//! symmetric and drops out); both are formed down the chain in body axes, one elementary
//! rotation per step (`geometric_jacobian.rs`, `body_rates` and `body_bias`), which costs
//! fewer operations than the products with `F^T`. The link objects' rates are given in their
//! link's body axes R (as their pose columns, `geometric_jacobian.rs`): a vector with body
//! components b carried by the frame has the body-axes rate `Omega x b` and bias
//! `Omegadot x b + Omega x (Omega x b)` (Omega, Omegadot the frame's body rate and bias);
//! the bending vectors `h = d R e_z` and the foreshortening objects `f = d_j d_k g` add the
//! product rule in their coordinates; a link tip is the fixed linear combination of its
//! link's objects that `kinematics.rs` builds it from, turned into world axes (`R v`): link
//! 1's tip turned again into link 2's axes (`R2^T v`) is link 2's origin, link 2's tip is
//! where the payload's motion starts. `jacobians.rs` computes the same rates by
//! second-order dual numbers; a unit test checks that the two agree.

use nalgebra::Vector3;

use super::foreshortening::slope_pairs_fixed;
use super::geometric_jacobian::{body_bias, body_rates};
use super::jacobians::PoseRates;
use super::kinematics::{Geometry, FRAME_DEPTH, LINK_FRAMES, MAX_OBJECTS};
use super::scalar::{c, Real};

/// Rate and bias acceleration of one vector.
#[derive(Clone, Copy)]
struct Motion<S: Real> {
    rate: Vector3<S>,
    acc: Vector3<S>,
}

impl Geometry {
    /// Pose, rates and bias accelerations at (q, qdot) into `out` (the same quantities as
    /// [`pose_motion`](Self::pose_motion) without qddot), given `(sin, cos)` of the chain
    /// angles at q. Only the used object slots are written.
    pub fn pose_rates_into<S: Real>(
        &self,
        q: &[S],
        qd: &[S],
        trig: &[(S, S); 6],
        out: &mut PoseRates<S>,
    ) {
        self.pose_into(q, trig, &mut out.pose);
        self.rates_at_pose(q, qd, out);
    }

    /// The rates and bias accelerations of [`pose_rates_into`](Self::pose_rates_into) at
    /// the pose already in `out.pose` (the pose at `q`): for several rates at one
    /// configuration.
    pub fn rates_at_pose<S: Real>(&self, q: &[S], qd: &[S], out: &mut PoseRates<S>) {
        let PoseRates {
            pose,
            velocity: vel,
            bias,
        } = out;
        let (axes, _) = self.chain_axes(pose);
        let ad = self.angles(qd);
        let mut w = [Vector3::zeros(); 7];
        let mut a = [Vector3::zeros(); 7];
        for k in 0..6 {
            w[k + 1] = w[k] + axes[k] * ad[k];
            a[k + 1] = a[k] + w[k].cross(&axes[k]) * ad[k];
        }
        let wb = body_rates(&pose.trig, &ad);
        let ab = body_bias(&pose.trig, &ad, &wb);
        for (f, depth) in FRAME_DEPTH.into_iter().enumerate() {
            vel.omega[f] = wb[depth];
            bias.omega[f] = ab[depth];
        }
        // Each link's objects in its body axes, turning at the frame's body rate and bias;
        // its origin's motion (link 1's tip) turned into them, its tip's turned back.
        let fixed = Motion {
            rate: Vector3::zeros(),
            acc: Vector3::zeros(),
        };
        let mut origin = fixed;
        for (l, f) in LINK_FRAMES.into_iter().enumerate() {
            let r = &pose.frames[f];
            let local = if l == 0 {
                fixed
            } else {
                Motion {
                    rate: r.tr_mul(&origin.rate),
                    acc: r.tr_mul(&origin.acc),
                }
            };
            let turn = (vel.omega[f], bias.omega[f]);
            let out = (&mut vel.objects[l], &mut bias.objects[l]);
            let tip = self.link_rates(l, q, qd, turn, local, out);
            origin = Motion {
                rate: r * tip.rate,
                acc: r * tip.acc,
            };
        }
        // Payload CG: p2 + R3 e, with R3 e turning at W_6.
        let r = pose.payload - pose.tips[1];
        let rate = w[6].cross(&r);
        vel.payload = origin.rate + rate;
        bias.payload = origin.acc + a[6].cross(&r) + w[6].cross(&rate);
    }

    /// Rates and bias accelerations of link `l`'s objects in its body axes into `(vel,
    /// bias)`: the frame turning at `(w, a)` (body rate and bias acceleration), `origin` the
    /// motion of the link's origin in those axes (the objects' body components are
    /// [`Pose::local`](super::kinematics::Pose::local): `e_y`, `d e_z`, `d_j d_k e_y`).
    /// Returns the motion of the link's tip in the same axes.
    fn link_rates<S: Real>(
        &self,
        l: usize,
        q: &[S],
        qd: &[S],
        (w, a): (Vector3<S>, Vector3<S>),
        origin: Motion<S>,
        (vel, bias): (
            &mut [Vector3<S>; MAX_OBJECTS],
            &mut [Vector3<S>; MAX_OBJECTS],
        ),
    ) -> Motion<S> {
        let lay = &self.layout;
        let nb = lay.bending[l];
        let carried = |v: &Vector3<S>| {
            let rate = w.cross(v);
            Motion {
                rate,
                acc: a.cross(v) + w.cross(&rate),
            }
        };
        let o = origin;
        let (axis, ez_now) = (Vector3::y(), Vector3::z());
        let g = carried(&axis);
        let ez = carried(&ez_now);
        let mut tip = Motion {
            rate: o.rate + g.rate * c::<S>(self.length[l]),
            acc: o.acc + g.acc * c::<S>(self.length[l]),
        };
        let two = c::<S>(2.0);
        for (b, obj) in [o, g].into_iter().enumerate() {
            vel[b] = obj.rate;
            bias[b] = obj.acc;
        }
        for k in 0..nb {
            let (d, dd) = (q[lay.bend(l, k)], qd[lay.bend(l, k)]);
            // h = d ez: hdot = ddot ez + d ezdot, hddot = 2 ddot ezdot + d ezddot.
            let rate = ez_now * dd + ez.rate * d;
            let acc = ez.rate * (two * dd) + ez.acc * d;
            vel[2 + k] = rate;
            bias[2 + k] = acc;
            let phi = c::<S>(self.bend_tip[l][k]);
            tip.rate += rate * phi;
            tip.acc += acc * phi;
        }
        let pairs = slope_pairs_fixed(nb);
        for (p, &(j, k)) in pairs.iter().enumerate().take(self.pair_count(l)) {
            let (dj, dk) = (q[lay.bend(l, j)], q[lay.bend(l, k)]);
            let (vj, vk) = (qd[lay.bend(l, j)], qd[lay.bend(l, k)]);
            // f = P g with P = d_j d_k: fdot = Pdot g + P gdot, fddot = Pddot g + 2 Pdot gdot + P gddot.
            let (pp, pdot, pddot) = (dj * dk, vj * dk + dj * vk, two * vj * vk);
            let rate = axis * pdot + g.rate * pp;
            let acc = axis * pddot + g.rate * (two * pdot) + g.acc * pp;
            vel[2 + nb + p] = rate;
            bias[2 + nb + p] = acc;
            let cp = c::<S>(self.foreshortening.tip[l][p]);
            tip.rate += rate * cp;
            tip.acc += acc * cp;
        }
        tip
    }
}

#[cfg(test)]
mod tests {
    use crate::model::arm::ArmModel;
    use crate::model::jacobians::PoseRates;
    use crate::model::spec::{ModelKind, ModelSpec};
    use crate::params::presets;

    /// The closed-form rates and bias accelerations equal the second-order dual numbers'
    /// for every model kind, with and without geometric stiffening and for the one-link arm.
    #[test]
    fn closed_form_rates_equal_dual_number_rates() {
        let specs = ModelKind::ALL
            .into_iter()
            .flat_map(|k| {
                [false, true].map(move |s| ModelSpec::new(k).with_modes(2).with_stiffening(s))
            })
            .chain([ModelSpec::new(ModelKind::Tftfel)
                .with_modes(3)
                .with_stiffening(true)])
            .chain([ModelSpec::new(ModelKind::Tftfel).with_links(1)]);
        for spec in specs {
            let kind = spec.kind;
            let m = ArmModel::new(&presets::thesis(), &spec, [0.3, -0.4]).unwrap();
            let g = &m.dynamics.geometry;
            let n = m.dof();
            let q = crate::model::geometric_jacobian::tests::test_configuration(n);
            let qd: Vec<f64> = (0..n).map(|i| 0.9 - 0.37 * i as f64).collect();
            let trig = g.angles(&q).map(|a| a.sin_cos());
            let mut buf = vec![num_dual::Dual2::from_re(0.0); n];
            let ad = g.pose_motion(&q, &qd, None, &trig, &mut buf);
            let mut cf = PoseRates::zero();
            g.pose_rates_into(&q, &qd, &trig, &mut cf);
            let mut worst = 0.0_f64;
            let mut scale = 1.0_f64;
            for (x, y) in [(&ad.velocity, &cf.velocity), (&ad.bias, &cf.bias)] {
                let mut pairs = vec![(x.payload, y.payload)];
                for l in 0..2 {
                    for a in 0..g.object_count(l) {
                        pairs.push((x.objects[l][a], y.objects[l][a]));
                    }
                }
                for f in 0..4 {
                    pairs.push((x.omega[f], y.omega[f]));
                }
                for (u, v) in pairs {
                    worst = worst.max((u - v).norm());
                    scale = scale.max(u.norm());
                }
            }
            assert!(worst < 1e-13 * scale, "{kind}: {worst:e} of {scale:e}");
            assert!((ad.pose.payload - cf.pose.payload).norm() < 1e-15);
        }
    }
}
