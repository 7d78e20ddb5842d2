//! A fixed perspective camera for the animation: looks at the middle of the arm's
//! workspace from the +X side (the joint axes' direction), a little above and to the
//! side, so the motion plane (Y, Z) is seen nearly face on and twists and out-of-plane
//! motion show as depth.

use super::scene::{add, Scene, V3};

fn dot(a: V3, b: V3) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

fn cross(a: V3, b: V3) -> V3 {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}

fn unit(a: V3) -> V3 {
    let n = dot(a, a).sqrt();
    [a[0] / n, a[1] / n, a[2] / n]
}

/// Perspective projection onto an image, fitted so that every drawn point of a scene
/// stays inside it.
#[derive(Clone, Debug, PartialEq)]
pub struct Camera {
    eye: V3,
    right: V3,
    up: V3,
    fwd: V3,
    /// Pixels per unit of the normalized image plane.
    scale: f64,
    /// Pixel position of the optical axis.
    centre: (f64, f64),
    /// Pixels per metre at the target's depth.
    pub pixels_per_metre: f64,
}

/// Direction from the target to the eye (X out of the motion plane, Z up).
const VIEW: V3 = [1.0, -0.45, 0.5];

impl Camera {
    /// The camera for `scene` drawn at its exaggeration on a `size` = (width, height)
    /// pixel image with `margin` pixels left free on every side.
    pub fn fit(scene: &Scene, size: (u32, u32), margin: f64) -> Self {
        let x = scene.exaggeration;
        let mut pts: Vec<V3> = vec![[0.0; 3]];
        for f in &scene.frames {
            for l in &f.links {
                pts.extend((0..l.rigid.len()).map(|k| l.point(k, x)));
            }
            pts.push(add(f.payload_rigid, x, f.payload_elastic));
        }
        let (mut lo, mut hi) = ([f64::INFINITY; 3], [f64::NEG_INFINITY; 3]);
        for p in &pts {
            for j in 0..3 {
                lo[j] = lo[j].min(p[j]);
                hi[j] = hi[j].max(p[j]);
            }
        }
        let target = [0, 1, 2].map(|j| 0.5 * (lo[j] + hi[j]));
        let radius = (0..3)
            .map(|j| (hi[j] - lo[j]).powi(2))
            .sum::<f64>()
            .sqrt()
            .max(0.1);
        let back = unit(VIEW);
        let eye = add(target, 2.5 * radius, back);
        let fwd = [-back[0], -back[1], -back[2]];
        let right = unit(cross(fwd, [0.0, 0.0, 1.0]));
        let up = cross(right, fwd);
        let mut cam = Self {
            eye,
            right,
            up,
            fwd,
            scale: 1.0,
            centre: (0.0, 0.0),
            pixels_per_metre: 1.0,
        };
        let (mut u0, mut u1, mut v0, mut v1) = (
            f64::INFINITY,
            f64::NEG_INFINITY,
            f64::INFINITY,
            f64::NEG_INFINITY,
        );
        for p in &pts {
            let (u, v, _) = cam.plane(*p);
            u0 = u0.min(u);
            u1 = u1.max(u);
            v0 = v0.min(v);
            v1 = v1.max(v);
        }
        let (w, h) = (size.0 as f64 - 2.0 * margin, size.1 as f64 - 2.0 * margin);
        cam.scale = (w / (u1 - u0).max(1e-9)).min(h / (v1 - v0).max(1e-9));
        cam.centre = (
            size.0 as f64 / 2.0 - cam.scale * 0.5 * (u0 + u1),
            size.1 as f64 / 2.0 + cam.scale * 0.5 * (v0 + v1),
        );
        cam.pixels_per_metre = cam.scale / (2.5 * radius);
        cam
    }

    /// Normalized image-plane coordinates (right, up) and depth (m) of `p`.
    fn plane(&self, p: V3) -> (f64, f64, f64) {
        let d = add(p, -1.0, self.eye);
        let z = dot(d, self.fwd).max(1e-6);
        (dot(d, self.right) / z, dot(d, self.up) / z, z)
    }

    /// Pixel position (x right, y down) and depth (m) of point `p` (m).
    pub fn project(&self, p: V3) -> (f64, f64, f64) {
        let (u, v, z) = self.plane(p);
        (
            self.centre.0 + self.scale * u,
            self.centre.1 - self.scale * v,
            z,
        )
    }

    /// Whether a face with outward normal `n` at point `p` faces the camera.
    pub fn faces(&self, p: V3, n: V3) -> bool {
        dot(n, add(self.eye, -1.0, p)) > 0.0
    }

    /// Depth of `p` along the viewing direction (m).
    pub fn depth(&self, p: V3) -> f64 {
        self.plane(p).2
    }
}
