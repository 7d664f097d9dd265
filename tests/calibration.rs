//! Virtual material tests and the calibration command, end to end through the binary, on
//! small specimens this file writes itself.

mod common;
use common::*;

/// A small bonded material: 0.1 mm discs, a 1.6 × 3.2 mm prism, a 4.8 × 1.2 mm beam.
fn small_material(targets: &str) -> String {
    small_material_with_interface(targets, 200e6)
}

/// The same with interfaces of strength `interface` (Pa).
fn small_material_with_interface(targets: &str, interface: f64) -> String {
    let text = format!(
        r#"Calibration(
    name: "small",
    seed: 3,
    specimen: (
        density: 6050.0,
        thickness: 1.0e-3,
        particle_radius: 0.1e-3,
        smallest_radius: 0.8,
        compression: (1.6e-3, 3.2e-3),
        bending: (4.8e-3, 1.2e-3),
        steps_to_peak: 2500,
        stack: Some((
            width: 1.6e-3, top_coat: 0.8e-3, bond_coat: 0.6e-3, substrate: 0.8e-3,
            bond_coat_layer: (density: 7320.0, modulus: 165.0e9, stiffness_ratio: 13.0,
                              friction: 0.5, tensile_strength: 500.0e6, shear_strength: 500.0e6),
            substrate_layer: (density: 8240.0, modulus: 184.0e9, stiffness_ratio: 18.7,
                              friction: 0.5, tensile_strength: 1400.0e6, shear_strength: 1400.0e6),
            interface_strength: (INTERFACE, INTERFACE),
        )),
    ),
    levels: (
        bond_modulus: (150.0e9, 220.0e9, 290.0e9),
        modulus_ratio: (0.2, 0.3, 0.4),
        stiffness_ratio: (2.0, 3.5, 5.0),
        tensile_strength: (40.0e6, 60.0e6, 80.0e6),
        cohesion_ratio: (1.0, 2.0, 3.0),
        friction: (0.5, 1.0, 1.5),
        friction_angle: (15.0, 30.0, 45.0),
        moment_contribution: (0.5, 0.7, 0.9),
        weak_fraction: (0.1, 0.3, 0.5),
        weak_strength_ratio: (0.2, 0.3, 0.4),
        weak_modulus_ratio: (0.2, 0.3, 0.4),
    ),
    targets: ({targets}),
    refinements: 6,
)"#
    );
    text.replace("INTERFACE", &format!("{interface:e}"))
}

fn write(dir: &std::path::Path, name: &str, text: &str) -> String {
    let path = dir.join(name);
    std::fs::write(&path, text).unwrap();
    path.to_str().unwrap().to_owned()
}

/// The value of the reading `name` in a `material-test --json` report.
fn reading(report: &serde_json::Value, name: &str) -> f64 {
    report["readings"]
        .as_array()
        .unwrap()
        .iter()
        .find(|r| r["name"] == name)
        .and_then(|r| r["value"].as_f64())
        .unwrap_or_else(|| panic!("no reading `{name}` in {report}"))
}

