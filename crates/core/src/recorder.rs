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
    /// The last scalar message's bytes (its allocation reused by the next).
    buffer: Vec<u8>,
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
            buffer: Vec::new(),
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
        let mut bytes = std::mem::take(&mut self.buffer);
        scalars_json(values, &mut bytes);
        let r = w.write(topic, time, &bytes);
        self.buffer = bytes;
        self.keep(r);
    }

    /// Write a message of a typed channel (`tribodem_io::channels`), its schema named
    /// `schema_name`.
    pub fn typed<T: serde::Serialize>(
        &mut self,
        topic: &str,
        schema_name: &str,
        time: f64,
        message: &T,
    ) {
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
        let r = w.write(
            topic,
            time,
            &serde_json::to_vec(message).unwrap_or_default(),
        );
        self.keep(r);
    }

    /// Write any JSON value on `topic` with a permissive schema named `schema_name`.
    pub fn json(&mut self, topic: &str, schema_name: &str, time: f64, value: &serde_json::Value) {
        self.typed(topic, schema_name, time, value);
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
        let finished = match self.writer.take() {
            Some(mut w) => w.finish().map_err(|e| e.to_string()),
            None => Ok(()),
        };
        // the first failure names the cause (a full disk); later ones only say that the
        // writer failed before
        match (&self.error, finished) {
            (Some(e), _) => Err(e.clone()),
            (None, r) => r,
        }
    }
}

/// Write `values` into `out` as one JSON object, keys in sorted order, a non-finite value as
/// `null`: the bytes `serde_json` writes for the same map, without building one (the scalars
/// of every step went through a map of owned keys: 28 µs a step on the 20,000-disc bench).
fn scalars_json(values: &[(&str, f64)], out: &mut Vec<u8>) {
    out.clear();
    let mut order: Vec<usize> = (0..values.len()).collect();
    order.sort_by_key(|&k| values[k].0);
    // a key given twice keeps its last value, as in a map
    order.dedup_by(|later, earlier| {
        let same = values[*later].0 == values[*earlier].0;
        if same {
            *earlier = (*earlier).max(*later);
        }
        same
    });
    out.push(b'{');
    for (n, &k) in order.iter().enumerate() {
        if n > 0 {
            out.push(b',');
        }
        let (key, value) = values[k];
        // writing into a Vec cannot fail
        let _ = serde_json::to_writer(&mut *out, key);
        out.push(b':');
        let _ = serde_json::to_writer(&mut *out, &value);
    }
    out.push(b'}');
}

#[cfg(test)]
mod tests {
    use super::*;

    /// What the recorder wrote before: a `serde_json` map of the values.
    fn as_map(values: &[(&str, f64)]) -> Vec<u8> {
        let map: serde_json::Map<String, serde_json::Value> = values
            .iter()
            .map(|(k, v)| {
                let json = serde_json::Number::from_f64(*v)
                    .map(serde_json::Value::Number)
                    .unwrap_or(serde_json::Value::Null);
                (k.to_string(), json)
            })
            .collect();
        serde_json::to_vec(&map).unwrap()
    }

    #[test]
    fn scalars_are_the_bytes_of_a_json_map() {
        let cases: [&[(&str, f64)]; 4] = [
            &[],
            &[
                ("time", 1.5e-7),
                ("step", 20_000.0),
                ("kinetic_energy", 3.25e-12),
            ],
            &[
                ("nan", f64::NAN),
                ("inf", f64::NEG_INFINITY),
                ("zero", -0.0),
                ("a\"b", 1.0),
            ],
            &[("x", 1.0), ("y", 2.0), ("x", 3.0)],
        ];
        let mut out = Vec::new();
        for values in cases {
            scalars_json(values, &mut out);
            assert_eq!(
                String::from_utf8_lossy(&out),
                String::from_utf8_lossy(&as_map(values))
            );
        }
    }
}
