//! The error context of a build: every refusal names the file and the field.

use crate::error::ScenarioError;

pub(crate) struct Ctx<'s> {
    pub(crate) file: &'s str,
}

impl Ctx<'_> {
    pub(crate) fn invalid(
        &self,
        path: impl Into<String>,
        value: impl ToString,
        reason: impl Into<String>,
    ) -> ScenarioError {
        ScenarioError::Invalid {
            file: self.file.to_owned(),
            path: path.into(),
            value: readable_number(value.to_string()),
            reason: reason.into(),
        }
    }
    pub(crate) fn inconsistent(&self, message: impl Into<String>) -> ScenarioError {
        ScenarioError::Inconsistent {
            file: self.file.to_owned(),
            message: message.into(),
        }
    }
}

/// A number as a person reads it: a long decimal form (`1e308` is 309 digits in Rust's
/// `Display`) in scientific notation; anything else as it was.
fn readable_number(text: String) -> String {
    match text.parse::<f64>() {
        Ok(v) if text.len() > 16 => format!("{v:e}"),
        _ => text,
    }
}

pub(crate) fn finite_positive(
    ctx: &Ctx,
    path: &str,
    v: f64,
    what: &str,
) -> Result<(), ScenarioError> {
    if v.is_finite() && v > 0.0 {
        Ok(())
    } else {
        Err(ctx.invalid(path, v, format!("{what} must be finite and > 0")))
    }
}

/// A (min, max) size range: finite, min > 0, min ≤ max; `symbol` names it (d or r).
pub(crate) fn size_range(
    ctx: &Ctx,
    path: &str,
    range: (f64, f64),
    symbol: &str,
) -> Result<(), ScenarioError> {
    finite_positive(ctx, &format!("{path}.0"), range.0, "a size")?;
    if range.1 >= range.0 && range.1.is_finite() {
        Ok(())
    } else {
        Err(ctx.invalid(
            path,
            format!("{range:?}"),
            format!("needs {symbol}_min ≤ {symbol}_max"),
        ))
    }
}
