//! Chung & Ooi (2011) tests 1–4 and the explicit-integrator checks EX-1…EX-8 (docs/VALIDATION.md §1.1,
//! §1.5), run as real simulations of the bundled scenarios.

use crate::probe::{self, crossing};
use crate::{Check, Tolerance};
use tribodem_contact_laws::{DampingSpec, LawSpec, NormalSpec, RollingSpec, TangentialSpec};
use tribodem_geometry::Vector;
use tribodem_materials::{effective_modulus, rayleigh_time_step, Material};
use tribodem_scenarios::{ParticleSpec, Scenario};

const REL: fn(f64) -> Tolerance = Tolerance::Relative;

/// Hertz elastic impact: (δmax, Fmax, tc) for approach speed v (Johnson 1985; docs/VALIDATION.md §3.1):
/// δmax = (15 m* v² / (16 E* √R*))^{2/5}, Fmax = (4/3) E* √R* δmax^{3/2}, tc = 2.9433 δmax / v.
pub fn hertz_impact(m_star: f64, r_star: f64, e_star: f64, v: f64) -> (f64, f64, f64) {
    let dmax = (15.0 * m_star * v * v / (16.0 * e_star * r_star.sqrt())).powf(0.4);
    let fmax = 4.0 / 3.0 * e_star * r_star.sqrt() * dmax.powf(1.5);
    (dmax, fmax, 2.94328 * dmax / v)
}

/// What one impact looked like.
#[derive(Clone, Copy, Debug, Default)]
pub struct Impact {
    /// Largest overlap (m).
    pub max_overlap: f64,
    /// Largest contact force (N).
    pub max_force: f64,
    /// Contact duration, interpolated at δ = 0 (s).
    pub contact_time: f64,
    /// State of particle 0 after the contact.
    pub after: probe::ParticleState,
}

/// Run until the contact ends. `overlap` reads δ and `force` the contact force from the sim.
fn impact(
    s: &Scenario,
    overlap: impl Fn(&mut tribodem_core::Simulation) -> f64,
    force: impl Fn(&mut tribodem_core::Simulation) -> f64,
) -> Impact {
    let mut sim = probe::build(s);
    let dt = s.time_step;
    let mut out = Impact::default();
    let mut prev = overlap(&mut sim);
    let (mut start, mut end) = (None, None);
    for n in 0..s.total_steps() * 4 {
        sim.step();
        let d = overlap(&mut sim);
        let t0 = n as f64 * dt;
        if prev <= 0.0 && d > 0.0 && start.is_none() {
            start = Some(crossing(t0, dt, prev, d));
        }
        if prev > 0.0 && d <= 0.0 && start.is_some() {
            end = Some(crossing(t0, dt, prev, d));
            // a few steps more so the velocities are free-flight values
            sim.step();
            break;
        }
        out.max_overlap = out.max_overlap.max(d);
        out.max_force = out.max_force.max(force(&mut sim));
        prev = d;
    }
    out.contact_time = match (start, end) {
        (Some(a), Some(b)) => b - a,
        _ => f64::NAN,
    };
    out.after = probe::particle(&mut sim, 0);
    out
}

/// Impact of particle 0 (radius r) on wall 0, a floor at y = 0.
fn floor_impact(s: &Scenario, r: f64) -> Impact {
    impact(
        s,
        |sim| r - probe::particle(sim, 0).position.y,
        |sim| probe::wall_reaction(sim, 0).length(),
    )
}

/// Impact of particles 0 and 1, whose radii add up to `reach`.
fn pair_impact(s: &Scenario, reach: f64) -> Impact {
    impact(
        s,
        |sim| {
            let a = probe::particle(sim, 0).position;
            let b = probe::particle(sim, 1).position;
            reach - (a - b).length()
        },
        |sim| probe::particle(sim, 0).force.length(),
    )
}

