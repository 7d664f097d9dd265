//! Wear measurements of a ball-on-flat reciprocating test on a bonded coating (the TBC
//! study, sections 3–4), as a system in the `Measure` set.
//!
//! Every step, on `/wear`: the ball's friction and normal forces, their ratio, and the cycle.
//! At the end of every cycle (one stroke forward and one back, from the ball's
//! `reciprocating` drive), on `/wear/cycles` and in [`WearProbe::cycles`]:
//! * `cof_force_ratio`: mean |F_t| / mean |F_n| over the cycle's sliding;
//! * `cof_energy`: energy dissipated physically over the cycle (friction, contact damping,
//!   bond failure) / (mean F_n × sliding distance), friction from energy; the local
//!   (numerical) damping is left out and reported beside it: `numerical_dissipation`, its
//!   share of the frictional dissipation `numerical_share`, and `numerical_flag` where that
//!   share exceeds [`NUMERICAL_SHARE_LIMIT`] (the energy COF then rests on a numerical
//!   term as large as a physical one);
//! * `loss_factor`: that dissipated energy / the energy stored at the cycle's end (bond and
//!   contact strain, kinetic): Q1/Q2 of the study's eq. 21 (its eq. 20, which turns the loss
//!   factor into a friction coefficient, is not legible in our copy);
//! * new cracks by mode, cumulative cracks and bond-failure energy;
//! * wear depth: the largest drop of the surface (bins one coating diameter wide) below the
//!   coating's height at the start, counting only particles still bonded to the bulk; where
//!   the coating is worn through, the layer below is the surface;
//! * debris: particles not in the largest bonded cluster, their count, clusters, mass, and
//!   how many lie in the track;
//! * the depth below the surface of the largest lateral (along the sliding) inter-particle
//!   force in the coating under the ball, at the cycle's end, beside the Hertz line-contact
//!   prediction for the depth of the largest subsurface shear, 0.786 b (docs/VALIDATION.md §3.2);
//! * in the first cycle, `loaded`: the same depth when the ball first holds its target load,
//!   before sliding (or, where the coating gives way first, at the largest load it carried),
//!   with that load, Hertz's depth for it, and the cracks so far ([`LoadedCheck`]);
//! * the ball's inertial number over the cycle.

use bevy_ecs::prelude::*;
use serde::Serialize;
use tribodem_contact_laws::hertz::{analyse, HertzGeometry};
use tribodem_core::*;
use tribodem_geometry::{cluster_labels, largest_cluster, Vector};
use tribodem_materials::effective_modulus;

/// One finished cycle.
#[derive(Clone, Debug, Default, PartialEq, Serialize)]
pub struct CycleRecord {
    /// Cycle number, from 1.
    pub cycle: u64,
    /// Mean |F_t| / mean |F_n| over the cycle.
    pub cof_force_ratio: f64,
    /// Physically dissipated energy (friction, contact damping, bond failure) / (mean F_n ×
    /// sliding distance); local damping left out.
    pub cof_energy: f64,
    /// Energy dissipated by local (numerical) damping over the cycle (J).
    pub numerical_dissipation: f64,
    /// `numerical_dissipation` / the frictional dissipation over the cycle (infinite, null
    /// in JSON, where numerical damping dissipated but friction did not).
    pub numerical_share: f64,
    /// Whether `numerical_share` exceeds [`NUMERICAL_SHARE_LIMIT`].
    pub numerical_flag: bool,
    /// Dissipated energy / stored energy at the cycle's end.
    pub loss_factor: f64,
    /// Mean normal force on the ball (N).
    pub normal_force: f64,
    /// Bonds broken in tension during the cycle.
    pub new_cracks_tensile: u64,
    /// Bonds broken in shear during the cycle.
    pub new_cracks_shear: u64,
    /// Bonds broken since the start.
    pub cracks: u64,
    /// Strain energy released by broken bonds since the start (J).
    pub bond_failure_energy: f64,
    /// Largest drop of the coating surface (m).
    pub wear_depth_max: f64,
    /// The wear profile: drop of the coating surface below its starting height, per bin
    /// one coating diameter wide from `profile_x0` (m); null where no bulk particle is left.
    pub wear_profile: Vec<Option<f64>>,
    /// Left edge of the first profile bin (m) and the bin width (m).
    pub profile_x0: f64,
    /// Bin width (m).
    pub profile_bin: f64,
    /// Particles detached from the bonded bulk.
    pub debris_particles: u64,
    /// Detached clusters (single particles count as clusters).
    pub debris_clusters: u64,
    /// Mass of the debris (kg).
    pub debris_mass: f64,
    /// Debris particles within the track.
    pub debris_in_track: u64,
    /// Depth of the largest lateral inter-particle force under the ball (m).
    pub lateral_force_depth: f64,
    /// Hertz line-contact depth of the largest subsurface shear, 0.786 b (m).
    pub hertz_shear_depth: f64,
    /// Inertial number of the ball over the cycle, I = (V/R) d √(ρ/p) with the sliding
    /// speed and the mean normal force (≪ 1e-3 is quasi-static; mass scaling raises it).
    pub inertial_number: f64,
    /// Depth (m) of the largest lateral inter-particle force under the ball when the load
    /// is first reached, before sliding (the study's Fig. 6 reading): `loaded.depth`; the
    /// first cycle carries it.
    pub lateral_force_depth_loaded: Option<f64>,
    /// The Hertz check under the loaded ball, before sliding; the first cycle carries it.
    pub loaded: Option<LoadedCheck>,
}

