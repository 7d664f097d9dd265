//! Blow-up detection: NaN, energy created from nothing, particles escaping.

use bevy_ecs::prelude::*;
use tribodem_geometry::Vector;

/// Limits of a healthy run.
#[derive(Resource, Clone, Copy, Debug, PartialEq)]
pub struct HealthConfig {
    /// Lower corner of the domain (m); a particle outside it has escaped.
    pub domain_min: Vector,
    /// Upper corner of the domain (m).
    pub domain_max: Vector,
    /// Relative energy-balance drift (of the largest energy seen) above which the run stops.
    pub energy_tolerance: f64,
}

/// Set when the run must stop; holds the diagnosis.
#[derive(Resource, Clone, Debug, Default, PartialEq)]
pub struct Halt {
    /// Why the run stopped, if it did.
    pub diagnosis: Option<String>,
    /// Step of the last good state.
    pub last_good_step: u64,
}

impl Halt {
    /// Stop with a diagnosis (the first one wins).
    pub fn stop(&mut self, diagnosis: String) {
        if self.diagnosis.is_none() {
            self.diagnosis = Some(diagnosis);
        }
    }
}

/// Running state of the energy check.
#[derive(Resource, Clone, Copy, Debug, Default, PartialEq)]
pub struct EnergyWatch {
    /// Balance at the first step (J).
    pub initial: Option<f64>,
    /// Largest energy magnitude seen (J).
    pub scale: f64,
}
