//! Mass matrix and bias forces from the kinetic and potential energy.
//!
//! With `T = 1/2 qdot^T M(q) qdot`, Lagrange's equations read
//! `M qddot + h = Q`. Every kinetic-energy term of contract section 4 has one
//! of three forms, and for each the Lagrange terms follow exactly:
//!
//! * a constant-coefficient quadratic form in the rates of configuration
//!   quantities x_a(q) (link translation over the link objects, housing and
//!   payload CG as point masses): `T = 1/2 sum G_ab xdot_a . xdot_b` gives
//!   `M_jk = sum G_ab x_a,j . x_b,k` and `h_j = sum G_ab x_a,j . xddot_b|qddot=0`;
//! * a rigid body with constant body-frame inertia I (payload, housing):
//!   `M_jk = Omega_j^T I Omega_k`, `h_j = Omega_j . (I Omegadot_b + Omega x I Omega)`;
//! * the torsion of a link, `1/2 int rhoIp (etadot + Omega_y)^2 dy`: each section is a
//!   rigid body of inertia rhoIp dy about the link axis, and Euler's equations
//!   for it integrate to the modal form used below.
//!
//! The link objects' columns and accelerations come in their link's body axes
//! ([`PoseTangent::objects`]), where a turning vector keeps the zeros of its body
//! components; the dot products are those of the world vectors.
//!
//! The derivatives of the kinematics are exact (dual numbers), so M and h are
//! the exact Lagrange terms; the tests check them against the Hessian of the
//! Lagrangian and the textbook rigid two-link equations.

use nalgebra::{DMatrix, DVector, Matrix3, Vector3};

use super::inertia::{ElasticData, MassData};
use super::jacobians::{PoseRates, PoseTangent};
use super::kinematics::{Geometry, FRAME_LINK1, FRAME_LINK2, LINK_FRAMES, MAX_OBJECTS};
use super::scalar::{c, Real};
use super::spec::MAX_MODES_PER_FIELD;
use super::support::{up_to, Bits, Mask};

/// Selects one point's vector from a pose tangent.
type PointOf<S> = fn(&PoseTangent<S>) -> Vector3<S>;

/// Scratch space and results of one evaluation; allocated once per model and size.
#[derive(Clone, Debug)]
pub struct Terms<S: Real> {
    /// Mass matrix M(q) (n x n, SI per coordinate pair).
    pub mass: DMatrix<S>,
    /// Coriolis and centripetal forces (velocity-quadratic part of h).
    pub coriolis: DVector<S>,
    /// Gravity forces dV_g/dq.
    pub gravity: DVector<S>,
    /// Elastic forces K q.
    pub elastic: DVector<S>,
    /// Damping forces C qdot.
    pub damping: DVector<S>,
    cols: Vec<PoseTangent<S>>,
    weighted: Vec<[Vector3<S>; MAX_OBJECTS]>,
    rates: PoseRates<S>,
}

impl<S: Real> Terms<S> {
    /// Workspace for a model with `n` coordinates.
    pub fn new(n: usize) -> Self {
        let z = S::zero();
        Self {
            mass: DMatrix::from_element(n, n, z),
            coriolis: DVector::from_element(n, z),
            gravity: DVector::from_element(n, z),
            elastic: DVector::from_element(n, z),
            damping: DVector::from_element(n, z),
            cols: vec![PoseTangent::zero(); n],
            weighted: vec![[Vector3::zeros(); MAX_OBJECTS]; n],
            rates: PoseRates::zero(),
        }
    }

    /// Number of coordinates this workspace is sized for.
    pub fn dof(&self) -> usize {
        self.cols.len()
    }

    /// The pose-column and pose-motion scratch (for [`inverse_dynamics`](super::inverse_dynamics::inverse_dynamics)).
    pub(crate) fn scratch(&mut self) -> (&mut [PoseTangent<S>], &mut PoseRates<S>) {
        (&mut self.cols, &mut self.rates)
    }

    /// Total bias force h = coriolis + gravity + elastic + damping, into `out`.
    pub fn bias_into(&self, out: &mut DVector<S>) {
        for i in 0..self.dof() {
            out[i] = self.coriolis[i] + self.gravity[i] + self.elastic[i] + self.damping[i];
        }
    }
}