fn set_material(s: &mut Scenario, index: usize, e: f64, nu: f64, rho: f64) {
    let m = &mut s.materials[index];
    m.youngs_modulus = e;
    m.poisson_ratio = nu;
    m.density = rho;
}

fn set_velocity(s: &mut Scenario, index: usize, v: Vector) {
    if let ParticleSpec::Single { velocity, .. } = &mut s.particles[index] {
        *velocity = v;
    }
}

fn sphere_mass(r: f64, rho: f64) -> f64 {
    4.0 / 3.0 * std::f64::consts::PI * r.powi(3) * rho
}

/// CO-1a/b: two identical spheres, head-on at ±10 m/s.
pub fn co1(
    id: &str,
    e: f64,
    nu: f64,
    rho: f64,
    expected_fmax: f64,
    expected_tc: f64,
) -> Vec<Check> {
    let mut s = probe::bundled("chung-ooi-1");
    set_material(&mut s, 0, e, nu, rho);
    let r = 0.010;
    let hit = pair_impact(&s, 2.0 * r);
    let m = Material::new("m", e, nu, rho);
    let (dmax, fmax, tc) = hertz_impact(
        sphere_mass(r, rho) / 2.0,
        r / 2.0,
        effective_modulus(&m, Some(&m)),
        20.0,
    );
    let src = "docs/VALIDATION.md CO-1 (Chung & Ooi 2011 test 1; Hertz, Johnson 1985)";
    let expected = Expected {
        fmax: expected_fmax,
        tc: expected_tc,
    };
    elastic_impact_checks(
        id,
        src,
        expected,
        (dmax, fmax, tc),
        &hit,
        -hit.after.velocity.x / 10.0,
    )
}

/// CO-2a/b: sphere onto a rigid plane at 0.2 m/s.
pub fn co2(
    id: &str,
    e: f64,
    nu: f64,
    rho: f64,
    expected_fmax: f64,
    expected_tc: f64,
) -> Vec<Check> {
    let mut s = probe::bundled("chung-ooi-2");
    set_material(&mut s, 0, e, nu, rho);
    let r = 0.10;
    let hit = floor_impact(&s, r);
    let m = Material::new("m", e, nu, rho);
    let (dmax, fmax, tc) = hertz_impact(sphere_mass(r, rho), r, effective_modulus(&m, None), 0.2);
    let src = "docs/VALIDATION.md CO-2 (Chung & Ooi 2011 test 2)";
    let expected = Expected {
        fmax: expected_fmax,
        tc: expected_tc,
    };
    elastic_impact_checks(
        id,
        src,
        expected,
        (dmax, fmax, tc),
        &hit,
        hit.after.velocity.y / 0.2,
    )
}

/// The values docs/VALIDATION.md quotes for an elastic impact.
struct Expected {
    fmax: f64,
    tc: f64,
}

/// The checks of an elastic Hertz impact (CO-1, CO-2): docs/VALIDATION.md's quoted Fmax and tc against
/// the analytic formula, the simulation against the formula, and the rebound speed ratio.
fn elastic_impact_checks(
    id: &str,
    src: &str,
    expected: Expected,
    (dmax, fmax, tc): (f64, f64, f64),
    hit: &Impact,
    rebound_ratio: f64,
) -> Vec<Check> {
    vec![
        Check::new(id, "analytic Fmax (N)", expected.fmax, fmax, REL(1e-3), src),
        Check::new(
            id,
            "analytic contact time (s)",
            expected.tc,
            tc,
            REL(1e-3),
            src,
        ),
        Check::new(
            id,
            "max contact force (N)",
            fmax,
            hit.max_force,
            REL(5e-3),
            src,
        ),
        Check::new(id, "contact time (s)", tc, hit.contact_time, REL(5e-3), src),
        Check::new(id, "max overlap (m)", dmax, hit.max_overlap, REL(5e-3), src),
        Check::new(
            id,
            "rebound speed v_out/v_in",
            1.0,
            rebound_ratio,
            REL(1e-3),
            src,
        ),
    ]
}

