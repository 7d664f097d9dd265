//! The Hertz analytics as a system beside a DEM solver: each step, for a probe body, the
//! Hertz predictions for the load the DEM measures on it are recorded on `/hertz/BODY`,
//! next to the measured `/bodies/BODY` (docs/VALIDATION.md §3.1–3.2). For a line contact the DEM's own
//! half-width and peak pressure are recorded beside them (`measured_contact_radius`,
//! `measured_max_pressure`): the Hertz profile fitted to the normal forces of the contacts
//! that carry the body ([`tribodem_contact_laws::hertz::fit_line_profile`]), and the
//! half-width from the second moment of those forces and the peak pressure from the most
//! loaded contact, no fit (`measured_contact_radius_moment`, `measured_max_pressure_peak`:
//! [`LineProfile::moment_half_width`], [`LineProfile::peak_max_pressure`]).

use bevy_ecs::prelude::*;
use tribodem_contact_laws::hertz::{analyse, fit_line_profile, HertzGeometry, LineProfile};
use tribodem_core::*;
use tribodem_materials::effective_modulus;

/// One probe: a rigid body pressed on a sample material.
#[derive(Clone, Debug, PartialEq)]
pub struct HertzProbe {
    /// Name of the rigid body.
    pub body: String,
    /// Material index of the sample.
    pub sample: u16,
    /// Point (sphere) or line (disc/cylinder) contact.
    pub geometry: HertzGeometry,
    /// (K_IC (Pa·√m), χ) for the cone-crack length.
    pub crack: Option<(f64, f64)>,
}

/// The probes of an experiment.
#[derive(Resource, Clone, Debug, Default, PartialEq)]
pub struct HertzProbes(pub Vec<HertzProbe>);

/// Record the Hertz predictions for each probe's measured load.
pub fn record_hertz_predictions(
    probes: Res<HertzProbes>,
    config: Res<IntegratorConfig>,
    clock: Res<SimulationClock>,
    materials: Res<MaterialTable>,
    (store, contacts): (Res<ParticleStore>, Res<ContactStore>),
    mut recorder: ResMut<Recorder>,
    bodies: Query<(&RigidBody, &ParticleId, &Radius, &MaterialIndex, &Reaction)>,
) {
    for probe in &probes.0 {
        let Some((_, id, radius, material, reaction)) =
            bodies.iter().find(|(b, ..)| b.name == probe.body)
        else {
            continue;
        };
        let body = &materials.materials[material.0 as usize];
        let sample = &materials.materials[probe.sample as usize];
        let e_star = effective_modulus(body, Some(sample));
        let force = reaction.0.length();
        let load = match (probe.geometry, config.shape.thickness()) {
            (HertzGeometry::Line, Some(t)) => force / t,
            _ => force,
        };
        let r = analyse(
            probe.geometry,
            load,
            radius.0,
            e_star,
            sample.poisson_ratio,
            probe.crack,
        );
        let measured = match (probe.geometry, config.shape.thickness()) {
            (HertzGeometry::Line, Some(t)) => {
                measured_line_profile(&store, &contacts, id.0 as usize, reaction.0, t)
            }
            _ => None,
        };
        recorder.scalars(
            &format!("/hertz/{}", probe.body),
            "tribodem.Hertz",
            clock.time,
            &[
                ("time", clock.time),
                ("load", load),
                ("effective_modulus", r.effective_modulus),
                ("contact_radius", r.contact_radius),
                ("max_pressure", r.max_pressure),
                ("max_tensile_stress", r.max_tensile_stress),
                ("max_shear_stress", r.max_shear_stress),
                ("max_shear_depth", r.max_shear_depth),
                ("indentation", r.indentation.unwrap_or(f64::NAN)),
                ("cone_crack_length", r.cone_crack_length.unwrap_or(f64::NAN)),
                (
                    "measured_contact_radius",
                    measured.map_or(f64::NAN, |m| m.half_width),
                ),
                (
                    "measured_max_pressure",
                    measured.map_or(f64::NAN, |m| m.max_pressure),
                ),
                (
                    "measured_contact_radius_moment",
                    measured.map_or(f64::NAN, |m| m.moment_half_width),
                ),
                (
                    "measured_max_pressure_peak",
                    measured.map_or(f64::NAN, |m| m.peak_max_pressure),
                ),
            ],
        );
    }
}

/// The Hertz line profile of the contacts on `body`: positions across the load direction,
/// normal forces along it.
pub fn measured_line_profile(
    store: &ParticleStore,
    contacts: &ContactStore,
    body: usize,
    reaction: tribodem_geometry::Vector,
    thickness: f64,
) -> Option<LineProfile> {
    let load = reaction.try_normalize()?;
    let across = load.perp();
    let nl = &contacts.neighbours;
    let points: Vec<(f64, f64)> = (0..nl.len())
        .filter_map(|k| {
            let (a, b) = (nl.owners[k] as usize, nl.partners[k] as usize);
            let other = match (a == body, b == body) {
                (true, _) => b,
                (_, true) => a,
                _ => return None,
            };
            // the force on the body along its reaction (the owner gets `force`)
            let on_body = if a == body {
                contacts.force[k]
            } else {
                -contacts.force[k]
            };
            let f = on_body.dot(load);
            (f > 0.0).then(|| {
                (
                    (store.position[other] - store.position[body]).dot(across),
                    f,
                )
            })
        })
        .collect();
    fit_line_profile(&points, thickness)
}
