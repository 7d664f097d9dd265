//! A new system added to an experiment's schedule: a measurement (the height of the pile's
//! top and the mean coordination number) written to its own MCAP channel,
//! `/measurements/pile`, every 100 steps, in the `Measure` set of the step timeline.
//!
//! `cargo run --release --example custom_measurement_system`

use bevy_ecs::prelude::*;
use tribodem_core::*;
use tribodem_io::{RecordingMetadata, RecordingWriter};
use tribodem_scenarios::{build, bundled, parse, BuildOptions};

/// The measurement: pile top (m) and contacts per particle, from the components and the ledger.
fn measure_pile(
    clock: Res<SimulationClock>,
    ledger: Res<EnergyLedger>,
    mut recorder: ResMut<Recorder>,
    particles: Query<(&Position, &Radius), Without<RigidBody>>,
) {
    if !clock.step.is_multiple_of(100) {
        return;
    }
    let (mut top, mut n) = (f64::NEG_INFINITY, 0usize);
    for (x, r) in &particles {
        top = top.max(x.0.y + r.0);
        n += 1;
    }
    let coordination = 2.0 * ledger.contacts as f64 / n.max(1) as f64;
    recorder.scalars(
        "/measurements/pile",
        "example.Pile",
        clock.time,
        &[
            ("time", clock.time),
            ("top", top),
            ("coordination", coordination),
        ],
    );
}

/// Run the first `steps` steps of the default scenario with the extra system; returns the
/// path of the recording.
pub fn run(steps: u64, out: &std::path::Path) -> std::path::PathBuf {
    let text = bundled("default").unwrap();
    let scenario = parse(text, "default.ron").unwrap();
    let meta = RecordingMetadata {
        scenario: text.into(),
        tool_version: "example".into(),
        ..Default::default()
    };
    let writer = RecordingWriter::create(out, &meta, Default::default()).unwrap();
    let mut experiment = build(
        &scenario,
        BuildOptions {
            file: "default.ron".into(),
            recorder: Some(Recorder::new(writer, 1000)),
            steps: Some(steps),
            ..Default::default()
        },
    )
    .unwrap();
    let sim = &mut experiment.simulation;
    sim.schedule
        .add_systems(measure_pile.in_set(StepSystems::Measure));
    sim.run(steps, |_| {});
    sim.finish_recording().unwrap();
    out.to_path_buf()
}

fn main() {
    let out = std::env::temp_dir().join("tribodem-measurement-example.mcap");
    run(3000, &out);
    let rec = tribodem_io::read(&out).unwrap();
    println!(
        "{} messages on /measurements/pile in {}",
        rec.topic("/measurements/pile").count(),
        out.display()
    );
}

#[test]
fn a_user_system_writes_its_own_channel() {
    let out = std::env::temp_dir().join(format!("tribodem-measure-{}.mcap", std::process::id()));
    run(2000, &out);
    let rec = tribodem_io::read(&out).unwrap();
    assert_eq!(rec.channels["/measurements/pile"], "example.Pile");
    let msgs: Vec<_> = rec.topic("/measurements/pile").collect();
    assert_eq!(msgs.len(), 20);
    let last: serde_json::Value = serde_json::from_slice(&msgs[19].data).unwrap();
    assert!(last["top"].as_f64().unwrap() > 0.02, "{last}");
    let _ = std::fs::remove_file(out);
}