/// The depth of the largest lateral inter-particle force under the ball when it first holds
/// its target load, before sliding, beside Hertz's 0.786 b for the load it holds then. Where
/// the coating gives way before the target is reached, the check is the one at the largest
/// load it carried (`target_reached` false): Hertz's field exists only while the coating
/// is intact.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize)]
pub struct LoadedCheck {
    /// Normal force on the ball when measured (N).
    pub normal_force: f64,
    /// The ball's target load (N).
    pub target_force: f64,
    /// Whether the ball held the target load (within 2 %) before sliding.
    pub target_reached: bool,
    /// Depth of the largest lateral force below the coating's original surface (m).
    pub depth: f64,
    /// The same depth below the ball's lowest point, the contact plane from which Hertz's
    /// depth is measured (m).
    pub depth_below_contact: f64,
    /// Hertz line-contact depth of the largest subsurface shear, 0.786 b, at
    /// `normal_force` (m).
    pub hertz_shear_depth: f64,
    /// Bonds broken by then.
    pub cracks: u64,
}

/// The wear probe of an experiment.
#[derive(Resource, Clone, Debug, Default)]
pub struct WearProbe {
    /// Name of the ball (a rigid body with a `reciprocating` drive).
    pub body: String,
    /// Material index of the coating whose surface wears.
    pub coating: u16,
    /// Left edge (m) and width (m) of the surface bins; set at the first measurement.
    pub bins: Option<(f64, f64)>,
    /// Surface height of the coating per bin at the start (m).
    pub surface: Vec<f64>,
    /// The finished cycles.
    pub cycles: Vec<CycleRecord>,
    current: CycleSums,
    loaded: Option<LoadedCheck>,
}

#[derive(Clone, Debug, Default)]
struct CycleSums {
    tangential: f64,
    normal: f64,
    samples: u64,
    sliding_distance: f64,
    dissipated_at_start: f64,
    friction_at_start: f64,
    local_damping_at_start: f64,
    breaks_at_start: [u64; 2],
}

impl CycleSums {
    /// Start the cycle's energy counts at the ledger's present values.
    fn start_energy(&mut self, l: &EnergyLedger) {
        self.dissipated_at_start = dissipated(l);
        self.friction_at_start = l.friction;
        self.local_damping_at_start = l.local_damping;
    }
}

/// Share of the frictional dissipation above which a cycle's numerical (local) damping is
/// flagged.
pub const NUMERICAL_SHARE_LIMIT: f64 = 0.05;

/// Energy dissipated by the physics (J): friction, contact damping and bond failure; the
/// local damping, a numerical device, is not.
fn dissipated(l: &EnergyLedger) -> f64 {
    l.friction + l.damping + l.bond_failure
}

/// Numerical dissipation over a cycle (J) and its share of the frictional one.
fn numerical_share(l: &EnergyLedger, s: &CycleSums) -> (f64, f64) {
    let numerical = l.local_damping - s.local_damping_at_start;
    let friction = l.friction - s.friction_at_start;
    let share = if friction > 0.0 {
        numerical / friction
    } else if numerical > 0.0 {
        f64::INFINITY
    } else {
        0.0
    };
    (numerical, share)
}

