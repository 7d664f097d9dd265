//! Resources: configuration (`…Config`), stores of solver arrays (`…Store`), tables (`…Table`).

use bevy_ecs::prelude::*;
use std::sync::Arc;
use tribodem_contact_laws::{
    BondModel, BondState, BreakMode, ContactHistory, ContactLaw, ContactResponse, ContactState,
};
use tribodem_geometry::{NeighbourList, Vector, WallCandidate};
use tribodem_materials::Material;

/// Shape of the particles in the plane.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum ParticleShape {
    /// Discs (cylinders) of out-of-plane thickness t (m): m = ρπr²t, I = ½mr².
    Disc {
        /// Out-of-plane thickness t (m).
        thickness: f64,
    },
    /// Spheres held in the plane: m = (4/3)ρπr³, I = (2/5)mr² (Chung & Ooi tests).
    Sphere,
}

impl ParticleShape {
    /// Mass (kg) of a particle of radius r (m) and density ρ (kg/m³).
    pub fn mass(&self, radius: f64, density: f64) -> f64 {
        match self {
            ParticleShape::Disc { thickness } => {
                density * std::f64::consts::PI * radius * radius * thickness
            }
            ParticleShape::Sphere => density * 4.0 / 3.0 * std::f64::consts::PI * radius.powi(3),
        }
    }

    /// Moment of inertia (kg·m²) of a particle of mass m (kg) and radius r (m).
    pub fn inertia(&self, mass: f64, radius: f64) -> f64 {
        match self {
            ParticleShape::Disc { .. } => 0.5 * mass * radius * radius,
            ParticleShape::Sphere => 0.4 * mass * radius * radius,
        }
    }

    /// Out-of-plane thickness for stresses and line loads (m); 2r-free unit for spheres.
    pub fn thickness(&self) -> Option<f64> {
        match self {
            ParticleShape::Disc { thickness } => Some(*thickness),
            ParticleShape::Sphere => None,
        }
    }
}

/// Settings of the explicit integrator (velocity Verlet).
#[derive(Resource, Clone, Debug, PartialEq)]
pub struct IntegratorConfig {
    /// Time step h (s).
    pub dt: f64,
    /// Gravitational acceleration (m/s²).
    pub gravity: Vector,
    /// Cundall local damping coefficient α (PFC `ball damp`), 0 ≤ α < 1: each force component
    /// is reduced by α|F| against the velocity.
    pub local_damping: f64,
    /// Global viscous damping rate c (1/s): F −= c m v.
    pub viscous_damping: f64,
    /// Mass-scaling factor applied to every mass and inertia (1 = none).
    pub mass_scaling: f64,
    /// Particle shape (disc or sphere).
    pub shape: ParticleShape,
}

/// Step counter and simulated time.
#[derive(Resource, Clone, Copy, Debug, Default, PartialEq)]
pub struct SimulationClock {
    /// Steps completed.
    pub step: u64,
    /// Simulated time (s).
    pub time: f64,
}

/// Materials by index; a wall may be rigid (no term in E*).
#[derive(Resource, Clone, Debug, Default)]
pub struct MaterialTable {
    /// Materials; index = [`crate::MaterialIndex`].
    pub materials: Vec<Material>,
    /// Whether each entry is a rigid counter-face.
    pub rigid: Vec<bool>,
}

impl MaterialTable {
    /// Index of a material by name.
    pub fn index_of(&self, name: &str) -> Option<u16> {
        self.materials
            .iter()
            .position(|m| m.name == name)
            .map(|i| i as u16)
    }
}

/// Which law acts between each pair of materials, and, where the scenario gives laws per
/// group relation, between two particles of the same group.
#[derive(Resource, Clone, Debug, Default)]
pub struct PairTable {
    /// Number of materials M.
    pub count: usize,
    /// M×M indices into `laws` (symmetric): particles of different groups, and walls.
    pub table: Vec<u16>,
    /// M×M indices into `laws` for two particles of the same group; empty when the scenario
    /// has no per-group laws (then `table` serves every pair).
    pub same_group: Vec<u16>,
    /// The laws.
    pub laws: Vec<Arc<dyn ContactLaw>>,
    /// Copies of the built-in laws (None for user laws), indexed like `laws`.
    pub composed: Vec<Option<tribodem_contact_laws::ComposedLaw>>,
    /// Distance (m) at which each law acts across a gap (its `range()`), indexed like `laws`,
    /// so the hot loop needs no virtual call to reject a far candidate.
    pub ranges: Vec<f64>,
}

