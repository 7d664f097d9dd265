//! The reciprocating wear experiment (`scenarios/tbc/wear-reduced.ron`), shortened to one
//! short cycle: per-cycle numbers in the summary, cracks that never decrease, the energy
//! budget, the depth of the largest lateral force beside Hertz, and refused bad set-ups.

mod common;
use common::*;

/// The bundled reduced case with a 50 µm stroke, one cycle and a 10⁴ mass scaling.
fn short_case() -> String {
    let text = std::fs::read_to_string(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/scenarios/tbc/wear-reduced.ron"
    ))
    .unwrap();
    // the bundled 10³ mass scaling (h = 11.7 ns) made 10⁴ (h = 37 ns): a third of the steps,
    // and the tests check the measurements, not the scaling's convergence (README)
    let mut text = text;
    for (from, to) in [
        ("mass_scaling: 1.0e3", "mass_scaling: 1.0e4"),
        ("time_step: 1.17e-8", "time_step: 3.7e-8"),
        ("stroke: 1.5e-4", "stroke: 0.5e-4"),
        ("state_interval: 9500", "state_interval: 3000"),
    ] {
        assert!(
            text.contains(from),
            "the bundled scenario no longer has `{from}`"
        );
        text = text.replace(from, to);
    }
    // dwell 0.3 ms + one cycle of 2 × 50 µm at 0.1 m/s = 1.3 ms = 35,200 steps of 37 ns
    let start = text.find("steps: ").unwrap();
    let end = start + text[start..].find(')').unwrap();
    format!("{}steps: 35200{}", &text[..start], &text[end..])
}

