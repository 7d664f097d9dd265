//! Neighbour maintenance both solvers share: the walls gathered into the solver arrays, the
//! Verlet list and the wall candidates rebuilt when half the skin is used up (histories
//! carried over), the force accumulators, and the reactions a partner receives.

use bevy_ecs::prelude::*;
use tribodem_contact_laws::ContactHistory;
use tribodem_core::*;
use tribodem_geometry::parallel::run_items;
use tribodem_geometry::{disc_half_plane, disc_segment, Vector, WallCandidate};

/// Copy the walls into the solver arrays.
pub fn gather_walls(mut walls_store: ResMut<WallStore>, walls: Query<&Wall>) {
    let nw = walls.iter().len();
    let ws = &mut *walls_store;
    if ws.shapes.len() != nw {
        ws.shapes.resize(
            nw,
            WallShape::Segment {
                start: Vector::ZERO,
                end: Vector::ZERO,
            },
        );
        ws.velocities.resize(nw, Vector::ZERO);
        ws.materials.resize(nw, 0);
        ws.displacement.resize(nw, Vector::ZERO);
        ws.displacement_at_build
            .resize(nw, Vector::splat(f64::INFINITY));
        ws.reaction.resize(nw, Vector::ZERO);
    }
    for wall in &walls {
        let k = wall.index as usize;
        ws.shapes[k] = wall.current_shape();
        ws.velocities[k] = wall.velocity;
        ws.materials[k] = wall.material;
        ws.displacement[k] = wall.displacement;
    }
}

/// Gap between a particle and a wall shape (m).
fn wall_gap(shape: &WallShape, x: Vector, r: f64) -> f64 {
    match *shape {
        WallShape::HalfPlane { point, normal } => -disc_half_plane(x, r, point, normal).overlap,
        WallShape::Segment { start, end } => {
            disc_segment(x, r, start, end).map_or(-r, |g| -g.overlap)
        }
    }
}

/// Rebuild the (particle, wall) candidates with a gap below `search_gap` (m: range + skin),
/// carrying history over.
///
/// The search runs in the particle list's blocks on the pool's threads (every particle
/// against every wall is a pass of its own size; BENCHMARKS.md, "Thresholds"); the blocks'
/// candidates are joined in particle order, so they do not depend on the thread count.
pub fn rebuild_wall_candidates(store: &ParticleStore, walls: &mut WallStore, search_gap: f64) {
    const BLOCK: usize = tribodem_geometry::neighbour::BUILD_BLOCK;
    let shapes = &walls.shapes;
    let starts: Vec<usize> = (0..store.len()).step_by(BLOCK).collect();
    let blocks = run_items(starts, super::parallel(store.len()), |lo| {
        let mut found = Vec::new();
        for i in lo..(lo + BLOCK).min(store.len()) {
            for (w, shape) in shapes.iter().enumerate() {
                if wall_gap(shape, store.position[i], store.radius[i]) < search_gap {
                    found.push(WallCandidate {
                        particle: i as u32,
                        wall: w as u32,
                    });
                }
            }
        }
        found
    });
    let candidates: Vec<WallCandidate> = blocks.concat();
    // merge: both lists are sorted by (particle, wall)
    let mut history = vec![ContactHistory::default(); candidates.len()];
    let (mut a, mut b) = (0, 0);
    while a < candidates.len() && b < walls.candidates.len() {
        match candidates[a].cmp(&walls.candidates[b]) {
            std::cmp::Ordering::Less => a += 1,
            std::cmp::Ordering::Greater => b += 1,
            std::cmp::Ordering::Equal => {
                history[a] = walls.history[b];
                a += 1;
                b += 1;
            }
        }
    }
    walls.force = vec![Vector::ZERO; candidates.len()];
    walls.candidates = candidates;
    walls.history = history;
    walls.displacement_at_build = walls.displacement.clone();
}

/// Rebuild the Verlet list when some particle or wall used up half the skin. The wall
/// candidates are rebuilt with it, with the particle list's skin and range.
pub fn update_neighbours(
    store: Res<ParticleStore>,
    mut contacts: ResMut<ContactStore>,
    mut walls: ResMut<WallStore>,
) {
    let half_skin2 = contacts.neighbours.drift_limit2();
    let walls_moved = walls
        .displacement
        .iter()
        .zip(&walls.displacement_at_build)
        .any(|(d, d0)| {
            tribodem_geometry::neighbour::moved_beyond((*d - *d0).length_squared(), half_skin2)
        });
    // the explicit first half-kick tests the drifted positions in its own pass
    let particles_moved = match contacts.drift_moved.take() {
        Some(moved) => moved,
        None => contacts.neighbours.needs_rebuild(&store.position),
    };
    if !(particles_moved || walls_moved) {
        return;
    }
    let c = &mut *contacts;
    // freed before the rebuild rather than resized after it: while the history is carried
    // over, two lists' worth of it is held, the run's moment of peak memory
    c.force = Vec::new();
    c.partner_torque = Vec::new();
    c.rebuild_list(&store.position, &store.radius);
    c.history = c.neighbours.carry_over(&c.history);
    c.neighbours.release_previous();
    c.allocate_contact_forces();
    rebuild_wall_candidates(&store, &mut walls, c.neighbours.search_gap());
}

/// Zero the force and torque accumulators.
pub fn clear_forces(mut store: ResMut<ParticleStore>) {
    let s = &mut *store;
    s.force.iter_mut().for_each(|f| *f = Vector::ZERO);
    s.torque.iter_mut().for_each(|t| *t = 0.0);
}

/// Force and torque (N, N·m) on particle p from the contacts in which it is the partner,
/// summed in contact-index order (so the sum does not depend on the thread count); for
/// solvers that add no reaction in their kernel (the contact dynamics solver). It reads the
/// reverse index, which the list builds only with `keep_incoming` (as the scenario builder
/// sets it for that solver); without it the sum is zero.
#[inline]
pub fn incoming_contact_force(contacts: &ContactStore, p: usize) -> (Vector, f64) {
    let n = &contacts.neighbours;
    if n.incoming_offsets.len() <= p + 1 {
        return (Vector::ZERO, 0.0);
    }
    let reactions = (
        contacts.force.as_slice(),
        contacts.partner_torque.as_slice(),
    );
    sum_reactions(reactions, &n.incoming_offsets, &n.incoming, p)
}

/// The sum over `list[offsets[p]..offsets[p + 1]]` of the reactions (minus the force on the
/// owner, N; the torque on the partner, N·m) found at those indices of `reactions`.
#[inline]
pub(crate) fn sum_reactions(
    (force, torque): (&[Vector], &[f64]),
    offsets: &[u32],
    list: &[u32],
    p: usize,
) -> (Vector, f64) {
    let (lo, hi) = match (offsets.get(p), offsets.get(p + 1)) {
        (Some(&lo), Some(&hi)) => (lo as usize, hi as usize),
        _ => return (Vector::ZERO, 0.0),
    };
    let mut f = Vector::ZERO;
    let mut t = 0.0;
    for &k in &list[lo..hi] {
        f -= force[k as usize];
        t += torque[k as usize];
    }
    (f, t)
}
