//! docs/VALIDATION.md §1.4 (NS-1 … NS-9): the NSCD solver (Moreau–Jean + NLGS) on the classical
//! rigid-body problems, each built as a scenario file and run through the scenario loader.

use crate::probe::{self, particle, wall_reaction};
use crate::{Check, Tolerance};
use tribodem_contact_laws::{solve_signorini_coulomb, LocalStatus};
use tribodem_core::*;
use tribodem_geometry::Vector;
use tribodem_scenarios::Scenario;

const G: f64 = 9.81;
/// Disc radius of the single-body cases (m); unit thickness, density 1/(π r²): m = 1 kg.
const R: f64 = 0.1;
const H: f64 = 1e-3;

fn rel(t: f64) -> Tolerance {
    Tolerance::Relative(t)
}

/// The solver line of every case: θ = ½, tight tolerance, checks every sweep.
fn solver(tolerance: f64) -> String {
    format!("nscd(theta: 0.5, tolerance: {tolerance:e}, check_every: 1, max_checks: 10000)")
}

/// A scenario text around particles, laws, walls and bodies.
fn scenario(
    gravity: Vector,
    laws: &str,
    particles: &str,
    walls: &str,
    bodies: &str,
    steps: u64,
) -> Scenario {
    let density = 1.0 / (std::f64::consts::PI * R * R);
    // a single disc still needs a (disc, disc) law to load
    let laws = if laws.contains(r#"("disc", "disc")"#) {
        laws.to_owned()
    } else {
        format!(r#"{laws}, (pair: ("disc", "disc"), law: nscd(iqs_clb(friction: 0.0)))"#)
    };
    let text = format!(
        r#"Scenario(
    name: "ns",
    solver: {solver},
    shape: disc(thickness: 1.0),
    time_step: {H:e},
    gravity: ({gx:e}, {gy:e}),
    skin: 0.02,
    materials: [
        (name: "disc", youngs_modulus: 1e9, poisson_ratio: 0.3, density: {density:e}),
        (name: "ground", youngs_modulus: 1e9, poisson_ratio: 0.3, density: 1000.0, rigid: true),
    ],
    laws: [{laws}],
    particles: [{particles}],
    walls: [{walls}],
    bodies: [{bodies}],
    stages: [(name: "run", steps: {steps})],
)"#,
        solver = solver(1e-12),
        gx = gravity.x,
        gy = gravity.y,
    );
    tribodem_scenarios::parse(&text, "ns.ron").unwrap_or_else(|e| panic!("{e}"))
}

const FLOOR: &str = r#"(name: "floor", shape: half_plane(point: (0.0, 0.0), normal: (0.0, 1.0)), material: "ground")"#;

/// Gravity of an incline of angle α (degrees), in the frame of a horizontal floor.
fn incline(alpha_deg: f64) -> Vector {
    let a = alpha_deg.to_radians();
    Vector::new(G * a.sin(), -G * a.cos())
}

fn single(y: f64, velocity: Vector, omega: f64) -> String {
    format!(
        r#"single(position: (0.0, {y:e}), radius: {R:e}, material: "disc", velocity: ({:e}, {:e}), angular_velocity: {omega:e})"#,
        velocity.x, velocity.y
    )
}

/// Run and return the simulation (one thread).
fn run(s: &Scenario, steps: u64) -> Simulation {
    let mut sim = probe::build(s);
    sim.run(steps, |_| {});
    sim
}

/// Lock the rotation of particle 0 (a block that slides but cannot roll).
fn lock_rotation(sim: &mut Simulation) {
    let mut q = sim
        .world
        .query::<(&ParticleId, &mut MomentOfInertia, &mut Velocity)>();
    for (id, mut inertia, mut v) in q.iter_mut(&mut sim.world) {
        if id.0 == 0 {
            inertia.0 = 1e30;
            // writing the velocity marks the particle changed, so the solver re-reads it
            *v = Velocity(v.0);
        }
    }
}

