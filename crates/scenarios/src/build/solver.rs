//! The solver of a run: the explicit scheme or NSCD, each installing its own systems.

use super::context::Ctx;
use super::nscd::{nscd_config, NscdSolver};
use crate::error::ScenarioError;
use crate::spec::Scenario;
use bevy_ecs::prelude::*;
use tribodem_solvers::nscd::NscdLawTable;

/// The checked solver of a scenario.
pub(crate) enum Solver {
    /// Velocity Verlet with force laws (its resources are the run's: `PairTable`).
    Explicit,
    /// Moreau–Jean with NLGS on the impulse laws.
    Nscd(NscdSolver),
}

impl Solver {
    /// The solver of the scenario: NSCD when it has impulse laws, its settings checked.
    pub(crate) fn plan(
        s: &Scenario,
        laws: Option<NscdLawTable>,
        ctx: &Ctx,
    ) -> Result<Self, ScenarioError> {
        Ok(match laws {
            None => Self::Explicit,
            Some(laws) => Self::Nscd(NscdSolver {
                config: nscd_config(s, ctx)?,
                laws,
            }),
        })
    }

    /// Its resources and its step systems.
    pub(crate) fn install(self, world: &mut World, schedule: &mut Schedule) {
        match self {
            Self::Explicit => tribodem_solvers::add_explicit_solver(schedule),
            Self::Nscd(nscd) => nscd.install(world, schedule),
        }
    }
}
