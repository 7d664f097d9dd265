//! Contact bonds with PFC's `linearcbond` semantics, through the ECS (CB-1…CB-3): a bond
//! installed across a gap carries compression and tension from its installed state, its
//! pair's contact law is off while it holds (no slip: its shear strength applies to the
//! whole shear force), and a lattice bonded across gaps has the lattice's confined modulus.

use crate::probe;
use crate::{Check, Tolerance};
use tribodem_contact_laws::BreakMode;
use tribodem_core::*;
use tribodem_geometry::Vector;
use tribodem_scenarios::Scenario;

const PFC: &str = "PFC linearcbond: F = k Δδ from the bonded state, no slip while bonded";

/// Contact-bond stiffnesses of the two-disc cases: k_n = E A/(R_a + R_b) with E = 30 GPa,
/// A = 2 r t = 1e-3 m², R_a + R_b = 1 mm (N/m); k_s = k_n/2.5.
const KN: f64 = 3e10;
const KS: f64 = KN / 2.5;
/// Tensile and shear strengths as forces (N): 50 MPa and 80 MPa on A.
const TENSILE: f64 = 5e4;
const SHEAR: f64 = 8e4;
/// Gap at installation (m).
const GAP: f64 = 1e-6;
/// Drive speed (m/s) and time step (s): 1e-10 m a step.
const SPEED: f64 = 0.01;
const DT: f64 = 1e-8;

/// Disc 0 fixed at the origin, disc 1 (the body `b`, r = 0.5 mm) at a gap of 1 µm, bonded
/// by a contact bond; the pair's contact law is a Hookean spring as stiff as the bond with
/// friction μ = 0.5, so that a law left on while the bond holds would show in the force.
fn two_discs(stages: &str) -> Scenario {
    let text = format!(
        r#"Scenario(
    name: "cb-two-discs",
    shape: disc(thickness: 1.0),
    time_step: {DT:e},
    skin: 1.0e-5,
    materials: [(name: "m", youngs_modulus: 30.0e9, poisson_ratio: 0.2, density: 2500.0)],
    laws: [(pair: ("m", "m"), law: composed(normal: hooke(stiffness: {KN:e}), damping: none,
            tangential: linear_history(stiffness: {KS:e}, gamma_t: 0.0, friction: 0.5),
            rolling: none))],
    particles: [single(position: (0.0, 0.0), radius: 0.5e-3, material: "m", fixed: true)],
    bodies: [(name: "b", position: ({x:e}, 0.0), radius: 0.5e-3, material: "m",
              drive: velocity(velocity: (0.0, 0.0)))],
    bonds: [(pair: ("m", "m"), gap: 2.0e-6, model: contact(modulus: 30.0e9, stiffness_ratio: 2.5,
            tensile_strength: 50.0e6, shear_strength: 80.0e6))],
    stages: [{stages}],
)"#,
        x = 1e-3 + GAP,
    );
    tribodem_scenarios::parse(&text, "cb-two-discs.ron").expect("the CB scenario parses")
}

/// A stage of `steps` steps moving the body at (vx, vy) (m/s).
fn stage(name: &str, steps: u64, v: (f64, f64)) -> String {
    format!(
        r#"(name: "{name}", steps: {steps}, drives: [(target: "b",
            drive: velocity(velocity: ({:e}, {:e})))]),"#,
        v.0, v.1
    )
}

/// The force the pair exerts on the body (N), in the pair's frame: (along n, along
/// t = ẑ × n), n the unit vector from disc 0 to the body.
fn body_reaction(sim: &mut Simulation) -> Vector {
    let mut q = sim
        .world
        .query_filtered::<&Reaction, bevy_ecs::query::With<RigidBody>>();
    let r = q
        .single(&sim.world)
        .map_or(Vector::splat(f64::NAN), |r| r.0);
    let n = probe::particle(sim, 1).position.normalize();
    Vector::new(r.dot(n), r.dot(Vector::new(-n.y, n.x)))
}

/// What a run saw: the reaction after `at` steps (normal, shear), the largest magnitudes of
/// each before the break, and the break (step, mode).
/// `after`: the normal reaction ten steps after the break, and what the contact law gives
/// at that step's overlap, K_c δ (N).
struct Run {
    at: Vector,
    peak: Vector,
    broke: Option<(u64, BreakMode)>,
    after: (f64, f64),
}

