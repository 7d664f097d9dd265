//! `tribodem replay FILE --from STEP`: restart a run from a recorded full-state frame.
//!
//! A restart file is just a recording: the particle frame (positions, velocities, angles,
//! spins, the total forces the next half-kick uses), the per-step channels (bodies, walls:
//! positions, drives' reactions; `/scalars`: the cumulative energies) and, every
//! `restart_interval` steps, `/state` (contact histories, bond states). The world is built
//! again from the embedded scenario, this state is put into it before its first step, and
//! the run continues: bit-identical to the original (tests/recording.rs).

use anyhow::{bail, Context, Result};
use bevy_ecs::system::RunSystemOnce;
use std::path::Path;
use std::process::ExitCode;
use tribodem_contact_laws::{BondState, ContactHistory};
use tribodem_core::*;
use tribodem_geometry::{Vector, WallCandidate};
use tribodem_io::{ParticleFrame, Recording};

fn json_at(rec: &Recording, topic: &str, time: f64) -> Option<serde_json::Value> {
    rec.topic(topic)
        .filter_map(|m| serde_json::from_slice::<serde_json::Value>(&m.data).ok())
        .find(|v| v["time"].as_f64() == Some(time))
}

fn numbers(v: &serde_json::Value) -> Vec<f64> {
    v.as_array()
        .map(|a| a.iter().filter_map(|x| x.as_f64()).collect())
        .unwrap_or_default()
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

/// Columns per history row in a `/state` with `pairs` rows and these numbers (4, or 5 in
/// recordings from before the history had one free slot).
fn history_columns(numbers: &[f64], pairs: usize) -> usize {
    if pairs > 0 && numbers.len() == 5 * pairs {
        5
    } else {
        4
    }
}

/// Put the recorded state of `frame` (and its `/state`) into a freshly built simulation.
fn restore(
    sim: &mut Simulation,
    rec: &Recording,
    frame: &ParticleFrame,
    state: &serde_json::Value,
) -> Result<()> {
    let world = &mut sim.world;
    let dt = world.resource::<IntegratorConfig>().dt;
    let time = frame.time;
    // particles
    let mut q = world.query::<(
        &ParticleId,
        &mut Position,
        &mut Velocity,
        &mut Angle,
        &mut AngularVelocity,
    )>();
    let mut loads = vec![(Vector::ZERO, 0.0); frame.rows.len()];
    for (id, mut x, mut v, mut a, mut w) in q.iter_mut(world) {
        let r = frame
            .rows
            .get(id.0 as usize)
            .context("the frame has fewer particles than the scenario")?;
        x.0 = Vector::new(r[1], r[2]);
        v.0 = Vector::new(r[5], r[6]);
        a.0 = r[7];
        w.0 = r[8];
        loads[id.0 as usize] = (Vector::new(r[9], r[10]), r[11]);
    }
    // the forces live in the solver's arrays, not in components: gather the particles into
    // them now (the first step's gather then finds the same values and books no work) and
    // put the frame's forces and torques there, which the first half-kick uses
    world
        .run_system_once(tribodem_solvers::shared::sync_into_store)
        .map_err(|e| anyhow::anyhow!("gathering the restored particles: {e}"))?;
    {
        let mut store = world.resource_mut::<ParticleStore>();
        for (i, (f, t)) in loads.into_iter().enumerate().take(store.len()) {
            store.force[i] = f;
            store.torque[i] = t;
        }
    }
    // drives as the stage plan had them at this step, with their start and last reaction
    let plan = world
        .resource::<tribodem_solvers::shared::StagePlan>()
        .clone();
    let changes = |name: &str| {
        plan.changes
            .iter()
            .rfind(|c| c.target == name && c.at_step <= frame.step)
            .cloned()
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
        if let Some(change) = changes(&body.name) {
            let at = change.at_step as f64 * dt;
            let then = json_at(rec, &topic, at)
                .context("the body channel lacks the drive change's step")?;
            *drive = change.drive.clone();
            *start = DriveStart {
                time: at,
                position: Vector::new(
                    then["x"].as_f64().unwrap_or(0.0),
                    then["y"].as_f64().unwrap_or(0.0),
                ),
                ..Default::default()
            };
        }
        let now = json_at(rec, &topic, time).context("the body channel lacks the restart step")?;
        start.servo_integral = now["servo_integral"].as_f64().unwrap_or(0.0);
        reaction.0 = Vector::new(
            now["fx"].as_f64().unwrap_or(0.0),
            now["fy"].as_f64().unwrap_or(0.0),
        );
        *motion = if drive.is_kinematic() {
            Motion::Prescribed
        } else {
            Motion::Free
        };
    }
    let mut walls = world.query::<(&mut Wall, &mut Drive, &mut DriveStart, &mut Reaction)>();
    for (mut wall, mut drive, mut start, mut reaction) in walls.iter_mut(world) {
        let topic = format!("/walls/{}", wall.name);
        let xy = |v: &serde_json::Value, a: &str, b: &str| {
            Vector::new(v[a].as_f64().unwrap_or(0.0), v[b].as_f64().unwrap_or(0.0))
        };
        if let Some(change) = changes(&wall.name) {
            let at = change.at_step as f64 * dt;
            let then = json_at(rec, &topic, at)
                .context("the wall channel lacks the drive change's step")?;
            *drive = change.drive.clone();
            *start = DriveStart {
                time: at,
                position: xy(&then, "dx", "dy"),
                ..Default::default()
            };
        }
        let now = json_at(rec, &topic, time).context("the wall channel lacks the restart step")?;
        wall.displacement = xy(&now, "dx", "dy");
        wall.velocity = xy(&now, "vx", "vy");
        reaction.0 = xy(&now, "fx", "fy");
    }
    // cumulative energies
    let scalars = json_at(rec, "/scalars", time).context("no /scalars at the restart step")?;
    let get = |k: &str| scalars[k].as_f64().unwrap_or(0.0);
    {
        let mut ledger = world.resource_mut::<EnergyLedger>();
        ledger.friction = get("friction_dissipation");
        ledger.damping = get("damping_dissipation");
        ledger.local_damping = get("local_damping_dissipation");
        ledger.external_work = get("external_work");
        ledger.bond_failure = get("bond_failure_energy");
    }
    // bonds
    let bond_state = numbers(&state["bonds"]["state"]);
    let intact: Vec<bool> = state["bonds"]["intact"]
        .as_array()
        .map(|a| a.iter().map(|b| b.as_bool().unwrap_or(true)).collect())
        .unwrap_or_default();
    let breaks = numbers(&state["bonds"]["breaks"]);
    let broken: Vec<bevy_ecs::entity::Entity> = {
        let mut bonds = world.resource_mut::<BondStore>();
        if bonds.states.len() * 4 != bond_state.len() || intact.len() != bonds.intact.len() {
            bail!("the recorded bond state does not match the scenario's bonds");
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
        if breaks.len() == 2 {
            bonds.breaks = [breaks[0] as u64, breaks[1] as u64];
        }
        bonds
            .entities
            .iter()
            .zip(&intact)
            .filter(|(_, ok)| !**ok)
            .map(|(e, _)| *e)
            .collect()
    };
    for e in broken {
        world.despawn(e);
    }
    // contact histories: a neighbour list built at the frame's positions, the recorded
    // histories put on its pairs (the first step carries them over if it rebuilds)
    let positions: Vec<Vector> = frame.rows.iter().map(|r| Vector::new(r[1], r[2])).collect();
    let radii: Vec<f64> = frame.rows.iter().map(|r| r[4]).collect();
    let owner = numbers(&state["contacts"]["owner"]);
    let partner = numbers(&state["contacts"]["partner"]);
    let rows = numbers(&state["contacts"]["history"]);
    let columns = history_columns(&rows, owner.len());
    if rows.len() < columns * owner.len() {
        bail!("the recorded contact histories are shorter than their pair list");
    }
    let mut recorded: std::collections::HashMap<(u32, u32), ContactHistory> = Default::default();
    for (k, (o, p)) in owner.iter().zip(&partner).enumerate() {
        recorded.insert((*o as u32, *p as u32), history(&rows[columns * k..]));
    }
    {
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
            bail!(
                "{} recorded contact histories have no pair in the rebuilt list",
                recorded.len()
            );
        }
        c.allocate_contact_forces();
    }
    let wp = numbers(&state["walls"]["particle"]);
    let ww = numbers(&state["walls"]["wall"]);
    let wrows = numbers(&state["walls"]["history"]);
    let wcolumns = history_columns(&wrows, wp.len());
    if wrows.len() < wcolumns * wp.len() {
        bail!("the recorded wall-contact histories are shorter than their pair list");
    }
    {
        let mut walls = world.resource_mut::<WallStore>();
        walls.candidates = wp
            .iter()
            .zip(&ww)
            .map(|(p, w)| WallCandidate {
                particle: *p as u32,
                wall: *w as u32,
            })
            .collect();
        walls.history = (0..wp.len())
            .map(|k| history(&wrows[wcolumns * k..]))
            .collect();
        walls.force = vec![Vector::ZERO; wp.len()];
    }
    let mut clock = world.resource_mut::<SimulationClock>();
    clock.step = frame.step;
    clock.time = time;
    Ok(())
}

/// Restart the run of `rec` from its last full-state frame at or before `step`, recording
/// to `out`; the run goes to the recording's last step.
pub fn restart(rec: &Recording, step: u64, out: &Path, threads: usize) -> Result<ExitCode> {
    let (text, source, steps) = crate::inspect::embedded_scenario(rec)?;
    let states: Vec<serde_json::Value> = rec
        .topic("/state")
        .filter_map(|m| serde_json::from_slice(&m.data).ok())
        .collect();
    let Some(state) = states
        .iter()
        .rfind(|s| s["step"].as_u64().is_some_and(|k| k <= step))
    else {
        let have: Vec<u64> = states.iter().filter_map(|s| s["step"].as_u64()).collect();
        bail!("no full-state frame at or before step {step}; the recording has them at steps {have:?}");
    };
    let from = state["step"].as_u64().unwrap_or(0);
    let frame = rec
        .topic("/particles")
        .filter_map(|m| ParticleFrame::from_json(&m.data).ok())
        .find(|f| f.step == from)
        .context("the full-state step has no particle frame")?;
    let (_, mut experiment) = crate::run::prepare(text, &source, threads, steps, Some(out))?;
    // the run goes on to its end, also past the last frame of a truncated recording
    let last = experiment.info.total_steps;
    if step > last {
        bail!("--from {step}: the recorded run has {last} steps");
    }
    let sim = &mut experiment.simulation;
    sim.interrupt = crate::interrupt::flag();
    restore(sim, rec, &frame, state)?;
    tribodem_solvers::shared::record_initial_state(&mut sim.world);
    let outcome = sim.run(last - from, |_| {});
    sim.finish_recording().map_err(anyhow::Error::msg)?;
    crate::outln!(
        "restarted at step {from} (t = {:.6e} s), ran to step {}: {}",
        frame.time,
        sim.clock().step,
        out.display()
    );
    Ok(match outcome {
        RunOutcome::Completed { .. } => ExitCode::SUCCESS,
        RunOutcome::Interrupted { steps } => {
            eprintln!(
                "interrupted by {} after {steps} step(s); the recording {} is complete to there",
                crate::interrupt::received().unwrap_or("a signal"),
                out.display()
            );
            crate::interrupt::exit_code()
        }
        RunOutcome::Halted { diagnosis, .. } => {
            eprintln!("error: the run stopped: {diagnosis}");
            ExitCode::from(3)
        }
    })
}
