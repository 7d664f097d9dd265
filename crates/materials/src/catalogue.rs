//! Materials of the source studies and of the Chung & Ooi (2011) benchmarks.
//!
//! TBC study (`001_8d81360b06c19305`): LZO (La₂Zr₂O₇ top coat), NiCrAlY bond coat, GH4169
//! (Inconel 718) substrate, WC ball. MoS2 study (`000_1b8b1ba13f05011a`): AISI 440C bead, MoS2.
//! Chung & Ooi: docs/VALIDATION.md §2.1.

use crate::Material;

/// Look a catalogue material up by name (case-insensitive).
pub fn by_name(name: &str) -> Option<Material> {
    all()
        .into_iter()
        .find(|m| m.name.eq_ignore_ascii_case(name))
}

/// Every catalogue material.
pub fn all() -> Vec<Material> {
    vec![
        lzo(),
        nicraly(),
        gh4169(),
        tungsten_carbide(),
        aisi440c(),
        mos2(),
        co_glass(),
        co_limestone(),
        co_aluminium_alloy_t2(),
        co_magnesium_alloy(),
        co_aluminium_oxide(),
        co_cast_iron(),
        co_aluminium_alloy(),
        co_steel(),
        co_polyethylene(),
        co_nylon(),
        co_copper(),
    ]
}

/// La₂Zr₂O₇ ceramic top coat: macroscopic target E = 175 GPa, ν = 0.28 (TBC study, Table 5).
pub fn lzo() -> Material {
    Material::new("LZO", 175e9, 0.28, 6050.0)
}
/// NiCrAlY bond coat: E = 200 GPa, ν = 0.30 (TBC study, Table 5, experimental).
pub fn nicraly() -> Material {
    Material::new("NiCrAlY", 200e9, 0.30, 7320.0)
}
/// GH4169 / Inconel 718 substrate: E = 220 GPa, ν = 0.31 (TBC study, Table 5,
/// experimental).
pub fn gh4169() -> Material {
    Material::new("GH4169", 220e9, 0.31, 8240.0)
}
/// WC ball of the wear test: E = 550 GPa, ν = 0.30 (docs/VALIDATION.md HZ-1).
pub fn tungsten_carbide() -> Material {
    Material::new("WC", 550e9, 0.30, 15600.0)
}
/// AISI 440C steel AFM bead (MoS2 study).
pub fn aisi440c() -> Material {
    Material::new("AISI440C", 200e9, 0.28, 7650.0)
}
/// Sputtered MoS2 (MoS2 study).
pub fn mos2() -> Material {
    Material::new("MoS2", 100e9, 0.25, 5060.0)
}
/// Chung & Ooi test 1 glass.
pub fn co_glass() -> Material {
    Material::new("co_glass", 48e9, 0.20, 2800.0)
}
/// Chung & Ooi test 1 limestone.
pub fn co_limestone() -> Material {
    Material::new("co_limestone", 20e9, 0.25, 2500.0)
}
/// Chung & Ooi test 2 aluminium alloy (ν = 0.30, ρ = 2699).
pub fn co_aluminium_alloy_t2() -> Material {
    Material::new("co_al_alloy_t2", 70e9, 0.30, 2699.0)
}
/// Chung & Ooi test 2 magnesium alloy.
pub fn co_magnesium_alloy() -> Material {
    Material::new("co_mg_alloy", 40e9, 0.35, 1800.0)
}
/// Chung & Ooi tests 3–4 aluminium oxide.
pub fn co_aluminium_oxide() -> Material {
    Material::new("co_al_oxide", 380e9, 0.23, 4000.0)
}
/// Chung & Ooi test 3 cast iron.
pub fn co_cast_iron() -> Material {
    Material::new("co_cast_iron", 100e9, 0.25, 7000.0)
}
/// Chung & Ooi tests 4, 6–8 aluminium alloy (ν = 0.33, ρ = 2700).
pub fn co_aluminium_alloy() -> Material {
    Material::new("co_al_alloy", 70e9, 0.33, 2700.0)
}
/// Chung & Ooi test 5 steel.
pub fn co_steel() -> Material {
    Material::new("co_steel", 208e9, 0.30, 7850.0)
}
/// Chung & Ooi test 5 polyethylene.
pub fn co_polyethylene() -> Material {
    Material::new("co_polyethylene", 1e9, 0.40, 1400.0)
}
/// Chung & Ooi tests 6, 8 nylon.
pub fn co_nylon() -> Material {
    Material::new("co_nylon", 2.5e9, 0.40, 1000.0)
}
/// Chung & Ooi test 7 copper.
pub fn co_copper() -> Material {
    Material::new("co_copper", 120e9, 0.35, 8900.0)
}

#[cfg(test)]
mod tests {
    #[test]
    fn catalogue_is_valid_and_unique() {
        let all = super::all();
        for m in &all {
            m.validate().unwrap();
        }
        let mut names: Vec<_> = all.iter().map(|m| m.name.to_lowercase()).collect();
        names.sort();
        names.dedup();
        assert_eq!(names.len(), all.len());
        assert!(super::by_name("wc").is_some());
    }
}
