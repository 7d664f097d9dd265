//! The inputs of a picture read from a recording: a channel's series, the rigid bodies, the
//! cracks and debris up to a time, the force chains and groups of a frame, the transferred
//! particles, and the view.

use crate::Segment;
use tribodem_io::channels::{BondBreakRecord, BondList, Groups, PairForces};
use tribodem_io::{ParticleFrame, Recording};

/// Numbers of a JSON channel's field, with the message times (s).
pub fn field(rec: &Recording, topic: &str, name: &str) -> Vec<(f64, f64)> {
    rec.topic(topic)
        .filter_map(|m| {
            let v: serde_json::Value = serde_json::from_slice(&m.data).ok()?;
            let t = v
                .get("time")
                .and_then(|x| x.as_f64())
                .unwrap_or(m.log_time as f64 * 1e-9);
            Some((t, v.get(name)?.as_f64()?))
        })
        .collect()
}

/// Last value of a series at or before time t.
pub fn at(series: &[(f64, f64)], t: f64) -> Option<f64> {
    series
        .iter()
        .take_while(|(ti, _)| *ti <= t * (1.0 + 1e-12))
        .last()
        .map(|p| p.1)
}

/// The bond breaks recorded up to time t (s).
pub fn breaks_until(rec: &Recording, t: f64) -> impl Iterator<Item = BondBreakRecord> + '_ {
    rec.topic(BondBreakRecord::TOPIC)
        .filter_map(|m| serde_json::from_slice::<BondBreakRecord>(&m.data).ok())
        .filter(move |v| v.time <= t * (1.0 + 1e-12))
}

/// Crack segments of every break up to time t, one mean diameter long.
pub fn cracks(rec: &Recording, t: f64, diameter: f64) -> Vec<Segment> {
    breaks_until(rec, t)
        .map(|v| {
            let half = 0.5 * diameter;
            let (dx, dy) = (half * v.crack_angle.cos(), half * v.crack_angle.sin());
            let colour = if v.is_shear() {
                [30, 90, 220]
            } else {
                [220, 30, 30]
            };
            Segment {
                a: (v.x - dx, v.y - dy),
                b: (v.x + dx, v.y + dy),
                colour,
                width: 2.0,
            }
        })
        .collect()
}

/// Particles detached from the largest bonded cluster at time t: the bonds as installed
/// (`/bonds/list`) less those broken by then (`/bonds/breaks`).
pub fn debris(rec: &Recording, t: f64, n: usize) -> Vec<bool> {
    let Some(list) = rec
        .topic(BondList::TOPIC)
        .find_map(|m| serde_json::from_slice::<BondList>(&m.data).ok())
    else {
        return vec![false; n];
    };
    let (a, b): (Vec<usize>, Vec<usize>) = (
        list.a.iter().map(|&x| x as usize).collect(),
        list.b.iter().map(|&x| x as usize).collect(),
    );
    let mut broken = vec![false; a.len()];
    for v in breaks_until(rec, t) {
        if let Some(x) = broken.get_mut(v.bond as usize) {
            *x = true;
        }
    }
    let mut bonded = vec![false; n];
    for (&x, &y) in a.iter().zip(&b) {
        if x < n && y < n {
            bonded[x] = true;
            bonded[y] = true;
        }
    }
    let intact = a
        .iter()
        .zip(&b)
        .zip(&broken)
        .filter(|(_, gone)| !**gone)
        .map(|((&x, &y), _)| (x, y));
    let bulk = tribodem_geometry::largest_cluster(&tribodem_geometry::cluster_labels(n, intact));
    (0..n).map(|i| bonded[i] && !bulk[i]).collect()
}

