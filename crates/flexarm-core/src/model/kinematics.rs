//! Exact kinematics of the elastic two-link arm (contract section 3).
//!
//! Everything here is a function of the generalized coordinates q only, generic
//! over the scalar, so that velocities, Jacobians and their time derivatives
//! all come from forward-mode dual numbers seeded along chosen directions.
//!
//! A point at distance y along link i sits at
//! `p(y) = o_i + y g_i + sum_k phi_ik(y) h_ik`, with the link origin `o_i`, the
//! link axis `g_i = R_i e_y` and the bending vectors `h_ik = d_ik R_i e_z`. These
//! "link objects" enter every point of the link linearly with constant
//! coefficients, so the link's kinetic energy is a constant-coefficient
//! quadratic form in their rates (see `mass_bias.rs`).

use nalgebra::{Matrix3, Vector3};

use super::layout::Layout;
use super::scalar::{c, mul_rot_x, mul_rot_y, rot_x_transpose_mul, rot_y_transpose_mul, Real};
use super::spec::{MAX_MODES_PER_FIELD, MAX_STIFFENING_MODES};

/// Most foreshortening objects per link: `K (K + 1) / 2` for `K =`
/// [`MAX_STIFFENING_MODES`] (see [`super::foreshortening`]).
pub const MAX_PAIRS: usize = MAX_STIFFENING_MODES * (MAX_STIFFENING_MODES + 1) / 2;

/// The constant data of the axial foreshortening (geometric stiffening, [`super::foreshortening`]).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Foreshortening {
    /// Whether geometric stiffening is on.
    pub on: bool,
    /// Per link, `c_p(l_i)` (1/m) of each pair: the tip moves by `sum_p c_p(l) d_j d_k`
    /// along the link axis.
    pub tip: [[f64; MAX_PAIRS]; 2],
}

/// Index of link 1's body frame R1 in [`Pose::frames`].
pub const FRAME_LINK1: usize = 0;
/// Index of the joint-2 housing frame Rt1 (tip frame of link 1).
pub const FRAME_HOUSING: usize = 1;
/// Index of link 2's body frame R2.
pub const FRAME_LINK2: usize = 2;
/// Index of the end-effector frame R3 (tip frame of link 2).
pub const FRAME_PAYLOAD: usize = 3;
/// Each link's body frame: `[FRAME_LINK1, FRAME_LINK2]`.
pub const LINK_FRAMES: [usize; 2] = [FRAME_LINK1, FRAME_LINK2];

/// The local axis of an elementary rotation of the chain.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Axis {
    X,
    Y,
}

/// The chain's six elementary rotations in order, by the local axis of each; their angles
/// are [`Geometry::angles`]: theta1, zeta1, eta1(l1), theta2, zeta2, eta2(l2) about x, x, y,
/// x, x, y (contract section 3). The pose, the pose columns and the rates all follow it.
pub(crate) const CHAIN: [Axis; 6] = [Axis::X, Axis::X, Axis::Y, Axis::X, Axis::X, Axis::Y];

/// How many of the [`CHAIN`]'s rotations make each frame of [`Pose::frames`]: R1 the first,
/// Rt1 three, R2 four, R3 all six.
pub(crate) const FRAME_DEPTH: [usize; 4] = [1, 3, 4, 6];

/// For each of the [`CHAIN`]'s rotations, the frame of [`Pose::frames`] that holds its
/// spatial axis: the one it ends, else the one it starts (its local axis is the same column
/// in both). Derived from [`FRAME_DEPTH`] when compiling; a rotation that neither starts nor
/// ends a stored frame fails the build.
pub(crate) const AXIS_FRAME: [usize; 6] = axis_frames();

const fn axis_frames() -> [usize; 6] {
    let mut out = [0; 6];
    let mut k = 0;
    while k < 6 {
        let (mut ends, mut starts) = (usize::MAX, usize::MAX);
        let mut f = 0;
        while f < FRAME_DEPTH.len() {
            if FRAME_DEPTH[f] == k + 1 {
                ends = f;
            }
            if FRAME_DEPTH[f] == k {
                starts = f;
            }
            f += 1;
        }
        out[k] = if ends != usize::MAX {
            ends
        } else if starts != usize::MAX {
            starts
        } else {
            panic!("every chain rotation starts or ends a stored frame")
        };
        k += 1;
    }
    out
}

impl Axis {
    /// The axis's column in a frame: 0 for x, 1 for y.
    pub(crate) fn column(self) -> usize {
        match self {
            Axis::X => 0,
            Axis::Y => 1,
        }
    }

    /// `R ROT(a)` given `(sin a, cos a)`.
    pub(crate) fn turn<D: Real>(self, r: &Matrix3<D>, (s, co): (D, D)) -> Matrix3<D> {
        match self {
            Axis::X => mul_rot_x(r, s, co),
            Axis::Y => mul_rot_y(r, s, co),
        }
    }

