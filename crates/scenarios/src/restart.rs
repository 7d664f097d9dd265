//! Restart a run from a recording's full-state frame.
//!
//! A restart file is just a recording: the particle frame (positions, velocities, angles,
//! spins, the total forces the next half-kick uses), the per-step channels (bodies, walls:
//! positions, drives' reactions; `/scalars`: the cumulative energies) and, every
//! `restart_interval` steps, `/state` (contact histories, bond states). The world is built
//! again from the embedded scenario, this state is put into it before its first step, and
//! the run continues: bit-identical to the original (tests/recording.rs).

use crate::{prepare, Experiment, ScenarioError};
use bevy_ecs::prelude::World;
use bevy_ecs::system::RunSystemOnce;
use serde_json::Value;
use std::path::Path;
use tribodem_contact_laws::{BondState, ContactHistory};
use tribodem_core::*;
use tribodem_geometry::{Vector, WallCandidate};
use tribodem_io::channels::{history_columns, RestartState};
use tribodem_io::{ParticleFrame, Recording};

/// A run rebuilt from a recording and put in the state of one of its full-state frames.
pub struct Restarted {
    /// The experiment, recording to the restart's output, its clock at `from`.
    pub experiment: Experiment,
    /// The step restarted from.
    pub from: u64,
    /// Its time (s).
    pub time: f64,
}

/// The scenario embedded in a recording: (text, source name, the step count it was run
/// with when it overrode the stages').
pub fn embedded_scenario(rec: &Recording) -> Result<(&str, String, Option<u64>), ScenarioError> {
    let Some(text) = rec.metadata.get("scenario") else {
        return Err(ScenarioError::recording(
            "the recording has no embedded scenario (metadata record `tribodem`)",
        ));
    };
    let source = rec
        .metadata
        .get("scenario_source")
        .cloned()
        .unwrap_or_default();
    let steps = rec
        .metadata
        .get("steps")
        .and_then(|s| s.parse::<u64>().ok());
    Ok((text, source, steps))
}

/// The run of `rec` rebuilt and restored at its last full-state frame at or before `step`,
/// recording to `out`; it runs on to the recording's last step.
pub fn restart(
    rec: &Recording,
    step: u64,
    out: &Path,
    threads: usize,
    tool_version: &str,
) -> Result<Restarted, ScenarioError> {
    let (text, source, steps) = embedded_scenario(rec)?;
    let states: Vec<RestartState> = rec
        .topic(RestartState::TOPIC)
        .filter_map(|m| serde_json::from_slice(&m.data).ok())
        .collect();
    let Some(state) = states.iter().rfind(|s| s.step <= step) else {
        let have: Vec<u64> = states.iter().map(|s| s.step).collect();
        return Err(ScenarioError::recording(format!("no full-state frame at or before step {step}; the recording has them at steps {have:?}")));
    };
    let from = state.step;
    let frame = rec
        .topic("/particles")
        .filter_map(|m| ParticleFrame::from_json(&m.data).ok())
        .find(|f| f.step == from)
        .ok_or_else(|| ScenarioError::recording("the full-state step has no particle frame"))?;
    let (_, mut experiment) = prepare(text, &source, threads, steps, Some(out), tool_version)?;
    let last = experiment.info.total_steps;
    if step > last {
        return Err(ScenarioError::recording(format!(
            "--from {step}: the recorded run has {last} steps"
        )));
    }
    restore(&mut experiment.simulation, rec, &frame, state)?;
    tribodem_solvers::shared::record_initial_state(&mut experiment.simulation.world);
    Ok(Restarted {
        experiment,
        from,
        time: frame.time,
    })
}

fn json_at(rec: &Recording, topic: &str, time: f64) -> Option<Value> {
    rec.topic(topic)
        .filter_map(|m| serde_json::from_slice::<Value>(&m.data).ok())
        .find(|v| v["time"].as_f64() == Some(time))
}

/// A recorded history row: tangential x, y, rolling, extra; recordings written before the
/// history had one free slot have a fifth column, always zero for the built-in laws.
fn history(row: &[f64]) -> ContactHistory {
    ContactHistory {
        tangential: Vector::new(row[0], row[1]),
        rolling: row[2],
        extra: row[3],
    }
}

/// Put the recorded state of `frame` (and its `/state`) into a freshly built simulation.
fn restore(
    sim: &mut Simulation,
    rec: &Recording,
    frame: &ParticleFrame,
    state: &RestartState,
) -> Result<(), ScenarioError> {
    let world = &mut sim.world;
    restore_particles(world, frame)?;
    restore_drives(world, rec, frame)?;
    restore_energies(world, rec, frame.time)?;
    restore_bonds(world, state)?;
    restore_contacts(world, frame, state)?;
    restore_wall_contacts(world, state)?;
    let mut clock = world.resource_mut::<SimulationClock>();
    clock.step = frame.step;
    clock.time = frame.time;
    Ok(())
}