/// For each particle, whether it belongs to the largest cluster of intact bonds between
/// free particles (bodies are left out).
pub fn bulk_membership(store: &ParticleStore, bonds: &BondStore) -> Vec<bool> {
    largest_cluster(&bond_clusters(store, bonds))
}

/// Cluster labels of the intact bonds between free particles.
fn bond_clusters(store: &ParticleStore, bonds: &BondStore) -> Vec<usize> {
    let pairs = bonds
        .pairs
        .iter()
        .zip(&bonds.intact)
        .filter(|(_, ok)| **ok)
        .map(|(&(a, b), _)| (a as usize, b as usize))
        .filter(|&(a, b)| store.motion[a].is_free() && store.motion[b].is_free());
    cluster_labels(store.len(), pairs)
}

impl WearProbe {
    /// A probe of ball `body` on the coating material `coating`.
    pub fn new(body: &str, coating: u16) -> Self {
        Self {
            body: body.to_owned(),
            coating,
            ..Default::default()
        }
    }

    /// The surface bin holding abscissa x (m), if it lies right of the first bin's edge.
    fn bin(&self, x: f64) -> Option<usize> {
        let (x0, w) = self.bins?;
        let k = ((x - x0) / w).floor();
        (k >= 0.0).then_some(k as usize)
    }

    /// Surface height per bin of the particles that pass `keep` (m): of the coating's only,
    /// or, with `any_material`, of every layer (where the coating is worn through, the layer
    /// below is the surface).
    fn surface_now(&self, store: &ParticleStore, keep: &[bool], any_material: bool) -> Vec<f64> {
        if self.bins.is_none() {
            return Vec::new();
        }
        let mut top = vec![f64::NEG_INFINITY; self.surface.len()];
        for (i, _) in keep.iter().enumerate().filter(|(_, k)| **k) {
            if !any_material && store.material[i] != self.coating {
                continue;
            }
            if let Some(t) = self.bin(store.position[i].x).and_then(|k| top.get_mut(k)) {
                *t = t.max(store.position[i].y + store.radius[i]);
            }
        }
        top
    }

    /// Set the bins and the starting surface from the coating's particles.
    fn initialise(&mut self, store: &ParticleStore) {
        let coating: Vec<usize> = (0..store.len())
            .filter(|&i| store.material[i] == self.coating)
            .collect();
        if coating.is_empty() {
            return;
        }
        let r_max = coating.iter().map(|&i| store.radius[i]).fold(0.0, f64::max);
        let (lo, hi) = coating
            .iter()
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &i| {
                (a.min(store.position[i].x), b.max(store.position[i].x))
            });
        let width = 2.0 * r_max;
        let count = ((hi - lo) / width).ceil() as usize + 1;
        self.bins = Some((lo - 0.5 * width, width));
        self.surface = vec![f64::NEG_INFINITY; count];
        let all = vec![true; store.len()];
        self.surface = self.surface_now(store, &all, false);
    }
}

/// The ball's state for the measurement.
struct Ball {
    position: Vector,
    reaction: Vector,
    radius: f64,
    material: u16,
    sliding: Vector,
    cycles: f64,
    load_direction: Vector,
    target_force: f64,
}

fn ball(probe: &WearProbe, clock: &SimulationClock, bodies: &BallQuery) -> Option<Ball> {
    let (_, x, r, m, reaction, drive, start) =
        bodies.iter().find(|(b, ..)| b.name == probe.body)?;
    let (sliding, cycles) = drive.sliding(clock.time - start.time)?;
    let Drive::Reciprocating {
        direction,
        target_force,
        ..
    } = drive
    else {
        return None;
    };
    Some(Ball {
        position: x.0,
        reaction: reaction.0,
        radius: r.0,
        material: m.0,
        sliding,
        cycles,
        load_direction: *direction,
        target_force: *target_force,
    })
}

type BallQuery<'w, 's> = Query<
    'w,
    's,
    (
        &'static RigidBody,
        &'static Position,
        &'static Radius,
        &'static MaterialIndex,
        &'static Reaction,
        &'static Drive,
        &'static DriveStart,
    ),
>;

