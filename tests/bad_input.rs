//! Bad input never panics: a non-zero exit and a message that says where and what is valid.

mod common;
use common::*;

const GOOD: &str = r#"Scenario(
    name: "probe",
    shape: disc(thickness: 0.01),
    time_step: 1e-6,
    skin: 1e-4,
    materials: [
        (name: "a", youngs_modulus: 1e9, poisson_ratio: 0.3, density: 1000.0),
        (name: "w", youngs_modulus: 1e9, poisson_ratio: 0.3, density: 1000.0, rigid: true),
    ],
    laws: [
        (pair: ("a", "a"), law: composed(normal: hooke(stiffness: 1e4), damping: none, tangential: none, rolling: none)),
        (pair: ("a", "w"), law: composed(normal: hooke(stiffness: 1e4), damping: none, tangential: none, rolling: none)),
    ],
    particles: [single(position: (0.0, 0.02), radius: 0.01, material: "a", velocity: (0.0, -1.0))],
    walls: [(name: "floor", shape: half_plane(point: (0.0, 0.0), normal: (0.0, 1.0)), material: "w")],
    stages: [(name: "run", steps: 200)],
)"#;

/// Run a scenario text; return (exit code, all output).
fn run_text(name: &str, scenario: &str) -> (i32, String) {
    let (code, text, _) = run_recorded(name, scenario);
    (code, text)
}

/// Run a scenario text; return (exit code, all output, path of the recording).
fn run_recorded(name: &str, scenario: &str) -> (i32, String, std::path::PathBuf) {
    let dir = scratch(name);
    let file = dir.join(format!("{name}.ron"));
    std::fs::write(&file, scenario).unwrap();
    let out = dir.join("out.mcap");
    let o = tribodem(&[
        "run",
        file.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
        "-q",
    ]);
    let t = text(&o);
    assert!(!t.contains("panicked"), "{name} panicked:\n{t}");
    (o.status.code().unwrap_or(-1), t, out)
}

fn refused(name: &str, scenario: &str, needles: &[&str]) {
    let (code, t) = run_text(name, scenario);
    assert_ne!(code, 0, "{name} was accepted:\n{t}");
    for n in needles {
        assert!(t.contains(n), "{name}: message lacks `{n}`:\n{t}");
    }
}

#[test]
fn the_probe_scenario_itself_runs() {
    let (code, t) = run_text("good", GOOD);
    assert_eq!(code, 0, "{t}");
}

#[test]
fn issue_malformed_scenario_names_file_line_column_and_field() {
    // a misspelt field
    let bad = GOOD.replace("skin: 1e-4", "skn: 1e-4");
    refused("typo", &bad, &["typo.ron:5:", "skn", "skin"]);
    // a string where a number belongs
    let bad = GOOD.replace("radius: 0.01,", "radius: \"big\",");
    refused("type", &bad, &["type.ron:14:", "radius"]);
    // unbalanced parenthesis at the end
    refused("truncated", &GOOD[..GOOD.len() - 3], &["truncated.ron:"]);
}

#[test]
fn issue_unknown_law_names_list_the_valid_ones() {
    let bad = GOOD.replacen("normal: hooke(stiffness: 1e4)", "normal: herz", 1);
    refused("keyword", &bad, &["keyword.ron:", "herz", "hooke", "hertz"]);
    let bad = GOOD.replacen(
        "law: composed(normal: hooke(stiffness: 1e4), damping: none, tangential: none, rolling: none)",
        "law: custom((name: \"jkr\", parameters: {\"work_of_adhesion\": 0.1}))",
        1,
    );
    refused(
        "custom",
        &bad,
        &["unknown contact law `jkr`", "registered laws", "composed"],
    );
}

#[test]
fn issue_non_physical_values_are_refused_with_the_reason() {
    refused(
        "poisson",
        &GOOD.replacen("poisson_ratio: 0.3", "poisson_ratio: 0.5", 1),
        &["poisson_ratio", "0.5", "ν < 0.5"],
    );
    refused(
        "radius",
        &GOOD.replace("radius: 0.01,", "radius: -0.01,"),
        &["particles[0].radius", "-0.01", "> 0"],
    );
    refused(
        "mass",
        &GOOD.replacen("density: 1000.0", "density: -1000.0", 1),
        &["density", "> 0"],
    );
    refused(
        "stiffness",
        &GOOD.replacen("hooke(stiffness: 1e4)", "hooke(stiffness: -1e4)", 1),
        &["stiffness", "(a, a)", "> 0"],
    );
}

#[test]
fn issue_unstable_time_step_is_refused_with_the_numbers() {
    refused(
        "dt",
        &GOOD.replace("time_step: 1e-6", "time_step: 1e-2"),
        &["time_step", "critical time step", "use at most"],
    );
}

