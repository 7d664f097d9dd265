//! The Hertz analytics as a system beside a DEM solver: each step, for a probe body, the
//! Hertz predictions for the load the DEM measures on it are recorded on `/hertz/BODY`,
//! next to the measured `/bodies/BODY` (SPEC.md §3.1–3.2).

use bevy_ecs::prelude::*;
use tribodem_contact_laws::hertz::{analyse, HertzGeometry};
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
    mut recorder: ResMut<Recorder>,
    bodies: Query<(&RigidBody, &Radius, &MaterialIndex, &Reaction)>,
) {
    for probe in &probes.0 {
        let Some((_, radius, material, reaction)) =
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
            ],
        );
    }
}
