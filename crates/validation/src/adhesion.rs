//! docs/VALIDATION.md §1.6 (AD-1 … AD-5): adhesion — the DMT law's pull-off, the JKR pull-offs under
//! load and displacement control, the AFM inversion of a pull-off force, Tabor's regimes.

use crate::{Check, Tolerance};
use std::f64::consts::PI;
use tribodem_contact_laws::adhesion::*;
use tribodem_contact_laws::{
    work_of_adhesion_dmt, work_of_adhesion_jkr, ComposedLaw, ContactHistory, ContactLaw,
    ContactState, DampingSpec, NormalSpec, PairContext, RollingSpec, TangentialSpec,
};
use tribodem_geometry::Vector;
use tribodem_materials::Material;

fn rel(t: f64) -> Tolerance {
    Tolerance::Relative(t)
}

/// AD-1: the `dmt` normal law pulls 2πWR* as the overlap goes to zero.
pub fn ad1() -> Vec<Check> {
    let src = "docs/VALIDATION.md AD-1 (Derjaguin–Muller–Toporov 1975: F_pull = 2πWR*)";
    let steel = Material::new("steel", 200e9, 0.3, 7800.0);
    let ctx = PairContext::new("steel", &steel, "steel", Some(&steel));
    let mut checks = Vec::new();
    for (w, r) in [(0.1, 10e-6), (0.05, 1e-3)] {
        let law = ComposedLaw::new(
            &NormalSpec::Dmt {
                work_of_adhesion: w,
            },
            &DampingSpec::None,
            &TangentialSpec::None,
            &RollingSpec::None,
            &ctx,
        )
        .expect("a valid law");
        let state = ContactState {
            normal: Vector::Y,
            overlap: 1e-18,
            relative_velocity: Vector::ZERO,
            relative_angular_velocity: 0.0,
            effective_radius: r,
            effective_mass: 1.0,
            dt: 1e-9,
        };
        let f = law
            .response(&state, &mut ContactHistory::default())
            .normal_force;
        checks.push(Check::new(
            "AD-1",
            &format!("pull at δ → 0, W = {w} J/m², R* = {r:e} m (N)"),
            2.0 * PI * w * r,
            -f,
            rel(1e-6),
            src,
        ));
    }
    checks
}

/// AD-2 and AD-3: the JKR pull-offs found on the curve P(a), δ(a).
pub fn ad2() -> Vec<Check> {
    let src = "docs/VALIDATION.md AD-2 (JKR 1971, load control)";
    let (r, e, w) = (10e-6, 1e9, 0.1);
    let p = jkr_pull_off_load_control(r, e, w);
    let a0 = jkr_zero_load_radius(r, e, w);
    let scale = (PI * PI * w * w * r / (e * e)).cbrt();
    vec![
        Check::new(
            "AD-2",
            "F_pull / (π W R*)",
            -1.5,
            p.force / (PI * w * r),
            rel(1e-4),
            src,
        ),
        Check::new(
            "AD-2",
            "a at pull-off / a0",
            1.0 / 4f64.cbrt(),
            p.contact_radius / a0,
            rel(1e-4),
            src,
        ),
        Check::new(
            "AD-2",
            "δ at pull-off / (π²W²R*/E*²)^{1/3}",
            -0.36056,
            p.approach / scale,
            rel(1e-4),
            src,
        ),
    ]
}

/// AD-3: fixed-grip (displacement-controlled) JKR pull-off.
pub fn ad3() -> Vec<Check> {
    let src = "docs/VALIDATION.md AD-3 (computed from the JKR equations)";
    let (r, e, w) = (10e-6, 1e9, 0.1);
    let g = jkr_pull_off_fixed_grip(r, e, w);
    let scale = (PI * PI * w * w * r / (e * e)).cbrt();
    vec![
        Check::new(
            "AD-3",
            "F_pull / (π W R*)",
            -5.0 / 6.0,
            g.force / (PI * w * r),
            rel(1e-4),
            src,
        ),
        Check::new(
            "AD-3",
            "δ_c / (π²W²R*/E*²)^{1/3}",
            -0.75,
            g.approach / scale,
            rel(1e-4),
            src,
        ),
    ]
}

/// AD-4: the work of adhesion from an AFM pull-off.
pub fn ad4() -> Vec<Check> {
    let src = "docs/VALIDATION.md AD-4 (AFM inversion)";
    let (r, f) = (20e-9, 10e-9);
    vec![
        Check::new(
            "AD-4",
            "W (DMT) for F_ad = 10 nN, R* = 20 nm (J/m²)",
            0.0796,
            work_of_adhesion_dmt(f, r),
            rel(1e-3),
            src,
        ),
        Check::new(
            "AD-4",
            "W (JKR) (J/m²)",
            0.1061,
            work_of_adhesion_jkr(f, r),
            rel(1e-3),
            src,
        ),
        Check::new(
            "AD-4",
            "W from two asperities of 10 nm (J/m²)",
            f / (2.0 * PI * 20e-9),
            work_of_adhesion_asperities(f, &[10e-9, 10e-9]),
            rel(1e-6),
            src,
        ),
    ]
}

/// AD-5: Tabor's parameter and the regime it selects.
pub fn ad5() -> Vec<Check> {
    let src = "docs/VALIDATION.md AD-5 (Tabor 1977; Johnson & Greenwood 1997)";
    let small = tabor_parameter(20e-9, 0.1, 100e9, 0.3e-9);
    let large = tabor_parameter(10e-6, 0.1, 1e9, 0.3e-9);
    vec![
        Check::new(
            "AD-5",
            "μ_T at R = 20 nm, W = 0.1, E* = 100 GPa",
            0.090,
            small,
            rel(1e-2),
            src,
        ),
        Check::new(
            "AD-5",
            "μ_T at R = 10 µm, W = 0.1, E* = 1 GPa",
            15.5,
            large,
            rel(1e-2),
            src,
        ),
        Check::new(
            "AD-5",
            "regime DMT at μ_T = 0.090 (1 = yes)",
            1.0,
            (adhesion_regime(small) == AdhesionRegime::Dmt) as u8 as f64,
            Tolerance::Absolute(0.0),
            src,
        ),
        Check::new(
            "AD-5",
            "regime JKR at μ_T = 15.5 (1 = yes)",
            1.0,
            (adhesion_regime(large) == AdhesionRegime::Jkr) as u8 as f64,
            Tolerance::Absolute(0.0),
            src,
        ),
    ]
}