/// A disc (rotation locked: a block) released at rest on an incline of α degrees under
/// `law`, run 100 steps: its acceleration along the incline, the floor reaction (normal,
/// |tangential|) at the end and its angular acceleration.
fn slide(alpha: f64, law: &str, locked: bool) -> (f64, f64, f64, f64) {
    let steps = 100;
    let s = scenario(
        incline(alpha),
        law,
        &single(R, Vector::ZERO, 0.0),
        FLOOR,
        "",
        steps,
    );
    let mut sim = probe::build(&s);
    if locked {
        lock_rotation(&mut sim);
    }
    sim.run(steps, |_| {});
    let p = particle(&mut sim, 0);
    let t = steps as f64 * H;
    let reaction = -wall_reaction(&sim, 0);
    (
        p.velocity.x / t,
        reaction.y,
        reaction.x.abs(),
        p.angular_velocity / t,
    )
}

/// NS-1: a rotation-locked block on an incline, IQS_CLB with μ = 0.5 (α* = 26.565°).
pub fn ns1() -> Vec<Check> {
    let mut checks = Vec::new();
    let src = "docs/VALIDATION.md NS-1 (classical; a = g(sin α − μ cos α) when sliding)";
    let law = r#"(pair: ("disc", "ground"), law: nscd(iqs_clb(friction: 0.5)))"#;
    for (alpha, expected) in [(20.0, 0.0), (27.0, 0.08326), (35.0, 1.60884)] {
        let (a, rn, rt, _) = slide(alpha, law, true);
        let rad = f64::to_radians(alpha);
        let tol = if expected == 0.0 {
            Tolerance::Absolute(1e-9)
        } else {
            rel(1e-4)
        };
        checks.push(Check::new(
            "NS-1",
            &format!("a at {alpha}° (m/s²)"),
            expected,
            a,
            tol,
            src,
        ));
        checks.push(Check::new(
            "NS-1",
            &format!("r_n/h at {alpha}° (N)"),
            G * rad.cos(),
            rn,
            rel(1e-6),
            src,
        ));
        let ratio = if expected == 0.0 { rad.tan() } else { 0.5 };
        checks.push(Check::new(
            "NS-1",
            &format!("|r_t|/r_n at {alpha}°"),
            ratio,
            rt / rn,
            rel(1e-6),
            src,
        ));
    }
    checks
}

/// NS-2: a free disc (I = mr²/2) on an incline with μ = 0.2: rolls iff tan α ≤ 3μ (30.96°).
pub fn ns2() -> Vec<Check> {
    let mut checks = Vec::new();
    let src = "docs/VALIDATION.md NS-2 (rolling a = (2/3) g sin α; slipping a = g(sin α − μ cos α), ω̇ = 2μg cos α / r)";
    let law = r#"(pair: ("disc", "ground"), law: nscd(iqs_clb(friction: 0.2)))"#;
    for (alpha, expected, rolling) in [
        (20.0, 2.23681, true),
        (30.0, 3.27000, true),
        (32.0, 3.53464, false),
        (45.0, 5.54937, false),
    ] {
        let (a, rn, rt, omega_dot) = slide(alpha, law, false);
        let rad = f64::to_radians(alpha);
        checks.push(Check::new(
            "NS-2",
            &format!("a at {alpha}° (m/s²)"),
            expected,
            a,
            rel(2e-5),
            src,
        ));
        if rolling {
            checks.push(Check::new(
                "NS-2",
                &format!("|r_t|/r_n at {alpha}°"),
                rad.tan() / 3.0,
                rt / rn,
                rel(1e-6),
                src,
            ));
        } else {
            let w = 2.0 * 0.2 * G * rad.cos() / R;
            checks.push(Check::new(
                "NS-2",
                &format!("|ω̇| at {alpha}° (rad/s²)"),
                w,
                omega_dot.abs(),
                rel(1e-6),
                src,
            ));
        }
    }
    checks
}