fn set_law(s: &mut Scenario, law: LawSpec) {
    for l in &mut s.laws {
        l.law = law.clone();
    }
}

/// CO-3a/b (and EX-4): restitution e_out = e_in with Thornton (2013) damping.
pub fn co3(id: &str, e: f64, nu: f64, rho: f64) -> Vec<Check> {
    let mut checks = Vec::new();
    for e_in in [0.2, 0.4, 0.6, 0.8, 1.0] {
        let mut s = probe::bundled("chung-ooi-3");
        set_material(&mut s, 0, e, nu, rho);
        set_law(
            &mut s,
            LawSpec::Composed {
                normal: NormalSpec::Hertz,
                damping: DampingSpec::Restitution { coefficient: e_in },
                tangential: TangentialSpec::None,
                rolling: RollingSpec::None,
            },
        );
        let hit = floor_impact(&s, 0.0025);
        checks.push(Check::new(
            id,
            &format!("e_out for e_in = {e_in}"),
            e_in,
            hit.after.velocity.y / 3.9,
            Tolerance::Absolute(1e-3),
            "docs/VALIDATION.md CO-3, EX-4 (Thornton et al. 2013 damping)",
        ));
    }
    checks
}

/// CO-4a: oblique impact, gross-sliding branch θ ≥ 35°, rigid-body limits of docs/VALIDATION.md §2.2.
pub fn co4(id: &str, e_mod: f64, nu: f64, rho: f64) -> Vec<Check> {
    let (mu, e, speed, r) = (0.092, 0.98, 3.9, 0.0025);
    let mut checks = Vec::new();
    for deg in (35..=85).step_by(5) {
        let theta = (deg as f64).to_radians();
        let mut s = probe::bundled("chung-ooi-4");
        set_material(&mut s, 0, e_mod, nu, rho);
        set_velocity(
            &mut s,
            0,
            Vector::new(speed * theta.sin(), -speed * theta.cos()),
        );
        let hit = floor_impact(&s, r);
        let (vt, vn) = (speed * theta.sin(), speed * theta.cos());
        let a = hit.after;
        let e_t = a.velocity.x / vt;
        let omega = a.angular_velocity;
        let phi = ((a.velocity.x + r * omega) / a.velocity.y)
            .atan()
            .to_degrees();
        let src = "docs/VALIDATION.md CO-4 §2.2 rigid-body sliding limits";
        checks.push(Check::new(
            id,
            &format!("e_t at {deg}°"),
            1.0 - mu * (1.0 + e) / theta.tan(),
            e_t,
            REL(5e-3),
            src,
        ));
        checks.push(Check::new(
            id,
            &format!("ω' at {deg}° (rad/s)"),
            -2.5 * mu * (1.0 + e) * vn / r,
            omega,
            REL(5e-3),
            src,
        ));
        let phi_limit = ((theta.tan() - 3.5 * mu * (1.0 + e)) / e)
            .atan()
            .to_degrees();
        checks.push(Check::new(
            id,
            &format!("rebound angle φ at {deg}° (deg)"),
            phi_limit,
            phi,
            REL(5e-3),
            src,
        ));
    }
    checks
}

/// A sphere of glass onto a rigid floor (the EX-1 set-up), time step f·dt_R.
fn glass_drop(f: f64) -> Scenario {
    let mut s = probe::bundled("chung-ooi-2");
    set_material(&mut s, 0, 48e9, 0.20, 2800.0);
    if let ParticleSpec::Single {
        position,
        radius,
        velocity,
        ..
    } = &mut s.particles[0]
    {
        *radius = 0.010;
        *position = Vector::new(0.0, 0.01001);
        *velocity = Vector::new(0.0, -10.0);
    }
    let glass = Material::new("g", 48e9, 0.20, 2800.0);
    s.time_step = f * rayleigh_time_step(&glass, 0.010);
    let steps = (100e-6 / s.time_step) as u64;
    s.stages[0].steps = steps;
    s
}

