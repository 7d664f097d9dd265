//! docs/VALIDATION.md §1.3: the bonded-particle model (BPM-1…BPM-6), run through the ECS with bonds
//! installed by the scenario builder, except BPM-4 (the kernel alone: an eccentric force
//! is not a drive the scenarios offer).

use crate::probe;
use crate::{Check, Tolerance};
use tribodem_contact_laws::{advance_bond, BondIncrement, BondModel, BondState, BreakMode};
use tribodem_core::*;
use tribodem_geometry::Vector;
use tribodem_scenarios::Scenario;

const P_AND_C: &str = "Potyondy & Cundall 2004; PFC linearpbond (docs/VALIDATION.md BPM)";

/// A two-disc experiment: disc 0 fixed at the origin, disc 1 (a rigid body `b`, radius
/// 0.5 mm, centre at 1 mm) driven by `drive`; parallel bond of docs/VALIDATION.md BPM-1…3 (t = 1 m).
fn two_discs(drive: &str, steps: u64, dt: f64) -> Scenario {
    let text = format!(
        r#"Scenario(
    name: "bpm-two-discs",
    shape: disc(thickness: 1.0),
    time_step: {dt:e},
    skin: 1.0e-4,
    materials: [(name: "m", youngs_modulus: 30.0e9, poisson_ratio: 0.2, density: 2500.0)],
    laws: [(pair: ("m", "m"), law: composed(normal: hooke(stiffness: 1.0), damping: none,
            tangential: none, rolling: none))],
    particles: [single(position: (0.0, 0.0), radius: 0.5e-3, material: "m", fixed: true)],
    bodies: [(name: "b", position: (1.0e-3, 0.0), radius: 0.5e-3, material: "m", drive: {drive})],
    bonds: [(pair: ("m", "m"), model: parallel(bond_modulus: 30.0e9, stiffness_ratio: 2.5,
            tensile_strength: 50.0e6, cohesion: 80.0e6))],
    stages: [(name: "load", steps: {steps})],
)"#
    );
    tribodem_scenarios::parse(&text, "bpm-two-discs.ron").expect("the BPM scenario parses")
}

/// Run until the bond breaks (or `steps`); return (state `at` steps, steps to the break,
/// mode, the break record).
fn run_to_break(s: &Scenario, at: u64) -> (BondState, Option<BondBreak>) {
    let mut sim = probe::build(s);
    let mut state_at = BondState::default();
    for step in 1..=s.total_steps() {
        sim.step();
        if step == at {
            state_at = sim.world.resource::<BondStore>().states[0];
        }
        if let Some(b) = sim.world.resource::<BondBreaks>().0.first() {
            return (state_at, Some(*b));
        }
    }
    (state_at, None)
}

/// BPM-1: pure tension through the ECS.
pub fn bpm1() -> Vec<Check> {
    let (v, dt) = (0.01, 1e-8); // m/s, s: 1e-10 m per step
    let s = two_discs(&format!("velocity(velocity: ({v}, 0.0))"), 30_000, dt);
    let (state, brk) = run_to_break(&s, 5000);
    let kn = 30e9 / 1e-3;
    let area = 1e-3;
    let opening = v * dt * 5000.0;
    let mut out = vec![Check::new(
        "BPM-1",
        "F̄n at Δδn = 0.5 µm (N)",
        kn * area * opening,
        state.normal_force,
        Tolerance::Relative(1e-9),
        P_AND_C,
    )];
    if let Some(b) = brk {
        out.push(Check::new(
            "BPM-1",
            "opening at the tensile break (µm), within one step",
            50e6 / kn * 1e6,
            b.step as f64 * v * dt * 1e6,
            Tolerance::Absolute(v * dt * 1e6),
            P_AND_C,
        ));
        out.push(Check::new(
            "BPM-1",
            "break mode is tension (1 = yes)",
            1.0,
            (b.mode == BreakMode::Tension) as u8 as f64,
            Tolerance::Absolute(0.0),
            P_AND_C,
        ));
        // the energy released is the bond's strain energy F²/(2 k̄n Ā) at the break
        let f = 5.0e4;
        out.push(Check::new(
            "BPM-1",
            "energy released at the break (J)",
            f * f / (2.0 * kn * area),
            b.energy,
            Tolerance::Relative(1e-3),
            "½ F_break² / (k̄n Ā)",
        ));
    } else {
        out.push(Check::new(
            "BPM-1",
            "bond breaks",
            1.0,
            0.0,
            Tolerance::Absolute(0.0),
            P_AND_C,
        ));
    }
    out
}

