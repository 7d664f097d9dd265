//! The non-linear Gauss–Seidel solve of the contact impulses of one Moreau–Jean step, on plain
//! arrays (docs/VALIDATION.md §3.6 steps 3–6; LMGC90 `nlgs`).
//!
//! The Delassus operator is never assembled: each body keeps the velocity change that the
//! current impulses give it, Δv = M⁻¹ Σ H r, so the local velocity of contact α with every
//! reaction in place is U_α = U_free,α + H_αᵀ Δv, and U_loc (without α's own reaction) is
//! U_α − W_αα r_α. After the local solve Δv is updated with α's change of impulse.
//!
//! A sweep visits the contacts by colour groups (multi-colour Gauss–Seidel): within a group
//! no two contacts share a moving body, so the group's local solves read nothing another
//! one writes. Between checks each contact of a large group solves and applies its impulse
//! in parallel (`parallel_group`, the one `unsafe` of the solver: disjoint writes that the
//! colouring guarantees); on a checking sweep the solves run in parallel and the impulses
//! are applied in order, so that the check sums add up in a fixed order. The groups come
//! from a greedy colouring of the (detection or seeded random) order, so the result is the
//! same on any number of threads.

use super::anderson::Anderson;
pub use super::contact::{
    apex_free_velocity, apply_cohesive_apex, assemble_delassus, local_velocity, local_velocity_now,
    natural_map, natural_map_residual, project_on_cone, Contact, Increments, Inverse, NO_BODY,
};
use super::contact::{dot, mat_vec};
use super::groups::{colour_groups, parallel_group, COLOURS, PARALLEL_GROUP};
use rayon::prelude::*;
use serde::{Deserialize, Serialize};
use tribodem_contact_laws::{solve_local, Local, LocalStatus};
use tribodem_geometry::random::SplitMix64;

/// The convergence check of LMGC90's `nlgs` (docs/VALIDATION.md §3.6 step 6).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum ConvergenceNorm {
    /// `Quad`: quadratic means, QuadDV < 1, QuadDVR < 1 and |MeanDVoR| < 1.
    #[default]
    Quad,
    /// `Maxm`: maxima instead of quadratic means.
    Maxm,
    /// `QM/16`: `Quad`, plus the maxima below 16.666.
    QuadMaxm16,
}

/// Order of the contacts in a sweep.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum ContactOrder {
    /// Detection order (particle pairs by owner, then walls).
    #[default]
    Detection,
    /// A random permutation, drawn once per step from the scenario seed and the step number
    /// (deterministic), as LMGC90's `random` storage.
    Random,
}

/// NLGS settings (LMGC90 `ExSolver(type, norm, tol, relax, gs_it1, gs_it2)`).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct NlgsSettings {
    /// Tolerance of the norm (LMGC90 `tol`, e.g. 1.666e-4).
    pub tolerance: f64,
    /// Norm.
    pub norm: ConvergenceNorm,
    /// Relaxation ω (0 < ω ≤ 1): r ← ω r_new + (1 − ω) r_old.
    pub relaxation: f64,
    /// Sweeps between convergence checks (`gs_it1`).
    pub check_every: u32,
    /// Checks at most (`gs_it2`); the solve stops after check_every × max_checks sweeps.
    pub max_checks: u32,
    /// Contact order.
    pub order: ContactOrder,
    /// Acceleration of the sweeps.
    pub acceleration: Acceleration,
}

/// Acceleration of the NLGS fixed point.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case", deny_unknown_fields)]
pub enum Acceleration {
    /// Plain NLGS, as LMGC90.
    #[default]
    None,
    /// Anderson mixing of the last `depth` sweeps ([`crate::nscd::anderson`]), safeguarded
    /// by projection onto the laws' cones and restarts; the convergence check is LMGC90's,
    /// on the last plain sweep.
    Anderson {
        /// Sweeps kept (1 … 50).
        depth: u32,
    },
}

