//! Bonds between particles: the parallel bond of Potyondy & Cundall (2004) (PFC
//! `linearpbond`) and the contact bond (PFC `linearcbond`), as pure functions of the bond's
//! parameters, its state and the relative motion of one step (2D: one normal, one shear and
//! one bending component; docs/VALIDATION.md §3.3).
//!
//! Sign conventions: the normal force is positive in tension; increments are those of the
//! second particle (b) relative to the first (a): Δδn > 0 opens the bond, Δδs is the slip of
//! b along the tangent t = ẑ × n (n from a to b), Δθ = (ω_b − ω_a) h.

use tribodem_geometry::Vector;

/// Parallel-bond parameters of one bond (SI units; P&C 2004 notation).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ParallelBond {
    /// Normal stiffness per unit area k̄n = Ē*/(R_a + R_b) (Pa/m).
    pub normal_stiffness: f64,
    /// Shear stiffness per unit area k̄s = k̄n / k̄* (Pa/m).
    pub shear_stiffness: f64,
    /// Tensile strength σ̄c (Pa).
    pub tensile_strength: f64,
    /// Cohesion c̄ (Pa): the shear strength at zero normal stress.
    pub cohesion: f64,
    /// tan φ̄ of the friction angle φ̄: τ̄c = c̄ − σ̄n tan φ̄, σ̄n the mean normal stress
    /// (tension +); kept as the tangent, which every step needs.
    pub friction_coefficient: f64,
    /// Moment contribution factor β̄ (0…1) in the peak tensile stress.
    pub moment_contribution: f64,
    /// Bond radius R̄ = λ̄ min(R_a, R_b) (m).
    pub radius: f64,
    /// Cross-section area Ā (m²): 2R̄t in 2D.
    pub area: f64,
    /// Second moment of area Ī (m⁴): (2/3)tR̄³ in 2D.
    pub inertia: f64,
}

impl ParallelBond {
    /// A 2D parallel bond of radius `radius` (m) across a disc thickness `thickness` (m), with
    /// friction angle `friction_angle` (rad).
    #[expect(clippy::too_many_arguments, reason = "the eleven PFC bond properties")]
    pub fn disc(
        normal_stiffness: f64,
        shear_stiffness: f64,
        tensile_strength: f64,
        cohesion: f64,
        friction_angle: f64,
        moment_contribution: f64,
        radius: f64,
        thickness: f64,
    ) -> Self {
        Self {
            normal_stiffness,
            shear_stiffness,
            tensile_strength,
            cohesion,
            friction_coefficient: friction_angle.tan(),
            moment_contribution,
            radius,
            area: 2.0 * radius * thickness,
            inertia: 2.0 / 3.0 * thickness * radius.powi(3),
        }
    }
}

/// Contact-bond parameters (PFC `linearcbond`): a point bond, no moment. While it is intact
/// its springs carry the pair's whole force, compression and tension, from the state in
/// which it was installed (gap or overlap): the pair's contact law is off, so there is no
/// slip and the shear strength applies to the whole shear force. Once it breaks the contact
/// law takes over from the current geometry.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ContactBond {
    /// Normal stiffness (N/m), in compression and tension.
    pub normal_stiffness: f64,
    /// Shear stiffness (N/m).
    pub shear_stiffness: f64,
    /// Tensile strength as a force (N).
    pub tensile_force: f64,
    /// Shear strength as a force (N).
    pub shear_force: f64,
}

/// A bond of either kind.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum BondModel {
    /// Parallel bond (force and moment).
    Parallel(ParallelBond),
    /// Contact bond (force only).
    Contact(ContactBond),
}

/// What a bond carries now.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct BondState {
    /// Normal force F̄n (N), tension positive.
    pub normal_force: f64,
    /// Shear force F̄s on b along t (N).
    pub shear_force: f64,
    /// Bending moment M̄ on b (N·m).
    pub moment: f64,
    /// Opening of the bond since it was installed (m), negative when closed further.
    pub opening: f64,
}

impl BondState {
    /// Force the bond exerts on particle b (N), given the unit normal `n` from a to b:
    /// −F̄n n + F̄s t with t = ẑ × n (tension pulls b towards a).
    pub fn force_on_b(&self, n: Vector) -> Vector {
        -n * self.normal_force + Vector::new(-n.y, n.x) * self.shear_force
    }
}

