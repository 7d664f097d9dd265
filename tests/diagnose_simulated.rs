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