/// What a solve reached.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct NlgsReport {
    /// Sweeps done.
    pub iterations: u32,
    /// Whether the norm fell below 1 (tolerance reached).
    pub converged: bool,
    /// Contacts with a non-zero impulse at the last check.
    pub active: usize,
    /// QuadDV (or MaxmDV) at the last check, relative to the tolerance.
    pub dv: f64,
    /// QuadDVR (or MaxmDVR) at the last check, relative to the tolerance.
    pub dvr: f64,
    /// MeanDVoR at the last check, relative to the tolerance.
    pub dvor: f64,
    /// Local solves done (contact-iterations).
    pub local_solves: u64,
}

#[derive(Default)]
struct CheckSums {
    active: usize,
    dv2: f64,
    wr2: f64,
    dvr2: f64,
    wrr: f64,
    dvor: f64,
    max_dv: f64,
    max_wr: f64,
    max_dvr: f64,
}

/// The relaxed local solution of contact c given the others' impulses (in `dv`).
#[inline]
fn relaxed_solve(c: &Contact, dv: &Increments, omega: f64) -> (Local, LocalStatus) {
    relaxed_solve_at(c, local_velocity_now(c, dv), omega)
}

/// [`relaxed_solve`] given the contact's local velocity with every reaction in place.
#[inline]
pub(super) fn relaxed_solve_at(c: &Contact, u_now: Local, omega: f64) -> (Local, LocalStatus) {
    let wr = mat_vec(&c.w, c.r);
    let u_loc = [u_now[0] - wr[0], u_now[1] - wr[1]];
    let (solved, status) = solve_local(&c.w, u_loc, &c.problem);
    let r_new = [
        omega * solved[0] + (1.0 - omega) * c.r[0],
        omega * solved[1] + (1.0 - omega) * c.r[1],
    ];
    (r_new, status)
}

/// Store a contact's new impulse and pass its change to the bodies.
#[inline]
fn update(
    c: &mut Contact,
    (r_new, status): (Local, LocalStatus),
    dv: &mut Increments,
    inv: &Inverse,
    sums: Option<&mut CheckSums>,
) {
    let dr = [r_new[0] - c.r[0], r_new[1] - c.r[1]];
    if let Some(sums) = sums {
        if r_new != [0.0, 0.0] || c.r != [0.0, 0.0] {
            add_check(sums, c, c.r, r_new, dr);
        }
    }
    if dr != [0.0, 0.0] {
        dv.apply(c, dr, inv);
    }
    c.r = r_new;
    c.status = status;
}

/// One sweep over the colour groups; check sums when `sums` is given.
fn sweep(
    contacts: &mut [Contact],
    groups: &[Vec<u32>],
    inv: &Inverse,
    dv: &mut Increments,
    omega: f64,
    mut sums: Option<&mut CheckSums>,
) {
    for (colour, group) in groups.iter().enumerate() {
        let independent = colour < COLOURS as usize;
        let parallel = independent && group.len() >= PARALLEL_GROUP;
        if parallel && sums.is_none() {
            parallel_group(contacts, group, inv, dv, omega);
        } else if parallel {
            // a checking sweep: solved in parallel, stored and applied in order so that
            // the check sums add up in a fixed order
            let solved: Vec<(Local, LocalStatus)> = {
                let (cs, d) = (&*contacts, &*dv);
                group
                    .par_iter()
                    .map(|&k| relaxed_solve(&cs[k as usize], d, omega))
                    .collect()
            };
            for (&k, result) in group.iter().zip(solved) {
                update(
                    &mut contacts[k as usize],
                    result,
                    dv,
                    inv,
                    sums.as_deref_mut(),
                );
            }
        } else {
            for &k in group {
                let result = relaxed_solve(&contacts[k as usize], dv, omega);
                update(
                    &mut contacts[k as usize],
                    result,
                    dv,
                    inv,
                    sums.as_deref_mut(),
                );
            }
        }
    }
}

