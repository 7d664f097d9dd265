//! Recording of simulations to MCAP, and reading them back.
//!
//! A recording is self-describing: an MCAP metadata record named `tribodem` holds the
//! scenario text, the tool version and the seed. Channels are JSON-encoded:
//! * `/particles` — `foxglove.PointCloud` (Foxglove's well-known schema): one point per
//!   particle, exact f64 fields packed little-endian in base64 (`id, x, y, z, radius, vx, vy,
//!   angle, omega, fx, fy, torque, material`), so a frame is both viewable in Foxglove's 3D
//!   panel and a bit-exact state for `replay --verify`;
//! * `/scalars` — every step: time, energies, contact count (`tribodem.Scalars`);
//! * `/bodies/NAME`, `/walls/NAME` — every step: position, velocity, reaction force;
//! * `/state` — every `restart_interval` steps: contact histories and bond states
//!   ([`RestartState`]; the typed channels are in [`channels`]);
//! * anything a user system adds.
//!
//! The writer finishes a chunk at a set size and writes it straight to the file, so a run
//! killed with SIGKILL leaves a file whose complete chunks are all readable by [`read()`](fn@read).

pub mod atomic;
pub mod channels;
pub mod csv;
pub mod frame;
pub mod read;
pub mod svg;
pub mod write;

pub use atomic::{same_file, write_atomic};
pub use channels::RestartState;
pub use frame::{ParticleFrame, PARTICLE_FIELDS};
pub use read::{read, ReadStatus, RecordedMessage, Recording};
pub use write::{RecordingMetadata, RecordingWriter, WriterOptions};

/// Errors of the recording layer.
#[derive(Debug, thiserror::Error)]
pub enum IoError {
    /// File system error, with the path.
    // the cause is part of the message, not a `source`: a reporter that prints the chain
    // (anyhow's `{:#}`) would print it twice
    #[error("{path}: {cause}")]
    File {
        /// Path involved.
        path: String,
        /// Cause.
        cause: std::io::Error,
    },
    /// MCAP encoding or decoding error.
    #[error("{path}: MCAP error: {message}")]
    Mcap {
        /// Path involved.
        path: String,
        /// Cause.
        message: String,
    },
    /// A message that does not decode.
    #[error("{0}")]
    Format(String),
}
