//! A lab case (`case.ron`): the experiment, the instrument, the materials and the baseline
//! model, read with errors that name the file, line, column and field.

use serde::Deserialize;
use std::path::{Path, PathBuf};

/// A case file.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Case {
    /// Case name.
    pub name: String,
    /// The experiment and its instrument settings.
    pub experiment: Experiment,
    /// The probe (AFM, indentation).
    #[serde(default)]
    pub probe: Option<Material>,
    /// The ball (tribometer).
    #[serde(default)]
    pub ball: Option<Material>,
    /// The sample.
    pub sample: Material,
    /// Ambient conditions (informative).
    #[serde(default)]
    pub environment: Option<Environment>,
    /// The model the user starts from: `hertz` or `coulomb`.
    pub baseline: String,
    /// The samples, relative to the case file: `.csv` or `.mcap`.
    pub data: String,
}

/// The three experiments of a case.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub enum Experiment {
    /// Colloidal-probe force curve: approach, then retract.
    AfmForceCurve {
        /// Sum of the reduced radii of the asperities in contact ΣR* (m).
        effective_radius: f64,
        /// Cantilever stiffness (N/m); force = stiffness × deflection.
        cantilever_stiffness: f64,
        /// Piezo speed (m/s).
        approach_speed: f64,
        /// Force at which the approach stops (N).
        trigger_force: f64,
    },
    /// Displacement-controlled spherical indentation, load then unload.
    Indentation {
        /// Indenter radius (m).
        indenter_radius: f64,
        /// Deepest depth (m).
        max_depth: f64,
        /// Depth rate (m/s).
        speed: f64,
    },
    /// Ball-on-flat reciprocating sliding.
    ReciprocatingFriction {
        /// Ball radius (m).
        ball_radius: f64,
        /// Stroke amplitude (m): the stage moves amplitude · wave(frequency · t).
        amplitude: f64,
        /// Stroke frequency (Hz).
        frequency: f64,
        /// `"sine"` or `"triangle"`.
        motion: String,
        /// Nominal normal load (N).
        normal_load: f64,
    },
}

/// A material block, as a datasheet gives it.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Material {
    /// Name.
    pub material: String,
    /// Young's modulus (Pa).
    #[serde(default)]
    pub youngs_modulus: Option<f64>,
    /// Poisson ratio.
    #[serde(default)]
    pub poisson_ratio: Option<f64>,
}

/// Ambient conditions.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Environment {
    /// Relative humidity (0–1).
    pub relative_humidity: f64,
    /// Temperature (K).
    pub temperature: f64,
}

/// Why a case could not be read.
#[derive(Debug, thiserror::Error)]
pub enum CaseError {
    /// The file could not be read.
    #[error("{path}: {source}")]
    Io {
        /// The file.
        path: PathBuf,
        /// The cause.
        source: std::io::Error,
    },
    /// The RON is malformed or a field is wrong.
    #[error("{path}:{line}:{column}: {message}\n  {text}")]
    Syntax {
        /// The file.
        path: PathBuf,
        /// 1-based line.
        line: usize,
        /// 1-based column.
        column: usize,
        /// What is wrong and what would be valid.
        message: String,
        /// The offending line.
        text: String,
    },
    /// A value is not physical.
    #[error("{path}: field `{field}` = {value}: {reason}")]
    Value {
        /// The file.
        path: PathBuf,
        /// The field.
        field: String,
        /// Its value.
        value: String,
        /// Why it is refused.
        reason: String,
    },
}

impl Case {
    /// Read and check a case file.
    pub fn load(path: &Path) -> Result<Case, CaseError> {
        let text = std::fs::read_to_string(path).map_err(|source| CaseError::Io {
            path: path.to_path_buf(),
            source,
        })?;
        Case::parse(&text, path)
    }

    /// Parse and check case text (`path` names it in errors).
    pub fn parse(text: &str, path: &Path) -> Result<Case, CaseError> {
        // optional blocks (probe, ball, youngs_modulus, ...) are written without Some(..)
        let options = ron::Options::default()
            .with_default_extension(ron::extensions::Extensions::IMPLICIT_SOME);
        let case: Case = options.from_str(text).map_err(|e| {
            let line = e.span.start.line;
            CaseError::Syntax {
                path: path.to_path_buf(),
                line,
                column: e.span.start.col,
                message: e.code.to_string(),
                text: text
                    .lines()
                    .nth(line.saturating_sub(1))
                    .unwrap_or("")
                    .to_string(),
            }
        })?;
        case.check(path)?;
        Ok(case)
    }

