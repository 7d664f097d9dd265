//! The force–displacement of a rigid bead pressed into, pulled off and slid on a coating
//! (the MoS2 study's AFM-bead experiment, section 4), as a system in the `Measure` set.
//!
//! Every step, on `/indentation/BODY`: the bead's displacement into the coating
//! d = y₀ − y (m, positive down), the normal force F = R_y (N, the coating pushing the bead
//! up is positive, an adhesive pull negative), the tangential force R_x (N), the bead's
//! velocity, its touching contacts and the sum of their reduced radii ΣR*. At the last step ([`IndentationProbe::summary`], also `/indentation/BODY/summary`): the
//! largest force, the adhesive force (the most negative F while the bead moves away from the
//! coating), and the particles transferred to the bead: coating particles whose centre ends
//! above the highest point of the initial coating and that hang on the bead through a chain
//! of pairs closer than the attraction distance; and the depth that holds 90 % of the
//! coating's irreversible displacement since the bead's first contact (the study's Fig. 9).

use bevy_ecs::prelude::*;
use serde::Serialize;
use tribodem_core::*;
use tribodem_geometry::cluster_labels;

/// What the probe reports at the end of a run.
#[derive(Clone, Debug, Default, PartialEq, Serialize)]
pub struct IndentationSummary {
    /// Largest normal force on the bead (N).
    pub max_force: f64,
    /// Most negative normal force while the bead moved away from the coating (N); 0 when it
    /// never pulled.
    pub adhesive_force: f64,
    /// Largest displacement into the coating (m).
    pub max_displacement: f64,
    /// Coating particles carried by the bead at the end.
    pub transferred_particles: usize,
    /// Their ids.
    pub transferred_ids: Vec<u32>,
    /// Work of adhesion W (J/m²) that the bead–coating cohesive law implies by the
    /// Derjaguin approximation, W = N_c F_c / (2π R) (see
    /// `tribodem_contact_laws::cohesive_work_of_adhesion`); absent without a cohesive law.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub work_of_adhesion: Option<f64>,
    /// The MoS2 study's Fig. 9: the depth (m) below the coating's top at the bead's first
    /// contact above which lies 90 % of the coating's displacement Σ|u| from then to the end
    /// of the run (after unloading: the irreversible displacement); absent if the bead never
    /// touched.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub irreversible_depth_90: Option<f64>,
    /// The coating's depth at the bead's first contact, from its top to its lowest particle's
    /// bottom (m), the scale of `irreversible_depth_90`.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub coating_depth: Option<f64>,
}

/// The probe's state.
#[derive(Resource, Clone, Debug)]
pub struct IndentationProbe {
    /// Name of the bead (a rigid body).
    pub body: String,
    /// Material index of the coating.
    pub coating: u16,
    /// Pairs closer than this (m) hold together when counting transferred particles.
    pub attraction_distance: f64,
    /// Bead height at the start (m).
    start_y: Option<f64>,
    /// Highest point of the coating at the start (m).
    initial_top: Option<f64>,
    /// Positions of every particle at the bead's first contact with the coating (m).
    first_contact: Option<Vec<tribodem_geometry::Vector>>,
    /// Running summary.
    pub summary: IndentationSummary,
    /// (displacement (m), force (N)) at every step, for plots of several runs.
    pub curve: Vec<(f64, f64)>,
    /// The time (s) of each step of `curve`.
    pub time: Vec<f64>,
    /// The sum of the reduced radii of the bead's touching contacts ΣR* (m) at each step of
    /// `curve`.
    pub reduced_radius_sum: Vec<f64>,
}

impl IndentationProbe {
    /// A probe of the bead `body` on the coating material `coating`.
    pub fn new(body: &str, coating: u16, attraction_distance: f64) -> Self {
        Self {
            body: body.to_owned(),
            coating,
            attraction_distance,
            start_y: None,
            initial_top: None,
            first_contact: None,
            summary: IndentationSummary::default(),
            curve: Vec::new(),
            time: Vec::new(),
            reduced_radius_sum: Vec::new(),
        }
    }
}

/// Record the bead's force and displacement and keep the summary's extremes.
pub fn measure_indentation(
    clock: Res<SimulationClock>,
    store: Res<ParticleStore>,
    contacts: Res<ContactStore>,
    plan: Res<crate::shared::RunPlan>,
    mut probe: ResMut<IndentationProbe>,
    mut recorder: ResMut<Recorder>,
    bodies: Query<(&RigidBody, &ParticleId, &Position, &Velocity, &Reaction)>,
) {
    let Some((_, id, x, v, reaction)) = bodies.iter().find(|b| b.0.name == probe.body) else {
        return;
    };
    if probe.initial_top.is_none() {
        let top = (0..store.len())
            .filter(|&i| store.material[i] == probe.coating)
            .map(|i| store.position[i].y + store.radius[i])
            .fold(f64::NEG_INFINITY, f64::max);
        probe.initial_top = Some(top);
    }
    let y0 = *probe.start_y.get_or_insert(x.0.y);
    let d = y0 - x.0.y;
    let force = reaction.0.y;
    probe.curve.push((d, force));
    let s = &mut probe.summary;
    s.max_force = s.max_force.max(force);
    s.max_displacement = s.max_displacement.max(d);
    if v.0.y > 0.0 {
        s.adhesive_force = s.adhesive_force.min(force);
    }
    let (contacts_now, reduced_radius_sum) = touching(&store, &contacts, id.0 as usize);
    probe.time.push(clock.time);
    probe.reduced_radius_sum.push(reduced_radius_sum);
    if contacts_now > 0 && probe.first_contact.is_none() {
        probe.first_contact = Some(store.position.clone());
    }
    let topic = format!("/indentation/{}", probe.body);
    recorder.scalars(
        &topic,
        "tribodem.Indentation",
        clock.time,
        &[
            ("time", clock.time),
            ("displacement", d),
            ("force", force),
            ("tangential_force", reaction.0.x),
            ("x", x.0.x),
            ("vx", v.0.x),
            ("vy", v.0.y),
            ("contacts", contacts_now as f64),
            ("reduced_radius_sum", reduced_radius_sum),
        ],
    );
    if clock.step == plan.total_steps {
        let ids = transferred(&store, &contacts, &probe, id.0 as usize);
        probe.summary.transferred_particles = ids.len();
        probe.summary.transferred_ids = ids;
        if let Some((depth_90, depth)) = irreversible_depth(&store, &probe) {
            probe.summary.irreversible_depth_90 = Some(depth_90);
            probe.summary.coating_depth = Some(depth);
        }
        let value = serde_json::to_value(&probe.summary).unwrap_or_default();
        recorder.json(
            &format!("{topic}/summary"),
            "tribodem.IndentationSummary",
            clock.time,
            &value,
        );
    }
}