/// Relative motion of one step.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct BondIncrement {
    /// Opening Δδn (m).
    pub normal: f64,
    /// Slip of b along t, Δδs (m).
    pub shear: f64,
    /// Relative rotation Δθ (rad).
    pub rotation: f64,
}

/// Why a bond broke.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum BreakMode {
    /// The peak tensile stress reached the tensile strength.
    Tension,
    /// The shear stress reached the shear strength.
    Shear,
}

impl BreakMode {
    /// Keyword as recorded.
    pub fn name(self) -> &'static str {
        match self {
            BreakMode::Tension => "tension",
            BreakMode::Shear => "shear",
        }
    }
}

/// Advance a bond by one step's relative motion (P&C 2004 eqs. 8–10, incremental) and check
/// its strength; on a break the state is left as it was at the break (so the caller can
/// book the energy it releases).
pub fn advance_bond(
    model: &BondModel,
    state: &mut BondState,
    increment: BondIncrement,
) -> Option<BreakMode> {
    match model {
        BondModel::Parallel(p) => {
            state.normal_force += p.normal_stiffness * p.area * increment.normal;
            state.shear_force -= p.shear_stiffness * p.area * increment.shear;
            state.moment -= p.normal_stiffness * p.inertia * increment.rotation;
            state.opening += increment.normal;
            let (sigma, tau) = parallel_bond_stresses(p, state);
            if sigma >= p.tensile_strength {
                return Some(BreakMode::Tension);
            }
            let mean_normal = state.normal_force / p.area;
            let shear_strength = p.cohesion - mean_normal * p.friction_coefficient;
            (tau >= shear_strength).then_some(BreakMode::Shear)
        }
        BondModel::Contact(c) => {
            state.opening += increment.normal;
            state.normal_force = c.normal_stiffness * state.opening;
            state.shear_force -= c.shear_stiffness * increment.shear;
            if state.normal_force >= c.tensile_force {
                return Some(BreakMode::Tension);
            }
            (state.shear_force.abs() >= c.shear_force).then_some(BreakMode::Shear)
        }
    }
}

/// Peak tensile stress σ̄ = F̄n/Ā + β̄|M̄|R̄/Ī and shear stress τ̄ = |F̄s|/Ā of a parallel bond
/// (Pa; docs/VALIDATION.md §3.3).
pub fn parallel_bond_stresses(p: &ParallelBond, state: &BondState) -> (f64, f64) {
    let sigma = state.normal_force / p.area
        + p.moment_contribution * state.moment.abs() * p.radius / p.inertia;
    (sigma, state.shear_force.abs() / p.area)
}

/// Elastic energy stored in a bond (J): ½(F̄n²/(k̄nĀ) + F̄s²/(k̄sĀ) + M̄²/(k̄nĪ)).
pub fn bond_strain_energy(model: &BondModel, state: &BondState) -> f64 {
    match model {
        BondModel::Parallel(p) => {
            0.5 * (state.normal_force.powi(2) / (p.normal_stiffness * p.area)
                + state.shear_force.powi(2) / (p.shear_stiffness * p.area)
                + state.moment.powi(2) / (p.normal_stiffness * p.inertia))
        }
        BondModel::Contact(c) => {
            0.5 * (state.normal_force.powi(2) / c.normal_stiffness
                + state.shear_force.powi(2) / c.shear_stiffness)
        }
    }
}

/// Translational and rotational stiffness of a bond (N/m, N·m/rad), for the time step.
pub fn bond_stiffness(model: &BondModel) -> (f64, f64, f64) {
    match model {
        BondModel::Parallel(p) => (
            p.normal_stiffness * p.area,
            p.shear_stiffness * p.area,
            p.normal_stiffness * p.inertia,
        ),
        BondModel::Contact(c) => (c.normal_stiffness, c.shear_stiffness, 0.0),
    }
}

#[cfg(test)]
mod tests {
    //! docs/VALIDATION.md BPM-1…BPM-4 on the kernel alone (2D, t = 1 m).
    use super::*;

    /// R_A = R_B = 0.5 mm, λ̄ = 1, Ē* = 30 GPa → k̄n = 3e13 Pa/m, k̄s = k̄n/2.5, σ̄c = 50 MPa,
    /// τ̄c = 80 MPa (φ̄ = 0), β̄ = 1.
    fn spec_bond() -> BondModel {
        let kn = 30e9 / 1e-3;
        BondModel::Parallel(ParallelBond::disc(
            kn,
            kn / 2.5,
            50e6,
            80e6,
            0.0,
            1.0,
            0.5e-3,
            1.0,
        ))
    }

