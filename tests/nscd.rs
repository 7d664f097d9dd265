//! The NSCD solver end to end: a small columnar coating under a rigid bead (the MoS2 study's
//! experiment, section 4, at a size a test can run), the adhesive force against the
//! bead–coating cohesion, solver/law mismatches refused at load, determinism across threads.
//! The docs/VALIDATION.md NS cases are in tests/validation.rs.

mod common;
use common::*;
use tribodem_scenarios::{build, parse, BuildOptions};

/// A 300 nm × 100 nm coating of 10 ± 2 nm discs in columns of 60–90 nm (about 300 discs)
/// under a bead of R = 300 nm that approaches, indents 8 nm and retracts 30 nm.
fn coating(bead_cohesion: f64, solver: &str) -> String {
    format!(
        r#"Scenario(
    name: "small-coating",
    seed: 5,
    solver: {solver},
    shape: disc(thickness: 10.0e-9),
    time_step: 1.0e-9,
    skin: 2.0e-9,
    mass_scaling: 1.0e5,
    materials: [
        (name: "mos2", youngs_modulus: 100.0e9, poisson_ratio: 0.25, density: 5060.0),
        (name: "steel", youngs_modulus: 200.0e9, poisson_ratio: 0.28, density: 7650.0),
        (name: "frame", youngs_modulus: 200.0e9, poisson_ratio: 0.28, density: 7650.0, rigid: true),
    ],
    laws: [
        (pair: ("mos2", "mos2"), between: same_group, law: nscd(iqs_wet_ds_clb(
            cohesion: 50.0e-9, attraction_distance: 1.0e-9, static_friction: 0.5, dynamic_friction: 0.5))),
        (pair: ("mos2", "mos2"), between: different_groups, law: nscd(iqs_wet_ds_clb(
            cohesion: 20.0e-9, attraction_distance: 1.0e-9, static_friction: 0.3, dynamic_friction: 0.3))),
        (pair: ("mos2", "steel"), law: nscd(iqs_wet_ds_clb(
            cohesion: {bead_cohesion:e}, attraction_distance: 1.0e-9, static_friction: 0.2, dynamic_friction: 0.2))),
        (pair: ("mos2", "frame"), law: nscd(iqs_clb(friction: 0.0))),
        (pair: ("steel", "steel"), law: nscd(iqs_clb(friction: 0.0))),
        (pair: ("steel", "frame"), law: nscd(iqs_clb(friction: 0.0))),
    ],
    particles: [
        columnar_coating(origin: (0.0, 0.0), length: 0.3e-6, height: 0.1e-6, diameter: (8.0e-9, 12.0e-9),
                         column_width: (60.0e-9, 90.0e-9), roughness: 6.0e-9, material: "mos2"),
    ],
    walls: [
        (name: "left",  shape: half_plane(point: (0.0, 0.0), normal: (1.0, 0.0)), material: "frame"),
        (name: "right", shape: half_plane(point: (0.3e-6, 0.0), normal: (-1.0, 0.0)), material: "frame"),
    ],
    bodies: [(name: "bead", position: (0.15e-6, 0.405e-6), radius: 0.3e-6, material: "steel")],
    stages: [
        (name: "settle", steps: 30),
        (name: "indent", steps: 100, drives: [(target: "bead", drive: velocity(velocity: (0.0, -0.1)))]),
        (name: "retract", steps: 300, drives: [(target: "bead", drive: velocity(velocity: (0.0, 0.1)))]),
    ],
    recording: (state_interval: 50),
    measurements: [indentation(body: "bead", coating: "mos2")],
)"#
    )
}

const NSCD: &str = "nscd(tolerance: 1e-3, check_every: 10, max_checks: 30, order: random)";

fn run_json(name: &str, text: &str, threads: &str) -> (serde_json::Value, std::path::PathBuf) {
    run_json_with(name, text, threads, &[])
}

/// `run_json` with more arguments for `tribodem run`.
fn run_json_with(
    name: &str,
    text: &str,
    threads: &str,
    extra: &[&str],
) -> (serde_json::Value, std::path::PathBuf) {
    let dir = scratch(name);
    let file = dir.join("s.ron");
    std::fs::write(&file, text).unwrap();
    let (out, json) = (dir.join("out.mcap"), dir.join("out.json"));
    let mut args = vec![
        "run",
        file.to_str().unwrap(),
        "--quiet",
        "--threads",
        threads,
        "--out",
        out.to_str().unwrap(),
        "--json",
        json.to_str().unwrap(),
    ];
    args.extend_from_slice(extra);
    let o = tribodem(&args);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let v = serde_json::from_str(&std::fs::read_to_string(json).unwrap()).unwrap();
    (v, out)
}