/// Depth below the surface (the current one, or the original) of the largest lateral
/// inter-particle force in the coating within `reach` (m) of the ball (m); NaN when no
/// coating contact carries force.
fn lateral_force_depth(
    probe: &WearProbe,
    store: &ParticleStore,
    contacts: &ContactStore,
    bonds: &BondStore,
    ball: &Ball,
    reach: f64,
    from_original_surface: bool,
) -> f64 {
    let slide = if ball.sliding.length() > 0.0 {
        ball.sliding.normalize()
    } else {
        Vector::new(-ball.load_direction.y, ball.load_direction.x)
    };
    let all = vec![true; store.len()];
    let surface = if from_original_surface {
        probe.surface.clone()
    } else {
        probe.surface_now(store, &all, false)
    };
    let Some((x0, w)) = probe.bins else {
        return f64::NAN;
    };
    // every inter-particle force in the coating: contacts and intact bonds
    let n = &contacts.neighbours;
    let contact_forces = (0..store.len()).flat_map(|i| {
        (n.offsets[i] as usize..n.offsets[i + 1] as usize)
            .map(move |k| (i, n.partners[k] as usize, contacts.force[k]))
    });
    let bond_forces = bonds
        .pairs
        .iter()
        .enumerate()
        .filter(|(k, _)| bonds.intact[*k])
        .map(|(k, &(a, b))| {
            let (a, b) = (a as usize, b as usize);
            let normal = (store.position[b] - store.position[a]).normalize_or_zero();
            (a, b, bonds.states[k].force_on_b(normal))
        });
    let mut best = (0.0, f64::NAN);
    for (i, j, f) in contact_forces.chain(bond_forces) {
        if f == Vector::ZERO
            || store.material[i] != probe.coating
            || store.material[j] != probe.coating
        {
            continue;
        }
        let point = 0.5 * (store.position[i] + store.position[j]);
        if (point.x - ball.position.x).abs() > reach {
            continue;
        }
        let lateral = f.dot(slide).abs();
        if lateral > best.0 {
            let bin = ((point.x - x0) / w).floor();
            let top = surface
                .get(bin.max(0.0) as usize)
                .copied()
                .unwrap_or(f64::NAN);
            best = (lateral, top - point.y);
        }
    }
    best.1
}

/// Hertz line contact of the ball on the coating under `normal` (N), per the 2D thickness.
fn line_hertz(
    materials: &MaterialTable,
    config: &IntegratorConfig,
    probe: &WearProbe,
    b: &Ball,
    normal: f64,
) -> tribodem_contact_laws::hertz::HertzResult {
    let coating = &materials.materials[probe.coating as usize];
    let ball_material = &materials.materials[b.material as usize];
    analyse(
        HertzGeometry::Line,
        normal / config.shape.thickness().unwrap_or(1.0),
        b.radius,
        effective_modulus(ball_material, Some(coating)),
        coating.poisson_ratio,
        None,
    )
}

/// The Hertz check under the loaded ball at normal force `normal` (N), before sliding.
#[expect(
    clippy::too_many_arguments,
    reason = "the probe, the ball and the contact sums of one step"
)]
fn loaded_check(
    probe: &WearProbe,
    store: &ParticleStore,
    contacts: &ContactStore,
    bonds: &BondStore,
    materials: &MaterialTable,
    config: &IntegratorConfig,
    b: &Ball,
    normal: f64,
) -> LoadedCheck {
    let coating_radius = probe.bins.map_or(0.0, |(_, w)| 0.5 * w);
    let depth = lateral_force_depth(probe, store, contacts, bonds, b, 4.0 * coating_radius, true);
    // the original surface under the ball, and the ball's lowest point below it
    let surface = probe.bin(b.position.x).and_then(|k| probe.surface.get(k));
    let sink = surface.map_or(0.0, |top| {
        top - (b.position + b.load_direction * b.radius).y
    });
    LoadedCheck {
        normal_force: normal,
        target_force: b.target_force,
        target_reached: false,
        depth,
        depth_below_contact: depth - sink.max(0.0),
        hertz_shear_depth: line_hertz(materials, config, probe, b, normal).max_shear_depth,
        cracks: 0,
    }
}

