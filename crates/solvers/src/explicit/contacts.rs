//! Contact forces of the explicit solver.

use crate::shared::sum_reactions;
use bevy_ecs::prelude::*;
use tribodem_contact_laws::{ContactHistory, ContactResponse, ContactState};
use tribodem_core::*;
use tribodem_geometry::parallel::{run_items, split_at_bounds};
use tribodem_geometry::{
    cross, cross_scalar, disc_half_plane, disc_segment, Vector, WallCandidate,
};

#[derive(Clone, Copy, Default)]
struct Sums {
    stored: f64,
    friction: f64,
    damping: f64,
    contacts: u64,
}

impl Sums {
    fn add(self, o: Sums) -> Sums {
        Sums {
            stored: self.stored + o.stored,
            friction: self.friction + o.friction,
            damping: self.damping + o.damping,
            contacts: self.contacts + o.contacts,
        }
    }
}

/// Particle–particle contact forces: parallel over work items of consecutive owners (each
/// owner's contacts are contiguous; [`ContactStore::balanced_bounds`] gives the items about
/// equal work, [`run_items`] shares them out). A contact's reaction goes straight to its
/// partner when the partner is in the owner's item, and otherwise is added by the partner's
/// second half-kick ([`remote_contact_force`]); either way in a fixed order, whatever the
/// thread count.
///
/// Each work item then adds the particle–wall contacts of its particles ([`wall_kernel`]):
/// on the item's threads, not in a serial pass of their own (about 460 wall candidates per
/// step in the 20,000-disc bench took 19 µs a step on one thread). The walls' reactions are
/// summed in candidate order.
#[expect(
    clippy::too_many_arguments,
    reason = "a system: one parameter per resource it reads or writes"
)]
pub fn particle_contact_forces(
    config: Res<IntegratorConfig>,
    table: Res<PairTable>,
    groups: Res<ParticleGroups>,
    mut store: ResMut<ParticleStore>,
    mut contacts: ResMut<ContactStore>,
    mut walls: ResMut<WallStore>,
    mut ledger: ResMut<EnergyLedger>,
    bonds: Res<BondStore>,
) {
    let dt = config.dt;
    let n = store.len();
    let grouped = table.has_groups();
    let groups = &*groups;
    let ParticleStore {
        position,
        velocity,
        angular_velocity,
        radius,
        inverse_mass,
        mass,
        material,
        force,
        torque,
        ..
    } = &mut *store;
    let particle_bounds = contacts.item_bounds(n);
    let WallStore {
        shapes,
        velocities: wall_velocity,
        materials: wall_material,
        candidates,
        history: wall_history,
        force: wall_force,
        reaction,
        ..
    } = &mut *walls;
    // the candidates are sorted by particle: each item's are contiguous
    let wall_bounds: Vec<usize> = particle_bounds
        .iter()
        .map(|&p| candidates.partition_point(|c| (c.particle as usize) < p))
        .collect();
    let ContactStore {
        neighbours,
        history,
        force: pair_force,
        remote_bounds,
        remote_force,
        remote_torque,
        ..
    } = &mut *contacts;
    let contact_bounds: Vec<usize> = particle_bounds
        .iter()
        .map(|&p| neighbours.offsets.get(p).copied().unwrap_or(0) as usize)
        .collect();
    // the remote slots belong to the items of the list's last build, which are the kernel's
    // (`item_bounds`); should they not be, no item may be lost to a shorter split: the items
    // then keep no remote reactions, as a remote index of other items would not find them
    let no_remote_slots;
    let remote_bounds: &[usize] = if remote_bounds.len() == particle_bounds.len() {
        remote_bounds
    } else {
        no_remote_slots = vec![0; particle_bounds.len()];
        &no_remote_slots
    };
    let work: Vec<_> = split_at_bounds(force, &particle_bounds)
        .into_iter()
        .zip(split_at_bounds(torque, &particle_bounds))
        .zip(split_at_bounds(history, &contact_bounds))
        .zip(split_at_bounds(pair_force, &contact_bounds))
        .zip(
            split_at_bounds(remote_force, remote_bounds)
                .into_iter()
                .zip(split_at_bounds(remote_torque, remote_bounds)),
        )
        .zip(
            split_at_bounds(wall_history, &wall_bounds)
                .into_iter()
                .zip(split_at_bounds(wall_force, &wall_bounds)),
        )
        .enumerate()
        .collect();
    let table = &*table;
    let input = KernelInputs {
        position,
        velocity,
        angular_velocity,
        radius,
        inverse_mass,
        offsets: &neighbours.offsets,
        partners: &neighbours.partners,
        bonds: (!bonds.contact_bonds.offsets.is_empty()).then_some(&*bonds),
        dt,
    };
    let wall_input = WallInputs {
        shapes,
        velocities: wall_velocity,
        materials: wall_material,
        candidates,
        particles: &input,
        mass,
        material,
        table,
    };
    // one law for every pair (most scenarios): no material lookup per pair
    let uniform = table.uniform_law(material).map(|k| (k, table.ranges[k]));
    let builtin = uniform.and_then(|(k, range)| table.composed[k].as_ref().map(|l| (l, range)));
    let hooke = builtin.and_then(|(l, range)| l.as_hooke_history().map(|h| (h, range)));
    let lookup = |i: usize, j: usize| {
        uniform.unwrap_or_else(|| {
            let same = grouped && groups.same(i, j);
            let law = table.law_index(material[i], material[j], same);
            (law, table.ranges[law])
        })
    };
    let sums: Vec<(Sums, Vec<Sums>)> = run_items(
        work,
        super::parallel(n),
        |(c, (((((f_out, t_out), hist), pf), (rf, rt)), (wall_hist, wall_f)))| {
            let out = KernelOutputs {
                first_particle: particle_bounds[c],
                first_contact: contact_bounds[c],
                force: &mut *f_out,
                torque: &mut *t_out,
                history: hist,
                pair_force: pf,
                remote_force: rf,
                remote_torque: rt,
            };
            // three copies of the loop: with one built-in law it is called directly, so that
            // its response stays in registers (through the general `respond`, which may call
            // a user law's trait object, it went through memory); `gran/hooke/history` has a
            // response of its own, without the other models' terms (same bits; BENCHMARKS.md,
            // "Thresholds")
            let pairs = match (hooke, builtin) {
                (Some((law, range)), _) => contact_kernel(
                    &input,
                    out,
                    |_, _| (0, range),
                    |_, state, hist| law.respond(state, hist),
                ),
                (None, Some((law, range))) => contact_kernel(
                    &input,
                    out,
                    |_, _| (0, range),
                    |_, state, hist| law.respond(state, hist),
                ),
                (None, None) => contact_kernel(&input, out, lookup, |k, state, hist| {
                    table.respond(k, state, hist)
                }),
            };
            let item_walls = WallItem {
                first_candidate: wall_bounds[c],
                first_particle: particle_bounds[c],
                history: wall_hist,
                wall_force: wall_f,
                force: f_out,
                torque: t_out,
            };
            (pairs, wall_kernel(&wall_input, item_walls))
        },
    );

    // the remote contacts (partner in another item) are added per particle, in index
    // order, by the second half-kick (`remote_contact_force`), in the same pass
    let mut total = Sums::default();
    let mut wall_total = Sums::default();
    for (pairs, walls) in &sums {
        total = total.add(*pairs);
        wall_total = walls.iter().fold(wall_total, |a, b| a.add(*b));
    }
    reaction.iter_mut().for_each(|r| *r = Vector::ZERO);
    for (cand, f) in candidates.iter().zip(wall_force.iter()) {
        reaction[cand.wall as usize] -= *f;
    }
    ledger.stored = total.stored + wall_total.stored;
    ledger.friction += total.friction;
    ledger.friction += wall_total.friction;
    ledger.damping += total.damping;
    ledger.damping += wall_total.damping;
    ledger.contacts = total.contacts + wall_total.contacts;
}

