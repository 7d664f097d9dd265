//! Recordings: readable by an independent reader, deterministic for any thread count,
//! readable after SIGKILL, verifiable by replay.

mod common;
use common::*;
use tribodem_io::{read, ParticleFrame, ReadStatus};

fn frames(path: &std::path::Path) -> Vec<ParticleFrame> {
    read(path)
        .unwrap()
        .topic("/particles")
        .map(|m| ParticleFrame::from_json(&m.data).unwrap())
        .collect()
}

/// The default scenario with --threads 1 and --threads 2 gives identical particle frames.
#[test]
fn determinism_default_scenario_threads_1_and_2() {
    let dir = scratch("determinism");
    let (a, b) = (dir.join("t1.mcap"), dir.join("t2.mcap"));
    for (threads, out) in [("1", &a), ("2", &b)] {
        let o = tribodem(&[
            "run",
            "--steps",
            "6000",
            "--threads",
            threads,
            "--out",
            out.to_str().unwrap(),
            "-q",
        ]);
        assert!(o.status.success(), "{}", text(&o));
    }
    let (fa, fb) = (frames(&a), frames(&b));
    assert!(fa.len() >= 7, "frames at steps 0, 1000, ..., 6000");
    assert_eq!(fa.len(), fb.len());
    for (x, y) in fa.iter().zip(&fb) {
        assert_eq!(x.step, y.step);
        for (ra, rb) in x.rows.iter().zip(&y.rows) {
            for (u, v) in ra.iter().zip(rb) {
                assert_eq!(u.to_bits(), v.to_bits(), "step {}", x.step);
            }
        }
    }
    // the raw messages are byte-identical too
    let (ra, rb) = (read(&a).unwrap(), read(&b).unwrap());
    let ma: Vec<_> = ra.topic("/particles").map(|m| m.data.clone()).collect();
    let mb: Vec<_> = rb.topic("/particles").map(|m| m.data.clone()).collect();
    assert_eq!(ma, mb);
}

/// The README's run command writes a recording that Python's `mcap` reads, with the
/// Foxglove schema on the particle channel (skipped, saying so, without python3 + mcap).
#[test]
fn python_mcap_reads_the_recording_with_foxglove_schema() {
    if !python_mcap() {
        eprintln!("SKIPPED: python3 with the `mcap` package is not installed (pip install mcap)");
        return;
    }
    let dir = scratch("python");
    let out = dir.join("default.mcap");
    let o = tribodem(&[
        "run",
        "--steps",
        "2000",
        "--out",
        out.to_str().unwrap(),
        "-q",
    ]);
    assert!(o.status.success(), "{}", text(&o));
    let summary = python_read(&out).unwrap();
    assert!(
        summary.contains("/particles=foxglove.PointCloud"),
        "{summary}"
    );
    assert!(summary.contains("/scalars=tribodem.Scalars"), "{summary}");
    assert!(
        summary.contains("/bodies/indenter=tribodem.Body"),
        "{summary}"
    );
}

/// A run killed with SIGKILL mid-way leaves its recording in `OUT.partial` (the target is
/// only ever replaced by a finished file), read back to its last complete chunk by
/// `tribodem inspect` and by Python's `mcap`.
#[test]
fn killed_run_is_readable_to_its_last_chunk() {
    let dir = scratch("kill");
    let target = dir.join("killed.mcap");
    std::fs::write(&target, "an older recording").unwrap();
    let out = tribodem_io::atomic::partial_path(&target);
    let mut child = std::process::Command::new(bin())
        .args(["run", "--out", target.to_str().unwrap(), "-q"])
        .spawn()
        .unwrap();
    // wait until a few chunks are on disk, then kill
    let start = std::time::Instant::now();
    while std::fs::metadata(&out).map(|m| m.len()).unwrap_or(0) < 3 << 20 {
        assert!(start.elapsed().as_secs() < 120, "the run wrote too little");
        std::thread::sleep(std::time::Duration::from_millis(50));
    }
    child.kill().unwrap(); // SIGKILL on Unix
    child.wait().unwrap();
    assert_eq!(
        std::fs::read_to_string(&target).unwrap(),
        "an older recording"
    );
    let rec = read(&out).unwrap();
    assert!(
        matches!(rec.status, Some(ReadStatus::Truncated { .. })),
        "{:?}",
        rec.status
    );
    let f: Vec<ParticleFrame> = rec
        .topic("/particles")
        .map(|m| ParticleFrame::from_json(&m.data).unwrap())
        .collect();
    assert!(!f.is_empty());
    let o = tribodem(&["inspect", out.to_str().unwrap()]);
    assert!(o.status.success(), "{}", text(&o));
    assert!(text(&o).contains("truncated"), "{}", text(&o));
    if python_mcap() {
        let summary = python_read(&out).unwrap();
        assert!(
            summary.contains("/particles=foxglove.PointCloud"),
            "{summary}"
        );
    } else {
        eprintln!("SKIPPED the Python half: python3 with `mcap` is not installed");
    }
}

/// `replay --verify` passes on a recording and detects a deliberately altered state.
#[test]
fn replay_verify_passes_and_detects_tampering() {
    let dir = scratch("verify");
    let out = dir.join("co1.mcap");
    let o = tribodem(&[
        "run",
        "bundled:chung-ooi-1",
        "--out",
        out.to_str().unwrap(),
        "-q",
    ]);
    assert!(o.status.success(), "{}", text(&o));
    let o = tribodem(&["replay", out.to_str().unwrap(), "--verify"]);
    assert!(o.status.success(), "{}", text(&o));
    assert!(text(&o).contains("bit-identical"), "{}", text(&o));

    // alter one particle's x at one frame and write a new recording with the same metadata
    let rec = read(&out).unwrap();
    let meta = tribodem_io::RecordingMetadata {
        scenario: rec.metadata["scenario"].clone(),
        scenario_source: rec.metadata["scenario_source"].clone(),
        tool_version: rec.metadata["tool_version"].clone(),
        seed: rec.metadata["seed"].parse().unwrap(),
        extra: [("steps".to_string(), rec.metadata["steps"].clone())].into(),
    };
    let bad = dir.join("tampered.mcap");
    let mut w = tribodem_io::RecordingWriter::create(&bad, &meta, Default::default()).unwrap();
    for (k, m) in rec.topic("/particles").enumerate() {
        let mut f = ParticleFrame::from_json(&m.data).unwrap();
        if k == 300 {
            f.rows[1][1] += 1e-12;
        }
        w.write_frame(&f).unwrap();
    }
    w.finish().unwrap();
    let o = tribodem(&["replay", bad.to_str().unwrap(), "--verify"]);
    assert!(!o.status.success());
    let t = text(&o);
    assert!(
        t.contains("step 300") && t.contains("particle 1") && t.contains("`x`"),
        "{t}"
    );
}

/// `replay --csv` exports every JSON channel.
#[test]
fn replay_exports_csv() {
    let dir = scratch("csv");
    let out = dir.join("co2.mcap");
    assert!(tribodem(&[
        "run",
        "bundled:chung-ooi-2",
        "--out",
        out.to_str().unwrap(),
        "-q"
    ])
    .status
    .success());
    let csv = dir.join("csv");
    let o = tribodem(&[
        "replay",
        out.to_str().unwrap(),
        "--csv",
        csv.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", text(&o));
    let scalars = std::fs::read_to_string(csv.join("scalars.csv")).unwrap();
    assert!(scalars.starts_with("step,time,"), "{}", &scalars[..80]);
    assert_eq!(scalars.lines().count(), 901);
    assert!(csv.join("walls_floor.csv").exists());
}
