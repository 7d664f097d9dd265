//! `tribodem diagnose`: every stage (reading and checks, instrument calibration, noise,
//! location, attribution, refit, report) on cases this repository generates itself, and on
//! the shared public cases and real AFM curves when `../shared/` is present.

mod common;
use common::*;
use std::path::{Path, PathBuf};
use tribodem_diagnose::synth;

fn shared(sub: &str) -> Option<PathBuf> {
    let p = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../shared")
        .join(sub);
    if p.exists() {
        Some(p)
    } else {
        eprintln!(
            "skipped: {} is absent (the shared material is not part of a clone)",
            p.display()
        );
        None
    }
}

fn sorted(mut v: Vec<String>) -> Vec<String> {
    v.sort();
    v
}

/// Controls from the generator: nothing is added, whatever the artefacts.
#[test]
fn controls_get_no_mechanism() {
    for (name, case) in [
        ("indentation", synth::case(1, 4)),
        ("tribometer", synth::case(1, 2)),
    ] {
        assert!(
            case.truth.mechanisms.is_empty(),
            "{name}: seed chosen for a control"
        );
        let d = tribodem_diagnose::diagnose(&case.case, &case.samples);
        assert!(d.mechanisms.is_empty(), "{name}: {:?}", d.mechanisms);
        assert!((d.rms_after - d.rms_before).abs() <= 1e-12 * d.rms_before.abs().max(1e-300));
        assert!(d.noise > 0.0 && d.effective_samples > 10.0);
    }
}

/// Generated effects are named and their parameters recovered (20 %), with the residual
/// RMS falling, the mismatch located, and 90 % intervals and detection limits stated.
#[test]
fn generated_effects_are_attributed_and_refitted() {
    let cases = [
        synth::case(1, 7),
        synth::case(1, 16),
        synth::case(1, 8),
        synth::case(1, 14),
    ];
    for case in &cases {
        assert!(
            !case.truth.mechanisms.is_empty(),
            "{}: seed chosen for an effect",
            case.case.name
        );
        let d = tribodem_diagnose::diagnose(&case.case, &case.samples);
        let s = tribodem_diagnose::bench::score(case, &d, 0.0);
        assert!(
            s.attributed,
            "{}: truth {:?}, found {:?}",
            s.case, s.truth, s.found
        );
        assert!(
            s.parameters_ok,
            "{}: {:?} vs {:?}",
            s.case, d.parameters, case.truth.parameters
        );
        assert!(d.rms_after < d.rms_before);
        assert!(!d.mismatch.is_empty(), "{}: no window located", s.case);
        for u in d.parameters.keys() {
            if case.truth.parameters.contains_key(u) {
                assert!(
                    d.uncertainties.get(u).is_some_and(|s| s.is_finite()),
                    "{u} has no uncertainty"
                );
                let [lo, hi] = d.intervals_90[u];
                assert!(
                    lo <= d.parameters[u] && d.parameters[u] <= hi,
                    "{u}: [{lo}, {hi}]"
                );
            }
        }
        assert!(s.above_limit, "{}: {:?}", s.case, d.detection_limits);
        for m in &case.truth.mechanisms {
            assert!(d.detection_limits.contains_key(m), "{m}: no limit stated");
        }
    }
}

/// The first `count` cases of suite `seed` of one experiment (`index % 3 == kind`) that
/// `pick` accepts, among the first 600.
fn cases_where(
    seed: u64,
    kind: usize,
    count: usize,
    pick: impl Fn(&synth::SynthCase) -> bool,
) -> Vec<synth::SynthCase> {
    (0..600)
        .filter(|i| i % 3 == kind)
        .map(|i| synth::case(seed, i))
        .filter(|c| pick(c))
        .take(count)
        .collect()
}

