//! End of step: clock and health checks.

use bevy_ecs::prelude::*;
use tribodem_core::health::EnergyWatch;
use tribodem_core::*;
use tribodem_geometry::Vector;

/// Advance the clock; time = steps × h, so it does not accumulate rounding.
pub fn advance_clock(config: Res<IntegratorConfig>, mut clock: ResMut<SimulationClock>) {
    clock.step += 1;
    clock.time = clock.step as f64 * config.dt;
}

/// Stop the run with a diagnosis on NaN, escaped particles or energy created from nothing.
pub fn check_health(
    store: Res<ParticleStore>,
    ledger: Res<EnergyLedger>,
    clock: Res<SimulationClock>,
    health: Res<HealthConfig>,
    mut watch: ResMut<EnergyWatch>,
    mut halt: ResMut<Halt>,
    flags: Res<StepFlags>,
) {
    if halt.diagnosis.is_some() {
        return;
    }
    let s = &*store;
    if let Some(i) = flags.first_non_finite {
        halt.stop(format!(
            "blow-up at step {}: particle {i} has a non-finite state (x = {:?}, v = {:?}, F = {:?}); \
             the time step is probably too large for the stiffest contact or a law produced NaN",
            clock.step, s.position[i], s.velocity[i], s.force[i]
        ));
        return;
    }
    let (lo, hi) = (health.domain_min, health.domain_max);
    if let Some(i) = flags.first_escaped {
        halt.stop(format!(
            "particle {i} escaped the domain [{lo:?}, {hi:?}] at step {} (x = {:?}, v = {:?}); \
             check walls, the time step and the initial overlaps",
            clock.step, s.position[i], s.velocity[i]
        ));
        return;
    }
    let balance = ledger.balance();
    if !balance.is_finite() {
        halt.stop(format!(
            "energy budget is not finite at step {}",
            clock.step
        ));
        return;
    }
    // magnitudes: a cohesive law releases energy, so a dissipation term can be negative
    let size = ledger.kinetic
        + ledger.stored.abs()
        + ledger.friction.abs()
        + ledger.damping.abs()
        + ledger.local_damping
        + ledger.bond_failure
        + ledger.external_work.abs();
    watch.scale = watch.scale.max(size);
    let initial = *watch.initial.get_or_insert(balance);
    let drift = balance - initial;
    let above = drift > health.energy_tolerance * watch.scale.max(health.energy_floor);
    watch.steps_above = if above { watch.steps_above + 1 } else { 0 };
    if watch.steps_above >= tribodem_core::health::ENERGY_PERSISTENCE {
        halt.stop(format!(
            "energy grows without a source at step {}: the budget (kinetic + stored + dissipated − external work) \
             rose by {:.3e} J, {:.1} % of the largest energy seen ({:.3e} J), for {} steps; reduce the time step",
            clock.step,
            drift,
            100.0 * drift / watch.scale,
            watch.scale,
            watch.steps_above
        ));
        return;
    }
    if !above {
        halt.last_good_step = clock.step;
    }
}

/// First particle (in id order) found non-finite or outside the domain by the second
/// half-kick; read by the health check.
#[derive(Resource, Clone, Copy, Debug, Default, PartialEq)]
pub struct StepFlags {
    /// First particle with a non-finite position, velocity or force.
    pub first_non_finite: Option<usize>,
    /// First particle outside the domain.
    pub first_escaped: Option<usize>,
}

/// Whether position x (m) lies outside the health check's domain, lower corner `lo`, upper
/// corner `hi` (m); a NaN position does not (the non-finite flag takes it).
#[inline]
pub fn outside_domain(x: Vector, lo: Vector, hi: Vector) -> bool {
    x.x < lo.x || x.y < lo.y || x.x > hi.x || x.y > hi.y
}
