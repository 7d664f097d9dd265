//! A DEM-made lab recording diagnosed against a simulation (issue 8): the bonded coating of
//! scenarios/bonded/adhesion-probe.ron with DMT adhesion W = 0.3 J/m² between bead and
//! coating is run, made into a lab case with correlated noise, offset and drift
//! (`tribodem make-case`), and diagnosed against the same scenario run with
//! `work_of_adhesion` set to 0 (`tribodem diagnose --simulation`).
//!
//! Expected: `adhesion` and nothing else, W within 20 % of the 0.3 J/m² the scenario's law
//! holds (the tolerance of the issue; it comes out within 1 %), the RMS after below the
//! RMS before, and the scenario run again with the fitted W no worse than the fit; nothing
//! added when the lab case is made from the adhesion-free run itself.

mod common;
use common::*;
use std::path::{Path, PathBuf};

const SCENARIO: &str = concat!(
    env!("CARGO_MANIFEST_DIR"),
    "/scenarios/bonded/adhesion-probe.ron"
);

fn run(out: &Path, laws: &[&str]) {
    let mut args = vec!["run", SCENARIO, "-q", "--out", out.to_str().unwrap()];
    for l in laws {
        args.extend(["--law", l]);
    }
    let o = tribodem(&args);
    assert!(o.status.success(), "{}", text(&o));
}

fn make_case(recording: &Path, dir: &Path, extra: &[&str]) -> PathBuf {
    let mut args = vec![
        "make-case",
        recording.to_str().unwrap(),
        "--out",
        dir.to_str().unwrap(),
    ];
    args.extend(extra);
    let o = tribodem(&args);
    assert!(o.status.success(), "{}", text(&o));
    dir.join("case.ron")
}

fn diagnose(case: &Path, simulation: &Path, json: &Path) -> serde_json::Value {
    let o = tribodem(&[
        "diagnose",
        case.to_str().unwrap(),
        "--simulation",
        simulation.to_str().unwrap(),
        "--json",
        json.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", text(&o));
    serde_json::from_str(&std::fs::read_to_string(json).unwrap()).unwrap()
}

#[test]
fn a_dem_made_recording_with_adhesion_is_diagnosed_against_the_adhesion_free_run() {
    let dir = scratch("dem-adhesion");
    let (lab, base) = (dir.join("lab.mcap"), dir.join("base.mcap"));
    run(&lab, &[]);
    run(&base, &["WC,LZO,work_of_adhesion=0"]);
    let case = make_case(
        &lab,
        &dir.join("lab-case"),
        &["--seed", "5", "--force-noise", "1.5e-6", "--drift", "-0.08"],
    );
    let truth: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("lab-case/truth.json")).unwrap())
            .unwrap();
    assert_eq!(truth["mechanisms"], serde_json::json!(["adhesion"]));
    let w_true = truth["parameters"]["work_of_adhesion"].as_f64().unwrap();
    assert_eq!(w_true, 0.3, "the scenario's law");

    let d = diagnose(&case, &base, &dir.join("d.json"));
    assert_eq!(d["mechanisms"], serde_json::json!(["adhesion"]), "{d:#}");
    let w = d["parameters"]["work_of_adhesion"].as_f64().unwrap();
    assert!(
        (w - w_true).abs() <= 0.2 * w_true,
        "W = {w}, truth {w_true}"
    );
    // the Derjaguin reading: W = F_ad / (2π ΣR*) with the simulation's contacts
    let f_ad = d["parameters"]["pull_off_force"].as_f64().unwrap();
    let sum_r = d["parameters"]["reduced_radius_sum"].as_f64().unwrap();
    assert!((f_ad / (2.0 * std::f64::consts::PI * sum_r) - w).abs() < 1e-9 * w);
    let (before, after) = (
        d["rms_before"].as_f64().unwrap(),
        d["rms_after"].as_f64().unwrap(),
    );
    assert!(after < 0.5 * before, "rms {before} → {after}");
    // the mechanism added to the scenario as its contact law and run again
    let again = d["resimulation"]["rms"].as_f64().unwrap();
    assert!(again < 1.1 * after, "re-run rms {again}, fit {after}");
    assert!(d["resimulation"]["law"]
        .as_str()
        .unwrap()
        .starts_with("WC,LZO,work_of_adhesion="));

    // control: the adhesion-free run as the lab recording
    let control = make_case(&base, &dir.join("control"), &["--seed", "6"]);
    let d = diagnose(&control, &base, &dir.join("control.json"));
    assert_eq!(d["mechanisms"], serde_json::json!([]), "{d:#}");
    assert!(d.get("resimulation").is_none());
}