/// Issue 28: indentation controls whose depth signal creeps and whose depth sensor is noisy
/// (twice to three times the public cases' levels) are not called plastic.
#[test]
fn drifting_noisy_indentation_controls_stay_clean() {
    let cases = cases_where(7, 1, 4, |c| {
        c.truth.mechanisms.is_empty()
            && c.truth.artefact_level > 2.0
            && c.truth.artefacts["depth_drift_per_s"].abs() > 5e-11
    });
    assert_eq!(cases.len(), 4);
    for c in &cases {
        let d = tribodem_diagnose::diagnose(&c.case, &c.samples);
        assert!(
            d.mechanisms.is_empty(),
            "{}: {:?}",
            c.case.name,
            d.mechanisms
        );
        let drift = d.instrument["depth_drift"];
        let truth = c.truth.artefacts["depth_drift_per_s"];
        assert!(
            (drift - truth).abs() < 0.2 * truth.abs(),
            "drift {drift} vs {truth}"
        );
        let limit = d.detection_limits["plasticity"]["residual_depth"];
        assert!(
            limit >= 3.0 * 0.9 * c.truth.artefacts["depth_noise"],
            "{limit}"
        );
    }
}

/// Issue 28: a rigid-holder friction test with viscous friction alone, on a tilted sample,
/// with mains hum and crosstalk at twice to three times the public cases' levels, is
/// diagnosed as viscous friction, nothing unexplained.
#[test]
fn viscous_friction_on_a_tilted_humming_rig_is_found() {
    let cases = cases_where(7, 2, 2, |c| {
        c.truth.mechanisms == ["viscous_friction"]
            && c.truth.artefact_level > 1.5
            && c.truth.artefacts["load_tilt"].abs() > 0.03
    });
    assert_eq!(cases.len(), 2);
    for c in &cases {
        let d = tribodem_diagnose::diagnose(&c.case, &c.samples);
        assert_eq!(d.mechanisms, ["viscous_friction"], "{}", c.case.name);
        let s = tribodem_diagnose::bench::score(c, &d, 0.0);
        assert!(s.parameters_ok, "{}: {:?}", c.case.name, s.errors);
    }
}

/// An effect below the detection limit the diagnosis states is not named: "not detected,
/// limit X" instead.
#[test]
fn an_effect_below_its_limit_is_reported_as_not_detected() {
    let cases = cases_where(1, 1, 1, |c| c.case.name == "synthetic-indentation-1001");
    let c = &cases[0];
    assert_eq!(c.truth.mechanisms, ["adhesion"]);
    let d = tribodem_diagnose::diagnose(&c.case, &c.samples);
    let limit = d.detection_limits["adhesion"]["work_of_adhesion"];
    assert!(c.truth.parameters["work_of_adhesion"] < limit, "{limit}");
    assert!(d.mechanisms.is_empty(), "{:?}", d.mechanisms);
    assert!(
        d.verdict
            .contains("not detected: adhesion (limit work_of_adhesion"),
        "{}",
        d.verdict
    );
}

/// An AFM curve with adhesion: the Derjaguin work of adhesion W = F_ad / (2π ΣR*).
#[test]
fn afm_adhesion_gives_the_derjaguin_work_of_adhesion() {
    let case = synth::case(1, 15);
    assert_eq!(case.truth.mechanisms, vec!["adhesion".to_string()]);
    let d = tribodem_diagnose::diagnose(&case.case, &case.samples);
    assert_eq!(d.mechanisms, vec!["adhesion".to_string()]);
    let w = d.parameters["work_of_adhesion"];
    let truth = case.truth.parameters["work_of_adhesion"];
    assert!((w - truth).abs() / truth < 0.15, "{w} vs {truth}");
    let f = d.parameters["pull_off_force"];
    let tribodem_diagnose::case::Experiment::AfmForceCurve {
        effective_radius, ..
    } = case.case.experiment
    else {
        unreachable!()
    };
    assert!((f / (2.0 * std::f64::consts::PI * effective_radius) - w).abs() < 1e-12 * w);
    assert!(
        d.mismatch.iter().any(|m| m.phase == "pull-off"),
        "{:?}",
        d.mismatch
    );
}

/// Correlated noise is measured, not assumed white: an AR(1) recording's correlation time.
#[test]
fn noise_correlation_is_estimated_from_the_data() {
    let case = synth::tribometer(11);
    let d = tribodem_diagnose::diagnose(&case.case, &case.samples);
    assert!(d.noise_correlation_samples >= 1.0);
    assert!(d.effective_samples <= case.samples.len() as f64);
}

