//! The validation suite: the cases of docs/VALIDATION.md (`docs/VALIDATION.md`) as code.
//!
//! Each case runs real simulations (or kernels) and returns [`Check`]s: the quantity, the
//! expected value with its source, what tribodem got, and the tolerance. `cargo test` runs
//! every case (tests/validation.rs); `tribodem validate` prints the same table.

pub mod adhesion;
pub mod bpm;
pub mod cases;
pub mod cbond;
pub mod explicit;
pub mod hertz;
pub mod nscd;
pub mod probe;

use serde::Serialize;

/// How a check compares.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Tolerance {
    /// |got − expected| ≤ tol · |expected|.
    Relative(f64),
    /// |got − expected| ≤ tol.
    Absolute(f64),
}

/// One compared number.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Check {
    /// Case id (e.g. `CO-1a`).
    pub id: String,
    /// What is compared, with its unit.
    pub quantity: String,
    /// Expected value.
    pub expected: f64,
    /// Value obtained.
    pub got: f64,
    /// Tolerance.
    pub tolerance: Tolerance,
    /// Whether `got` is within tolerance.
    pub passed: bool,
    /// Where the expected value comes from.
    pub source: String,
}

impl Check {
    /// A check, evaluated.
    pub fn new(
        id: &str,
        quantity: &str,
        expected: f64,
        got: f64,
        tolerance: Tolerance,
        source: &str,
    ) -> Self {
        let error = (got - expected).abs();
        let passed = match tolerance {
            Tolerance::Relative(t) => error <= t * expected.abs(),
            Tolerance::Absolute(t) => error <= t,
        } && got.is_finite();
        Self {
            id: id.to_owned(),
            quantity: quantity.to_owned(),
            expected,
            got,
            tolerance,
            passed,
            source: source.to_owned(),
        }
    }
}

/// A case of the suite.
pub struct Case {
    /// Id as in docs/VALIDATION.md.
    pub id: &'static str,
    /// Short name.
    pub name: &'static str,
    /// `None` when the toolkit does not support the case yet: the reason.
    pub unsupported: Option<&'static str>,
    /// Runs the case.
    pub run: fn() -> Vec<Check>,
}

/// Every case of docs/VALIDATION.md, supported or not.
pub fn all_cases() -> Vec<Case> {
    cases::all()
}

/// Run the supported cases whose id starts with `prefix`.
pub fn run(prefix: &str) -> Vec<Check> {
    all_cases()
        .into_iter()
        .filter(|c| c.id.starts_with(prefix) && c.unsupported.is_none())
        .flat_map(|c| (c.run)())
        .collect()
}
