//! Bond forces and breakage (PFC `linearpbond` / `linearcbond`; docs/VALIDATION.md §3.3).
//!
//! Per intact bond, in parallel: the relative motion of the bond centre over the step
//! (half-step velocities, as the contact laws use) advances the bond kernel; then, in bond
//! order (so sums do not depend on the thread count), the forces are added to the particles
//! and each break is booked: its entity despawned, its energy moved from `stored` to
//! `bond_failure`, and a [`BondBreak`] kept for the recorder.

use bevy_ecs::prelude::*;
use rayon::prelude::*;
use tribodem_contact_laws::{
    advance_bond, bond_strain_energy, BondIncrement, BondState, BreakMode,
};
use tribodem_core::*;
use tribodem_geometry::{cross, cross_scalar, Vector};

/// Bonds per parallel work item (fixed, so results do not depend on the thread count).
const CHUNK: usize = 1024;

/// What one bond does this step.
#[derive(Clone, Copy, Default)]
pub struct BondOutcome {
    /// Force on b (N); a gets the opposite.
    force_b: Vector,
    /// Torques on a and b (N·m).
    torque: (f64, f64),
    /// Strain energy now (J), or released when broken.
    energy: f64,
    /// Bond centre (m) and the unit vector from a to b.
    centre: Vector,
    normal: Vector,
    broke: Option<BreakMode>,
}

/// Geometry of bond (a, b): the unit normal from a to b and the branch vectors from each
/// centre to the bond centre (the middle of the gap, or of the overlap).
#[inline]
fn bond_frame(xa: Vector, ra: f64, xb: Vector, rb: f64) -> (Vector, Vector, Vector) {
    let d = xb - xa;
    let dist = d.length();
    let n = if dist > 0.0 { d / dist } else { Vector::X };
    let half_gap = 0.5 * (dist - ra - rb);
    (n, n * (ra + half_gap), -n * (rb + half_gap))
}

fn advance_one(
    store: &ParticleStore,
    dt: f64,
    pair: (u32, u32),
    model: &tribodem_contact_laws::BondModel,
    state: &mut BondState,
) -> BondOutcome {
    let (a, b) = (pair.0 as usize, pair.1 as usize);
    let (xa, xb) = (store.position[a], store.position[b]);
    let (n, arm_a, arm_b) = bond_frame(xa, store.radius[a], xb, store.radius[b]);
    let t = Vector::new(-n.y, n.x);
    let (wa, wb) = (store.angular_velocity[a], store.angular_velocity[b]);
    let vrel = (store.velocity[b] + cross_scalar(wb, arm_b))
        - (store.velocity[a] + cross_scalar(wa, arm_a));
    let increment = BondIncrement {
        normal: vrel.dot(n) * dt,
        shear: vrel.dot(t) * dt,
        rotation: (wb - wa) * dt,
    };
    let broke = advance_bond(model, state, increment);
    let energy = bond_strain_energy(model, state);
    let centre = xa + arm_a;
    if broke.is_some() {
        return BondOutcome {
            energy,
            centre,
            normal: n,
            broke,
            ..Default::default()
        };
    }
    let force_b = state.force_on_b(n);
    BondOutcome {
        force_b,
        torque: (
            cross(arm_a, -force_b) - state.moment,
            cross(arm_b, force_b) + state.moment,
        ),
        energy,
        centre,
        normal: n,
        broke: None,
    }
}

/// Crack orientation (rad, in (−π/2, π/2]) perpendicular to the bond normal `n`.
fn crack_angle(n: Vector) -> f64 {
    let mut angle = (-n.x).atan2(n.y);
    if angle <= -std::f64::consts::FRAC_PI_2 {
        angle += std::f64::consts::PI;
    } else if angle > std::f64::consts::FRAC_PI_2 {
        angle -= std::f64::consts::PI;
    }
    angle
}

/// Bond forces and breakage for this step.
#[expect(
    clippy::too_many_arguments,
    reason = "a system's resources, one parameter each"
)]
pub fn bond_forces(
    mut commands: Commands,
    config: Res<IntegratorConfig>,
    clock: Res<SimulationClock>,
    mut bonds: ResMut<BondStore>,
    mut breaks: ResMut<BondBreaks>,
    mut store: ResMut<ParticleStore>,
    mut ledger: ResMut<EnergyLedger>,
    mut outcomes: Local<Vec<BondOutcome>>,
) {
    breaks.0.clear();
    if bonds.pairs.is_empty() {
        return;
    }
    let dt = config.dt;
    let s = &*store;
    let BondStore {
        pairs,
        models,
        states,
        intact,
        ..
    } = &mut *bonds;
    // one buffer for the whole run: a fresh one each step would be a fresh mapping of
    // pages to fault in (a quarter of the step of a 1,000-disc coating)
    outcomes.resize(pairs.len(), BondOutcome::default());
    outcomes
        .par_chunks_mut(CHUNK)
        .zip(states.par_chunks_mut(CHUNK))
        .with_min_len(super::min_split(pairs.len()))
        .with_max_len(1)
        .enumerate()
        .for_each(|(c, (outs, chunk))| {
            let base = c * CHUNK;
            let bonds = pairs[base..]
                .iter()
                .zip(&models[base..])
                .zip(&intact[base..]);
            for ((out, state), ((pair, model), ok)) in outs.iter_mut().zip(chunk).zip(bonds) {
                *out = if *ok {
                    advance_one(s, dt, *pair, model, state)
                } else {
                    BondOutcome::default()
                };
            }
        });
    let time = clock.time + dt; // the end of this step
    let mut stored = 0.0;
    for (k, out) in outcomes.iter().enumerate() {
        if !bonds.intact[k] {
            continue;
        }
        let (a, b) = bonds.pairs[k];
        if let Some(mode) = out.broke {
            bonds.intact[k] = false;
            bonds.intact_count -= 1;
            bonds.breaks[(mode == BreakMode::Shear) as usize] += 1;
            ledger.bond_failure += out.energy;
            commands.entity(bonds.entities[k]).despawn();
            breaks.0.push(BondBreak {
                step: clock.step + 1,
                time,
                bond: k as u32,
                particles: (a, b),
                position: out.centre,
                crack_angle: crack_angle(out.normal),
                mode,
                energy: out.energy,
            });
            continue;
        }
        stored += out.energy;
        let (a, b) = (a as usize, b as usize);
        store.force[a] -= out.force_b;
        store.force[b] += out.force_b;
        store.torque[a] += out.torque.0;
        store.torque[b] += out.torque.1;
    }
    bonds.strain_energy = stored;
    ledger.stored += stored;
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn crack_runs_perpendicular_to_the_bond() {
        assert!((crack_angle(Vector::X) - std::f64::consts::FRAC_PI_2).abs() < 1e-12);
        assert!(crack_angle(Vector::Y).abs() < 1e-12);
        assert!(crack_angle(-Vector::Y).abs() < 1e-12);
    }

    #[test]
    fn bond_centre_is_the_middle_of_the_gap() {
        let (n, arm_a, arm_b) = bond_frame(Vector::ZERO, 1.0, Vector::new(3.0, 0.0), 1.0);
        assert_eq!(n, Vector::X);
        assert_eq!(arm_a, Vector::new(1.5, 0.0));
        assert_eq!(arm_b, Vector::new(-1.5, 0.0));
    }
}