/// The command, its JSON and its report, on a case written to disk (CSV).
#[test]
fn diagnose_command_writes_json_and_report() {
    let dir = scratch("diagnose-cli");
    let case = synth::case(1, 8);
    synth::write(&case, &dir.join("case")).unwrap();
    let json = dir.join("d.json");
    let report = dir.join("report");
    let o = tribodem(&[
        "diagnose",
        dir.join("case/case.ron").to_str().unwrap(),
        "--json",
        json.to_str().unwrap(),
        "--report",
        report.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", text(&o));
    let v: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&json).unwrap()).unwrap();
    for key in [
        "case",
        "mechanisms",
        "parameters",
        "uncertainties",
        "baseline_parameters",
        "mismatch",
        "rms_before",
        "rms_after",
        "noise",
        "candidates",
        "intervals_90",
        "detection_limits",
    ] {
        assert!(v.get(key).is_some(), "missing {key}");
    }
    assert!(v["baseline_parameters"]["friction_coefficient"].is_number());
    let w = &v["mismatch"][0];
    for key in ["channel", "axis", "start", "end", "phase", "significance"] {
        assert!(w.get(key).is_some(), "window lacks {key}");
    }
    for c in v["candidates"].as_array().unwrap() {
        assert!(c["mechanisms"].is_array() && c["rms"].is_number() && c["criterion"].is_number());
    }
    for f in ["index.html", "overlay.png", "residuals.png", "curves.csv"] {
        assert!(report.join(f).exists(), "report lacks {f}");
    }
}

fn write_case(dir: &Path, ron: &str, csv: &str) -> PathBuf {
    std::fs::create_dir_all(dir).unwrap();
    std::fs::write(dir.join("case.ron"), ron).unwrap();
    std::fs::write(dir.join("recording.csv"), csv).unwrap();
    dir.join("case.ron")
}

const INDENT: &str = "(name: \"bad\", experiment: Indentation(indenter_radius: 2e-6, max_depth: 4e-8, speed: 1e-8),\n probe: (material: \"diamond\", youngs_modulus: 1.14e12, poisson_ratio: 0.07),\n sample: (material: \"x\", youngs_modulus: 6e10, poisson_ratio: 0.25), baseline: \"hertz\", data: \"recording.csv\")\n";

fn rows(n: usize, f: impl Fn(usize) -> String) -> String {
    let mut s = String::from("time_s,depth_m,force_N\n");
    for i in 0..n {
        s.push_str(&f(i));
        s.push('\n');
    }
    s
}

/// Bad input: a clear error naming the file and what is wrong; never a panic.
#[test]
fn bad_cases_and_recordings_are_refused_with_the_reason() {
    let base = scratch("diagnose-bad");
    let good = |i: usize| format!("{},{},{}", i as f64 * 0.005, -1e-8 + i as f64 * 5e-11, 0.0);
    let cases: Vec<(&str, String, String, &str)> = vec![
        (
            "syntax",
            INDENT.replace("speed: 1e-8)", "speed: 1e-8"),
            rows(100, good),
            "case.ron:",
        ),
        (
            "unknown-field",
            INDENT.replace("speed:", "sped:"),
            rows(100, good),
            "sped",
        ),
        (
            "negative-radius",
            INDENT.replace("indenter_radius: 2e-6", "indenter_radius: -2e-6"),
            rows(100, good),
            "experiment.indenter_radius",
        ),
        (
            "poisson",
            INDENT.replace("poisson_ratio: 0.25", "poisson_ratio: 0.7"),
            rows(100, good),
            "sample.poisson_ratio",
        ),
        (
            "missing-column",
            INDENT.to_string(),
            rows(100, good).replace("force_N", "load_N"),
            "missing column `force_N`",
        ),
        (
            "nan",
            INDENT.to_string(),
            rows(100, |i| {
                if i == 40 {
                    "0.2,1e-9,NaN".into()
                } else {
                    good(i)
                }
            }),
            "not a number",
        ),
        (
            "time",
            INDENT.to_string(),
            rows(100, |i| {
                if i == 40 {
                    "0.1,1e-9,0".into()
                } else {
                    good(i)
                }
            }),
            "time_s does not increase",
        ),
        ("few", INDENT.to_string(), rows(10, good), "at least 50"),
        (
            "units",
            INDENT.to_string(),
            rows(100, |i| {
                format!("{},{},{}", i as f64 * 0.005, i as f64 * 0.5, 0.0)
            }),
            "another unit",
        ),
        (
            "cell",
            INDENT.to_string(),
            rows(100, |i| {
                if i == 3 {
                    "0.015,abc,0".into()
                } else {
                    good(i)
                }
            }),
            "is not a number",
        ),
    ];
    for (name, ron, csv, expect) in cases {
        let path = write_case(&base.join(name), &ron, &csv);
        let o = tribodem(&["diagnose", path.to_str().unwrap()]);
        let t = text(&o);
        assert_eq!(o.status.code(), Some(2), "{name}: {t}");
        assert!(t.contains(expect), "{name}: expected {expect:?} in {t}");
        assert!(!t.contains("panicked"), "{name}: {t}");
    }
}