/// Pair-force lines of the frame at `step` (`/forces`), width ∝ force.
pub fn force_chains(rec: &Recording, frame: &ParticleFrame) -> Vec<Segment> {
    let Some(v) = rec
        .topic(PairForces::TOPIC)
        .filter_map(|m| serde_json::from_slice::<PairForces>(&m.data).ok())
        .find(|v| v.step == frame.step)
    else {
        return Vec::new();
    };
    let (i, j, f) = (v.i, v.j, v.force);
    let largest = f.iter().copied().fold(0.0, f64::max);
    if largest <= 0.0 {
        return Vec::new();
    }
    i.iter()
        .zip(&j)
        .zip(&f)
        .filter(|(_, f)| **f > 0.05 * largest)
        .filter_map(|((&a, &b), &f)| {
            let (ra, rb) = (frame.rows.get(a as usize)?, frame.rows.get(b as usize)?);
            Some(Segment {
                a: (ra[1], ra[2]),
                b: (rb[1], rb[2]),
                colour: [40, 40, 40],
                width: (4.0 * f / largest) as f32 + 0.3,
            })
        })
        .collect()
}

/// Ids of the rigid bodies in a frame: rows at a body channel's position at that time.
pub fn body_rows(rec: &Recording, frame: &ParticleFrame) -> Vec<usize> {
    let topics: Vec<&String> = rec
        .channels
        .keys()
        .filter(|t| t.starts_with("/bodies/"))
        .collect();
    let mut out = Vec::new();
    for topic in topics {
        let (Some(x), Some(y)) = (
            at(&field(rec, topic, "x"), frame.time),
            at(&field(rec, topic, "y"), frame.time),
        ) else {
            continue;
        };
        if let Some(k) = frame.rows.iter().position(|r| r[1] == x && r[2] == y) {
            out.push(k);
        }
    }
    out
}

/// Group of each particle (`/groups`), empty when not recorded.
pub fn groups(rec: &Recording) -> Vec<f64> {
    rec.topic(Groups::TOPIC)
        .find_map(|m| serde_json::from_slice::<Groups>(&m.data).ok())
        .map(|g| g.groups.into_iter().map(f64::from).collect())
        .unwrap_or_default()
}

/// Particles listed as transferred by an indentation summary (`/indentation/*/summary`).
pub fn transferred(rec: &Recording, n: usize) -> Vec<bool> {
    let mut out = vec![false; n];
    let topics: Vec<&String> = rec
        .channels
        .keys()
        .filter(|t| t.starts_with("/indentation/") && t.ends_with("/summary"))
        .collect();
    for topic in topics {
        for m in rec.topic(topic) {
            let Ok(v) = serde_json::from_slice::<serde_json::Value>(&m.data) else {
                continue;
            };
            for id in v["transferred_ids"].as_array().into_iter().flatten() {
                if let Some(x) = id.as_u64().and_then(|i| out.get_mut(i as usize)) {
                    *x = true;
                }
            }
        }
    }
    out
}

/// The view: the extent of the grains (rigid bodies can be much larger) in the first
/// frame, with a 4 % margin.
pub fn view_of(frame: &ParticleFrame) -> ((f64, f64), (f64, f64)) {
    let median_r = {
        let mut r: Vec<f64> = frame.rows.iter().map(|r| r[4]).collect();
        r.sort_by(f64::total_cmp);
        r.get(r.len() / 2).copied().unwrap_or(0.0)
    };
    let (mut lo, mut hi) = (
        (f64::INFINITY, f64::INFINITY),
        (f64::NEG_INFINITY, f64::NEG_INFINITY),
    );
    for r in frame.rows.iter().filter(|r| r[4] <= 10.0 * median_r) {
        lo = (lo.0.min(r[1] - r[4]), lo.1.min(r[2] - r[4]));
        hi = (hi.0.max(r[1] + r[4]), hi.1.max(r[2] + r[4]));
    }
    let m = 0.04 * (hi.0 - lo.0).max(hi.1 - lo.1);
    ((lo.0 - m, lo.1 - m), (hi.0 + m, hi.1 + m))
}
