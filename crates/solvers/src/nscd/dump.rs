//! Writing the contact problem of chosen steps to a file, for a peer solver (Siconos'
//! `fc2d` solvers, `bench/siconos_fc2d.c`) to solve the very same problem.
//!
//! The file holds the problem in Siconos' form, contact by contact in (n, t) order:
//! U = W R̄ + q, R̄ in the Coulomb cone |R̄_t| ≤ μ R̄_n, Signorini on U_n. Our local problems
//! map onto it exactly: the law's shift goes into q, and a cohesive impulse c = F_c h moves
//! the cone's apex, R̄ = r + (0, c), so q = U_free + shift − W (0, c)ᵀ. The global Delassus
//! operator W = H M⁻¹ Hᵀ, never assembled by the NLGS, is assembled here as 2×2 blocks
//! W_αβ = Σ_k J_αk M_k⁻¹ J_βkᵀ over the bodies k that contacts α and β share. The file also
//! holds the warm start and our own solutions of the problem at several tolerances, with
//! their sweeps and times, so that both solvers start from the same impulses and are
//! compared at the same accuracy.

use super::nlgs::{self, Contact, Increments, Inverse, NlgsReport, NlgsSettings, NO_BODY};
use bevy_ecs::prelude::*;
use std::collections::BTreeMap;
use std::fmt::Write as _;
use std::path::PathBuf;
use std::time::Instant;
use tribodem_contact_laws::{Delassus, Local};
use tribodem_geometry::{cross, Vector};

/// Which steps to write and where (`tribodem run --dump-nscd-steps`).
#[derive(Resource, Clone, Debug, Default)]
pub struct NscdDump {
    /// Steps (1-based, as `/nscd` counts them) whose problem is written.
    pub steps: Vec<u64>,
    /// Folder of the files `step-N.fc2d`.
    pub dir: PathBuf,
    /// Tolerances (LMGC90 norm) at which the problem is also solved by our NLGS from the
    /// warm start, for the comparison; the step itself goes on with the scenario's settings.
    pub tolerances: Vec<f64>,
    /// Sweeps at most for those solves.
    pub max_sweeps: u32,
}

/// One of our solutions of a written problem.
#[derive(Clone, Debug)]
struct Solution {
    tolerance: f64,
    report: NlgsReport,
    seconds: f64,
    /// Our natural-map residual of the solution ([`nlgs::natural_map_residual`]).
    residual: f64,
    impulses: Vec<Local>,
}

/// The Jacobian rows (t, n) of contact c for body `k` (sign +1 for the candidate, −1 for the
/// antagonist) with its arm: local velocity = J (v, ω).
fn jacobian(c: &Contact, arm: Vector, sign: f64) -> [[f64; 3]; 2] {
    let (t, n) = (c.tangent(), c.normal);
    [
        [sign * t.x, sign * t.y, sign * cross(arm, t)],
        [sign * n.x, sign * n.y, sign * cross(arm, n)],
    ]
}

/// The non-zero 2×2 blocks of W, in (t, n) order, keyed by (row contact, column contact).
pub fn delassus_blocks(contacts: &[Contact], inv: &Inverse) -> BTreeMap<(u32, u32), Delassus> {
    let mut by_body: BTreeMap<u32, Vec<(u32, [[f64; 3]; 2])>> = BTreeMap::new();
    for (k, c) in contacts.iter().enumerate() {
        let k = k as u32;
        by_body
            .entry(c.a)
            .or_default()
            .push((k, jacobian(c, c.arm_a, 1.0)));
        if c.b != NO_BODY {
            by_body
                .entry(c.b)
                .or_default()
                .push((k, jacobian(c, c.arm_b, -1.0)));
        }
    }
    let mut blocks: BTreeMap<(u32, u32), Delassus> = BTreeMap::new();
    for (body, rows) in &by_body {
        let d = [
            inv.mass[*body as usize],
            inv.mass[*body as usize],
            inv.inertia[*body as usize],
        ];
        if d == [0.0; 3] {
            continue;
        }
        for (alpha, ja) in rows {
            for (beta, jb) in rows {
                let block = blocks.entry((*alpha, *beta)).or_insert([[0.0; 2]; 2]);
                for (i, row) in block.iter_mut().enumerate() {
                    for (j, x) in row.iter_mut().enumerate() {
                        *x += (0..3).map(|m| ja[i][m] * d[m] * jb[j][m]).sum::<f64>();
                    }
                }
            }
        }
    }
    blocks
}

/// Solve copies of the step's problem at each tolerance, timing each.
fn our_solutions(
    contacts: &[Contact],
    inv: &Inverse,
    warm: &Increments,
    settings: &NlgsSettings,
    dump: &NscdDump,
    seed: u64,
) -> Vec<Solution> {
    dump.tolerances
        .iter()
        .map(|&tolerance| {
            let mut cs = contacts.to_vec();
            let mut dv = warm.clone();
            let every = settings.check_every.max(1);
            let s = NlgsSettings {
                tolerance,
                max_checks: dump.max_sweeps.div_ceil(every).max(1),
                ..*settings
            };
            let started = Instant::now();
            let report = nlgs::solve(&mut cs, inv, &mut dv, &s, seed);
            let seconds = started.elapsed().as_secs_f64();
            let mut apex = Increments::default();
            Solution {
                tolerance,
                report,
                seconds,
                residual: nlgs::natural_map_residual(&cs, &dv, &mut apex, inv),
                impulses: cs.iter().map(|c| c.r).collect(),
            }
        })
        .collect()
}

