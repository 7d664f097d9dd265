//! DEM indentation of a bonded coating by a rigid cylinder with the Hertz analytics beside
//! it (`scenarios/bonded/indentation.ron`): both are recorded, and the contact half-width
//! the particles carry agrees with Hertz's line-contact b = √(4P'R/(πE*)) to within one
//! top-coat particle spacing (docs/VALIDATION.md §3.2: for a 2D line contact check b, not δ). And on a
//! regular bonded lattice whose elastic constants are known (`scenarios/bonded/hertz-line.ron`,
//! docs/VALIDATION.md BPM-5), the DEM's half-width and peak pressure, recorded beside Hertz's, agree
//! with Hertz to a few per cent and converge to it as the lattice is refined.

mod common;
use tribodem_core::*;

const SPACING: f64 = 20e-6; // m, top-coat lattice spacing (r = 8–10 µm)

#[test]
fn issue_bonded_indentation_contact_width_agrees_with_hertz() {
    let path = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/scenarios/bonded/indentation.ron"
    );
    let text = std::fs::read_to_string(path).unwrap();
    let s = tribodem_scenarios::parse(&text, path).unwrap();
    let mut sim = tribodem_scenarios::build(
        &s,
        tribodem_scenarios::BuildOptions {
            file: path.into(),
            threads: 2,
            ..Default::default()
        },
    )
    .unwrap()
    .simulation;
    let outcome = sim.run(s.total_steps(), |_| {});
    assert!(
        matches!(outcome, RunOutcome::Completed { .. }),
        "{outcome:?}"
    );
    let store = sim.world.resource::<ParticleStore>();
    let contacts = sim.world.resource::<ContactStore>();
    let indenter = store.len() - 1;
    assert!(
        store.radius[indenter] > 0.3,
        "the last particle is the indenter"
    );
    // contact points of the indenter (a body larger than the grains owns all its pairs)
    let n = &contacts.neighbours;
    let xs: Vec<f64> = (n.offsets[indenter] as usize..n.offsets[indenter + 1] as usize)
        .filter(|&k| contacts.force[k].length() > 0.0)
        .map(|k| store.position[n.partners[k] as usize].x)
        .collect();
    assert!(
        xs.len() >= 4,
        "the contact is resolved by several particles: {xs:?}"
    );
    let (lo, hi) = xs
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &x| {
            (a.min(x), b.max(x))
        });
    // each loaded particle stands for half a spacing on either side
    let b_dem = 0.5 * (hi - lo) + 0.5 * SPACING;
    // Hertz for the load the DEM measures, as the analytics system records it
    let mut bodies = sim.world.query::<(&RigidBody, &Reaction)>();
    let load = bodies.iter(&sim.world).next().unwrap().1 .0.y / 1e-3; // N/m
    let table = sim.world.resource::<MaterialTable>();
    let (wc, lzo) = (
        &table.materials[table.index_of("WC").unwrap() as usize],
        &table.materials[table.index_of("LZO").unwrap() as usize],
    );
    let e_star = tribodem_materials::effective_modulus(wc, Some(lzo));
    let b_hertz = (4.0 * load * 0.32 / (std::f64::consts::PI * e_star)).sqrt();
    assert!((2.5e3..3.0e3).contains(&load), "servo load {load} N/m");
    eprintln!(
        "P' = {load:.1} N/m: b_DEM = {b_dem:.4e} m ({} loaded particles), Hertz b = {b_hertz:.4e} m",
        xs.len()
    );
    assert!(
        (b_dem - b_hertz).abs() <= SPACING,
        "b_DEM = {b_dem:e} m vs Hertz {b_hertz:e} m ({} loaded particles)",
        xs.len()
    );
    // the coating stayed elastic at this load
    assert_eq!(sim.world.resource::<BondStore>().breaks, [0, 0]);
}

/// The last message of `topic` in a recording, as JSON.
fn last_message(path: &std::path::Path, topic: &str) -> serde_json::Value {
    let rec = tribodem_io::read(path).unwrap();
    let m = rec.topic(topic).last().expect("the topic is recorded");
    serde_json::from_slice(&m.data).unwrap()
}

/// The DEM's contact on `/hertz/indenter` of a run of `scenario` against Hertz's for the
/// load it measures: b = √(4P'R/(πE*)), p0 = 2P'/(πb) (docs/VALIDATION.md HZ-5, Johnson ch. 4), with
/// E* = E_2D/t = √3 Kn/t = 173.2 GPa, ν = 0 (BPM-5, Kn = Ks).
struct LineErrors {
    /// Relative error of the fitted half-width (`measured_contact_radius`).
    b_fit: f64,
    /// Relative error of the fitted peak pressure (`measured_max_pressure`).
    p0_fit: f64,
    /// Relative error of the half-width from the forces' second moment
    /// (`measured_contact_radius_moment`, no fit).
    b_moment: f64,
    /// Relative error of the peak pressure from the most loaded disc
    /// (`measured_max_pressure_peak`, no fit).
    p0_peak: f64,
}