/// The eight public cases of `../shared/cases/`: the exact mechanism set, every parameter
/// within TRUTH.json's tolerance, rms_after < rms_before where something was added.
#[test]
fn public_cases_match_their_truth() {
    let Some(dir) = shared("cases") else { return };
    let truth: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("TRUTH.json")).unwrap()).unwrap();
    for (name, t) in truth.as_object().unwrap() {
        let d = tribodem_diagnose::diagnose_file(&dir.join(name).join("case.ron")).unwrap();
        let expected: Vec<String> = t["mechanisms"]
            .as_array()
            .unwrap()
            .iter()
            .map(|m| m.as_str().unwrap().to_string())
            .collect();
        assert_eq!(
            sorted(d.mechanisms.clone()),
            sorted(expected.clone()),
            "{name}"
        );
        for (k, v) in t.as_object().unwrap() {
            if k == "mechanisms" {
                continue;
            }
            let (value, tol) = (v[0].as_f64().unwrap(), v[1].as_f64().unwrap());
            let got = d.parameters[k];
            let err = if k == "steady_friction" {
                (got - value).abs()
            } else {
                ((got - value) / value).abs()
            };
            assert!(
                err <= tol,
                "{name}: {k} = {got} vs {value} (error {err}, tolerance {tol})"
            );
        }
        if !expected.is_empty() {
            assert!(d.rms_after < d.rms_before, "{name}");
        }
    }
}

/// The real AFM curves of `../shared/real-afm/`: the approach-segment Hertz modulus agrees
/// with nanite 4.2.3 (`hertz_para`, R and ν = 0.5 fixed, default preprocessing; we ran it on
/// the same CSV samples): 2.408e5 Pa, 159.0 Pa, 3.357e4 Pa, within 10 %.
#[test]
fn real_afm_modulus_agrees_with_nanite() {
    let Some(dir) = shared("real-afm") else {
        return;
    };
    for (name, nanite) in [
        ("jpk-spot3", 2.408e5),
        ("jpk-force-save", 159.0),
        ("asylum-u3", 3.357e4),
    ] {
        let (case, samples) =
            tribodem_diagnose::diagnosis::load(&dir.join(name).join("case.ron")).unwrap();
        let spikes =
            tribodem_diagnose::samples::spikes(samples.column("deflection_m").unwrap(), 8.0);
        let e = tribodem_diagnose::afm::approach_hertz_modulus(&case, &samples, &spikes).modulus;
        assert!(
            ((e - nanite) / nanite).abs() < 0.10,
            "{name}: {e} Pa vs nanite {nanite} Pa"
        );
    }
}