/// The file's text (format in the module docs and `bench/siconos_fc2d.c`).
fn problem_text(step: u64, contacts: &[Contact], inv: &Inverse, solutions: &[Solution]) -> String {
    let blocks = delassus_blocks(contacts, inv);
    let apex = |k: usize| contacts[k].problem.cohesion;
    let mut apex_increments = Increments::default();
    nlgs::apply_cohesive_apex(contacts, inv, &mut apex_increments);
    let q: Vec<Local> = contacts
        .iter()
        .map(|c| nlgs::apex_free_velocity(c, &apex_increments))
        .collect();
    let mut out = String::new();
    let nc = contacts.len();
    let _ = writeln!(out, "tribodem-fc2d 1");
    let _ = writeln!(out, "step {step}");
    let _ = writeln!(out, "contacts {nc}");
    let _ = writeln!(out, "blocks {}", blocks.len());
    let _ = writeln!(out, "mu");
    for c in contacts {
        let _ = writeln!(out, "{:e}", c.problem.friction);
    }
    let _ = writeln!(out, "q");
    for x in &q {
        let _ = writeln!(out, "{:e} {:e}", x[1], x[0]);
    }
    let _ = writeln!(out, "r0");
    for (k, c) in contacts.iter().enumerate() {
        let _ = writeln!(out, "{:e} {:e}", c.r[1] + apex(k), c.r[0]);
    }
    let _ = writeln!(out, "W");
    for (&(alpha, beta), w) in &blocks {
        let _ = writeln!(
            out,
            "{alpha} {beta} {:e} {:e} {:e} {:e}",
            w[1][1], w[1][0], w[0][1], w[0][0]
        );
    }
    let _ = writeln!(out, "solutions {}", solutions.len());
    for s in solutions {
        let _ = writeln!(
            out,
            "solution tolerance {:e} sweeps {} converged {} seconds {:e} residual {:e}",
            s.tolerance, s.report.iterations, s.report.converged as u8, s.seconds, s.residual
        );
        for (k, r) in s.impulses.iter().enumerate() {
            let _ = writeln!(out, "{:e} {:e}", r[1] + apex(k), r[0]);
        }
    }
    out
}

/// Write step `step`'s problem when the dump asks for it. `contacts` and `warm` are the
/// problem as the NLGS is about to start it; they are not changed. A failure to write is
/// reported on stderr and does not stop the run.
pub fn write_if_wanted(
    dump: &NscdDump,
    step: u64,
    contacts: &[Contact],
    inv: &Inverse,
    warm: &Increments,
    settings: &NlgsSettings,
    seed: u64,
) {
    if !dump.steps.contains(&step) {
        return;
    }
    let solutions = our_solutions(contacts, inv, warm, settings, dump, seed);
    let text = problem_text(step, contacts, inv, &solutions);
    let path = dump.dir.join(format!("step-{step}.fc2d"));
    let written = std::fs::create_dir_all(&dump.dir).and_then(|_| std::fs::write(&path, text));
    if let Err(e) = written {
        eprintln!(
            "warning: cannot write the NSCD problem {}: {e}",
            path.display()
        );
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use tribodem_contact_laws::LocalProblem;

    /// Two discs on a wall, the upper on the lower: W assembled from the blocks gives the
    /// same local velocities as the NLGS's body increments for any impulses.
    #[test]
    fn assembled_delassus_matches_the_body_increments() {
        let inv_m = vec![2.0, 0.5];
        let inv_i = vec![3.0, 1.5];
        let inv = Inverse {
            mass: &inv_m,
            inertia: &inv_i,
        };
        let n1 = Vector::new(0.0, 1.0);
        let n2 = Vector::new(0.6, 0.8);
        let mut contacts = vec![
            Contact {
                a: 0,
                b: NO_BODY,
                normal: n1,
                arm_a: -n1,
                ..Default::default()
            },
            Contact {
                a: 1,
                b: 0,
                normal: n2,
                arm_a: -n2 * 0.7,
                arm_b: n2,
                problem: LocalProblem {
                    friction: 0.3,
                    shift: [0.0, 0.0],
                    cohesion: 0.1,
                },
                ..Default::default()
            },
        ];
        for c in contacts.iter_mut() {
            nlgs::assemble_delassus(c, &inv);
        }
        let blocks = delassus_blocks(&contacts, &inv);
        let r = [[0.3, -1.1], [0.7, 0.4]];
        let mut dv = Increments::default();
        dv.reset(2);
        for (c, r) in contacts.iter().zip(r) {
            dv.apply(c, r, &inv);
        }
        for (alpha, c) in contacts.iter().enumerate() {
            let u = nlgs::local_velocity_now(c, &dv);
            let mut expected = [0.0; 2];
            for (beta, rb) in r.iter().enumerate() {
                if let Some(w) = blocks.get(&(alpha as u32, beta as u32)) {
                    expected[0] += w[0][0] * rb[0] + w[0][1] * rb[1];
                    expected[1] += w[1][0] * rb[0] + w[1][1] * rb[1];
                }
            }
            for i in 0..2 {
                assert!(
                    (u[i] - expected[i]).abs() < 1e-12,
                    "{alpha}: {u:?} {expected:?}"
                );
            }
            let diag = blocks[&(alpha as u32, alpha as u32)];
            for (row, c_row) in diag.iter().zip(&c.w) {
                for (x, y) in row.iter().zip(c_row) {
                    assert!((x - y).abs() < 1e-12);
                }
            }
        }
        // the file writes q with the cohesive apex moved: q = U_free − W (0, c)
        let text = problem_text(1, &contacts, &inv, &[]);
        assert!(text.starts_with("tribodem-fc2d 1\nstep 1\ncontacts 2\nblocks 4\n"));
    }
}
