//! The systems of one Moreau–Jean step.

use super::dump::{write_if_wanted, NscdDump};
use super::nlgs::{self, Contact, Increments, Inverse, NlgsReport, NO_BODY};
use super::{NscdConfig, NscdLawTable};
use crate::shared::incoming_contact_force;
use crate::shared::{outside_domain, StepFlags};
use bevy_ecs::prelude::*;
use tribodem_contact_laws::{ContactHistory, ImpulseLaw, Local, LocalStatus};
use tribodem_core::*;
use tribodem_geometry::{cross, disc_disc, disc_half_plane, disc_segment, Vector};

/// Where a contact of the step comes from.
#[derive(Clone, Copy, Debug, PartialEq)]
enum Source {
    /// Pair k of the Verlet list.
    Pair(usize),
    /// Wall candidate k.
    Wall(usize),
}

/// Working arrays of the step, kept to avoid allocating every step.
#[derive(Resource, Default)]
pub struct NscdWorkspace {
    contacts: Vec<Contact>,
    sources: Vec<Source>,
    increments: Increments,
    /// M⁻¹ H (0, c): the velocities the cohesive apex shifts give, for the residual's scale.
    apex: Increments,
    inverse_inertia: Vec<f64>,
    free_velocity: Vec<Vector>,
    /// Positions at the predicted configuration q_m (m).
    predicted: Vec<Vector>,
}

/// Solver statistics of the run (`/nscd` records every step's).
#[derive(Resource, Clone, Copy, Debug, Default, PartialEq)]
pub struct NscdStats {
    /// The last step's solve.
    pub last: NlgsReport,
    /// Contacts in the last step's problem.
    pub contacts: usize,
    /// Steps whose NLGS stopped at its iteration cap without reaching the tolerance.
    pub unconverged_steps: u64,
    /// The first of them.
    pub first_unconverged_step: Option<u64>,
    /// NLGS sweeps over the run.
    pub sweeps: u64,
    /// Local solves over the run (contact-iterations).
    pub local_solves: u64,
    /// The last step's natural-map residual ([`nlgs::natural_map_residual`]): the same
    /// measure as Siconos' `fc2d_compute_error`, whatever solver found the impulses.
    pub residual: f64,
    /// The last step's net force on the free bodies, |Σ m (v⁺ − v)/h| (N): the inertial
    /// force, which vanishes in a quasi-static balance.
    pub net_force: f64,
    /// The last step's contact force on the prescribed (driven) bodies, |Σ R| (N): the load
    /// (a bead), which fixed particles and walls support. net_force / driven_force is the share
    /// of the load that goes into accelerating the free bodies instead of into the supports.
    pub driven_force: f64,
}

/// Prescribed particles drift with their velocity (what the explicit first half does for
/// them), so that the drives see the same positions under both solvers.
pub fn advance_prescribed(config: Res<IntegratorConfig>, mut store: ResMut<ParticleStore>) {
    let h = config.dt;
    let s = &mut *store;
    for i in 0..s.len() {
        if s.motion[i] == Motion::Prescribed {
            s.position[i] += s.velocity[i] * h;
            s.angle[i] += s.angular_velocity[i] * h;
        }
    }
}

/// Gap and normal of a wall contact of a disc at x with radius r; the shape is taken at
/// the predicted configuration (moved back by θ h v from the end of the step).
fn wall_geometry(shape: &WallShape, back: Vector, x: Vector, r: f64) -> Option<(f64, Vector)> {
    let g = match *shape {
        WallShape::HalfPlane { point, normal } => Some(disc_half_plane(x, r, point - back, normal)),
        WallShape::Segment { start, end } => disc_segment(x, r, start - back, end - back),
    }?;
    Some((-g.overlap, g.normal))
}