/// Solve the impulses of all contacts by NLGS. `dv` must hold M⁻¹ Σ H r of the warm start
/// (see [`Increments::apply`]). `seed` draws the random order. The sweep visits the
/// contacts colour group by colour group (`colour_groups`); large groups are solved in
/// parallel, with results independent of the thread count.
pub fn solve(
    contacts: &mut [Contact],
    inv: &Inverse,
    dv: &mut Increments,
    settings: &NlgsSettings,
    seed: u64,
) -> NlgsReport {
    let mut report = NlgsReport::default();
    if contacts.is_empty() {
        report.converged = true;
        return report;
    }
    let mut order: Vec<u32> = (0..contacts.len() as u32).collect();
    if settings.order == ContactOrder::Random {
        let mut rng = SplitMix64::new(seed);
        for i in (1..order.len()).rev() {
            let j = (rng.next_u64() % (i as u64 + 1)) as usize;
            order.swap(i, j);
        }
    }
    let groups = colour_groups(contacts, &order, inv);
    let every = settings.check_every.max(1);
    let checks = settings.max_checks.max(1);
    let mut mixer = Mixer::new(contacts, settings.acceleration);
    for check in 0..checks {
        for k in 0..every {
            let checking = k + 1 == every;
            let last = checking && check + 1 == checks;
            let mut sums = CheckSums::default();
            if let Some(m) = mixer.as_mut() {
                m.before(contacts);
            }
            sweep(
                contacts,
                &groups,
                inv,
                dv,
                settings.relaxation,
                checking.then_some(&mut sums),
            );
            report.iterations += 1;
            report.local_solves += contacts.len() as u64;
            if checking {
                finish_check(&mut report, &sums, settings);
                if report.converged {
                    return report;
                }
            }
            if let (Some(m), false) = (mixer.as_mut(), last) {
                m.after(contacts, dv, inv);
            }
        }
    }
    report
}

/// The Anderson state of one solve and its flat impulse arrays.
struct Mixer {
    anderson: Anderson,
    x: Vec<f64>,
    g: Vec<f64>,
    weight: Vec<f64>,
}

impl Mixer {
    fn new(contacts: &[Contact], acceleration: Acceleration) -> Option<Mixer> {
        let Acceleration::Anderson { depth } = acceleration else {
            return None;
        };
        let mut anderson = Anderson::default();
        anderson.reset(depth as usize);
        let weight = contacts
            .iter()
            .flat_map(|c| {
                let d = 0.5 * (c.w[0][0] + c.w[1][1]);
                [d, d]
            })
            .collect();
        Some(Mixer {
            anderson,
            x: Vec::with_capacity(2 * contacts.len()),
            g: Vec::with_capacity(2 * contacts.len()),
            weight,
        })
    }

    fn flatten(contacts: &[Contact], into: &mut Vec<f64>) {
        into.clear();
        into.extend(contacts.iter().flat_map(|c| c.r));
    }

    fn before(&mut self, contacts: &[Contact]) {
        Self::flatten(contacts, &mut self.x);
    }

    /// Mix the sweep's result with the history and move the impulses (and Δv) there,
    /// projected onto each law's admissible set.
    fn after(&mut self, contacts: &mut [Contact], dv: &mut Increments, inv: &Inverse) {
        Self::flatten(contacts, &mut self.g);
        if !self.anderson.mix(&self.x, &mut self.g, &self.weight) {
            return;
        }
        for (c, r) in contacts.iter_mut().zip(self.g.chunks_exact(2)) {
            let coh = c.problem.cohesion;
            let p = project_on_cone([r[0], r[1] + coh], c.problem.friction);
            let r_new = [p[0], p[1] - coh];
            let dr = [r_new[0] - c.r[0], r_new[1] - c.r[1]];
            if dr != [0.0, 0.0] {
                dv.apply(c, dr, inv);
            }
            c.r = r_new;
        }
    }
}