/// The MoS2 study, section 4.2: the force–displacement curve has a negative (adhesive)
/// part from the bead–coating cohesion. Without that cohesion the bead cannot pull
/// (adhesive force 0 up to solver noise); doubling it makes the pull-off larger.
#[test]
fn adhesive_force_grows_with_bead_cohesion_and_vanishes_without_it() {
    let adhesive = |c: f64| {
        let (v, _) = run_json(&format!("adhesion-{c:e}"), &coating(c, NSCD), "1");
        assert_eq!(v["completed"], true, "{v}");
        assert!(v["max_force"].as_f64().unwrap() > 0.0, "{v}");
        // the study's Fig. 9 measure: within the coating, which is about 100 nm deep
        let (d90, depth) = (
            v["irreversible_depth_90"].as_f64().unwrap(),
            v["coating_depth"].as_f64().unwrap(),
        );
        assert!(
            d90 > 0.0 && d90 <= depth && depth > 8e-8,
            "{d90:e} of {depth:e}"
        );
        v["adhesive_force"].as_f64().unwrap()
    };
    let (none, weak, strong) = (adhesive(0.0), adhesive(10e-9), adhesive(20e-9));
    // one cohesive contact pulls 10 nN; without cohesion nothing can hold the bead
    assert!(none.abs() < 1e-12, "no cohesion: {none:e} N");
    assert!(weak < -5e-9, "10 nN per contact: {weak:e} N");
    assert!(
        strong < 1.2 * weak,
        "20 nN per contact ({strong:e} N) vs 10 nN ({weak:e} N)"
    );
}

/// The explicit counterpart of the small coating: the same particles, groups and stages,
/// solver `explicit`, each impulse law replaced by the unilateral cohesive force law
/// (spring 500 N/m, the same F_c and d_w, Coulomb on F_n + F_c, restitution damping), the
/// time step cut to 1e-10 s (below the critical step of the stiffest pair).
fn explicit_coating(bead_cohesion: f64) -> String {
    let law = |fc: f64, mu: f64| {
        format!(
            "composed(normal: cohesive(stiffness: 500.0, cohesion: {fc:e}, attraction_distance: 1.0e-9), \
             damping: restitution(coefficient: 0.2), \
             tangential: linear_history(stiffness: 400.0, gamma_t: 0.0, friction: {mu}), rolling: none)"
        )
    };
    let mut text = coating(bead_cohesion, "explicit")
        .replace("time_step: 1.0e-9", "time_step: 1.0e-10")
        .replace("steps: 30)", "steps: 300)")
        .replace("steps: 100,", "steps: 1000,")
        .replace("steps: 300, drives", "steps: 3000, drives");
    let impulse = [
        ("cohesion: 50.0e-9, attraction_distance: 1.0e-9, static_friction: 0.5, dynamic_friction: 0.5", law(50e-9, 0.5)),
        ("cohesion: 20.0e-9, attraction_distance: 1.0e-9, static_friction: 0.3, dynamic_friction: 0.3", law(20e-9, 0.3)),
        (&format!("cohesion: {bead_cohesion:e}, attraction_distance: 1.0e-9, static_friction: 0.2, dynamic_friction: 0.2"), law(bead_cohesion, 0.2)),
    ];
    for (from, to) in impulse {
        text = text.replace(&format!("nscd(iqs_wet_ds_clb(\n            {from}))"), &to);
    }
    text.replace(
        "nscd(iqs_clb(friction: 0.0))",
        "composed(normal: hooke(stiffness: 500.0), damping: restitution(coefficient: 0.2), tangential: none, rolling: none)",
    )
}

/// Mixing solvers: the same experiment runs with the explicit solver and the cohesive force
/// law (per-group laws included), and also shows an adhesive pull-off.
#[test]
fn the_coating_runs_with_the_explicit_solver_and_a_cohesive_force_law() {
    let text = explicit_coating(10e-9);
    assert!(!text.contains("nscd("), "{text}");
    let (v, _) = run_json("explicit-coating", &text, "2");
    assert_eq!(v["completed"], true, "{v}");
    assert!(v["max_force"].as_f64().unwrap() > 0.0, "{v}");
    assert!(v["adhesive_force"].as_f64().unwrap() < -5e-9, "{v}");
}

