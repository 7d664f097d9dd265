//! Mixing rules: how a pair of materials that the table does not list gets a law.

use crate::spec::{DampingSpec, LawSpec, NormalSpec, RollingSpec, TangentialSpec};
use serde::{Deserialize, Serialize};

/// Declared in the scenario: what to do for a pair with no entry in the table.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum MixingRule {
    /// Refuse the scenario, naming the pair (the default).
    #[default]
    None,
    /// Mix the two self-pair laws (a, a) and (b, b): the same model keywords are required,
    /// each coefficient is the geometric mean √(p_a p_b) (LAMMPS `pair_modify mix geometric`).
    Geometric,
}

fn g(a: f64, b: f64) -> f64 {
    (a * b).sqrt()
}

/// The geometric mix of two built-in laws, or `None` when their keywords differ.
pub fn mix_geometric(a: &LawSpec, b: &LawSpec) -> Option<LawSpec> {
    let (
        LawSpec::Composed {
            normal: na,
            damping: da,
            tangential: ta,
            rolling: ra,
        },
        LawSpec::Composed {
            normal: nb,
            damping: db,
            tangential: tb,
            rolling: rb,
        },
    ) = (a, b)
    else {
        return None;
    };
    let normal = match (na, nb) {
        (NormalSpec::Hooke { stiffness: x }, NormalSpec::Hooke { stiffness: y }) => {
            NormalSpec::Hooke {
                stiffness: g(*x, *y),
            }
        }
        (NormalSpec::Hertz, NormalSpec::Hertz) => NormalSpec::Hertz,
        (
            NormalSpec::Dmt {
                work_of_adhesion: x,
            },
            NormalSpec::Dmt {
                work_of_adhesion: y,
            },
        ) => NormalSpec::Dmt {
            work_of_adhesion: g(*x, *y),
        },
        _ => return None,
    };
    let damping = match (da, db) {
        (DampingSpec::None, DampingSpec::None) => DampingSpec::None,
        (DampingSpec::MassVelocity { gamma_n: x }, DampingSpec::MassVelocity { gamma_n: y }) => {
            DampingSpec::MassVelocity { gamma_n: g(*x, *y) }
        }
        (
            DampingSpec::Restitution { coefficient: x },
            DampingSpec::Restitution { coefficient: y },
        ) => DampingSpec::Restitution {
            coefficient: g(*x, *y),
        },
        _ => return None,
    };
    let tangential = match (ta, tb) {
        (TangentialSpec::None, TangentialSpec::None) => TangentialSpec::None,
        (
            TangentialSpec::LinearHistory {
                stiffness: k1,
                gamma_t: g1,
                friction: m1,
            },
            TangentialSpec::LinearHistory {
                stiffness: k2,
                gamma_t: g2,
                friction: m2,
            },
        ) => TangentialSpec::LinearHistory {
            stiffness: g(*k1, *k2),
            gamma_t: g(*g1, *g2),
            friction: g(*m1, *m2),
        },
        (TangentialSpec::Mindlin { friction: x }, TangentialSpec::Mindlin { friction: y }) => {
            TangentialSpec::Mindlin {
                friction: g(*x, *y),
            }
        }
        _ => return None,
    };
    let rolling = match (ra, rb) {
        (RollingSpec::None, RollingSpec::None) => RollingSpec::None,
        (RollingSpec::Elastic { coefficient: x }, RollingSpec::Elastic { coefficient: y }) => {
            RollingSpec::Elastic {
                coefficient: g(*x, *y),
            }
        }
        _ => return None,
    };
    Some(LawSpec::Composed {
        normal,
        damping,
        tangential,
        rolling,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn geometric_mix_of_hooke_laws() {
        let law = |k: f64, mu: f64| LawSpec::Composed {
            normal: NormalSpec::Hooke { stiffness: k },
            damping: DampingSpec::None,
            tangential: TangentialSpec::LinearHistory {
                stiffness: k,
                gamma_t: 0.0,
                friction: mu,
            },
            rolling: RollingSpec::None,
        };
        let mixed = mix_geometric(&law(1e4, 0.1), &law(1e6, 0.4)).unwrap();
        let LawSpec::Composed {
            normal: NormalSpec::Hooke { stiffness },
            ..
        } = mixed
        else {
            panic!()
        };
        assert!((stiffness - 1e5).abs() < 1e-6);
        let hertz = LawSpec::Composed {
            normal: NormalSpec::Hertz,
            damping: DampingSpec::None,
            tangential: TangentialSpec::None,
            rolling: RollingSpec::None,
        };
        assert!(mix_geometric(&law(1.0, 0.1), &hertz).is_none());
    }
}
