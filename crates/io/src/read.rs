//! Reading recordings, complete or truncated.

use crate::IoError;
use std::collections::BTreeMap;
use std::path::Path;

/// One message of a recording.
#[derive(Clone, Debug, PartialEq)]
pub struct RecordedMessage {
    /// Channel topic.
    pub topic: String,
    /// Log time (ns of simulated time).
    pub log_time: u64,
    /// Payload (JSON).
    pub data: Vec<u8>,
}

/// How far a file could be read.
#[derive(Clone, Debug, PartialEq)]
pub enum ReadStatus {
    /// The whole file, footer included.
    Complete,
    /// The file ends early or is damaged: everything up to the last complete chunk was read.
    Truncated {
        /// Complete chunks read.
        chunks: usize,
        /// Bytes of the file that were used.
        bytes_read: u64,
        /// File size.
        file_size: u64,
        /// What stopped the reader.
        reason: String,
    },
}

/// A recording read into memory.
#[derive(Clone, Debug, Default)]
pub struct Recording {
    /// The `tribodem` metadata record (scenario, tool_version, seed, ...).
    pub metadata: BTreeMap<String, String>,
    /// Topic → schema name.
    pub channels: BTreeMap<String, String>,
    /// Messages in file order.
    pub messages: Vec<RecordedMessage>,
    /// Completeness.
    pub status: Option<ReadStatus>,
}

impl Recording {
    /// Messages of one topic.
    pub fn topic<'a>(&'a self, topic: &'a str) -> impl Iterator<Item = &'a RecordedMessage> + 'a {
        self.messages.iter().filter(move |m| m.topic == topic)
    }

    /// Whether the file was read to its footer.
    pub fn is_complete(&self) -> bool {
        matches!(self.status, Some(ReadStatus::Complete))
    }

    /// Message count per topic.
    pub fn counts(&self) -> BTreeMap<String, usize> {
        let mut c = BTreeMap::new();
        for m in &self.messages {
            *c.entry(m.topic.clone()).or_insert(0) += 1;
        }
        c
    }
}

/// Read a recording. A truncated or corrupt file is read up to its last complete chunk and
/// reported as [`ReadStatus::Truncated`]; only an unreadable file or a non-MCAP file is an error.
pub fn read(path: &Path) -> Result<Recording, IoError> {
    let p = path.display().to_string();
    let bytes = std::fs::read(path).map_err(|source| IoError::File {
        path: p.clone(),
        source,
    })?;
    read_bytes(&bytes).map_err(|message| IoError::Mcap { path: p, message })
}

struct Channels {
    schemas: BTreeMap<u16, String>,
    channels: BTreeMap<u16, (String, u16)>,
}

impl Channels {
    fn take(
        &mut self,
        record: &mcap::records::Record,
        out: &mut Recording,
    ) -> Option<(u16, u64, Vec<u8>)> {
        use mcap::records::Record;
        match record {
            Record::Schema { header, .. } => {
                self.schemas.insert(header.id, header.name.clone());
            }
            Record::Channel(c) => {
                self.channels.insert(c.id, (c.topic.clone(), c.schema_id));
                let schema = self.schemas.get(&c.schema_id).cloned().unwrap_or_default();
                out.channels.insert(c.topic.clone(), schema);
            }
            Record::Message { header, data } => {
                return Some((header.channel_id, header.log_time, data.to_vec()));
            }
            Record::Metadata(m) if m.name == "tribodem" => {
                out.metadata = m.metadata.clone();
            }
            _ => {}
        }
        None
    }

    fn message(&self, (id, log_time, data): (u16, u64, Vec<u8>)) -> RecordedMessage {
        let topic = self
            .channels
            .get(&id)
            .map(|(t, _)| t.clone())
            .unwrap_or_else(|| format!("<channel {id}>"));
        RecordedMessage {
            topic,
            log_time,
            data,
        }
    }
}

