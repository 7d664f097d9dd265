//! The MCAP writer.

use crate::frame::{log_time_ns, ParticleFrame, POINT_CLOUD_SCHEMA};
use crate::IoError;
use std::collections::BTreeMap;
use std::fs::File;
use std::path::Path;

/// What makes a recording self-describing (stored as the MCAP metadata record `tribodem`).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct RecordingMetadata {
    /// Full text of the scenario file that was run.
    pub scenario: String,
    /// Where the scenario came from (path or `bundled:NAME`).
    pub scenario_source: String,
    /// Version of tribodem that wrote the file.
    pub tool_version: String,
    /// Random seed of the scenario.
    pub seed: u64,
    /// Anything else (thread count, steps override, ...).
    pub extra: BTreeMap<String, String>,
}

/// Writer settings.
#[derive(Clone, Copy, Debug)]
pub struct WriterOptions {
    /// Uncompressed chunk size (bytes) at which a chunk is finished and written out.
    pub chunk_size: u64,
    /// Compress chunks with zstd.
    pub compress: bool,
}

impl Default for WriterOptions {
    fn default() -> Self {
        Self {
            chunk_size: 1 << 20,
            compress: true,
        }
    }
}

/// Writes a tribodem recording.
///
/// The file is written as `NAME.partial` beside its target (`atomic::partial_path`) and
/// renamed onto the target when finished, so an existing recording is replaced only by a
/// finished one; a process killed outright leaves its chunks readable in `NAME.partial`.
/// A writer dropped unfinished is finished then if it holds a message, and removed if it
/// holds none (a refused run leaves no file and touches none).
pub struct RecordingWriter {
    path: String,
    target: std::path::PathBuf,
    partial: std::path::PathBuf,
    wrote_message: bool,
    inner: Option<mcap::Writer<File>>,
    channels: BTreeMap<String, u16>,
    sequence: u32,
}

fn mcap_err(path: &str, e: impl std::fmt::Display) -> IoError {
    IoError::Mcap {
        path: path.to_owned(),
        message: e.to_string(),
    }
}

/// An MCAP error's message with its causes: the crate's I/O error says only "I/O error
/// from writing", its source says "No space left on device".
fn with_causes(e: &mcap::McapError) -> String {
    let mut message = e.to_string();
    let mut cause = std::error::Error::source(e);
    while let Some(c) = cause {
        message.push_str(": ");
        message.push_str(&c.to_string());
        cause = c.source();
    }
    message
}

fn mcap_chain(path: &str, e: &mcap::McapError) -> IoError {
    mcap_err(path, with_causes(e))
}

impl RecordingWriter {
    /// Create the file and write its header and metadata.
    pub fn create(
        path: &Path,
        metadata: &RecordingMetadata,
        options: WriterOptions,
    ) -> Result<Self, IoError> {
        let p = path.display().to_string();
        let partial = crate::atomic::partial_path(path);
        let file = File::create(&partial).map_err(|cause| IoError::File {
            path: partial.display().to_string(),
            cause,
        })?;
        let compression = options.compress.then_some(mcap::Compression::Zstd);
        let mut inner = mcap::WriteOptions::new()
            .compression(compression)
            .compression_threads(0)
            // zstd's fastest level: on the 20,000-disc bench the recording took 0.80 s of the run
            // at the default level (3) and 0.52 s at level 1, and the file came out smaller
            // (19.9 MB against 20.4 MB: the frames are base64 text)
            .compression_level(1)
            .chunk_size(Some(options.chunk_size))
            .profile("")
            .library(format!("tribodem {}", metadata.tool_version))
            .create(file)
            .map_err(|e| mcap_chain(&p, &e))?;
        let mut record = BTreeMap::new();
        record.insert("scenario".into(), metadata.scenario.clone());
        record.insert("scenario_source".into(), metadata.scenario_source.clone());
        record.insert("tool_version".into(), metadata.tool_version.clone());
        record.insert("seed".into(), metadata.seed.to_string());
        for (k, v) in &metadata.extra {
            record.insert(k.clone(), v.clone());
        }
        inner
            .write_metadata(&mcap::records::Metadata {
                name: "tribodem".into(),
                metadata: record,
            })
            .map_err(|e| mcap_chain(&p, &e))?;
        let mut writer = Self {
            path: p,
            target: path.to_path_buf(),
            partial,
            wrote_message: false,
            inner: Some(inner),
            channels: BTreeMap::new(),
            sequence: 0,
        };
        writer.add_channel("/particles", "foxglove.PointCloud", POINT_CLOUD_SCHEMA)?;
        Ok(writer)
    }