impl PairTable {
    /// Whether some pair has a law of its own for particles of the same group.
    #[inline]
    pub fn has_groups(&self) -> bool {
        !self.same_group.is_empty()
    }

    /// Index into `laws` of the law between materials a and b (for particles of the same
    /// group when `same_group`): solvers look it up once per contact and pass it on.
    #[inline]
    pub fn law_index(&self, a: u16, b: u16, same_group: bool) -> usize {
        let i = a as usize * self.count + b as usize;
        if same_group && self.has_groups() {
            self.same_group[i] as usize
        } else {
            self.table[i] as usize
        }
    }

    /// The index of the law that acts between every pair of particles, where one does: all
    /// the particles are of one material (`material` holds each particle's) and there are no
    /// per-group laws, as in most scenarios. Walls' materials do not count. The contact kernel
    /// then looks up no materials per pair. The scan reads 2 B per particle, once per step
    /// (the kernel reads hundreds per particle); it tests blocks of 256 without a branch per
    /// particle, so that it vectorises (with an early exit per particle it took 1.5 % of a
    /// two-thread settling run, on one thread while the other waited).
    pub fn uniform_law(&self, material: &[u16]) -> Option<usize> {
        let first = *material.first()?;
        let one_material = material
            .chunks(256)
            .all(|block| block.iter().fold(0, |differ, &m| differ | (m ^ first)) == 0);
        (one_material && !self.has_groups()).then(|| self.law_index(first, first, false))
    }

    /// The law between materials a and b (particles of different groups, or a wall).
    #[inline]
    pub fn law(&self, a: u16, b: u16) -> &dyn ContactLaw {
        &*self.laws[self.law_index(a, b, false)]
    }

    /// Response of law `k` (see [`PairTable::law_index`]): built-in laws are called
    /// statically (inlined into the solver loop), user laws through their trait object.
    #[inline(always)]
    pub fn respond(
        &self,
        k: usize,
        state: &ContactState,
        history: &mut ContactHistory,
    ) -> ContactResponse {
        match &self.composed[k] {
            Some(law) => law.respond(state, history),
            None => self.laws[k].response(state, history),
        }
    }

    /// Fill `ranges` and `composed` from the laws (call after changing `laws`).
    pub fn update_ranges(&mut self) {
        self.composed = self.laws.iter().map(|l| l.as_composed().cloned()).collect();
        self.ranges = self.laws.iter().map(|l| l.range()).collect();
    }

    /// Largest distance at which any law acts across a gap (m).
    pub fn max_range(&self) -> f64 {
        self.laws.iter().map(|l| l.range()).fold(0.0, f64::max)
    }
}

/// Contiguous per-particle arrays indexed by [`crate::ParticleId`]: the solver's working copy.
/// Components changed by anyone else are gathered in at the start of a step, and the state is
/// written back to the components at the end of it wherever someone can look (see
/// [`ComponentSync`]), so the components are the truth between `step` and `run` calls and for
/// every system of the user's.
#[derive(Resource, Clone, Debug, Default)]
pub struct ParticleStore {
    /// Positions (m).
    pub position: Vec<Vector>,
    /// Velocities (m/s).
    pub velocity: Vec<Vector>,
    /// Orientations (rad).
    pub angle: Vec<f64>,
    /// Angular velocities (rad/s).
    pub angular_velocity: Vec<f64>,
    /// Radii (m).
    pub radius: Vec<f64>,
    /// Masses (kg).
    pub mass: Vec<f64>,
    /// Moments of inertia (kg·m²).
    pub inertia: Vec<f64>,
    /// How each particle moves.
    pub motion: Vec<crate::Motion>,
    /// Applied force of a `Drive::Force` body (N), zero otherwise; empty while no particle
    /// has had one (most runs: 16 B per particle saved). Read with [`Self::applied`] or
    /// `applied.get(i)`, written with [`Self::set_applied`].
    pub applied: Vec<Vector>,
    /// 1 / the mass seen by contacts (1/kg): 1 / mass for free particles, 0 for fixed and
    /// kinematic ones (an infinite mass).
    pub inverse_mass: Vec<f64>,
    /// 1 / the moment of inertia (1/(kg·m²)) of free particles, 0 for the others: the
    /// half-kicks multiply by it (a division per particle and half-kick saved).
    pub inverse_inertia: Vec<f64>,
    /// Material indices.
    pub material: Vec<u16>,
    /// Force on each particle (N). Between steps: the total of the last step (contacts,
    /// bonds, gravity, applied and damping), which the first half-kick uses and the particle
    /// frames record. During a step, from the first half-kick (which zeroes it) to the
    /// second: the contact and bond forces summed so far. One array for both (and one for
    /// the torques) saves 24 B per particle and a stream of memory in both half-kicks.
    pub force: Vec<Vector>,
    /// Torque on each particle (N·m), as `force`: the total between steps, the contact and
    /// bond torques during one.
    pub torque: Vec<f64>,
}