fn add_check(sums: &mut CheckSums, c: &Contact, r_old: Local, r_new: Local, dr: Local) {
    let du = mat_vec(&c.w, dr);
    let w_new = mat_vec(&c.w, r_new);
    let r_mean = [0.5 * (r_old[0] + r_new[0]), 0.5 * (r_old[1] + r_new[1])];
    let wrr = 0.5 * (dot(r_old, mat_vec(&c.w, r_old)) + dot(r_new, w_new));
    let du2 = dot(du, du);
    sums.active += 1;
    sums.dv2 += du2;
    sums.wr2 += dot(w_new, w_new);
    sums.dvr2 += du2 * dot(r_mean, r_mean);
    sums.wrr += wrr;
    sums.dvor += dot(r_mean, du);
    sums.max_dv = sums.max_dv.max(du2.sqrt());
    sums.max_wr = sums.max_wr.max(dot(w_new, w_new).sqrt());
    sums.max_dvr = sums.max_dvr.max((du2 * dot(r_mean, r_mean)).sqrt());
}

fn finish_check(report: &mut NlgsReport, s: &CheckSums, settings: &NlgsSettings) {
    report.active = s.active;
    if s.active == 0 {
        // no impulse anywhere: nothing changes any more
        report.converged = true;
        report.dv = 0.0;
        report.dvr = 0.0;
        report.dvor = 0.0;
        return;
    }
    let n = s.active as f64;
    let tol = settings.tolerance;
    let ratio = |num: f64, den: f64| {
        if num == 0.0 {
            0.0
        } else {
            num / (den * tol)
        }
    };
    let quad_wr = (s.wr2 / n).sqrt();
    let mean_wrr = s.wrr / n;
    let quad_dv = ratio((s.dv2 / n).sqrt(), quad_wr);
    let quad_dvr = ratio((s.dvr2 / n).sqrt(), mean_wrr);
    let mean_dvor = ratio(s.dvor, s.wrr);
    let max_dv = ratio(s.max_dv, s.max_wr);
    let max_dvr = ratio(s.max_dvr, mean_wrr);
    let (dv, dvr) = match settings.norm {
        ConvergenceNorm::Maxm => (max_dv, max_dvr),
        _ => (quad_dv, quad_dvr),
    };
    report.dv = dv;
    report.dvr = dvr;
    report.dvor = mean_dvor;
    let quad_ok = dv < 1.0 && dvr < 1.0 && mean_dvor.abs() < 1.0;
    report.converged = match settings.norm {
        ConvergenceNorm::QuadMaxm16 => quad_ok && max_dv < 16.666 && max_dvr < 16.666,
        _ => quad_ok,
    };
}

#[cfg(test)]
mod tests {
    use super::*;
    use tribodem_contact_laws::Delassus;
    use tribodem_contact_laws::ImpulseLaw;
    use tribodem_geometry::Vector;

    /// A row of n unit discs (m = 1, I = ½) touching along x, the first moving at 1 m/s,
    /// plus `pairs` separate head-on pairs: enough contacts for parallel colour groups.
    fn system(pairs: usize) -> (Vec<Contact>, Vec<f64>, Vec<f64>, Vec<Vector>) {
        let law = ImpulseLaw::RstClb {
            normal_restitution: 1.0,
            tangential_restitution: 0.0,
            friction: 0.3,
        };
        let n = 2 * pairs + 3;
        let inv_m = vec![1.0; n];
        let inv_i = vec![2.0; n];
        let mut v = vec![Vector::ZERO; n];
        let mut contacts = Vec::new();
        let mut add = |a: usize, b: usize, v: &[Vector]| {
            let normal = Vector::new(-1.0, 0.0); // from b (right) to a (left)
            let mut c = Contact {
                a: a as u32,
                b: b as u32,
                normal,
                arm_a: -normal,
                arm_b: normal,
                ..Default::default()
            };
            let u = [(v[a] - v[b]).dot(c.tangent()), (v[a] - v[b]).dot(normal)];
            c.u_free = u;
            c.problem = law.problem(0.0, u, 1e-3, 0.5, false).unwrap();
            contacts.push(c);
        };
        for k in 0..pairs {
            v[2 * k] = Vector::new(1.0, 0.2);
            add(2 * k, 2 * k + 1, &v);
        }
        // Newton's cradle of three at the end
        let c0 = 2 * pairs;
        v[c0] = Vector::new(1.0, 0.0);
        add(c0, c0 + 1, &v);
        add(c0 + 1, c0 + 2, &v);
        let inv = Inverse {
            mass: &inv_m,
            inertia: &inv_i,
        };
        contacts.iter_mut().for_each(|c| assemble_delassus(c, &inv));
        (contacts, inv_m, inv_i, v)
    }

