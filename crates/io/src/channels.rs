//! Typed recording channels: one type per channel, with its topic and schema name, written
//! and read through that type. (The particle frame is [`crate::ParticleFrame`].)
//!
//! The fields of each type are declared in alphabetical order: that is the order in which
//! recordings written before the types existed (through `serde_json::json!`, whose maps are
//! sorted) hold them, so the bytes of a message do not depend on which of the two wrote it.

use serde::{Deserialize, Serialize};

/// `/state`, every `restart_interval` steps: what a run restarts from beyond the particle
/// frame and the per-step channels.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct RestartState {
    /// Every bond's state.
    pub bonds: BondStates,
    /// The particle pairs with a non-zero contact history.
    pub contacts: PairHistories,
    /// The step (after it).
    pub step: u64,
    /// Its time (s).
    pub time: f64,
    /// The particle–wall pairs with a non-zero contact history.
    pub walls: WallHistories,
}

impl RestartState {
    /// The channel's topic.
    pub const TOPIC: &'static str = "/state";
    /// The channel's schema name.
    pub const SCHEMA: &'static str = "tribodem.RestartState";
}

/// Bond states in bond order.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct BondStates {
    /// Bonds broken in tension and in shear so far.
    pub breaks: [u64; 2],
    /// Whether each bond is intact.
    pub intact: Vec<bool>,
    /// Four numbers per bond: normal force (N), shear force (N), moment (N·m), opening (m).
    pub state: Vec<f64>,
}

/// Contact histories of particle pairs.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct PairHistories {
    /// One row per pair: tangential x, y (m), rolling (rad), extra; recordings from before the
    /// history had one free slot have a fifth column ([`history_columns`]).
    pub history: Vec<f64>,
    /// The pairs' owners (particle ids).
    pub owner: Vec<u32>,
    /// The pairs' partners (particle ids).
    pub partner: Vec<u32>,
}

/// Contact histories of particle–wall pairs.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct WallHistories {
    /// One row per pair, as [`PairHistories::history`].
    pub history: Vec<f64>,
    /// The particles (ids).
    pub particle: Vec<u32>,
    /// The walls (indices).
    pub wall: Vec<u32>,
}

/// `/bonds/breaks`, one message per bond that broke: where, how and what it released.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct BondBreakRecord {
    /// The first particle (id).
    pub a: u32,
    /// The second particle (id).
    pub b: u32,
    /// The bond (index in `/bonds/list`).
    pub bond: u32,
    /// Crack orientation (rad, in (−π/2, π/2]): perpendicular to the line joining the two
    /// particles.
    pub crack_angle: f64,
    /// Strain energy the bond released (J).
    pub energy: f64,
    /// `tension` or `shear`.
    pub mode: String,
    /// The step of the break.
    pub step: u64,
    /// Its time (s).
    pub time: f64,
    /// The bond centre (m).
    pub x: f64,
    /// The bond centre (m).
    pub y: f64,
}

impl BondBreakRecord {
    /// The channel's topic.
    pub const TOPIC: &'static str = "/bonds/breaks";
    /// The channel's schema name.
    pub const SCHEMA: &'static str = "tribodem.BondBreak";

    /// Whether the bond broke in shear.
    pub fn is_shear(&self) -> bool {
        self.mode == "shear"
    }
}

/// `/bonds/list`, once at step 0: the bonds as installed, by index (with `/bonds/breaks`
/// every later bond network follows).
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct BondList {
    /// The first particle of each bond (id).
    pub a: Vec<u32>,
    /// The second particle of each bond (id).
    pub b: Vec<u32>,
}

impl BondList {
    /// The channel's topic.
    pub const TOPIC: &'static str = "/bonds/list";
    /// The channel's schema name.
    pub const SCHEMA: &'static str = "tribodem.BondList";
}

/// `/groups`, once at step 0 when any particle has a group: each particle's group (column of
/// a columnar coating; 0 = none), by particle id.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct Groups {
    /// The group of each particle.
    pub groups: Vec<u32>,
}