/// Solve one Moreau–Jean step (see the module docs of [`super`]).
#[expect(
    clippy::too_many_arguments,
    reason = "a system: its parameters are the resources it reads and writes"
)]
pub fn nscd_step(
    integrator: Res<IntegratorConfig>,
    config: Res<NscdConfig>,
    laws: Res<NscdLawTable>,
    groups: Res<ParticleGroups>,
    clock: Res<SimulationClock>,
    health: Res<HealthConfig>,
    mut store: ResMut<ParticleStore>,
    mut pairs: ResMut<ContactStore>,
    mut walls: ResMut<WallStore>,
    mut ledger: ResMut<EnergyLedger>,
    mut work: ResMut<NscdWorkspace>,
    mut stats: ResMut<NscdStats>,
    mut flags: ResMut<StepFlags>,
    dump: Option<Res<NscdDump>>,
) {
    let (h, theta, g) = (integrator.dt, config.theta, integrator.gravity);
    let s = &mut *store;
    let n = s.len();
    let w = &mut *work;
    w.inverse_inertia.clear();
    w.inverse_inertia.extend((0..n).map(|i| {
        if s.motion[i].is_free() {
            1.0 / s.inertia[i]
        } else {
            0.0
        }
    }));
    // free velocities and the predicted configuration q_m
    let mut external = 0.0;
    w.free_velocity.clear();
    w.predicted.clear();
    for i in 0..n {
        let v = s.velocity[i];
        if s.motion[i].is_free() {
            let f = g * s.mass[i] + s.applied(i);
            let v_free = v + f * (h / s.mass[i]);
            external += f.dot(v + v_free) * 0.5 * h;
            w.free_velocity.push(v_free);
            w.predicted.push(s.position[i] + v * ((1.0 - theta) * h));
        } else {
            // driven bodies already moved to the end of the step
            w.free_velocity.push(v);
            w.predicted.push(s.position[i] - v * (theta * h));
        }
    }
    detect(w, s, &pairs, &walls, &laws, &groups, &config, h, theta);
    let inv = Inverse {
        mass: &s.inverse_mass,
        inertia: &w.inverse_inertia,
    };
    w.increments.reset(n);
    for c in w.contacts.iter_mut() {
        nlgs::assemble_delassus(c, &inv);
    }
    for c in &w.contacts {
        if c.r != [0.0, 0.0] {
            w.increments.apply(c, c.r, &inv);
        }
    }
    let seed = config.seed ^ clock.step.wrapping_mul(0x9E37_79B9_7F4A_7C15);
    if let Some(dump) = dump.as_deref() {
        let step = clock.step + 1;
        write_if_wanted(
            dump,
            step,
            &w.contacts,
            &inv,
            &w.increments,
            &config.nlgs,
            seed,
        );
    }
    let report = nlgs::solve(&mut w.contacts, &inv, &mut w.increments, &config.nlgs, seed);
    stats.residual = nlgs::natural_map_residual(&w.contacts, &w.increments, &mut w.apex, &inv);
    let energy = book_contacts(w, s, &mut pairs, &mut walls, h);
    stats.driven_force = energy.driven_force.length();
    ledger.friction += energy.friction;
    ledger.damping += energy.normal;
    ledger.external_work += external + energy.driven;
    ledger.stored = 0.0;
    ledger.contacts = w.contacts.iter().filter(|c| c.r != [0.0, 0.0]).count() as u64;
    stats.net_force = update_motion(w, s, h, theta, &mut ledger, &mut flags, &health).length();
    stats.last = report;
    stats.contacts = w.contacts.len();
    stats.sweeps += report.iterations as u64;
    stats.local_solves += report.local_solves;
    if !report.converged {
        stats.unconverged_steps += 1;
        stats.first_unconverged_step.get_or_insert(clock.step + 1);
    }
}