#[test]
fn issue_material_test_reports_strength_cracks_curve_and_a_runnable_scenario() {
    let dir = scratch("material-test");
    let file = write(&dir, "small.ron", &small_material(""));
    let csv = dir.join("curve.csv");
    let json = dir.join("bending.json");
    let scenario = dir.join("bending.ron");
    let o = tribodem(&[
        "material-test",
        &file,
        "--test",
        "bending",
        "--csv",
        csv.to_str().unwrap(),
        "--json",
        json.to_str().unwrap(),
        "--scenario-out",
        scenario.to_str().unwrap(),
        "--plot",
        dir.join("bending.svg").to_str().unwrap(),
    ]);
    let t = text(&o);
    assert!(o.status.success(), "{t}");
    assert!(t.contains("flexural_strength"), "{t}");
    let svg = std::fs::read_to_string(dir.join("bending.svg")).unwrap();
    assert!(svg.starts_with("<svg") && svg.contains("<polyline") && svg.contains("load (N)"));
    let report: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&json).unwrap()).unwrap();
    let strength = reading(&report, "flexural_strength");
    // a bonded beam of σ̄c = 60 MPa bonds fails in bending at tens of MPa
    assert!(strength > 5e6 && strength < 500e6, "σbb = {strength}");
    let cracks = report["cracks"].as_array().unwrap();
    assert!(cracks[0].as_u64().unwrap() > 0, "no tensile cracks: {t}");
    let curve = std::fs::read_to_string(&csv).unwrap();
    assert!(curve.starts_with("displacement_m,load_n,lateral_strain,axial_strain,cracks"));
    assert!(curve.lines().count() > 50);

    // the written scenario runs as it is, and its recording holds the cracks
    let out = dir.join("bending.mcap");
    record(&scenario, &out);
    let export = dir.join("csv");
    let o = tribodem(&[
        "replay",
        out.to_str().unwrap(),
        "--csv",
        export.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", text(&o));
    let breaks = std::fs::read_to_string(export.join("bonds_breaks.csv")).expect("break events");
    let header = breaks.lines().next().unwrap();
    for column in ["step", "time", "x", "y", "crack_angle", "mode", "energy"] {
        assert!(header.contains(column), "{header}");
    }
    assert!(breaks.contains("tension"));
    let bonds = std::fs::read_to_string(export.join("bonds.csv")).unwrap();
    assert!(bonds
        .lines()
        .next()
        .unwrap()
        .contains("bond_failure_energy"));
}

#[test]
fn issue_calibration_recovers_a_known_material_and_resumes() {
    // targets: what this specimen gives at a point off the design grid
    // (Ē* = 200 GPa, k̄* = 3, the other micros at their mid levels), measured by
    // `tribodem material-test` below; the calibration must find them within 10 %
    let dir = scratch("calibrate");
    let probe = write(&dir, "probe.ron", &small_material(""));
    let micro = dir.join("micro.json");
    std::fs::write(
        &micro,
        r#"{"micro": {"bond_modulus": 200e9, "modulus_ratio": 0.3, "stiffness_ratio": 3.0,
            "tensile_strength": 60e6, "cohesion_ratio": 2.0, "friction": 1.0,
            "friction_angle": 30.0, "moment_contribution": 0.7, "weak_fraction": 0.3,
            "weak_strength_ratio": 0.3, "weak_modulus_ratio": 0.3}}"#,
    )
    .unwrap();
    let readings = dir.join("readings.json");
    let o = tribodem(&[
        "material-test",
        &probe,
        "--test",
        "compression",
        "--micro",
        micro.to_str().unwrap(),
        "--json",
        readings.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", text(&o));
    let r: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&readings).unwrap()).unwrap();
    let get = |name: &str| reading(&r, name);
    let (e, nu) = (get("youngs_modulus"), get("poisson_ratio"));
    let file = write(
        &dir,
        "small.ron",
        &small_material(&format!(
            "youngs_modulus: Some({e:e}), poisson_ratio: Some({nu:e})"
        )),
    );
    let json = dir.join("report.json");
    let work = dir.join("work");
    let args = [
        "calibrate",
        &file,
        "--json",
        json.to_str().unwrap(),
        "--work",
        work.to_str().unwrap(),
    ];
    let o = tribodem(&args);
    let t = text(&o);
    assert!(o.status.success(), "not converged:\n{t}");
    let report: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&json).unwrap()).unwrap();
    for name in ["youngs_modulus", "poisson_ratio"] {
        let m = &report["macro"][name];
        let err = m["error"].as_f64().unwrap();
        assert!(err.abs() <= 0.1, "{name}: {m}");
        assert!(m["target"].as_f64().is_some() && m["simulated"].as_f64().is_some());
    }
    assert_eq!(report["groups"].as_array().unwrap().len(), 27);
    assert_eq!(report["pearson"].as_array().unwrap().len(), 11);

    // a second run finds every group in the work folder and reports the same
    let o = tribodem(&args);
    let t = text(&o);
    assert!(o.status.success(), "{t}");
    assert_eq!(t.matches("from the work folder").count(), 27, "{t}");
    let again: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&json).unwrap()).unwrap();
    assert_eq!(again["macro"], report["macro"]);
}

