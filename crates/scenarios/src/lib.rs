//! Scenarios: the one file format of tribodem (RON, typed serde enums, SI units), its
//! validation, and the assembly of a world and a schedule from it.
//!
//! ```
//! let text = tribodem_scenarios::bundled("default").unwrap();
//! let scenario = tribodem_scenarios::parse(text, "default.ron").unwrap();
//! assert!(scenario.particles.len() > 0);
//! ```

pub mod bonds;
pub mod build;
mod checks;
pub mod error;
pub mod generators;
pub mod limits;
pub mod packing;
mod prepare;
pub mod restart;
pub mod spec;

pub use build::{build, BuildInfo, BuildOptions, Experiment};
pub use error::ScenarioError;
pub use prepare::prepare;
pub use spec::*;

/// Bundled scenarios by name.
pub const BUNDLED: &[(&str, &str)] = &[
    ("default", include_str!("../../../scenarios/default.ron")),
    (
        "chung-ooi-1",
        include_str!("../../../scenarios/chung-ooi/test1-glass.ron"),
    ),
    (
        "chung-ooi-2",
        include_str!("../../../scenarios/chung-ooi/test2-al-alloy.ron"),
    ),
    (
        "chung-ooi-3",
        include_str!("../../../scenarios/chung-ooi/test3-al-oxide.ron"),
    ),
    (
        "chung-ooi-4",
        include_str!("../../../scenarios/chung-ooi/test4-al-oxide.ron"),
    ),
    (
        "tbc-wear-reduced",
        include_str!("../../../scenarios/tbc/wear-reduced.ron"),
    ),
    (
        "bonded-indentation",
        include_str!("../../../scenarios/bonded/indentation.ron"),
    ),
    (
        "bonded-hertz-line",
        include_str!("../../../scenarios/bonded/hertz-line.ron"),
    ),
    (
        "bonded-adhesion-probe",
        include_str!("../../../scenarios/bonded/adhesion-probe.ron"),
    ),
    (
        "settle2d",
        include_str!("../../../scenarios/bench/settle2d.ron"),
    ),
    (
        "mos2-indent-reduced",
        include_str!("../../../scenarios/mos2/indent-reduced.ron"),
    ),
];

/// The text of a bundled scenario.
pub fn bundled(name: &str) -> Option<&'static str> {
    BUNDLED.iter().find(|(n, _)| *n == name).map(|(_, t)| *t)
}

/// Parse scenario text; `file` names it in errors.
pub fn parse(text: &str, file: &str) -> Result<Scenario, ScenarioError> {
    let options = ron::Options::default();
    options
        .from_str::<Scenario>(text)
        .map_err(|e| error::parse_error(text, file, e))
}
