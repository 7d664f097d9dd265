//! HZ-1…HZ-6 of docs/VALIDATION.md: Hertz analytics, and the Hertz law in a DEM push.

use crate::probe;
use crate::{Check, Tolerance};
use tribodem_contact_laws::hertz::{analyse, line_max_shear, point_max_shear, HertzGeometry};
use tribodem_materials::{effective_modulus, Material};

const SRC: &str = "docs/VALIDATION.md §1.2 (Johnson 1985)";
/// Tolerance for values docs/VALIDATION.md quotes to 5 significant digits.
const QUOTED: Tolerance = Tolerance::Relative(5e-5);

fn wc(nu: f64) -> Material {
    Material::new("WC", 550e9, nu, 15600.0)
}
fn lzo() -> Material {
    Material::new("LZO", 175e9, 0.28, 6050.0)
}

/// HZ-1: E* of WC on LZO by the standard formula.
pub fn hz1() -> Vec<Check> {
    vec![
        Check::new(
            "HZ-1",
            "E*, ν_WC = 0.30 (Pa)",
            144.491e9,
            effective_modulus(&wc(0.30), Some(&lzo())),
            Tolerance::Relative(5e-6),
            SRC,
        ),
        Check::new(
            "HZ-1",
            "E*, ν_WC = 0.23 (Pa)",
            143.097e9,
            effective_modulus(&wc(0.23), Some(&lzo())),
            Tolerance::Relative(5e-6),
            SRC,
        ),
    ]
}

const LOADS: [f64; 5] = [5.0, 10.0, 15.0, 20.0, 25.0];

/// HZ-2: point contact a, p0, δ for P = 5…25 N, R = 0.15 mm, E* = 144.49 GPa.
pub fn hz2() -> Vec<Check> {
    let a = [15.731e-6, 19.820e-6, 22.688e-6, 24.972e-6, 26.900e-6];
    let p0 = [9.647e9, 12.154e9, 13.913e9, 15.314e9, 16.496e9];
    let d = [1.6498e-6, 2.6189e-6, 3.4317e-6, 4.1572e-6, 4.8240e-6];
    let mut out = Vec::new();
    for (k, p) in LOADS.iter().enumerate() {
        let r = analyse(HertzGeometry::Point, *p, 0.15e-3, 144.49e9, 0.28, None);
        out.push(Check::new(
            "HZ-2",
            &format!("a at {p} N (m)"),
            a[k],
            r.contact_radius,
            QUOTED,
            SRC,
        ));
        out.push(Check::new(
            "HZ-2",
            &format!("p0 at {p} N (Pa)"),
            p0[k],
            r.max_pressure,
            Tolerance::Relative(1e-4),
            SRC,
        ));
        out.push(Check::new(
            "HZ-2",
            &format!("δ at {p} N (m)"),
            d[k],
            r.indentation.unwrap_or(f64::NAN),
            QUOTED,
            SRC,
        ));
    }
    out
}

/// HZ-3: maximum subsurface shear on the axis.
pub fn hz3() -> Vec<Check> {
    let (t28, z28) = point_max_shear(0.28);
    let (t30, z30) = point_max_shear(0.30);
    let r = analyse(HertzGeometry::Point, 25.0, 0.15e-3, 144.49e9, 0.28, None);
    let tol = Tolerance::Relative(1e-3);
    vec![
        Check::new("HZ-3", "τ1max/p0, ν = 0.28", 0.3146, t28, tol, SRC),
        Check::new("HZ-3", "z/a of τ1max, ν = 0.28", 0.4742, z28, tol, SRC),
        Check::new("HZ-3", "τ1max/p0, ν = 0.30", 0.3100, t30, tol, SRC),
        Check::new("HZ-3", "z/a of τ1max, ν = 0.30", 0.4809, z30, tol, SRC),
        Check::new(
            "HZ-3",
            "τ1max at 25 N (Pa)",
            5.190e9,
            r.max_shear_stress,
            tol,
            SRC,
        ),
        Check::new(
            "HZ-3",
            "depth of τ1max at 25 N (m)",
            12.76e-6,
            r.max_shear_depth,
            tol,
            SRC,
        ),
    ]
}

