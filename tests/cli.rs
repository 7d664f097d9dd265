//! The command line: hertz, validate, and the Hertz probe beside a DEM run.

mod common;
use common::*;

fn json(path: &std::path::Path) -> serde_json::Value {
    serde_json::from_str(&std::fs::read_to_string(path).unwrap()).unwrap()
}

/// `tribodem hertz` for a WC ball (R = 0.15 mm) on LZO, with extra arguments; its JSON.
fn hertz_wc_on_lzo(name: &str, extra: &[&str]) -> serde_json::Value {
    let out = scratch(name).join("h.json");
    let mut args = vec![
        "hertz",
        "--radius",
        "0.15e-3",
        "--e1",
        "550e9",
        "--nu1",
        "0.3",
        "--e2",
        "175e9",
        "--nu2",
        "0.28",
        "--json",
        out.to_str().unwrap(),
    ];
    args.extend_from_slice(extra);
    let o = tribodem(&args);
    assert!(o.status.success(), "{}", text(&o));
    json(&out)
}

/// `tribodem hertz` reproduces docs/VALIDATION.md HZ-2…HZ-4 at 25 N (WC on LZO, R = 0.15 mm).
#[test]
fn analytic_hertz_command_point_contact() {
    let v = hertz_wc_on_lzo("hertz", &["--load", "25", "--kic", "1.6e6"]);
    let rel = |k: &str, e: f64| ((v[k].as_f64().unwrap() - e) / e).abs();
    assert!(rel("effective_modulus", 144.491e9) < 5e-6);
    assert!(rel("contact_radius", 26.900e-6) < 5e-5);
    assert!(rel("max_pressure", 16.496e9) < 1e-4);
    assert!(rel("max_tensile_stress", 2419.4e6) < 1e-4);
    assert!(rel("max_shear_stress", 5.190e9) < 1e-3);
    assert!(rel("max_shear_depth", 12.76e-6) < 1e-3);
    assert!(rel("indentation", 4.8240e-6) < 5e-5);
    assert!(v["cone_crack_length"].as_f64().unwrap() > 0.0);
}

/// `--line`: docs/VALIDATION.md HZ-5, P' = 5 N/mm → b = 2.571 µm, p0 = 1.238 GPa.
#[test]
fn analytic_hertz_command_line_contact() {
    let v = hertz_wc_on_lzo(
        "hertz-line",
        &["--load", "5", "--line", "--thickness", "1e-3"],
    );
    assert!((v["contact_radius"].as_f64().unwrap() - 2.571e-6).abs() / 2.571e-6 < 1e-3);
    assert!((v["max_pressure"].as_f64().unwrap() - 1.238e9).abs() / 1.238e9 < 1e-3);
    assert!(v["indentation"].is_null());
}

#[test]
fn issue_hertz_refuses_bad_numbers() {
    let o = tribodem(&[
        "hertz", "--load", "5", "--radius", "-1", "--e1", "1e9", "--nu1", "0.3", "--e2", "1e9",
        "--nu2", "0.3",
    ]);
    assert_eq!(o.status.code(), Some(2));
    assert!(text(&o).contains("--radius = -1"), "{}", text(&o));
    let o = tribodem(&[
        "hertz", "--load", "5", "--radius", "1", "--e1", "1e9", "--nu1", "0.5", "--e2", "1e9",
        "--nu2", "0.3",
    ]);
    assert!(text(&o).contains("--nu1 = 0.5"), "{}", text(&o));
}

/// `tribodem validate --only HZ --json`: a `cases` list of {id, passed, expected, got, tolerance}.
#[test]
fn validate_command_writes_the_table_and_json() {
    let dir = scratch("validate");
    let out = dir.join("v.json");
    let o = tribodem(&["validate", "--only", "HZ", "--json", out.to_str().unwrap()]);
    assert!(o.status.success(), "{}", text(&o));
    assert!(
        text(&o).contains("failed; 0 cases unsupported"),
        "{}",
        text(&o)
    );
    let v = json(&out);
    let cases = v["cases"].as_array().unwrap();
    assert!(cases.len() > 30);
    for c in cases {
        assert!(c["id"].as_str().unwrap().starts_with("HZ-"));
        assert!(c["passed"].as_bool().unwrap());
        assert!(c["expected"].is_number() && c["got"].is_number() && c["tolerance"].is_object());
    }
    // every docs/VALIDATION.md case is supported now: none is listed as unsupported
    let o = tribodem(&["validate", "--only", "AD"]);
    assert!(o.status.success());
    assert!(
        text(&o).contains("14 passed, 0 failed; 0 cases unsupported"),
        "{}",
        text(&o)
    );
}

/// The default scenario runs the Hertz analytics beside the DEM: `/hertz/indenter` is recorded.
#[test]
fn hertz_probe_records_beside_the_dem() {
    let dir = scratch("probe");
    let out = dir.join("d.mcap");
    let o = tribodem(&[
        "run",
        "--steps",
        "500",
        "--out",
        out.to_str().unwrap(),
        "-q",
    ]);
    assert!(o.status.success(), "{}", text(&o));
    let rec = tribodem_io::read(&out).unwrap();
    assert_eq!(rec.channels["/hertz/indenter"], "tribodem.Hertz");
    assert_eq!(rec.topic("/hertz/indenter").count(), 500);
}