    /// `ROT(a)^T v` given `(sin a, cos a)`: `v` in the axes of the turned frame.
    pub(crate) fn unturn<D: Real>(self, (s, co): (D, D), v: &Vector3<D>) -> Vector3<D> {
        match self {
            Axis::X => rot_x_transpose_mul(s, co, v),
            Axis::Y => rot_y_transpose_mul(s, co, v),
        }
    }

    /// `rate` times the axis's unit vector.
    pub(crate) fn along<D: Real>(self, rate: D) -> Vector3<D> {
        let z = D::zero();
        match self {
            Axis::X => Vector3::new(rate, z, z),
            Axis::Y => Vector3::new(z, rate, z),
        }
    }
}
/// Number of link objects per link at most: origin, axis, one per bending mode and,
/// with geometric stiffening, one per product of two bending coordinates.
pub const MAX_OBJECTS: usize = 2 + MAX_MODES_PER_FIELD + MAX_PAIRS;

/// The constant geometry kinematics needs: lengths and tip values of the shapes.
#[derive(Clone, Debug, PartialEq)]
pub struct Geometry {
    /// Coordinate layout.
    pub layout: Layout,
    /// Link lengths l1, l2 (m).
    pub length: [f64; 2],
    /// Bending shape values at the tip, phi_ik(l_i) (1 for tip-normalized shapes).
    pub bend_tip: [[f64; MAX_MODES_PER_FIELD]; 2],
    /// Bending shape slopes at the tip, phi_ik'(l_i) (1/m).
    pub bend_slope: [[f64; MAX_MODES_PER_FIELD]; 2],
    /// Torsion shape values at the tip, gamma_ik(l_i).
    pub twist_tip: [[f64; MAX_MODES_PER_FIELD]; 2],
    /// Payload centre of gravity in the end-effector frame, e (m).
    pub payload_offset: [f64; 3],
    /// Axial foreshortening of the bending links (geometric stiffening; off by default).
    pub foreshortening: Foreshortening,
    /// Number of links, 1 or 2. With one link, link 2 has no length and no mass, joint 2
    /// is locked at 0 and the end-effector frame is link 1's tip frame.
    pub links: usize,
}

/// Frames, link objects and key points of the arm at one configuration.
#[derive(Clone, Copy, Debug)]
pub struct Pose<D: Real> {
    /// R1, Rt1, R2, R3 (see the `FRAME_*` indices); columns are the frame's x, y, z axes.
    pub frames: [Matrix3<D>; 4],
    /// Per link: `[o_i, g_i, h_i1, .., h_iK, f_i1, .., f_iP]` (m; the `f` only with
    /// geometric stiffening); unused slots are zero.
    pub objects: [[Vector3<D>; MAX_OBJECTS]; 2],
    /// Per link, the same vectors in the link's body axes R_i, `R_i^T x_a`:
    /// `[0, e_y, d_i1 e_z, .., d_ij d_ik e_y, ..]` (m; the origin's slot holds 0). The
    /// body-frame columns and rates turn them (`geometric_jacobian.rs`, `rates.rs`).
    pub local: [[Vector3<D>; MAX_OBJECTS]; 2],
    /// Link tips p1, p2 (m).
    pub tips: [Vector3<D>; 2],
    /// Payload centre of gravity pc (m).
    pub payload: Vector3<D>,
    /// `(sin, cos)` of the six chain [`angles`](Geometry::angles) the pose was built from.
    pub trig: [(D, D); 6],
}

impl<D: Real> Pose<D> {
    /// All zeros (frames included).
    pub fn zero() -> Self {
        let z = Vector3::zeros();
        Self {
            frames: [Matrix3::zeros(); 4],
            objects: [[z; MAX_OBJECTS]; 2],
            local: [[z; MAX_OBJECTS]; 2],
            tips: [z; 2],
            payload: z,
            trig: [(D::zero(), D::zero()); 6],
        }
    }
}

impl Geometry {
    /// Tip slope zeta_i = w_i'(l_i) (rad) and tip twist eta_i(l_i) (rad) of a link.
    pub fn tip_angles<D: Real>(&self, link: usize, q: &[D]) -> (D, D) {
        let lay = &self.layout;
        let mut slope = c::<D>(0.0);
        for k in 0..lay.bending[link] {
            slope += q[lay.bend(link, k)] * self.bend_slope[link][k];
        }
        let mut twist = c::<D>(0.0);
        for k in 0..lay.torsion[link] {
            twist += q[lay.twist(link, k)] * self.twist_tip[link][k];
        }
        (slope, twist)
    }

    /// Tip deflection w_i(l_i) (m) of a link.
    pub fn tip_deflection<D: Real>(&self, link: usize, q: &[D]) -> D {
        let lay = &self.layout;
        let mut w = c::<D>(0.0);
        for k in 0..lay.bending[link] {
            w += q[lay.bend(link, k)] * self.bend_tip[link][k];
        }
        w
    }