impl ParticleStore {
    /// Set how particle i moves, keeping the contact masses consistent.
    pub fn set_motion(&mut self, i: usize, motion: crate::Motion) {
        self.motion[i] = motion;
        let free = motion.is_free();
        self.inverse_mass[i] = if free { 1.0 / self.mass[i] } else { 0.0 };
        self.inverse_inertia[i] = if free { 1.0 / self.inertia[i] } else { 0.0 };
    }

    /// The applied force on particle i (N).
    #[inline]
    pub fn applied(&self, i: usize) -> Vector {
        self.applied.get(i).copied().unwrap_or(Vector::ZERO)
    }

    /// Set the applied force on particle i (N); the array is allocated at the first non-zero.
    pub fn set_applied(&mut self, i: usize, force: Vector) {
        if self.applied.is_empty() && force != Vector::ZERO {
            self.applied = vec![Vector::ZERO; self.len()];
        }
        if let Some(a) = self.applied.get_mut(i) {
            *a = force;
        }
    }

    /// Number of particles.
    pub fn len(&self) -> usize {
        self.position.len()
    }

    /// Whether there are none.
    pub fn is_empty(&self) -> bool {
        self.position.is_empty()
    }

    /// Resize every array to n particles.
    pub fn resize(&mut self, n: usize) {
        self.position.resize(n, Vector::ZERO);
        self.velocity.resize(n, Vector::ZERO);
        self.angle.resize(n, 0.0);
        self.angular_velocity.resize(n, 0.0);
        self.radius.resize(n, 0.0);
        self.mass.resize(n, 0.0);
        self.inertia.resize(n, 0.0);
        self.motion.resize(n, crate::Motion::Free);
        if !self.applied.is_empty() {
            self.applied.resize(n, Vector::ZERO);
        }
        self.inverse_mass.resize(n, 0.0);
        self.inverse_inertia.resize(n, 0.0);
        self.material.resize(n, 0);
        self.force.resize(n, Vector::ZERO);
        self.torque.resize(n, 0.0);
    }
}

/// Per-contact data of particle–particle contacts, aligned with the neighbour list.
#[derive(Resource, Clone, Debug, Default)]
pub struct ContactStore {
    /// The Verlet list of candidate pairs.
    pub neighbours: NeighbourList,
    /// History of each candidate pair.
    pub history: Vec<ContactHistory>,
    /// Force on the owner of each pair this step (N); the partner gets the opposite.
    pub force: Vec<Vector>,
    /// Torque on the partner of each pair this step (N·m); only with the reverse index
    /// ([`NeighbourList::keep_incoming`]: the contact dynamics solver), empty otherwise (the
    /// explicit kernel gives a partner in the owner's own work item its torque directly, and
    /// keeps the others' in `remote_torque`).
    pub partner_torque: Vec<f64>,
    /// Particle bounds of the explicit contact kernel's work items for the current list:
    /// item c owns particles `kernel_bounds[c]..kernel_bounds[c + 1]` (see
    /// [`ContactStore::balanced_bounds`]).
    pub kernel_bounds: Vec<usize>,
    /// `remote[remote_offsets[p]..remote_offsets[p + 1]]` are the remote slots, ascending,
    /// of the contacts in which p is the partner and the owner lies in another kernel work
    /// item: the explicit kernel adds a contact's reaction to a partner in the owner's own
    /// item directly, and these later, per particle (see [`ContactStore::rebuild_list`]).
    pub remote_offsets: Vec<u32>,
    /// See `remote_offsets`.
    pub remote: Vec<u32>,
    /// The remote contacts' slots, in contact order: item c's are
    /// `remote_bounds[c]..remote_bounds[c + 1]`, so that the kernel's items write their own.
    pub remote_bounds: Vec<usize>,
    /// Force on the owner of each remote contact this step (N), by slot.
    pub remote_force: Vec<Vector>,
    /// Torque on the partner of each remote contact this step (N·m), by slot.
    pub remote_torque: Vec<f64>,
    /// Whether some particle moved more than half the skin since the list's last build, as
    /// a solver's drift found this step while it moved them (the explicit first half-kick);
    /// `None`: not tested, the neighbour search tests itself. Taken by the search.
    pub drift_moved: Option<bool>,
}