/// Steps run on after a break, for `Run::after`.
const AFTER: u64 = 10;

fn run(s: &Scenario, at: u64) -> Run {
    let mut sim = probe::build(s);
    let mut out = Run {
        at: Vector::splat(f64::NAN),
        peak: Vector::ZERO,
        broke: None,
        after: (f64::NAN, f64::NAN),
    };
    for step in 1..=s.total_steps() {
        sim.step();
        if let Some(b) = sim.world.resource::<BondBreaks>().0.first() {
            out.broke = Some((b.step, b.mode));
            (0..AFTER).for_each(|_| sim.step());
            let overlap = 1e-3 - probe::particle(&mut sim, 1).position.length();
            out.after = (body_reaction(&mut sim).x, KN * overlap.max(0.0));
            break;
        }
        let r = body_reaction(&mut sim);
        out.peak = out.peak.max(r.abs());
        if step == at {
            out.at = r;
        }
    }
    out
}

/// CB-1: a contact bond installed across a 1 µm gap, pushed by 0.5 µm (still a gap), by
/// 2 µm (1 µm overlap: the bond's spring alone, not the contact law beside it) and pulled
/// to its tensile strength.
pub fn cb1() -> Vec<Check> {
    let v = SPEED * DT; // m a step
    let pushed = two_discs(&stage("push", 20_000, (-SPEED, 0.0)));
    let half = run(&pushed, 5_000);
    let full = run(&pushed, 20_000);
    let pulled = two_discs(&stage("pull", 30_000, (SPEED, 0.0)));
    let pull = run(&pulled, 5_000);
    let mut out = vec![
        Check::new(
            "CB-1",
            "compression across the gap, closed by 0.5 µm: F on b (N)",
            KN * 5_000.0 * v,
            half.at.x,
            Tolerance::Relative(1e-9),
            PFC,
        ),
        Check::new(
            "CB-1",
            "closed by 2 µm (1 µm overlap): F on b is the bond's alone (N)",
            KN * 20_000.0 * v,
            full.at.x,
            Tolerance::Relative(1e-9),
            PFC,
        ),
        Check::new(
            "CB-1",
            "tension, opened by 0.5 µm: F on b (N)",
            -KN * 5_000.0 * v,
            pull.at.x,
            Tolerance::Relative(1e-9),
            PFC,
        ),
    ];
    let (step, mode) = pull.broke.unwrap_or((0, BreakMode::Shear));
    out.push(Check::new(
        "CB-1",
        "opening at the tensile break (µm), within one step",
        TENSILE / KN * 1e6,
        step as f64 * v * 1e6,
        Tolerance::Absolute(v * 1e6),
        PFC,
    ));
    out.push(Check::new(
        "CB-1",
        "break mode is tension (1 = yes)",
        1.0,
        (mode == BreakMode::Tension) as u8 as f64,
        Tolerance::Absolute(0.0),
        PFC,
    ));
    out
}

/// CB-3: the contact bond's shear strength is a force, whatever the normal force: slid
/// along the tangent from the installed state, and after pressing the pair 1 µm into
/// overlap (6e4 N of compression, which a contact law with μ = 0.5 would have turned into
/// 3e4 N more of sliding resistance), it breaks in shear at the same slip, S/k_s, with a
/// shear force on the body (along the pair's tangent) of S. The bond turns by slip/L ≈
/// 7 mrad on the way, which moves the break by far less than the 0.1 % tolerance.
pub fn cb3() -> Vec<Check> {
    let v = SPEED * DT;
    let slide = 100_000;
    let mut out = Vec::new();
    for (label, press) in [
        ("no normal load", 0),
        ("after 6e4 N of compression", 20_000),
    ] {
        let mut stages = String::new();
        if press > 0 {
            stages.push_str(&stage("press", press, (-SPEED, 0.0)));
        }
        stages.push_str(&stage("slide", slide, (0.0, SPEED)));
        let r = run(&two_discs(&stages), 0);
        let (step, mode) = r.broke.unwrap_or((0, BreakMode::Tension));
        out.push(Check::new(
            "CB-3",
            &format!("slip at the shear break (µm), {label}"),
            SHEAR / KS * 1e6,
            (step - press) as f64 * v * 1e6,
            Tolerance::Relative(1e-3),
            PFC,
        ));
        out.push(Check::new(
            "CB-3",
            &format!("largest shear force on b (along t) before the break (N), {label}"),
            SHEAR,
            r.peak.y,
            Tolerance::Relative(1e-3),
            PFC,
        ));
        out.push(Check::new(
            "CB-3",
            &format!("break mode is shear (1 = yes), {label}"),
            1.0,
            (mode == BreakMode::Shear) as u8 as f64,
            Tolerance::Absolute(0.0),
            PFC,
        ));
        if press > 0 {
            out.push(Check::new(
                "CB-3",
                "after the break the contact law carries the overlap: F_n on b (N) = K_c δ",
                r.after.1,
                r.after.0,
                Tolerance::Relative(1e-9),
                "PFC linearcbond: on breakage the linear law acts from the current geometry",
            ));
        }
    }
    out
}