/// The wear measurements of this step (see the module docs).
#[expect(
    clippy::too_many_arguments,
    reason = "a system: its parameters are the resources it reads and writes"
)]
pub fn measure_wear(
    mut probe: ResMut<WearProbe>,
    clock: Res<SimulationClock>,
    config: Res<IntegratorConfig>,
    ledger: Res<EnergyLedger>,
    materials: Res<MaterialTable>,
    store: Res<ParticleStore>,
    contacts: Res<ContactStore>,
    bonds: Res<BondStore>,
    mut recorder: ResMut<Recorder>,
    inertial: Res<InertialNumberInputs>,
    bodies: BallQuery,
) {
    if probe.bins.is_none() {
        probe.initialise(&store);
        probe.current.start_energy(&ledger);
    }
    let Some(b) = ball(&probe, &clock, &bodies) else {
        return;
    };
    let normal = -b.reaction.dot(b.load_direction);
    let tangential = if b.sliding.length() > 0.0 {
        b.reaction.dot(b.sliding.normalize())
    } else {
        0.0
    };
    let finished = probe.cycles.len() as u64;
    if b.sliding != Vector::ZERO {
        let s = &mut probe.current;
        s.tangential += tangential.abs();
        s.normal += normal.abs();
        s.samples += 1;
        s.sliding_distance += b.sliding.length() * config.dt;
    } else if finished == 0 && b.cycles == 0.0 {
        // the load builds: check again at every 0.5 % of the target more, until it is held
        // (within 2 %: the servo closes the last per cent slowly)
        let last = probe.loaded.unwrap_or_default();
        if !last.target_reached && normal >= last.normal_force + 0.005 * b.target_force {
            let check = loaded_check(
                &probe, &store, &contacts, &bonds, &materials, &config, &b, normal,
            );
            probe.loaded = Some(LoadedCheck {
                cracks: bonds.breaks[0] + bonds.breaks[1],
                target_reached: normal >= 0.98 * b.target_force,
                ..check
            });
        }
        // still in the dwell: the cycle's energy count starts when sliding starts
        probe.current.start_energy(&ledger);
        probe.current.breaks_at_start = bonds.breaks;
    }
    recorder.scalars(
        "/wear",
        "tribodem.Wear",
        clock.time,
        &[
            ("time", clock.time),
            ("cycle", b.cycles),
            ("friction_force", tangential),
            ("normal_force", normal),
            (
                "cof",
                if normal > 0.0 {
                    tangential.abs() / normal
                } else {
                    0.0
                },
            ),
        ],
    );
    if (b.cycles.floor() as u64) <= finished {
        return;
    }
    // a cycle has just ended
    let bulk = bulk_membership(&store, &bonds);
    let surface = probe.surface_now(&store, &bulk, true);
    let wear_profile: Vec<Option<f64>> = probe
        .surface
        .iter()
        .zip(&surface)
        .map(|(a, b)| (a.is_finite() && b.is_finite()).then(|| (a - b).max(0.0)))
        .collect();
    let wear_depth_max = wear_profile.iter().flatten().copied().fold(0.0, f64::max);
    let (profile_x0, profile_bin) = probe.bins.unwrap_or_default();
    let s = probe.current.clone();
    let mean_normal = if s.samples > 0 {
        s.normal / s.samples as f64
    } else {
        0.0
    };
    let hertz = line_hertz(&materials, &config, &probe, &b, mean_normal);
    // under the ball: a few contact half-widths, and at least two coating particles
    let coating_radius = probe.bins.map_or(0.0, |(_, w)| 0.5 * w);
    let reach = (2.0 * hertz.contact_radius).max(4.0 * coating_radius);
    let depth = lateral_force_depth(&probe, &store, &contacts, &bonds, &b, reach, false);
    let mut debris = (0u64, 0f64, 0u64);
    let mut clusters = std::collections::BTreeSet::new();
    // the track: from the ball's start (where it is back at a cycle's end) one stroke
    // along the first sliding direction, widened by the ball's radius
    let stroke = 0.5 * s.sliding_distance;
    let first = bodies
        .iter()
        .find_map(|(body, .., drive, _)| match drive {
            Drive::Reciprocating { slide, .. } if body.name == probe.body => Some(*slide),
            _ => None,
        })
        .unwrap_or(Vector::X);
    let in_track = |x: Vector| {
        let along = (x - b.position).dot(first);
        along >= -b.radius && along <= stroke + b.radius
    };
    let labels = bond_clusters(&store, &bonds);
    for i in (0..store.len()).filter(|&i| !bulk[i] && store.motion[i].is_free()) {
        debris.0 += 1;
        debris.1 += store.mass[i] / config.mass_scaling;
        if in_track(store.position[i]) {
            debris.2 += 1;
        }
        clusters.insert(labels[i]);
    }
    let dissipated_now = dissipated(&ledger);
    let q1 = dissipated_now - s.dissipated_at_start;
    let q2 = ledger.stored + ledger.kinetic;
    let (numerical, share) = numerical_share(&ledger, &s);
    let record = CycleRecord {
        cycle: finished + 1,
        cof_force_ratio: if s.normal > 0.0 {
            s.tangential / s.normal
        } else {
            0.0
        },
        cof_energy: if mean_normal > 0.0 && s.sliding_distance > 0.0 {
            q1 / (mean_normal * s.sliding_distance)
        } else {
            0.0
        },
        numerical_dissipation: numerical,
        numerical_share: share,
        numerical_flag: share > NUMERICAL_SHARE_LIMIT,
        loss_factor: if q2 > 0.0 { q1 / q2 } else { 0.0 },
        normal_force: mean_normal,
        new_cracks_tensile: bonds.breaks[0] - s.breaks_at_start[0],
        new_cracks_shear: bonds.breaks[1] - s.breaks_at_start[1],
        cracks: bonds.breaks[0] + bonds.breaks[1],
        bond_failure_energy: ledger.bond_failure,
        wear_depth_max,
        wear_profile,
        profile_x0,
        profile_bin,
        debris_particles: debris.0,
        debris_clusters: clusters.len() as u64,
        debris_mass: debris.1,
        debris_in_track: debris.2,
        lateral_force_depth: depth,
        hertz_shear_depth: hertz.max_shear_depth,
        inertial_number: inertial.inertial_number(
            b.radius,
            if s.samples > 0 {
                s.sliding_distance / (s.samples as f64 * config.dt)
            } else {
                0.0
            },
            mean_normal,
        ),
        lateral_force_depth_loaded: probe.loaded.filter(|_| finished == 0).map(|l| l.depth),
        loaded: probe.loaded.filter(|_| finished == 0),
    };
    if let Ok(value) = serde_json::to_value(&record) {
        recorder.json("/wear/cycles", "tribodem.WearCycle", clock.time, &value);
    }
    probe.cycles.push(record);
    probe.current = CycleSums {
        breaks_at_start: bonds.breaks,
        ..Default::default()
    };
    probe.current.start_energy(&ledger);
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_energy_cof_leaves_the_local_damping_out_and_reports_its_share() {
        let start = EnergyLedger {
            friction: 1.0,
            local_damping: 0.5,
            damping: 0.1,
            bond_failure: 0.2,
            ..Default::default()
        };
        let mut sums = CycleSums::default();
        sums.start_energy(&start);
        assert_eq!(sums.dissipated_at_start, 1.3);
        let end = EnergyLedger {
            friction: 3.0,
            local_damping: 0.7,
            ..start
        };
        let (numerical, share) = numerical_share(&end, &sums);
        assert!((numerical - 0.2).abs() < 1e-12 && (share - 0.1).abs() < 1e-12);
        assert!(share > NUMERICAL_SHARE_LIMIT);
        // a cycle with no friction but numerical damping: an infinite share, flagged
        let still = EnergyLedger {
            friction: 1.0,
            ..end
        };
        assert_eq!(numerical_share(&still, &sums).1, f64::INFINITY);
    }

    #[test]
    fn the_bulk_is_the_largest_bonded_cluster() {
        let mut store = ParticleStore::default();
        store.resize(5);
        let bonds = BondStore {
            pairs: vec![(0, 1), (1, 2), (3, 4)],
            intact: vec![true, true, true],
            ..Default::default()
        };
        assert_eq!(
            bulk_membership(&store, &bonds),
            vec![true, true, true, false, false]
        );
        let broken = BondStore {
            intact: vec![true, false, true],
            ..bonds
        };
        // {0, 1} and {3, 4} tie; 2 is alone either way
        assert!(!bulk_membership(&store, &broken)[2]);
    }
}
