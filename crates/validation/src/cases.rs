//! The case table: every id of docs/VALIDATION.md, with the code that runs it or why it is unsupported.

use crate::explicit as ex;
use crate::Case;

/// The function that runs a case.
type CaseFn = fn() -> Vec<crate::Check>;

/// All cases.
pub fn all() -> Vec<Case> {
    let mut v = vec![
        Case {
            id: "CO-1a",
            name: "elastic impact of two glass spheres",
            unsupported: None,
            run: || ex::co1("CO-1a", 48e9, 0.20, 2800.0, 10.697e3, 40.34e-6),
        },
        Case {
            id: "CO-1b",
            name: "elastic impact of two limestone spheres",
            unsupported: None,
            run: || ex::co1("CO-1b", 20e9, 0.25, 2500.0, 7.108e3, 54.20e-6),
        },
        Case {
            id: "CO-2a",
            name: "Al-alloy sphere on a rigid plane",
            unsupported: None,
            run: || ex::co2("CO-2a", 70e9, 0.30, 2699.0, 11.370e3, 731.7e-6),
        },
        Case {
            id: "CO-2b",
            name: "Mg-alloy sphere on a rigid plane",
            unsupported: None,
            run: || ex::co2("CO-2b", 40e9, 0.35, 1800.0, 7.233e3, 767.1e-6),
        },
        Case {
            id: "CO-3a",
            name: "restitution, Al oxide",
            unsupported: None,
            run: || ex::co3("CO-3a", 380e9, 0.23, 4000.0),
        },
        Case {
            id: "CO-3b",
            name: "restitution, cast iron",
            unsupported: None,
            run: || ex::co3("CO-3b", 100e9, 0.25, 7000.0),
        },
        Case {
            id: "CO-4a",
            name: "oblique impact, Al oxide (sliding branch)",
            unsupported: None,
            run: || ex::co4("CO-4a", 380e9, 0.23, 4000.0),
        },
        Case {
            id: "CO-4b",
            name: "oblique impact, Al alloy (sliding branch)",
            unsupported: None,
            run: || ex::co4("CO-4b", 70e9, 0.33, 2700.0),
        },
        Case {
            id: "CO-5",
            name: "oblique impact, constant V_n (sliding branch)",
            unsupported: None,
            run: ex::co5,
        },
        Case {
            id: "CO-6",
            name: "impact with spin, sphere–plane (sliding branch)",
            unsupported: None,
            run: ex::co6,
        },
        Case {
            id: "CO-7",
            name: "two spheres with co-moving spin",
            unsupported: None,
            run: ex::co7,
        },
        Case {
            id: "CO-8",
            name: "two differently sized spheres with spin (sliding branch)",
            unsupported: None,
            run: ex::co8,
        },
        Case {
            id: "EX-1",
            name: "energy conservation, elastic impact",
            unsupported: None,
            run: ex::ex1,
        },
        Case {
            id: "EX-2",
            name: "critical time step",
            unsupported: None,
            run: ex::ex2,
        },
        Case {
            id: "EX-3",
            name: "linear spring–dashpot restitution",
            unsupported: None,
            run: ex::ex3,
        },
        Case {
            id: "EX-4",
            name: "Hertz damping calibration",
            unsupported: None,
            run: || ex::co3("EX-4", 380e9, 0.23, 4000.0),
        },
        Case {
            id: "EX-5",
            name: "Rayleigh time step",
            unsupported: None,
            run: crate::cases::ex5,
        },
        Case {
            id: "EX-6",
            name: "Hertz contact duration",
            unsupported: None,
            run: ex::ex6,
        },
        Case {
            id: "EX-7",
            name: "slip-to-roll transition",
            unsupported: None,
            run: ex::ex7,
        },
        Case {
            id: "EX-8",
            name: "static stack, linear springs",
            unsupported: None,
            run: ex::ex8,
        },
    ];
    v.extend([
        Case {
            id: "HZ-1",
            name: "effective modulus",
            unsupported: None,
            run: crate::hertz::hz1,
        },
        Case {
            id: "HZ-2",
            name: "Hertz point contact sizes",
            unsupported: None,
            run: crate::hertz::hz2,
        },
        Case {
            id: "HZ-3",
            name: "max subsurface shear",
            unsupported: None,
            run: crate::hertz::hz3,
        },
        Case {
            id: "HZ-4",
            name: "max surface tensile stress",
            unsupported: None,
            run: crate::hertz::hz4,
        },
        Case {
            id: "HZ-5",
            name: "2D line contact",
            unsupported: None,
            run: crate::hertz::hz5,
        },
        Case {
            id: "HZ-6",
            name: "Hertz force–indentation in the DEM",
            unsupported: None,
            run: crate::hertz::hz6,
        },
    ]);
    let bpm: [(&str, &str, CaseFn); 12] = [
        ("BPM-1", "parallel bond, tension", crate::bpm::bpm1),
        ("BPM-2", "parallel bond, bending", crate::bpm::bpm2),
        ("BPM-3", "parallel bond, shear", crate::bpm::bpm3),
        ("BPM-4", "tension + bending", crate::bpm::bpm4),
        ("BPM-5", "hexagonal lattice E, ν", crate::bpm::bpm5),
        ("BPM-6", "cantilever chain", crate::bpm::bpm6),
        ("BPM-7", "UCS reading on an ideal lattice", crate::bpm::bpm7),
        ("BPM-8", "Brazilian disc", crate::bpm::bpm8),
        ("BPM-9", "bending and SENB", crate::bpm::bpm9),
        ("CB-1", "contact bond across a gap", crate::cbond::cb1),
        (
            "CB-2",
            "gapped lattice, confined modulus",
            crate::cbond::cb2,
        ),
        ("CB-3", "contact-bond shear strength", crate::cbond::cb3),
    ];
    for (id, name, run) in bpm {
        v.push(Case {
            id,
            name,
            unsupported: None,
            run,
        });
    }
    let nscd: [(&'static str, &'static str, CaseFn); 9] = [
        ("NS-1", "block on incline", crate::nscd::ns1),
        ("NS-2", "disc rolling on incline", crate::nscd::ns2),
        ("NS-3", "column of discs", crate::nscd::ns3),
        ("NS-4", "binary collision", crate::nscd::ns4),
        ("NS-5", "Newton's cradle", crate::nscd::ns5),
        ("NS-6", "cohesive pull-off", crate::nscd::ns6),
        ("NS-7", "cohesive incline", crate::nscd::ns7),
        ("NS-8", "free rolling", crate::nscd::ns8),
        ("NS-9", "local 2×2 solver", crate::nscd::ns9),
    ];
    for (id, name, run) in nscd {
        v.push(Case {
            id,
            name,
            unsupported: None,
            run,
        });
    }
    let adhesion: [(&'static str, &'static str, CaseFn); 5] = [
        ("AD-1", "DMT pull-off", crate::adhesion::ad1),
        ("AD-2", "JKR load control", crate::adhesion::ad2),
        ("AD-3", "JKR displacement control", crate::adhesion::ad3),
        ("AD-4", "AFM adhesion inversion", crate::adhesion::ad4),
        ("AD-5", "Tabor regime", crate::adhesion::ad5),
    ];
    for (id, name, run) in adhesion {
        v.push(Case {
            id,
            name,
            unsupported: None,
            run,
        });
    }
    v
}

/// EX-5: Rayleigh time steps of the Chung & Ooi materials.
pub fn ex5() -> Vec<crate::Check> {
    use tribodem_materials::{catalogue, rayleigh_time_step};
    [
        (catalogue::co_glass(), 0.010, 1.2928e-5),
        (catalogue::co_limestone(), 0.010, 1.9144e-5),
        (catalogue::co_aluminium_alloy_t2(), 0.1, 1.0747e-4),
        (catalogue::co_magnesium_alloy(), 0.1, 1.1728e-4),
        (catalogue::co_aluminium_oxide(), 0.0025, 1.3826e-6),
        (catalogue::co_steel(), 10e-6, 1.0633e-8),
    ]
    .into_iter()
    .map(|(m, r, expected)| {
        crate::Check::new(
            "EX-5",
            &format!("Rayleigh time step, {} R = {r} m (s)", m.name),
            expected,
            rayleigh_time_step(&m, r),
            crate::Tolerance::Relative(5e-5),
            "docs/VALIDATION.md EX-5 (LIGGGHTS check/timestep/gran); tolerance = the 5 digits quoted",
        )
    })
    .collect()
}
