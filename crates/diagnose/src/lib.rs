//! Diagnosis of a lab recording against a model (`tribodem diagnose`).
//!
//! A case (`case.ron` + CSV or MCAP samples) names the experiment — AFM force curve,
//! spherical indentation, reciprocating friction — and the model the user starts from. The
//! diagnosis calibrates that baseline together with an instrument model (offsets, drifts,
//! virtual deflection, piezo hysteresis, mains hum, load runout, crosstalk), estimates the
//! noise and its correlation from the data, locates where the calibrated baseline misses,
//! fits candidate mechanisms from a library of contact and friction laws (adhesion,
//! plasticity, machine compliance, viscous friction, third body; one or two at once),
//! compares them by an information criterion on the effective sample size and reports the
//! verdict, the parameters with uncertainties and the improvement.

pub mod afm;
pub mod batch;
pub mod bench;
pub mod case;
pub mod degenerate;
pub mod diagnosis;
pub mod fit;
pub mod form;
pub mod indentation;
pub mod limits;
pub mod locate;
pub mod model;
pub mod profile;
pub mod report;
pub mod samples;
mod selection;
pub mod simulated;
pub mod stats;
pub mod synth;
pub mod tribometer;
mod verdict;

pub use case::Case;
pub use diagnosis::{diagnose, diagnose_against_simulation, diagnose_file, Diagnosis};
pub use model::Mechanism;
