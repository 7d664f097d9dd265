//! Recording of every step (scalars, bodies, walls) and of particle frames at an interval.

use bevy_ecs::prelude::*;
use tribodem_core::*;
use tribodem_io::channels::{
    BondBreakRecord, BondList, BondStates, Groups, PairForces, PairHistories, RestartState,
    WallHistories,
};
use tribodem_io::ParticleFrame;

/// Total steps of the run (the last step always gets a particle frame).
#[derive(Resource, Clone, Copy, Debug, Default, PartialEq)]
pub struct RunPlan {
    /// Total steps.
    pub total_steps: u64,
}

type FrameQuery<'w, 's> = Query<
    'w,
    's,
    (
        &'static ParticleId,
        &'static Position,
        &'static Velocity,
        &'static Angle,
        &'static AngularVelocity,
        &'static Radius,
        &'static MaterialIndex,
    ),
>;

/// The particle frame of the current state, rows ordered by particle id; the forces and
/// torques are the solver's (zero before the first step).
pub fn particle_frame(
    clock: &SimulationClock,
    particles: &FrameQuery,
    store: &ParticleStore,
) -> ParticleFrame {
    let n = particles.iter().len();
    let mut rows = vec![[0.0; 13]; n];
    for (id, x, v, a, w, r, m) in particles {
        let i = id.0 as usize;
        let f = store.force.get(i).copied().unwrap_or_default();
        let t = store.torque.get(i).copied().unwrap_or_default();
        rows[i] = [
            id.0 as f64,
            x.0.x,
            x.0.y,
            0.0,
            r.0,
            v.0.x,
            v.0.y,
            a.0,
            w.0,
            f.x,
            f.y,
            t,
            m.0 as f64,
        ];
    }
    ParticleFrame {
        step: clock.step,
        time: clock.time,
        rows,
    }
}

type BodyQuery<'w, 's> = Query<
    'w,
    's,
    (
        &'static RigidBody,
        &'static Position,
        &'static Velocity,
        &'static AngularVelocity,
        &'static Reaction,
        &'static Radius,
        &'static DriveStart,
    ),
>;

fn write_bodies_and_walls(
    recorder: &mut Recorder,
    time: f64,
    inertial: &InertialNumberInputs,
    bodies: &BodyQuery,
    walls: &Query<(&Wall, &Reaction)>,
) {
    for (body, x, v, w, r, radius, start) in bodies {
        let inertial_number = inertial.inertial_number(radius.0, v.0.length(), r.0.length());
        recorder.scalars(
            &format!("/bodies/{}", body.name),
            "tribodem.Body",
            time,
            &[
                ("time", time),
                ("x", x.0.x),
                ("y", x.0.y),
                ("vx", v.0.x),
                ("vy", v.0.y),
                ("omega", w.0),
                ("fx", r.0.x),
                ("fy", r.0.y),
                ("inertial_number", inertial_number),
                ("servo_integral", start.servo_integral),
            ],
        );
    }
    for (wall, r) in walls {
        recorder.scalars(
            &format!("/walls/{}", wall.name),
            "tribodem.Wall",
            time,
            &[
                ("time", time),
                ("dx", wall.displacement.x),
                ("dy", wall.displacement.y),
                ("vx", wall.velocity.x),
                ("vy", wall.velocity.y),
                ("fx", r.0.x),
                ("fy", r.0.y),
            ],
        );
    }
}

