//! The particle-state message: `foxglove.PointCloud` with exact f64 fields.

use base64::Engine;
use serde::{Deserialize, Serialize};

/// Field names of a particle frame, in storage order (all FLOAT64).
pub const PARTICLE_FIELDS: [&str; 13] = [
    "id", "x", "y", "z", "radius", "vx", "vy", "angle", "omega", "fx", "fy", "torque", "material",
];

/// Particle states at one step, as plain arrays (SI: m, m/s, rad, rad/s, N, N·m).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct ParticleFrame {
    /// Step number.
    pub step: u64,
    /// Simulated time (s).
    pub time: f64,
    /// One row per particle, columns as [`PARTICLE_FIELDS`].
    pub rows: Vec<[f64; 13]>,
}

#[derive(Serialize, Deserialize)]
struct Time {
    sec: u32,
    nsec: u32,
}
#[derive(Serialize, Deserialize)]
struct Vec3 {
    x: f64,
    y: f64,
    z: f64,
}
#[derive(Serialize, Deserialize)]
struct Quat {
    x: f64,
    y: f64,
    z: f64,
    w: f64,
}
#[derive(Serialize, Deserialize)]
struct Pose {
    position: Vec3,
    orientation: Quat,
}
#[derive(Serialize, Deserialize)]
struct Field {
    name: String,
    offset: u32,
    #[serde(rename = "type")]
    kind: u32,
}
#[derive(Serialize, Deserialize)]
struct PointCloud {
    timestamp: Time,
    frame_id: String,
    pose: Pose,
    point_stride: u32,
    fields: Vec<Field>,
    data: String,
    /// tribodem's own: the step number (Foxglove ignores unknown fields).
    #[serde(default)]
    step: u64,
    /// tribodem's own: the exact simulated time (s).
    #[serde(default)]
    time: f64,
}

/// Foxglove's `NumericType` FLOAT64.
const FLOAT64: u32 = 8;

/// A JSON Schema for `foxglove.PointCloud` (written for tribodem from Foxglove's message
/// definition; only the fields tribodem writes, plus its own `step` and `time`).
pub const POINT_CLOUD_SCHEMA: &str = r#"{"title":"foxglove.PointCloud","type":"object","properties":{"timestamp":{"type":"object","properties":{"sec":{"type":"integer"},"nsec":{"type":"integer"}}},"frame_id":{"type":"string"},"pose":{"type":"object","properties":{"position":{"type":"object","properties":{"x":{"type":"number"},"y":{"type":"number"},"z":{"type":"number"}}},"orientation":{"type":"object","properties":{"x":{"type":"number"},"y":{"type":"number"},"z":{"type":"number"},"w":{"type":"number"}}}}},"point_stride":{"type":"integer"},"fields":{"type":"array","items":{"type":"object","properties":{"name":{"type":"string"},"offset":{"type":"integer"},"type":{"type":"integer"}}}},"data":{"type":"string","contentEncoding":"base64"},"step":{"type":"integer"},"time":{"type":"number"}}}"#;

/// Simulated time (s) as an MCAP log time (ns), saturating.
pub fn log_time_ns(time: f64) -> u64 {
    let ns = time * 1e9;
    if ns.is_finite() && ns > 0.0 {
        ns.round().min(u64::MAX as f64) as u64
    } else {
        0
    }
}

impl ParticleFrame {
    /// Encode as a `foxglove.PointCloud` JSON message.
    pub fn to_json(&self) -> Vec<u8> {
        let mut bytes = Vec::with_capacity(self.rows.len() * 13 * 8);
        for row in &self.rows {
            for v in row {
                bytes.extend_from_slice(&v.to_le_bytes());
            }
        }
        let ns = log_time_ns(self.time);
        let cloud = PointCloud {
            timestamp: Time {
                sec: (ns / 1_000_000_000).min(u32::MAX as u64) as u32,
                nsec: (ns % 1_000_000_000) as u32,
            },
            frame_id: "world".into(),
            pose: Pose {
                position: Vec3 {
                    x: 0.0,
                    y: 0.0,
                    z: 0.0,
                },
                orientation: Quat {
                    x: 0.0,
                    y: 0.0,
                    z: 0.0,
                    w: 1.0,
                },
            },
            point_stride: 13 * 8,
            fields: PARTICLE_FIELDS
                .iter()
                .enumerate()
                .map(|(i, n)| Field {
                    name: (*n).into(),
                    offset: 8 * i as u32,
                    kind: FLOAT64,
                })
                .collect(),
            data: base64::engine::general_purpose::STANDARD.encode(&bytes),
            step: self.step,
            time: self.time,
        };
        serde_json::to_vec(&cloud).expect("a point cloud always serialises")
    }

    /// Decode a message written by [`Self::to_json`].
    pub fn from_json(data: &[u8]) -> Result<Self, crate::IoError> {
        let cloud: PointCloud = serde_json::from_slice(data)
            .map_err(|e| crate::IoError::Format(format!("particle frame: {e}")))?;
        if cloud.point_stride != 13 * 8 {
            return Err(crate::IoError::Format(format!(
                "particle frame: point_stride {} is not {}",
                cloud.point_stride,
                13 * 8
            )));
        }
        let bytes = base64::engine::general_purpose::STANDARD
            .decode(cloud.data.as_bytes())
            .map_err(|e| crate::IoError::Format(format!("particle frame data: {e}")))?;
        if bytes.len() % (13 * 8) != 0 {
            return Err(crate::IoError::Format(
                "particle frame data is not a whole number of points".into(),
            ));
        }
        let rows = bytes
            .chunks_exact(13 * 8)
            .map(|p| {
                let mut row = [0.0; 13];
                for (k, v) in row.iter_mut().enumerate() {
                    *v = f64::from_le_bytes(p[8 * k..8 * k + 8].try_into().unwrap());
                }
                row
            })
            .collect();
        Ok(Self {
            step: cloud.step,
            time: cloud.time,
            rows,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn frame_round_trips_bit_for_bit() {
        let frame = ParticleFrame {
            step: 7,
            time: 1.0e-7 / 3.0,
            rows: vec![[
                0.1,
                1.0 / 3.0,
                -2.5e-9,
                0.0,
                1e-3,
                1.0,
                2.0,
                3.0,
                4.0,
                5.0,
                6.0,
                7.0,
                1.0,
            ]],
        };
        let back = ParticleFrame::from_json(&frame.to_json()).unwrap();
        assert_eq!(back, frame);
    }
}