/// Runs are deterministic: the same scenario and seed give the same recording bytes'
/// worth of state on one and two threads (NLGS sweeps in a fixed or seeded order).
#[test]
fn nscd_is_bit_identical_on_one_and_two_threads() {
    let text = coating(10e-9, NSCD);
    let (a, _) = run_json("threads-1", &text, "1");
    let (b, _) = run_json("threads-2", &text, "2");
    for key in ["max_force", "adhesive_force", "transferred_particles"] {
        assert_eq!(a[key], b[key], "{key}");
    }
    assert_eq!(a["bodies"], b["bodies"]);
}

/// Anderson mixing of the sweeps (`acceleration: anderson(depth: 10)`) is as deterministic
/// as plain NLGS, leaves fewer steps at the cap in fewer sweeps, and reaches the same
/// adhesive force: the pull-off is set by the cohesion of the contacts that let go. The
/// largest force is not compared: under a prescribed bead pressing into a hyperstatic
/// network of rigid discs a self-stress along the chains from the bead to the fixed base
/// changes no velocity, so the bead's reaction is not unique and each solver path picks
/// its own (README, "How far these forces are physics").
#[test]
fn anderson_mixing_is_thread_independent_and_reaches_the_plain_nlgs_pull_off() {
    let tight = "nscd(tolerance: 1e-5, check_every: 10, max_checks: 3000, order: random)";
    let mixed = "nscd(tolerance: 1e-5, check_every: 10, max_checks: 3000, order: random, acceleration: anderson(depth: 10))";
    let (a, _) = run_json("anderson-1", &coating(10e-9, mixed), "1");
    let (b, _) = run_json("anderson-2", &coating(10e-9, mixed), "2");
    assert_eq!(a["bodies"], b["bodies"]);
    assert_eq!(a["max_force"], b["max_force"]);
    let (p, _) = run_json("anderson-plain", &coating(10e-9, tight), "2");
    let unconverged = |v: &serde_json::Value| v["nscd"]["unconverged_steps"].as_u64().unwrap();
    let sweeps = |v: &serde_json::Value| v["nscd"]["sweeps"].as_u64().unwrap();
    assert!(
        unconverged(&a) <= unconverged(&p),
        "{} {}",
        a["nscd"],
        p["nscd"]
    );
    assert!(2 * sweeps(&a) < sweeps(&p), "{} {}", a["nscd"], p["nscd"]);
    let (x, y) = (
        a["adhesive_force"].as_f64().unwrap(),
        p["adhesive_force"].as_f64().unwrap(),
    );
    assert!(
        (x - y).abs() <= 0.02 * y.abs(),
        "pull-off: mixed {x}, plain {y}"
    );
}

/// A law a solver cannot use is refused at load, naming the law and the solver.
#[test]
fn law_solver_mismatches_are_refused_with_both_names() {
    let explicit = coating(10e-9, "explicit").replace("between: same_group, ", "").replace(
        "(pair: (\"mos2\", \"mos2\"), between: different_groups, law: nscd(iqs_wet_ds_clb(\n            cohesion: 20.0e-9, attraction_distance: 1.0e-9, static_friction: 0.3, dynamic_friction: 0.3))),",
        "",
    );
    let e = build(&parse(&explicit, "e.ron").unwrap(), BuildOptions::default())
        .err()
        .expect("an impulse law under the explicit solver")
        .to_string();
    assert!(
        e.contains("iqs_wet_ds_clb") && e.contains("nscd") && e.contains("explicit"),
        "{e}"
    );

    let force_law = coating(10e-9, NSCD).replace(
        "nscd(iqs_clb(friction: 0.0))),\n        (pair: (\"steel\", \"steel\")",
        "composed(normal: hooke(stiffness: 1e3), damping: none, tangential: none, rolling: none)),\n        (pair: (\"steel\", \"steel\")",
    );
    let e = build(
        &parse(&force_law, "f.ron").unwrap(),
        BuildOptions::default(),
    )
    .err()
    .expect("a force law under the nscd solver")
    .to_string();
    assert!(
        e.contains("composed")
            && e.contains("nscd")
            && e.contains("explicit")
            && e.contains("laws[3]"),
        "{e}"
    );
}

