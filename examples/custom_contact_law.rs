//! A new contact law added from outside the core crates: a linear spring with a constant
//! cohesive force F_c acting while the gap is below a range d_w (the simplest "unilateral
//! cohesive" law of the MoS2 study), registered by name and used from a scenario file as
//! `custom((name: "linear_cohesive", parameters: {...}))`.
//!
//! `cargo run --release --example custom_contact_law`

use std::sync::Arc;
use tribodem_contact_laws::*;
use tribodem_scenarios::{build, parse, BuildOptions};

/// F_n = k δ − F_c for −d_w < δ (attraction F_c inside the range), 0 beyond.
#[derive(Debug)]
struct LinearCohesive {
    stiffness: f64,
    cohesion: f64,
    range: f64,
}

impl ContactLaw for LinearCohesive {
    fn name(&self) -> &str {
        "linear_cohesive"
    }

    fn response(&self, s: &ContactState, _h: &mut ContactHistory) -> ContactResponse {
        if s.overlap <= -self.range {
            return ContactResponse::default();
        }
        let elastic = self.stiffness * s.overlap.max(0.0);
        let f = elastic - self.cohesion;
        ContactResponse {
            force: s.normal * f,
            normal_force: f,
            rolling_torque: 0.0,
            energy: ContactEnergy {
                stored: 0.5 * self.stiffness * s.overlap.max(0.0).powi(2),
                ..Default::default()
            },
        }
    }

    fn stiffness(&self, _r: f64, _m: f64, _d: f64) -> StiffnessEstimate {
        StiffnessEstimate {
            normal: self.stiffness,
            tangential: 0.0,
            damping_ratio: 0.0,
        }
    }

    fn range(&self) -> f64 {
        self.range
    }
}

/// The registry with the new law.
pub fn registry() -> LawRegistry {
    let mut r = LawRegistry::default();
    r.register(
        "linear_cohesive",
        &["stiffness", "cohesion", "range"],
        |spec, _ctx| {
            let law = LinearCohesive {
                stiffness: spec.parameter("stiffness")?,
                cohesion: spec.parameter("cohesion")?,
                range: spec.parameter("range")?,
            };
            if law.cohesion < 0.0 || law.range < 0.0 {
                return Err(LawError::Invalid {
                    law: "linear_cohesive".into(),
                    message: "cohesion and range must be ≥ 0".into(),
                });
            }
            Ok(Arc::new(law))
        },
    );
    r
}

/// A disc on a floor, pulled up by an upward initial velocity; returns its final height (m).
pub fn run(cohesion: f64) -> f64 {
    let text = format!(
        r#"Scenario(
    name: "cohesive-pull", shape: disc(thickness: 0.01), time_step: 1e-5, skin: 1e-4,
    materials: [(name: "a", youngs_modulus: 1e9, poisson_ratio: 0.3, density: 1000.0),
                (name: "floor", youngs_modulus: 1e9, poisson_ratio: 0.3, density: 1.0, rigid: true)],
    laws: [(pair: ("a", "floor"), law: custom((name: "linear_cohesive",
                parameters: {{"stiffness": 1e4, "cohesion": {cohesion}, "range": 1e-3}}))),
           (pair: ("a", "a"), law: composed(normal: hooke(stiffness: 1e4), damping: none, tangential: none, rolling: none))],
    particles: [single(position: (0.0, 0.01), radius: 0.01, material: "a", velocity: (0.0, 0.05))],
    walls: [(name: "floor", shape: half_plane(point: (0.0, 0.0), normal: (0.0, 1.0)), material: "floor")],
    stages: [(name: "pull", steps: 20000)],
)"#
    );
    let scenario = parse(&text, "cohesive.ron").expect("valid scenario");
    let registry = registry();
    let mut experiment = build(
        &scenario,
        BuildOptions {
            file: "cohesive.ron".into(),
            registry: Some(&registry),
            ..Default::default()
        },
    )
    .expect("buildable");
    let sim = &mut experiment.simulation;
    sim.run(scenario.total_steps(), |_| {});
    let mut q = sim.world.query::<&tribodem_core::Position>();
    q.iter(&sim.world).next().unwrap().0.y
}

fn main() {
    println!(
        "height after 0.2 s: with cohesion {:.4e} m, without {:.4e} m",
        run(0.5),
        run(0.0)
    );
}

#[test]
fn a_law_registered_outside_the_core_acts_in_a_scenario() {
    // m = 3.14e-3 kg at 0.05 m/s: kinetic energy 3.9e-6 J; a 0.5 N cohesion over 1 mm holds
    // up to 5e-4 J, so the disc stays; without cohesion it flies off at 0.05 m/s.
    let held = run(0.5);
    let free = run(0.0);
    assert!(held < 0.01 + 1e-3, "held by cohesion: {held}");
    assert!(free > 0.01 + 5e-3, "free flight: {free}");
}