/// BPM-2: pure bending (disc 1 turns about its centre).
pub fn bpm2() -> Vec<Check> {
    let (w, dt) = (1.0, 1e-8); // rad/s, s: 1e-8 rad per step
    let s = two_discs(
        &format!("velocity(velocity: (0.0, 0.0), angular_velocity: {w})"),
        400_000,
        dt,
    );
    let (state, brk) = run_to_break(&s, 100_000);
    let kn = 30e9 / 1e-3;
    let inertia = 2.0 / 3.0 * 0.5e-3f64.powi(3);
    let mut out = vec![Check::new(
        "BPM-2",
        "|M̄| at Δθ = 1e-3 rad (N·m)",
        kn * inertia * 1e-3,
        state.moment.abs(),
        Tolerance::Relative(1e-9),
        P_AND_C,
    )];
    let got = brk.map_or(f64::NAN, |b| b.step as f64 * w * dt);
    out.push(Check::new(
        "BPM-2",
        "rotation at the break (rad), within one step",
        50e6 / (kn * 0.5e-3),
        got,
        Tolerance::Absolute(w * dt),
        P_AND_C,
    ));
    out
}

/// BPM-3: pure shear (disc 1 slides along the tangent).
pub fn bpm3() -> Vec<Check> {
    let (v, dt) = (0.01, 1e-8);
    let s = two_discs(&format!("velocity(velocity: (0.0, {v}))"), 100_000, dt);
    let (state, brk) = run_to_break(&s, 10_000);
    let ks = 30e9 / 1e-3 / 2.5;
    let mut out = vec![Check::new(
        "BPM-3",
        "|F̄s| at δs = 1 µm (N)",
        ks * 1e-3 * 1e-6,
        state.shear_force.abs(),
        // the bond turns by δs/L as disc 1 slides: F̄s ∝ cos of that angle
        Tolerance::Relative(1e-6),
        P_AND_C,
    )];
    let got = brk.map_or(f64::NAN, |b| b.step as f64 * v * dt * 1e6);
    out.push(Check::new(
        "BPM-3",
        "slip at the shear break (µm), within one step",
        80e6 / ks * 1e6,
        got,
        Tolerance::Absolute(2.0 * v * dt * 1e6),
        P_AND_C,
    ));
    out.push(Check::new(
        "BPM-3",
        "break mode is shear (1 = yes)",
        1.0,
        brk.map_or(0.0, |b| (b.mode == BreakMode::Shear) as u8 as f64),
        Tolerance::Absolute(0.0),
        P_AND_C,
    ));
    out
}

/// BPM-4: eccentric axial force at lever R̄/2, on the kernel.
pub fn bpm4() -> Vec<Check> {
    let kn = 3e13;
    let p =
        tribodem_contact_laws::ParallelBond::disc(kn, kn / 2.5, 50e6, 80e6, 0.0, 1.0, 0.5e-3, 1.0);
    let model = BondModel::Parallel(p);
    let df = 1.0; // N per increment
    let inc = BondIncrement {
        normal: df / (kn * p.area),
        rotation: -df * 0.5 * p.radius / (kn * p.inertia),
        shear: 0.0,
    };
    let mut s = BondState::default();
    let mut at_break = f64::NAN;
    for _ in 0..100_000 {
        if advance_bond(&model, &mut s, inc).is_some() {
            at_break = s.normal_force;
            break;
        }
    }
    vec![Check::new(
        "BPM-4",
        "axial force at the break, lever R̄/2 (N)",
        2.0e4,
        at_break,
        Tolerance::Absolute(df),
        P_AND_C,
    )]
}

/// A hexagonal lattice of equal discs (r = 0.5 m, t = 1 m) with parallel bonds of
/// Kn = Ē* t = 1 N/m and Ks = Kn/k̄*, no contact stiffness to speak of.
fn lattice(stiffness_ratio: f64) -> Scenario {
    let text = format!(
        r#"Scenario(
    name: "bpm-5-lattice",
    shape: disc(thickness: 1.0),
    time_step: 1.0e-3,
    skin: 0.01,
    materials: [(name: "m", youngs_modulus: 1.0, poisson_ratio: 0.2, density: 1.0)],
    laws: [(pair: ("m", "m"), law: composed(normal: hooke(stiffness: 1.0e-12), damping: none,
            tangential: none, rolling: none))],
    particles: [hexagonal_lattice(origin: (0.0, 0.0), columns: 9, rows: 9, spacing: 1.0,
                radius: (0.5, 0.5), material: "m")],
    bonds: [(pair: ("m", "m"), model: parallel(bond_modulus: 1.0, stiffness_ratio: {stiffness_ratio:e},
            tensile_strength: 1.0e9, cohesion: 1.0e9))],
    stages: [(name: "strain", steps: 1)],
)"#
    );
    tribodem_scenarios::parse(&text, "bpm-5-lattice.ron").expect("the BPM-5 scenario parses")
}