fn hertz_line_errors(scenario: &std::path::Path, out: &std::path::Path) -> LineErrors {
    let o = common::tribodem(&[
        "run",
        scenario.to_str().unwrap(),
        "-q",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", common::text(&o));
    let h = last_message(out, "/hertz/indenter");
    let get = |k: &str| h[k].as_f64().unwrap_or(f64::NAN);
    let load = get("load");
    let e_star = get("effective_modulus");
    assert!(
        (e_star - 3f64.sqrt() * 100e9).abs() < 1e-3 * e_star,
        "E* {e_star}"
    );
    let b = (4.0 * load * 0.1 / (std::f64::consts::PI * e_star)).sqrt();
    let p0 = 2.0 * load / (std::f64::consts::PI * b);
    assert!((get("contact_radius") - b).abs() < 1e-9 * b);
    assert!((get("max_pressure") - p0).abs() < 1e-9 * p0);
    let errors = LineErrors {
        b_fit: get("measured_contact_radius") / b - 1.0,
        p0_fit: get("measured_max_pressure") / p0 - 1.0,
        b_moment: get("measured_contact_radius_moment") / b - 1.0,
        p0_peak: get("measured_max_pressure_peak") / p0 - 1.0,
    };
    eprintln!(
        "{}: P' = {load:.1} N/m, Hertz b = {b:.4e} m, p0 = {p0:.4e} Pa; DEM: b fitted {:+.2} %, p0 fitted {:+.2} %, b from the second moment {:+.2} %, p0 from the most loaded disc {:+.2} %",
        scenario.display(),
        100.0 * errors.b_fit,
        100.0 * errors.p0_fit,
        100.0 * errors.b_moment,
        100.0 * errors.p0_peak
    );
    assert!(
        (1.5e4..2.0e4).contains(&load),
        "the cylinder is pressed to P' = {load} N/m"
    );
    errors
}

/// The bundled lattice (`scenarios/bonded/hertz-line.ron`, b ≈ 5.4 spacings) and the same
/// experiment on a lattice twice as fine (every length, the time step, the skin and the bond
/// gap halved, twice the steps; the continuum is the same, since Kn = Ē* t does not depend
/// on the disc size): the DEM's contact converges to Hertz's as the spacing s shrinks.
///
/// Tolerances. Bundled lattice: b and p0 fitted within 4 % (measured −2.93 %, +2.91 %); b
/// from the forces' second moment and p0 from the most loaded disc, which need no fit,
/// within 3 % (measured −2.39 %, +1.57 %). Twice as fine: fitted b and p0 within 1.5 %
/// (−0.71 %, +1.08 %); the fit-free b and p0 closer to Hertz by at least a third (−1.26 %,
/// +0.84 %: first order in s, as a surface sampled at spacing s is), and their first-order
/// Richardson extrapolation to s → 0, 2 e(s/2) − e(s), within docs/VALIDATION.md's DEM tolerance of
/// 0.5 % (HZ-2; measured −0.13 %, +0.11 %). A lattice three times as fine gives −0.93 % and
/// +0.67 % (README).
#[test]
fn issue_hertz_line_contact_on_a_bonded_lattice_converges_to_hertz() {
    let dir = common::scratch("hertz-line");
    let bundled = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/scenarios/bonded/hertz-line.ron"
    );
    let coarse = hertz_line_errors(bundled.as_ref(), &dir.join("hertz-line.mcap"));
    let pct = |e: f64| format!("{:+.2} %", 100.0 * e);
    assert!(coarse.b_fit.abs() < 0.04, "b {}", pct(coarse.b_fit));
    assert!(coarse.p0_fit.abs() < 0.04, "p0 {}", pct(coarse.p0_fit));
    assert!(coarse.b_moment.abs() < 0.03, "b {}", pct(coarse.b_moment));
    assert!(coarse.p0_peak.abs() < 0.03, "p0 {}", pct(coarse.p0_peak));

    let mut text = std::fs::read_to_string(bundled).unwrap();
    // the top of the finer lattice: 2 r + 95 rows × spacing × √3/2, and the same 20 nm gap
    let top = 1e-5 + 95.0 * 1e-5 * 3f64.sqrt() / 2.0 + 2e-8;
    for (from, to) in [
        ("time_step: 2.0e-8", "time_step: 1.0e-8".to_string()),
        ("skin: 1.0e-6", "skin: 0.5e-6".to_string()),
        (
            "columns: 80, rows: 48, spacing: 2.0e-05",
            "columns: 160, rows: 96, spacing: 1.0e-05".to_string(),
        ),
        (
            "radius: (1.0e-05, 1.0e-05)",
            "radius: (5.0e-06, 5.0e-06)".to_string(),
        ),
        ("gap: 1.0e-6", "gap: 0.5e-6".to_string()),
        (
            "position: (8.0e-4, 0.10083408387955738)",
            format!("position: (8.0e-4, {:?})", 0.1 + top),
        ),
        ("steps: 15000", "steps: 30000".to_string()),
        ("state_interval: 5000", "state_interval: 30000".to_string()),
    ] {
        assert!(text.contains(from), "the bundled scenario has `{from}`");
        text = text.replace(from, &to);
    }
    let scenario = dir.join("hertz-line-fine.ron");
    std::fs::write(&scenario, text).unwrap();
    let fine = hertz_line_errors(&scenario, &dir.join("hertz-line-fine.mcap"));
    assert!(fine.b_fit.abs() < 0.015, "b {}", pct(fine.b_fit));
    assert!(fine.p0_fit.abs() < 0.015, "p0 {}", pct(fine.p0_fit));
    for (what, c, f) in [
        ("b (second moment)", coarse.b_moment, fine.b_moment),
        ("p0 (most loaded disc)", coarse.p0_peak, fine.p0_peak),
    ] {
        assert!(
            f.abs() < 0.67 * c.abs(),
            "{what}: {} on the finer lattice against {} on the bundled one",
            pct(f),
            pct(c)
        );
        let extrapolated = 2.0 * f - c;
        assert!(
            extrapolated.abs() < 0.005,
            "{what} extrapolated to zero spacing: {}",
            pct(extrapolated)
        );
    }
}
