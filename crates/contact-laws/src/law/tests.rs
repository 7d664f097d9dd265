use super::*;
use crate::LawRegistry;
use tribodem_materials::Material;

#[test]
fn a_new_contact_history_is_all_zero_bits() {
    // the list's rebuilds allocate new histories zeroed and count on this
    let zeroed: ContactHistory = bytemuck::Zeroable::zeroed();
    assert_eq!(ContactHistory::default(), zeroed);
    assert!(zeroed.tangential.x.to_bits() == 0 && zeroed.extra.to_bits() == 0);
}

fn hooke_law(kn: f64, gamma_n: f64, mu: f64) -> ComposedLaw {
    let m = Material::new("grain", 1e9, 0.3, 1000.0);
    let ctx = PairContext::new("grain", &m, "grain", Some(&m));
    ComposedLaw::new(
        &NormalSpec::Hooke { stiffness: kn },
        &DampingSpec::MassVelocity { gamma_n },
        &TangentialSpec::LinearHistory {
            stiffness: 2.0 / 7.0 * kn,
            gamma_t: gamma_n / 2.0,
            friction: mu,
        },
        &RollingSpec::None,
        &ctx,
    )
    .unwrap()
}

fn state(overlap: f64, v: Vector) -> ContactState {
    ContactState {
        normal: Vector::Y,
        overlap,
        relative_velocity: v,
        relative_angular_velocity: 0.0,
        effective_radius: 0.5,
        effective_mass: 1.0,
        dt: 1e-3,
    }
}

#[test]
fn hooke_normal_force_is_linear() {
    let law = hooke_law(1e4, 0.0, 0.5);
    let mut h = ContactHistory::default();
    let r = law.response(&state(1e-3, Vector::ZERO), &mut h);
    assert!((r.normal_force - 10.0).abs() < 1e-12);
    assert!((r.energy.stored - 0.5 * 1e4 * 1e-6).abs() < 1e-15);
}

/// Coulomb limit: a steadily sliding contact carries exactly μ F_n (tangential damping
/// included in the capped force).
#[test]
fn analytic_coulomb_limit_when_sliding() {
    let law = hooke_law(1e4, 10.0, 0.3);
    let mut h = ContactHistory::default();
    let mut r = ContactResponse::default();
    for _ in 0..200 {
        r = law.response(&state(1e-3, Vector::new(0.5, 0.0)), &mut h);
    }
    let ft = r.force.x;
    assert!((ft.abs() - 0.3 * r.normal_force.abs()).abs() < 1e-12);
    assert!(ft < 0.0, "friction opposes sliding");
    assert!(r.energy.friction > 0.0);
}

/// Hooke (k_n = 1e4 N/m) with a linear history (k_t = 1e4 N/m, μ = 0.5) and rolling
/// resistance μ_r = 0.1.
fn rolling_law(damping: DampingSpec) -> ComposedLaw {
    let m = Material::new("grain", 1e9, 0.3, 1000.0);
    let ctx = PairContext::new("grain", &m, "grain", Some(&m));
    ComposedLaw::new(
        &NormalSpec::Hooke { stiffness: 1e4 },
        &damping,
        &TangentialSpec::LinearHistory {
            stiffness: 1e4,
            gamma_t: 0.0,
            friction: 0.5,
        },
        &RollingSpec::Elastic { coefficient: 0.1 },
        &ctx,
    )
    .unwrap()
}

/// Rolling resistance (PFC `rrlinear`): a steadily rolling contact carries the limiting
/// moment μ_r R* F_n against the rolling, and dissipates energy.
#[test]
fn analytic_rolling_resistance_limit() {
    let law = rolling_law(DampingSpec::None);
    let mut h = ContactHistory::default();
    let mut s = state(1e-3, Vector::ZERO);
    s.relative_angular_velocity = 2.0;
    let mut r = ContactResponse::default();
    for _ in 0..100 {
        r = law.response(&s, &mut h);
    }
    let limit = 0.1 * s.effective_radius * r.normal_force;
    assert!(
        (r.rolling_torque + limit).abs() < 1e-12,
        "{} vs −{limit}",
        r.rolling_torque
    );
    assert!(r.energy.friction > 0.0);
}

