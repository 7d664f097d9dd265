//! `tribodem render` and `tribodem plot` on a recording of a breaking bonded beam.

mod common;
use common::*;

/// Record a small SENB test (a notched bonded beam broken in bending) and return the folder
/// and the recording's path.
fn recorded_beam(name: &str) -> (std::path::PathBuf, String) {
    let dir = scratch(name);
    let calibration = r#"Calibration(
    name: "beam",
    specimen: (density: 6050.0, thickness: 1.0e-3, particle_radius: 0.1e-3,
               compression: (1.6e-3, 3.2e-3), bending: (4.8e-3, 1.2e-3), steps_to_peak: 2000),
    levels: (
        bond_modulus: (150.0e9, 220.0e9, 290.0e9), modulus_ratio: (0.2, 0.3, 0.4),
        stiffness_ratio: (2.0, 3.5, 5.0), tensile_strength: (40.0e6, 60.0e6, 80.0e6),
        cohesion_ratio: (1.0, 2.0, 3.0), friction: (0.5, 1.0, 1.5),
        friction_angle: (15.0, 30.0, 45.0), moment_contribution: (0.5, 0.7, 0.9),
        weak_fraction: (0.1, 0.3, 0.5), weak_strength_ratio: (0.2, 0.3, 0.4),
        weak_modulus_ratio: (0.2, 0.3, 0.4),
    ),
    targets: (),
)"#;
    let file = dir.join("beam.ron");
    std::fs::write(&file, calibration).unwrap();
    let scenario = dir.join("senb.ron");
    let o = tribodem(&[
        "material-test",
        file.to_str().unwrap(),
        "--test",
        "notched_bending",
        "--scenario-out",
        scenario.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", text(&o));
    let out = dir.join("senb.mcap");
    record(&scenario, &out);
    // the beam broke: its recording holds crack events for `--cracks` to draw
    let o = tribodem(&["inspect", out.to_str().unwrap()]);
    for channel in ["/bonds/breaks", "/bonds/list", "/forces"] {
        assert!(text(&o).contains(channel), "{channel}: {}", text(&o));
    }
    (dir, out.to_str().unwrap().to_owned())
}

#[test]
fn issue_render_writes_pngs_and_a_gif_with_cracks() {
    let (dir, rec) = recorded_beam("render");
    let frames = dir.join("frames");
    let o = tribodem(&[
        "render",
        &rec,
        "--out",
        frames.to_str().unwrap(),
        "--every",
        "4",
        "--color",
        "displacement",
        "--cracks",
        "--debris",
        "--force-chains",
        "--gif",
    ]);
    let t = text(&o);
    assert!(o.status.success(), "{t}");
    let pngs: Vec<_> = std::fs::read_dir(&frames)
        .unwrap()
        .filter_map(|e| e.ok())
        .filter(|e| e.path().extension().is_some_and(|x| x == "png"))
        .collect();
    assert!(pngs.len() >= 2, "{t}");
    for p in &pngs {
        let bytes = std::fs::read(p.path()).unwrap();
        assert_eq!(&bytes[1..4], b"PNG");
    }
    let gif = std::fs::read(frames.join("animation.gif")).unwrap();
    assert_eq!(&gif[..6], b"GIF89a");
    // one chosen step, coloured by material
    let o = tribodem(&[
        "render",
        &rec,
        "--out",
        frames.to_str().unwrap(),
        "--step",
        "0",
    ]);
    assert!(o.status.success(), "{}", text(&o));
    assert!(frames.join("frame-000000000.png").exists());
}

#[test]
fn issue_plot_draws_recorded_channels_and_names_unknown_ones() {
    let (dir, rec) = recorded_beam("plot");
    let svg = dir.join("cracks.svg");
    let o = tribodem(&[
        "plot",
        &rec,
        "/bonds:cracks",
        "/bonds:cracks_tension",
        "--out",
        svg.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", text(&o));
    let text_svg = std::fs::read_to_string(&svg).unwrap();
    assert_eq!(text_svg.matches("<polyline").count(), 2);
    // load against the loader's position
    let o = tribodem(&[
        "plot",
        &rec,
        "/bodies/loader:fy",
        "--x",
        "/bodies/loader:y",
        "--out",
        dir.join("load.svg").to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", text(&o));
    // the same as PNG
    let png = dir.join("load.png");
    let o = tribodem(&[
        "plot",
        &rec,
        "/bodies/loader:fy",
        "--out",
        png.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", text(&o));
    assert_eq!(&std::fs::read(&png).unwrap()[1..4], b"PNG");
    let o = tribodem(&["plot", &rec, "/nothing:here"]);
    let t = text(&o);
    assert_eq!(o.status.code(), Some(2), "{t}");
    assert!(
        t.contains("no channel /nothing") && t.contains("/scalars"),
        "{t}"
    );
    assert!(!t.contains("panicked"));
}

#[test]
fn issue_replay_verify_passes_on_a_breaking_bonded_beam() {
    let (_, rec) = recorded_beam("verify-bonded");
    let o = tribodem(&["replay", &rec, "--verify"]);
    let t = text(&o);
    assert!(o.status.success() && t.contains("bit-identical"), "{t}");
}

#[test]
fn issue_replay_verify_passes_on_every_bundled_scenario() {
    let dir = scratch("verify-bundled");
    // the long ones shortened with --steps (the recording stores it, verify re-runs as many)
    for (name, steps) in [
        ("default", Some("3000")),
        ("chung-ooi-1", None),
        ("chung-ooi-2", None),
        ("chung-ooi-3", None),
        ("chung-ooi-4", None),
        ("settle2d", Some("300")),
        ("tbc-wear-reduced", Some("2000")),
        ("bonded-indentation", Some("2000")),
    ] {
        let out = dir.join(format!("{name}.mcap"));
        let bundled = format!("bundled:{name}");
        let mut args = vec![
            "run",
            bundled.as_str(),
            "--out",
            out.to_str().unwrap(),
            "-q",
        ];
        if let Some(s) = steps {
            args.extend(["--steps", s]);
        }
        let o = tribodem(&args);
        assert!(o.status.success(), "{name}: {}", text(&o));
        let o = tribodem(&["replay", out.to_str().unwrap(), "--verify"]);
        let t = text(&o);
        assert!(
            o.status.success() && t.contains("bit-identical"),
            "{name}: {t}"
        );
    }
}

#[test]
fn issue_run_report_is_an_html_page_with_its_pictures() {
    let (dir, _) = recorded_beam("report");
    let report = dir.join("report");
    let o = tribodem(&[
        "run",
        dir.join("senb.ron").to_str().unwrap(),
        "--out",
        dir.join("again.mcap").to_str().unwrap(),
        "--report",
        report.to_str().unwrap(),
        "-q",
    ]);
    assert!(o.status.success(), "{}", text(&o));
    let html = std::fs::read_to_string(report.join("index.html")).unwrap();
    assert!(html.starts_with("<!doctype html>") && html.contains("</html>"));
    // every picture the page shows is there
    for src in html
        .split("src=\"")
        .skip(1)
        .map(|s| &s[..s.find('"').unwrap()])
    {
        assert!(report.join(src).exists(), "{src} missing");
    }
    for needed in ["energy.svg", "cracks.svg", "frame-last.png"] {
        assert!(html.contains(needed), "{needed}");
    }
}

#[test]
fn issue_replay_from_a_full_state_frame_continues_bit_for_bit() {
    // a breaking bonded beam: bonds, cracks, contact histories, a driven loader
    let (dir, rec) = recorded_beam("restart");
    let out = dir.join("continued.mcap");
    let o = tribodem(&[
        "replay",
        &rec,
        "--from",
        "12000",
        "--out",
        out.to_str().unwrap(),
    ]);
    let t = text(&o);
    assert!(o.status.success(), "{t}");
    assert!(t.contains("restarted at step 10000"), "{t}");
    let common = same_frames_from(std::path::Path::new(&rec), &out, 0);
    assert!(common.len() >= 5 && common[0] == 10000, "{common:?}");
    // before the first full-state frame there is nothing to restart from
    let o = tribodem(&["replay", &rec, "--from", "500"]);
    let t = text(&o);
    assert_eq!(o.status.code(), Some(2), "{t}");
    assert!(
        t.contains("no full-state frame") && t.contains("10000"),
        "{t}"
    );
}
