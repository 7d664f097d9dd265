//! An experiment that mixes two contact laws for two material pairs: glass beads interact
//! by Hertz–Mindlin with restitution, while beads and a steel floor interact by a linear
//! spring–dashpot with a history spring (LAMMPS would need `pair_style granular` with
//! per-type coefficients; here it is one table in the scenario).
//!
//! `cargo run --release --example mixed_contact_laws`

use tribodem_core::{EnergyLedger, PairTable};
use tribodem_scenarios::{build, parse, BuildOptions};

const SCENARIO: &str = r#"Scenario(
    name: "mixed-laws",
    shape: sphere,
    time_step: 2e-7,
    gravity: (0.0, -9.81),
    skin: 1e-4,
    materials: [
        (name: "glass", youngs_modulus: 48e9, poisson_ratio: 0.2, density: 2800.0),
        (name: "steel", youngs_modulus: 210e9, poisson_ratio: 0.3, density: 7850.0, rigid: true),
    ],
    laws: [
        (pair: ("glass", "glass"), law: composed(
            normal: hertz, damping: restitution(coefficient: 0.7),
            tangential: mindlin(friction: 0.3), rolling: none)),
        (pair: ("glass", "steel"), law: composed(
            normal: hooke(stiffness: 1e6), damping: restitution(coefficient: 0.5),
            tangential: linear_history(stiffness: 2.857e5, gamma_t: 0.0, friction: 0.4), rolling: none)),
    ],
    particles: [
        jittered_lattice(origin: (0.0, 0.0), columns: 8, rows: 4, spacing: 1.3e-3,
                         diameter: (0.9e-3, 1.1e-3), material: "glass"),
    ],
    walls: [(name: "floor", shape: half_plane(point: (0.0, 0.0), normal: (0.0, 1.0)), material: "steel")],
    stages: [(name: "drop", steps: 150000)],
)"#;

/// Run the experiment; returns (law names in use, contacts at the end).
pub fn run() -> (Vec<String>, u64) {
    let scenario = parse(SCENARIO, "mixed-laws.ron").expect("valid scenario");
    let mut experiment = build(
        &scenario,
        BuildOptions {
            file: "mixed-laws.ron".into(),
            ..Default::default()
        },
    )
    .expect("buildable scenario");
    let sim = &mut experiment.simulation;
    let outcome = sim.run(scenario.total_steps(), |_| {});
    assert!(
        matches!(outcome, tribodem_core::RunOutcome::Completed { .. }),
        "{outcome:?}"
    );
    let laws = sim
        .world
        .resource::<PairTable>()
        .laws
        .iter()
        .map(|l| l.name().to_string())
        .collect();
    (laws, sim.world.resource::<EnergyLedger>().contacts)
}

fn main() {
    let (laws, contacts) = run();
    println!("laws in use: {laws:?}; {contacts} contacts after the drop");
}

#[test]
fn two_laws_act_in_one_experiment() {
    let (laws, contacts) = run();
    assert!(
        laws.contains(&"hertz+restitution+mindlin+none".to_string()),
        "{laws:?}"
    );
    assert!(
        laws.contains(&"hooke+restitution+linear_history+none".to_string()),
        "{laws:?}"
    );
    assert!(
        contacts > 8,
        "the beads rest on the floor and on each other: {contacts}"
    );
}