    fn settings() -> NlgsSettings {
        NlgsSettings {
            tolerance: 1e-12,
            norm: ConvergenceNorm::Quad,
            relaxation: 1.0,
            check_every: 1,
            max_checks: 10_000,
            order: ContactOrder::Random,
            acceleration: Acceleration::None,
        }
    }

    fn run(threads: usize) -> (Vec<Contact>, NlgsReport) {
        let (mut contacts, inv_m, inv_i, _) = system(5000);
        let inv = Inverse {
            mass: &inv_m,
            inertia: &inv_i,
        };
        let mut dv = Increments::default();
        dv.reset(inv_m.len());
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap();
        let report = pool.install(|| solve(&mut contacts, &inv, &mut dv, &settings(), 7));
        (contacts, report)
    }

    /// The natural map vanishes on the exact local solutions (open, stick, slide, cohesive
    /// tension) and not on a wrong impulse (docs/VALIDATION.md NS-9's block, μ = 0.3).
    #[test]
    fn natural_map_is_zero_exactly_on_local_solutions() {
        use tribodem_contact_laws::LocalProblem;
        let w: Delassus = [[3.0, 0.5], [0.5, 2.0]];
        let d = 2.5;
        for (u_loc, cohesion) in [
            ([0.1, 0.2], 0.0),
            ([0.05, -1.0], 0.0),
            ([2.0, -1.0], 0.0),
            ([-2.0, -1.0], 0.0),
            ([0.0, 0.3], 0.2),
            ([1.0, 0.3], 0.2),
        ] {
            let problem = LocalProblem {
                friction: 0.3,
                shift: [0.0, 0.0],
                cohesion,
            };
            let (r, _) = solve_local(&w, u_loc, &problem);
            let wr = mat_vec(&w, r);
            let u = [u_loc[0] + wr[0], u_loc[1] + wr[1]];
            let f = natural_map(r, u, &problem, d);
            assert!(f[0].abs() < 1e-12 && f[1].abs() < 1e-12, "{u_loc:?}: {f:?}");
            let wrong = [r[0] + 0.1, r[1] * 0.5 + 0.05];
            let wr = mat_vec(&w, wrong);
            let u = [u_loc[0] + wr[0], u_loc[1] + wr[1]];
            let f = natural_map(wrong, u, &problem, d);
            assert!(f[0].abs() + f[1].abs() > 1e-3, "{u_loc:?}: {f:?}");
        }
    }