/// Bond counts and energies every step (`/bonds`), and one `/bonds/breaks` message per
/// break (a crack): where, which way, in which mode, and the energy released.
fn write_bonds(
    recorder: &mut Recorder,
    time: f64,
    ledger: &EnergyLedger,
    bonds: &BondStore,
    breaks: &BondBreaks,
) {
    if bonds.pairs.is_empty() {
        return;
    }
    let [tension, shear] = bonds.breaks;
    recorder.scalars(
        "/bonds",
        "tribodem.Bonds",
        time,
        &[
            ("time", time),
            ("intact", bonds.intact_count as f64),
            ("cracks", (tension + shear) as f64),
            ("cracks_tension", tension as f64),
            ("cracks_shear", shear as f64),
            ("new_cracks", breaks.0.len() as f64),
            ("bond_strain_energy", bonds.strain_energy),
            ("bond_failure_energy", ledger.bond_failure),
        ],
    );
    for b in &breaks.0 {
        let record = BondBreakRecord {
            a: b.particles.0,
            b: b.particles.1,
            bond: b.bond,
            crack_angle: b.crack_angle,
            energy: b.energy,
            mode: b.mode.name().to_owned(),
            step: b.step,
            time: b.time,
            x: b.position.x,
            y: b.position.y,
        };
        let (topic, schema) = (BondBreakRecord::TOPIC, BondBreakRecord::SCHEMA);
        recorder.typed(topic, schema, time, &record);
    }
}

/// The pair forces at a particle frame (`/forces`): every particle–particle contact that
/// carries force and every intact bond, as parallel arrays `i`, `j`, `force` (magnitude,
/// N) and `bond` (1 for a bond), for force-chain pictures.
fn write_interactions(
    recorder: &mut Recorder,
    clock: &SimulationClock,
    contacts: &ContactStore,
    bonds: &BondStore,
) {
    let mut pairs = PairForces {
        step: clock.step,
        time: clock.time,
        ..Default::default()
    };
    let mut push = |a: u32, b: u32, force: f64, bond: u8| {
        pairs.i.push(a);
        pairs.j.push(b);
        pairs.force.push(force);
        pairs.bond.push(bond);
    };
    let n = &contacts.neighbours;
    for (k, (&a, &b)) in n.owners.iter().zip(&n.partners).enumerate() {
        let magnitude = contacts.force.get(k).map_or(0.0, |v| v.length());
        if magnitude > 0.0 {
            push(a, b, magnitude, 0);
        }
    }
    for (k, &(a, b)) in bonds.pairs.iter().enumerate() {
        if bonds.intact[k] {
            let st = bonds.states[k];
            push(a, b, st.normal_force.hypot(st.shear_force), 1);
        }
    }
    let (topic, schema) = (PairForces::TOPIC, PairForces::SCHEMA);
    recorder.typed(topic, schema, clock.time, &pairs);
}

/// The state a run restarts from, beyond the particle frame and the per-step channels
/// (`/state`): every non-empty contact history (particle pairs and particle–wall pairs), and
/// every bond's forces, moment, opening and whether it is intact.
fn write_restart_state(
    recorder: &mut Recorder,
    clock: &SimulationClock,
    contacts: &ContactStore,
    walls: &WallStore,
    bonds: &BondStore,
) {
    let zero = tribodem_contact_laws::ContactHistory::default();
    let row = |h: &tribodem_contact_laws::ContactHistory| {
        [h.tangential.x, h.tangential.y, h.rolling, h.extra]
    };
    let n = &contacts.neighbours;
    let mut pairs = PairHistories::default();
    for (k, h) in contacts.history.iter().enumerate() {
        if *h != zero {
            pairs.owner.push(n.owners[k]);
            pairs.partner.push(n.partners[k]);
            pairs.history.extend(row(h));
        }
    }
    let mut wall_pairs = WallHistories::default();
    for (c, h) in walls.candidates.iter().zip(&walls.history) {
        if *h != zero {
            wall_pairs.particle.push(c.particle);
            wall_pairs.wall.push(c.wall);
            wall_pairs.history.extend(row(h));
        }
    }
    let state = RestartState {
        bonds: BondStates {
            breaks: bonds.breaks,
            intact: bonds.intact.clone(),
            state: bonds
                .states
                .iter()
                .flat_map(|s| [s.normal_force, s.shear_force, s.moment, s.opening])
                .collect(),
        },
        contacts: pairs,
        step: clock.step,
        time: clock.time,
        walls: wall_pairs,
    };
    recorder.typed(
        RestartState::TOPIC,
        RestartState::SCHEMA,
        clock.time,
        &state,
    );
}

