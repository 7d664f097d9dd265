//! The measurements and analytics probes of a scenario: each checks its inputs, then
//! installs its resource and its system in `StepSystems::Measure`.

use super::context::Ctx;
use super::nscd::implied_work_of_adhesion;
use super::plan::Plan;
use super::seeds::material_index;
use crate::error::ScenarioError;
use crate::spec::*;
use bevy_ecs::prelude::*;
use tribodem_core::{Drive, StepSystems};
use tribodem_solvers::measure::hertz_probe::{record_hertz_predictions, HertzProbe, HertzProbes};
use tribodem_solvers::measure::indentation::{measure_indentation, IndentationProbe};
use tribodem_solvers::measure::wear::{measure_wear, WearProbe};

/// The checked measurements of a scenario, ready to install.
pub(crate) struct Measurements {
    hertz: HertzProbes,
    wear: Option<WearProbe>,
    indentation: Option<IndentationProbe>,
}

impl Measurements {
    /// The `analytics` and `measurements` entries, checked against the bodies and materials.
    pub(crate) fn plan(s: &Scenario, plan: &Plan, ctx: &Ctx) -> Result<Self, ScenarioError> {
        let hertz = hertz_probes(s, plan, ctx)?;
        let mut wear = None;
        let mut indentation = None;
        for (k, m) in s.measurements.iter().enumerate() {
            match m {
                MeasurementSpec::Indentation { body, coating } => {
                    indentation = Some(indentation_probe(s, plan, k, body, coating, ctx)?);
                }
                MeasurementSpec::Wear { body, coating } => {
                    wear = Some(wear_probe(s, plan, k, body, coating, ctx)?);
                }
            }
        }
        Ok(Self {
            hertz,
            wear,
            indentation,
        })
    }

    /// The probes' resources (the Hertz probes always, an empty list when none) and the
    /// systems that measure with them, each in `StepSystems::Measure`.
    pub(crate) fn install(self, world: &mut World, schedule: &mut Schedule) {
        if !self.hertz.0.is_empty() {
            schedule.add_systems(record_hertz_predictions.in_set(StepSystems::Measure));
        }
        if self.wear.is_some() {
            schedule.add_systems(measure_wear.in_set(StepSystems::Measure));
        }
        if let Some(p) = self.indentation {
            schedule.add_systems(measure_indentation.in_set(StepSystems::Measure));
            world.insert_resource(p);
        }
        if let Some(w) = self.wear {
            world.insert_resource(w);
        }
        world.insert_resource(self.hertz);
    }
}

/// The Hertz probes of the `analytics` entries: each on a rigid body, against a material.
fn hertz_probes(s: &Scenario, plan: &Plan, ctx: &Ctx) -> Result<HertzProbes, ScenarioError> {
    let mut probes = HertzProbes::default();
    for (k, a) in s.analytics.iter().enumerate() {
        let AnalyticsSpec::Hertz {
            body,
            sample,
            geometry,
            fracture_toughness,
            chi,
        } = a;
        if !s.bodies.iter().any(|b| &b.name == body) {
            return Err(ctx.inconsistent(format!("analytics[{k}]: no rigid body named `{body}`")));
        }
        let sample = material_index(&plan.table, sample, &format!("analytics[{k}]"), ctx)?;
        let crack = (*fracture_toughness > 0.0).then_some((*fracture_toughness, *chi));
        probes.0.push(HertzProbe {
            body: body.clone(),
            sample,
            geometry: *geometry,
            crack,
        });
    }
    Ok(probes)
}

/// The indentation probe of `measurements[k]`: a rigid bead and the coating it presses, with
/// the work of adhesion its cohesive law implies (NSCD).
fn indentation_probe(
    s: &Scenario,
    plan: &Plan,
    k: usize,
    body: &str,
    coating: &str,
    ctx: &Ctx,
) -> Result<IndentationProbe, ScenarioError> {
    let bead = measured_body(s, k, body, ctx)?;
    let table = &plan.table;
    let coating = material_index(table, coating, &format!("measurements[{k}].coating"), ctx)?;
    let reach = plan.range + 1e-3 * plan.mean_diameter();
    let mut probe = IndentationProbe::new(body, coating, reach);
    probe.summary.work_of_adhesion = table.index_of(&bead.material).and_then(|material| {
        implied_work_of_adhesion(
            plan.nscd.as_ref()?,
            &plan.seeds,
            bead.radius,
            material,
            coating,
        )
    });
    Ok(probe)
}

/// The wear probe of `measurements[k]`: a rigid ball with a reciprocating drive (at the start
/// or in a stage) and the coating it wears.
fn wear_probe(
    s: &Scenario,
    plan: &Plan,
    k: usize,
    body: &str,
    coating: &str,
    ctx: &Ctx,
) -> Result<WearProbe, ScenarioError> {
    let spec = measured_body(s, k, body, ctx)?;
    let reciprocating = |d: &Drive| matches!(d, Drive::Reciprocating { .. });
    if !reciprocating(&spec.drive)
        && !s.stages.iter().any(|st| {
            st.drives
                .iter()
                .any(|d| d.target == body && reciprocating(&d.drive))
        })
    {
        return Err(ctx.inconsistent(format!(
            "measurements[{k}]: the wear ball `{body}` needs a `reciprocating` drive (at the start or in a stage)"
        )));
    }
    let coating = material_index(
        &plan.table,
        coating,
        &format!("measurements[{k}].coating"),
        ctx,
    )?;
    Ok(WearProbe::new(body, coating))
}

/// The rigid body named `body` that `measurements[k]` measures.
fn measured_body<'s>(
    s: &'s Scenario,
    k: usize,
    body: &str,
    ctx: &Ctx,
) -> Result<&'s BodySpec, ScenarioError> {
    s.bodies
        .iter()
        .find(|b| b.name == body)
        .ok_or_else(|| ctx.inconsistent(format!("measurements[{k}]: no rigid body named `{body}`")))
}