/// EX-1: energy conservation of an elastic Hertz impact with velocity Verlet.
pub fn ex1() -> Vec<Check> {
    let mut checks = Vec::new();
    for f in [0.1, 0.01] {
        let s = glass_drop(f);
        let hit = floor_impact(&s, 0.010);
        let ratio = (hit.after.velocity.y / 10.0).powi(2);
        checks.push(Check::new(
            "EX-1",
            &format!("(v_out/v_in)² at dt = {f} dt_R"),
            1.0,
            ratio,
            Tolerance::Absolute(1e-4),
            "docs/VALIDATION.md EX-1 (measured 1+1.5e-5 at f = 0.1)",
        ));
    }
    checks
}

/// A disc squeezed between two fixed walls: an undamped oscillator of stiffness 2k.
fn oscillator(dt_factor: f64) -> (Scenario, f64) {
    let k = 1.0e4;
    let r = 0.01;
    let overlap = 1e-3;
    let text = format!(
        r#"Scenario(
    name: "ex2-oscillator", shape: disc(thickness: 0.01), time_step: 1e-6, skin: 1e-4,
    materials: [(name: "a", youngs_modulus: 1e9, poisson_ratio: 0.3, density: 1000.0),
                (name: "w", youngs_modulus: 1e9, poisson_ratio: 0.3, density: 1000.0, rigid: true)],
    laws: [(pair: ("a", "w"), law: composed(normal: hooke(stiffness: {k}), damping: none, tangential: none, rolling: none)),
           (pair: ("a", "a"), law: composed(normal: hooke(stiffness: 1.0), damping: none, tangential: none, rolling: none))],
    particles: [single(position: (1e-5, 0.0), radius: {r}, material: "a")],
    walls: [(name: "left", shape: half_plane(point: (-{d}, 0.0), normal: (1.0, 0.0)), material: "w"),
            (name: "right", shape: half_plane(point: ({d}, 0.0), normal: (-1.0, 0.0)), material: "w")],
    stages: [(name: "run", steps: 4000)],
)"#,
        d = r - overlap
    );
    let mut s = tribodem_scenarios::parse(&text, "ex2").expect("ex2 scenario");
    let m = 1000.0 * std::f64::consts::PI * r * r * 0.01;
    let omega = (2.0 * k / m).sqrt();
    s.time_step = dt_factor * 2.0 / omega;
    (s, omega)
}

/// EX-2: velocity Verlet is stable iff ω h < 2.
pub fn ex2() -> Vec<Check> {
    let mut out = Vec::new();
    for (factor, stable) in [(0.995, true), (1.005, false)] {
        let (s, omega) = oscillator(factor);
        let mut sim = probe::build(&s);
        let mut amplitude: f64 = 0.0;
        for _ in 0..s.total_steps() {
            sim.step();
            amplitude = amplitude.max(probe::particle(&mut sim, 0).position.x.abs());
            if probe::halted(&sim).is_some() || !amplitude.is_finite() {
                break;
            }
        }
        let bounded = amplitude.is_finite() && amplitude < 5e-4 && probe::halted(&sim).is_none();
        out.push(Check::new(
            "EX-2",
            &format!("bounded (1) at ω·h = {:.3}", omega * s.time_step),
            stable as u8 as f64,
            bounded as u8 as f64,
            Tolerance::Absolute(0.0),
            "docs/VALIDATION.md EX-2: stable iff ω h < 2",
        ));
    }
    out
}

