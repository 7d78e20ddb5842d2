//! [`ReferenceSource`]: anything that gives both joints a reference angle, rate and
//! acceleration at each instant, as one [`Reference`].
//!
//! Implemented by the reference moves ([`Move`]) and by [`Hold`]; a controller
//! tracks any of them.

use super::{Move, Reference};

/// A reference trajectory of both joints.
///
/// Implemented by the reference moves of this module and by [`Hold`].
pub trait ReferenceSource {
    /// Angle (rad), rate (rad/s) and acceleration (rad/s^2) of both joints at time `t` (s).
    fn reference(&self, t: f64) -> Reference;
}

impl<T: ReferenceSource + ?Sized> ReferenceSource for &T {
    fn reference(&self, t: f64) -> Reference {
        (**self).reference(t)
    }
}

impl<T: ReferenceSource + ?Sized> ReferenceSource for Box<T> {
    fn reference(&self, t: f64) -> Reference {
        (**self).reference(t)
    }
}

/// Holds both joints at fixed angles (rad): zero rate and acceleration.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Hold(pub [f64; 2]);

impl ReferenceSource for Hold {
    fn reference(&self, _t: f64) -> Reference {
        Reference {
            angle: self.0,
            rate: [0.0; 2],
            acceleration: [0.0; 2],
        }
    }
}

impl ReferenceSource for Move {
    fn reference(&self, t: f64) -> Reference {
        Move::reference(self, t)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::trajectory::Profile;

    #[test]
    fn a_move_as_a_source_is_the_move() {
        let m = Move::new([0.1, 0.2], [0.5, -0.3], 1.0, Profile::Ramp).unwrap();
        let src: &dyn ReferenceSource = &m;
        for t in [0.0, 0.3, 0.77, 1.5] {
            assert_eq!(src.reference(t), m.reference(t));
        }
    }

    #[test]
    fn hold_is_at_rest() {
        let r = Hold([0.3, -0.2]).reference(7.0);
        assert_eq!(r.angle, [0.3, -0.2]);
        assert_eq!(r.rate, [0.0; 2]);
        assert_eq!(r.acceleration, [0.0; 2]);
    }
}