/// NS-3: five stacked discs of 1 kg on the floor: contact forces k·m·g from the top.
pub fn ns3() -> Vec<Check> {
    let law = r#"(pair: ("disc", "disc"), law: nscd(iqs_clb(friction: 0.3))), (pair: ("disc", "ground"), law: nscd(iqs_clb(friction: 0.3)))"#;
    let particles: Vec<String> = (0..5)
        .map(|k| single(R + 2.0 * R * k as f64, Vector::ZERO, 0.0))
        .collect();
    let s = scenario(
        Vector::new(0.0, -G),
        law,
        &particles.join(", "),
        FLOOR,
        "",
        10,
    );
    let sim = run(&s, 10);
    let store = sim.world.resource::<ContactStore>();
    let mut forces: Vec<f64> = store
        .force
        .iter()
        .map(|f| f.length())
        .filter(|f| *f > 0.0)
        .collect();
    forces.push(wall_reaction(&sim, 0).length());
    forces.sort_by(f64::total_cmp);
    let src = "docs/VALIDATION.md NS-3 (exact statics: r_n/h = k m g from the top)";
    let mut checks = vec![Check::new(
        "NS-3",
        "contacts carrying force",
        5.0,
        forces.len() as f64,
        Tolerance::Absolute(0.0),
        src,
    )];
    for (k, f) in forces.iter().enumerate() {
        let expected = G * (k + 1) as f64;
        checks.push(Check::new(
            "NS-3",
            &format!("contact {} from the top (N)", k + 1),
            expected,
            *f,
            rel(1e-6),
            src,
        ));
    }
    checks
}

/// Velocities of the particles after `steps` of a row of touching discs on a horizontal
/// line, the first moving at 1 m/s, with RST_CLB(e) and the given gaps between them (m).
fn row_impact(e: f64, gaps: &[f64], steps: u64) -> Vec<f64> {
    let law = format!(
        r#"(pair: ("disc", "disc"), law: nscd(rst_clb(normal_restitution: {e:e}, friction: 0.0)))"#
    );
    let mut x = 0.0;
    let mut parts = vec![format!(
        r#"single(position: (0.0, 1.0), radius: {R:e}, material: "disc", velocity: (1.0, 0.0))"#
    )];
    for g in gaps {
        x += 2.0 * R + g;
        parts.push(format!(
            r#"single(position: ({x:e}, 1.0), radius: {R:e}, material: "disc")"#
        ));
    }
    let s = scenario(Vector::ZERO, &law, &parts.join(", "), "", "", steps);
    let mut sim = run(&s, steps);
    (0..parts.len() as u32)
        .map(|i| particle(&mut sim, i).velocity.x)
        .collect()
}

/// NS-4: binary head-on collision with restitution e: v1' = (1 − e)v/2, v2' = (1 + e)v/2.
pub fn ns4() -> Vec<Check> {
    let src = "docs/VALIDATION.md NS-4 (exact)";
    let mut checks = Vec::new();
    for e in [1.0, 0.5, 0.0] {
        let v = row_impact(e, &[0.0], 5);
        checks.push(Check::new(
            "NS-4",
            &format!("v1' at e = {e} (m/s)"),
            (1.0 - e) / 2.0,
            v[0],
            Tolerance::Absolute(1e-9),
            src,
        ));
        checks.push(Check::new(
            "NS-4",
            &format!("v2' at e = {e} (m/s)"),
            (1.0 + e) / 2.0,
            v[1],
            Tolerance::Absolute(1e-9),
            src,
        ));
    }
    checks
}