/// The whole-run arrays the contact kernel reads, indexed by particle (and the list's rows).
struct KernelInputs<'a> {
    position: &'a [Vector],
    velocity: &'a [Vector],
    angular_velocity: &'a [f64],
    radius: &'a [f64],
    inverse_mass: &'a [f64],
    offsets: &'a [u32],
    partners: &'a [u32],
    /// The bonds, when some are contact bonds: a pair they hold is left to its bond.
    bonds: Option<&'a BondStore>,
    /// Time step (s).
    dt: f64,
}

/// One work item of the contact kernel: its owners' force and torque sums, its contacts'
/// histories and pair forces, and the reactions of its remote contacts (partner in another
/// item), in contact order.
struct KernelOutputs<'a> {
    first_particle: usize,
    first_contact: usize,
    force: &'a mut [Vector],
    torque: &'a mut [f64],
    history: &'a mut [ContactHistory],
    pair_force: &'a mut [Vector],
    remote_force: &'a mut [Vector],
    remote_torque: &'a mut [f64],
}

/// The contact kernel over one work item's owners. `law_of(i, j)` gives the pair's law index
/// and range (m), `respond(law, state, history)` its response.
#[inline(always)]
fn contact_kernel(
    input: &KernelInputs,
    out: KernelOutputs,
    law_of: impl Fn(usize, usize) -> (usize, f64),
    respond: impl Fn(usize, &ContactState, &mut ContactHistory) -> ContactResponse,
) -> Sums {
    let KernelInputs {
        position,
        velocity,
        angular_velocity,
        radius,
        inverse_mass,
        offsets,
        partners,
        bonds,
        dt,
    } = *input;
    let held = |i: usize, j: usize| bonds.is_some_and(|b| b.holds(i, j));
    let (p0, k0) = (out.first_particle, out.first_contact);
    let (f_out, t_out) = (out.force, out.torque);
    let (hist, pf) = (out.history, out.pair_force);
    let (rf, rt) = (out.remote_force, out.remote_torque);
    let mut slot = 0;
    let mut sums = Sums::default();
    for local_i in 0..f_out.len() {
        let i = p0 + local_i;
        let (xi, vi, wi, ri, inv_i) = (
            position[i],
            velocity[i],
            angular_velocity[i],
            radius[i],
            inverse_mass[i],
        );
        let mut fi = Vector::ZERO;
        let mut ti = 0.0;
        let (ka, kb) = (offsets[i] as usize, offsets[i + 1] as usize);
        let own = partners[ka..kb]
            .iter()
            .zip(&mut hist[ka - k0..kb - k0])
            .zip(&mut pf[ka - k0..kb - k0]);
        for ((&j, hist), pf) in own {
            let j = j as usize;
            // the partner's place in the item, if it is in it
            let local_j = j.checked_sub(p0).filter(|&lj| lj < f_out.len());
            let rj = radius[j];
            let d = xi - position[j];
            let dist2 = d.length_squared();
            let (law, range) = law_of(i, j);
            let reach = ri + rj + range;
            // a pair held by a contact bond has no contact law (PFC `linearcbond`): the bond
            // carries it, and the law starts afresh from the geometry when the bond breaks
            if dist2 >= reach * reach || dist2 == 0.0 || held(i, j) {
                *hist = ContactHistory::default();
                *pf = Vector::ZERO;
                if local_j.is_none() {
                    set_remote(rf, rt, &mut slot, Vector::ZERO, 0.0);
                }
                continue;
            }
            let dist = dist2.sqrt();
            let normal = d / dist;
            let overlap = ri + rj - dist;
            // Branch vectors of full radius, as LAMMPS `gran/*` (torque arm and ω × r):
            // with the overlap-midpoint arm (R − δ/2) the CO-4 rebound angle at 35°
            // is 0.8 % off the rigid-body limit; with R it is within 0.5 %.
            let bi = -normal * ri;
            let bj = normal * rj;
            let vrel =
                (vi + cross_scalar(wi, bi)) - (velocity[j] + cross_scalar(angular_velocity[j], bj));
            let state = ContactState {
                normal,
                overlap,
                relative_velocity: vrel,
                relative_angular_velocity: wi - angular_velocity[j],
                effective_radius: ri * rj / (ri + rj),
                effective_mass: effective_mass(inv_i, inverse_mass[j]),
                dt,
            };
            let r = respond(law, &state, hist);
            fi += r.force;
            ti += cross(bi, r.force) + r.rolling_torque;
            let tj = cross(bj, -r.force) - r.rolling_torque;
            *pf = r.force;
            match local_j {
                Some(lj) => {
                    f_out[lj] -= r.force;
                    t_out[lj] += tj;
                }
                None => set_remote(rf, rt, &mut slot, r.force, tj),
            }
            sums.stored += r.energy.stored;
            sums.friction += r.energy.friction;
            sums.damping += r.energy.damping;
            sums.contacts += (r.normal_force != 0.0 || overlap > 0.0) as u64;
        }
        f_out[local_i] += fi;
        t_out[local_i] += ti;
    }
    sums
}