/// Build the contacts of the step from the Verlet list and the wall candidates.
#[expect(
    clippy::too_many_arguments,
    reason = "the workspace, the store and the step's geometry"
)]
fn detect(
    w: &mut NscdWorkspace,
    s: &ParticleStore,
    pairs: &ContactStore,
    walls: &WallStore,
    laws: &NscdLawTable,
    groups: &ParticleGroups,
    config: &NscdConfig,
    h: f64,
    theta: f64,
) {
    w.contacts.clear();
    w.sources.clear();
    // taken out while `enrol` borrows the workspace
    let predicted = std::mem::take(&mut w.predicted);
    let nl = &pairs.neighbours;
    let velocity = |i: usize, arm: Vector| (s.velocity[i], s.angular_velocity[i], arm);
    for k in 0..nl.len() {
        let (a, b) = (nl.owners[k] as usize, nl.partners[k] as usize);
        if !(s.motion[a].is_free() || s.motion[b].is_free()) {
            continue; // neither moves under impulses (W = 0): nothing to solve
        }
        let Some(law) = laws.law(s.material[a], s.material[b], groups.same(a, b)) else {
            continue;
        };
        let Some(geo) = disc_disc(predicted[a], s.radius[a], predicted[b], s.radius[b]) else {
            continue;
        };
        let gap = -geo.overlap;
        if gap > config.alert_distance.max(law.range()) {
            continue;
        }
        let (n, arm_a, arm_b) = (
            geo.normal,
            -geo.normal * s.radius[a],
            geo.normal * s.radius[b],
        );
        let mut c = Contact {
            a: a as u32,
            b: b as u32,
            normal: n,
            arm_a,
            arm_b,
            ..Default::default()
        };
        let before = relative(&c, velocity(a, arm_a), Some(velocity(b, arm_b)));
        let free = relative(
            &c,
            (w.free_velocity[a], s.angular_velocity[a], arm_a),
            Some((w.free_velocity[b], s.angular_velocity[b], arm_b)),
        );
        c.u_free = free;
        enrol(
            w,
            c,
            law,
            gap,
            before,
            &pairs.history[k],
            (h, theta),
            Source::Pair(k),
        );
    }
    for (k, cand) in walls.candidates.iter().enumerate() {
        let (i, wall) = (cand.particle as usize, cand.wall as usize);
        if !s.motion[i].is_free() {
            continue; // a driven body against a wall: W = 0, nothing to solve
        }
        let Some(law) = laws.law(s.material[i], walls.materials[wall], false) else {
            continue;
        };
        let vw = walls.velocities[wall];
        let back = vw * (theta * h);
        let Some((gap, n)) = wall_geometry(&walls.shapes[wall], back, predicted[i], s.radius[i])
        else {
            continue;
        };
        if gap > config.alert_distance.max(law.range()) {
            continue;
        }
        let arm = -n * s.radius[i];
        let mut c = Contact {
            a: i as u32,
            b: NO_BODY,
            normal: n,
            arm_a: arm,
            ..Default::default()
        };
        let wall_motion = (vw, 0.0, Vector::ZERO);
        let before = relative(&c, velocity(i, arm), Some(wall_motion));
        let free = relative(
            &c,
            (w.free_velocity[i], s.angular_velocity[i], arm),
            Some(wall_motion),
        );
        c.u_free = free;
        enrol(
            w,
            c,
            law,
            gap,
            before,
            &walls.history[k],
            (h, theta),
            Source::Wall(k),
        );
    }
    w.predicted = predicted; // back into the workspace, keeping its allocation
}

/// Add a detected contact to the step's problem with its law's local problem and the warm
/// start from its history (impulse in `tangential`, stick flag in `extra`); a law with no
/// reaction this step leaves it out.
#[expect(
    clippy::too_many_arguments,
    reason = "the workspace, the store and the step's geometry"
)]
fn enrol(
    w: &mut NscdWorkspace,
    mut c: Contact,
    law: &ImpulseLaw,
    gap: f64,
    before: Local,
    history: &ContactHistory,
    (h, theta): (f64, f64),
    source: Source,
) {
    let Some(problem) = law.problem(gap, before, h, theta, history.extra == 1.0) else {
        return;
    };
    c.problem = problem;
    c.r = [history.tangential.x, history.tangential.y];
    w.contacts.push(c);
    w.sources.push(source);
}

