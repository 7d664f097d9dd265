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

/// A stretch of a recording that could not be read and was skipped.
#[derive(Clone, Debug, PartialEq)]
pub struct Skipped {
    /// Byte offset where the damage was found.
    pub offset: u64,
    /// Bytes skipped until the next valid chunk (or the end of the file).
    pub length: u64,
    /// What was wrong there.
    pub reason: String,
}

/// How far a file could be read.
#[derive(Clone, Debug, PartialEq)]
pub enum ReadStatus {
    /// The whole file, footer included, with nothing skipped.
    Complete,
    /// The file ends early or is damaged: every chunk that passed its checks was read, and
    /// the damaged stretches were skipped (`skipped`).
    Truncated {
        /// Complete chunks read.
        chunks: usize,
        /// Bytes of the file up to the end of the last record read.
        bytes_read: u64,
        /// File size.
        file_size: u64,
        /// What stopped the reader, or the first damage found.
        reason: String,
        /// Damaged stretches that were skipped, in file order.
        skipped: Vec<Skipped>,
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

    /// Whether the file was read to its footer with nothing skipped.
    pub fn is_complete(&self) -> bool {
        matches!(self.status, Some(ReadStatus::Complete))
    }

    /// The damaged stretches that were skipped (empty for an intact file).
    pub fn skipped(&self) -> &[Skipped] {
        match &self.status {
            Some(ReadStatus::Truncated { skipped, .. }) => skipped,
            _ => &[],
        }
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

/// Read a recording. A truncated or corrupt file is read chunk by chunk: every chunk whose
/// CRC and records check out is kept, damaged stretches are skipped (the reader finds the
/// next valid chunk) and reported in [`ReadStatus::Truncated`]; only an unreadable file or a
/// non-MCAP file is an error. No allocation is sized by a length read from the file before
/// that length has been checked against the file's size.
pub fn read(path: &Path) -> Result<Recording, IoError> {
    let p = path.display().to_string();
    let bytes = std::fs::read(path).map_err(|cause| IoError::File {
        path: p.clone(),
        cause,
    })?;
    read_bytes(&bytes).map_err(|message| IoError::Mcap { path: p, message })
}

/// MCAP opcodes this reader interprets (MCAP specification, "Records").
mod op {
    pub const HEADER: u8 = 0x01;
    pub const FOOTER: u8 = 0x02;
    pub const SCHEMA: u8 = 0x03;
    pub const CHANNEL: u8 = 0x04;
    pub const MESSAGE: u8 = 0x05;
    pub const CHUNK: u8 = 0x06;
    pub const MESSAGE_INDEX: u8 = 0x07;
    pub const CHUNK_INDEX: u8 = 0x08;
    pub const ATTACHMENT: u8 = 0x09;
    pub const ATTACHMENT_INDEX: u8 = 0x0A;
    pub const STATISTICS: u8 = 0x0B;
    pub const METADATA: u8 = 0x0C;
    pub const METADATA_INDEX: u8 = 0x0D;
    pub const SUMMARY_OFFSET: u8 = 0x0E;
    pub const DATA_END: u8 = 0x0F;
}

/// Largest uncompressed chunk accepted (bytes): far above any chunk the writer makes (a
/// chunk holds one frame at least, 1.4 kB per particle), far below an absurd length.
const MAX_CHUNK_BYTES: u64 = 1 << 34;

/// Bounds-checked little-endian cursor over one record's body.
struct Cursor<'a> {
    bytes: &'a [u8],
    at: usize,
}

impl<'a> Cursor<'a> {
    fn new(bytes: &'a [u8]) -> Self {
        Self { bytes, at: 0 }
    }

    fn take(&mut self, n: u64) -> Result<&'a [u8], String> {
        let left = (self.bytes.len() - self.at) as u64;
        if n > left {
            return Err(format!(
                "a field of {n} bytes overruns its record ({left} left)"
            ));
        }
        let s = &self.bytes[self.at..self.at + n as usize];
        self.at += n as usize;
        Ok(s)
    }

    fn u16(&mut self) -> Result<u16, String> {
        Ok(u16::from_le_bytes(
            self.take(2)?.try_into().expect("2 bytes"),
        ))
    }

    fn u32(&mut self) -> Result<u32, String> {
        Ok(u32::from_le_bytes(
            self.take(4)?.try_into().expect("4 bytes"),
        ))
    }

    fn u64(&mut self) -> Result<u64, String> {
        Ok(u64::from_le_bytes(
            self.take(8)?.try_into().expect("8 bytes"),
        ))
    }

    fn string(&mut self) -> Result<String, String> {
        let n = self.u32()?;
        String::from_utf8(self.take(n.into())?.to_vec()).map_err(|_| "a string is not UTF-8".into())
    }

    fn map(&mut self) -> Result<BTreeMap<String, String>, String> {
        let n = self.u32()?;
        let mut inner = Cursor::new(self.take(n.into())?);
        let mut out = BTreeMap::new();
        while inner.at < inner.bytes.len() {
            let k = inner.string()?;
            out.insert(k, inner.string()?);
        }
        Ok(out)
    }

    fn rest(&mut self) -> &'a [u8] {
        let s = &self.bytes[self.at..];
        self.at = self.bytes.len();
        s
    }
}

