//! The NSCD solver's part of a build: its impulse-law table, its settings, and what it
//! installs (its resources and systems).

use super::context::{finite_positive, Ctx};
use super::laws::missing_pair;
use super::seeds::{material_index, Seed};
use crate::error::ScenarioError;
use crate::spec::*;
use bevy_ecs::prelude::*;
use tribodem_contact_laws::LawSpec;
use tribodem_core::MaterialTable;
use tribodem_solvers::nscd::{GroupRelation, NscdConfig, NscdLawTable, NscdStats, NscdWorkspace};

/// The checked NSCD solver of a scenario, ready to install.
pub(crate) struct NscdSolver {
    pub(crate) config: NscdConfig,
    pub(crate) laws: NscdLawTable,
}

impl NscdSolver {
    /// Its resources and its step system.
    pub(crate) fn install(self, world: &mut World, schedule: &mut Schedule) {
        world.insert_resource(self.config);
        world.insert_resource(self.laws);
        world.insert_resource(NscdStats::default());
        world.insert_resource(NscdWorkspace::default());
        tribodem_solvers::add_nscd_solver(schedule);
    }
}

/// The impulse laws of an NSCD scenario, checked: every law an impulse law with physical
/// parameters, every pair that can touch covered for each group relation it can have.
pub(crate) fn nscd_law_table(
    s: &Scenario,
    table: &MaterialTable,
    used: &[(u16, u16)],
    seeds: &[Seed],
    ctx: &Ctx,
) -> Result<NscdLawTable, ScenarioError> {
    let mut out = NscdLawTable::new(table.materials.len());
    for (k, entry) in s.laws.iter().enumerate() {
        let LawSpec::Nscd(law) = &entry.law else {
            return Err(ctx.invalid(
                format!("laws[{k}].law"),
                entry.law.kind(),
                "a force law of solver `explicit`; solver `nscd` takes impulse laws: `nscd(iqs_clb(...))`, `nscd(iqs_ds_clb(...))`, `nscd(rst_clb(...))` or `nscd(iqs_wet_ds_clb(...))`",
            ));
        };
        law.check()
            .map_err(|e| ctx.invalid(format!("laws[{k}].law.{}", e.field), e.value, e.reason))?;
        let a = material_index(table, &entry.pair.0, &format!("laws[{k}].pair"), ctx)?;
        let b = material_index(table, &entry.pair.1, &format!("laws[{k}].pair"), ctx)?;
        let relation = match entry.between {
            PairGroups::Any => GroupRelation::Any,
            PairGroups::SameGroup => GroupRelation::Same,
            PairGroups::DifferentGroups => GroupRelation::Different,
        };
        out.set(a, b, relation, *law);
    }
    let grouped = |m: u16| seeds.iter().any(|sd| sd.material == m && sd.group != 0);
    let name = |i: u16| table.materials[i as usize].name.as_str();
    for &(a, b) in used {
        if out.law(a, b, false).is_none() {
            return Err(missing_pair(s, name(a), name(b), ctx));
        }
        if a == b && grouped(a) && out.law(a, b, true).is_none() {
            return Err(ctx.inconsistent(format!(
                "no law for two `{}` particles of the same group (column); add `(pair: (\"{0}\", \"{0}\"), between: same_group, law: ...)` or one with `between: any`",
                name(a)
            )));
        }
    }
    Ok(out)
}

/// The work of adhesion (J/m²) the cohesive law between a bead of radius R (m) and a coating
/// implies by the Derjaguin approximation (`cohesive_work_of_adhesion`, mean coating diameter).
pub(crate) fn implied_work_of_adhesion(
    laws: &NscdLawTable,
    seeds: &[Seed],
    bead_radius: f64,
    bead: u16,
    coating: u16,
) -> Option<f64> {
    let tribodem_contact_laws::ImpulseLaw::IqsWetDsClb {
        cohesion,
        attraction_distance,
        ..
    } = laws.law(bead, coating, false)?
    else {
        return None;
    };
    let grains: Vec<f64> = seeds
        .iter()
        .filter(|sd| sd.material == coating)
        .map(|sd| 2.0 * sd.radius)
        .collect();
    let d = grains.iter().sum::<f64>() / grains.len().max(1) as f64;
    Some(tribodem_contact_laws::cohesive_work_of_adhesion(
        *cohesion,
        *attraction_distance,
        d,
        bead_radius,
    ))
}

/// The NSCD settings of the scenario, checked.
pub(crate) fn nscd_config(s: &Scenario, ctx: &Ctx) -> Result<NscdConfig, ScenarioError> {
    let SolverSpec::Nscd {
        theta,
        tolerance,
        norm,
        relaxation,
        check_every,
        max_checks,
        order,
        acceleration,
        alert_distance,
    } = s.solver
    else {
        return Err(ctx.inconsistent("internal: nscd_config called for another solver"));
    };
    if !(0.5..=1.0).contains(&theta) {
        return Err(ctx.invalid(
            "solver.theta",
            theta,
            "the Moreau–Jean θ must lie in [0.5, 1]",
        ));
    }
    finite_positive(ctx, "solver.tolerance", tolerance, "the NLGS tolerance")?;
    if !(relaxation > 0.0 && relaxation <= 1.0) {
        return Err(ctx.invalid(
            "solver.relaxation",
            relaxation,
            "the relaxation must lie in (0, 1]",
        ));
    }
    if check_every == 0 || max_checks == 0 {
        return Err(ctx.invalid(
            "solver.check_every",
            format!("{check_every} × {max_checks}"),
            "both `check_every` and `max_checks` must be at least 1",
        ));
    }
    if let tribodem_solvers::nscd::Acceleration::Anderson { depth } = acceleration {
        if !(1..=50).contains(&depth) {
            return Err(ctx.invalid(
                "solver.acceleration.depth",
                depth,
                "Anderson mixing keeps 1 to 50 sweeps",
            ));
        }
    }
    let alert = alert_distance.unwrap_or(0.5 * s.skin);
    if !(alert.is_finite() && alert >= 0.0 && alert <= s.skin) {
        return Err(ctx.invalid(
            "solver.alert_distance",
            alert,
            format!(
                "must lie in [0, skin = {}] (m): the Verlet list holds the pairs within the skin",
                s.skin
            ),
        ));
    }
    Ok(NscdConfig {
        theta,
        nlgs: tribodem_solvers::nscd::NlgsSettings {
            tolerance,
            norm,
            relaxation,
            check_every,
            max_checks,
            order,
            acceleration,
        },
        alert_distance: alert,
        seed: s.seed,
    })
}