#[test]
fn issue_overlapping_walls_are_refused() {
    let bad = GOOD.replace(
        "walls: [(name: \"floor\", shape: half_plane(point: (0.0, 0.0), normal: (0.0, 1.0)), material: \"w\")],",
        "walls: [(name: \"floor\", shape: half_plane(point: (0.0, 0.0), normal: (0.0, 1.0)), material: \"w\"),
                 (name: \"lid\", shape: half_plane(point: (0.0, -0.5), normal: (0.0, -1.0)), material: \"w\")],",
    );
    refused("walls", &bad, &["walls `floor` and `lid` overlap"]);
}

#[test]
fn issue_missing_pair_law_is_refused_with_the_pair() {
    let bad = GOOD.replace(
        "        (pair: (\"a\", \"w\"), law: composed(normal: hooke(stiffness: 1e4), damping: none, tangential: none, rolling: none)),\n",
        "",
    );
    refused(
        "pair",
        &bad,
        &[
            "no contact law for the material pair (a, w)",
            "mixing: geometric",
        ],
    );
}

#[test]
fn issue_unknown_material_lists_the_defined_ones() {
    refused(
        "material",
        &GOOD.replace("material: \"a\", velocity", "material: \"glas\", velocity"),
        &["unknown material `glas`", "[a, w]"],
    );
}

/// A run whose time step passes the single-contact check but is unstable for a disc squeezed
/// between two walls: the energy check stops it with a diagnosis, exit code 3, and the
/// recording is readable up to the last good step.
#[test]
fn issue_blow_up_stops_with_a_diagnosis_and_a_valid_recording() {
    // ω = √(2k/m), k = 1e4, m = 1000·π·1e-4·0.01 = 3.1416e-3 kg → 2/ω = 7.93e-4 s
    let squeeze = GOOD
        .replace("time_step: 1e-6", "time_step: 8.5e-4")
        .replace("hooke(stiffness: 1e4), damping: none, tangential: none, rolling: none)),\n        (pair: (\"a\", \"w\")", "hooke(stiffness: 1.0), damping: none, tangential: none, rolling: none)),\n        (pair: (\"a\", \"w\")")
        .replace("position: (0.0, 0.02), radius: 0.01, material: \"a\", velocity: (0.0, -1.0)", "position: (1e-5, 0.0), radius: 0.01, material: \"a\"")
        .replace(
            "walls: [(name: \"floor\", shape: half_plane(point: (0.0, 0.0), normal: (0.0, 1.0)), material: \"w\")],",
            "walls: [(name: \"left\", shape: half_plane(point: (-0.009, 0.0), normal: (1.0, 0.0)), material: \"w\"),
                     (name: \"right\", shape: half_plane(point: (0.009, 0.0), normal: (-1.0, 0.0)), material: \"w\")],",
        )
        .replace("steps: 200", "steps: 5000");
    let (code, t, out) = run_recorded("blowup", &squeeze);
    assert_eq!(code, 3, "{t}");
    assert!(
        t.contains("the run stopped")
            && (t.contains("energy grows") || t.contains("escaped") || t.contains("non-finite")),
        "{t}"
    );
    let rec = tribodem_io::read(&out).unwrap();
    assert!(rec.is_complete(), "the recording is closed properly");
    for m in rec.topic("/particles") {
        let f = tribodem_io::ParticleFrame::from_json(&m.data).unwrap();
        assert!(
            f.rows.iter().all(|r| r.iter().all(|v| v.is_finite())),
            "only good steps are recorded"
        );
    }
}

#[test]
fn issue_bad_files_are_reported_not_panicked() {
    let o = tribodem(&["run", "/nonexistent/scenario.ron"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(
        text(&o).contains("cannot read scenario /nonexistent/scenario.ron"),
        "{}",
        text(&o)
    );
    let dir = scratch("notmcap");
    let f = dir.join("x.mcap");
    std::fs::write(&f, b"hello").unwrap();
    let o = tribodem(&["inspect", f.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(2));
    assert!(text(&o).contains("not an MCAP file"), "{}", text(&o));
    let o = tribodem(&["run", "bundled:nope"]);
    assert!(text(&o).contains("bundled: default"), "{}", text(&o));
}

const BONDED: &str = r#"Scenario(
    name: "bonded",
    shape: disc(thickness: 1.0),
    time_step: 1e-8,
    skin: 1e-4,
    materials: [(name: "a", youngs_modulus: 30e9, poisson_ratio: 0.2, density: 2500.0)],
    laws: [(pair: ("a", "a"), law: composed(normal: hooke(stiffness: 1e6), damping: none, tangential: none, rolling: none))],
    particles: [
        single(position: (0.0, 0.0), radius: 0.5e-3, material: "a"),
        single(position: (1.0e-3, 0.0), radius: 0.5e-3, material: "a"),
    ],
    bonds: [(pair: ("a", "a"), model: parallel(bond_modulus: 30e9, stiffness_ratio: 2.5,
             tensile_strength: 50e6, cohesion: 80e6, friction_angle: 30.0))],
    stages: [(name: "run", steps: 10)],
)"#;

#[test]
fn issue_bonded_scenario_runs_and_bad_bonds_are_refused() {
    let (code, t) = run_text("bonded-good", BONDED);
    assert_eq!(code, 0, "{t}");
    refused(
        "bond-strength",
        &BONDED.replace("tensile_strength: 50e6", "tensile_strength: -50e6"),
        &["bonds[0].model.tensile_strength", "-50000000", "> 0"],
    );
    refused(
        "bond-angle",
        &BONDED.replace("friction_angle: 30.0", "friction_angle: 95.0"),
        &["bonds[0].model.friction_angle", "0 ≤ φ̄ < 90"],
    );
    refused(
        "bond-material",
        &BONDED.replace(
            "bonds: [(pair: (\"a\", \"a\")",
            "bonds: [(pair: (\"a\", \"b\")",
        ),
        &["bonds[0].pair", "`b`"],
    );
    refused(
        "bond-sphere",
        &BONDED.replace("shape: disc(thickness: 1.0)", "shape: sphere"),
        &["bonds need discs"],
    );
    refused(
        "bond-dt",
        &BONDED.replace("time_step: 1e-8", "time_step: 1e-5"),
        &["time_step", "bond network", "use at most"],
    );
}