impl ContactStore {
    /// At most this many work items in the explicit contact kernel: 16 keep two threads busy
    /// to the end of the loop, and long items keep most partners in their owner's item.
    const KERNEL_ITEMS: usize = 16;
    /// The share of each of the kernel's work items (when it has all of them): smallest in
    /// the middle, where the calling thread, which takes items from the front, meets the
    /// others, which take them from the back ([`tribodem_geometry::parallel::run_items`]),
    /// so that the loop ends on short items.
    const KERNEL_SHARES: [u32; 16] = [4, 4, 3, 3, 2, 2, 1, 1, 1, 1, 2, 2, 3, 3, 4, 4];
    /// At least this many particles per work item (fewer items for small systems).
    const KERNEL_MIN_PARTICLES: usize = 512;
    /// From this many particles on, the items find their remote contacts in parallel (the
    /// explicit solver's per-step loops start at the same count).
    const REMOTE_PARALLEL_FROM: usize = 4096;

    /// Particle bounds of the explicit kernel's work items for n particles whose candidate
    /// pairs start at `offsets` (the list's row offsets, n + 1 of them): consecutive
    /// particles, split so that each item has about the same particles plus candidate
    /// pairs. A settling pile has its contacts at the bottom, in the low indices: split by
    /// particles alone, the first items carried up to 3.4 times the mean's pairs, and one
    /// thread ran the last of them while the other waited. The bounds depend on the list
    /// alone, so the sums do not depend on the thread count.
    pub fn balanced_bounds(offsets: &[u32], n: usize) -> Vec<usize> {
        let items = n
            .div_ceil(Self::KERNEL_MIN_PARTICLES)
            .clamp(1, Self::KERNEL_ITEMS);
        let shares: Vec<u128> = if items == Self::KERNEL_ITEMS {
            Self::KERNEL_SHARES.iter().map(|&s| s as u128).collect()
        } else {
            vec![1; items]
        };
        let all_shares: u128 = shares.iter().sum();
        let pairs = |p: usize| {
            if offsets.len() == n + 1 {
                offsets[p] as usize
            } else {
                0
            }
        };
        let weight = |p: usize| (p + pairs(p)) as u128;
        let total = weight(n);
        let mut bounds: Vec<usize> = (0..items)
            .map(|c| {
                let before: u128 = shares[..c].iter().sum();
                let target = total * before / all_shares;
                // weight(p) increases strictly with p
                let (mut lo, mut hi) = (0, n);
                while lo < hi {
                    let mid = (lo + hi) / 2;
                    if weight(mid) < target {
                        lo = mid + 1;
                    } else {
                        hi = mid;
                    }
                }
                lo
            })
            .collect();
        bounds.push(n);
        bounds
    }

    /// The kernel's work-item bounds for n particles: those of the last rebuild, or (before
    /// any, or if n changed since) the same split computed now.
    pub fn item_bounds(&self, n: usize) -> Vec<usize> {
        match self.kernel_bounds.last() {
            Some(&last) if last == n => self.kernel_bounds.clone(),
            _ => Self::balanced_bounds(&self.neighbours.offsets, n),
        }
    }