/// Evaluates M, the Coriolis, gravity, elastic and damping forces at (q, qdot).
pub fn evaluate<S: Real>(
    geo: &Geometry,
    md: &MassData,
    ed: &ElasticData,
    gravity: f64,
    q: &[S],
    qd: &[S],
    t: &mut Terms<S>,
) {
    assemble(geo, md, ed, gravity, q, qd, t, true);
}

/// Like [`evaluate`] without the mass matrix (for derivatives along qdot, which
/// leave M unchanged): only the forces are accumulated.
pub fn evaluate_forces<S: Real>(
    geo: &Geometry,
    md: &MassData,
    ed: &ElasticData,
    gravity: f64,
    q: &[S],
    qd: &[S],
    t: &mut Terms<S>,
) {
    assemble(geo, md, ed, gravity, q, qd, t, false);
}

/// Accumulates M (when `with_mass`) and the forces from the columns in `t.cols`.
#[allow(clippy::too_many_arguments)]
fn assemble<S: Real>(
    geo: &Geometry,
    md: &MassData,
    ed: &ElasticData,
    gravity: f64,
    q: &[S],
    qd: &[S],
    t: &mut Terms<S>,
    with_mass: bool,
) {
    let n = t.dof();
    let trig = geo.angles(q).map(|a| a.sin_cos());
    geo.pose_rates_into(q, qd, &trig, &mut t.rates);
    geo.pose_columns(&t.rates.pose, q, &mut t.cols);
    let rates = &t.rates;
    t.mass.fill(S::zero());
    t.coriolis.fill(S::zero());
    t.gravity.fill(S::zero());
    let g = c::<S>(gravity);
    let lay = &geo.layout;
    let support = geo.support();

    // Link translation: constant Gram form over the link objects, over the columns
    // that move the link (the others are zero), in the link's body axes (the dot products
    // are those of the world vectors; the body columns keep more zeros). Gravity:
    // `g sum_a G_0a x_a,j . e_Z`, with `e_Z` in body axes.
    for (l, f) in LINK_FRAMES.into_iter().enumerate() {
        let na = geo.object_count(l);
        let gram = &md.link_gram[l];
        let bias = &rates.bias.objects[l][..na];
        let up = rates.pose.frames[f].row(2).transpose();
        let mask = support.links[l];
        for j in Bits(mask) {
            let x = &t.cols[j].objects[l][..na];
            let wj = &mut t.weighted[j][..na];
            let mut cor = S::zero();
            for (a, (w, row)) in wj.iter_mut().zip(gram).enumerate() {
                let mut y = Vector3::zeros();
                for (xb, gab) in x.iter().zip(&row[..na]) {
                    y += xb * c::<S>(*gab);
                }
                *w = y;
                cor += y.dot(&bias[a]);
            }
            t.coriolis[j] += cor;
            t.gravity[j] += wj[0].dot(&up) * g;
        }
        if !with_mass {
            continue;
        }
        for j in Bits(mask) {
            let wj = &t.weighted[j][..na];
            for k in Bits(up_to(mask, j)) {
                let xk = &t.cols[k].objects[l][..na];
                let mut s = S::zero();
                for (w, x) in wj.iter().zip(xk) {
                    s += w.dot(x);
                }
                t.mass[(j, k)] += s;
            }
        }
    }

    // Point masses: housing at p1 (= origin of link 2, moved like link 1; in link 2's body
    // axes) and payload CG (world axes), each with the vertical in its axes.
    let points: [(f64, PointOf<S>, Mask, Vector3<S>); 2] = [
        (
            md.housing_mass,
            |p| p.objects[1][0],
            support.links[0],
            rates.pose.frames[FRAME_LINK2].row(2).transpose(),
        ),
        (
            md.payload_mass,
            |p| p.payload,
            support.payload,
            Vector3::z(),
        ),
    ];
    for (mass, get, mask, up) in points {
        let acc = get(&rates.bias);
        for j in Bits(mask) {
            let xj = get(&t.cols[j]);
            t.coriolis[j] += xj.dot(&acc) * mass;
            t.gravity[j] += xj.dot(&up) * (g * mass);
            if !with_mass {
                continue;
            }
            for k in Bits(up_to(mask, j)) {
                t.mass[(j, k)] += xj.dot(&get(&t.cols[k])) * mass;
            }
        }
    }

    // Rigid rotations: housing about its x axis, payload with its full tensor.
    for (f, inertia) in md.rigid_bodies() {
        if inertia == Matrix3::zeros() {
            continue; // a point mass (the fall's housing and payload): every term is 0
        }
        let i_s = inertia.map(c::<S>);
        let w = rates.velocity.omega[f];
        let euler = i_s * rates.bias.omega[f] + w.cross(&(i_s * w));
        let mask = support.frames[f];
        for j in Bits(mask) {
            let wj = t.cols[j].omega[f];
            t.coriolis[j] += wj.dot(&euler);
            if !with_mass {
                continue;
            }
            let iwj = i_s * wj;
            for k in Bits(up_to(mask, j)) {
                t.mass[(j, k)] += iwj.dot(&t.cols[k].omega[f]);
            }
        }
    }

    // Torsion of each link: u = [Omega_y, adot_1..adot_K], T = 1/2 u^T Gt u.
    for (l, f) in [(0, FRAME_LINK1), (1, FRAME_LINK2)] {
        let nt = lay.torsion[l];
        let gt = &md.torsion_gram[l];
        let w = rates.velocity.omega[f];
        let mut u = [S::zero(); MAX_MODES_PER_FIELD + 1];
        u[0] = w.y;
        for k in 0..nt {
            u[1 + k] = qd[lay.twist(l, k)];
        }
        let mut spin = S::zero(); // (Gt u)_0
        for (b, ub) in u.iter().enumerate().take(nt + 1) {
            spin += *ub * gt[0][b];
        }
        let gyro = w.cross(&Vector3::y()); // Omega x e_y
                                           // U_a,j = du_a/dqdot_j: [Omega_j,y, 1 if j is this link's k-th twist coordinate].
        let first = lay.twist(l, 0);
        let twist_of = |j: usize| (first..first + nt).contains(&j).then(|| j - first);
        let mask = support.torsion[l];
        for j in Bits(mask) {
            let wy = t.cols[j].omega[f].y;
            let tj = twist_of(j);
            let mut vj = [S::zero(); MAX_MODES_PER_FIELD + 1];
            for a in 0..=nt {
                vj[a] = wy * gt[a][0];
                if let Some(k) = tj {
                    vj[a] += c::<S>(gt[a][1 + k]);
                }
            }
            t.coriolis[j] += vj[0] * rates.bias.omega[f].y + t.cols[j].omega[f].dot(&gyro) * spin;
            if !with_mass {
                continue;
            }
            for k in Bits(up_to(mask, j)) {
                let mut m = vj[0] * t.cols[k].omega[f].y;
                if let Some(kk) = twist_of(k) {
                    m += vj[1 + kk];
                }
                t.mass[(j, k)] += m;
            }
        }
    }

    // Reflected rotor and hub inertias, then symmetrize.
    t.mass[(0, 0)] += c::<S>(md.joint_inertia[0]);
    t.mass[(1, 1)] += c::<S>(md.joint_inertia[1]);
    for j in 0..n {
        for k in 0..j {
            t.mass[(k, j)] = t.mass[(j, k)];
        }
    }
    elastic_forces(geo, ed, q, qd, t);
}

/// Elastic K q and damping C qdot on the elastic coordinates.
fn elastic_forces<S: Real>(geo: &Geometry, ed: &ElasticData, q: &[S], qd: &[S], t: &mut Terms<S>) {
    let lay = &geo.layout;
    t.elastic.fill(S::zero());
    for l in 0..2 {
        for (count, stiff, index) in [
            (
                lay.bending[l],
                &ed.bending[l],
                Geometry::bend_index as fn(&Geometry, usize, usize) -> usize,
            ),
            (lay.torsion[l], &ed.torsion[l], Geometry::twist_index),
        ] {
            for j in 0..count {
                let mut f = S::zero();
                for k in 0..count {
                    f += q[index(geo, l, k)] * stiff[j][k];
                }
                t.elastic[index(geo, l, j)] = f;
            }
        }
    }
    for i in 0..t.dof() {
        t.damping[i] = qd[i] * ed.damping[i];
    }
}

impl Geometry {
    fn bend_index(&self, l: usize, k: usize) -> usize {
        self.layout.bend(l, k)
    }
    fn twist_index(&self, l: usize, k: usize) -> usize {
        self.layout.twist(l, k)
    }
}
