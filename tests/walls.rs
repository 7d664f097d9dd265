//! Walls end to end: a servo-controlled platen reaches its target force, a segment wall
//! bounces a disc like a half-plane does.

use tribodem_core::*;
use tribodem_scenarios::{build, parse, BuildOptions};

fn run(text: &str) -> Simulation {
    let s = parse(text, "walls.ron").unwrap();
    let steps = s.total_steps();
    let mut e = build(
        &s,
        BuildOptions {
            file: "walls.ron".into(),
            ..Default::default()
        },
    )
    .unwrap();
    let outcome = e.simulation.run(steps, |_| {});
    assert_eq!(outcome, RunOutcome::Completed { steps });
    e.simulation
}

/// A lid servo-controlled to 2 N squeezes a column of three discs on a floor: at rest, the lid
/// reaction and the floor reaction are both 2 N (no gravity), and the force balance holds.
#[test]
fn servo_wall_reaches_its_target_force() {
    let sim = &mut run(r#"Scenario(
    name: "servo-lid", shape: disc(thickness: 0.01), time_step: 2e-6, skin: 1e-3,
    damping: (local: 0.5),
    materials: [(name: "a", youngs_modulus: 1e9, poisson_ratio: 0.3, density: 1000.0),
                (name: "w", youngs_modulus: 1e9, poisson_ratio: 0.3, density: 1.0, rigid: true)],
    laws: [(pair: ("a", "a"), law: composed(normal: hooke(stiffness: 1e5), damping: restitution(coefficient: 0.5), tangential: none, rolling: none)),
           (pair: ("a", "w"), law: composed(normal: hooke(stiffness: 1e5), damping: restitution(coefficient: 0.5), tangential: none, rolling: none))],
    particles: [single(position: (0.0, 0.01), radius: 0.01, material: "a"),
                single(position: (0.0, 0.03), radius: 0.01, material: "a"),
                single(position: (0.0, 0.05), radius: 0.01, material: "a")],
    walls: [(name: "floor", shape: half_plane(point: (0.0, 0.0), normal: (0.0, 1.0)), material: "w"),
            (name: "lid", shape: half_plane(point: (0.0, 0.0605), normal: (0.0, -1.0)), material: "w",
             drive: servo(direction: (0.0, -1.0), target_force: 2.0, ramp_time: 0.01, gain: 0.01, max_speed: 0.1))],
    stages: [(name: "squeeze", steps: 40000)],
)"#);
    let walls = sim.world.resource::<WallStore>();
    let (floor, lid) = (walls.reaction[0], walls.reaction[1]);
    assert!((lid.y - 2.0).abs() < 1e-3, "lid reaction {lid:?}");
    assert!((floor.y + 2.0).abs() < 1e-3, "floor reaction {floor:?}");
    // three contacts in series carry 2 N: each overlap is 2 N / 1e5 N/m = 20 µm
    let mut q = sim.world.query::<(&ParticleId, &Position)>();
    let mut y: Vec<(u32, f64)> = q.iter(&sim.world).map(|(i, p)| (i.0, p.0.y)).collect();
    y.sort_by_key(|p| p.0);
    assert!(
        ((0.01 - y[0].1) - 2e-5).abs() < 1e-7,
        "floor overlap {}",
        0.01 - y[0].1
    );
}

/// A disc dropped on a segment lands and rebounds as on a half-plane (e = 1 Hooke law).
#[test]
fn segment_wall_bounces_a_disc() {
    let text = |shape: &str| {
        format!(
            r#"Scenario(
    name: "segment", shape: disc(thickness: 0.01), time_step: 1e-5, skin: 1e-3,
    materials: [(name: "a", youngs_modulus: 1e9, poisson_ratio: 0.3, density: 1000.0),
                (name: "w", youngs_modulus: 1e9, poisson_ratio: 0.3, density: 1.0, rigid: true)],
    laws: [(pair: ("a", "a"), law: composed(normal: hooke(stiffness: 1e4), damping: none, tangential: none, rolling: none)),
           (pair: ("a", "w"), law: composed(normal: hooke(stiffness: 1e4), damping: none, tangential: none, rolling: none))],
    particles: [single(position: (0.0, 0.011), radius: 0.01, material: "a", velocity: (0.0, -0.1))],
    walls: [(name: "floor", shape: {shape}, material: "w")],
    stages: [(name: "drop", steps: 3000)],
)"#
        )
    };
    let mut a = run(&text("segment(start: (-0.05, 0.0), end: (0.05, 0.0))"));
    let mut b = run(&text("half_plane(point: (0.0, 0.0), normal: (0.0, 1.0))"));
    let v = |sim: &mut Simulation| {
        let mut q = sim.world.query::<&Velocity>();
        q.iter(&sim.world).next().unwrap().0
    };
    let (va, vb) = (v(&mut a), v(&mut b));
    assert!((va.y - 0.1).abs() < 1e-3, "rebound {va:?}");
    assert_eq!(va, vb, "segment and half-plane give the same bounce");
}

/// A body on a `spring` drive, alone (its particle far from the one disc): it starts at rest
/// at the anchor, which moves at v, so u = x − x_a obeys ü = −ω² u, u(0) = 0, u̇(0) = −v:
/// u(t) = −(v/ω) sin ωt, ω = √(k/m). Checked after 3/4 of a period (u = +v/ω) for the
/// explicit solver (velocity Verlet) and for NSCD (Moreau–Jean, θ = ½), each within 1 % of
/// the amplitude at 200 steps per period.
#[test]
fn a_spring_driven_body_oscillates_about_its_moving_anchor() {
    let (k, density, r, t) = (50.0, 1000.0, 0.01, 0.01);
    let m = density * std::f64::consts::PI * r * r * t;
    let omega = (k / m).sqrt();
    let period = 2.0 * std::f64::consts::PI / omega;
    let h = period / 200.0;
    let v = 0.1;
    for (solver, law) in [
        (
            "explicit",
            "composed(normal: hooke(stiffness: 1e5), damping: none, tangential: none, rolling: none)",
        ),
        ("nscd(theta: 0.5)", "nscd(iqs_clb(friction: 0.0))"),
    ] {
        let sim = &mut run(&format!(
            r#"Scenario(
    name: "spring-body", solver: {solver}, shape: disc(thickness: {t}), time_step: {h:e}, skin: 1e-3,
    materials: [(name: "a", youngs_modulus: 1e9, poisson_ratio: 0.3, density: {density})],
    laws: [(pair: ("a", "a"), law: {law})],
    particles: [single(position: (1.0, 0.0), radius: 0.01, material: "a")],
    bodies: [(name: "probe", position: (0.0, 0.0), radius: {r}, material: "a")],
    stages: [(name: "pull", steps: 150, drives: [
        (target: "probe", drive: spring(stiffness: {k:e}, velocity: ({v}, 0.0)))])],
)"#
        ));
        let mut q = sim.world.query::<(&RigidBody, &Position)>();
        let x = q.iter(&sim.world).next().unwrap().1 .0.x;
        let anchor = v * 150.0 * h;
        let u = x - anchor;
        let expected = v / omega; // sin(3π/2) = −1 in u = −(v/ω) sin ωt
        assert!(
            (u - expected).abs() < 0.01 * expected,
            "{solver}: u = {u}, expected {expected}"
        );
    }
}