/// Effective mass m* = 1/(1/m_i + 1/m_j) (kg) of a pair, given the inverse masses (1/kg,
/// zero for a fixed particle or a kinematic body). Between two such (both inverse masses
/// zero) it is taken as zero: neither moves under the contact's force, so a damping force
/// m*γv would only be an infinite reaction (and ∞·0 = NaN where γ = 0).
#[inline(always)]
fn effective_mass(inv_i: f64, inv_j: f64) -> f64 {
    let inv = inv_i + inv_j;
    if inv > 0.0 {
        1.0 / inv
    } else {
        0.0
    }
}

/// Keep a remote contact's force on the owner (N) and torque on the partner (N·m) in the
/// item's next remote slot.
#[inline(always)]
fn set_remote(rf: &mut [Vector], rt: &mut [f64], slot: &mut usize, force: Vector, torque: f64) {
    if let (Some(f), Some(t)) = (rf.get_mut(*slot), rt.get_mut(*slot)) {
        *f = force;
        *t = torque;
    }
    *slot += 1;
}

/// Force and torque (N, N·m) on particle p from the contacts whose owner is in another item
/// of [`particle_contact_forces`] (which added the others already), in contact-index order.
#[inline]
pub fn remote_contact_force(contacts: &ContactStore, p: usize) -> (Vector, f64) {
    let reactions = (
        contacts.remote_force.as_slice(),
        contacts.remote_torque.as_slice(),
    );
    sum_reactions(reactions, &contacts.remote_offsets, &contacts.remote, p)
}

