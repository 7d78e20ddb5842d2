//! Geometric stiffening: the axial foreshortening of each bending link in the
//! kinematics (contract section 8).
//!
//! With it on, a point of link i sits at `R_i [0, y - u_i(y), w_i(y)]`,
//! `u_i(y) = 1/2 sum_jk d_ij d_ik H_jk(y)`, and everything beyond the link hangs on the
//! foreshortened tip. Each product `d_j d_k` (j <= k, [`crate::modes::slope_pairs`] order) adds the
//! link object `f_p = d_j d_k g_i` with the coefficient `c_p(y)` along the link
//! (`crate::modes::foreshortening`), so a point is
//! `o + y g + sum_k phi_k h_k + sum_p c_p(y) f_p`. The kinetic energy keeps every term
//! of this kinematics through the same constant Gram form as the other objects, and
//! the elastic energy is unchanged.

use nalgebra::Vector3;

use super::kinematics::{Geometry, MAX_OBJECTS};
use super::scalar::{c, Real};

pub use super::kinematics::{Foreshortening, MAX_PAIRS};
pub use super::spec::MAX_STIFFENING_MODES;

/// The modes `(j, k)` of pair `p` among `modes` bending modes.
fn pair(modes: usize, p: usize) -> (usize, usize) {
    slope_pairs_fixed(modes)[p]
}

/// [`crate::modes::slope_pairs`] without allocation (up to [`MAX_STIFFENING_MODES`] modes).
pub(crate) fn slope_pairs_fixed(modes: usize) -> [(usize, usize); MAX_PAIRS] {
    let mut out = [(0, 0); MAX_PAIRS];
    let mut p = 0;
    for j in 0..modes.min(MAX_STIFFENING_MODES) {
        for k in j..modes.min(MAX_STIFFENING_MODES) {
            out[p] = (j, k);
            p += 1;
        }
    }
    out
}

impl Geometry {
    /// Number of foreshortening objects of link `link` (0 when stiffening is off).
    pub fn pair_count(&self, link: usize) -> usize {
        let nb = self.layout.bending[link];
        if self.foreshortening.on {
            nb * (nb + 1) / 2
        } else {
            0
        }
    }

    /// Number of link objects of link `link`: origin, axis, bending vectors, foreshortening.
    pub fn object_count(&self, link: usize) -> usize {
        2 + self.layout.bending[link] + self.pair_count(link)
    }

    /// Writes the foreshortening objects `d_j d_k g` of link `link` after its bending
    /// vectors and returns their contribution to the tip, `-u(l) g` (m).
    pub(crate) fn foreshortening_objects<D: Real>(
        &self,
        link: usize,
        q: &[D],
        g: &Vector3<D>,
        out: &mut [Vector3<D>; MAX_OBJECTS],
    ) -> Vector3<D> {
        let nb = self.layout.bending[link];
        let mut tip = Vector3::zeros();
        let pairs = slope_pairs_fixed(nb);
        for (p, &(j, k)) in pairs.iter().enumerate().take(self.pair_count(link)) {
            let lay = &self.layout;
            let f = g * (q[lay.bend(link, j)] * q[lay.bend(link, k)]);
            tip += f * c::<D>(self.foreshortening.tip[link][p]);
            out[2 + nb + p] = f;
        }
        tip
    }

    /// Tip foreshortening `u_i(l_i) = 1/2 int_0^l w_i'^2` (m) of link `link`; 0 when off.
    pub fn tip_foreshortening<D: Real>(&self, link: usize, q: &[D]) -> D {
        let lay = &self.layout;
        let mut u = c::<D>(0.0);
        for p in 0..self.pair_count(link) {
            let (j, k) = pair(lay.bending[link], p);
            u -= q[lay.bend(link, j)] * q[lay.bend(link, k)] * self.foreshortening.tip[link][p];
        }
        u
    }

    /// Derivative of the foreshortening object `p` of link `link` with respect to the
    /// bending coordinate of mode `m` of that link, as a multiple of the link axis:
    /// `d(d_j d_k)/d d_m` (m).
    pub(crate) fn pair_rate<D: Real>(&self, link: usize, p: usize, m: usize, q: &[D]) -> D {
        let lay = &self.layout;
        let (j, k) = pair(lay.bending[link], p);
        let mut r = c::<D>(0.0);
        if j == m {
            r += q[lay.bend(link, k)];
        }
        if k == m {
            r += q[lay.bend(link, j)];
        }
        r
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::modes::slope_pairs;

    #[test]
    fn fixed_pairs_match_the_modes_order() {
        for n in 0..=MAX_STIFFENING_MODES {
            let v = slope_pairs(n);
            assert_eq!(&slope_pairs_fixed(n)[..v.len()], &v[..]);
        }
        assert_eq!(MAX_PAIRS, 10);
    }
}