/// Write this step: scalars, bodies and walls every step, particles at the interval.
/// Nothing is written for a step that failed the health check, so the recording ends at
/// the last good step.
#[expect(
    clippy::too_many_arguments,
    reason = "a system: its parameters are the resources it reads and writes"
)]
pub fn record_step(
    clock: Res<SimulationClock>,
    ledger: Res<EnergyLedger>,
    contacts: Res<ContactStore>,
    plan: Res<RunPlan>,
    halt: Res<Halt>,
    mut recorder: ResMut<Recorder>,
    particles: FrameQuery,
    bodies: BodyQuery,
    walls: Query<(&Wall, &Reaction)>,
    inertial: Res<InertialNumberInputs>,
    bonds: (Res<BondStore>, Res<BondBreaks>),
    stores: (Res<WallStore>, Res<ParticleStore>),
) {
    let (walls_store, store) = stores;
    if recorder.writer.is_none() {
        return;
    }
    if halt.diagnosis.is_some() {
        recorder.flush();
        return;
    }
    let t = clock.time;
    recorder.scalars(
        "/scalars",
        "tribodem.Scalars",
        t,
        &[
            ("step", clock.step as f64),
            ("time", t),
            ("kinetic_energy", ledger.kinetic),
            ("rotational_energy", ledger.rotational),
            ("elastic_energy", ledger.stored),
            ("friction_dissipation", ledger.friction),
            ("damping_dissipation", ledger.damping),
            ("local_damping_dissipation", ledger.local_damping),
            ("bond_failure_energy", ledger.bond_failure),
            ("external_work", ledger.external_work),
            ("energy_balance", ledger.balance()),
            ("contacts", ledger.contacts as f64),
            ("neighbour_builds", contacts.neighbours.builds as f64),
        ],
    );
    write_bodies_and_walls(&mut recorder, t, &inertial, &bodies, &walls);
    write_bonds(&mut recorder, t, &ledger, &bonds.0, &bonds.1);
    if clock.step.is_multiple_of(recorder.state_interval) || clock.step == plan.total_steps {
        let frame = particle_frame(&clock, &particles, &store);
        recorder.frame(&frame);
        write_interactions(&mut recorder, &clock, &contacts, &bonds.0);
        let restart = recorder.restart_interval;
        if (restart > 0 && clock.step.is_multiple_of(restart)) || clock.step == plan.total_steps {
            write_restart_state(&mut recorder, &clock, &contacts, &walls_store, &bonds.0);
        }
    }
}

/// Write the initial state (step 0) before the first step.
pub fn record_initial_state(world: &mut World) {
    let bond_list = world.get_resource::<BondStore>().and_then(|b| {
        (!b.pairs.is_empty()).then(|| {
            let (a, b): (Vec<u32>, Vec<u32>) = b.pairs.iter().copied().unzip();
            BondList { a, b }
        })
    });
    // the group (column) of each particle, when any has one (`tribodem render --color group`)
    let groups = world
        .get_resource::<ParticleGroups>()
        .filter(|g| g.0.iter().any(|&x| x != 0))
        .map(|g| Groups {
            groups: g.0.clone(),
        });
    let mut state: bevy_ecs::system::SystemState<(
        Res<SimulationClock>,
        ResMut<Recorder>,
        FrameQuery,
        BodyQuery,
        Query<(&Wall, &Reaction)>,
        Res<InertialNumberInputs>,
        Res<ParticleStore>,
    )> = bevy_ecs::system::SystemState::new(world);
    let Ok((clock, mut recorder, particles, bodies, walls, inertial, store)) = state.get_mut(world)
    else {
        return;
    };
    if recorder.writer.is_none() {
        return;
    }
    write_bodies_and_walls(&mut recorder, clock.time, &inertial, &bodies, &walls);
    let frame = particle_frame(&clock, &particles, &store);
    recorder.frame(&frame);
    // the bonds as installed: with `/bonds/breaks`, any later bond network follows
    if let Some(bonds) = bond_list {
        recorder.typed(BondList::TOPIC, BondList::SCHEMA, clock.time, &bonds);
    }
    if let Some(groups) = groups {
        recorder.typed(Groups::TOPIC, Groups::SCHEMA, clock.time, &groups);
    }
}