/// One record: its opcode and body, and the offset just past it.
fn record_at(bytes: &[u8], at: usize) -> Result<(u8, &[u8], usize), String> {
    let head = bytes
        .get(at..at + 9)
        .ok_or("the file ends inside a record header")?;
    let len = u64::from_le_bytes(head[1..9].try_into().expect("8 bytes"));
    let left = (bytes.len() - at - 9) as u64;
    if len == u64::MAX {
        // the writer puts this placeholder in and the length once the record is complete
        return Err(format!(
            "a record (opcode {:#04x}) whose writing never finished ({left} bytes of it remain)",
            head[0]
        ));
    }
    if len > left {
        return Err(format!(
            "a record (opcode {:#04x}) claims {len} bytes, but only {left} remain",
            head[0]
        ));
    }
    let end = at + 9 + len as usize;
    Ok((head[0], &bytes[at + 9..end], end))
}

/// Walk the fields of a record this reader does not use, so that a record whose opcode or
/// length was damaged is caught (a flipped bit can turn a chunk's opcode into another one).
/// Opcodes outside the MCAP specification's 0x01–0x0F are damage in a tribodem recording.
fn check_structure(opcode: u8, c: &mut Cursor) -> Result<(), String> {
    let pairs = |c: &mut Cursor, width: u32| -> Result<(), String> {
        let n = c.u32()?;
        if n % width != 0 {
            return Err("an array's length is not a whole number of entries".into());
        }
        c.take(n.into()).map(|_| ())
    };
    match opcode {
        op::HEADER => {
            c.string()?;
            c.string()?;
        }
        op::FOOTER => {
            c.take(20)?;
        }
        op::MESSAGE_INDEX => {
            c.u16()?;
            pairs(c, 16)?;
        }
        op::CHUNK_INDEX => {
            c.take(32)?;
            pairs(c, 10)?;
            c.u64()?;
            c.string()?;
            c.take(16)?;
        }
        op::ATTACHMENT => {
            c.take(16)?;
            c.string()?;
            c.string()?;
            let n = c.u64()?;
            c.take(n)?;
            c.u32()?;
        }
        op::ATTACHMENT_INDEX => {
            c.take(40)?;
            c.string()?;
            c.string()?;
        }
        op::STATISTICS => {
            c.take(8 + 2 + 4 * 4 + 16)?;
            pairs(c, 10)?;
        }
        op::METADATA_INDEX => {
            c.take(16)?;
            c.string()?;
        }
        op::SUMMARY_OFFSET => {
            c.take(17)?;
        }
        op::DATA_END => {
            c.u32()?;
        }
        other => return Err(format!("unknown opcode {other:#04x}")),
    }
    Ok(())
}

/// What the reader accumulates: channel definitions (from anywhere in the file, the summary
/// included) and messages by channel id, resolved to topics at the end.
#[derive(Default)]
struct Collected {
    schemas: BTreeMap<u16, String>,
    channels: BTreeMap<u16, (String, u16)>,
    messages: Vec<(u16, u64, Vec<u8>)>,
    metadata: Option<BTreeMap<String, String>>,
}

impl Collected {
    /// Interpret one record outside or inside a chunk; a chunk is not expected here.
    fn record(&mut self, opcode: u8, body: &[u8]) -> Result<(), String> {
        let mut c = Cursor::new(body);
        match opcode {
            op::SCHEMA => {
                let id = c.u16()?;
                let name = c.string()?;
                let _encoding = c.string()?;
                let n = c.u32()?;
                c.take(n.into())?;
                self.schemas.insert(id, name);
            }
            op::CHANNEL => {
                let id = c.u16()?;
                let schema = c.u16()?;
                let topic = c.string()?;
                let _encoding = c.string()?;
                let _metadata = c.map()?;
                self.channels.insert(id, (topic, schema));
            }
            op::MESSAGE => {
                let channel = c.u16()?;
                let _sequence = c.u32()?;
                let log_time = c.u64()?;
                let _publish_time = c.u64()?;
                self.messages.push((channel, log_time, c.rest().to_vec()));
            }
            op::METADATA => {
                let name = c.string()?;
                let map = c.map()?;
                if name == "tribodem" {
                    self.metadata = Some(map);
                }
            }
            _ => check_structure(opcode, &mut c)?,
        }
        if c.at != body.len() {
            return Err(format!(
                "{} byte(s) left over after the record's fields",
                body.len() - c.at
            ));
        }
        Ok(())
    }