    fn rel(a: f64, b: f64) -> f64 {
        ((a - b) / b).abs()
    }

    /// Apply `steps` equal increments; return the state and the step at which it broke.
    fn load(
        model: &BondModel,
        inc: BondIncrement,
        steps: usize,
    ) -> (BondState, Option<(usize, BreakMode)>) {
        let mut s = BondState::default();
        for k in 1..=steps {
            if let Some(mode) = advance_bond(model, &mut s, inc) {
                return (s, Some((k, mode)));
            }
        }
        (s, None)
    }

    #[test]
    fn bpm1_pure_tension_breaks_at_the_tensile_strength() {
        // Expected: F̄n = k̄n Ā Δδn; break at Δδn = σ̄c/k̄n = 1.6667 µm, F = σ̄cĀ = 5.0e4 N
        // (docs/VALIDATION.md BPM-1; P&C 2004), elastic rel 1e-9, break within one step.
        let m = spec_bond();
        let d = 1e-9; // m per step
        let (s, _) = load(
            &m,
            BondIncrement {
                normal: d,
                ..Default::default()
            },
            1000,
        );
        assert!(rel(s.normal_force, 3e13 * 1e-3 * 1e-6) < 1e-9);
        let (s, brk) = load(
            &m,
            BondIncrement {
                normal: d,
                ..Default::default()
            },
            5000,
        );
        let (k, mode) = brk.expect("breaks");
        assert_eq!(mode, BreakMode::Tension);
        assert!(
            ((k as f64) * d - 50e6 / 3e13).abs() <= d,
            "broke at step {k}"
        );
        assert!(rel(s.normal_force, 5.0e4) < 1e-3);
    }

    #[test]
    fn bpm2_pure_bending_breaks_at_the_critical_rotation() {
        // Expected: M̄ = k̄n Ī Δθ; break at θ = σ̄c/(k̄nR̄) = 3.333e-3 rad, M = σ̄cĪ/R̄ = 8.333 N·m.
        let m = spec_bond();
        let d = 1e-6; // rad per step
        let (s, _) = load(
            &m,
            BondIncrement {
                rotation: d,
                ..Default::default()
            },
            1000,
        );
        let inertia = 2.0 / 3.0 * 0.5e-3f64.powi(3);
        assert!(rel(-s.moment, 3e13 * inertia * 1e-3) < 1e-9);
        let (s, brk) = load(
            &m,
            BondIncrement {
                rotation: d,
                ..Default::default()
            },
            10_000,
        );
        let (k, mode) = brk.expect("breaks");
        assert_eq!(mode, BreakMode::Tension);
        assert!(((k as f64) * d - 3.3333333e-3).abs() <= d);
        assert!(rel(s.moment.abs(), 8.3333333) < 1e-3);
    }

    #[test]
    fn bpm3_pure_shear_breaks_at_the_shear_strength() {
        // Expected: τ = k̄s δs; break at δs = τ̄c/k̄s = 6.667 µm, F_s = τ̄cĀ = 8.0e4 N.
        let m = spec_bond();
        let d = 1e-9;
        let (s, brk) = load(
            &m,
            BondIncrement {
                shear: d,
                ..Default::default()
            },
            20_000,
        );
        let (k, mode) = brk.expect("breaks");
        assert_eq!(mode, BreakMode::Shear);
        assert!(((k as f64) * d - 6.6666667e-6).abs() <= d);
        assert!(rel(s.shear_force.abs(), 8.0e4) < 1e-3);
    }

    #[test]
    fn bpm4_tension_with_bending_breaks_at_the_combined_stress() {
        // Expected: eccentric force F at lever R̄/2: σ = F/Ā + F(R̄/2)R̄/Ī = σ̄c → F = 2.0e4 N.
        // Drive the force and the moment together: ΔM/ΔF = R̄/2.
        let m = spec_bond();
        let BondModel::Parallel(p) = m else {
            unreachable!()
        };
        let df = 1.0; // N per step
        let inc = BondIncrement {
            normal: df / (p.normal_stiffness * p.area),
            rotation: -df * 0.5 * p.radius / (p.normal_stiffness * p.inertia),
            shear: 0.0,
        };
        let (s, brk) = load(&m, inc, 100_000);
        assert_eq!(brk.map(|b| b.1), Some(BreakMode::Tension));
        assert!(
            (s.normal_force - 2.0e4).abs() <= 1.0 + 1e-6,
            "{}",
            s.normal_force
        );
    }