/// Positions, velocities, angles and spins into the components; the frame's total forces
/// and torques into the solver arrays, which the first half-kick uses.
fn restore_particles(world: &mut World, frame: &ParticleFrame) -> Result<(), ScenarioError> {
    let mut q = world.query::<(
        &ParticleId,
        &mut Position,
        &mut Velocity,
        &mut Angle,
        &mut AngularVelocity,
    )>();
    let mut loads = vec![(Vector::ZERO, 0.0); frame.rows.len()];
    for (id, mut x, mut v, mut a, mut w) in q.iter_mut(world) {
        let r = frame.rows.get(id.0 as usize).ok_or_else(|| {
            ScenarioError::recording("the frame has fewer particles than the scenario")
        })?;
        x.0 = Vector::new(r[1], r[2]);
        v.0 = Vector::new(r[5], r[6]);
        a.0 = r[7];
        w.0 = r[8];
        loads[id.0 as usize] = (Vector::new(r[9], r[10]), r[11]);
    }
    // the forces live in the solver's arrays, not in components: gather the particles into
    // them now (the first step's gather then finds the same values and books no work)
    world
        .run_system_once(tribodem_solvers::shared::sync_into_store)
        .map_err(|e| ScenarioError::recording(format!("gathering the restored particles: {e}")))?;
    let mut store = world.resource_mut::<ParticleStore>();
    for (i, (f, t)) in loads.into_iter().enumerate().take(store.len()) {
        store.force[i] = f;
        store.torque[i] = t;
    }
    Ok(())
}

/// The drives of bodies and walls as the stage plan had them at the frame's step, with their
/// start, servo integral, last reaction and the walls' displacement and velocity.
fn restore_drives(
    world: &mut World,
    rec: &Recording,
    frame: &ParticleFrame,
) -> Result<(), ScenarioError> {
    let dt = world.resource::<IntegratorConfig>().dt;
    let time = frame.time;
    let plan = world
        .resource::<tribodem_solvers::shared::StagePlan>()
        .clone();
    let changes = |name: &str| {
        plan.changes
            .iter()
            .rfind(|c| c.target == name && c.at_step <= frame.step)
            .cloned()
    };
    let xy = |v: &Value, a: &str, b: &str| {
        Vector::new(v[a].as_f64().unwrap_or(0.0), v[b].as_f64().unwrap_or(0.0))
    };
    // the drive of the last stage change of `name` (a body or a wall) up to the frame, and
    // its start: the time of the change and the position (`keys` of `topic`) it had then
    let staged = |name: &str, topic: &str, what: &str, keys: (&str, &str)| {
        let Some(change) = changes(name) else {
            return Ok(None);
        };
        let at = change.at_step as f64 * dt;
        let then = json_at(rec, topic, at).ok_or_else(|| {
            ScenarioError::recording(format!("the {what} channel lacks the drive change's step"))
        })?;
        let start = DriveStart {
            time: at,
            position: xy(&then, keys.0, keys.1),
            ..Default::default()
        };
        Ok::<_, ScenarioError>(Some((change.drive, start)))
    };
    let mut bodies = world.query::<(
        &RigidBody,
        &mut Drive,
        &mut DriveStart,
        &mut Reaction,
        &mut Motion,
    )>();
    for (body, mut drive, mut start, mut reaction, mut motion) in bodies.iter_mut(world) {
        let topic = format!("/bodies/{}", body.name);
        if let Some((d, s)) = staged(&body.name, &topic, "body", ("x", "y"))? {
            (*drive, *start) = (d, s);
        }
        let now = json_at(rec, &topic, time)
            .ok_or_else(|| ScenarioError::recording("the body channel lacks the restart step"))?;
        start.servo_integral = now["servo_integral"].as_f64().unwrap_or(0.0);
        reaction.0 = xy(&now, "fx", "fy");
        *motion = if drive.is_kinematic() {
            Motion::Prescribed
        } else {
            Motion::Free
        };
    }
    let mut walls = world.query::<(&mut Wall, &mut Drive, &mut DriveStart, &mut Reaction)>();
    for (mut wall, mut drive, mut start, mut reaction) in walls.iter_mut(world) {
        let topic = format!("/walls/{}", wall.name);
        if let Some((d, s)) = staged(&wall.name, &topic, "wall", ("dx", "dy"))? {
            (*drive, *start) = (d, s);
        }
        let now = json_at(rec, &topic, time)
            .ok_or_else(|| ScenarioError::recording("the wall channel lacks the restart step"))?;
        wall.displacement = xy(&now, "dx", "dy");
        wall.velocity = xy(&now, "vx", "vy");
        reaction.0 = xy(&now, "fx", "fy");
    }
    Ok(())
}