    /// Interpret every record of a chunk, all or nothing.
    fn chunk(&mut self, records: &[u8]) -> Result<(), String> {
        let mut staged = Collected::default();
        let mut at = 0;
        while at < records.len() {
            let (opcode, body, end) = record_at(records, at)?;
            staged.record(opcode, body)?;
            at = end;
        }
        self.schemas.append(&mut staged.schemas);
        self.channels.append(&mut staged.channels);
        self.messages.append(&mut staged.messages);
        if staged.metadata.is_some() {
            self.metadata = staged.metadata;
        }
        Ok(())
    }

    fn into_recording(self, status: ReadStatus) -> Recording {
        let mut out = Recording {
            metadata: self.metadata.unwrap_or_default(),
            status: Some(status),
            ..Default::default()
        };
        for (topic, schema) in self.channels.values() {
            let name = self.schemas.get(schema).cloned().unwrap_or_default();
            out.channels.insert(topic.clone(), name);
        }
        out.messages = self
            .messages
            .into_iter()
            .map(|(id, log_time, data)| RecordedMessage {
                topic: self
                    .channels
                    .get(&id)
                    .map(|(t, _)| t.clone())
                    .unwrap_or_else(|| format!("<channel {id}>")),
                log_time,
                data,
            })
            .collect();
        out
    }
}

/// The records of a chunk body, decompressed and checked against its CRC.
fn chunk_records(body: &[u8]) -> Result<std::borrow::Cow<'_, [u8]>, String> {
    let mut c = Cursor::new(body);
    let _start = c.u64()?;
    let _end = c.u64()?;
    let size = c.u64()?;
    let crc = c.u32()?;
    let compression = c.string()?;
    let n = c.u64()?;
    let data = c.take(n)?;
    if c.at != body.len() {
        return Err("the chunk's length disagrees with its records' length".into());
    }
    if size > MAX_CHUNK_BYTES {
        return Err(format!("the chunk claims {size} uncompressed bytes"));
    }
    let records: std::borrow::Cow<'_, [u8]> = match compression.as_str() {
        "" => data.into(),
        "zstd" => {
            use std::io::Read;
            let mut out = Vec::with_capacity(size.min(8 * n + 4096) as usize);
            zstd::stream::read::Decoder::new(data)
                .map_err(|e| format!("zstd: {e}"))?
                .take(size + 1)
                .read_to_end(&mut out)
                .map_err(|e| format!("zstd: {e}"))?;
            out.into()
        }
        other => return Err(format!("unsupported chunk compression `{other}`")),
    };
    if records.len() as u64 != size {
        return Err(format!(
            "the chunk holds {} bytes, its header says {size}",
            records.len()
        ));
    }
    if crc != 0 && crc32fast::hash(&records) != crc {
        return Err("the chunk's CRC does not match its contents".into());
    }
    Ok(records)
}

/// Read one chunk record at `at` if it is a valid chunk (used to resynchronise).
fn valid_chunk_at(bytes: &[u8], at: usize, into: &mut Collected) -> Option<usize> {
    if bytes[at] != op::CHUNK {
        return None;
    }
    let (_, body, end) = record_at(bytes, at).ok()?;
    let records = chunk_records(body).ok()?;
    into.chunk(&records).ok()?;
    Some(end)
}

/// Channel definitions from the summary section, found through the footer at the end of
/// the file, for a file whose data section was damaged (the chunk that first defined a
/// channel may be lost while later chunks still use it).
fn summary_from_footer(bytes: &[u8], into: &mut Collected) {
    const FOOTER_RECORD: usize = 1 + 8 + 8 + 8 + 4;
    let Some(footer_at) = bytes.len().checked_sub(8 + FOOTER_RECORD) else {
        return;
    };
    if &bytes[bytes.len() - 8..] != mcap::MAGIC || bytes[footer_at] != op::FOOTER {
        return;
    }
    let Ok((_, body, _)) = record_at(bytes, footer_at) else {
        return;
    };
    let Ok(start) = Cursor::new(body).u64() else {
        return;
    };
    let mut at = match usize::try_from(start) {
        Ok(s) if s >= 8 && s < footer_at => s,
        _ => return,
    };
    while at < footer_at {
        let Ok((opcode, body, end)) = record_at(bytes, at) else {
            return;
        };
        if matches!(opcode, op::SCHEMA | op::CHANNEL) && into.record(opcode, body).is_err() {
            return;
        }
        at = end;
    }
}