/// HZ-4: maximum surface tension (1 − 2ν)p0/3 at the contact edge.
pub fn hz4() -> Vec<Check> {
    let expected = [1414.9e6, 1782.6e6, 2040.6e6, 2246.0e6, 2419.4e6];
    LOADS
        .iter()
        .zip(expected)
        .map(|(p, e)| {
            let r = analyse(HertzGeometry::Point, *p, 0.15e-3, 144.49e9, 0.28, None);
            Check::new(
                "HZ-4",
                &format!("σ_edge at {p} N (Pa)"),
                e,
                r.max_tensile_stress,
                Tolerance::Relative(1e-4),
                SRC,
            )
        })
        .collect()
}

/// HZ-5: line contact, P' = 5…25 N/mm.
pub fn hz5() -> Vec<Check> {
    let b = [2.571e-6, 3.636e-6, 4.453e-6, 5.142e-6, 5.748e-6];
    let p0 = [1.238e9, 1.751e9, 2.145e9, 2.476e9, 2.769e9];
    let tol = Tolerance::Relative(1e-3);
    let mut out = Vec::new();
    for (k, p) in LOADS.iter().enumerate() {
        let r = analyse(HertzGeometry::Line, p * 1e3, 0.15e-3, 144.49e9, 0.28, None);
        out.push(Check::new(
            "HZ-5",
            &format!("b at {p} N/mm (m)"),
            b[k],
            r.contact_radius,
            tol,
            SRC,
        ));
        out.push(Check::new(
            "HZ-5",
            &format!("p0 at {p} N/mm (Pa)"),
            p0[k],
            r.max_pressure,
            tol,
            SRC,
        ));
    }
    let (t, z) = line_max_shear();
    out.push(Check::new("HZ-5", "τ1max/p0 (line)", 0.3003, t, tol, SRC));
    out.push(Check::new(
        "HZ-5",
        "z/b of τ1max (line)",
        0.7862,
        z,
        tol,
        SRC,
    ));
    out
}

/// HZ-6: a slow quasi-static push of a WC sphere (R = 0.15 mm, kinematic) into a rigid-backed
/// LZO flat, in the DEM: the reaction follows F = (4/3)E*√R δ^{3/2} and its tangent stiffness
/// is 2E*√(Rδ) (4.546e6 N/m at 5 N).
pub fn hz6() -> Vec<Check> {
    let text = r#"Scenario(
    name: "hz6-push", shape: sphere, time_step: 1e-7, skin: 1e-6,
    materials: [(name: "WC", youngs_modulus: 550e9, poisson_ratio: 0.30, density: 15600.0),
                (name: "LZO", youngs_modulus: 175e9, poisson_ratio: 0.28, density: 6050.0, rigid: false)],
    laws: [(pair: ("WC", "LZO"), law: composed(normal: hertz, damping: none, tangential: none, rolling: none)),
           (pair: ("WC", "WC"), law: composed(normal: hertz, damping: none, tangential: none, rolling: none))],
    particles: [],
    bodies: [(name: "ball", position: (0.0, 0.15e-3), radius: 0.15e-3, material: "WC",
              drive: velocity(velocity: (0.0, -0.01)))],
    walls: [(name: "sample", shape: half_plane(point: (0.0, 0.0), normal: (0.0, 1.0)), material: "LZO")],
    stages: [(name: "push", steps: 2500)],
)"#;
    let s = tribodem_scenarios::parse(text, "hz6").expect("hz6 scenario");
    let mut sim = probe::build(&s);
    let e_star = effective_modulus(&wc(0.30), Some(&lzo()));
    let r = 0.15e-3;
    let mut worst: f64 = 0.0;
    let (mut last_f, mut last_d) = (0.0, 0.0);
    let mut stiffness_check = None;
    for _ in 0..s.total_steps() {
        sim.step();
        let p = probe::particle(&mut sim, 0);
        let delta = r - p.position.y;
        let f = probe::wall_reaction(&sim, 0).y.abs();
        if delta > 1e-8 {
            let expected = 4.0 / 3.0 * e_star * r.sqrt() * delta.powf(1.5);
            worst = worst.max(((f - expected) / expected).abs());
        }
        if last_f < 5.0 && f >= 5.0 {
            stiffness_check = Some((f - last_f) / (delta - last_d));
        }
        last_f = f;
        last_d = delta;
    }
    vec![
        Check::new(
            "HZ-6",
            "max |F_DEM/F_Hertz − 1| over the push",
            0.0,
            worst,
            Tolerance::Absolute(1e-3),
            SRC,
        ),
        Check::new(
            "HZ-6",
            "tangent stiffness dF/dδ at 5 N (N/m)",
            4.546e6,
            stiffness_check.unwrap_or(f64::NAN),
            Tolerance::Relative(1e-3),
            SRC,
        ),
    ]
}