    /// Link objects of link `link` in frame `r` with origin `origin`; returns the tip.
    fn link_objects<D: Real>(
        &self,
        link: usize,
        q: &[D],
        r: &Matrix3<D>,
        origin: Vector3<D>,
        out: &mut [Vector3<D>; MAX_OBJECTS],
    ) -> Vector3<D> {
        let lay = &self.layout;
        let g = r.column(1).into_owned();
        let ez = r.column(2).into_owned();
        out[0] = origin;
        out[1] = g;
        let mut tip = origin + g * c::<D>(self.length[link]);
        for k in 0..lay.bending[link] {
            let h = ez * q[lay.bend(link, k)];
            tip += h * c::<D>(self.bend_tip[link][k]);
            out[2 + k] = h;
        }
        if self.foreshortening.on {
            tip += self.foreshortening_objects(link, q, &g, out);
        }
        tip
    }

    /// The six rotation angles of the chain at q, all linear in q:
    /// `[theta1, zeta1, eta1(l1), theta2, zeta2, eta2(l2)]` (rad).
    pub fn angles<D: Real>(&self, q: &[D]) -> [D; 6] {
        let (z1, e1) = self.tip_angles(0, q);
        let (z2, e2) = self.tip_angles(1, q);
        [q[0], z1, e1, q[1], z2, e2]
    }

    /// Derivative of each of the six [`angles`](Self::angles) with respect to q_j.
    pub fn angle_gradient(&self, j: usize) -> [f64; 6] {
        let lay = &self.layout;
        let mut g = [0.0; 6];
        if j < 2 {
            g[3 * j] = 1.0;
        }
        for l in 0..2 {
            for k in 0..lay.bending[l] {
                if lay.bend(l, k) == j {
                    g[3 * l + 1] = self.bend_slope[l][k];
                }
            }
            for k in 0..lay.torsion[l] {
                if lay.twist(l, k) == j {
                    g[3 * l + 2] = self.twist_tip[l][k];
                }
            }
        }
        g
    }

    /// The pose at configuration `q` (length `layout.dof()`).
    pub fn pose<D: Real>(&self, q: &[D]) -> Pose<D> {
        let trig = self.angles(q).map(|a| a.sin_cos());
        self.pose_with_trig(q, &trig)
    }

    /// The pose given `(sin, cos)` of the six [`angles`](Self::angles) (callers that
    /// evaluate many derivative passes compute the trigonometry once).
    pub fn pose_with_trig<D: Real>(&self, q: &[D], trig: &[(D, D); 6]) -> Pose<D> {
        let mut pose = Pose::zero();
        self.pose_into(q, trig, &mut pose);
        pose
    }

    /// [`pose_with_trig`](Self::pose_with_trig) into existing storage: writes the frames,
    /// tips, payload and the first [`object_count`](Self::object_count) objects of each
    /// link, and leaves the unused object slots as they are (callers that reuse one
    /// `Pose` for many evaluations avoid clearing and copying the fixed-capacity arrays).
    pub fn pose_into<D: Real>(&self, q: &[D], trig: &[(D, D); 6], out: &mut Pose<D>) {
        let zero = Vector3::zeros();
        let one = Matrix3::identity();
        // the frame after each number of the chain's rotations
        let mut turned = [one; 7];
        for (k, axis) in CHAIN.into_iter().enumerate() {
            turned[k + 1] = axis.turn(&turned[k], trig[k]);
        }
        out.frames = FRAME_DEPTH.map(|depth| turned[depth]);
        let [r1, _, r2, r3] = out.frames;
        let p1 = self.link_objects(0, q, &r1, zero, &mut out.objects[0]);
        let p2 = self.link_objects(1, q, &r2, p1, &mut out.objects[1]);
        for (l, local) in out.local.iter_mut().enumerate() {
            self.link_objects(l, q, &one, zero, local);
        }
        let e = Vector3::new(
            c::<D>(self.payload_offset[0]),
            c::<D>(self.payload_offset[1]),
            c::<D>(self.payload_offset[2]),
        );
        out.payload = p2 + r3 * e;
        out.tips = [p1, p2];
        out.trig = *trig;
    }

    /// Where a rigid arm at the same joint angles would put the payload CG (m).
    pub fn rigid_payload_position<D: Real>(&self, theta1: D, theta2: D) -> Vector3<D> {
        let (s1, c1) = theta1.sin_cos();
        let r1 = mul_rot_x(&Matrix3::identity(), s1, c1);
        let (s2, c2) = theta2.sin_cos();
        let r2 = mul_rot_x(&r1, s2, c2);
        let e = Vector3::new(
            c::<D>(self.payload_offset[0]),
            c::<D>(self.payload_offset[1]),
            c::<D>(self.payload_offset[2]),
        );
        r1.column(1) * c::<D>(self.length[0]) + r2.column(1) * c::<D>(self.length[1]) + r2 * e
    }
}