/// Non-physical solver and law settings are refused with the field and what is valid.
#[test]
fn bad_nscd_settings_are_refused_with_the_field() {
    for (from, to, field) in [
        (NSCD, "nscd(theta: 0.3)", "solver.theta"),
        (NSCD, "nscd(relaxation: 1.5)", "solver.relaxation"),
        (
            NSCD,
            "nscd(acceleration: anderson(depth: 0))",
            "solver.acceleration.depth",
        ),
        (
            "drive: velocity(velocity: (0.0, -0.1))",
            "drive: spring(stiffness: -300.0, velocity: (0.0, -0.1))",
            "drive.stiffness",
        ),
        (
            "drive: velocity(velocity: (0.0, -0.1))",
            "drive: spring(stiffness: 300.0, damping: -1.0, velocity: (0.0, -0.1))",
            "drive.damping",
        ),
        (
            "cohesion: 50.0e-9",
            "cohesion: -50.0e-9",
            "laws[0].law.cohesion",
        ),
        (
            "static_friction: 0.5",
            "static_friction: -0.5",
            "laws[0].law.static_friction",
        ),
    ] {
        let text = coating(10e-9, NSCD).replacen(from, to, 1);
        let e = build(&parse(&text, "bad.ron").unwrap(), BuildOptions::default())
            .err()
            .unwrap_or_else(|| panic!("{to} accepted"))
            .to_string();
        assert!(e.contains(field), "{to}: {e}");
    }
    // a coating in the wrong unit (1 m long) is refused before it is generated
    let text = coating(10e-9, NSCD).replacen("length: 0.3e-6", "length: 0.3", 1);
    let e = build(&parse(&text, "big.ron").unwrap(), BuildOptions::default())
        .err()
        .expect("a 0.3 m coating of 10 nm discs")
        .to_string();
    assert!(
        e.contains("particles[0].length") && e.contains("discs"),
        "{e}"
    );
    // a same-group pair without a law is named
    let text = coating(10e-9, NSCD).replacen("between: same_group", "between: different_groups", 1);
    let e = build(&parse(&text, "m.ron").unwrap(), BuildOptions::default())
        .err()
        .expect("missing same-group law")
        .to_string();
    assert!(e.contains("same group"), "{e}");
}

/// `tribodem parametric` names what is wrong: an unknown parameter (listing the law's), an
/// unknown stage, a pair without a law.
#[test]
fn parametric_refuses_unknown_parameters_stages_and_pairs() {
    let dir = scratch("parametric-bad");
    let file = dir.join("s.ron");
    std::fs::write(&file, coating(10e-9, NSCD)).unwrap();
    let f = file.to_str().unwrap();
    for (args, expected) in [
        (
            vec![
                "--pair",
                "mos2,steel",
                "--parameter",
                "stiffness",
                "--values",
                "1",
            ],
            "cohesion, attraction_distance",
        ),
        (
            vec![
                "--pair",
                "mos2,steel",
                "--parameter",
                "cohesion",
                "--values",
                "1e-8",
                "--stages",
                "nope",
            ],
            "no stage `nope`",
        ),
        (
            vec![
                "--pair",
                "mos2,frame",
                "--between",
                "same_group",
                "--parameter",
                "friction",
                "--values",
                "0.1",
            ],
            "no law for the pair (mos2, frame)",
        ),
    ] {
        let mut all = vec!["parametric", f];
        all.extend(args);
        let o = tribodem(&all);
        assert!(!o.status.success());
        let text = String::from_utf8_lossy(&o.stderr);
        assert!(text.contains(expected), "{text}");
    }
}

/// An NSCD recording is a restart file too: `replay --from` picks up the impulses kept in the
/// contact histories (the NLGS warm start) and continues bit for bit; `--verify` re-runs it.
#[test]
fn nscd_replay_verifies_and_restarts_bit_for_bit() {
    let scenario = coating(10e-9, NSCD).replace(
        "recording: (state_interval: 50)",
        "recording: (state_interval: 50, restart_interval: Some(100))",
    );
    let (_, rec) = run_json("replay", &scenario, "2");
    assert_replays_and_restarts(&rec, 200);
}

