//! Install the scenario's bonds: which pairs, their parameters (PFC deformability method),
//! the weak family, and the time-step bound the bonds impose.

use crate::generators::SplitMix64;
use crate::spec::{BondModelSpec, BondSpec, WeakBondSpec};
use tribodem_contact_laws::{BondModel, ContactBond, ParallelBond};
use tribodem_geometry::{NeighbourList, NeighbourSettings, Vector};

/// Why a bond spec is refused: the field (relative to `bonds[k]`), the value, the reason.
pub struct BondSpecError {
    /// Field path below `bonds[k]`, e.g. `model.tensile_strength`.
    pub field: String,
    /// The value given.
    pub value: f64,
    /// What would be valid.
    pub reason: String,
}

fn refuse(field: &str, value: f64, reason: &str) -> BondSpecError {
    BondSpecError {
        field: field.to_owned(),
        value,
        reason: reason.to_owned(),
    }
}

fn positive(field: &str, value: f64) -> Result<(), BondSpecError> {
    if value.is_finite() && value > 0.0 {
        Ok(())
    } else {
        Err(refuse(field, value, "must be finite and > 0"))
    }
}

/// Check the numbers of one bond spec.
pub fn validate(spec: &BondSpec) -> Result<(), BondSpecError> {
    if !(spec.gap.is_finite() && spec.gap >= 0.0) {
        return Err(refuse("gap", spec.gap, "must be finite and ≥ 0 (m)"));
    }
    match spec.model {
        BondModelSpec::Parallel {
            bond_modulus,
            stiffness_ratio,
            tensile_strength,
            cohesion,
            friction_angle,
            moment_contribution,
            radius_multiplier,
        } => {
            positive("model.bond_modulus", bond_modulus)?;
            positive("model.stiffness_ratio", stiffness_ratio)?;
            positive("model.tensile_strength", tensile_strength)?;
            positive("model.cohesion", cohesion)?;
            positive("model.radius_multiplier", radius_multiplier)?;
            if !(0.0..90.0).contains(&friction_angle) {
                return Err(refuse(
                    "model.friction_angle",
                    friction_angle,
                    "a friction angle in degrees, 0 ≤ φ̄ < 90",
                ));
            }
            if !(0.0..=1.0).contains(&moment_contribution) {
                return Err(refuse(
                    "model.moment_contribution",
                    moment_contribution,
                    "the moment contribution factor β̄ is in [0, 1]",
                ));
            }
        }
        BondModelSpec::Contact {
            modulus,
            stiffness_ratio,
            tensile_strength,
            shear_strength,
        } => {
            positive("model.modulus", modulus)?;
            positive("model.stiffness_ratio", stiffness_ratio)?;
            positive("model.tensile_strength", tensile_strength)?;
            positive("model.shear_strength", shear_strength)?;
        }
    }
    if let Some(w) = spec.weak {
        if !(0.0..=1.0).contains(&w.fraction) {
            return Err(refuse("weak.fraction", w.fraction, "a fraction in [0, 1]"));
        }
        positive("weak.strength_ratio", w.strength_ratio)?;
        positive("weak.modulus_ratio", w.modulus_ratio)?;
    }
    Ok(())
}

/// The model of one bond between particles of radii `ra`, `rb` (m) in discs of thickness
/// `thickness` (m); `weak` scales its strengths and stiffnesses.
pub fn bond_model(
    spec: &BondModelSpec,
    ra: f64,
    rb: f64,
    thickness: f64,
    weak: Option<&WeakBondSpec>,
) -> BondModel {
    let (strength, modulus) = weak.map_or((1.0, 1.0), |w| (w.strength_ratio, w.modulus_ratio));
    let length = ra + rb;
    match *spec {
        BondModelSpec::Parallel {
            bond_modulus,
            stiffness_ratio,
            tensile_strength,
            cohesion,
            friction_angle,
            moment_contribution,
            radius_multiplier,
        } => {
            let kn = modulus * bond_modulus / length;
            BondModel::Parallel(ParallelBond::disc(
                kn,
                kn / stiffness_ratio,
                strength * tensile_strength,
                strength * cohesion,
                friction_angle.to_radians(),
                moment_contribution,
                radius_multiplier * ra.min(rb),
                thickness,
            ))
        }
        BondModelSpec::Contact {
            modulus: e,
            stiffness_ratio,
            tensile_strength,
            shear_strength,
        } => {
            let area = 2.0 * ra.min(rb) * thickness;
            let kn = modulus * e * area / length;
            BondModel::Contact(ContactBond {
                normal_stiffness: kn,
                shear_stiffness: kn / stiffness_ratio,
                tensile_force: strength * tensile_strength * area,
                shear_force: strength * shear_strength * area,
            })
        }
    }
}