impl Groups {
    /// The channel's topic.
    pub const TOPIC: &'static str = "/groups";
    /// The channel's schema name.
    pub const SCHEMA: &'static str = "tribodem.Groups";
}

/// `/forces`, at each particle frame: every particle–particle contact that carries force and
/// every intact bond, as parallel arrays (for force-chain pictures).
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct PairForces {
    /// 1 for a bond, 0 for a contact.
    pub bond: Vec<u8>,
    /// The magnitude of the pair's force (N).
    pub force: Vec<f64>,
    /// The first particle (id).
    pub i: Vec<u32>,
    /// The second particle (id).
    pub j: Vec<u32>,
    /// The step of the frame.
    pub step: u64,
    /// Its time (s).
    pub time: f64,
}

impl PairForces {
    /// The channel's topic.
    pub const TOPIC: &'static str = "/forces";
    /// The channel's schema name.
    pub const SCHEMA: &'static str = "tribodem.PairForces";
}

/// Columns per history row for `pairs` rows holding these numbers: 4, or 5 in recordings from
/// before the history had one free slot (the fifth always zero for the built-in laws).
pub fn history_columns(numbers: &[f64], pairs: usize) -> usize {
    if pairs > 0 && numbers.len() == 5 * pairs {
        5
    } else {
        4
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The typed state writes the bytes `serde_json::json!` wrote for the same values.
    #[test]
    fn the_restart_state_writes_the_bytes_of_the_untyped_writer() {
        let s = RestartState {
            bonds: BondStates {
                breaks: [1, 2],
                intact: vec![true, false],
                state: vec![1.5, -2.0, 3e-9, 0.1, 0.0, 0.0, 0.0, 0.0],
            },
            contacts: PairHistories {
                history: vec![1e-7, -2e-7, 0.0, 0.0],
                owner: vec![3],
                partner: vec![1],
            },
            step: 500,
            time: 0.05,
            walls: WallHistories {
                history: vec![],
                particle: vec![],
                wall: vec![],
            },
        };
        let untyped = serde_json::json!({
            "step": s.step,
            "time": s.time,
            "contacts": {"owner": s.contacts.owner, "partner": s.contacts.partner, "history": s.contacts.history},
            "walls": {"particle": s.walls.particle, "wall": s.walls.wall, "history": s.walls.history},
            "bonds": {"state": s.bonds.state, "intact": s.bonds.intact, "breaks": s.bonds.breaks},
        });
        let typed = serde_json::to_vec(&s).unwrap();
        assert_eq!(
            String::from_utf8(typed.clone()).unwrap(),
            untyped.to_string()
        );
        let back: RestartState = serde_json::from_slice(&typed).unwrap();
        assert_eq!(back, s);
    }

    /// The same for the pair forces.
    #[test]
    fn the_pair_forces_write_the_bytes_of_the_untyped_writer() {
        let p = PairForces {
            bond: vec![0, 1],
            force: vec![2.5e-3, 1e-9],
            i: vec![1, 4],
            j: vec![0, 2],
            step: 300,
            time: 3e-5,
        };
        let untyped = serde_json::json!({
            "step": p.step, "time": p.time, "i": p.i, "j": p.j, "force": p.force, "bond": p.bond,
        });
        assert_eq!(serde_json::to_string(&p).unwrap(), untyped.to_string());
    }

    /// The same for a bond break.
    #[test]
    fn a_bond_break_writes_the_bytes_of_the_untyped_writer() {
        let b = BondBreakRecord {
            a: 4,
            b: 9,
            bond: 17,
            crack_angle: -0.25,
            energy: 1.5e-12,
            mode: "shear".into(),
            step: 1200,
            time: 1.2e-4,
            x: 3e-6,
            y: -1e-6,
        };
        let untyped = serde_json::json!({
            "step": b.step, "time": b.time, "bond": b.bond, "a": b.a, "b": b.b,
            "x": b.x, "y": b.y, "crack_angle": b.crack_angle, "mode": b.mode, "energy": b.energy,
        });
        assert_eq!(serde_json::to_string(&b).unwrap(), untyped.to_string());
    }
}
