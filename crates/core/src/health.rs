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
    /// Energies below this are round-off, not physics (J): N × ½ k_c (10⁻⁶ r_min)², with k_c
    /// the stiffness that sets the critical time step.
    pub energy_floor: f64,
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
    /// Consecutive steps the budget has been above tolerance.
    pub steps_above: u32,
}

/// Steps the energy budget must stay above tolerance before the run is stopped: a blow-up
/// grows and persists, while the discretisation error of a contact that starts mid-step is a
/// transient that fades as the contact's energy grows.
pub const ENERGY_PERSISTENCE: u32 = 50;
