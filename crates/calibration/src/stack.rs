//! The ASTM C633 bond-strength test of a coating system (the TBC study): the calibrated
//! material as top coat on a contact-bonded bond coat on a contact-bonded substrate, both
//! interfaces contact-bonded at (Tσ, Sσ), pulled apart by bonded grips on its two faces.

use crate::spec::{ContactBondedLayer, MicroParameters, SpecimenSpec, StackSpec};
use crate::specimen::{block, extent, shell, sites, SAMPLE};
use crate::virtual_tests::{gripped, peak_strain, Setup};
use tribodem_contact_laws::{DampingSpec, LawSpec, NormalSpec, RollingSpec, TangentialSpec};
use tribodem_geometry::Vector;
use tribodem_scenarios::{BondModelSpec, BondSpec, MaterialSpec, PairLawSpec};

/// Material names of the stack's lower layers.
pub const BOND_COAT: &str = "bond_coat";
/// The substrate.
pub const SUBSTRATE: &str = "substrate";

/// A linear frictional contact of modulus `modulus` (k_n = E* t) and ratio `k`.
fn linear(modulus: f64, k: f64, friction: f64, thickness: f64) -> LawSpec {
    let kn = modulus * thickness;
    LawSpec::Composed {
        normal: NormalSpec::Hooke { stiffness: kn },
        damping: DampingSpec::None,
        tangential: TangentialSpec::LinearHistory {
            stiffness: kn / k,
            gamma_t: 0.0,
            friction,
        },
        rolling: RollingSpec::None,
    }
}

fn contact_bond(
    pair: (&str, &str),
    modulus: f64,
    k: f64,
    strength: (f64, f64),
    gap: f64,
) -> BondSpec {
    BondSpec {
        pair: (pair.0.into(), pair.1.into()),
        gap,
        model: BondModelSpec::Contact {
            modulus,
            stiffness_ratio: k,
            tensile_strength: strength.0,
            shear_strength: strength.1,
        },
        weak: None,
    }
}

/// The stack's scenario: layers by height (substrate at the bottom), grips on both faces.
pub(crate) fn stack_setup(
    spec: &SpecimenSpec,
    stack: &StackSpec,
    micro: &MicroParameters,
    seed: u64,
) -> Setup {
    let t = spec.thickness;
    let height = stack.substrate + stack.bond_coat + stack.top_coat;
    let all = sites(&block(spec, stack.width, height, seed, Vec::new()));
    let (lo, _) = extent(&all);
    let (y_bc, y_tc) = (
        lo.y + stack.substrate,
        lo.y + stack.substrate + stack.bond_coat,
    );
    let layer = move |x: Vector| -> String {
        if x.y < y_bc {
            SUBSTRATE.into()
        } else if x.y < y_tc {
            BOND_COAT.into()
        } else {
            SAMPLE.into()
        }
    };
    let mut s = shell("bond_strength", spec, micro, seed);
    let (bc, sub): (&ContactBondedLayer, &ContactBondedLayer) =
        (&stack.bond_coat_layer, &stack.substrate_layer);
    for (name, l) in [(BOND_COAT, bc), (SUBSTRATE, sub)] {
        s.materials.push(MaterialSpec {
            name: name.into(),
            youngs_modulus: l.modulus,
            poisson_ratio: 0.25,
            density: l.density,
            rigid: false,
        });
    }
    let e_tc = micro.modulus_ratio * micro.bond_modulus;
    // interfaces: the softer side's stiffness, the lower friction
    let pairs = [
        (
            (BOND_COAT, BOND_COAT),
            bc.modulus,
            bc.stiffness_ratio,
            bc.friction,
        ),
        (
            (SUBSTRATE, SUBSTRATE),
            sub.modulus,
            sub.stiffness_ratio,
            sub.friction,
        ),
        (
            (SAMPLE, BOND_COAT),
            e_tc.min(bc.modulus),
            micro.stiffness_ratio,
            micro.friction.min(bc.friction),
        ),
        (
            (BOND_COAT, SUBSTRATE),
            bc.modulus.min(sub.modulus),
            bc.stiffness_ratio,
            bc.friction.min(sub.friction),
        ),
        (
            (SAMPLE, SUBSTRATE),
            e_tc.min(sub.modulus),
            micro.stiffness_ratio,
            micro.friction.min(sub.friction),
        ),
    ];
    for ((a, b), e, k, mu) in pairs {
        s.laws.push(PairLawSpec {
            between: Default::default(),
            pair: (a.into(), b.into()),
            law: linear(e, k, mu, t),
        });
    }
    let gap = s.bonds[0].gap;
    let bonds = [
        (
            (BOND_COAT, BOND_COAT),
            bc.modulus,
            bc.stiffness_ratio,
            (bc.tensile_strength, bc.shear_strength),
        ),
        (
            (SUBSTRATE, SUBSTRATE),
            sub.modulus,
            sub.stiffness_ratio,
            (sub.tensile_strength, sub.shear_strength),
        ),
        (
            (SAMPLE, BOND_COAT),
            micro.bond_modulus.min(bc.modulus),
            micro.stiffness_ratio,
            stack.interface_strength,
        ),
        (
            (BOND_COAT, SUBSTRATE),
            bc.modulus.min(sub.modulus),
            bc.stiffness_ratio,
            stack.interface_strength,
        ),
    ];
    for (pair, modulus, k, strength) in bonds {
        s.bonds.push(contact_bond(pair, modulus, k, strength, gap));
    }
    let driven = gripped(&mut s, &all, spec.particle_radius, layer);
    Setup {
        scenario: s,
        driven,
        peak_displacement: 2.0 * peak_strain(micro) * height,
    }
}