/// Read from memory (see [`read`]).
pub fn read_bytes(bytes: &[u8]) -> Result<Recording, String> {
    if bytes.len() < 8 || &bytes[..8] != mcap::MAGIC {
        return Err("not an MCAP file (bad magic bytes)".into());
    }
    let mut out = Recording::default();
    let mut channels = Channels {
        schemas: BTreeMap::new(),
        channels: BTreeMap::new(),
    };
    let reader = mcap::read::LinearReader::new_with_options(
        bytes,
        mcap::read::Options::IgnoreEndMagic.into(),
    )
    .map_err(|e| e.to_string())?;
    let mut chunks = 0usize;
    let mut saw_footer = false;
    let mut failure: Option<String> = None;
    for record in reader {
        let record = match record {
            Ok(r) => r,
            Err(e) => {
                failure = Some(e.to_string());
                break;
            }
        };
        match &record {
            mcap::records::Record::Chunk { header, data } => {
                match read_chunk(header.clone(), data, &mut channels, &mut out) {
                    Ok(messages) => {
                        out.messages.extend(messages);
                        chunks += 1;
                    }
                    Err(e) => {
                        failure = Some(format!("chunk {} is damaged: {e}", chunks + 1));
                        break;
                    }
                }
            }
            mcap::records::Record::Footer(_) => saw_footer = true,
            other => {
                if let Some(m) = channels.take(other, &mut out) {
                    out.messages.push(channels.message(m));
                }
            }
        }
    }
    out.status = Some(if saw_footer && failure.is_none() {
        ReadStatus::Complete
    } else {
        ReadStatus::Truncated {
            chunks,
            bytes_read: bytes.len() as u64,
            file_size: bytes.len() as u64,
            reason: failure.unwrap_or_else(|| "the file ends before its footer".into()),
        }
    });
    Ok(out)
}

/// All messages of a chunk, or an error if any record of it is incomplete.
fn read_chunk(
    header: mcap::records::ChunkHeader,
    data: &[u8],
    channels: &mut Channels,
    out: &mut Recording,
) -> Result<Vec<RecordedMessage>, String> {
    let reader = mcap::read::ChunkReader::new(header, data).map_err(|e| e.to_string())?;
    let mut pending = Vec::new();
    for record in reader {
        let record = record.map_err(|e| e.to_string())?;
        if let Some(m) = channels.take(&record, out) {
            pending.push(m);
        }
    }
    Ok(pending.into_iter().map(|m| channels.message(m)).collect())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{ParticleFrame, RecordingMetadata, RecordingWriter, WriterOptions};

    fn write_sample(path: &Path, frames: usize) {
        let meta = RecordingMetadata {
            scenario: "Scenario()".into(),
            tool_version: "test".into(),
            seed: 3,
            ..Default::default()
        };
        let mut w = RecordingWriter::create(
            path,
            &meta,
            WriterOptions {
                chunk_size: 4096,
                compress: true,
            },
        )
        .unwrap();
        for s in 0..frames {
            let frame = ParticleFrame {
                step: s as u64,
                time: s as f64 * 1e-6,
                rows: vec![[s as f64; 13]; 20],
            };
            w.write_frame(&frame).unwrap();
        }
        w.finish().unwrap();
    }

    #[test]
    fn complete_file_reads_whole() {
        let dir = std::env::temp_dir().join(format!("tribodem-io-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let path = dir.join("complete.mcap");
        write_sample(&path, 50);
        let rec = read(&path).unwrap();
        assert!(rec.is_complete());
        assert_eq!(rec.topic("/particles").count(), 50);
        assert_eq!(rec.metadata["seed"], "3");
        assert_eq!(rec.channels["/particles"], "foxglove.PointCloud");
    }

    #[test]
    fn truncated_file_reads_to_last_complete_chunk() {
        let dir = std::env::temp_dir().join(format!("tribodem-io-t-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let path = dir.join("full.mcap");
        write_sample(&path, 200);
        let bytes = std::fs::read(&path).unwrap();
        for cut in [bytes.len() / 3, bytes.len() / 2, bytes.len() - 40] {
            let rec = read_bytes(&bytes[..cut]).unwrap();
            let Some(ReadStatus::Truncated { chunks, .. }) = rec.status else {
                panic!("cut at {cut} should be truncated")
            };
            let n = rec.topic("/particles").count();
            assert!(
                n > 0 && n <= 200,
                "cut {cut}: {n} messages in {chunks} chunks"
            );
            // every message read is intact and in order
            for (k, m) in rec.topic("/particles").enumerate() {
                let f = ParticleFrame::from_json(&m.data).unwrap();
                assert_eq!(f.step, k as u64);
            }
        }
        assert!(read_bytes(b"not an mcap file").is_err());
    }
}