/// EX-3: linear spring–dashpot restitution e_out = e (no tensile clipping).
pub fn ex3() -> Vec<Check> {
    let mut out = Vec::new();
    for e in [0.2, 0.5, 0.8, 0.98] {
        let mut s = probe::bundled("chung-ooi-2");
        set_law(
            &mut s,
            LawSpec::Composed {
                normal: NormalSpec::Hooke { stiffness: 1e7 },
                damping: DampingSpec::Restitution { coefficient: e },
                tangential: TangentialSpec::None,
                rolling: RollingSpec::None,
            },
        );
        // m = 11.3 kg, k = 1e7: tc ≈ π√(m/k) ≈ 3.3 ms; 3300 steps in contact
        s.stages[0].steps = 5000;
        let hit = floor_impact(&s, 0.1);
        out.push(Check::new(
            "EX-3",
            &format!("e_out for e = {e}"),
            e,
            hit.after.velocity.y / 0.2,
            Tolerance::Absolute(2e-4),
            "docs/VALIDATION.md EX-3: ζ = −ln e/√(π² + ln² e)",
        ));
    }
    out
}

/// EX-6: Hertz contact duration and its v^(−1/5) scaling.
pub fn ex6() -> Vec<Check> {
    let mut out = Vec::new();
    let mut durations = Vec::new();
    for v in [0.2, 0.8] {
        let mut s = probe::bundled("chung-ooi-2");
        set_velocity(&mut s, 0, Vector::new(0.0, -v));
        let hit = floor_impact(&s, 0.1);
        let al = Material::new("al", 70e9, 0.30, 2699.0);
        let m = sphere_mass(0.1, 2699.0);
        let e_star = effective_modulus(&al, None);
        let tc = 2.868 * (m * m / (0.1 * e_star * e_star * v)).powf(0.2);
        out.push(Check::new(
            "EX-6",
            &format!("contact time at {v} m/s (s)"),
            tc,
            hit.contact_time,
            REL(5e-3),
            "docs/VALIDATION.md EX-6: tc = 2.868(m*²/(R*E*²v))^(1/5)",
        ));
        durations.push(hit.contact_time);
    }
    out.push(Check::new(
        "EX-6",
        "tc(0.8)/tc(0.2) = 4^(−1/5)",
        4f64.powf(-0.2),
        durations[1] / durations[0],
        REL(5e-3),
        "docs/VALIDATION.md EX-6",
    ));
    out
}

/// EX-7: slip-to-roll of a sphere and a disc launched on a rough floor (MFIX DEM04).
pub fn ex7() -> Vec<Check> {
    let (u0, mu, g) = (1.0, 0.3, 9.81);
    let mut out = Vec::new();
    for sphere in [true, false] {
        let r = 0.01;
        let shape = if sphere {
            "sphere"
        } else {
            "disc(thickness: 0.01)"
        };
        let text = format!(
            r#"Scenario(
    name: "ex7", shape: {shape}, time_step: 2e-6, gravity: (0.0, -{g}), skin: 1e-4,
    materials: [(name: "a", youngs_modulus: 1e9, poisson_ratio: 0.3, density: 2500.0),
                (name: "w", youngs_modulus: 1e9, poisson_ratio: 0.3, density: 1.0, rigid: true)],
    laws: [(pair: ("a", "w"), law: composed(normal: hooke(stiffness: 1e6), damping: restitution(coefficient: 0.3),
              tangential: linear_history(stiffness: 1e6, gamma_t: 0.0, friction: {mu}), rolling: none)),
           (pair: ("a", "a"), law: composed(normal: hooke(stiffness: 1e6), damping: none, tangential: none, rolling: none))],
    particles: [single(position: (0.0, {y}), radius: {r}, material: "a", velocity: ({u0}, 0.0))],
    walls: [(name: "floor", shape: half_plane(point: (0.0, 0.0), normal: (0.0, 1.0)), material: "w")],
    stages: [(name: "run", steps: 100000)],
)"#,
            y = r - 1e-7,
        );
        let s = tribodem_scenarios::parse(&text, "ex7").expect("ex7 scenario");
        let mut sim = probe::build(&s);
        let mut t_stop = f64::NAN;
        let mut prev_slip = u0;
        for n in 0..s.total_steps() {
            sim.step();
            let p = probe::particle(&mut sim, 0);
            let slip = p.velocity.x + r * p.angular_velocity;
            if t_stop.is_nan() && slip <= 0.0 {
                t_stop = crossing(n as f64 * s.time_step, s.time_step, prev_slip, slip);
            }
            prev_slip = slip;
        }
        let p = probe::particle(&mut sim, 0);
        let (ts, uf, label) = if sphere {
            (2.0 * u0 / (7.0 * mu * g), 5.0 * u0 / 7.0, "sphere")
        } else {
            (u0 / (3.0 * mu * g), 2.0 * u0 / 3.0, "disc")
        };
        let src = "docs/VALIDATION.md EX-7 (MFIX DEM04)";
        out.push(Check::new(
            "EX-7",
            &format!("{label}: time to rolling (s)"),
            ts,
            t_stop,
            REL(1e-3),
            src,
        ));
        out.push(Check::new(
            "EX-7",
            &format!("{label}: final speed (m/s)"),
            uf,
            p.velocity.x,
            REL(1e-3),
            src,
        ));
    }
    out
}