/// The response of `gran/hooke/history` of its own gives the composed law's bits, over
/// a loading, sliding and separating history with random normals and velocities; and
/// only that law has one.
#[test]
fn hooke_history_gives_the_composed_laws_bits() {
    let law = hooke_law(2e5, 50.0, 0.5);
    let own = law.as_hooke_history().expect("gran/hooke/history");
    let mut rng = tribodem_geometry::random::SplitMix64::new(7);
    let (mut h_law, mut h_own) = (ContactHistory::default(), ContactHistory::default());
    let mut sliding = false;
    for step in 0..2_000 {
        let angle = 6.3 * rng.uniform();
        let mut s = state(
            2e-3 * rng.uniform() - 2e-4,
            Vector::new(rng.uniform() - 0.5, rng.uniform() - 0.5) * 4.0,
        );
        s.normal = Vector::new(angle.cos(), angle.sin());
        s.effective_mass = 0.5 + rng.uniform();
        let (a, b) = (law.respond(&s, &mut h_law), own.respond(&s, &mut h_own));
        // `{:?}` prints each float with the digits that give its bits back (and −0.0)
        assert_eq!(
            format!("{a:?} {h_law:?}"),
            format!("{b:?} {h_own:?}"),
            "step {step}"
        );
        sliding |= a.energy.friction > 0.0;
    }
    assert!(sliding, "the history slid at least once");
    let with_rolling = rolling_law(DampingSpec::MassVelocity { gamma_n: 1.0 });
    assert_eq!(with_rolling.as_hooke_history(), None);
}

#[test]
fn separated_contact_forgets_history() {
    let law = hooke_law(1e4, 0.0, 0.3);
    let mut h = ContactHistory {
        tangential: Vector::X,
        ..Default::default()
    };
    let r = law.response(&state(-1e-4, Vector::ZERO), &mut h);
    assert_eq!(r, ContactResponse::default());
    assert_eq!(h, ContactHistory::default());
}

/// docs/VALIDATION.md HZ-6: F = (4/3)E*√R δ^{3/2}, tangent stiffness 2E*√(Rδ).
#[test]
fn analytic_hertz_force_and_stiffness() {
    let wc = Material::new("WC", 550e9, 0.30, 15600.0);
    let lzo = Material::new("LZO", 175e9, 0.28, 6050.0);
    let ctx = PairContext::new("WC", &wc, "LZO", Some(&lzo));
    let law = ComposedLaw::new(
        &NormalSpec::Hertz,
        &DampingSpec::None,
        &TangentialSpec::None,
        &RollingSpec::None,
        &ctx,
    )
    .unwrap();
    let e_star = effective_modulus(&wc, Some(&lzo));
    let r = 0.15e-3;
    let delta = 1.6498e-6; // HZ-2, P = 5 N
    let mut h = ContactHistory::default();
    let s = ContactState {
        effective_radius: r,
        overlap: delta,
        ..state(delta, Vector::ZERO)
    };
    let f = law.response(&s, &mut h).normal_force;
    assert!((f - 4.0 / 3.0 * e_star * r.sqrt() * delta.powf(1.5)).abs() / f < 1e-12);
    assert!(
        (f - 5.0).abs() / 5.0 < 1e-3,
        "HZ-2: 5 N at 1.650 µm, got {f}"
    );
    let k = law.stiffness(r, 1.0, delta).normal;
    assert!(
        (k - 4.546e6).abs() / 4.546e6 < 1e-3,
        "HZ-6 tangent stiffness {k}"
    );
}