/// What the wall contacts of a work item read: the walls, the candidates, the particles
/// (the kernel's arrays, and the masses and materials).
struct WallInputs<'a> {
    shapes: &'a [WallShape],
    /// Wall velocities (m/s).
    velocities: &'a [Vector],
    materials: &'a [u16],
    candidates: &'a [WallCandidate],
    particles: &'a KernelInputs<'a>,
    mass: &'a [f64],
    material: &'a [u16],
    table: &'a PairTable,
}

/// One work item's wall candidates (those of its particles) and its particles' sums.
struct WallItem<'a> {
    first_candidate: usize,
    first_particle: usize,
    history: &'a mut [ContactHistory],
    /// Force on the particle per candidate (N).
    wall_force: &'a mut [Vector],
    force: &'a mut [Vector],
    torque: &'a mut [f64],
}

/// The particle–wall contacts of one work item, in candidate order: each adds its force
/// and torque to its particle's sums; returns each candidate's energies (summed by the
/// caller in candidate order, as one serial pass did).
fn wall_kernel(input: &WallInputs, item: WallItem) -> Vec<Sums> {
    let WallItem {
        first_candidate,
        first_particle,
        history,
        wall_force,
        force,
        torque,
    } = item;
    let candidates = &input.candidates[first_candidate..first_candidate + history.len()];
    let mut sums = Vec::with_capacity(candidates.len());
    for ((cand, hist), wf) in candidates.iter().zip(history).zip(wall_force) {
        let (f, t, energy) = wall_contact(input, *cand, hist);
        let local = cand.particle as usize - first_particle;
        force[local] += f;
        torque[local] += t;
        *wf = f;
        sums.push(energy);
    }
    sums
}