/// Stress (N/m, per unit thickness) around the central particle after one step of the
/// affine strain `strain` (εxx, εyy), imposed as velocities ε·x/h from the centre.
fn lattice_stress(stiffness_ratio: f64, strain: (f64, f64)) -> (f64, f64) {
    bond_stress_at_centre(&lattice(stiffness_ratio), 4 * 9 + 4, 1.0, strain)
}

/// The bond stress (σxx, σyy) (N/m, per unit thickness) around particle `centre_id` of a
/// hexagonal lattice of centre spacing `spacing` (m), after one step of the affine strain
/// `strain` (εxx, εyy) imposed as velocities ε·x/h from that particle: the virial of its six
/// bonds, each shared by two particles, over twice the area per particle (√3/2) l².
pub(crate) fn bond_stress_at_centre(
    s: &Scenario,
    centre_id: u32,
    spacing: f64,
    strain: (f64, f64),
) -> (f64, f64) {
    let mut sim = probe::build(s);
    let h = s.time_step;
    let centre = probe::particle(&mut sim, centre_id).position;
    let mut q = sim.world.query::<(&Position, &mut Velocity)>();
    for (x, mut v) in q.iter_mut(&mut sim.world) {
        let d = x.0 - centre;
        v.0 = Vector::new(strain.0 * d.x, strain.1 * d.y) / h;
    }
    sim.step();
    let store = sim.world.resource::<ParticleStore>();
    let bonds = sim.world.resource::<BondStore>();
    let (mut sxx, mut syy) = (0.0, 0.0);
    for (k, &(a, b)) in bonds.pairs.iter().enumerate() {
        if a != centre_id && b != centre_id {
            continue;
        }
        let l = store.position[b as usize] - store.position[a as usize];
        let on_b = bonds.states[k].force_on_b(l.normalize());
        sxx -= on_b.x * l.x;
        syy -= on_b.y * l.y;
    }
    let area = 3f64.sqrt() * spacing * spacing;
    (sxx / area, syy / area)
}

/// BPM-5: E and ν of the bonded hexagonal lattice from an affine strain (the periodic
/// reading: every particle is an inversion centre, so the affine field is exact).
pub fn bpm5() -> Vec<Check> {
    let eps = 1e-9;
    let mut out = Vec::new();
    for (ks, e_expected, nu_expected) in [
        (0.0, 1.15470, 1.0 / 3.0),
        (0.25, 1.33235, 0.23077),
        (0.5, 1.48461, 0.14286),
        (1.0, 1.73205, 0.0),
    ] {
        let ratio = if ks == 0.0 { 1e15 } else { 1.0 / ks };
        // εxx = ε, εyy = 0: σxx = (λ + 2μ)ε, σyy = λε
        let (sxx, syy) = lattice_stress(ratio, (eps, 0.0));
        let (lambda, two_mu) = (syy / eps, (sxx - syy) / eps);
        let mu = 0.5 * two_mu;
        let e = 4.0 * mu * (lambda + mu) / (lambda + 2.0 * mu);
        let nu = lambda / (lambda + 2.0 * mu);
        let formula_e = 2.0 * 3f64.sqrt() * (1.0 + ks) / (3.0 + ks);
        let formula_nu = (1.0 - ks) / (3.0 + ks);
        let src = "docs/VALIDATION.md §3.4: E = 2√3Kn(Kn+Ks)/(3Kn+Ks), ν = (Kn−Ks)/(3Kn+Ks)";
        out.push(Check::new(
            "BPM-5",
            &format!("E_2D (N/m), Ks/Kn = {ks}"),
            formula_e,
            e,
            Tolerance::Relative(1e-6),
            src,
        ));
        out.push(Check::new(
            "BPM-5",
            &format!("ν, Ks/Kn = {ks}"),
            formula_nu,
            nu,
            Tolerance::Absolute(1e-6),
            src,
        ));
        // the table's rounded values agree with the formula
        out.push(Check::new(
            "BPM-5",
            &format!("formula vs SPEC table E, Ks/Kn = {ks}"),
            e_expected,
            formula_e,
            Tolerance::Absolute(1e-5),
            "docs/VALIDATION.md BPM-5 table",
        ));
        out.push(Check::new(
            "BPM-5",
            &format!("formula vs SPEC table ν, Ks/Kn = {ks}"),
            nu_expected,
            formula_nu,
            Tolerance::Absolute(1e-5),
            "docs/VALIDATION.md BPM-5 table",
        ));
    }
    out
}