    /// The data file's path.
    pub fn data_path(&self, case_path: &Path) -> PathBuf {
        case_path
            .parent()
            .unwrap_or(Path::new("."))
            .join(&self.data)
    }

    fn check(&self, path: &Path) -> Result<(), CaseError> {
        let refuse = |field: &str, value: f64, reason: &str| {
            Err(CaseError::Value {
                path: path.to_path_buf(),
                field: field.to_string(),
                value: format!("{value:e}"),
                reason: reason.to_string(),
            })
        };
        let positive: Vec<(&str, f64)> = match &self.experiment {
            Experiment::AfmForceCurve {
                effective_radius,
                cantilever_stiffness,
                approach_speed,
                ..
            } => vec![
                ("experiment.effective_radius", *effective_radius),
                ("experiment.cantilever_stiffness", *cantilever_stiffness),
                ("experiment.approach_speed", *approach_speed),
            ],
            Experiment::Indentation {
                indenter_radius,
                max_depth,
                speed,
            } => vec![
                ("experiment.indenter_radius", *indenter_radius),
                ("experiment.max_depth", *max_depth),
                ("experiment.speed", *speed),
            ],
            Experiment::ReciprocatingFriction {
                ball_radius,
                amplitude,
                frequency,
                motion,
                ..
            } => {
                if motion != "sine" && motion != "triangle" {
                    return Err(CaseError::Value {
                        path: path.to_path_buf(),
                        field: "experiment.motion".into(),
                        value: format!("{motion:?}"),
                        reason: "valid: \"sine\" or \"triangle\"".into(),
                    });
                }
                vec![
                    ("experiment.ball_radius", *ball_radius),
                    ("experiment.amplitude", *amplitude),
                    ("experiment.frequency", *frequency),
                ]
            }
        };
        for (field, value) in positive {
            if !(value.is_finite() && value > 0.0) {
                return refuse(field, value, "must be a positive number (SI units)");
            }
        }
        let materials = [
            ("probe", &self.probe),
            ("sample", &Some(self.sample.clone())),
        ];
        for (name, m) in materials {
            let Some(m) = m else { continue };
            if let Some(e) = m.youngs_modulus {
                if !(e.is_finite() && e > 0.0) {
                    return refuse(&format!("{name}.youngs_modulus"), e, "must be > 0 Pa");
                }
            }
            if let Some(nu) = m.poisson_ratio {
                // 0.5 (incompressible) is the usual choice for soft samples in AFM analysis.
                if !(-1.0..=0.5).contains(&nu) {
                    return refuse(
                        &format!("{name}.poisson_ratio"),
                        nu,
                        "must lie in [-1, 0.5]",
                    );
                }
            }
        }
        if let Some(env) = &self.environment {
            if !(0.0..=1.0).contains(&env.relative_humidity) {
                return refuse(
                    "environment.relative_humidity",
                    env.relative_humidity,
                    "a relative humidity is a fraction in [0, 1] (0.45 for 45 %)",
                );
            }
            if !(env.temperature.is_finite() && env.temperature > 0.0) {
                return refuse(
                    "environment.temperature",
                    env.temperature,
                    "an absolute temperature must be > 0 K (293.15 K is 20 °C)",
                );
            }
        }
        let needs_moduli = !matches!(self.experiment, Experiment::ReciprocatingFriction { .. });
        if needs_moduli {
            let probe = self.probe.as_ref();
            for (field, v) in [
                ("probe.youngs_modulus", probe.and_then(|p| p.youngs_modulus)),
                ("probe.poisson_ratio", probe.and_then(|p| p.poisson_ratio)),
                ("sample.youngs_modulus", self.sample.youngs_modulus),
                ("sample.poisson_ratio", self.sample.poisson_ratio),
            ] {
                if v.is_none() {
                    return Err(CaseError::Value {
                        path: path.to_path_buf(),
                        field: field.into(),
                        value: "missing".into(),
                        reason: "a contact experiment needs both moduli and Poisson ratios".into(),
                    });
                }
            }
        }
        let valid = match self.experiment {
            Experiment::ReciprocatingFriction { .. } => "coulomb",
            _ => "hertz",
        };
        if self.baseline != valid {
            return Err(CaseError::Value {
                path: path.to_path_buf(),
                field: "baseline".into(),
                value: format!("{:?}", self.baseline),
                reason: format!("this experiment's baseline is {valid:?}"),
            });
        }
        Ok(())
    }
}