/// One particle–wall contact: force on the particle (N), torque (N·m) and energies.
fn wall_contact(
    input: &WallInputs,
    cand: WallCandidate,
    hist: &mut ContactHistory,
) -> (Vector, f64, Sums) {
    let (i, w) = (cand.particle as usize, cand.wall as usize);
    let p = input.particles;
    let (x, r) = (p.position[i], p.radius[i]);
    let geometry = match input.shapes[w] {
        WallShape::HalfPlane { point, normal } => Some(disc_half_plane(x, r, point, normal)),
        WallShape::Segment { start, end } => disc_segment(x, r, start, end),
    };
    let table = input.table;
    let law = table.law_index(input.material[i], input.materials[w], false);
    let Some(g) = geometry.filter(|g| g.overlap > -table.ranges[law]) else {
        *hist = ContactHistory::default();
        return (Vector::ZERO, 0.0, Sums::default());
    };
    let arm = -g.normal * r;
    let w_i = p.angular_velocity[i];
    let vrel = p.velocity[i] + cross_scalar(w_i, arm) - input.velocities[w];
    let state = ContactState {
        normal: g.normal,
        overlap: g.overlap,
        relative_velocity: vrel,
        relative_angular_velocity: w_i,
        effective_radius: r,
        // a fixed or driven body against a wall too: its own mass for the damping
        // (its infinite contact mass would make a dashpot NaN)
        effective_mass: input.mass[i],
        dt: p.dt,
    };
    let resp = table.respond(law, &state, hist);
    let torque = cross(arm, resp.force) + resp.rolling_torque;
    let sums = Sums {
        stored: resp.energy.stored,
        friction: resp.energy.friction,
        damping: resp.energy.damping,
        contacts: (resp.normal_force != 0.0 || g.overlap > 0.0) as u64,
    };
    (resp.force, torque, sums)
}

/// Reactions on rigid bodies (their contact force) and walls, for servos and the recording.
/// The work that kinematic bodies and moving walls do on the particles over the step is
/// booked here as external work, with the trapezoid of the old and new reactions:
/// W += −½(R_old + R_new) · v h.
pub fn measure_reactions(
    config: Res<IntegratorConfig>,
    store: Res<ParticleStore>,
    contacts: Res<ContactStore>,
    walls_store: Res<WallStore>,
    mut ledger: ResMut<EnergyLedger>,
    mut bodies: Query<(&ParticleId, &mut Reaction), (With<RigidBody>, Without<Wall>)>,
    mut walls: Query<(&Wall, &mut Reaction), Without<RigidBody>>,
) {
    let h = config.dt;
    let mut work = 0.0;
    for (id, mut r) in &mut bodies {
        let i = id.0 as usize;
        let new = store.force[i] + remote_contact_force(&contacts, i).0;
        if !store.motion[i].is_free() {
            work -= 0.5 * (r.0 + new).dot(store.velocity[i]) * h;
        }
        r.0 = new;
    }
    for (wall, mut r) in &mut walls {
        let new = walls_store
            .reaction
            .get(wall.index as usize)
            .copied()
            .unwrap_or(Vector::ZERO);
        work -= 0.5 * (r.0 + new).dot(wall.velocity) * h;
        r.0 = new;
    }
    ledger.external_work += work;
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn effective_mass_of_two_immovable_particles_is_zero() {
        assert_eq!(effective_mass(0.5, 0.5), 1.0);
        assert_eq!(effective_mass(0.0, 0.25), 4.0);
        assert_eq!(effective_mass(0.0, 0.0), 0.0);
    }
}
