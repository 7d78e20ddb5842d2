//! The range the model is valid in: small elastic deflections.
//!
//! The strain energy is that of linear (Euler-Bernoulli, Saint-Venant) beams, valid for
//! small strains and small deflections about the undeformed link. flexarm uses it up to a
//! tip deflection of [`MAX_DEFLECTION_RATIO`] of the link length and a tip twist of
//! [`MAX_TWIST`]; beyond that a result is not physical. At a tenth of the length the
//! linear cantilever overestimates the exact (elastica) tip deflection by about 1 %
//! (Bisshopp and Drucker 1945), and the shortening of the link, which the model neglects,
//! is about 0.6 % of its length; a twist of 0.1 rad is the same ratio for torsion.
//! The thesis's default case (1 kg payload) reaches 0.44 % of link 2's length (4.4 mm)
//! and 0.0013 rad; its heaviest payload, 14 kg, 4.5 % (45 mm) and 0.015 rad.

/// Largest tip deflection the model is used for, as a fraction of the link length.
pub const MAX_DEFLECTION_RATIO: f64 = 0.1;
/// Largest tip twist the model is used for (rad).
pub const MAX_TWIST: f64 = 0.1;

/// A field whose tip went beyond the small-deflection bound (or came closest to it).
#[derive(Clone, Debug, PartialEq)]
pub struct Excess {
    /// 0 for link 1, 1 for link 2.
    pub link: usize,
    /// True for bending (tip deflection, m), false for torsion (tip twist, rad).
    pub bending: bool,
    /// The tip deflection (m) or twist (rad).
    pub value: f64,
    /// The bound it is compared with (m or rad).
    pub bound: f64,
}

impl Excess {
    /// `|value| / bound`: above 1 the model is out of its range.
    pub fn ratio(&self) -> f64 {
        self.value.abs() / self.bound
    }

    /// The scenario key of the stiffness that limits this field, the key most likely
    /// responsible for a too large deflection.
    pub fn key(&self) -> &'static str {
        match (self.link, self.bending) {
            (0, true) => "link1.youngs_modulus",
            (0, false) => "link1.shear_modulus",
            (_, true) => "link2.youngs_modulus",
            (_, false) => "link2.shear_modulus",
        }
    }
}

impl std::fmt::Display for Excess {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let n = self.link + 1;
        if self.bending {
            write!(
                f,
                "tip deflection of link {n} = {:.3e} m, {:.1} % of its length, against the \
                 small-deflection bound of {:.0} % the model is valid for",
                self.value,
                100.0 * self.ratio() * MAX_DEFLECTION_RATIO,
                100.0 * MAX_DEFLECTION_RATIO
            )
        } else {
            write!(
                f,
                "tip twist of link {n} = {:.3e} rad, against the small-twist bound of {MAX_TWIST} rad \
                 the model is valid for",
                self.value
            )
        }
    }
}

/// The field closest to (or furthest beyond) its bound, for tip deflections `w` (m), tip
/// twists `eta` (rad) and link lengths (m); NaN counts as beyond. `None` only when
/// every value is zero.
pub fn worst_tip(w: [f64; 2], eta: [f64; 2], lengths: [f64; 2]) -> Option<Excess> {
    let mut all = Vec::with_capacity(4);
    for i in 0..2 {
        all.push(Excess {
            link: i,
            bending: true,
            value: w[i],
            bound: MAX_DEFLECTION_RATIO * lengths[i],
        });
        all.push(Excess {
            link: i,
            bending: false,
            value: eta[i],
            bound: MAX_TWIST,
        });
    }
    let score = |e: &Excess| {
        if e.value.is_nan() {
            f64::INFINITY
        } else {
            e.ratio()
        }
    };
    all.into_iter()
        .filter(|e| score(e) > 0.0)
        .max_by(|a, b| score(a).total_cmp(&score(b)))
}

/// The field beyond its bound, if any (see [`worst_tip`]).
pub fn beyond_bound(w: [f64; 2], eta: [f64; 2], lengths: [f64; 2]) -> Option<Excess> {
    worst_tip(w, eta, lengths).filter(|e| e.ratio() > 1.0 || e.value.is_nan())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn picks_the_field_furthest_beyond_and_names_its_stiffness() {
        let l = [0.5, 0.5];
        assert_eq!(beyond_bound([0.01, -0.04], [0.05, 0.0], l), None);
        let e = beyond_bound([0.01, -0.2], [0.15, 0.0], l).unwrap();
        assert_eq!(
            (e.link, e.bending, e.key()),
            (1, true, "link2.youngs_modulus")
        );
        assert!((e.ratio() - 4.0).abs() < 1e-12);
        let e = beyond_bound([0.0, 0.0], [0.0, f64::NAN], l).unwrap();
        assert_eq!(e.key(), "link2.shear_modulus");
        let e = worst_tip([0.001, 0.0], [0.0, 0.0], l).unwrap();
        assert_eq!(e.key(), "link1.youngs_modulus");
        assert!(e.to_string().contains("link 1") && e.to_string().contains("10 %"));
    }
}