/// (depth holding 90 % of the displacement since the first contact, coating depth) (m), over
/// the coating's particles; `None` before a first contact.
fn irreversible_depth(store: &ParticleStore, probe: &IndentationProbe) -> Option<(f64, f64)> {
    let start = probe.first_contact.as_ref()?;
    let coating: Vec<usize> = (0..store.len().min(start.len()))
        .filter(|&i| store.material[i] == probe.coating)
        .collect();
    let top = coating
        .iter()
        .map(|&i| start[i].y + store.radius[i])
        .fold(f64::NEG_INFINITY, f64::max);
    let bottom = coating
        .iter()
        .map(|&i| start[i].y - store.radius[i])
        .fold(f64::INFINITY, f64::min);
    let depths: Vec<f64> = coating.iter().map(|&i| top - start[i].y).collect();
    let moved: Vec<f64> = coating
        .iter()
        .map(|&i| (store.position[i] - start[i]).length())
        .collect();
    Some((depth_holding(0.9, &depths, &moved)?, top - bottom))
}

/// The smallest depth d such that the particles no deeper than d hold `share` of the total
/// weight (their displacement): the weighted quantile of the depths. `None` when nothing
/// moved.
pub fn depth_holding(share: f64, depths: &[f64], weights: &[f64]) -> Option<f64> {
    let total: f64 = weights.iter().sum();
    if total.is_nan() || total <= 0.0 {
        return None;
    }
    let mut order: Vec<usize> = (0..depths.len()).collect();
    order.sort_by(|&a, &b| depths[a].total_cmp(&depths[b]));
    let mut held = 0.0;
    for k in order {
        held += weights[k];
        if held >= share * total {
            return Some(depths[k]);
        }
    }
    depths.iter().copied().reduce(f64::max)
}

/// The bead's touching contacts: their count and the sum of their reduced radii
/// ΣR* = Σ r_a r_b/(r_a + r_b) (m), the ΣR* of the Derjaguin reading W = F_ad/(2π ΣR*).
fn touching(store: &ParticleStore, contacts: &ContactStore, bead: usize) -> (usize, f64) {
    let nl = &contacts.neighbours;
    let mut count = 0;
    let mut sum = 0.0;
    for k in 0..nl.len() {
        let (a, b) = (nl.owners[k] as usize, nl.partners[k] as usize);
        if a != bead && b != bead {
            continue;
        }
        let (ra, rb) = (store.radius[a], store.radius[b]);
        if (store.position[a] - store.position[b]).length() < ra + rb {
            count += 1;
            sum += ra * rb / (ra + rb);
        }
    }
    (count, sum)
}

/// Coating particles above the initial top that hang on the bead (see the module docs).
fn transferred(
    store: &ParticleStore,
    contacts: &ContactStore,
    probe: &IndentationProbe,
    bead: usize,
) -> Vec<u32> {
    let n = store.len();
    let nl = &contacts.neighbours;
    let reach = probe.attraction_distance;
    let close = (0..nl.len()).filter_map(|k| {
        let (a, b) = (nl.owners[k] as usize, nl.partners[k] as usize);
        let gap =
            (store.position[a] - store.position[b]).length() - store.radius[a] - store.radius[b];
        (gap <= reach).then_some((a, b))
    });
    let labels = cluster_labels(n, close);
    let top = probe.initial_top.unwrap_or(f64::INFINITY);
    (0..n)
        .filter(|&i| {
            i != bead
                && labels[i] == labels[bead]
                && store.material[i] == probe.coating
                && store.position[i].y > top
        })
        .map(|i| i as u32)
        .collect()
}

#[cfg(test)]
mod tests {
    use super::depth_holding;

    /// Three layers at depths 1, 2, 3 moving 8, 1, 1: 80 % lies in the top layer, 90 % within
    /// the top two.
    #[test]
    fn the_depth_holding_a_share_is_the_weighted_quantile() {
        let (d, w) = ([3.0, 1.0, 2.0], [1.0, 8.0, 1.0]);
        assert_eq!(depth_holding(0.8, &d, &w), Some(1.0));
        assert_eq!(depth_holding(0.9, &d, &w), Some(2.0));
        assert_eq!(depth_holding(1.0, &d, &w), Some(3.0));
        assert_eq!(depth_holding(0.9, &d, &[0.0; 3]), None);
    }
}
