//! Registration of contact laws from outside the core crates.
//!
//! ```
//! use std::sync::Arc;
//! use tribodem_contact_laws::*;
//!
//! #[derive(Debug)]
//! struct Spring(f64);
//! impl ContactLaw for Spring {
//!     fn name(&self) -> &str { "spring" }
//!     fn response(&self, s: &ContactState, _h: &mut ContactHistory) -> ContactResponse {
//!         let f = if s.overlap > 0.0 { self.0 * s.overlap } else { 0.0 };
//!         ContactResponse { force: s.normal * f, normal_force: f, ..Default::default() }
//!     }
//!     fn stiffness(&self, _r: f64, _m: f64, _d: f64) -> StiffnessEstimate {
//!         StiffnessEstimate { normal: self.0, tangential: 0.0, damping_ratio: 0.0 }
//!     }
//! }
//!
//! let mut registry = LawRegistry::default();
//! registry.register("spring", &["stiffness"], |spec, _ctx| {
//!     Ok(Arc::new(Spring(spec.parameter("stiffness")?)))
//! });
//! assert!(registry.names().contains(&"spring".to_string()));
//! ```

use crate::law::ContactLaw;
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;
use std::sync::Arc;
use tribodem_materials::Material;

/// A user law in the scenario: `custom((name: "spring", parameters: {"stiffness": 1e5}))`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CustomLawSpec {
    /// Registered name of the law.
    pub name: String,
    /// Named parameters, SI units as the law documents them.
    #[serde(default)]
    pub parameters: BTreeMap<String, f64>,
}

impl CustomLawSpec {
    /// A parameter by name, or an error that lists the ones given.
    pub fn parameter(&self, key: &str) -> Result<f64, LawError> {
        self.parameters
            .get(key)
            .copied()
            .ok_or_else(|| LawError::MissingParameter {
                law: self.name.clone(),
                parameter: key.to_owned(),
                given: self.parameters.keys().cloned().collect(),
            })
    }
}

/// The two materials a pair law is built for.
#[derive(Clone, Copy, Debug)]
pub struct PairContext<'a> {
    /// Name of the first material.
    pub name_i: &'a str,
    /// First material.
    pub material_i: &'a Material,
    /// Name of the second material (a wall's material, or `rigid`).
    pub name_j: &'a str,
    /// Second material; `None` for a rigid counter-face.
    pub material_j: Option<&'a Material>,
}

impl<'a> PairContext<'a> {
    /// A pair context.
    pub fn new(
        name_i: &'a str,
        material_i: &'a Material,
        name_j: &'a str,
        material_j: Option<&'a Material>,
    ) -> Self {
        Self {
            name_i,
            material_i,
            name_j,
            material_j,
        }
    }

    /// "a–b", for messages.
    pub fn pair_name(&self) -> String {
        format!("({}, {})", self.name_i, self.name_j)
    }
}

/// Why a law could not be built.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum LawError {
    /// A parameter outside its range.
    #[error("law for pair {pair}: {field} = {value} {reason}")]
    Parameter {
        /// The material pair.
        pair: String,
        /// Parameter name.
        field: &'static str,
        /// Its value.
        value: f64,
        /// What would be valid.
        reason: &'static str,
    },
    /// A custom law that nobody registered.
    #[error("unknown contact law `{name}`; registered laws: {}", known.join(", "))]
    UnknownLaw {
        /// The name asked for.
        name: String,
        /// Names that exist.
        known: Vec<String>,
    },
    /// A custom law parameter that is missing.
    #[error("law `{law}` needs parameter `{parameter}`; given: [{}]", given.join(", "))]
    MissingParameter {
        /// Law name.
        law: String,
        /// Missing parameter.
        parameter: String,
        /// Parameters given.
        given: Vec<String>,
    },
    /// Anything else a custom law refuses.
    #[error("law `{law}`: {message}")]
    Invalid {
        /// Law name.
        law: String,
        /// Reason.
        message: String,
    },
}

type Factory =
    dyn Fn(&CustomLawSpec, &PairContext) -> Result<Arc<dyn ContactLaw>, LawError> + Send + Sync;

struct Entry {
    parameters: Vec<String>,
    factory: Box<Factory>,
}

/// Laws registered by name, for `custom(...)` entries of the pair table.
#[derive(Default)]
pub struct LawRegistry {
    entries: BTreeMap<String, Entry>,
}

impl std::fmt::Debug for LawRegistry {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_list().entries(self.entries.keys()).finish()
    }
}

impl LawRegistry {
    /// Register a law under `name`, with the parameter names it reads (for messages).
    pub fn register<F>(&mut self, name: &str, parameters: &[&str], factory: F)
    where
        F: Fn(&CustomLawSpec, &PairContext) -> Result<Arc<dyn ContactLaw>, LawError>
            + Send
            + Sync
            + 'static,
    {
        self.entries.insert(
            name.to_owned(),
            Entry {
                parameters: parameters.iter().map(|s| s.to_string()).collect(),
                factory: Box::new(factory),
            },
        );
    }

    /// Registered names.
    pub fn names(&self) -> Vec<String> {
        self.entries.keys().cloned().collect()
    }

    /// Parameter names a registered law reads.
    pub fn parameters(&self, name: &str) -> Option<&[String]> {
        self.entries.get(name).map(|e| e.parameters.as_slice())
    }

    /// Build the law a custom spec names.
    pub fn build(
        &self,
        spec: &CustomLawSpec,
        context: &PairContext,
    ) -> Result<Arc<dyn ContactLaw>, LawError> {
        let entry = self
            .entries
            .get(&spec.name)
            .ok_or_else(|| LawError::UnknownLaw {
                name: spec.name.clone(),
                known: {
                    let mut k = vec!["composed(...) (built in)".to_string()];
                    k.extend(self.names());
                    k
                },
            })?;
        (entry.factory)(spec, context)
    }
}
