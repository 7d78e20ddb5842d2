//! The runs of the thesis study, as `--set`s on the built-in default scenario (thesis
//! preset with the shortened link 1, TFTFEL with one mode per field, clamped-loaded
//! shapes, individual joint control of the servos at P = 100 rad/s, ramp from 15 / 15 to
//! 45 / 45 deg in 1 s).

use flexarm_core::params::presets;

use crate::study::runner::Case;

/// The thesis's payload eccentricity e (m): the CG at (e, 0, e) in the end-effector frame
/// (thesis lines 355 and 698, e = 8 cm).
pub const ECCENTRICITY: f64 = 0.08;

/// How large the study is.
#[derive(Clone, Debug, PartialEq)]
pub struct Plan {
    /// Payload masses (kg) of the payload sweep.
    pub masses: Vec<f64>,
    /// Simulated time of every run (s).
    pub end_time: f64,
    /// Bisection steps of the required damping ratio.
    pub bisection_steps: usize,
    /// Upper end of the damping-ratio bracket (dimensionless).
    pub max_damping_ratio: f64,
    /// The payload of the single-payload comparisons (damping, feedback, profiles), kg.
    pub showcase_mass: f64,
}

impl Plan {
    /// The full study: 1, 3, ..., 13 and 14 kg (thesis line 698), 15 s runs (the thesis
    /// reports vibration lasting over ten seconds with 14 kg).
    pub fn full() -> Self {
        Self {
            masses: vec![1.0, 3.0, 5.0, 7.0, 9.0, 11.0, 13.0, 14.0],
            end_time: 15.0,
            bisection_steps: 8,
            max_damping_ratio: 0.2,
            showcase_mass: 14.0,
        }
    }

    /// The reduced study of `--quick`: 1, 3, 7 and 14 kg (one per joint-history figure),
    /// 5 s runs, 4 bisection steps.
    pub fn quick() -> Self {
        Self {
            masses: vec![1.0, 3.0, 7.0, 14.0],
            end_time: 5.0,
            bisection_steps: 4,
            max_damping_ratio: 0.2,
            showcase_mass: 14.0,
        }
    }
}

/// Name fragment of a mass: `3kg`, `0.5kg`.
pub fn mass_tag(m: f64) -> String {
    format!("{m}kg")
}

fn vec3(v: [f64; 3]) -> String {
    format!("[{:?}, {:?}, {:?}]", v[0], v[1], v[2])
}

/// `--set`s of a payload of `mass` (kg), eccentric (CG at (e, 0, e)) or centred, with the
/// preset payload's inertia scaled to the mass (same shape and size).
pub fn payload_sets(mass: f64, eccentric: bool) -> Vec<String> {
    let base = presets::thesis().payload.with_mass(mass);
    let offset = if eccentric {
        [ECCENTRICITY, 0.0, ECCENTRICITY]
    } else {
        [0.0; 3]
    };
    let i = base.inertia;
    vec![
        format!("payload.mass={mass:?}"),
        format!("payload.offset={}", vec3(offset)),
        format!(
            "payload.inertia=[{}, {}, {}]",
            vec3(i[0]),
            vec3(i[1]),
            vec3(i[2])
        ),
    ]
}

/// Which arm model.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Arm {
    /// Model RR, rigid links.
    Rigid,
    /// Model TFTFEL with a centred payload.
    Centred,
    /// Model TFTFEL with the payload CG at (e, 0, e).
    Eccentric,
}

impl Arm {
    /// Name fragment.
    pub fn tag(self) -> &'static str {
        match self {
            Arm::Rigid => "rr",
            Arm::Centred => "tftfel-centred",
            Arm::Eccentric => "tftfel-eccentric",
        }
    }
}

/// The default move of `arm` carrying `mass` kg for `plan.end_time`.
pub fn case(plan: &Plan, arm: Arm, mass: f64) -> Case {
    let mut sets = vec![format!("simulation.end_time={:?}", plan.end_time)];
    match arm {
        Arm::Rigid => {
            sets.push("model.kind=\"rr\"".into());
            sets.extend(payload_sets(mass, true));
        }
        Arm::Centred => sets.extend(payload_sets(mass, false)),
        Arm::Eccentric => sets.extend(payload_sets(mass, true)),
    }
    Case::new(format!("{}-{}", arm.tag(), mass_tag(mass)), sets)
}

/// `case` with one more override `set`, named with `-suffix`.
fn variant(plan: &Plan, arm: Arm, mass: f64, suffix: &str, set: String) -> Case {
    let c = case(plan, arm, mass);
    Case {
        name: format!("{}-{suffix}", c.name),
        ..c.with(set)
    }
}

/// `case` with structural damping ratio `zeta` on every elastic coordinate.
pub fn damped(plan: &Plan, arm: Arm, mass: f64, zeta: f64) -> Case {
    let set = format!("model.damping_ratio={zeta:?}");
    variant(plan, arm, mass, &format!("zeta{zeta:.4}"), set)
}

/// `case` with the control law `law` (ijc, nonlinear, ...).
pub fn with_law(plan: &Plan, arm: Arm, mass: f64, law: &str) -> Case {
    variant(plan, arm, mass, law, format!("control.kind=\"{law}\""))
}

/// `case` with the reference profile `profile` (ramp, bang-bang).
pub fn with_profile(plan: &Plan, arm: Arm, mass: f64, profile: &str) -> Case {
    let set = format!("trajectory.profile=\"{profile}\"");
    variant(plan, arm, mass, profile, set)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scenario;

    #[test]
    fn payload_sets_scale_the_inertia_and_place_the_cg() {
        let l = scenario::load(None, &payload_sets(14.0, true)).unwrap();
        let p = &l.scenario.payload;
        let base = presets::thesis().payload;
        assert_eq!(p.mass, 14.0);
        assert_eq!(p.offset, [0.08, 0.0, 0.08]);
        let k = 14.0 / base.mass;
        for (r, rb) in p.inertia.iter().zip(base.inertia) {
            for (x, xb) in r.iter().zip(rb) {
                assert!((x - k * xb).abs() <= 1e-15 * (k * xb).abs().max(1e-30));
            }
        }
        let c = scenario::load(None, &payload_sets(3.0, false)).unwrap();
        assert_eq!(c.scenario.payload.offset, [0.0; 3]);
    }

    #[test]
    fn every_case_is_a_valid_scenario() {
        let plan = Plan::quick();
        for c in [
            case(&plan, Arm::Rigid, 1.0),
            damped(&plan, Arm::Eccentric, 14.0, 0.0125),
            with_law(&plan, Arm::Eccentric, 7.0, "nonlinear"),
            with_profile(&plan, Arm::Centred, 1.0, "bang-bang"),
        ] {
            let l = scenario::load(None, &c.sets).unwrap();
            crate::scenario::build(&l).unwrap();
        }
    }
}