#[test]
fn issue_wear_cycle_reports_friction_cracks_debris_and_hertz_depth() {
    let dir = scratch("wear");
    let out = dir.join("wear.mcap");
    let s = run_case(&dir, &short_case(), Some(&out));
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
    // the depth of the largest lateral force under the ball once it holds its 5 N, before
    // sliding, within a coating particle diameter (20 µm) of the Hertz line-contact depth of
    // the largest shear, 0.786 b, for the load it holds (the issue's criterion)
    let loaded = &c["loaded"];
    assert_eq!(loaded["target_reached"], true, "{loaded}");
    assert_hertz_depth(loaded, "5 N");
    assert_eq!(c["lateral_force_depth_loaded"], loaded["depth"]);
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

/// The loaded check's depths, below the original surface and below the ball's lowest point,
/// lie within a coating particle diameter (the largest LZO disc: 2 × 10 µm) of Hertz's
/// 0.786 b at the load the ball held (docs/VALIDATION.md HZ-5; Johnson 1985, ch. 4).
fn assert_hertz_depth(loaded: &serde_json::Value, label: &str) {
    let get = |k: &str| loaded[k].as_f64().unwrap_or(f64::NAN);
    let hertz = get("hertz_shear_depth");
    for key in ["depth", "depth_below_contact"] {
        let depth = get(key);
        println!(
            "{label}: {key} {depth:e} m vs Hertz {hertz:e} m at {} N",
            get("normal_force")
        );
        assert!(
            (depth - hertz).abs() <= 20e-6,
            "{label}: {key} {depth:e} vs Hertz {hertz:e}"
        );
    }
}

/// The reduced case under 25 N, with a 10 µm stroke (dwell 0.3 ms + 0.2 ms of sliding).
fn case_at_25_newtons() -> String {
    short_case()
        .replace("target_force: 5.0", "target_force: 25.0")
        .replace("stroke: 0.5e-4", "stroke: 0.1e-4")
        .replace("steps: 35200", "steps: 13600")
}

/// Run `scenario` in `dir` (recorded to `record`, or not recorded) and return its summary.
fn run_case(
    dir: &std::path::Path,
    scenario: &str,
    record: Option<&std::path::Path>,
) -> serde_json::Value {
    let file = dir.join("wear.ron");
    std::fs::write(&file, scenario).unwrap();
    let summary = dir.join("summary.json");
    let mut args = vec![
        "run",
        file.to_str().unwrap(),
        "--json",
        summary.to_str().unwrap(),
        "-q",
    ];
    match record {
        Some(out) => args.extend(["--out", out.to_str().unwrap()]),
        None => args.push("--no-record"),
    }
    let o = tribodem(&args);
    assert!(o.status.success(), "{}", text(&o));
    serde_json::from_str(&std::fs::read_to_string(&summary).unwrap()).unwrap()
}

/// The first cycle's loaded check of `scenario`.
fn loaded_check(name: &str, scenario: &str) -> serde_json::Value {
    run_case(&scratch(name), scenario, None)["cycles"][0]["loaded"].clone()
}

#[test]
fn issue_wear_hertz_depth_at_25_newtons() {
    // 25 N on the 5 mm thick model is 5 N/mm of line load (Hertz p0 = 1.2 GPa, 0.786 b =
    // 2.0 µm): the top coat cracks at the contact edges but carries the load, and the depth
    // of the largest lateral force lies within a particle diameter of Hertz's (the issue's
    // criterion, with breakable bonds)
    let loaded = loaded_check("wear-25", &case_at_25_newtons());
    println!("25 N: {loaded}");
    assert_eq!(loaded["target_reached"], true, "{loaded}");
    assert_hertz_depth(&loaded, "25 N");
}

#[test]
fn issue_wear_needs_a_reciprocating_ball() {
    let dir = scratch("wear-bad");
    let bad = short_case()
        .replacen("drive: reciprocating(", "drive: servo(", 1)
        .replace(", integral_time: 1.0e-5", "");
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
        (
            "integral time",
            "integral_time: 1.0e-5",
            "integral_time: -1.0e-5",
            "bodies[0].drive.integral_time",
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

#[test]
fn issue_wear_sweep_writes_the_table_json_and_plot() {
    let dir = scratch("wear-sweep");
    let file = dir.join("wear.ron");
    // a 10 µm stroke: one cycle is 0.2 ms of sliding after the 0.3 ms dwell
    std::fs::write(
        &file,
        short_case().replace("stroke: 0.5e-4", "stroke: 0.1e-4"),
    )
    .unwrap();
    let (json, plot) = (dir.join("sweep.json"), dir.join("sweep.svg"));
    let o = tribodem(&[
        "sweep",
        file.to_str().unwrap(),
        "--loads",
        "5,10",
        "--speeds",
        "0.1",
        "--cycles",
        "1",
        "--json",
        json.to_str().unwrap(),
        "--plot",
        plot.to_str().unwrap(),
    ]);
    let t = text(&o);
    assert!(o.status.success(), "{t}");
    assert!(t.contains("held_N") && t.contains("the TBC study"), "{t}");
    let runs: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&json).unwrap()).unwrap();
    let runs = runs.as_array().unwrap();
    assert_eq!(runs.len(), 2, "{runs:?}");
    for r in runs {
        let load = r["load"].as_f64().unwrap();
        let held = r["normal_force"].as_f64().unwrap();
        // the servo never pushes harder than its target on average
        assert!(held > 0.0 && held <= 1.02 * load, "{r}");
        let cof = r["cof_force_ratio"].as_f64().unwrap();
        assert!(cof > 0.05 && cof < 2.0, "{r}");
        assert_eq!(r["cycles"].as_array().unwrap().len(), 1, "{r}");
    }
    let svg = std::fs::read_to_string(&plot).unwrap();
    assert!(
        svg.starts_with("<svg") && svg.contains("mean normal force held"),
        "{svg:.200}"
    );

    // a scenario without a reciprocating ball is refused, saying why
    let bad = concat!(env!("CARGO_MANIFEST_DIR"), "/scenarios/bench/settle2d.ron");
    let o = tribodem(&["sweep", bad, "--loads", "5", "--speeds", "0.1"]);
    let t = text(&o);
    assert!(!o.status.success(), "{t}");
    assert!(t.contains("reciprocating"), "{t}");
}

#[test]
fn issue_wear_restart_continues_the_servo_bit_for_bit() {
    // the integral servo's state is in the recording, so a restart mid-slide continues it
    let dir = scratch("wear-restart");
    let rec = dir.join("wear.mcap");
    let scenario = short_case().replace(
        "recording: (state_interval: 3000)",
        "recording: (state_interval: 3000, restart_interval: Some(12000))",
    );
    run_case(&dir, &scenario, Some(&rec));
    let out = dir.join("continued.mcap");
    let o = tribodem(&[
        "replay",
        rec.to_str().unwrap(),
        "--from",
        "13000",
        "--out",
        out.to_str().unwrap(),
    ]);
    let t = text(&o);
    assert!(o.status.success(), "{t}");
    assert!(t.contains("restarted at step 12000"), "{t}");
    let common = same_frames_from(&rec, &out, 12000);
    assert!(common.len() >= 4, "{common:?}");
}

/// `tribodem converge` (issue 30, item 4): two seeds of the short case, one cycle each; the
/// table and the JSON carry every per-cycle quantity per run with its change against the
/// last run and the mean ± sd; the energy COF leaves local damping out and reports its share.
#[test]
fn issue_converge_reports_each_quantity_per_run() {
    let dir = scratch("wear-converge");
    let file = dir.join("wear.ron");
    std::fs::write(
        &file,
        short_case().replace("stroke: 0.5e-4", "stroke: 0.1e-4"),
    )
    .unwrap();
    let json = dir.join("converge.json");
    let o = tribodem(&[
        "converge",
        file.to_str().unwrap(),
        "--parameter",
        "seed",
        "--values",
        "17,18",
        "--json",
        json.to_str().unwrap(),
    ]);
    let t = text(&o);
    assert!(o.status.success(), "{t}");
    assert!(
        t.contains("mean ± sd") && t.contains("numerical_share"),
        "{t}"
    );
    let report: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&json).unwrap()).unwrap();
    assert_eq!(report["parameter"], "seed");
    let runs = report["runs"].as_array().unwrap();
    assert_eq!(runs.len(), 2);
    for r in runs {
        let c = &r["cycles"][0];
        let share = c["numerical_share"].as_f64().unwrap();
        // the local damping (α = 0.3) dissipates a little beside friction
        assert!(share > 0.0 && share < 0.5, "{c}");
        assert_eq!(c["numerical_flag"].as_bool().unwrap(), share > 0.05);
    }
    let q = report["quantities"].as_array().unwrap();
    let cof = q
        .iter()
        .find(|q| q["quantity"] == "cof_force_ratio")
        .unwrap();
    assert_eq!(cof["values"].as_array().unwrap().len(), 2);
    assert_eq!(cof["relative_change"][1].as_f64().unwrap(), 0.0);
    assert!(cof["standard_deviation"].as_f64().unwrap() >= 0.0);

    // a bad value is refused, naming it
    let o = tribodem(&[
        "converge",
        file.to_str().unwrap(),
        "--parameter",
        "mass_scaling",
        "--values",
        "1e4,-1",
    ]);
    let t = text(&o);
    assert!(!o.status.success() && t.contains("-1"), "{t}");
}

