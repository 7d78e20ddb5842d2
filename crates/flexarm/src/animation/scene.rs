//! What a drawing of the arm needs at each frame, computed from the model's own
//! kinematics ([`ArmModel::section`], [`Pose`](flexarm_core::model::kinematics::Pose)):
//! the rigid arm at the same joint angles, the elastic displacement of each centre-line
//! point from it, the twist of each section, the payload box and the joint-2 housing.
//!
//! Drawings magnify the elastic part: a point is drawn at `rigid + X * (actual - rigid)`
//! and a section twisted by `X * eta`, with one exaggeration factor X per run
//! ([`Scene::exaggeration`]) chosen so that the largest elastic displacement is visible.

use flexarm_core::model::arm::ArmModel;
use flexarm_core::model::kinematics::{FRAME_LINK1, FRAME_LINK2, FRAME_PAYLOAD};
use flexarm_core::sim::Sample;

/// Centre-line points drawn per link (evenly spaced, both ends included).
pub const NODES: usize = 11;

/// Largest drawn elastic displacement as a fraction of the reach l1 + l2.
const VISIBLE_FRACTION: f64 = 0.15;

/// A 3-vector (m or dimensionless).
pub type V3 = [f64; 3];

/// One link at one frame.
#[derive(Clone, Debug, PartialEq)]
pub struct LinkFrame {
    /// Centre-line points of the rigid arm (m).
    pub rigid: [V3; NODES],
    /// Elastic displacement of each point, actual minus rigid (m).
    pub elastic: [V3; NODES],
    /// Twist eta(y) of each section (rad).
    pub twist: [f64; NODES],
    /// x axis (joint-axis direction) of the rigid link frame.
    pub x_axis: V3,
    /// z axis (in the plane of motion) of the rigid link frame.
    pub z_axis: V3,
}

/// The arm at one frame.
#[derive(Clone, Debug, PartialEq)]
pub struct Frame {
    /// Time (s).
    pub t: f64,
    /// Links 1 and 2.
    pub links: [LinkFrame; 2],
    /// Payload centre of gravity of the rigid arm (m).
    pub payload_rigid: V3,
    /// Its elastic displacement (m).
    pub payload_elastic: V3,
    /// Axes of the actual end-effector frame R3 (columns x, y, z).
    pub payload_axes: [V3; 3],
    /// End-effector elastic deviation |pc - pc_rigid| (m).
    pub ee_dev: f64,
}

/// Every frame of a run, with what the drawings share.
#[derive(Clone, Debug, PartialEq)]
pub struct Scene {
    /// Frames at the frame rate.
    pub frames: Vec<Frame>,
    /// Frames per second of simulated time.
    pub fps: f64,
    /// Exaggeration factor X of the elastic displacements (>= 1, a 1-2-5 number).
    pub exaggeration: f64,
    /// Largest elastic displacement of any drawn point (m).
    pub max_elastic: f64,
    /// Link lengths (m).
    pub lengths: [f64; 2],
    /// Half edge lengths of the payload box along R3's x, y, z (m).
    pub payload_half: V3,
    /// Payload mass (kg).
    pub payload_mass: f64,
}

fn v(x: nalgebra::Vector3<f64>) -> V3 {
    [x[0], x[1], x[2]]
}

fn col(m: &nalgebra::Matrix3<f64>, j: usize) -> V3 {
    [m[(0, j)], m[(1, j)], m[(2, j)]]
}

/// The largest 1-2-5 number not above `x` (1 for `x` < 1).
pub fn one_two_five(x: f64) -> f64 {
    if !x.is_finite() || x < 1.0 {
        return 1.0;
    }
    let p = 10f64.powf(x.log10().floor());
    [5.0, 2.0, 1.0]
        .into_iter()
        .map(|m| m * p)
        .find(|&c| c <= x)
        .unwrap_or(p)
}

/// Half edges of a homogeneous box with the payload's mass and principal moments
/// (kg m^2); a point or degenerate payload is drawn as a cube of 4 % of `reach`.
fn payload_box(model: &ArmModel, reach: f64) -> V3 {
    let p = &model.params.payload;
    let i = p.principal_moments();
    let cube = [0.02 * reach; 3];
    if p.mass <= 0.0 {
        return cube;
    }
    // I_x = m (b^2 + c^2) / 12, ... so a^2 = 6 (I_y + I_z - I_x) / m.
    let sq = |a: f64, b: f64, c: f64| 6.0 * (b + c - a) / p.mass;
    let e = [
        sq(i[0], i[1], i[2]),
        sq(i[1], i[2], i[0]),
        sq(i[2], i[0], i[1]),
    ];
    if e.iter().any(|&x| !x.is_finite() || x <= 1e-8) {
        return cube;
    }
    e.map(|x| 0.5 * x.sqrt())
}

/// Index of the sample nearest to time `t` in `samples` (sorted by time).
fn nearest(samples: &[Sample], t: f64) -> usize {
    let k = samples.partition_point(|s| s.t < t);
    if k == 0 {
        0
    } else if k >= samples.len() {
        samples.len() - 1
    } else if t - samples[k - 1].t <= samples[k].t - t {
        k - 1
    } else {
        k
    }
}

