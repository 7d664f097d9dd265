//! The bond network in the ECS: its energy budget and its determinism.

use tribodem_core::*;
use tribodem_geometry::Vector;
use tribodem_scenarios::BuildOptions;

/// A 12 × 12 hexagonal block of parallel-bonded discs (r = 0.1 mm, t = 1 mm), every disc
/// given a pseudo-random initial velocity of up to `speed` (m/s), no damping.
fn block(speed: f64, tensile_strength: f64, steps: u64, dt: f64) -> tribodem_scenarios::Scenario {
    let text = format!(
        r#"Scenario(
    name: "bonded-block",
    seed: 11,
    shape: disc(thickness: 1.0e-3),
    time_step: {dt:e},
    skin: 1.0e-5,
    materials: [(name: "m", youngs_modulus: 60.0e9, poisson_ratio: 0.25, density: 6050.0)],
    laws: [(pair: ("m", "m"), law: composed(normal: hooke(stiffness: 6.0e7), damping: none,
            tangential: linear_history(stiffness: 2.0e7, gamma_t: 0.0, friction: 0.5), rolling: none))],
    particles: [hexagonal_lattice(origin: (0.0, 0.0), columns: 12, rows: 12, spacing: 2.0e-4,
                radius: (0.9e-4, 1.0e-4), material: "m")],
    bonds: [(pair: ("m", "m"), gap: 0.3e-4, model: parallel(bond_modulus: 200.0e9,
            stiffness_ratio: 3.0, tensile_strength: {tensile_strength:e}, cohesion: {cohesion:e},
            friction_angle: 20.0, moment_contribution: 0.7),
            weak: Some((fraction: 0.3, strength_ratio: 0.5, modulus_ratio: 0.5)))],
    stages: [(name: "vibrate", steps: {steps})],
)"#,
        cohesion = 2.0 * tensile_strength
    );
    let mut s = tribodem_scenarios::parse(&text, "bonded-block.ron").unwrap();
    // initial velocities from a fixed stream
    let mut rng = tribodem_scenarios::generators::SplitMix64::new(5);
    let sites = tribodem_scenarios::generators::hexagonal_lattice(
        Vector::ZERO,
        12,
        12,
        2.0e-4,
        (0.9e-4, 1.0e-4),
        11,
        &[],
    );
    s.particles = sites
        .into_iter()
        .map(|(x, r)| tribodem_scenarios::ParticleSpec::Single {
            position: x,
            radius: r,
            material: "m".into(),
            velocity: Vector::new(rng.uniform() - 0.5, rng.uniform() - 0.5) * (2.0 * speed),
            angular_velocity: (rng.uniform() - 0.5) * 2.0 * speed / r,
            fixed: false,
        })
        .collect();
    s
}

fn build(s: &tribodem_scenarios::Scenario, threads: usize) -> Simulation {
    tribodem_scenarios::build(
        s,
        BuildOptions {
            file: s.name.clone(),
            threads,
            ..Default::default()
        },
    )
    .unwrap()
    .simulation
}

/// Largest |balance − initial balance| (J) over `duration` (s) of free vibration, the
/// initial kinetic energy (J) and the largest energy stored.
fn energy_error(dt: f64, duration: f64) -> (f64, f64, f64) {
    let steps = (duration / dt).round() as u64;
    let s = block(0.05, 1e12, steps, dt);
    let mut sim = build(&s, 1);
    sim.step();
    let first = *sim.world.resource::<EnergyLedger>();
    let (mut worst, mut stored): (f64, f64) = (0.0, 0.0);
    for _ in 0..steps {
        sim.step();
        let l = *sim.world.resource::<EnergyLedger>();
        worst = worst.max((l.balance() - first.balance()).abs());
        stored = stored.max(l.stored);
    }
    let bonds = sim.world.resource::<BondStore>();
    assert_eq!(
        bonds.intact_count as usize,
        bonds.pairs.len(),
        "no bond may break"
    );
    (worst, first.kinetic, stored)
}

#[test]
fn issue_a_vibrating_bonded_block_keeps_its_energy() {
    // no damping, no breaks: kinetic + bond strain + contact energy is conserved up to the
    // bounded O(h²) error of velocity Verlet: halving h divides the error by ≈ 4, and at
    // h = 1 ns (≈ 1/60 of the fastest bond period) it is below 0.1 % of the kinetic energy
    let (e1, kinetic, stored) = energy_error(2e-9, 16e-6);
    let (e2, _, _) = energy_error(1e-9, 16e-6);
    assert!(stored > 0.1 * kinetic, "the bonds store energy");
    let order = (e1 / e2).log2();
    assert!(
        (order - 2.0).abs() < 0.3,
        "error ratio 2^{order:.2} ({e1:e} / {e2:e})"
    );
    assert!(
        e2 < 1e-3 * kinetic,
        "energy error {e2:e} J of {kinetic:e} J"
    );
}

#[test]
fn issue_bond_breaks_are_bit_identical_whatever_the_thread_count() {
    // strong enough to start intact, weak enough that the vibration breaks bonds
    let s = block(2.0, 20e6, 1500, 4e-9);
    let run = |threads| {
        let mut sim = build(&s, threads);
        let mut breaks = Vec::new();
        for _ in 0..1500 {
            sim.step();
            breaks.extend(sim.world.resource::<BondBreaks>().0.iter().copied());
        }
        let store = sim.world.resource::<ParticleStore>().position.clone();
        let ledger = *sim.world.resource::<EnergyLedger>();
        (breaks, store, ledger)
    };
    let (b1, x1, l1) = run(1);
    let (b2, x2, l2) = run(2);
    assert!(!b1.is_empty(), "the vibration should break some bonds");
    assert_eq!(b1, b2);
    assert_eq!(x1, x2);
    assert_eq!(l1, l2);
    assert!(l1.bond_failure > 0.0);
}