    #[test]
    fn compression_raises_the_mohr_coulomb_shear_strength() {
        let kn = 3e13;
        let mut p = ParallelBond::disc(kn, kn, 50e6, 80e6, 30f64.to_radians(), 1.0, 0.5e-3, 1.0);
        p.tensile_strength = f64::INFINITY;
        let m = BondModel::Parallel(p);
        let mut s = BondState {
            normal_force: -100e6 * p.area,
            ..Default::default()
        };
        // 80 MPa + 100 MPa·tan 30° = 137.7 MPa
        let shear = 120e6 * p.area / (kn * p.area);
        assert_eq!(
            advance_bond(
                &m,
                &mut s,
                BondIncrement {
                    shear,
                    ..Default::default()
                }
            ),
            None
        );
        let more = 20e6 * p.area / (kn * p.area);
        assert_eq!(
            advance_bond(
                &m,
                &mut s,
                BondIncrement {
                    shear: more,
                    ..Default::default()
                }
            ),
            Some(BreakMode::Shear)
        );
    }

    #[test]
    fn strain_energy_is_the_work_of_the_springs() {
        let m = spec_bond();
        let mut s = BondState::default();
        let n = 1000;
        let inc = BondIncrement {
            normal: 1e-10,
            shear: 2e-10,
            rotation: 1e-8,
        };
        for _ in 0..n {
            advance_bond(&m, &mut s, inc);
        }
        let (kn, ks, kr) = bond_stiffness(&m);
        let total = |x: f64| x * n as f64;
        let expected = 0.5
            * (kn * total(inc.normal).powi(2)
                + ks * total(inc.shear).powi(2)
                + kr * total(inc.rotation).powi(2));
        assert!(rel(bond_strain_energy(&m, &s), expected) < 1e-9);
    }

    fn contact_bond() -> BondModel {
        BondModel::Contact(ContactBond {
            normal_stiffness: 1e6,
            shear_stiffness: 4e5,
            tensile_force: 10.0,
            shear_force: 20.0,
        })
    }

    fn step(m: &BondModel, s: &mut BondState, normal: f64, shear: f64) -> Option<BreakMode> {
        let inc = BondIncrement {
            normal,
            shear,
            rotation: 0.0,
        };
        advance_bond(m, s, inc)
    }

    #[test]
    fn contact_bond_carries_compression_and_tension_from_its_installed_state() {
        // PFC linearcbond: F_n = k_n Δδn from the bonded state, either sign (tension +).
        // Expected: closing by 1 µm → −1 N; then opening to +5 µm → 5 N; break at 10 N.
        let m = contact_bond();
        let mut s = BondState::default();
        assert_eq!(step(&m, &mut s, -1e-6, 0.0), None);
        assert!(rel(s.normal_force, -1.0) < 1e-12, "{}", s.normal_force);
        assert!(rel(bond_strain_energy(&m, &s), 0.5e-6) < 1e-12);
        assert_eq!(step(&m, &mut s, 6e-6, 0.0), None);
        assert!(rel(s.normal_force, 5.0) < 1e-12);
        assert_eq!(step(&m, &mut s, 5.1e-6, 0.0), Some(BreakMode::Tension));
    }

    #[test]
    fn contact_bond_shear_strength_does_not_depend_on_the_normal_force() {
        // A contact bond's shear strength is a force S (PFC cb_shears), compression or not:
        // Expected: k_s = 4e5 N/m, S = 20 N, 0.12 N a step → break at step ⌈166.7⌉ = 167.
        let m = contact_bond();
        for closing in [0.0, -5e-6] {
            let mut s = BondState::default();
            step(&m, &mut s, closing, 0.0);
            let brk = (1..=300).find_map(|k| step(&m, &mut s, 0.0, 0.3e-6).map(|b| (k, b)));
            assert_eq!(brk, Some((167, BreakMode::Shear)), "closing {closing}");
        }
    }
}