/// DMT (LAMMPS `dmt`): the Hertz force less 2π R* W while touching, nothing apart; the
/// pull-off force of a contact is 2π R* W (Derjaguin), and its potential vanishes at
/// separation so the energy budget stays continuous.
#[test]
/// The unilateral cohesive force law: F_c inside d_w (NS-6's law as a force), the spring
/// in contact, Coulomb on F_n + F_c (NS-7's convention).
fn cohesive_law_pulls_inside_the_attraction_distance() {
    let m = Material::new("m", 1e9, 0.3, 1000.0);
    let ctx = PairContext::new("m", &m, "m", Some(&m));
    let (k, fc, dw) = (1e4, 5.0, 1e-4);
    let law = ComposedLaw::new(
        &NormalSpec::Cohesive {
            stiffness: k,
            cohesion: fc,
            attraction_distance: dw,
        },
        &DampingSpec::None,
        &TangentialSpec::LinearHistory {
            stiffness: 1e4,
            gamma_t: 0.0,
            friction: 0.3,
        },
        &RollingSpec::None,
        &ctx,
    )
    .unwrap();
    assert_eq!(law.range(), dw);
    let mut h = ContactHistory::default();
    let gap = law.response(&state(-0.5e-4, Vector::ZERO), &mut h);
    assert_eq!(gap.normal_force, -fc);
    assert!((gap.energy.stored + fc * 0.5e-4).abs() < 1e-15);
    assert_eq!(
        law.response(&state(-2e-4, Vector::ZERO), &mut h)
            .normal_force,
        0.0
    );
    let touch = law.response(&state(1e-4, Vector::ZERO), &mut h);
    assert!((touch.normal_force - (k * 1e-4 - fc)).abs() < 1e-12);
    // a large slide: the tangential force is capped at μ (k δ + F_c) = 0.3 × 6 N
    let mut h = ContactHistory::default();
    let slide = law.response(&state(1e-4, Vector::new(100.0, 0.0)), &mut h);
    let ft = (slide.force - slide.normal_force * Vector::new(0.0, 1.0)).length();
    assert!((ft - 0.3 * (k * 1e-4 + fc)).abs() < 1e-9, "{ft}");
}

#[test]
fn analytic_dmt_cohesion_pulls_two_pi_r_w() {
    let wc = Material::new("WC", 550e9, 0.30, 15600.0);
    let lzo = Material::new("LZO", 175e9, 0.28, 6050.0);
    let ctx = PairContext::new("WC", &wc, "LZO", Some(&lzo));
    let w = 0.2;
    let law = ComposedLaw::new(
        &NormalSpec::Dmt {
            work_of_adhesion: w,
        },
        &DampingSpec::None,
        &TangentialSpec::None,
        &RollingSpec::None,
        &ctx,
    )
    .unwrap();
    let e_star = effective_modulus(&wc, Some(&lzo));
    let r = 10e-6;
    let pull = 2.0 * std::f64::consts::PI * r * w; // 1.2566e-5 N
    for delta in [1e-12, 1e-9, 1e-8] {
        let mut h = ContactHistory::default();
        let s = ContactState {
            effective_radius: r,
            overlap: delta,
            ..state(delta, Vector::ZERO)
        };
        let resp = law.response(&s, &mut h);
        let hertz = 4.0 / 3.0 * e_star * r.sqrt() * delta.powf(1.5);
        assert!((resp.normal_force - (hertz - pull)).abs() < 1e-12 * pull.max(hertz));
        let elastic = 0.4 * hertz * delta;
        assert!(
            (resp.energy.stored - (elastic - pull * delta)).abs() < 1e-9 * (elastic + pull * delta)
        );
    }
    let mut h = ContactHistory::default();
    assert_eq!(
        law.response(&state(-1e-9, Vector::ZERO), &mut h)
            .normal_force,
        0.0
    );
    let bad = ComposedLaw::new(
        &NormalSpec::Dmt {
            work_of_adhesion: -1.0,
        },
        &DampingSpec::None,
        &TangentialSpec::None,
        &RollingSpec::None,
        &ctx,
    );
    assert!(bad.is_err());
}

#[test]
fn bad_restitution_is_refused_with_pair() {
    let m = Material::new("grain", 1e9, 0.3, 1000.0);
    let ctx = PairContext::new("grain", &m, "steel", Some(&m));
    let spec = LawSpec::Composed {
        normal: NormalSpec::Hertz,
        damping: DampingSpec::Restitution { coefficient: 1.5 },
        tangential: TangentialSpec::None,
        rolling: RollingSpec::None,
    };
    let err = build_law(&spec, &ctx, &LawRegistry::default())
        .unwrap_err()
        .to_string();
    assert!(
        err.contains("grain") && err.contains("steel") && err.contains("(0, 1]"),
        "{err}"
    );
}