/// EX-8: static column of discs, k-th contact from the top overlaps δ_k = k m g / kn.
pub fn ex8() -> Vec<Check> {
    let (m, kn, g, r, t) = (0.01, 1e5, 9.81, 0.01, 0.01);
    let rho = m / (std::f64::consts::PI * r * r * t);
    let mut particles = String::new();
    for k in 0..5 {
        particles.push_str(&format!(
            "single(position: (0.0, {}), radius: {r}, material: \"a\"),",
            r + 2.0 * r * k as f64
        ));
    }
    let text = format!(
        r#"Scenario(
    name: "ex8", shape: disc(thickness: {t}), time_step: 1e-5, gravity: (0.0, -{g}), skin: 1e-4,
    damping: (local: 0.7),
    materials: [(name: "a", youngs_modulus: 1e9, poisson_ratio: 0.3, density: {rho}),
                (name: "w", youngs_modulus: 1e9, poisson_ratio: 0.3, density: 1.0, rigid: true)],
    laws: [(pair: ("a", "w"), law: composed(normal: hooke(stiffness: {kn}), damping: none, tangential: none, rolling: none)),
           (pair: ("a", "a"), law: composed(normal: hooke(stiffness: {kn}), damping: none, tangential: none, rolling: none))],
    particles: [{particles}],
    walls: [(name: "floor", shape: half_plane(point: (0.0, 0.0), normal: (0.0, 1.0)), material: "w")],
    stages: [(name: "settle", steps: 40000)],
)"#
    );
    let s = tribodem_scenarios::parse(&text, "ex8").expect("ex8 scenario");
    let mut sim = probe::build(&s);
    let _ = sim.run(s.total_steps(), |_| {});
    let y: Vec<f64> = (0..5)
        .map(|k| probe::particle(&mut sim, k).position.y)
        .collect();
    let mut out = Vec::new();
    let src = "docs/VALIDATION.md EX-8: δ_k = k m g / kn";
    // contacts from the top: between discs 4–3 (k = 1) … floor–0 (k = 5)
    for k in 1..=5usize {
        let overlap = if k == 5 {
            r - y[0]
        } else {
            2.0 * r - (y[5 - k] - y[4 - k])
        };
        out.push(Check::new(
            "EX-8",
            &format!("overlap of contact {k} from the top (m)"),
            k as f64 * m * g / kn,
            overlap,
            REL(1e-4),
            src,
        ));
    }
    out
}

fn spin_law(s: &mut Scenario) {
    set_law(
        s,
        LawSpec::Composed {
            normal: NormalSpec::Hertz,
            damping: DampingSpec::Restitution { coefficient: 0.5 },
            tangential: TangentialSpec::Mindlin { friction: 0.4 },
            rolling: RollingSpec::None,
        },
    );
}

