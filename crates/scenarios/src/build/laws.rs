//! The force laws of the explicit solver: which material pairs can touch, and the pair table
//! of built laws, each pair's law from the `laws` list or by mixing.

use super::context::Ctx;
use super::seeds::material_index;
use crate::error::ScenarioError;
use crate::spec::*;
use tribodem_contact_laws::{
    build_law, mix_geometric, LawRegistry, LawSpec, MixingRule, PairContext,
};
use tribodem_core::{MaterialTable, PairTable};

/// The material pairs that can touch: every two particle materials (a ≤ b) and every
/// particle material with every wall material, in that order.
pub(crate) fn used_pairs(particle_materials: &[u16], wall_materials: &[u16]) -> Vec<(u16, u16)> {
    let mut used = Vec::new();
    for (x, &a) in particle_materials.iter().enumerate() {
        for &b in &particle_materials[x..] {
            used.push((a, b));
        }
        for &w in wall_materials {
            used.push((a, w));
        }
    }
    used
}

/// The law entry of a material pair for a group relation: the last entry of the pair whose
/// `between` is that relation or `any` (so a later, narrower entry overrides an `any`).
fn pair_law<'s>(s: &'s Scenario, a: &str, b: &str, same_group: bool) -> Option<&'s LawSpec> {
    let wanted = if same_group {
        PairGroups::SameGroup
    } else {
        PairGroups::DifferentGroups
    };
    s.laws
        .iter()
        .rev()
        .find(|l| {
            ((l.pair.0 == a && l.pair.1 == b) || (l.pair.0 == b && l.pair.1 == a))
                && (l.between == PairGroups::Any || l.between == wanted)
        })
        .map(|l| &l.law)
}

pub(crate) fn pair_table(
    s: &Scenario,
    table: &MaterialTable,
    used: &[(u16, u16)],
    registry: &LawRegistry,
    ctx: &Ctx,
) -> Result<PairTable, ScenarioError> {
    let n = table.materials.len();
    for (k, l) in s.laws.iter().enumerate() {
        for m in [&l.pair.0, &l.pair.1] {
            material_index(table, m, &format!("laws[{k}].pair"), ctx)?;
        }
    }
    let grouped = s.laws.iter().any(|l| l.between != PairGroups::Any);
    let mut out = PairTable {
        count: n,
        table: vec![u16::MAX; n * n],
        same_group: if grouped {
            vec![u16::MAX; n * n]
        } else {
            Vec::new()
        },
        ..Default::default()
    };
    for &(a, b) in used {
        for same in [false, true] {
            let slots = if same { &out.same_group } else { &out.table };
            if slots.is_empty() || slots[a as usize * n + b as usize] != u16::MAX {
                continue;
            }
            let (na, nb) = (
                table.materials[a as usize].name.as_str(),
                table.materials[b as usize].name.as_str(),
            );
            if same {
                let (own, any) = (pair_law(s, na, nb, true), pair_law(s, na, nb, false));
                let shared = matches!((own, any), (Some(x), Some(y)) if std::ptr::eq(x, y));
                if shared || (own.is_none() && a != b) {
                    continue; // the different-group law serves: copied in below
                }
            }
            let spec = pair_spec(s, table, a, b, same, ctx)?;
            let (ma, mb) = (&table.materials[a as usize], &table.materials[b as usize]);
            let rigid_b = table.rigid[b as usize];
            let context = PairContext::new(na, ma, nb, (!rigid_b).then_some(mb));
            let law = build_law(&spec, &context, registry)
                .map_err(|e| ctx.inconsistent(e.to_string()))?;
            let index = out.laws.len() as u16;
            out.laws.push(law);
            let slots = if same {
                &mut out.same_group
            } else {
                &mut out.table
            };
            slots[a as usize * n + b as usize] = index;
            slots[b as usize * n + a as usize] = index;
        }
    }
    for (same, any) in out.same_group.iter_mut().zip(&out.table) {
        if *same == u16::MAX {
            *same = *any;
        }
    }
    out.update_ranges();
    Ok(out)
}

/// The law of a material pair for a group relation, from the table or by mixing.
fn pair_spec(
    s: &Scenario,
    table: &MaterialTable,
    a: u16,
    b: u16,
    same: bool,
    ctx: &Ctx,
) -> Result<LawSpec, ScenarioError> {
    let (na, nb) = (
        table.materials[a as usize].name.as_str(),
        table.materials[b as usize].name.as_str(),
    );
    if let Some(spec) = pair_law(s, na, nb, same) {
        return Ok(spec.clone());
    }
    match (s.mixing, pair_law(s, na, na, same), pair_law(s, nb, nb, same)) {
        (MixingRule::Geometric, Some(x), Some(y)) => mix_geometric(x, y).ok_or_else(|| {
            ctx.inconsistent(format!(
                "pair ({na}, {nb}) has no law and the laws of ({na}, {na}) and ({nb}, {nb}) use different models, so `geometric` mixing cannot combine them; add a `laws` entry for the pair"
            ))
        }),
        _ if same => Err(ctx.inconsistent(format!(
            "no law for two `{na}`/`{nb}` particles of the same group (column); add `(pair: (\"{na}\", \"{nb}\"), between: same_group, law: ...)` or one with `between: any`"
        ))),
        _ => Err(missing_pair(s, na, nb, ctx)),
    }
}

/// The refusal of a pair that can touch and has no law, with the pairs listed.
pub(crate) fn missing_pair(s: &Scenario, a: &str, b: &str, ctx: &Ctx) -> ScenarioError {
    let listed: Vec<String> = s
        .laws
        .iter()
        .map(|l| format!("({}, {})", l.pair.0, l.pair.1))
        .collect();
    ctx.inconsistent(format!(
        "no contact law for the material pair ({a}, {b}), which can touch in this scenario; listed pairs: [{}]. \
         Add `(pair: (\"{a}\", \"{b}\"), law: ...)` to `laws`, or set `mixing: geometric`",
        listed.join(", ")
    ))
}