/// The cumulative energies of the budget at `time` (s).
fn restore_energies(world: &mut World, rec: &Recording, time: f64) -> Result<(), ScenarioError> {
    let scalars = json_at(rec, "/scalars", time)
        .ok_or_else(|| ScenarioError::recording("no /scalars at the restart step"))?;
    let get = |k: &str| scalars[k].as_f64().unwrap_or(0.0);
    let mut ledger = world.resource_mut::<EnergyLedger>();
    ledger.friction = get("friction_dissipation");
    ledger.damping = get("damping_dissipation");
    ledger.local_damping = get("local_damping_dissipation");
    ledger.external_work = get("external_work");
    ledger.bond_failure = get("bond_failure_energy");
    Ok(())
}

/// The bonds' states and intact flags; the broken ones' entities despawned.
fn restore_bonds(world: &mut World, state: &RestartState) -> Result<(), ScenarioError> {
    let (bond_state, intact) = (&state.bonds.state, &state.bonds.intact);
    let broken: Vec<bevy_ecs::entity::Entity> = {
        let mut bonds = world.resource_mut::<BondStore>();
        if bonds.states.len() * 4 != bond_state.len() || intact.len() != bonds.intact.len() {
            return Err(ScenarioError::recording(
                "the recorded bond state does not match the scenario's bonds",
            ));
        }
        for (k, s) in bonds.states.iter_mut().enumerate() {
            let r = &bond_state[4 * k..4 * k + 4];
            *s = BondState {
                normal_force: r[0],
                shear_force: r[1],
                moment: r[2],
                opening: r[3],
            };
        }
        bonds.intact = intact.clone();
        bonds.intact_count = intact.iter().filter(|b| **b).count() as u64;
        bonds.breaks = state.bonds.breaks;
        bonds
            .entities
            .iter()
            .zip(intact)
            .filter(|(_, ok)| !**ok)
            .map(|(e, _)| *e)
            .collect()
    };
    for e in broken {
        world.despawn(e);
    }
    Ok(())
}

/// The contact histories: a neighbour list built at the frame's positions, the recorded
/// histories put on its pairs (the first step carries them over if it rebuilds).
fn restore_contacts(
    world: &mut World,
    frame: &ParticleFrame,
    state: &RestartState,
) -> Result<(), ScenarioError> {
    let positions: Vec<Vector> = frame.rows.iter().map(|r| Vector::new(r[1], r[2])).collect();
    let radii: Vec<f64> = frame.rows.iter().map(|r| r[4]).collect();
    let c = &state.contacts;
    let (owner, partner, rows) = (&c.owner, &c.partner, &c.history);
    let columns = history_columns(rows, owner.len());
    if rows.len() < columns * owner.len() {
        return Err(ScenarioError::recording(
            "the recorded contact histories are shorter than their pair list",
        ));
    }
    let mut recorded: std::collections::HashMap<(u32, u32), ContactHistory> = Default::default();
    for (k, (o, p)) in owner.iter().zip(partner).enumerate() {
        recorded.insert((*o, *p), history(&rows[columns * k..]));
    }
    let mut contacts = world.resource_mut::<ContactStore>();
    let c = &mut *contacts;
    c.rebuild_list(&positions, &radii);
    c.history = c
        .neighbours
        .owners
        .iter()
        .zip(&c.neighbours.partners)
        .map(|(o, p)| recorded.remove(&(*o, *p)).unwrap_or_default())
        .collect();
    if !recorded.is_empty() {
        return Err(ScenarioError::recording(format!(
            "{} recorded contact histories have no pair in the rebuilt list",
            recorded.len()
        )));
    }
    c.allocate_contact_forces();
    Ok(())
}

/// The particle–wall candidates and their histories.
fn restore_wall_contacts(world: &mut World, state: &RestartState) -> Result<(), ScenarioError> {
    let w = &state.walls;
    let (wp, ww, wrows) = (&w.particle, &w.wall, &w.history);
    let wcolumns = history_columns(wrows, wp.len());
    if wrows.len() < wcolumns * wp.len() {
        return Err(ScenarioError::recording(
            "the recorded wall-contact histories are shorter than their pair list",
        ));
    }
    let mut walls = world.resource_mut::<WallStore>();
    walls.candidates = wp
        .iter()
        .zip(ww)
        .map(|(p, w)| WallCandidate {
            particle: *p,
            wall: *w,
        })
        .collect();
    walls.history = (0..wp.len())
        .map(|k| history(&wrows[wcolumns * k..]))
        .collect();
    walls.force = vec![Vector::ZERO; wp.len()];
    Ok(())
}