/// Read from memory (see [`read`]).
pub fn read_bytes(bytes: &[u8]) -> Result<Recording, String> {
    let mut skipped: Vec<Skipped> = Vec::new();
    if bytes.len() < 8 || &bytes[..8] != mcap::MAGIC {
        // one damaged byte of the magic still leaves a recording worth reading
        let matching = bytes
            .iter()
            .zip(mcap::MAGIC)
            .filter(|(a, b)| a == b)
            .count();
        if matching < 7 || bytes.get(8) != Some(&op::HEADER) {
            return Err("not an MCAP file (bad magic bytes)".into());
        }
        skipped.push(Skipped {
            offset: 0,
            length: 8,
            reason: "the magic bytes are damaged".into(),
        });
    }
    let mut got = Collected::default();
    let mut chunks = 0usize;
    let mut saw_footer = false;
    let mut stop: Option<String> = None;
    let mut at = 8usize;
    let mut bytes_read = 8u64;
    while at < bytes.len() && !saw_footer {
        let damage = match record_at(bytes, at) {
            Ok((opcode, body, end)) => {
                let outcome = match opcode {
                    op::CHUNK => chunk_records(body).and_then(|r| got.chunk(&r)),
                    op::FOOTER => {
                        saw_footer = true;
                        got.record(opcode, body)
                    }
                    _ => got.record(opcode, body),
                };
                match outcome {
                    Ok(()) => {
                        chunks += usize::from(opcode == op::CHUNK);
                        at = end;
                        bytes_read = end as u64;
                        continue;
                    }
                    Err(e) => format!("record at byte {at} (opcode {opcode:#04x}): {e}"),
                }
            }
            Err(e) => format!("record at byte {at}: {e}"),
        };
        // resynchronise on the next chunk that passes every check
        let resumed = (at + 1..bytes.len()).find_map(|p| {
            let end = valid_chunk_at(bytes, p, &mut got)?;
            Some((p, end))
        });
        match resumed {
            Some((p, end)) => {
                skipped.push(Skipped {
                    offset: at as u64,
                    length: (p - at) as u64,
                    reason: damage,
                });
                chunks += 1;
                at = end;
                bytes_read = end as u64;
            }
            None => {
                let tail_is_truncation = record_at(bytes, at).is_err() && skipped.is_empty();
                if tail_is_truncation {
                    stop = Some(damage);
                } else {
                    skipped.push(Skipped {
                        offset: at as u64,
                        length: (bytes.len() - at) as u64,
                        reason: damage,
                    });
                }
                break;
            }
        }
    }
    if !saw_footer {
        summary_from_footer(bytes, &mut got);
    }
    let status = if saw_footer && skipped.is_empty() {
        ReadStatus::Complete
    } else {
        let reason = match (&stop, skipped.first()) {
            (Some(s), _) => s.clone(),
            (None, Some(first)) => format!(
                "damaged: {} stretch(es) skipped, the first at byte {}: {}",
                skipped.len(),
                first.offset,
                first.reason
            ),
            (None, None) => "the file ends before its footer".into(),
        };
        ReadStatus::Truncated {
            chunks,
            bytes_read,
            file_size: bytes.len() as u64,
            reason,
            skipped,
        }
    };
    Ok(got.into_recording(status))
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

    /// Byte ranges of the chunk records of an intact file, and the particle steps in each.
    fn chunk_map(bytes: &[u8]) -> Vec<(std::ops::Range<usize>, Vec<u64>)> {
        let mut out = Vec::new();
        let mut at = 8;
        while at + 9 <= bytes.len() {
            let (opcode, body, end) = record_at(bytes, at).unwrap();
            if opcode == op::CHUNK {
                let mut c = Collected::default();
                c.chunk(&chunk_records(body).unwrap()).unwrap();
                let steps = c
                    .messages
                    .iter()
                    .filter_map(|(_, _, d)| ParticleFrame::from_json(d).ok().map(|f| f.step))
                    .collect();
                out.push((at..end, steps));
            }
            if opcode == op::FOOTER {
                break;
            }
            at = end;
        }
        out
    }

    fn steps_of(rec: &Recording) -> Vec<u64> {
        rec.topic("/particles")
            .map(|m| ParticleFrame::from_json(&m.data).unwrap().step)
            .collect()
    }

    /// Issue 29: a flipped byte anywhere (1,000 offsets, spread over the file) never aborts
    /// the reader, and every chunk that does not hold the flipped byte is read in full.
    #[test]
    fn a_flipped_byte_loses_at_most_its_own_chunk() {
        let dir = std::env::temp_dir().join(format!("tribodem-io-f-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let path = dir.join("flip.mcap");
        write_sample(&path, 300);
        let bytes = std::fs::read(&path).unwrap();
        let map = chunk_map(&bytes);
        assert!(map.len() > 5, "the sample should span several chunks");
        let all: Vec<u64> = (0..300).collect();
        assert_eq!(steps_of(&read_bytes(&bytes).unwrap()), all);
        let mut state = 0x9e37_79b9_7f4a_7c15u64;
        for k in 0..1000 {
            // a multiplicative congruential sequence: reproducible offsets and flips
            state = state
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            let offset = (k * bytes.len()) / 1000 + (state >> 40) as usize % 7;
            let offset = offset.min(bytes.len() - 1);
            let mut damaged = bytes.clone();
            damaged[offset] ^= 1 << ((state >> 33) % 8);
            let rec =
                read_bytes(&damaged).unwrap_or_else(|e| panic!("offset {offset}: refused ({e})"));
            let got = steps_of(&rec);
            let lost: Vec<u64> = map
                .iter()
                .filter(|(r, _)| r.contains(&offset))
                .flat_map(|(_, s)| s.clone())
                .collect();
            let expected: Vec<u64> = all.iter().copied().filter(|s| !lost.contains(s)).collect();
            for s in &expected {
                assert!(got.contains(s), "offset {offset}: step {s} lost");
            }
            if got.len() < all.len() {
                assert!(
                    !rec.is_complete(),
                    "offset {offset}: damage not reported ({} of {} frames, {:?})",
                    got.len(),
                    all.len(),
                    map.iter()
                        .find(|(r, _)| r.contains(&offset))
                        .map(|(r, _)| r.clone())
                );
            }
            assert!(
                got.windows(2).all(|w| w[0] < w[1]),
                "offset {offset}: order"
            );
            assert!(
                got.iter().all(|s| *s < 300),
                "offset {offset}: invented frames"
            );
        }
    }

    /// A damaged metadata record loses the metadata, not the chunks after it.
    #[test]
    fn damaged_metadata_keeps_the_chunks() {
        let dir = std::env::temp_dir().join(format!("tribodem-io-m-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let path = dir.join("meta.mcap");
        write_sample(&path, 100);
        let mut bytes = std::fs::read(&path).unwrap();
        let mut at = 8;
        loop {
            let (opcode, _, end) = record_at(&bytes, at).unwrap();
            if opcode == op::METADATA {
                break;
            }
            at = end;
        }
        // the record's length, made absurd
        bytes[at + 8] = 0x7f;
        let rec = read_bytes(&bytes).unwrap();
        assert_eq!(steps_of(&rec), (0..100).collect::<Vec<_>>());
        assert_eq!(rec.skipped().len(), 1);
        assert_eq!(rec.skipped()[0].offset, at as u64);
    }

    proptest::proptest! {
        #![proptest_config(proptest::prelude::ProptestConfig::with_cases(512))]
        /// Arbitrary bytes behind the magic never panic the reader or make it allocate
        /// by a length the file cannot hold.
        #[test]
        fn arbitrary_bytes_never_panic(tail in proptest::collection::vec(proptest::prelude::any::<u8>(), 0..4096)) {
            let mut bytes = mcap::MAGIC.to_vec();
            bytes.extend(tail);
            let _ = read_bytes(&bytes);
        }

        /// Arbitrary overwrites of a real recording never panic the reader.
        #[test]
        fn overwritten_recordings_never_panic(edits in proptest::collection::vec((proptest::prelude::any::<usize>(), proptest::prelude::any::<u8>()), 1..16)) {
            let bytes = sample_bytes();
            let mut damaged = bytes.clone();
            for (at, b) in edits {
                let n = damaged.len();
                damaged[at % n] = b;
            }
            let _ = read_bytes(&damaged);
        }
    }

    fn sample_bytes() -> Vec<u8> {
        static SAMPLE: std::sync::OnceLock<Vec<u8>> = std::sync::OnceLock::new();
        SAMPLE
            .get_or_init(|| {
                let dir =
                    std::env::temp_dir().join(format!("tribodem-io-p-{}", std::process::id()));
                std::fs::create_dir_all(&dir).unwrap();
                let path = dir.join("prop.mcap");
                write_sample(&path, 40);
                std::fs::read(&path).unwrap()
            })
            .clone()
    }
}