/// NS-5: Newton's cradle of three discs, e = 1: simultaneous (gaps 0) and sequential impacts.
pub fn ns5() -> Vec<Check> {
    let src =
        "docs/VALIDATION.md NS-5 (Moreau-law algebra: simultaneous (−1/3, 2/3, 2/3), sequential (0, 0, 1))";
    let mut checks = Vec::new();
    let simultaneous = row_impact(1.0, &[0.0, 0.0], 3);
    for (k, expected) in [-1.0 / 3.0, 2.0 / 3.0, 2.0 / 3.0].into_iter().enumerate() {
        checks.push(Check::new(
            "NS-5",
            &format!("simultaneous v{}' (m/s)", k + 1),
            expected,
            simultaneous[k],
            Tolerance::Absolute(1e-6),
            src,
        ));
    }
    // the second gap (5 v h) closes well after the first impact
    let sequential = row_impact(1.0, &[0.0, 5.0 * H], 40);
    for (k, expected) in [0.0, 0.0, 1.0].into_iter().enumerate() {
        checks.push(Check::new(
            "NS-5",
            &format!("sequential v{}' (m/s)", k + 1),
            expected,
            sequential[k],
            Tolerance::Absolute(1e-6),
            src,
        ));
    }
    checks
}

const WET: &str = r#"(pair: ("disc", "ground"), law: nscd(iqs_wet_ds_clb(cohesion: 5.0, attraction_distance: 1e-4, static_friction: 0.3, dynamic_friction: 0.3)))"#;

/// NS-6: a disc of 1 kg held on the floor by a cohesion of 5 N (d_w = 0.1 mm) and pulled up
/// by a force F: held iff F ≤ mg + F_c, then a = (F − mg − F_c)/m inside d_w.
pub fn ns6() -> Vec<Check> {
    let src = "docs/VALIDATION.md NS-6 (LMGC90 IQS_WET_DS_CLB)";
    let mut checks = Vec::new();
    for (f, held) in [(10.0, true), (14.0, true), (15.5, false), (20.0, false)] {
        let body = format!(
            r#"(name: "puck", position: (0.0, {R:e}), radius: {R:e}, material: "disc", drive: force(force: (0.0, {f:e})))"#
        );
        let s = scenario(Vector::new(0.0, -G), WET, "", FLOOR, &body, 1);
        let mut sim = run(&s, 1);
        let p = particle(&mut sim, 0);
        let reaction = -wall_reaction(&sim, 0).y;
        if held {
            checks.push(Check::new(
                "NS-6",
                &format!("r_n/h at F = {f} N (N)"),
                G - f,
                reaction,
                rel(1e-6),
                src,
            ));
            checks.push(Check::new(
                "NS-6",
                &format!("v after a step at F = {f} N (m/s)"),
                0.0,
                p.velocity.y,
                Tolerance::Absolute(1e-12),
                src,
            ));
        } else {
            let a = p.velocity.y / H;
            checks.push(Check::new(
                "NS-6",
                &format!("a inside d_w at F = {f} N (m/s²)"),
                f - G - 5.0,
                a,
                rel(1e-6),
                src,
            ));
            checks.push(Check::new(
                "NS-6",
                &format!("r_n/h inside d_w at F = {f} N (N)"),
                -5.0,
                reaction,
                rel(1e-6),
                src,
            ));
            // beyond d_w the cohesion lets go: a = (F − mg)/m
            let s = scenario(Vector::new(0.0, -G), WET, "", FLOOR, &body, 400);
            let mut sim = run(&s, 400);
            let v1 = particle(&mut sim, 0).velocity.y;
            sim.run(1, |_| {});
            let p = particle(&mut sim, 0);
            let gap = p.position.y - R;
            if gap > 1e-4 {
                checks.push(Check::new(
                    "NS-6",
                    &format!("a beyond d_w at F = {f} N (m/s²)"),
                    f - G,
                    (p.velocity.y - v1) / H,
                    rel(1e-6),
                    src,
                ));
            }
        }
    }
    checks
}

