//! Which coordinates each part of the pose depends on (the sparsity of the pose Jacobian).
//!
//! The six chain angles are linear in q with the constant gradients of
//! [`Geometry::angle_gradient`] (theta_i on joint i, the tip slope zeta_l on link l's
//! bending coordinates, the tip twist eta_l on its torsion coordinates), and a frame
//! depends on q only through the angles of the rotations before it. So column j of a
//! frame's angular rate is exactly zero unless one of those angles has a non-zero
//! derivative along q_j; a link's objects also move with the bending coordinates of that
//! link and (through the link-2 origin, link 1's tip) of the first link. The assembly of M
//! and h skips the exactly-zero columns: link 1 is moved by theta1 and its own bending
//! only, the housing frame not by joint 2, link 2 not by its own torsion.
//! Skipping a product with an exact zero leaves every sum unchanged.

use super::kinematics::{Geometry, FRAME_HOUSING, FRAME_LINK1, FRAME_LINK2, FRAME_PAYLOAD};

/// Bit `j` set where coordinate q_j moves the quantity (at most [`MAX_DOF`](super::inertia::MAX_DOF) <= 32 bits).
pub type Mask = u32;

/// The coordinates each pose quantity depends on.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Support {
    /// Per frame (`FRAME_*` order), the coordinates its body angular rate depends on.
    pub frames: [Mask; 4],
    /// Per link, the coordinates its objects (origin, axis, bending, foreshortening) move with.
    pub links: [Mask; 2],
    /// The coordinates the payload CG moves with.
    pub payload: Mask,
    /// Per link, the torsion rate vector `[Omega_y, adot_1..]`'s coordinates.
    pub torsion: [Mask; 2],
}

/// Iterates over the set bits of a mask in increasing order.
#[derive(Clone, Copy, Debug)]
pub struct Bits(pub Mask);

impl Iterator for Bits {
    type Item = usize;
    #[inline]
    fn next(&mut self) -> Option<usize> {
        if self.0 == 0 {
            return None;
        }
        let j = self.0.trailing_zeros() as usize;
        self.0 &= self.0 - 1;
        Some(j)
    }
}

/// The bits of `mask` at positions `<= j` (the coordinates of a lower-triangle row).
#[inline]
pub fn up_to(mask: Mask, j: usize) -> Mask {
    mask & (((2u64 << j) - 1) as Mask)
}

fn bits(first: usize, count: usize) -> Mask {
    (((1u64 << count) - 1) << first) as Mask
}

impl Geometry {
    /// The support of every pose quantity at this geometry (the same at every q). From the
    /// layout alone: bending coordinate d_lk moves the tip slope zeta_l, torsion coordinate
    /// a_lk the tip twist eta_l ([`angle_gradient`](Self::angle_gradient)); a zero shape
    /// value at the tip only makes a column inside the support zero too.
    pub fn support(&self) -> Support {
        let lay = &self.layout;
        let bend = |l: usize| bits(lay.bend(l, 0), lay.bending[l]);
        let twist = |l: usize| bits(lay.twist(l, 0), lay.torsion[l]);
        let theta = |i: usize| 1 << lay.theta(i);
        // The chain angles in order: theta1, zeta1, eta1 | theta2 | zeta2, eta2.
        let link1 = theta(0);
        let housing = link1 | bend(0) | twist(0);
        let link2 = housing | theta(1);
        let payload = link2 | bend(1) | twist(1);
        let mut frames = [0; 4];
        frames[FRAME_LINK1] = link1;
        frames[FRAME_HOUSING] = housing;
        frames[FRAME_LINK2] = link2;
        frames[FRAME_PAYLOAD] = payload;
        Support {
            frames,
            links: [link1 | bend(0), link2 | bend(1)],
            payload,
            torsion: [link1 | twist(0), link2 | twist(1)],
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::arm::ArmModel;
    use crate::model::spec::{ModelKind, ModelSpec};
    use crate::params::presets;

    /// Every column outside a support is exactly zero, and the supports of TFTFEL leave out
    /// what the structure says they do.
    #[test]
    fn columns_outside_the_support_are_zero() {
        for kind in ModelKind::ALL {
            for stiff in [false, true] {
                let spec = ModelSpec::new(kind).with_modes(2).with_stiffening(stiff);
                let m = ArmModel::new(&presets::thesis(), &spec, [0.3, -0.4]).unwrap();
                let g = &m.dynamics.geometry;
                let n = m.dof();
                let q: Vec<f64> = (0..n)
                    .map(|i| if i < 2 { 0.7 - 1.3 * i as f64 } else { 0.02 })
                    .collect();
                let mut cols = vec![crate::model::jacobians::PoseTangent::zero(); n];
                g.pose_columns(&g.pose(&q), &q, &mut cols);
                let s = g.support();
                for (j, col) in cols.iter().enumerate() {
                    let off = |mask: Mask| mask & (1 << j) == 0;
                    for f in 0..4 {
                        if off(s.frames[f]) {
                            assert_eq!(col.omega[f].norm(), 0.0, "{kind} frame {f} column {j}");
                        }
                    }
                    for l in 0..2 {
                        if off(s.links[l]) {
                            let objects = &col.objects[l][..g.object_count(l)];
                            assert!(objects.iter().all(|v| v.norm() == 0.0), "{kind} {l} {j}");
                        }
                    }
                    if off(s.payload) {
                        assert_eq!(col.payload.norm(), 0.0, "{kind} payload column {j}");
                    }
                }
                if kind == ModelKind::Tftfel {
                    assert_eq!(s.links[0].count_ones(), 3);
                    assert_eq!(s.links[1].count_ones() as usize, n - 2);
                    assert_eq!(s.frames[FRAME_HOUSING].count_ones(), 5);
                }
            }
        }
    }

    #[test]
    fn bits_list_the_set_bits() {
        assert_eq!(Bits(0b1011_0010).collect::<Vec<_>>(), [1, 4, 5, 7]);
        assert_eq!(up_to(0b1011_0010, 4), 0b1_0010);
        assert_eq!(up_to(Mask::MAX, 31), Mask::MAX);
    }
}
