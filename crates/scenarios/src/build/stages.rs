//! The stage plan: where each stage starts and the drive changes at its start.

use super::context::Ctx;
use crate::error::ScenarioError;
use crate::spec::Scenario;
use tribodem_solvers::shared::{StageChange, StagePlan};

/// The stages in order with their first steps, and every drive change, whose target must be
/// a body or a wall; the total number of steps of all stages is returned beside it.
pub(crate) fn stage_plan(s: &Scenario, ctx: &Ctx) -> Result<(StagePlan, u64), ScenarioError> {
    let targets: Vec<&str> = s
        .bodies
        .iter()
        .map(|b| b.name.as_str())
        .chain(s.walls.iter().map(|w| w.name.as_str()))
        .collect();
    let mut plan = StagePlan::default();
    let mut first = 0u64;
    for (k, st) in s.stages.iter().enumerate() {
        plan.stages.push((st.name.clone(), first));
        for (c, ch) in st.drives.iter().enumerate() {
            if !targets.contains(&ch.target.as_str()) {
                return Err(ctx.inconsistent(format!(
                    "stages[{k}].drives[{c}]: no body or wall named `{}`; known: [{}]",
                    ch.target,
                    targets.join(", ")
                )));
            }
            plan.changes.push(StageChange {
                at_step: first,
                target: ch.target.clone(),
                drive: ch.drive.clone(),
            });
        }
        first += st.steps;
    }
    Ok((plan, first))
}
