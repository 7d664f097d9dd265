//! The recorder resource: the MCAP writer and what to record when.

use bevy_ecs::prelude::*;
use std::collections::BTreeMap;
use tribodem_io::{IoError, ParticleFrame, RecordingWriter};

/// Writes the recording; systems in `StepSystems::Measure` may add their own channels.
#[derive(Resource, Default)]
pub struct Recorder {
    /// The writer; `None` when the run is not recorded.
    pub writer: Option<RecordingWriter>,
    /// Write a particle frame every this many steps (and at the first and last step).
    pub state_interval: u64,
    /// First write error, if any (the run then stops with it).
    pub error: Option<String>,
    /// Steps at which a particle frame was written.
    pub frames_written: u64,
    /// Write the full state a run restarts from (`/state`) every this many steps (0 = only
    /// at the last step).
    pub restart_interval: u64,
}

impl Recorder {
    /// A recorder around a writer.
    pub fn new(writer: RecordingWriter, state_interval: u64) -> Self {
        Self {
            writer: Some(writer),
            state_interval: state_interval.max(1),
            error: None,
            frames_written: 0,
            restart_interval: 0,
        }
    }

    fn keep(&mut self, result: Result<(), IoError>) {
        if let Err(e) = result {
            if self.error.is_none() {
                self.error = Some(e.to_string());
            }
        }
    }

    /// Write a flat record of named numbers on `topic` (channel and schema made on first use).
    pub fn scalars(&mut self, topic: &str, schema_name: &str, time: f64, values: &[(&str, f64)]) {
        let Some(w) = self.writer.as_mut() else {
            return;
        };
        if !w.has_channel(topic) {
            let props: BTreeMap<&str, serde_json::Value> = values
                .iter()
                .map(|(k, _)| (*k, serde_json::json!({"type": "number"})))
                .collect();
            let schema =
                serde_json::json!({"title": schema_name, "type": "object", "properties": props});
            let r = w.add_channel(topic, schema_name, &schema.to_string());
            self.keep(r);
        }
        let Some(w) = self.writer.as_mut() else {
            return;
        };
        let map: serde_json::Map<String, serde_json::Value> = values
            .iter()
            .map(|(k, v)| {
                let json = serde_json::Number::from_f64(*v)
                    .map(serde_json::Value::Number)
                    .unwrap_or(serde_json::Value::Null);
                (k.to_string(), json)
            })
            .collect();
        let bytes = serde_json::to_vec(&map).unwrap_or_default();
        let r = w.write(topic, time, &bytes);
        self.keep(r);
    }

    /// Write any JSON value on `topic` with a permissive schema named `schema_name`.
    pub fn json(&mut self, topic: &str, schema_name: &str, time: f64, value: &serde_json::Value) {
        let Some(w) = self.writer.as_mut() else {
            return;
        };
        if !w.has_channel(topic) {
            let schema = serde_json::json!({"title": schema_name, "type": "object"});
            let r = w.add_channel(topic, schema_name, &schema.to_string());
            self.keep(r);
        }
        let Some(w) = self.writer.as_mut() else {
            return;
        };
        let r = w.write(topic, time, &serde_json::to_vec(value).unwrap_or_default());
        self.keep(r);
    }

    /// Write a particle frame.
    pub fn frame(&mut self, frame: &ParticleFrame) {
        let Some(w) = self.writer.as_mut() else {
            return;
        };
        let r = w.write_frame(frame);
        self.keep(r);
        self.frames_written += 1;
    }

    /// Finish the current chunk (so a kill loses nothing before this point).
    pub fn flush(&mut self) {
        if let Some(w) = self.writer.as_mut() {
            let r = w.flush();
            self.keep(r);
        }
    }

    /// Write the summary and close the file.
    pub fn finish(&mut self) -> Result<(), String> {
        if let Some(mut w) = self.writer.take() {
            w.finish().map_err(|e| e.to_string())?;
        }
        match &self.error {
            Some(e) => Err(e.clone()),
            None => Ok(()),
        }
    }
}