#[test]
fn a_simulation_that_cannot_serve_as_the_baseline_is_refused_with_the_reason() {
    let dir = scratch("dem-refusals");
    let base = dir.join("base.mcap");
    run(&base, &["WC,LZO,work_of_adhesion=0"]);
    let case = make_case(&base, &dir.join("case"), &[]);
    // a recording without an indentation probe
    let plain = dir.join("plain.mcap");
    let o = tribodem(&[
        "run",
        "bundled:default",
        "-q",
        "--steps",
        "20",
        "--out",
        plain.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", text(&o));
    for (sim, body, expected) in [
        (&plain, None, "0 indentation probes"),
        (&base, Some("ball"), "no `/indentation/ball` channel"),
    ] {
        let mut args = vec![
            "diagnose",
            case.to_str().unwrap(),
            "--simulation",
            sim.to_str().unwrap(),
        ];
        if let Some(b) = body {
            args.extend(["--body", b]);
        }
        let o = tribodem(&args);
        assert!(!o.status.success());
        assert!(text(&o).contains(expected), "{}", text(&o));
    }
    // a case of another experiment: a simulated bead compares with an indentation only
    let afm = tribodem_diagnose::synth::afm(3);
    tribodem_diagnose::synth::write(&afm, &dir.join("afm")).unwrap();
    let o = tribodem(&[
        "diagnose",
        dir.join("afm/case.ron").to_str().unwrap(),
        "--simulation",
        base.to_str().unwrap(),
    ]);
    assert!(!o.status.success());
    assert!(
        text(&o).contains("compares an `Indentation` case"),
        "{}",
        text(&o)
    );
    // a law change that does not parse, or names a parameter the law lacks
    for (law, expected) in [
        ("WC,LZO", "expected A,B,NAME=VALUE"),
        ("WC,LZO,work_of_adhesion=abc", "is not a number"),
        (
            "WC,LZO,stiffness=1",
            "it can set: work_of_adhesion, friction",
        ),
        (
            "WC,LZO,sideways,friction=1",
            "use any, same_group or different_groups",
        ),
    ] {
        let o = tribodem(&["run", SCENARIO, "--no-record", "-q", "--law", law]);
        assert!(!o.status.success(), "{law}");
        assert!(text(&o).contains(expected), "{law}: {}", text(&o));
    }
    // an instrument that cannot exist
    for bad in [["--correlation", "1.5"], ["--force-noise", "NaN"]] {
        let o = tribodem(&[
            "make-case",
            base.to_str().unwrap(),
            "--out",
            dir.join("bad").to_str().unwrap(),
            bad[0],
            bad[1],
        ]);
        assert!(!o.status.success(), "{bad:?}");
        assert!(
            text(&o).contains("--correlation must be in [0, 1)"),
            "{}",
            text(&o)
        );
    }
    // too few samples to make a case
    let o = tribodem(&[
        "make-case",
        base.to_str().unwrap(),
        "--out",
        dir.join("sparse").to_str().unwrap(),
        "--every",
        "1000",
    ]);
    assert!(!o.status.success());
    assert!(text(&o).contains("lower --every"), "{}", text(&o));
}

#[test]
fn a_law_change_is_embedded_so_the_recording_replays_bit_for_bit() {
    let dir = scratch("dem-law-replay");
    let base = dir.join("base.mcap");
    run(&base, &["WC,LZO,work_of_adhesion=0.1"]);
    let o = tribodem(&["replay", base.to_str().unwrap(), "--verify"]);
    assert!(o.status.success(), "{}", text(&o));
    assert!(text(&o).contains("bit-identical"), "{}", text(&o));
}

/// The force of a sphere on a flat by Hertz with DMT adhesion (Johnson 1985 eq. 4.22;
/// Derjaguin et al. 1975): (4/3) E* √R δ^{3/2} − 2π R W in contact, 0 out of it (N).
fn hertz_dmt(depth: f64, e_star: f64, radius: f64, work: f64) -> f64 {
    if depth <= 0.0 {
        return 0.0;
    }
    4.0 / 3.0 * e_star * radius.sqrt() * depth.powf(1.5)
        - 2.0 * std::f64::consts::PI * radius * work
}

/// An analytic lab recording on the simulation's noise-free depth path (`path`, a
/// `make-case` folder made with no noise) from the end of its hold at zero depth (the
/// analytic baseline's protocol is a ramp in and out): Hertz–DMT force with W = 0.3 J/m²,
/// AR(1) force noise of 1.5 µN, offset, drift and depth noise as `make-case` adds them.
fn analytic_case(path: &Path, dir: &Path) -> PathBuf {
    std::fs::create_dir_all(dir).unwrap();
    let csv = std::fs::read_to_string(path.join("recording.csv")).unwrap();
    let case = std::fs::read_to_string(path.join("case.ron")).unwrap();
    // WC on LZO, the scenario's materials (E*, Johnson eq. 4.3)
    let e_star = 1.0 / ((1.0 - 0.3f64.powi(2)) / 5.5e11 + (1.0 - 0.28f64.powi(2)) / 1.75e11);
    let contact = 12.0e-9; // m: where the simulated bead first touches the coating
    let mut rng = tribodem_geometry::random::SplitMix64::new(11);
    let mut gauss = move || {
        // Box–Muller
        let u = (rng.next_u64() >> 11) as f64 / (1u64 << 53) as f64;
        let v = (rng.next_u64() >> 11) as f64 / (1u64 << 53) as f64;
        (-2.0 * (u + 1e-300).ln()).sqrt() * (2.0 * std::f64::consts::PI * v).cos()
    };
    let mut noise = 0.0;
    let mut out = String::from("time_s,depth_m,force_N\n");
    for line in csv.lines().skip(1) {
        let v: Vec<f64> = line.split(',').map(|x| x.parse().unwrap()).collect();
        let (t, depth) = (v[0], v[1]);
        if depth <= 0.0 && t < 2.0e-5 {
            continue; // the hold
        }
        noise = 0.6 * noise + 0.8 * 1.5e-6 * gauss();
        let f = hertz_dmt(depth - contact, e_star, 2.0e-4, 0.3) + noise + 2.0e-5 - 0.08 * t;
        let d = depth + 5.0e-11 * gauss();
        out.push_str(&format!("{t:.10e},{d:.10e},{f:.10e}\n"));
    }
    std::fs::write(dir.join("recording.csv"), out).unwrap();
    std::fs::write(dir.join("case.ron"), case).unwrap();
    dir.join("case.ron")
}

/// Model-form mismatch both ways (issue 28, item 6). A 2D DEM bead on bonded discs is not a
/// Hertzian sphere: its recording against the analytic baseline, and an analytic (Hertz–DMT)
/// recording against its simulation, must not name a mechanism read through the wrong
/// contact geometry (against the simulation, W would come out ten times the 0.3 J/m² put
/// in); the diagnosis refuses and says why. The analytic recording against the analytic
/// baseline finds the adhesion within 25 %.
#[test]
fn a_model_form_mismatch_either_way_is_refused_with_the_reason() {
    let dir = scratch("dem-model-form");
    let (lab, base) = (dir.join("lab.mcap"), dir.join("base.mcap"));
    run(&lab, &[]);
    run(&base, &["WC,LZO,work_of_adhesion=0"]);
    // DEM-made recording, analytic baseline
    let dem = make_case(&lab, &dir.join("dem"), &["--seed", "5"]);
    let o = tribodem(&["diagnose", dem.to_str().unwrap()]);
    assert!(!o.status.success(), "{}", text(&o));
    assert!(text(&o).contains("model-form mismatch"), "{}", text(&o));
    // analytic recording on the simulation's own depth path
    let path = make_case(
        &base,
        &dir.join("path"),
        &[
            "--force-noise",
            "0",
            "--depth-noise",
            "0",
            "--offset",
            "0",
            "--drift",
            "0",
        ],
    );
    let analytic = analytic_case(path.parent().unwrap(), &dir.join("analytic"));
    let d = {
        let json = dir.join("analytic.json");
        let o = tribodem(&[
            "diagnose",
            analytic.to_str().unwrap(),
            "--json",
            json.to_str().unwrap(),
        ]);
        assert!(o.status.success(), "{}", text(&o));
        serde_json::from_str::<serde_json::Value>(&std::fs::read_to_string(json).unwrap()).unwrap()
    };
    assert!(
        d["mechanisms"]
            .as_array()
            .unwrap()
            .contains(&serde_json::json!("adhesion")),
        "{d:#}"
    );
    let w = d["parameters"]["work_of_adhesion"].as_f64().unwrap();
    assert!((w - 0.3).abs() < 0.25 * 0.3, "analytic baseline: W = {w}");
    // ... and against the simulation
    let d = diagnose(&analytic, &base, &dir.join("against-simulation.json"));
    assert_eq!(d["mechanisms"], serde_json::json!([]), "{d:#}");
    let why = d["refused"].as_str().unwrap_or_default();
    assert!(
        why.contains("model-form mismatch") || why.contains("another form"),
        "{d:#}"
    );
}