    /// Rebuild the Verlet list at these positions, the kernel's work items and the
    /// remote-contact index that go with it (histories, forces and torques are the caller's).
    pub fn rebuild_list(&mut self, position: &[Vector], radius: &[f64]) {
        let n = position.len();
        self.neighbours.build(position, radius);
        self.kernel_bounds = Self::balanced_bounds(&self.neighbours.offsets, n);
        self.rebuild_remote(n);
    }

    /// Zeroed per-contact force arrays for the current list: `force`, and `partner_torque`
    /// where the reverse index is kept. (Allocated zeroed rather than filled: the kernel's
    /// threads first touch their pages.)
    pub fn allocate_contact_forces(&mut self) {
        let m = self.neighbours.len();
        self.force = bytemuck::zeroed_vec(m);
        self.partner_torque = if self.neighbours.keep_incoming {
            vec![0.0; m]
        } else {
            Vec::new()
        };
    }

    /// A counting sort by partner of the contacts whose owner lies in another work item:
    /// ascending slot (contact order) within each partner. Each item finds its own remote
    /// contacts on the pool's threads; only the sort of those (the remote contacts alone) is
    /// serial.
    fn rebuild_remote(&mut self, n: usize) {
        let list = &self.neighbours;
        let items: Vec<(usize, usize)> = self
            .kernel_bounds
            .windows(2)
            .map(|w| (w[0], w[1]))
            .collect();
        let found: Vec<Vec<(u32, u32)>> = tribodem_geometry::parallel::run_items(
            items,
            n >= Self::REMOTE_PARALLEL_FROM,
            |(lo, hi)| {
                let (ka, kb) = (list.offsets[lo] as usize, list.offsets[hi] as usize);
                (ka..kb)
                    .filter_map(|k| {
                        let p = list.partners[k] as usize;
                        (p < lo || p >= hi).then_some((k as u32, p as u32))
                    })
                    .collect()
            },
        );
        self.remote_bounds.clear();
        self.remote_bounds.push(0);
        for item in &found {
            self.remote_bounds
                .push(self.remote_bounds[self.remote_bounds.len() - 1] + item.len());
        }
        let remote_pairs = || found.iter().flatten();
        self.remote_offsets.clear();
        self.remote_offsets.resize(n + 1, 0);
        for &(_, p) in remote_pairs() {
            self.remote_offsets[p as usize + 1] += 1;
        }
        for p in 0..n {
            self.remote_offsets[p + 1] += self.remote_offsets[p];
        }
        let mut cursor: Vec<u32> = self.remote_offsets[..n].to_vec();
        self.remote.clear();
        self.remote.resize(self.remote_offsets[n] as usize, 0);
        for (slot, &(_, p)) in remote_pairs().enumerate() {
            let place = &mut cursor[p as usize];
            self.remote[*place as usize] = slot as u32;
            *place += 1;
        }
        let slots = self.remote.len();
        self.remote_force = vec![Vector::ZERO; slots];
        self.remote_torque = vec![0.0; slots];
    }
}

/// Walls as solver arrays, and the (particle, wall) candidates of the last rebuild.
#[derive(Resource, Clone, Debug, Default)]
pub struct WallStore {
    /// Current shapes.
    pub shapes: Vec<crate::WallShape>,
    /// Current velocities (m/s).
    pub velocities: Vec<Vector>,
    /// Material indices.
    pub materials: Vec<u16>,
    /// Displacement of each wall at the last rebuild (m).
    pub displacement_at_build: Vec<Vector>,
    /// Current displacement (m).
    pub displacement: Vec<Vector>,
    /// Candidates (sorted by particle, then wall).
    pub candidates: Vec<WallCandidate>,
    /// History per candidate.
    pub history: Vec<ContactHistory>,
    /// Force on the particle per candidate this step (N).
    pub force: Vec<Vector>,
    /// Force the particles exert on each wall this step (N).
    pub reaction: Vec<Vector>,
}