    /// A column of n unit discs (m = 1) on a wall, each falling at 1 m/s before the step: the
    /// impulses that stop them are r_k = n − k (N·s) on the contact under disc k, and plain
    /// Gauss–Seidel needs O(n²) sweeps to carry them down the column.
    fn column(n: usize, acceleration: Acceleration) -> (Vec<Contact>, NlgsReport) {
        let law = ImpulseLaw::RstClb {
            normal_restitution: 0.0,
            tangential_restitution: 0.0,
            friction: 0.3,
        };
        let (inv_m, inv_i) = (vec![1.0; n], vec![2.0; n]);
        let inv = Inverse {
            mass: &inv_m,
            inertia: &inv_i,
        };
        let normal = Vector::new(0.0, 1.0); // from the disc below to the disc above
        let mut contacts: Vec<Contact> = (0..n)
            .map(|k| {
                let u = if k == 0 { [0.0, -1.0] } else { [0.0, 0.0] };
                let mut c = Contact {
                    a: k as u32,
                    b: if k == 0 { NO_BODY } else { k as u32 - 1 },
                    normal,
                    arm_a: -normal,
                    arm_b: normal,
                    u_free: u,
                    problem: law.problem(0.0, u, 1e-3, 0.5, false).unwrap(),
                    ..Default::default()
                };
                assemble_delassus(&mut c, &inv);
                c
            })
            .collect();
        // every disc's own free velocity is −1 m/s: the relative ones are zero but the wall's
        for c in contacts.iter_mut() {
            if c.b == NO_BODY {
                c.u_free = [0.0, -1.0];
            }
        }
        let mut dv = Increments::default();
        dv.reset(n);
        let s = NlgsSettings {
            tolerance: 1e-8,
            acceleration,
            ..settings()
        };
        let report = solve(&mut contacts, &inv, &mut dv, &s, 3);
        (contacts, report)
    }

    /// Anderson mixing reaches the same impulses as plain NLGS, in fewer sweeps.
    #[test]
    fn anderson_mixing_converges_to_the_nlgs_solution_in_fewer_sweeps() {
        let n = 30;
        let (plain, p) = column(n, Acceleration::None);
        let (mixed, m) = column(n, Acceleration::Anderson { depth: 10 });
        assert!(p.converged && m.converged, "{p:?} {m:?}");
        for (k, (a, b)) in plain.iter().zip(&mixed).enumerate() {
            let exact = (n - k) as f64;
            assert!(
                (a.r[1] - exact).abs() < 1e-3 * exact,
                "plain {k}: {:?}",
                a.r
            );
            assert!(
                (b.r[1] - exact).abs() < 1e-3 * exact,
                "mixed {k}: {:?}",
                b.r
            );
        }
        assert!(
            10 * m.iterations < p.iterations,
            "Anderson {} sweeps, plain {}",
            m.iterations,
            p.iterations
        );
    }

    #[test]
    fn colour_groups_share_no_moving_body() {
        let (contacts, inv_m, inv_i, _) = system(50);
        let inv = Inverse {
            mass: &inv_m,
            inertia: &inv_i,
        };
        let order: Vec<u32> = (0..contacts.len() as u32).collect();
        for group in colour_groups(&contacts, &order, &inv) {
            let mut seen = std::collections::HashSet::new();
            for k in group {
                let c = &contacts[k as usize];
                assert!(
                    seen.insert(c.a) && seen.insert(c.b),
                    "body shared in a group"
                );
            }
        }
    }

    /// Parallel colour groups give the same impulses on 1 and 2 threads, and the exact
    /// answers: a head-on pair with e = 1 swaps velocities (r_n = 1 N·s for m = 1), the
    /// cradle's simultaneous impact gives (−1/3, 2/3, 2/3) (docs/VALIDATION.md NS-4, NS-5).
    #[test]
    fn parallel_sweeps_are_thread_count_independent_and_exact() {
        let (one, report) = run(1);
        let (two, _) = run(2);
        assert!(report.converged, "{report:?}");
        for (a, b) in one.iter().zip(&two) {
            assert_eq!(a.r, b.r);
        }
        assert!((one[0].r[1] - 1.0).abs() < 1e-9, "{:?}", one[0].r);
        // the cradle: impulses 4/3 and 2/3 give v = (1 − 4/3, 4/3 − 2/3, 2/3)
        let n = one.len();
        assert!(
            (one[n - 2].r[1] - 4.0 / 3.0).abs() < 1e-6,
            "{:?}",
            one[n - 2].r
        );
        assert!(
            (one[n - 1].r[1] - 2.0 / 3.0).abs() < 1e-6,
            "{:?}",
            one[n - 1].r
        );
    }
}