/// Frame times at `fps` over the samples' span.
pub fn frame_times(samples: &[Sample], fps: f64) -> Vec<f64> {
    let (Some(a), Some(b)) = (samples.first(), samples.last()) else {
        return Vec::new();
    };
    let n = ((b.t - a.t) * fps + 1e-9).floor() as usize + 1;
    (0..n).map(|k| a.t + k as f64 / fps).collect()
}

fn link_frame(model: &ArmModel, q: &[f64], rigid_q: &[f64], link: usize) -> LinkFrame {
    let g = &model.dynamics.geometry;
    let pose = g.pose(q);
    let rigid_pose = g.pose(rigid_q);
    let l = g.length[link];
    let mut out = LinkFrame {
        rigid: [[0.0; 3]; NODES],
        elastic: [[0.0; 3]; NODES],
        twist: [0.0; NODES],
        x_axis: [0.0; 3],
        z_axis: [0.0; 3],
    };
    for k in 0..NODES {
        let y = l * k as f64 / (NODES - 1) as f64;
        let s = model.section(&pose, q, link, y);
        let r = model.section(&rigid_pose, rigid_q, link, y);
        out.rigid[k] = v(r.position);
        out.elastic[k] = v(s.position - r.position);
        out.twist[k] = s.twist;
    }
    let rf = &rigid_pose.frames[if link == 0 { FRAME_LINK1 } else { FRAME_LINK2 }];
    out.x_axis = col(rf, 0);
    out.z_axis = col(rf, 2);
    out
}

impl Scene {
    /// The scene of a run: `states[k]` is `[q, qdot]` at `samples[k]`; frames at `fps`
    /// per second of simulated time (the nearest sample of each).
    pub fn build(model: &ArmModel, samples: &[Sample], states: &[Vec<f64>], fps: f64) -> Self {
        let n = samples.len().min(states.len());
        let samples = &samples[..n];
        let dof = model.dof();
        let mut rigid_q = vec![0.0; dof];
        let frames: Vec<Frame> = frame_times(samples, fps)
            .into_iter()
            .map(|t| {
                let k = nearest(samples, t);
                let q = &states[k][..dof];
                rigid_q[..2].copy_from_slice(&q[..2]);
                let pose = model.dynamics.geometry.pose(q);
                let obs = model.dynamics.observe(q);
                Frame {
                    t,
                    links: [
                        link_frame(model, q, &rigid_q, 0),
                        link_frame(model, q, &rigid_q, 1),
                    ],
                    payload_rigid: v(obs.rigid_end_effector),
                    payload_elastic: v(obs.end_effector - obs.rigid_end_effector),
                    payload_axes: [0, 1, 2].map(|j| col(&pose.frames[FRAME_PAYLOAD], j)),
                    ee_dev: obs.deviation(),
                }
            })
            .collect();
        let norm = |a: &V3| (a[0] * a[0] + a[1] * a[1] + a[2] * a[2]).sqrt();
        let max_elastic = frames
            .iter()
            .flat_map(|f| {
                f.links
                    .iter()
                    .flat_map(|l| l.elastic.iter())
                    .chain(std::iter::once(&f.payload_elastic))
            })
            .map(norm)
            .fold(0.0, f64::max);
        let lengths = model.dynamics.geometry.length;
        let reach = lengths[0] + lengths[1];
        let exaggeration = if max_elastic > 0.0 {
            one_two_five(VISIBLE_FRACTION * reach / max_elastic)
        } else {
            1.0
        };
        Self {
            frames,
            fps,
            exaggeration,
            max_elastic,
            lengths,
            payload_half: payload_box(model, reach),
            payload_mass: model.params.payload.mass,
        }
    }
}

/// `a + s b`.
pub fn add(a: V3, s: f64, b: V3) -> V3 {
    [a[0] + s * b[0], a[1] + s * b[1], a[2] + s * b[2]]
}

impl LinkFrame {
    /// Drawn centre-line point k at exaggeration `x` (m).
    pub fn point(&self, k: usize, x: f64) -> V3 {
        add(self.rigid[k], x, self.elastic[k])
    }

    /// Drawn direction from the centre line to the twist stripe at point k: the
    /// section's x axis turned by `x * eta` about the link axis.
    pub fn stripe_dir(&self, k: usize, x: f64) -> V3 {
        let (s, c) = (x * self.twist[k]).sin_cos();
        add(self.x_axis.map(|v| c * v), -s, self.z_axis)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn exaggeration_is_a_one_two_five_number() {
        assert_eq!(one_two_five(0.3), 1.0);
        assert_eq!(one_two_five(1.0), 1.0);
        assert_eq!(one_two_five(4.9), 2.0);
        assert_eq!(one_two_five(137.0), 100.0);
        assert_eq!(one_two_five(260.0), 200.0);
        assert_eq!(one_two_five(5000.0), 5000.0);
        assert_eq!(one_two_five(f64::INFINITY), 1.0);
    }
}