/// The energy budget (J). At every step
/// kinetic + stored + friction + damping + local_damping + bond_failure − external_work
/// stays at its
/// initial value up to the integration error.
#[derive(Resource, Clone, Copy, Debug, Default, PartialEq)]
pub struct EnergyLedger {
    /// Kinetic energy of free particles, translational + rotational.
    pub kinetic: f64,
    /// Rotational part of `kinetic`.
    pub rotational: f64,
    /// Elastic energy stored in contacts and bonds now.
    pub stored: f64,
    /// Cumulative energy dissipated by Coulomb sliding and rolling slip.
    pub friction: f64,
    /// Cumulative energy dissipated by contact dashpots.
    pub damping: f64,
    /// Cumulative energy dissipated by local and viscous (global) damping.
    pub local_damping: f64,
    /// Cumulative strain energy released by bonds when they broke.
    pub bond_failure: f64,
    /// Cumulative work done on the particles by gravity, walls, drives and applied forces.
    pub external_work: f64,
    /// Number of contacts with positive overlap (or active cohesion) this step.
    pub contacts: u64,
}

impl EnergyLedger {
    /// kinetic + stored + dissipated − external work (J).
    pub fn balance(&self) -> f64 {
        self.kinetic
            + self.stored
            + self.friction
            + self.damping
            + self.local_damping
            + self.bond_failure
            - self.external_work
    }
}

/// What the inertial number of a driven body needs (set at build).
///
/// I = γ̇ d √(ρ/p) (GDR MiDi 2004), with γ̇ = |v_body| / R_body, d the mean grain diameter, ρ
/// the grain density (after mass scaling) and p = |F| / (2 R_body t) the mean stress under
/// the body (t = disc thickness; 2 R_body for spheres). I ≪ 1e-3 is quasi-static.
#[derive(Resource, Clone, Copy, Debug, Default, PartialEq)]
pub struct InertialNumberInputs {
    /// Mean grain diameter d (m).
    pub mean_diameter: f64,
    /// Grain density ρ after mass scaling (kg/m³).
    pub density: f64,
    /// Out-of-plane length t over which a body's force spreads (m).
    pub thickness: f64,
}

impl InertialNumberInputs {
    /// Inertial number of a body of radius `radius` (m) moving at `speed` (m/s) against a
    /// force of magnitude `force` (N); 0 without force.
    pub fn inertial_number(&self, radius: f64, speed: f64, force: f64) -> f64 {
        if force <= 0.0 || radius <= 0.0 {
            return 0.0;
        }
        let pressure = force / (2.0 * radius * self.thickness);
        speed / radius * self.mean_diameter * (self.density / pressure).sqrt()
    }
}

/// The bonds as solver arrays, indexed by [`crate::Bond::index`]. A broken bond keeps its
/// slot (its entity is despawned) so indices stay stable.
#[derive(Resource, Clone, Debug, Default)]
pub struct BondStore {
    /// The two particles of each bond (a < b).
    pub pairs: Vec<(u32, u32)>,
    /// Each bond's model and parameters.
    pub models: Vec<BondModel>,
    /// Forces and moment each bond carries now.
    pub states: Vec<BondState>,
    /// Whether each bond is intact.
    pub intact: Vec<bool>,
    /// Whether each bond belongs to the weak family (PFC strong/weak split).
    pub weak: Vec<bool>,
    /// Entity of each bond (despawned when it breaks).
    pub entities: Vec<Entity>,
    /// Intact bonds now.
    pub intact_count: u64,
    /// Breaks so far, in tension and in shear.
    pub breaks: [u64; 2],
    /// Strain energy stored in the intact bonds now (J).
    pub strain_energy: f64,
    /// The contact bonds of each particle, for the contact kernel, which leaves a pair held
    /// by an intact contact bond to the bond (see [`BondStore::holds`]).
    pub contact_bonds: ContactBondIndex,
}

/// The contact bonds of each particle: `entries[offsets[p]..offsets[p + 1]]` are (partner,
/// bond index) of p's contact bonds, both ends listed; empty when the run has none.
#[derive(Clone, Debug, Default)]
pub struct ContactBondIndex {
    /// Row starts, one per particle and one past the end (or empty).
    pub offsets: Vec<u32>,
    /// (partner, bond index) per row.
    pub entries: Vec<(u32, u32)>,
}