/// CO-6: sphere onto a rigid plane, V_n = 0.2 m/s, no translation along the plane, spin ω0;
/// gross-sliding branch (χ = 3.5μ(1+e)V_n/(Rω0) ≤ 1): β = −V'_c/V_c = χ − 1 (docs/VALIDATION.md §2.2).
pub fn co6() -> Vec<Check> {
    let (mu, e, vn, r) = (0.4, 0.5, 0.2, 0.1);
    let mut out = Vec::new();
    for omega0 in [10.0, 21.0] {
        let mut s = probe::bundled("chung-ooi-2");
        set_material(&mut s, 0, 70e9, 0.33, 2700.0);
        spin_law(&mut s);
        if let ParticleSpec::Single {
            angular_velocity, ..
        } = &mut s.particles[0]
        {
            *angular_velocity = omega0;
        }
        s.stages[0].steps = 3000;
        let hit = floor_impact(&s, r);
        let a = hit.after;
        let vc = r * omega0;
        let vc_after = a.velocity.x + r * a.angular_velocity;
        let chi = 3.5 * mu * (1.0 + e) * vn / vc;
        out.push(Check::new(
            "CO-6",
            &format!("β = −V'c/Vc at ω0 = {omega0} rad/s (χ = {chi:.3})"),
            chi - 1.0,
            -vc_after / vc,
            REL(1e-2),
            "docs/VALIDATION.md CO-6 §2.2 (gross sliding)",
        ));
    }
    out
}

/// CO-7: two identical spheres meet head-on at ∓0.2 m/s with spins chosen so that the contact
/// points co-move: no tangential force may arise, so ω' = ω0 and V'_t = 0 exactly, and the
/// normal rebound is ±e·0.2 m/s.
pub fn co7() -> Vec<Check> {
    let (omega0, r) = (10.0, 0.1);
    let mut s = probe::bundled("chung-ooi-1");
    set_material(&mut s, 0, 70e9, 0.33, 2700.0);
    spin_law(&mut s);
    s.time_step = 1e-6;
    s.stages[0].steps = 3000;
    for (k, sign) in [(0usize, -1.0f64), (1, 1.0)] {
        if let ParticleSpec::Single {
            position,
            radius,
            velocity,
            angular_velocity,
            ..
        } = &mut s.particles[k]
        {
            *radius = r;
            *position = Vector::new(sign * (r + 5e-6), 0.0);
            *velocity = Vector::new(-sign * 0.2, 0.0);
            // A's contact point moves at ω_A R ŷ, B's at −ω_B R ŷ: co-moving for ω_B = −ω_A
            *angular_velocity = -sign * omega0;
        }
    }
    let hit = pair_impact(&s, 2.0 * r);
    let a = hit.after;
    let src = "docs/VALIDATION.md CO-7 (exact: no relative slip, no tangential force)";
    vec![
        Check::new(
            "CO-7",
            "ω' / ω0 of sphere A",
            1.0,
            a.angular_velocity / omega0,
            REL(1e-6),
            src,
        ),
        Check::new(
            "CO-7",
            "V'_t of sphere A (m/s)",
            0.0,
            a.velocity.y,
            Tolerance::Absolute(1e-6),
            src,
        ),
        Check::new(
            "CO-7",
            "normal rebound of sphere A (m/s)",
            -0.1,
            a.velocity.x,
            REL(1e-3),
            src,
        ),
    ]
}

