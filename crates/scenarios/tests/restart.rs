//! A restart in the library, without the CLI: a recorded run restarted from a full-state
//! frame ends in the same state, bit for bit, as the run itself.

use std::path::Path;
use tribodem_io::{ParticleFrame, Recording};
use tribodem_scenarios::{prepare, restart::restart};

/// The particle frames of a recording, by step.
fn frames(path: &Path) -> Vec<ParticleFrame> {
    let rec = tribodem_io::read(path).unwrap();
    rec.topic("/particles")
        .map(|m| ParticleFrame::from_json(&m.data).unwrap())
        .collect()
}

/// Run `text` for `steps`, recording to `out`.
fn record(text: &str, steps: u64, out: &Path) {
    let (_, mut e) = prepare(text, "default.ron", 2, Some(steps), Some(out), "test").unwrap();
    tribodem_solvers::shared::record_initial_state(&mut e.simulation.world);
    let _ = e.simulation.run(steps, |_| {});
    e.simulation.finish_recording().unwrap();
}

#[test]
fn a_restart_from_a_full_state_frame_ends_bit_identical_to_the_run() {
    let dir = std::env::temp_dir().join(format!("tribodem-restart-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    // the bundled default (a settling bed between walls), with a full state every 500 steps
    let text = tribodem_scenarios::bundled("default").unwrap().replace(
        "recording: (state_interval: 1000)",
        "recording: (state_interval: 250, restart_interval: Some(500))",
    );
    assert!(text.contains("restart_interval: Some(500)"));
    let (original, restarted) = (dir.join("run.mcap"), dir.join("restarted.mcap"));
    record(&text, 1500, &original);
    let rec: Recording = tribodem_io::read(&original).unwrap();
    let r = restart(&rec, 700, &restarted, 1, "test").unwrap();
    assert_eq!(r.from, 500, "the last full state at or before step 700");
    let mut e = r.experiment;
    let _ = e.simulation.run(1500 - r.from, |_| {});
    e.simulation.finish_recording().unwrap();
    let (a, b) = (frames(&original), frames(&restarted));
    let last = |f: &[ParticleFrame]| f.last().map(|f| (f.step, f.rows.clone())).unwrap();
    let bits =
        |rows: Vec<[f64; 13]>| -> Vec<u64> { rows.iter().flatten().map(|x| x.to_bits()).collect() };
    let ((sa, ra), (sb, rb)) = (last(&a), last(&b));
    assert_eq!((sa, sb), (1500, 1500));
    assert_eq!(
        bits(ra),
        bits(rb),
        "the restarted run ends in the run's state"
    );
    // a step before the first full state is refused, saying where the full states are
    let err = restart(&rec, 1_000_000, &dir.join("x.mcap"), 1, "test").err();
    assert!(err.is_some_and(|e| e.to_string().contains("1500 steps")));
    std::fs::remove_dir_all(&dir).ok();
}
