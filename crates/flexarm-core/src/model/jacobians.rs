//! Velocity Jacobians and bias accelerations of the pose, by forward-mode AD.
//!
//! Column j of every Jacobian is the derivative of the pose along q_j, taken
//! with a first-order dual number seeded on q_j. Velocities and the bias
//! accelerations (the accelerations at qddot = 0, "Jdot qdot") come from one
//! second-order dual number seeded along qdot: for any configuration quantity
//! X(q), `X(q + s qdot)` has first derivative `Xdot` and second derivative
//! `sum_jk d2X/dq_j dq_k qdot_j qdot_k` in s.
//!
//! Frame rotations are reduced to body-frame angular quantities:
//! `skew(Omega_j) = R^T dR/dq_j`, `Omega = sum_j Omega_j qdot_j`, and the bias
//! angular acceleration `Omegadot_b = vee(R^T Rddot_b)` (the symmetric part
//! `Rdot^T Rdot` drops out of vee).

use nalgebra::{Matrix3, Vector3};
use num_dual::{Dual, Dual2};

use super::kinematics::{Geometry, Pose, LINK_FRAMES, MAX_OBJECTS};
use super::scalar::{vee, Real};

/// Derivatives of the pose along one direction: linear and body angular parts.
#[derive(Clone, Copy, Debug)]
pub struct PoseTangent<S: Real> {
    /// Derivative of each link object in its link's body axes R_i, `R_i^T dx_a` (m per unit
    /// of the direction). The link's Gram forms take dot products of them (`mass_bias.rs`),
    /// which are those of the world vectors, and a turning vector's body derivative
    /// `Omega x b` keeps the zeros of its body components `b`.
    pub objects: [[Vector3<S>; MAX_OBJECTS]; 2],
    /// Body-frame angular derivative of each frame (rad per unit of the direction).
    pub omega: [Vector3<S>; 4],
    /// Derivative of the payload CG position.
    pub payload: Vector3<S>,
}

impl<S: Real> PoseTangent<S> {
    /// All zeros.
    pub fn zero() -> Self {
        let z = Vector3::zeros();
        Self {
            objects: [[z; MAX_OBJECTS]; 2],
            omega: [z; 4],
            payload: z,
        }
    }
}

impl<S: Real> PoseRates<S> {
    /// All zeros.
    pub fn zero() -> Self {
        Self {
            pose: Pose::zero(),
            velocity: PoseTangent::zero(),
            bias: PoseTangent::zero(),
        }
    }
}

/// Pose, velocities and bias accelerations at (q, qdot).
#[derive(Clone, Copy, Debug)]
pub struct PoseRates<S: Real> {
    /// The pose itself.
    pub pose: Pose<S>,
    /// Rates (m/s, rad/s in body frames).
    pub velocity: PoseTangent<S>,
    /// Accelerations at zero qddot (m/s^2, rad/s^2 in body frames).
    pub bias: PoseTangent<S>,
}

fn body_rate<S: Real>(r: &Matrix3<S>, dr: &Matrix3<S>) -> Vector3<S> {
    vee(&(r.transpose() * dr))
}

impl Geometry {
    /// Column `j` of the pose Jacobian at q, given `(sin, cos)` of the chain angles
    /// at q (`buf` is scratch of length dof).
    pub fn pose_column<S: Real>(
        &self,
        q: &[S],
        trig: &[(S, S); 6],
        j: usize,
        buf: &mut [Dual<S>],
    ) -> PoseTangent<S> {
        for (i, (b, qi)) in buf.iter_mut().zip(q).enumerate() {
            let e = if i == j { S::one() } else { S::zero() };
            *b = Dual::new(*qi, e);
        }
        let da = self.angle_gradient(j);
        let mut dtrig = [(
            Dual::new(S::zero(), S::zero()),
            Dual::new(S::zero(), S::zero()),
        ); 6];
        for k in 0..6 {
            let (s, c) = trig[k];
            dtrig[k] = (Dual::new(s, c * da[k]), Dual::new(c, -s * da[k]));
        }
        let p = self.pose_with_trig(&buf[..q.len()], &dtrig);
        let mut t = PoseTangent::zero();
        for (l, f) in LINK_FRAMES.into_iter().enumerate() {
            let r = p.frames[f].map(|x| x.re);
            for a in 0..self.object_count(l) {
                t.objects[l][a] = r.tr_mul(&p.objects[l][a].map(|x| x.eps));
            }
        }
        for (f, frame) in p.frames.iter().enumerate() {
            t.omega[f] = body_rate(&frame.map(|x| x.re), &frame.map(|x| x.eps));
        }
        t.payload = p.payload.map(|x| x.eps);
        t
    }

