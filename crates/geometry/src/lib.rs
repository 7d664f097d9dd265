//! Geometry kernels for tribodem: the 2D math vocabulary, contact geometry between
//! shapes, and the neighbour search (cell list + Verlet list).
//!
//! Everything here is plain functions over plain data: no ECS, no allocation in the
//! per-contact kernels. Units are SI throughout (metres).

pub mod clusters;
pub mod contact;
pub mod math;
pub mod neighbour;
pub mod order;
pub mod parallel;
pub mod random;

pub use clusters::{cluster_labels, largest_cluster};
pub use contact::{disc_disc, disc_half_plane, disc_segment, ContactGeometry};
pub use math::{cross, cross_scalar, perp, AngVector, Vector, DIM};
pub use neighbour::{NeighbourList, NeighbourSettings, WallCandidate};
