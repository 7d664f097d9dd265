//! The reciprocating wear experiment (`scenarios/tbc/wear-reduced.ron`), shortened to one
//! short cycle: per-cycle numbers in the summary, cracks that never decrease, the energy
//! budget, the depth of the largest lateral force beside Hertz, and refused bad set-ups.

mod common;
use common::*;

/// The bundled reduced case with a 50 µm stroke and one cycle.
fn short_case() -> String {
    let text = std::fs::read_to_string(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/scenarios/tbc/wear-reduced.ron"
    ))
    .unwrap();
    // dwell 0.3 ms + one cycle of 2 × 50 µm at 0.1 m/s = 1.3 ms = 35,200 steps of 37 ns
    let text = text.replace("stroke: 1.5e-4", "stroke: 0.5e-4");
    let start = text.find("steps: ").unwrap();
    let end = start + text[start..].find(')').unwrap();
    format!("{}steps: 35200{}", &text[..start], &text[end..])
}

#[test]
fn issue_wear_cycle_reports_friction_cracks_debris_and_hertz_depth() {
    let dir = scratch("wear");
    let file = dir.join("wear.ron");
    std::fs::write(&file, short_case()).unwrap();
    let summary = dir.join("summary.json");
    let out = dir.join("wear.mcap");
    let o = tribodem(&[
        "run",
        file.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
        "--json",
        summary.to_str().unwrap(),
        "-q",
    ]);
    assert!(o.status.success(), "{}", text(&o));
    let s: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&summary).unwrap()).unwrap();
    let cycles = s["cycles"].as_array().expect("cycles in the summary");
    assert_eq!(cycles.len(), 1, "{s}");
    let c = &cycles[0];
    for key in [
        "cof_force_ratio",
        "cof_energy",
        "new_cracks_tensile",
        "new_cracks_shear",
        "bond_failure_energy",
        "wear_depth_max",
        "debris_particles",
    ] {
        assert!(c[key].is_number(), "{key}: {c}");
    }
    let cof = c["cof_force_ratio"].as_f64().unwrap();
    assert!(cof > 0.05 && cof < 2.0, "COF {cof}");
    // the depth of the largest lateral force under the loaded ball, before sliding, within a
    // coating particle diameter (20 µm) of the Hertz line-contact depth of the largest
    // shear, 0.786 b (the issue's criterion)
    let depth = c["lateral_force_depth_loaded"]
        .as_f64()
        .expect("a lateral force depth under the loaded ball");
    let hertz = c["hertz_shear_depth"].as_f64().unwrap();
    assert!(
        (depth - hertz).abs() <= 20e-6,
        "depth {depth:e} vs Hertz {hertz:e}"
    );
    // the energy budget closes to 1 % of the work the ball and walls did
    let e = &s["energy"];
    let f = |k: &str| e[k].as_f64().unwrap();
    let balance = f("kinetic")
        + f("elastic")
        + f("friction")
        + f("damping")
        + f("local_damping")
        + f("bond_failure")
        - f("external_work");
    assert!(balance.abs() <= 0.01 * f("external_work").abs(), "{e}");

    // cumulative cracks never decrease, step by step
    let export = dir.join("csv");
    let o = tribodem(&[
        "replay",
        out.to_str().unwrap(),
        "--csv",
        export.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", text(&o));
    let bonds = std::fs::read_to_string(export.join("bonds.csv")).unwrap();
    let header: Vec<&str> = bonds.lines().next().unwrap().split(',').collect();
    let col = header.iter().position(|h| *h == "cracks").unwrap();
    let mut last = 0.0f64;
    for line in bonds.lines().skip(1) {
        let v: f64 = line.split(',').nth(col).unwrap().parse().unwrap();
        assert!(v >= last, "cracks went down: {last} → {v}");
        last = v;
    }
    assert!(export.join("wear_cycles.csv").exists() && export.join("wear.csv").exists());
}

#[test]
fn issue_wear_needs_a_reciprocating_ball() {
    let dir = scratch("wear-bad");
    let bad = short_case().replacen("drive: reciprocating(", "drive: servo(", 1);
    let bad = bad.replace(
        ", slide: (1.0, 0.0),\n                              sliding_speed: 0.1, stroke: 0.5e-4, dwell: 3.0e-4)",
        ")",
    );
    let file = dir.join("bad.ron");
    std::fs::write(&file, &bad).unwrap();
    let o = tribodem(&["run", file.to_str().unwrap(), "--no-record", "-q"]);
    let t = text(&o);
    assert_eq!(o.status.code(), Some(2), "{t}");
    assert!(t.contains("reciprocating"), "{t}");
}

#[test]
fn issue_non_physical_tribometer_drives_are_refused() {
    let dir = scratch("wear-drive");
    for (name, from, to, needle) in [
        (
            "stroke",
            "stroke: 0.5e-4",
            "stroke: -0.5e-4",
            "bodies[0].drive.stroke",
        ),
        (
            "speed",
            "sliding_speed: 0.1",
            "sliding_speed: 0.0",
            "bodies[0].drive.sliding_speed",
        ),
        (
            "slide",
            "slide: (1.0, 0.0)",
            "slide: (2.0, 0.0)",
            "unit vector",
        ),
    ] {
        let file = dir.join(format!("{name}.ron"));
        std::fs::write(&file, short_case().replace(from, to)).unwrap();
        let o = tribodem(&["run", file.to_str().unwrap(), "--no-record", "-q"]);
        let t = text(&o);
        assert_eq!(o.status.code(), Some(2), "{name}: {t}");
        assert!(t.contains(needle), "{name}: {t}");
    }
}