/// BPM-6: cantilever of 11 discs (r = 1 m, t = 1 m; disc 0 clamped, 10 bonds) under a tip
/// load P, relaxed with local damping. Kn = 1e3, Ks = 4e2, Kθ = k̄n Ī = 50 (N/m, N·m):
/// Kθ/Kn = λ̄²/3 → λ̄ = √0.15, Ē* t = Kn/λ̄, k̄* = 2.5. The load is small (P = 1e-7 N) so
/// the bonds turn by ~1e-10 rad and the geometric non-linearity is far below the tolerance;
/// the compliance δ/P is compared with SPEC's P = 1e-3 N value.
pub fn bpm6() -> Vec<Check> {
    let lambda = 0.15f64.sqrt();
    let p = 1e-7;
    let mut discs = String::new();
    discs.push_str(r#"single(position: (0.0, 0.0), radius: 1.0, material: "m", fixed: true),"#);
    for k in 1..10 {
        discs.push_str(&format!(
            r#"single(position: ({}.0, 0.0), radius: 1.0, material: "m"),"#,
            2 * k
        ));
    }
    let text = format!(
        r#"Scenario(
    name: "bpm-6-cantilever",
    shape: disc(thickness: 1.0),
    time_step: 0.02,
    skin: 0.01,
    damping: (local: 0.7),
    materials: [(name: "m", youngs_modulus: 1.0, poisson_ratio: 0.2, density: 1.0)],
    laws: [(pair: ("m", "m"), law: composed(normal: hooke(stiffness: 1.0e-12), damping: none,
            tangential: none, rolling: none))],
    particles: [{discs}],
    bodies: [(name: "tip", position: (20.0, 0.0), radius: 1.0, material: "m",
              drive: force(force: (0.0, {neg_p:e})))],
    bonds: [(pair: ("m", "m"), model: parallel(bond_modulus: {emod:e}, stiffness_ratio: 2.5,
            tensile_strength: 1.0e9, cohesion: 1.0e9, radius_multiplier: {lambda:e}))],
    stages: [(name: "relax", steps: 100000)],
)"#,
        neg_p = -p,
        emod = 1e3 / lambda,
    );
    let s = tribodem_scenarios::parse(&text, "bpm-6.ron").expect("the BPM-6 scenario parses");
    let mut sim = probe::build(&s);
    sim.run(s.total_steps(), |_| {});
    let tip = probe::particle(&mut sim, 10).position;
    vec![Check::new(
        "BPM-6",
        "tip compliance δ/P (m/N): P Σd²/Kθ + N P/Ks over P",
        2.6625e-2 / 1e-3,
        -tip.y / p,
        Tolerance::Relative(1e-6),
        "docs/VALIDATION.md BPM-6 (rigid-body-spring algebra)",
    )]
}

/// An ideal specimen: equal touching discs (r = 0.1 mm), no weak bonds, contacts three
/// orders softer than the bonds, k̄* = 2.5.
fn ideal_specimen() -> (
    tribodem_calibration::SpecimenSpec,
    tribodem_calibration::MicroParameters,
) {
    let spec = tribodem_calibration::SpecimenSpec {
        density: 6050.0,
        thickness: 1e-3,
        particle_radius: 0.1e-3,
        smallest_radius: 1.0,
        compression: (3.0e-3, 6.0e-3),
        bending: (12.0e-3, 3.0e-3),
        notch: 0.5,
        steps_to_peak: 8000,
        local_damping: 0.7,
        reading: tribodem_calibration::PlaneReading::PlaneStress,
        packing: tribodem_calibration::SpecimenPacking::Lattice,
        stack: None,
    };
    let micro = tribodem_calibration::MicroParameters {
        bond_modulus: 100e9,
        modulus_ratio: 1e-3,
        stiffness_ratio: 2.5,
        tensile_strength: 100e6,
        cohesion_ratio: 2.0,
        friction: 0.5,
        friction_angle: 30.0,
        moment_contribution: 1.0,
        weak_fraction: 0.0,
        weak_strength_ratio: 1.0,
        weak_modulus_ratio: 1.0,
    };
    (spec, micro)
}