/// CO-5: a 10 µm steel sphere hits a rigid plane with V_n = 5 m/s and V_t = x μ V_n; in gross
/// sliding (x ≥ 7) Rω'/(μV_n) = −2.5(1+e) = −5 and V'_c/(μV'_n) = x − 7 (docs/VALIDATION.md §2.2, e = 1).
pub fn co5() -> Vec<Check> {
    let (mu, vn, r) = (0.3, 5.0, 10e-6);
    let mut out = Vec::new();
    for x in [10.0, 14.0] {
        let mut s = probe::bundled("chung-ooi-4");
        set_material(&mut s, 0, 208e9, 0.30, 7850.0);
        set_law(
            &mut s,
            LawSpec::Composed {
                normal: NormalSpec::Hertz,
                damping: DampingSpec::None,
                tangential: TangentialSpec::Mindlin { friction: mu },
                rolling: RollingSpec::None,
            },
        );
        if let ParticleSpec::Single {
            position,
            radius,
            velocity,
            ..
        } = &mut s.particles[0]
        {
            *radius = r;
            *position = Vector::new(0.0, r + 1e-9);
            *velocity = Vector::new(x * mu * vn, -vn);
        }
        s.skin = 1e-8;
        s.time_step = 1e-10;
        s.stages[0].steps = 2000;
        let hit = floor_impact(&s, r);
        let a = hit.after;
        let src = "docs/VALIDATION.md CO-5 §2.2 (gross sliding, e = 1)";
        out.push(Check::new(
            "CO-5",
            &format!("Rω'/(μV_n) at x = {x}"),
            -5.0,
            r * a.angular_velocity / (mu * vn),
            REL(5e-3),
            src,
        ));
        out.push(Check::new(
            "CO-5",
            &format!("V'_c/(μV'_n) at x = {x}"),
            x - 7.0,
            (a.velocity.x + r * a.angular_velocity) / (mu * a.velocity.y),
            REL(5e-3),
            src,
        ));
    }
    out
}

/// CO-8: a spinning Al-alloy sphere (R1 = 0.1 m, V_n = 0.2 m/s) onto a quasi-fixed sphere
/// (R2 = 5 R1, ρ2 = 1000 ρ1); gross-sliding branch β = χ − 1 as CO-6 (docs/VALIDATION.md §2.2).
pub fn co8() -> Vec<Check> {
    let (mu, e, vn, r1) = (0.4, 0.5, 0.2, 0.1);
    let mut out = Vec::new();
    for omega0 in [10.0, 21.0] {
        let text = format!(
            r#"Scenario(
    name: "co8", shape: sphere, time_step: 1e-6, skin: 1e-4,
    materials: [(name: "light", youngs_modulus: 70e9, poisson_ratio: 0.33, density: 2700.0),
                (name: "heavy", youngs_modulus: 70e9, poisson_ratio: 0.33, density: 2.7e6)],
    laws: [(pair: ("light", "heavy"), law: composed(normal: hertz, damping: restitution(coefficient: {e}),
              tangential: mindlin(friction: {mu}), rolling: none)),
           (pair: ("light", "light"), law: composed(normal: hertz, damping: none, tangential: none, rolling: none)),
           (pair: ("heavy", "heavy"), law: composed(normal: hertz, damping: none, tangential: none, rolling: none))],
    particles: [single(position: (0.0, 0.60001), radius: {r1}, material: "light", velocity: (0.0, -{vn}), angular_velocity: {omega0}),
                single(position: (0.0, 0.0), radius: 0.5, material: "heavy")],
    stages: [(name: "impact", steps: 3000)],
)"#
        );
        let s = tribodem_scenarios::parse(&text, "co8").expect("co8 scenario");
        let hit = pair_impact(&s, 0.6);
        let a = hit.after;
        let vc = r1 * omega0;
        let chi = 3.5 * mu * (1.0 + e) * vn / vc;
        out.push(Check::new(
            "CO-8",
            &format!("β = −V'c/Vc at ω0 = {omega0} rad/s (χ = {chi:.3})"),
            chi - 1.0,
            -(a.velocity.x + r1 * a.angular_velocity) / vc,
            REL(1e-2),
            "docs/VALIDATION.md CO-8 §2.2 (gross sliding, as CO-6)",
        ));
    }
    out
}