/// Lattice spacing of CB-2 (m): discs of r = 0.5 m, 0.1 m apart.
const SPACING: f64 = 1.1;

/// A 9 × 9 hexagonal lattice of discs (r = 0.5 m, t = 1 m) 0.1 m apart, contact-bonded
/// across the gaps with k_n = E A/(R_a + R_b) = 1 N/m and k_s = k_n/2.
fn gapped_lattice() -> Scenario {
    let text = format!(
        r#"Scenario(
    name: "cb-2-lattice",
    shape: disc(thickness: 1.0),
    time_step: 1.0e-3,
    skin: 0.01,
    materials: [(name: "m", youngs_modulus: 1.0, poisson_ratio: 0.2, density: 1.0)],
    laws: [(pair: ("m", "m"), law: composed(normal: hooke(stiffness: 1.0), damping: none,
            tangential: none, rolling: none))],
    particles: [hexagonal_lattice(origin: (0.0, 0.0), columns: 9, rows: 9, spacing: {SPACING:e},
                radius: (0.5, 0.5), material: "m")],
    bonds: [(pair: ("m", "m"), gap: 0.11, model: contact(modulus: 1.0, stiffness_ratio: 2.0,
            tensile_strength: 1.0e9, shear_strength: 1.0e9))],
    stages: [(name: "strain", steps: 1)],
)"#
    );
    tribodem_scenarios::parse(&text, "cb-2-lattice.ron").expect("the CB-2 scenario parses")
}

/// σxx (N/m, per unit thickness) around the central particle after one step of the affine
/// strain (εxx, 0).
fn confined_stress(strain: f64) -> f64 {
    crate::bpm::bond_stress_at_centre(&gapped_lattice(), 4 * 9 + 4, SPACING, (strain, 0.0)).0
}

/// CB-2: the confined modulus M = λ + 2μ of a hexagonal lattice bonded across gaps, in
/// compression and in tension. The lattice constants do not depend on the spacing (docs/VALIDATION.md
/// §3.4 with Kn, Ks of the bond): M = E/(1 − ν²), E = 2√3Kn(Kn+Ks)/(3Kn+Ks),
/// ν = (Kn−Ks)/(3Kn+Ks); Ks/Kn = 1/2 gives M = 1.51554 N/m.
pub fn cb2() -> Vec<Check> {
    let (kn, ks) = (1.0, 0.5);
    let e = 2.0 * 3f64.sqrt() * kn * (kn + ks) / (3.0 * kn + ks);
    let nu = (kn - ks) / (3.0 * kn + ks);
    let m = e / (1.0 - nu * nu);
    let eps = 1e-9;
    let src = "docs/VALIDATION.md §3.4 lattice constants; PFC linearcbond";
    vec![
        Check::new(
            "CB-2",
            "confined modulus M in compression (N/m), gapped lattice",
            m,
            confined_stress(-eps) / -eps,
            Tolerance::Relative(1e-6),
            src,
        ),
        Check::new(
            "CB-2",
            "confined modulus M in tension (N/m), gapped lattice",
            m,
            confined_stress(eps) / eps,
            Tolerance::Relative(1e-6),
            src,
        ),
        Check::new(
            "CB-2",
            "M from the formula vs 1.51554 N/m",
            1.51554,
            m,
            Tolerance::Absolute(1e-5),
            "E = 1.48461, ν = 0.14286 (docs/VALIDATION.md BPM-5 table, Ks/Kn = 0.5)",
        ),
    ]
}
