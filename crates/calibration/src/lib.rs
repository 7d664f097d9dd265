//! Virtual material tests and the calibration of bonded-particle micro-parameters (the TBC
//! study, sections 2.1–2.2): uniaxial compression, tension, three-point bending, SENB and
//! the Brazilian disc as generated scenarios; an orthogonal L27 design over the eleven
//! micro-parameters, Pearson correlations, multiple linear regression, the inverse solve
//! for the targets and the fine-tuning re-runs.

pub mod calibrate;
pub mod design;
pub mod spec;
pub mod specimen;
pub mod stack;
pub mod virtual_tests;

pub use calibrate::{calibrate, evaluate, CalibrationReport, MACRO_NAMES};
pub use spec::{
    parse, Calibration, Levels, MacroTargets, MicroParameters, PlaneReading, SpecimenPacking,
    SpecimenSpec,
};
pub use virtual_tests::{run_test, TestKind, TestReport};