#[test]
fn issue_bad_calibration_files_name_the_file_and_field() {
    let dir = scratch("calibrate-bad");
    let bad = small_material("").replace("density: 6050.0", "density: -1.0");
    let file = write(&dir, "bad.ron", &bad);
    let o = tribodem(&["calibrate", &file]);
    let t = text(&o);
    assert_eq!(o.status.code(), Some(2), "{t}");
    assert!(
        t.contains("bad.ron") && t.contains("specimen.density"),
        "{t}"
    );
    let typo = small_material("").replace("notch", "notchh");
    let typo = typo.replace("steps_to_peak: 2500,", "steps_to_peak: 2500, notchh: 0.5,");
    let file = write(&dir, "typo.ron", &typo);
    let o = tribodem(&["calibrate", &file]);
    let t = text(&o);
    assert_eq!(o.status.code(), Some(2), "{t}");
    assert!(t.contains("typo.ron:") && t.contains("notchh"), "{t}");
    assert!(!t.contains("panicked"));
}

/// Broken bonds by pair, as `material-test` prints them: (pair, count) lines.
fn breaks_by_pair(output: &str) -> Vec<(String, u64)> {
    output
        .lines()
        .skip_while(|l| !l.contains("broken bonds by pair"))
        .skip(1)
        .take_while(|l| l.contains('–'))
        .map(|l| {
            let words: Vec<&str> = l.split_whitespace().collect();
            (
                format!("{}-{}", words[0], words[2]),
                words[3].parse().unwrap(),
            )
        })
        .collect()
}

#[test]
fn issue_bond_strength_test_reports_where_the_stack_breaks() {
    let dir = scratch("c633");
    // strong interfaces: the ceramic (σ̄c = 60 MPa bonds) breaks first, inside the top coat
    let file = write(
        &dir,
        "strong.ron",
        &small_material_with_interface("", 200e6),
    );
    let o = tribodem(&["material-test", &file, "--test", "bond_strength"]);
    let t = text(&o);
    assert!(o.status.success(), "{t}");
    assert!(
        t.contains("bond_strength") && t.contains("28.73 MPa"),
        "{t}"
    );
    let strong = breaks_by_pair(&t);
    assert!(
        strong.iter().any(|(p, n)| p == "sample-sample" && *n > 0),
        "{t}"
    );
    // weak interfaces (5 MPa): the stack comes apart at an interface instead
    let file = write(&dir, "weak.ron", &small_material_with_interface("", 5e6));
    let o = tribodem(&["material-test", &file, "--test", "bond_strength"]);
    let t = text(&o);
    assert!(o.status.success(), "{t}");
    let weak = breaks_by_pair(&t);
    assert!(
        weak.iter()
            .any(|(p, n)| (p == "bond_coat-sample" || p == "bond_coat-substrate") && *n > 0),
        "{t}"
    );
    // a specimen without a stack is refused with the reason
    let plain = small_material("");
    let start = plain.find("        stack: Some((").unwrap();
    let end = plain[start..].find("        )),\n").unwrap() + start + "        )),\n".len();
    let file = write(
        &dir,
        "plain.ron",
        &format!("{}{}", &plain[..start], &plain[end..]),
    );
    let o = tribodem(&["material-test", &file, "--test", "bond_strength"]);
    let t = text(&o);
    assert_eq!(o.status.code(), Some(2), "{t}");
    assert!(t.contains("specimen.stack"), "{t}");
}

