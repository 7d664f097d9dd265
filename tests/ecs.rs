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