    /// Pose, rates and bias accelerations at (q, qdot), given `(sin, cos)` of the chain
    /// angles at q (`buf` is scratch of length dof).
    pub fn pose_rates<S: Real>(
        &self,
        q: &[S],
        qd: &[S],
        trig: &[(S, S); 6],
        buf: &mut [Dual2<S>],
    ) -> PoseRates<S> {
        self.pose_motion(q, qd, None, trig, buf)
    }

    /// Pose, rates and accelerations at (q, qdot, qddot): like [`pose_rates`](Self::pose_rates),
    /// but the `bias` fields hold the full accelerations `J qddot + Jdot qdot` when `qdd` is
    /// given (the second-order dual number is seeded along `s -> q + s qdot + s^2/2 qddot`).
    pub fn pose_motion<S: Real>(
        &self,
        q: &[S],
        qd: &[S],
        qdd: Option<&[S]>,
        trig: &[(S, S); 6],
        buf: &mut [Dual2<S>],
    ) -> PoseRates<S> {
        let mut out = PoseRates::zero();
        let mut dual = Pose::zero();
        self.pose_motion_into(q, qd, qdd, trig, buf, &mut dual, &mut out);
        out
    }

    /// [`pose_motion`](Self::pose_motion) into existing storage (`dual` is scratch for the
    /// second-order dual pose). Only the used object slots are written, so storage reused
    /// across evaluations is neither cleared nor copied.
    #[allow(clippy::too_many_arguments)]
    pub fn pose_motion_into<S: Real>(
        &self,
        q: &[S],
        qd: &[S],
        qdd: Option<&[S]>,
        trig: &[(S, S); 6],
        buf: &mut [Dual2<S>],
        dual: &mut Pose<Dual2<S>>,
        out: &mut PoseRates<S>,
    ) {
        for (i, (b, (qi, vi))) in buf.iter_mut().zip(q.iter().zip(qd)).enumerate() {
            let ai = qdd.map_or(S::zero(), |a| a[i]);
            *b = Dual2::new(*qi, *vi, ai);
        }
        // The angles are linear in q: along the seeded curve their rate is `w` and their
        // second derivative `al` (0 without qdd), so sin -> (s, c w, -s w^2 + c al) and
        // cos -> (c, -s w, -c w^2 - s al).
        let rates = self.angles(qd);
        let accels = qdd.map_or([S::zero(); 6], |a| self.angles(a));
        let mut dtrig = [(Dual2::from_re(S::zero()), Dual2::from_re(S::zero())); 6];
        for k in 0..6 {
            let (s, c) = trig[k];
            let (w, al) = (rates[k], accels[k]);
            dtrig[k] = (
                Dual2::new(s, c * w, -s * w * w + c * al),
                Dual2::new(c, -s * w, -c * w * w - s * al),
            );
        }
        self.pose_into(&buf[..q.len()], &dtrig, dual);
        let p = &*dual;
        let re = |v: &Vector3<Dual2<S>>| v.map(|x| x.re);
        let PoseRates {
            pose,
            velocity: vel,
            bias,
        } = out;
        pose.tips = [re(&p.tips[0]), re(&p.tips[1])];
        pose.payload = re(&p.payload);
        for (l, f) in LINK_FRAMES.into_iter().enumerate() {
            let r = p.frames[f].map(|x| x.re);
            for a in 0..self.object_count(l) {
                let o = &p.objects[l][a];
                pose.objects[l][a] = re(o);
                pose.local[l][a] = re(&p.local[l][a]);
                vel.objects[l][a] = r.tr_mul(&o.map(|x| x.v1));
                bias.objects[l][a] = r.tr_mul(&o.map(|x| x.v2));
            }
        }
        for (f, frame) in p.frames.iter().enumerate() {
            let r = frame.map(|x| x.re);
            vel.omega[f] = body_rate(&r, &frame.map(|x| x.v1));
            bias.omega[f] = body_rate(&r, &frame.map(|x| x.v2));
            pose.frames[f] = r;
        }
        vel.payload = p.payload.map(|x| x.v1);
        bias.payload = p.payload.map(|x| x.v2);
    }
}