/// One bond to install.
pub struct NewBond {
    /// Particles (a < b).
    pub pair: (u32, u32),
    /// Model and parameters.
    pub model: BondModel,
    /// In the weak family.
    pub weak: bool,
}

/// Every bond the specs ask for, in (a, b) order; the first spec that matches a pair wins.
/// The weak family is drawn per bond in that order from a splitmix64 stream of `seed`.
pub fn find_bonds(
    specs: &[BondSpec],
    spec_materials: &[(u16, u16)],
    positions: &[Vector],
    radii: &[f64],
    materials: &[u16],
    thickness: f64,
    seed: u64,
) -> Vec<NewBond> {
    // touching particles of a lattice are bonded despite rounding: a relative tolerance
    let r_max = radii.iter().copied().fold(0.0, f64::max);
    let widest = specs.iter().map(|s| s.gap).fold(0.0, f64::max);
    let mut list = NeighbourList::new(NeighbourSettings {
        skin: widest + 1e-6 * r_max,
        range: 0.0,
    });
    list.build(positions, radii);
    let mut pairs: Vec<(u32, u32)> = list
        .owners
        .iter()
        .zip(&list.partners)
        .map(|(&i, &j)| (i.min(j), i.max(j)))
        .collect();
    pairs.sort_unstable();
    let mut rng = SplitMix64::new(seed ^ 0x6b6f_6e64_5f77_6561);
    let mut out = Vec::new();
    for (a, b) in pairs {
        let (ia, ib) = (a as usize, b as usize);
        let gap = (positions[ia] - positions[ib]).length() - radii[ia] - radii[ib];
        let (ma, mb) = (materials[ia], materials[ib]);
        let tolerance = 1e-9 * (radii[ia] + radii[ib]);
        let Some(k) = spec_materials.iter().zip(specs).position(|(&(x, y), s)| {
            ((x, y) == (ma, mb) || (x, y) == (mb, ma)) && gap <= s.gap + tolerance
        }) else {
            continue;
        };
        let spec = &specs[k];
        let weak = spec.weak.filter(|w| rng.uniform() < w.fraction);
        out.push(NewBond {
            pair: (a, b),
            model: bond_model(&spec.model, radii[ia], radii[ib], thickness, weak.as_ref()),
            weak: weak.is_some(),
        });
    }
    out
}

/// Largest stable time step (s) the bonds allow, and the particle that sets it: for each
/// free particle, Gershgorin's bound on the highest frequency of its bonds (plus the
/// contact stiffness `contact` (N/m) of each bonded pair), ω² ≤ 2 Σk/m translationally and
/// 2 Σ(k_θ + k_s r²)/I rotationally, gives h_c = 2/ω.
pub fn bond_critical_time_step(
    bonds: &[NewBond],
    radii: &[f64],
    masses: &[f64],
    inertias: &[f64],
    free: &[bool],
    contact: impl Fn(u32, u32) -> (f64, f64),
) -> (f64, usize) {
    let n = radii.len();
    let (mut k_sum, mut k_rot) = (vec![0.0; n], vec![0.0; n]);
    for b in bonds {
        let (kn, ks, kr) = tribodem_contact_laws::bond_stiffness(&b.model);
        let (cn, cs) = contact(b.pair.0, b.pair.1);
        for p in [b.pair.0 as usize, b.pair.1 as usize] {
            k_sum[p] += kn + ks + cn + cs;
            k_rot[p] += kr + (ks + cs) * radii[p] * radii[p];
        }
    }
    let mut best = (f64::INFINITY, 0);
    for i in (0..n).filter(|&i| free[i]) {
        let w2 = (2.0 * k_sum[i] / masses[i]).max(2.0 * k_rot[i] / inertias[i]);
        if w2 > 0.0 {
            let h = 2.0 / w2.sqrt();
            if h < best.0 {
                best = (h, i);
            }
        }
    }
    best
}
