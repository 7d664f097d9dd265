//! A scenario text made ready to run: parsed, built, and recording to a file when asked, with
//! the scenario embedded in the recording so that replay and restart run what was run.

use crate::{build, parse, BuildOptions, Experiment, Scenario, ScenarioError};
use std::path::Path;
use tribodem_core::Recorder;
use tribodem_io::{RecordingMetadata, RecordingWriter, WriterOptions};

/// Parse and build the scenario `text` (`source` names it in messages and in the
/// recording), recording to `out` when given; `steps` overrides the stages' total,
/// `tool_version` goes into the recording's metadata.
pub fn prepare(
    text: &str,
    source: &str,
    threads: usize,
    steps: Option<u64>,
    out: Option<&Path>,
    tool_version: &str,
) -> Result<(Scenario, Experiment), ScenarioError> {
    let scenario = parse(text, source)?;
    let recorder = match out {
        Some(path) => Some(recorder(
            text,
            source,
            &scenario,
            steps,
            path,
            tool_version,
        )?),
        None => None,
    };
    let experiment = build(
        &scenario,
        BuildOptions {
            file: source.to_owned(),
            threads,
            recorder,
            steps,
            ..Default::default()
        },
    )?;
    tribodem_core::placement::release_free_memory();
    Ok((scenario, experiment))
}

/// A recorder writing to `path`, with the scenario in the metadata and its state and
/// restart intervals (a restart every ten frames unless the scenario says otherwise).
fn recorder(
    text: &str,
    source: &str,
    scenario: &Scenario,
    steps: Option<u64>,
    path: &Path,
    tool_version: &str,
) -> Result<Recorder, ScenarioError> {
    let meta = RecordingMetadata {
        scenario: text.to_owned(),
        scenario_source: source.to_owned(),
        tool_version: tool_version.to_owned(),
        seed: scenario.seed,
        extra: [(
            "steps".to_string(),
            steps.map_or("scenario".into(), |s| s.to_string()),
        )]
        .into(),
    };
    let writer = RecordingWriter::create(path, &meta, WriterOptions::default())
        .map_err(|e| ScenarioError::recording(e.to_string()))?;
    let mut r = Recorder::new(writer, scenario.recording.state_interval);
    let interval = scenario.recording.state_interval.max(1);
    r.restart_interval = scenario
        .recording
        .restart_interval
        .unwrap_or(10 * interval)
        .max(interval);
    Ok(r)
}