/// Flags and uncertainties are typed fields, not 1.0 values among the parameters: a real AFM
/// curve reports its approach modulus with a one-sigma uncertainty beside the value, and the
/// public AFM control (a contact far stiffer than the lever) flags its modulus.
#[test]
fn flags_and_baseline_uncertainties_are_fields_of_their_own() {
    let (Some(real), Some(cases)) = (shared("real-afm"), shared("cases")) else {
        return;
    };
    let diagnose = |path: PathBuf| {
        let (case, samples) = tribodem_diagnose::diagnosis::load(&path).unwrap();
        tribodem_diagnose::diagnosis::diagnose(&case, &samples)
    };
    let d = diagnose(real.join("jpk-spot3").join("case.ron"));
    let e = d.baseline_parameters["sample_youngs_modulus"];
    let sigma = d.baseline_uncertainties["sample_youngs_modulus"];
    assert!(sigma > 0.0 && sigma < 0.2 * e, "{e} ± {sigma}");
    assert!(d.flags.is_empty(), "{:?}", d.flags);
    let d = diagnose(cases.join("afm-control-1").join("case.ron"));
    use tribodem_diagnose::diagnosis::Flag;
    assert_eq!(d.flags, vec![Flag::SampleYoungsModulusPoorlyConstrained]);
    let readings = d.baseline_parameters.keys().chain(d.parameters.keys());
    for k in readings {
        assert!(
            !k.ends_with("_poorly_constrained") && !k.ends_with("_is_lower_bound"),
            "a flag among the readings: {k}"
        );
    }
}

/// An MCAP lab recording (one JSON channel `/lab/samples`) reads like its CSV twin, and a
/// truncated one is read up to its last complete chunk or refused with a message.
#[test]
fn mcap_recordings_are_read_like_csv() {
    let dir = scratch("diagnose-mcap");
    let case = synth::case(1, 2);
    std::fs::create_dir_all(&dir).unwrap();
    synth::write_mcap(&case, &dir.join("recording.mcap")).unwrap();
    std::fs::write(
        dir.join("case.ron"),
        case.case_ron.replace("recording.csv", "recording.mcap"),
    )
    .unwrap();
    let (_, samples) = tribodem_diagnose::diagnosis::load(&dir.join("case.ron")).unwrap();
    assert_eq!(samples.len(), case.samples.len());
    for name in &case.samples.names {
        assert_eq!(
            samples.column(name).unwrap(),
            case.samples.column(name).unwrap(),
            "{name}"
        );
    }
    let bytes = std::fs::read(dir.join("recording.mcap")).unwrap();
    std::fs::write(dir.join("recording.mcap"), &bytes[..bytes.len() / 2]).unwrap();
    match tribodem_diagnose::diagnosis::load(&dir.join("case.ron")) {
        Ok((_, s)) => assert!(s.len() < case.samples.len() && !s.is_empty()),
        Err(e) => assert!(e.contains("recording.mcap"), "{e}"),
    }
}

/// `tribodem diagnose DIR`: every case of a folder, one summary, JSON and a report; a
/// broken case is listed with its reason and the exit status says so (issue 28, item 7).
#[test]
fn a_folder_of_cases_is_diagnosed_as_a_batch() {
    let dir = scratch("batch");
    let cases = dir.join("cases");
    for i in [1, 4] {
        let c = tribodem_diagnose::synth::case(11, i);
        tribodem_diagnose::synth::write(&c, &cases.join(&c.case.name)).unwrap();
    }
    std::fs::create_dir_all(cases.join("broken")).unwrap();
    std::fs::write(cases.join("broken").join("case.ron"), "(name").unwrap();
    let json = dir.join("batch.json");
    let report = dir.join("report");
    let o = tribodem(&[
        "diagnose",
        cases.to_str().unwrap(),
        "--json",
        json.to_str().unwrap(),
        "--report",
        report.to_str().unwrap(),
    ]);
    let t = text(&o);
    assert_eq!(o.status.code(), Some(2), "{t}");
    assert!(
        t.contains("3 case(s): 2 diagnosed, 1 without a diagnosis"),
        "{t}"
    );
    let batch: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&json).unwrap()).unwrap();
    assert_eq!(batch["failed"], 1);
    assert_eq!(batch["entries"].as_array().unwrap().len(), 3);
    let index = std::fs::read_to_string(report.join("index.html")).unwrap();
    assert!(
        index.contains("broken") && index.contains("index.html"),
        "{index}"
    );
}