    /// Add a JSON channel with a JSON Schema (`schema_name` names the schema, e.g.
    /// `tribodem.Scalars`). Adding an existing topic again is a no-op.
    pub fn add_channel(
        &mut self,
        topic: &str,
        schema_name: &str,
        json_schema: &str,
    ) -> Result<(), IoError> {
        if self.channels.contains_key(topic) {
            return Ok(());
        }
        let inner = self.inner.as_mut().ok_or_else(|| finished(&self.path))?;
        let schema = inner
            .add_schema(schema_name, "jsonschema", json_schema.as_bytes())
            .map_err(|e| mcap_chain(&self.path, &e))?;
        let id = inner
            .add_channel(schema, topic, "json", &BTreeMap::new())
            .map_err(|e| mcap_chain(&self.path, &e))?;
        self.channels.insert(topic.to_owned(), id);
        Ok(())
    }

    /// Whether a channel exists.
    pub fn has_channel(&self, topic: &str) -> bool {
        self.channels.contains_key(topic)
    }

    /// Write one message (already JSON-encoded) at simulated time `time` (s).
    pub fn write(&mut self, topic: &str, time: f64, data: &[u8]) -> Result<(), IoError> {
        let id = *self.channels.get(topic).ok_or_else(|| {
            IoError::Format(format!("{}: channel {topic} was never added", self.path))
        })?;
        let inner = self.inner.as_mut().ok_or_else(|| finished(&self.path))?;
        let t = log_time_ns(time);
        inner
            .write_to_known_channel(
                &mcap::records::MessageHeader {
                    channel_id: id,
                    sequence: self.sequence,
                    log_time: t,
                    publish_time: t,
                },
                data,
            )
            .map_err(|e| mcap_chain(&self.path, &e))?;
        self.sequence = self.sequence.wrapping_add(1);
        self.wrote_message = true;
        Ok(())
    }

    /// Write a particle frame on `/particles`.
    pub fn write_frame(&mut self, frame: &ParticleFrame) -> Result<(), IoError> {
        self.write("/particles", frame.time, &frame.to_json())
    }

    /// Finish the current chunk and push it to the file.
    pub fn flush(&mut self) -> Result<(), IoError> {
        let inner = self.inner.as_mut().ok_or_else(|| finished(&self.path))?;
        inner.flush().map_err(|e| mcap_chain(&self.path, &e))
    }

    /// Write the summary and footer and move the file onto its target. Further writes fail.
    pub fn finish(&mut self) -> Result<(), IoError> {
        if let Some(mut inner) = self.inner.take() {
            inner.finish().map_err(|e| {
                mcap_err(
                    &self.path,
                    format!(
                        "{}; what was written stays in {} (read to its last complete chunk)",
                        with_causes(&e),
                        self.partial.display()
                    ),
                )
            })?;
            drop(inner);
            std::fs::rename(&self.partial, &self.target).map_err(|cause| IoError::File {
                path: self.path.clone(),
                cause,
            })?;
        }
        Ok(())
    }

    /// Drop the recording: its temporary file is removed and the target is not touched.
    pub fn discard(&mut self) {
        if let Some(inner) = self.inner.take() {
            drop(inner);
            let _ = std::fs::remove_file(&self.partial);
        }
    }

    /// Path of the file.
    pub fn path(&self) -> &str {
        &self.path
    }
}

fn finished(path: &str) -> IoError {
    IoError::Format(format!("{path}: recording already finished"))
}

impl Drop for RecordingWriter {
    fn drop(&mut self) {
        // A writer dropped on an error path still leaves a complete file, if it holds data.
        if self.wrote_message {
            let _ = self.finish();
        } else {
            self.discard();
        }
    }
}