/// NS-7: a rotation-locked block on an incline with cohesion: sticks iff
/// mg sin α ≤ μ_s (mg cos α + F_c) (Coulomb on R̄_n = r_n + F_c h).
pub fn ns7() -> Vec<Check> {
    let src = "docs/VALIDATION.md NS-7 (LMGC90 IQS_WET_DS_CLB: Coulomb on r_n + cohn·h)";
    let mut checks = Vec::new();
    // without cohesion both angles slide (tan α > 0.3); with F_c = 5 N the first sticks
    for alpha in [25.0f64, 26.0] {
        let (a, ..) = slide(alpha, WET, true);
        let rad = alpha.to_radians();
        let drive = G * rad.sin();
        let hold = 0.3 * (G * rad.cos() + 5.0);
        let expected = (drive - hold).max(0.0);
        let tol = if expected == 0.0 {
            Tolerance::Absolute(1e-9)
        } else {
            rel(1e-6)
        };
        checks.push(Check::new(
            "NS-7",
            &format!("a at {alpha}° with F_c = 5 N (m/s²)"),
            expected,
            a,
            tol,
            src,
        ));
    }
    checks
}

/// NS-8: a disc rolling without slip on a horizontal floor keeps v, ω; r_t = 0.
pub fn ns8() -> Vec<Check> {
    let src = "docs/VALIDATION.md NS-8 (exact)";
    let law = r#"(pair: ("disc", "ground"), law: nscd(iqs_clb(friction: 0.5)))"#;
    let s = scenario(
        Vector::new(0.0, -G),
        law,
        &single(R, Vector::new(1.0, 0.0), -1.0 / R),
        FLOOR,
        "",
        200,
    );
    let mut sim = run(&s, 200);
    let p = particle(&mut sim, 0);
    let rt = wall_reaction(&sim, 0).x;
    vec![
        Check::new(
            "NS-8",
            "v after 0.2 s (m/s)",
            1.0,
            p.velocity.x,
            Tolerance::Absolute(1e-12),
            src,
        ),
        Check::new(
            "NS-8",
            "ω r after 0.2 s (m/s)",
            -1.0,
            p.angular_velocity * R,
            Tolerance::Absolute(1e-12),
            src,
        ),
        Check::new(
            "NS-8",
            "r_t/h (N)",
            0.0,
            rt,
            Tolerance::Absolute(1e-12),
            src,
        ),
    ]
}

/// NS-9: the local 2×2 Signorini–Coulomb solve (LMGC90 `mu_clb_solver_2d`).
pub fn ns9() -> Vec<Check> {
    let src = "docs/VALIDATION.md NS-9";
    let w = [[3.0, 0.5], [0.5, 2.0]];
    let mut checks = Vec::new();
    let cases: [([f64; 2], LocalStatus, [f64; 2]); 4] = [
        ([0.1, 0.2], LocalStatus::Open, [0.0, 0.0]),
        ([0.05, -1.0], LocalStatus::Stick, [-0.104348, 0.526087]),
        (
            [2.0, -1.0],
            LocalStatus::SlideForward,
            [-0.162162, 0.540541],
        ),
        (
            [-2.0, -1.0],
            LocalStatus::SlideBackward,
            [0.139535, 0.465116],
        ),
    ];
    for (u, status, r_expected) in cases {
        let (r, got) = solve_signorini_coulomb(&w, u, 0.3);
        let label = format!("{status:?} for U_free = {u:?}");
        checks.push(Check::new(
            "NS-9",
            &format!("status {label}"),
            1.0,
            (got == status) as u8 as f64,
            Tolerance::Absolute(0.0),
            src,
        ));
        for (k, name) in ["r_t", "r_n"].iter().enumerate() {
            checks.push(Check::new(
                "NS-9",
                &format!("{name} {label}"),
                r_expected[k],
                r[k],
                Tolerance::Absolute(1e-6),
                src,
            ));
        }
    }
    checks
}