/// BPM-7: the uniaxial compression test's reading chain (platens, strains of the particle
/// field, fit window) on an ideal bonded lattice, against the lattice's E and ν (docs/VALIDATION.md
/// §3.4: E/Ē* = 2√3(1+1/k̄*)/(3+1/k̄*) = 1.4264, ν = 0.1765 at k̄* = 2.5; a free-edge block
/// of N = 15 columns is within ≈ 0.54/N = 3.6 % of them), and the plane-strain reading.
pub fn bpm7() -> Vec<Check> {
    use tribodem_calibration::virtual_tests::{read_plane, run_test, TestKind};
    let (spec, micro) = ideal_specimen();
    let report = run_test(TestKind::Compression, &spec, &micro, 1).expect("the UCS test runs");
    let e = report.get("youngs_modulus").unwrap_or(f64::NAN);
    let nu = report.get("poisson_ratio").unwrap_or(f64::NAN);
    let ks = 1.0 / 2.5;
    let e_lattice = 2.0 * 3f64.sqrt() * (1.0 + ks) / (3.0 + ks) * micro.bond_modulus;
    let nu_lattice = (1.0 - ks) / (3.0 + ks);
    let src = "docs/VALIDATION.md §3.4 lattice elasticity; free-edge error ≈ 0.54/N";
    let (e_strain, nu_strain) =
        read_plane(1.0, 0.25, tribodem_calibration::PlaneReading::PlaneStrain);
    vec![
        Check::new(
            "BPM-7",
            "UCS E / lattice E (Pa)",
            e_lattice,
            e,
            Tolerance::Relative(0.05),
            src,
        ),
        Check::new(
            "BPM-7",
            "UCS ν vs lattice ν",
            nu_lattice,
            nu,
            Tolerance::Absolute(0.03),
            src,
        ),
        Check::new(
            "BPM-7",
            "plane-strain reading E = E'(1+2ν')/(1+ν')², E' = 1, ν' = 0.25",
            1.5 / 1.5625,
            e_strain,
            Tolerance::Relative(1e-12),
            "docs/VALIDATION.md §3.5",
        ),
        Check::new(
            "BPM-7",
            "plane-strain reading ν = ν'/(1+ν'), ν' = 0.25",
            0.2,
            nu_strain,
            Tolerance::Relative(1e-12),
            "docs/VALIDATION.md §3.5",
        ),
    ]
}

/// BPM-8: the Brazilian formula σt = 2P/(πDt), and the Brazilian virtual test reads it.
pub fn bpm8() -> Vec<Check> {
    use tribodem_calibration::virtual_tests::brazilian_strength;
    vec![Check::new(
        "BPM-8",
        "σt = 2P/(πDt), D = 50 mm, t = 25 mm, P = 10 kN (Pa)",
        5.0930e6,
        brazilian_strength(10e3, 0.05, 0.025),
        Tolerance::Relative(1e-4),
        "ISRM suggested method (docs/VALIDATION.md BPM-8; 5.0930 printed to 5 digits)",
    )]
}

/// BPM-9: three-point bending and SENB formulas (ASTM E399).
pub fn bpm9() -> Vec<Check> {
    use tribodem_calibration::virtual_tests::{flexural_strength, senb_toughness, senb_y};
    let src = "ASTM E399 (docs/VALIDATION.md BPM-9, §3.5)";
    let (p, s, b, w, a) = (200.0, 0.04, 0.005, 0.010, 0.005);
    vec![
        Check::new(
            "BPM-9",
            "σf = 3PS/(2bh²) (Pa)",
            24.0e6,
            flexural_strength(p, s, b, w),
            Tolerance::Relative(1e-4),
            src,
        ),
        Check::new(
            "BPM-9",
            "Y(0.5)",
            2.5102,
            senb_y(0.5),
            Tolerance::Relative(1e-4),
            src,
        ),
        Check::new(
            "BPM-9",
            "K_I (Pa·√m)",
            4.2600e6,
            senb_toughness(p, s, b, w, a),
            Tolerance::Relative(1e-4),
            src,
        ),
        Check::new(
            "BPM-9",
            "E_f = PS³/(4bh³δ), δ = 10 µm (Pa)",
            64.0e9,
            p * s.powi(3) / (4.0 * b * w.powi(3) * 10e-6),
            Tolerance::Relative(1e-4),
            src,
        ),
    ]
}
