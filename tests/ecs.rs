//! The components are the truth between steps: the solver sees edits by user systems.

use bevy_ecs::prelude::*;
use tribodem_core::*;
use tribodem_scenarios::{build, parse, BuildOptions};

const FREE_DISC: &str = r#"Scenario(
    name: "free-disc", shape: disc(thickness: 0.01), time_step: 1e-4, skin: 1e-3,
    materials: [(name: "a", youngs_modulus: 1e9, poisson_ratio: 0.3, density: 1000.0)],
    laws: [(pair: ("a", "a"), law: composed(normal: hooke(stiffness: 1e4), damping: none, tangential: none, rolling: none))],
    particles: [single(position: (0.0, 0.0), radius: 0.01, material: "a")],
    stages: [(name: "run", steps: 100)],
)"#;

/// At step 10 a user system gives the disc a velocity of 1 m/s; 10 steps later it has moved
/// 10 h × 1 m/s = 1 mm, and the energy budget books the kick as external work.
fn kick(clock: Res<SimulationClock>, mut q: Query<&mut Velocity>) {
    if clock.step == 10 {
        for mut v in &mut q {
            v.0 = tribodem_geometry::Vector::new(1.0, 0.0);
        }
    }
}

#[test]
fn issue_user_system_edits_reach_the_solver() {
    let s = parse(FREE_DISC, "free.ron").unwrap();
    let mut e = build(
        &s,
        BuildOptions {
            file: "free.ron".into(),
            ..Default::default()
        },
    )
    .unwrap();
    let sim = &mut e.simulation;
    sim.schedule.add_systems(kick.in_set(StepSystems::Measure));
    let outcome = sim.run(20, |_| {});
    assert_eq!(
        outcome,
        RunOutcome::Completed { steps: 20 },
        "the edit is external work, not a blow-up"
    );
    let mut q = sim.world.query::<&Position>();
    let x = q.iter(&sim.world).next().unwrap().0.x;
    assert!((x - 1e-3).abs() < 1e-12, "x = {x}");
    let ledger = *sim.world.resource::<EnergyLedger>();
    let kick_energy = 0.5 * 1000.0 * std::f64::consts::PI * 1e-4 * 0.01 * 1.0;
    assert!(
        (ledger.external_work - kick_energy).abs() < 1e-12 * kick_energy.max(1.0),
        "{ledger:?}"
    );
    assert!(ledger.balance().abs() < 1e-9, "{ledger:?}");
}

fn default_experiment() -> Simulation {
    let text = tribodem_scenarios::bundled("default").unwrap();
    let s = parse(text, "bundled:default").unwrap();
    build(
        &s,
        BuildOptions {
            file: "bundled:default".into(),
            ..Default::default()
        },
    )
    .unwrap()
    .simulation
}

fn components_match_the_solver(sim: &mut Simulation) {
    let mut q = sim.world.query::<(&ParticleId, &Position, &Velocity)>();
    let store = sim.world.resource::<ParticleStore>();
    for (id, x, v) in q.iter(&sim.world) {
        let i = id.0 as usize;
        assert_eq!(x.0, store.position[i], "particle {i}");
        assert_eq!(v.0, store.velocity[i], "particle {i}");
    }
}

/// Inside `run` the particles are mirrored into their components only where someone can
/// look (`ComponentSync`): after a run, and after each `step`, the components are the
/// solver's state exactly.
#[test]
fn components_are_the_solver_state_after_a_run_and_after_a_step() {
    let mut sim = default_experiment();
    sim.run(40, |_| {});
    components_match_the_solver(&mut sim);
    sim.step();
    components_match_the_solver(&mut sim);
}

#[derive(Resource, Default)]
struct Heights(Vec<f64>);

fn watch_heights(mut heights: ResMut<Heights>, q: Query<&Position, Without<RigidBody>>) {
    let sum: f64 = q.iter().map(|x| x.0.y).sum();
    heights.0.push(sum);
}

/// A system of the user's added to the schedule sees the current particle state at every
/// step of a `run`, as it does when the steps are taken one by one.
#[test]
fn a_user_system_reads_the_current_particles_at_every_step_of_a_run() {
    let traces: Vec<Vec<f64>> = [true, false]
        .into_iter()
        .map(|one_run| {
            let mut sim = default_experiment();
            sim.world.insert_resource(Heights::default());
            sim.schedule
                .add_systems(watch_heights.in_set(StepSystems::Measure));
            if one_run {
                sim.run(30, |_| {});
            } else {
                for _ in 0..30 {
                    sim.step();
                }
            }
            sim.world.resource::<Heights>().0.clone()
        })
        .collect();
    assert_eq!(traces[0].len(), 30);
    assert_eq!(traces[0], traces[1]);
    // the particles fall: every step shows a new state, none a stale one
    assert!(
        traces[0].windows(2).all(|w| w[1] != w[0]),
        "{:?}",
        traces[0]
    );
}

/// A compressed square block of 48 × 48 discs (2,304: five work items of the contact kernel,
/// which adds a reaction to a partner in the owner's item directly and gathers the others),
/// no gravity, no walls: every contact force has its reaction, so after a step the forces
/// sum to zero to round-off (1e-12 of the largest), and the two thread counts agree bit for
/// bit.
#[test]
fn contact_reactions_balance_across_the_kernels_work_items() {
    let (side, spacing, radius) = (48, 0.019, 0.01);
    let particles: Vec<String> = (0..side * side)
        .map(|k| {
            let (x, y) = ((k % side) as f64 * spacing, (k / side) as f64 * spacing);
            // a little spread in the radii, so the contact forces differ
            let r = radius * (1.0 + 0.02 * ((k * 7919 % 13) as f64 / 13.0));
            format!("single(position: ({x:e}, {y:e}), radius: {r:e}, material: \"a\")")
        })
        .collect();
    let text = format!(
        r#"Scenario(
    name: "block", shape: disc(thickness: 0.01), time_step: 1e-5, skin: 1e-3,
    materials: [(name: "a", youngs_modulus: 1e9, poisson_ratio: 0.3, density: 1000.0)],
    laws: [(pair: ("a", "a"), law: composed(normal: hooke(stiffness: 1e4), damping: mass_velocity(gamma_n: 5.0),
        tangential: linear_history(stiffness: 3e3, gamma_t: 2.5, friction: 0.5), rolling: none))],
    particles: [{}],
    stages: [(name: "run", steps: 3)],
)"#,
        particles.join(",\n        ")
    );
    let forces: Vec<Vec<tribodem_geometry::Vector>> = [1, 2]
        .into_iter()
        .map(|threads| {
            let s = parse(&text, "block.ron").unwrap();
            let mut e = build(
                &s,
                BuildOptions {
                    file: "block.ron".into(),
                    threads,
                    ..Default::default()
                },
            )
            .unwrap();
            e.simulation.run(3, |_| {});
            e.simulation.world.resource::<ParticleStore>().force.clone()
        })
        .collect();
    assert_eq!(forces[0], forces[1], "1 and 2 threads");
    let largest = forces[0].iter().map(|f| f.length()).fold(0.0, f64::max);
    let net = forces[0]
        .iter()
        .fold(tribodem_geometry::Vector::ZERO, |a, f| a + *f);
    assert!(
        largest > 1.0,
        "the block is compressed: largest force {largest} N"
    );
    assert!(
        net.length() < 1e-12 * largest * forces[0].len() as f64,
        "net {net:?}, largest {largest}"
    );
}