/// `tribodem run` prints each wear cycle with its numerical share, and warns where the
/// local damping dissipated more than 5 % of the friction (issue 30, item 4).
#[test]
fn issue_run_prints_each_wear_cycle_and_its_numerical_share() {
    let dir = scratch("wear-run-lines");
    let file = dir.join("wear.ron");
    std::fs::write(
        &file,
        short_case()
            .replace("stroke: 0.5e-4", "stroke: 0.1e-4")
            .replace("steps: 35200", "steps: 13600"),
    )
    .unwrap();
    let o = tribodem(&["run", file.to_str().unwrap(), "--no-record"]);
    let t = text(&o);
    assert!(o.status.success(), "{t}");
    let line = t
        .lines()
        .find(|l| l.contains("wear cycle 1: COF"))
        .unwrap_or_else(|| panic!("no cycle line: {t}"));
    assert!(
        line.contains("numerical damping") && line.contains("% of friction"),
        "{line}"
    );
    let share: f64 = line
        .rsplit("numerical damping ")
        .next()
        .and_then(|r| r.split(' ').next())
        .and_then(|v| v.parse().ok())
        .unwrap();
    assert_eq!(
        t.contains("warning: in cycle 1 local (numerical) damping"),
        share > 5.0,
        "{t}"
    );
}