/// Local relative velocity of a over b, each given as (v, ω, arm).
fn relative(c: &Contact, a: (Vector, f64, Vector), b: Option<(Vector, f64, Vector)>) -> Local {
    let (t, n) = (c.tangent(), c.normal);
    let ua = nlgs::local_velocity(a.0, a.1, a.2, t, n);
    match b {
        Some(b) => {
            let ub = nlgs::local_velocity(b.0, b.1, b.2, t, n);
            [ua[0] - ub[0], ua[1] - ub[1]]
        }
        None => ua,
    }
}

#[derive(Default)]
struct ImpulseWork {
    friction: f64,
    normal: f64,
    driven: f64,
    /// Mean contact force on the prescribed (driven) bodies (N): the load; fixed particles
    /// and walls are supports.
    driven_force: Vector,
}

/// Mean forces r/h into the force arrays (owner side, as the explicit solver), histories for
/// the warm start, and the work of the impulses.
fn book_contacts(
    w: &NscdWorkspace,
    s: &mut ParticleStore,
    pairs: &mut ContactStore,
    walls: &mut WallStore,
    h: f64,
) -> ImpulseWork {
    pairs.force.iter_mut().for_each(|f| *f = Vector::ZERO);
    pairs.partner_torque.iter_mut().for_each(|t| *t = 0.0);
    pairs
        .history
        .iter_mut()
        .for_each(|x| *x = ContactHistory::default());
    walls.force.iter_mut().for_each(|f| *f = Vector::ZERO);
    walls
        .history
        .iter_mut()
        .for_each(|x| *x = ContactHistory::default());
    walls.reaction.iter_mut().for_each(|r| *r = Vector::ZERO);
    let mut out = ImpulseWork::default();
    for (c, src) in w.contacts.iter().zip(&w.sources) {
        let after = nlgs::local_velocity_now(c, &w.increments);
        let mean = [
            0.5 * (c.u_free[0] + after[0]),
            0.5 * (c.u_free[1] + after[1]),
        ];
        out.friction -= c.r[0] * mean[0];
        out.normal -= c.r[1] * mean[1];
        // the work of a driven body on the free ones: with U = U_a − U_b, the free body's
        // kinetic energy changes by r·Ū − r·U_a when a is driven, r·Ū + r·U_b when b is
        let (t, n) = (c.tangent(), c.normal);
        let point =
            |i: usize, arm| nlgs::local_velocity(s.velocity[i], s.angular_velocity[i], arm, t, n);
        let a = c.a as usize;
        let force = c.global(c.r) / h;
        if !s.motion[a].is_free() {
            let u = point(a, c.arm_a);
            out.driven -= c.r[0] * u[0] + c.r[1] * u[1];
        }
        if s.motion[a] == Motion::Prescribed {
            out.driven_force += force;
        }
        let stuck = if c.status == LocalStatus::Stick && c.r[1] > 0.0 {
            1.0
        } else {
            0.0
        };
        let history = ContactHistory {
            tangential: Vector::new(c.r[0], c.r[1]),
            rolling: 0.0,
            extra: stuck,
        };
        s.force[a] += force;
        s.torque[a] += cross(c.arm_a, force);
        match *src {
            Source::Pair(k) => {
                let b = c.b as usize;
                if !s.motion[b].is_free() {
                    let u = point(b, c.arm_b);
                    out.driven += c.r[0] * u[0] + c.r[1] * u[1];
                }
                if s.motion[b] == Motion::Prescribed {
                    out.driven_force -= force;
                }
                pairs.force[k] = force;
                pairs.partner_torque[k] = cross(c.arm_b, -force);
                pairs.history[k] = history;
            }
            Source::Wall(k) => {
                let wall = walls.candidates[k].wall as usize;
                let u = relative(c, (walls.velocities[wall], 0.0, Vector::ZERO), None);
                out.driven += c.r[0] * u[0] + c.r[1] * u[1];
                walls.force[k] = force;
                walls.reaction[wall] -= force;
                walls.history[k] = history;
            }
        }
    }
    out
}

