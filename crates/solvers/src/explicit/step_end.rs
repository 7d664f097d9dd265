//! End of step: clock and health checks.

use bevy_ecs::prelude::*;
use tribodem_core::health::EnergyWatch;
use tribodem_core::*;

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
    ids: Query<(&ParticleId, &Position, &Velocity)>,
) {
    if halt.diagnosis.is_some() {
        return;
    }
    for (id, x, v) in &ids {
        if !(x.0.is_finite() && v.0.is_finite() && store.force[id.0 as usize].is_finite()) {
            halt.stop(format!(
                "blow-up at step {}: particle {} has a non-finite state (x = {:?}, v = {:?}, F = {:?}); \
                 the time step is probably too large for the stiffest contact or a law produced NaN",
                clock.step, id.0, x.0, v.0, store.force[id.0 as usize]
            ));
            return;
        }
        let p = x.0;
        if p.x < health.domain_min.x
            || p.y < health.domain_min.y
            || p.x > health.domain_max.x
            || p.y > health.domain_max.y
        {
            halt.stop(format!(
                "particle {} escaped the domain [{:?}, {:?}] at step {} (x = {:?}, v = {:?}); \
                 check walls, the time step and the initial overlaps",
                id.0, health.domain_min, health.domain_max, clock.step, p, v.0
            ));
            return;
        }
    }
    let balance = ledger.balance();
    if !balance.is_finite() {
        halt.stop(format!(
            "energy budget is not finite at step {}",
            clock.step
        ));
        return;
    }
    let size = ledger.kinetic
        + ledger.stored
        + ledger.friction
        + ledger.damping
        + ledger.local_damping
        + ledger.external_work.abs();
    watch.scale = watch.scale.max(size);
    let initial = *watch.initial.get_or_insert(balance);
    let drift = balance - initial;
    if watch.scale > 0.0 && drift > health.energy_tolerance * watch.scale && clock.step > 10 {
        halt.stop(format!(
            "energy grows without a source at step {}: the budget (kinetic + stored + dissipated − external work) \
             rose by {:.3e} J, {:.1} % of the largest energy seen ({:.3e} J); reduce the time step",
            clock.step,
            drift,
            100.0 * drift / watch.scale,
            watch.scale
        ));
        return;
    }
    halt.last_good_step = clock.step;
}