/// `replay --verify` finds the recording bit-identical, and `replay --from STEP` continues
/// it with the same frames from STEP on.
fn assert_replays_and_restarts(rec: &std::path::Path, from: u64) {
    let o = tribodem(&["replay", rec.to_str().unwrap(), "--verify"]);
    assert!(text(&o).contains("bit-identical"), "{}", text(&o));
    let out = rec.with_file_name(format!("from-{from}.mcap"));
    let from_arg = from.to_string();
    let o = tribodem(&[
        "replay",
        rec.to_str().unwrap(),
        "--from",
        &from_arg,
        "--out",
        out.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", text(&o));
    let (a, b) = (frames_by_step(rec), frames_by_step(&out));
    let common: Vec<u64> = b.keys().filter(|k| a.contains_key(k)).copied().collect();
    assert!(common.len() >= 4 && common[0] == from, "{common:?}");
    for step in common {
        assert!(a[&step] == b[&step], "frames differ at step {step}");
    }
}

/// The small coating with the bead held by a spring (`drive: spring(...)`, 300 N/m, a
/// dashpot of 1e-6 N·s/m, the probe's effective mass set by a density of 10 kg/m³) whose
/// anchor moves 30 nm down, then up.
fn spring_coating() -> String {
    let solver = "nscd(tolerance: 1e-4, check_every: 10, max_checks: 300, order: random)";
    let text = coating(10e-9, solver)
        .replace(
            "(name: \"steel\", youngs_modulus: 200.0e9, poisson_ratio: 0.28, density: 7650.0)",
            "(name: \"steel\", youngs_modulus: 200.0e9, poisson_ratio: 0.28, density: 10.0)",
        )
        .replace(
            "(name: \"indent\", steps: 100, drives: [(target: \"bead\", drive: velocity(velocity: (0.0, -0.1)))])",
            "(name: \"indent\", steps: 300, drives: [(target: \"bead\", drive: spring(stiffness: 300.0, damping: 1.0e-6, velocity: (0.0, -0.1)))])",
        )
        .replace(
            "(name: \"retract\", steps: 300, drives: [(target: \"bead\", drive: velocity(velocity: (0.0, 0.1)))])",
            "(name: \"retract\", steps: 600, drives: [(target: \"bead\", drive: spring(stiffness: 300.0, damping: 1.0e-6, velocity: (0.0, 0.1)))])",
        );
    assert_eq!(text.matches("spring(").count(), 2, "{text}");
    text.replace(
        "recording: (state_interval: 50)",
        "recording: (state_interval: 50, restart_interval: Some(200))",
    )
}

/// A spring-held bead (an AFM cantilever's base moving at 0.1 m/s): the reaction of the
/// coating on the bead is the drive's force k (y − y_a) + c (v − v_a) up to the bead's
/// inertia while the coating holds it, the bead follows the anchor before contact, and the run replays and
/// restarts bit for bit (the anchor is a function of the step and the stage plan).
#[test]
fn a_spring_held_bead_measures_the_spring_force_and_restarts_bit_for_bit() {
    let (v, rec) = run_json("spring-bead", &spring_coating(), "2");
    assert_eq!(v["completed"], true, "{v}");
    let dir = rec.parent().unwrap().join("csv");
    let o = tribodem(&[
        "replay",
        rec.to_str().unwrap(),
        "--csv",
        dir.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", text(&o));
    let read = |name: &str| -> Vec<std::collections::HashMap<String, f64>> {
        let csv = std::fs::read_to_string(dir.join(name)).unwrap();
        let mut lines = csv.lines();
        let head: Vec<String> = lines.next().unwrap().split(',').map(String::from).collect();
        lines
            .map(|l| {
                head.iter()
                    .cloned()
                    .zip(l.split(',').map(|x| x.parse().unwrap_or(f64::NAN)))
                    .collect()
            })
            .collect()
    };
    let (probe, body) = (read("indentation_bead.csv"), read("bodies_bead.csv"));
    let (k, c, dt, y0) = (300.0, 1.0e-6, 1.0e-9, body[0]["y"]);
    // the anchor: held for the 30 settling steps, 300 steps down, then up (m)
    let anchor = |step: f64| {
        y0 - 0.1 * dt * (step - 30.0).clamp(0.0, 300.0) + 0.1 * dt * (step - 330.0).max(0.0)
    };
    let mut compared = 0;
    for (k_row, p) in probe.iter().enumerate().skip(1) {
        let (b, before) = (&body[k_row], &body[k_row - 1]);
        let step = (p["time"] / dt).round();
        if p["contacts"] == 0.0 && step > 30.0 && step < 100.0 {
            // free flight behind the anchor: the dashpot's lag c v / k is 0.3 nm
            assert!((b["y"] - anchor(step)).abs() < 1.0e-9, "step {step}: {b:?}");
        }
        // the drive's force over this step, from the state at its start
        let drive = k * (before["y"] - anchor(step - 1.0)) + c * (before["vy"] + 0.1);
        if (190.0..=260.0).contains(&step) {
            assert!(
                (p["force"] - drive).abs() <= 0.05 * drive.abs(),
                "step {step}: reaction {} against the drive's {drive}",
                p["force"]
            );
            compared += 1;
        }
    }
    assert!(compared > 50, "{compared} steps compared");
    assert_replays_and_restarts(&rec, 400);
}

/// `run --dump-nscd-steps` writes a step's contact problem in Siconos' fc2d form with our
/// solutions at the asked tolerances (the tighter one with the smaller residual), and leaves
/// the run unchanged; `/nscd` records the natural-map residual and the force balance.
#[test]
fn a_step_problem_is_written_for_a_peer_solver_and_the_run_is_unchanged() {
    let text = coating(10e-9, NSCD);
    let problems = scratch("nscd-dump-problems");
    let (plain, plain_out) = run_json_with("nscd-dump-plain", &text, "0", &["--steps", "80"]);
    let (dumped, _) = run_json_with(
        "nscd-dump-dumped",
        &text,
        "0",
        &[
            "--steps",
            "80",
            "--dump-nscd-steps",
            "60",
            "--dump-nscd",
            problems.to_str().unwrap(),
            "--dump-tolerances",
            "1e-2,1e-5",
        ],
    );
    assert_eq!(plain["max_force"], dumped["max_force"]);
    assert_eq!(plain["energy"], dumped["energy"]);
    let text = std::fs::read_to_string(problems.join("step-60.fc2d")).unwrap();
    let mut lines = text.lines();
    assert_eq!(lines.next(), Some("tribodem-fc2d 1"));
    assert_eq!(lines.next(), Some("step 60"));
    let count = |l: Option<&str>, key: &str| -> usize {
        let l = l.unwrap();
        assert!(l.starts_with(key), "{l}");
        l[key.len()..].trim().parse().unwrap()
    };
    let contacts = count(lines.next(), "contacts");
    let blocks = count(lines.next(), "blocks");
    assert!(contacts > 100 && blocks > contacts, "{contacts} {blocks}");
    // mu, q, r0 (one line per contact each), W (one per block), then the solutions
    let solutions: Vec<&str> = text
        .lines()
        .filter(|l| l.starts_with("solution "))
        .collect();
    assert_eq!(solutions.len(), 2, "{solutions:?}");
    let residual = |l: &str| -> f64 {
        let words: Vec<&str> = l.split_whitespace().collect();
        let k = words.iter().position(|w| *w == "residual").unwrap();
        words[k + 1].parse().unwrap()
    };
    let (loose, tight) = (residual(solutions[0]), residual(solutions[1]));
    assert!(tight < loose && tight > 0.0, "{loose:e} {tight:e}");
    assert_eq!(
        text.lines().count(),
        6 + 3 * (contacts + 1) + blocks + 2 * (contacts + 1)
    );
    // /nscd carries the solver-independent residual and the force balance
    let csv = scratch("nscd-dump-csv");
    let o = tribodem(&[
        "replay",
        plain_out.to_str().unwrap(),
        "--csv",
        csv.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let nscd = std::fs::read_to_string(csv.join("nscd.csv")).unwrap();
    let header: Vec<&str> = nscd.lines().next().unwrap().split(',').collect();
    for field in ["residual", "net_force", "driven_force"] {
        let k = header.iter().position(|h| *h == field).unwrap_or_else(|| {
            panic!("/nscd has no {field}: {header:?}");
        });
        let last: f64 = nscd
            .lines()
            .last()
            .unwrap()
            .split(',')
            .nth(k)
            .unwrap()
            .parse()
            .unwrap();
        assert!(last.is_finite() && last >= 0.0, "{field} = {last}");
    }
    // the bundled `--dump-nscd` needs an NSCD scenario
    let o = tribodem(&[
        "run",
        "bundled:default",
        "--no-record",
        "--quiet",
        "--steps",
        "1",
        "--dump-nscd-steps",
        "1",
        "--dump-nscd",
        problems.to_str().unwrap(),
    ]);
    assert!(!o.status.success());
    assert!(String::from_utf8_lossy(&o.stderr).contains("not run by solver nscd"));
}

/// The work-of-adhesion relation (`cohesion_for_work_of_adhesion`, the Derjaguin
/// approximation of the MoS2 study's Eq. 1) checked by simulation: a rigid bead of R = 5 µm
/// pulled off a flat coating (one row of touching 10 nm discs held to the substrate by a
/// stronger cohesion) with F_c chosen for W = 0.1 J/m²; the pull-off force read with Eq. 1,
/// W = F_ad / (2π R), recovers the W put in within 10 % (the discrete contact count is 20
/// against the continuum 20.01), and the run summary reports the same implied W.
#[test]
fn a_pull_off_on_a_flat_coating_recovers_the_work_of_adhesion_by_eq_1() {
    let (w, r, d, dw) = (0.1, 5e-6, 10e-9, 1e-9);
    let fc = tribodem_contact_laws::cohesion_for_work_of_adhesion(w, dw, d, r);
    // the bead's lowest point on the disc tops (y = 10 nm), between two discs; it pulls off
    // at 0.01 m/s, so that the first step's detection (θ h v = 0.005 nm above) keeps the
    // discs at ±95 nm (gap 0.90 nm) within d_w and those at ±105 nm (1.10 nm) out of it
    let text = format!(
        r#"Scenario(
    name: "flat-pull-off",
    seed: 3,
    solver: nscd(tolerance: 1e-6, check_every: 10, max_checks: 1000, order: random),
    shape: disc(thickness: 10.0e-9),
    time_step: 1.0e-9,
    skin: 2.0e-9,
    mass_scaling: 1.0e5,
    materials: [
        (name: "mos2", youngs_modulus: 100.0e9, poisson_ratio: 0.25, density: 5060.0),
        (name: "steel", youngs_modulus: 200.0e9, poisson_ratio: 0.28, density: 7650.0),
        (name: "substrate", youngs_modulus: 200.0e9, poisson_ratio: 0.28, density: 7650.0, rigid: true),
    ],
    laws: [
        (pair: ("mos2", "mos2"), law: nscd(iqs_wet_ds_clb(
            cohesion: 2.0e-6, attraction_distance: 1.0e-9, static_friction: 0.5, dynamic_friction: 0.5))),
        (pair: ("mos2", "substrate"), law: nscd(iqs_wet_ds_clb(
            cohesion: 2.0e-6, attraction_distance: 1.0e-9, static_friction: 0.5, dynamic_friction: 0.5))),
        (pair: ("mos2", "steel"), law: nscd(iqs_wet_ds_clb(
            cohesion: {fc:e}, attraction_distance: {dw:e}, static_friction: 0.2, dynamic_friction: 0.2))),
        (pair: ("steel", "substrate"), law: nscd(iqs_clb(friction: 0.0))),
        (pair: ("steel", "steel"), law: nscd(iqs_clb(friction: 0.0))),
        (pair: ("substrate", "substrate"), law: nscd(iqs_clb(friction: 0.0))),
    ],
    particles: [
        hexagonal_lattice(origin: (0.0, 0.0), columns: 40, rows: 1, spacing: 1.0e-8,
                          radius: (5.0e-9, 5.0e-9), material: "mos2"),
    ],
    walls: [
        (name: "substrate", shape: half_plane(point: (0.0, 0.0), normal: (0.0, 1.0)), material: "substrate"),
    ],
    bodies: [(name: "bead", position: (2.0e-7, {y:e}), radius: {r:e}, material: "steel")],
    stages: [
        (name: "hold", steps: 5),
        (name: "pull-off", steps: 150, drives: [(target: "bead", drive: velocity(velocity: (0.0, 0.01)))]),
    ],
    recording: (state_interval: 10),
    measurements: [indentation(body: "bead", coating: "mos2")],
)"#,
        y = 1.0e-8 + r,
    );
    let (v, _) = run_json("flat-pull-off", &text, "1");
    assert_eq!(v["completed"], true, "{v}");
    let pull_off = -v["adhesive_force"].as_f64().unwrap();
    let recovered = pull_off / (2.0 * std::f64::consts::PI * r);
    assert!(
        (recovered / w - 1.0).abs() < 0.10,
        "F_ad = {pull_off:e} N (F_c = {fc:e} N): W = {recovered} J/m², put in {w}"
    );
    let implied = v["work_of_adhesion"].as_f64().unwrap();
    assert!((implied / w - 1.0).abs() < 1e-9, "{implied}");
}
