//! Solvers for tribodem, as systems plugged into the step timeline of `tribodem-core`.
//!
//! * [`explicit`]: soft-contact DEM, velocity Verlet (LAMMPS `fix nve/sphere`, PFC cycle),
//!   contact laws from `tribodem-contact-laws`.
//! * [`nscd`]: non-smooth contact dynamics of rigid discs (Moreau–Jean, NLGS), LMGC90's
//!   local laws from `tribodem-contact-laws::impulse`.
//! * [`shared`]: the systems both solvers run (drives, neighbour list, write-back, clock,
//!   health checks, recording).
//! * [`measure`]: measurement systems (Hertz probe, wear, indentation).
//! * [`timestep`]: critical time-step estimates (docs/VALIDATION.md EX-2, EX-5).

#![allow(
    clippy::type_complexity,
    reason = "ECS systems name their queried components inline, as bevy does"
)]

pub mod explicit;
pub mod measure;
pub mod nscd;
pub mod shared;
pub mod timestep;

pub use explicit::add_explicit_solver;
pub use nscd::add_nscd_solver;