/// `packing: random(...)`: the specimens are dense random packings (issue 30, item 2). Their
/// bonded network is the jammed one, about two bonds per disc (z ≈ 4 less the free faces)
/// instead of the lattice's three, and the test runs to a peak with tensile cracks.
#[test]
fn issue_random_packed_specimen_runs_a_compression_test() {
    let dir = scratch("random-packing");
    let ron = small_material("").replace(
        "steps_to_peak: 2500,",
        "steps_to_peak: 2500,\n        packing: random(stress_ratio: 1.0e-4),",
    );
    let file = write(&dir, "small.ron", &ron);
    let json = dir.join("compression.json");
    let o = tribodem(&[
        "material-test",
        &file,
        "--test",
        "compression",
        "--json",
        json.to_str().unwrap(),
    ]);
    let t = text(&o);
    assert!(o.status.success(), "{t}");
    let head = t.lines().next().unwrap();
    let number_before = |word: &str| -> f64 {
        let words: Vec<&str> = head.split_whitespace().collect();
        let k = words.iter().position(|w| w.starts_with(word)).unwrap();
        words[k - 1].parse().unwrap()
    };
    let (discs, bonds) = (number_before("particles"), number_before("bonds"));
    assert!(
        bonds / discs > 1.6 && bonds / discs < 2.1,
        "{bonds} bonds on {discs} discs: {head}"
    );
    let report: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&json).unwrap()).unwrap();
    let (ucs, e) = (
        reading(&report, "compressive_strength"),
        reading(&report, "youngs_modulus"),
    );
    assert!(ucs > 1e6 && ucs < 500e6, "UCS {ucs}: {t}");
    assert!(e > 10e9 && e < 500e9, "E {e}: {t}");
    assert!(
        report["cracks"][0].as_u64().unwrap() > 0,
        "no tensile cracks: {t}"
    );
}

/// The size effect a calibration must respect (issue 30, item 3): the same micro-parameters
/// on a specimen ten times smaller, discs included, give the same strengths but a fracture
/// toughness √10 smaller (a bonded-particle model's K_IC ∝ σ̄c √R, Potyondy & Cundall 2004
/// §5.2), so a material calibrated on 0.1 mm discs is not the same material on 10 µm discs.
#[test]
fn issue_fracture_toughness_scales_with_the_root_of_the_particle_size() {
    let dir = scratch("size-effect");
    let large = small_material("");
    let mut small = large.clone();
    for (from, to) in [
        ("particle_radius: 0.1e-3", "particle_radius: 0.01e-3"),
        (
            "compression: (1.6e-3, 3.2e-3)",
            "compression: (1.6e-4, 3.2e-4)",
        ),
        ("bending: (4.8e-3, 1.2e-3)", "bending: (4.8e-4, 1.2e-4)"),
        (
            "width: 1.6e-3, top_coat: 0.8e-3, bond_coat: 0.6e-3, substrate: 0.8e-3",
            "width: 1.6e-4, top_coat: 0.8e-4, bond_coat: 0.6e-4, substrate: 0.8e-4",
        ),
    ] {
        assert!(small.contains(from), "{from}");
        small = small.replace(from, to);
    }
    let measure = |file: &str, test: &str, name: &str| -> f64 {
        let stem = std::path::Path::new(file)
            .file_stem()
            .unwrap()
            .to_str()
            .unwrap();
        let json = dir.join(format!("{stem}-{test}.json"));
        let o = tribodem(&[
            "material-test",
            file,
            "--test",
            test,
            "--json",
            json.to_str().unwrap(),
        ]);
        assert!(o.status.success(), "{}", text(&o));
        let report: serde_json::Value =
            serde_json::from_str(&std::fs::read_to_string(&json).unwrap()).unwrap();
        reading(&report, name)
    };
    let (large, small) = (
        write(&dir, "large.ron", &large),
        write(&dir, "small-discs.ron", &small),
    );
    let k = |f: &str| measure(f, "notched_bending", "fracture_toughness");
    let ratio = k(&large) / k(&small);
    assert!(
        (ratio / 10f64.sqrt() - 1.0).abs() < 0.05,
        "K_IC(R) / K_IC(R/10) = {ratio}, √10 = 3.162"
    );
    let s = |f: &str| measure(f, "bending", "flexural_strength");
    let strength = s(&large) / s(&small);
    assert!((strength - 1.0).abs() < 0.05, "σbb ratio {strength}");
}