/// v⁺ = v_free + Δv, q⁺ = q + h((1 − θ)v + θv⁺) for free particles; kinetic energy; NaN
/// and escape flags. Returns the net force on the free bodies, Σ m (v⁺ − v)/h (N).
fn update_motion(
    w: &NscdWorkspace,
    s: &mut ParticleStore,
    h: f64,
    theta: f64,
    ledger: &mut EnergyLedger,
    flags: &mut StepFlags,
    health: &HealthConfig,
) -> Vector {
    let (mut kinetic, mut rotational) = (0.0, 0.0);
    let mut momentum_change = Vector::ZERO;
    let mut out = StepFlags::default();
    let dv = &w.increments;
    for i in 0..s.len() {
        if s.motion[i].is_free() {
            let v_new = w.free_velocity[i] + dv.velocity[i];
            let omega_new = s.angular_velocity[i] + dv.angular[i];
            momentum_change += (v_new - s.velocity[i]) * s.mass[i];
            s.position[i] += (s.velocity[i] * (1.0 - theta) + v_new * theta) * h;
            s.angle[i] += (s.angular_velocity[i] * (1.0 - theta) + omega_new * theta) * h;
            s.velocity[i] = v_new;
            s.angular_velocity[i] = omega_new;
            let rot = 0.5 * s.inertia[i] * omega_new * omega_new;
            kinetic += 0.5 * s.mass[i] * v_new.length_squared() + rot;
            rotational += rot;
        }
        let x = s.position[i];
        if out.first_non_finite.is_none() && !(x.is_finite() && s.velocity[i].is_finite()) {
            out.first_non_finite = Some(i);
        }
        let (lo, hi) = (health.domain_min, health.domain_max);
        if out.first_escaped.is_none() && outside_domain(x, lo, hi) {
            out.first_escaped = Some(i);
        }
    }
    ledger.kinetic = kinetic;
    ledger.rotational = rotational;
    *flags = out;
    momentum_change / h
}

/// Total forces (mean contact force over the step + gravity + applied) and reactions on the
/// bodies and walls, for servos and the recording. The work of driven bodies and walls is
/// booked exactly by [`nscd_step`].
pub fn nscd_reactions(
    integrator: Res<IntegratorConfig>,
    mut store: ResMut<ParticleStore>,
    contacts: Res<ContactStore>,
    walls_store: Res<WallStore>,
    mut bodies: Query<(&ParticleId, &mut Reaction), (With<RigidBody>, Without<Wall>)>,
    mut walls: Query<(&Wall, &mut Reaction), Without<RigidBody>>,
) {
    let g = integrator.gravity;
    let s = &mut *store;
    for i in 0..s.len() {
        let (f, t) = incoming_contact_force(&contacts, i);
        s.force[i] += f;
        s.torque[i] += t;
    }
    // the reactions are the contact forces alone, before gravity and the applied force
    for (id, mut r) in &mut bodies {
        r.0 = s.force[id.0 as usize];
    }
    for i in 0..s.len() {
        if s.motion[i].is_free() {
            let body = g * s.mass[i] + s.applied(i);
            s.force[i] += body;
        }
    }
    for (wall, mut r) in &mut walls {
        r.0 = walls_store
            .reaction
            .get(wall.index as usize)
            .copied()
            .unwrap_or(Vector::ZERO);
    }
}

/// `/nscd` every step: contacts, sweeps, the norms reached, convergence.
pub fn record_nscd(
    clock: Res<SimulationClock>,
    stats: Res<NscdStats>,
    halt: Res<Halt>,
    mut recorder: ResMut<Recorder>,
) {
    if recorder.writer.is_none() || halt.diagnosis.is_some() {
        return;
    }
    let r = stats.last;
    recorder.scalars(
        "/nscd",
        "tribodem.Nscd",
        clock.time,
        &[
            ("time", clock.time),
            ("contacts", stats.contacts as f64),
            ("active", r.active as f64),
            ("iterations", r.iterations as f64),
            ("converged", r.converged as u8 as f64),
            ("dv", r.dv),
            ("dvr", r.dvr),
            ("dvor", r.dvor),
            ("residual", stats.residual),
            ("net_force", stats.net_force),
            ("driven_force", stats.driven_force),
        ],
    );
}
