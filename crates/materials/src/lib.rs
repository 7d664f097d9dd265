//! Materials for tribodem: elastic properties, the effective-property rules used by contact
//! laws (docs/VALIDATION.md "Conventions"), time-step estimates, and a catalogue of the materials of the
//! two source studies and of the Chung & Ooi (2011) benchmarks.

pub mod catalogue;
pub mod effective;
pub mod tbc;

pub use effective::{
    effective_mass, effective_modulus, effective_radius, effective_shear_modulus,
    rayleigh_time_step,
};

use serde::{Deserialize, Serialize};

/// An isotropic elastic material.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Material {
    /// Name used by the scenario's pair table.
    pub name: String,
    /// Young's modulus E (Pa).
    pub youngs_modulus: f64,
    /// Poisson ratio ν (dimensionless), −1 < ν < 0.5.
    pub poisson_ratio: f64,
    /// Density ρ (kg/m³).
    pub density: f64,
}

/// Why a material was refused.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum MaterialError {
    /// A value outside its physical range.
    #[error("material `{material}`: {field} = {value} is not physical: {reason}")]
    NotPhysical {
        /// Material name.
        material: String,
        /// Offending field.
        field: &'static str,
        /// Its value.
        value: f64,
        /// What would be valid.
        reason: &'static str,
    },
}

impl Material {
    /// A material with the given properties (Pa, –, kg/m³).
    pub fn new(name: &str, youngs_modulus: f64, poisson_ratio: f64, density: f64) -> Self {
        Self {
            name: name.to_owned(),
            youngs_modulus,
            poisson_ratio,
            density,
        }
    }

    /// Shear modulus G = E / (2(1 + ν)) (Pa).
    pub fn shear_modulus(&self) -> f64 {
        self.youngs_modulus / (2.0 * (1.0 + self.poisson_ratio))
    }

    /// Refuse non-physical values with the reason.
    pub fn validate(&self) -> Result<(), MaterialError> {
        let bad = |field, value, reason| MaterialError::NotPhysical {
            material: self.name.clone(),
            field,
            value,
            reason,
        };
        if !(self.youngs_modulus.is_finite() && self.youngs_modulus > 0.0) {
            return Err(bad(
                "youngs_modulus",
                self.youngs_modulus,
                "Young's modulus must be finite and > 0 Pa",
            ));
        }
        if !(self.poisson_ratio > -1.0 && self.poisson_ratio < 0.5) {
            return Err(bad(
                "poisson_ratio",
                self.poisson_ratio,
                "an isotropic elastic solid needs -1 < ν < 0.5 (ν = 0.5 is incompressible)",
            ));
        }
        if !(self.density.is_finite() && self.density > 0.0) {
            return Err(bad(
                "density",
                self.density,
                "density must be finite and > 0 kg/m³",
            ));
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn poisson_half_is_refused_with_reason() {
        let m = Material::new("rubber", 1e6, 0.5, 1000.0);
        let err = m.validate().unwrap_err().to_string();
        assert!(
            err.contains("poisson_ratio") && err.contains("0.5"),
            "{err}"
        );
    }

    #[test]
    fn negative_density_is_refused() {
        assert!(Material::new("x", 1e9, 0.3, -1.0).validate().is_err());
    }
}
