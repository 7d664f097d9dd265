//! Measurements during a run, as systems in `StepSystems::Measure` of either solver: the
//! Hertz probe of an analytics entry, the wear of a reciprocating ball, the indentation of a
//! bead.

pub mod hertz_probe;
pub mod indentation;
pub mod wear;