impl BondStore {
    /// Index the contact bonds of `particles` particles by particle (after the bonds are
    /// installed; the index does not change when bonds break: `intact` says which hold).
    pub fn index_contact_bonds(&mut self, particles: usize) {
        let contact: Vec<usize> = (0..self.models.len())
            .filter(|&k| matches!(self.models[k], BondModel::Contact(_)))
            .collect();
        if contact.is_empty() {
            self.contact_bonds = ContactBondIndex::default();
            return;
        }
        let mut count = vec![0u32; particles + 1];
        for &k in &contact {
            let (a, b) = self.pairs[k];
            count[a as usize + 1] += 1;
            count[b as usize + 1] += 1;
        }
        for p in 0..particles {
            count[p + 1] += count[p];
        }
        let mut next = count.clone();
        let mut entries = vec![(0, 0); 2 * contact.len()];
        for &k in &contact {
            let (a, b) = self.pairs[k];
            for (p, q) in [(a, b), (b, a)] {
                entries[next[p as usize] as usize] = (q, k as u32);
                next[p as usize] += 1;
            }
        }
        self.contact_bonds = ContactBondIndex {
            offsets: count,
            entries,
        };
    }

    /// Whether particles `i` and `j` are held by an intact contact bond: then the bond
    /// carries their whole force and their contact law is off (PFC `linearcbond`).
    #[inline]
    pub fn holds(&self, i: usize, j: usize) -> bool {
        let index = &self.contact_bonds;
        let (Some(&lo), Some(&hi)) = (index.offsets.get(i), index.offsets.get(i + 1)) else {
            return false;
        };
        index.entries[lo as usize..hi as usize]
            .iter()
            .any(|&(q, k)| q as usize == j && self.intact[k as usize])
    }
}

/// A bond break (a crack, in PFC's counting): one record per break.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BondBreak {
    /// Step of the break.
    pub step: u64,
    /// Time (s).
    pub time: f64,
    /// Bond index.
    pub bond: u32,
    /// The two particles.
    pub particles: (u32, u32),
    /// Where: the bond centre (m).
    pub position: Vector,
    /// Crack orientation (rad, in (−π/2, π/2]): the direction perpendicular to the line
    /// joining the two particles (P&C 2004; the TBC study, section 4.2).
    pub crack_angle: f64,
    /// Tension or shear.
    pub mode: BreakMode,
    /// Strain energy the bond released (J).
    pub energy: f64,
}

/// Breaks of the current step, for the recorder (cleared each step).
#[derive(Resource, Clone, Debug, Default)]
pub struct BondBreaks(pub Vec<BondBreak>);

/// The group of each particle, indexed by [`crate::ParticleId`] (e.g. the column of a columnar
/// coating; 0 for particles outside any group). Pair laws may differ between particles of the
/// same group and of different groups. Empty when no particle has a group.
#[derive(Resource, Clone, Debug, Default, PartialEq)]
pub struct ParticleGroups(pub Vec<u32>);

impl ParticleGroups {
    /// Whether particles i and j belong to the same (non-zero) group.
    #[inline]
    pub fn same(&self, i: usize, j: usize) -> bool {
        match (self.0.get(i), self.0.get(j)) {
            (Some(&a), Some(&b)) => a != 0 && a == b,
            _ => false,
        }
    }
}

/// When the solver mirrors its arrays into the particle components, and looks for edits to
/// them. The scenario builder inserts it with the number of systems it scheduled; without it
/// every step mirrors.
///
/// Mirroring every particle each step (copying seven components and scanning their change
/// ticks) cost about a third of a step on the 20,000-disc benchmark. The built-in systems
/// read the solver's arrays and only the rigid bodies' components, which are mirrored every
/// step; the particles are mirrored where someone can look: the first and last step of
/// [`crate::Simulation::run`], every [`crate::Simulation::step`], the steps that record a
/// particle frame, and every step once the schedule holds systems beyond the built-in ones.
#[derive(Resource, Clone, Copy, Debug, PartialEq, Eq)]
pub struct ComponentSync {
    /// Systems in the schedule as built; more means systems of the user's.
    pub builtin_systems: usize,
    /// Mirror the particles in the step about to run.
    pub this_step: bool,
}

impl ComponentSync {
    /// For a schedule of `builtin_systems` systems, mirroring the first step.
    pub fn new(builtin_systems: usize) -> Self {
        Self {
            builtin_systems,
            this_step: true,
        }
    }
}

#[cfg(test)]
mod tests;
