//! DEM indentation of a bonded coating by a rigid cylinder with the Hertz analytics beside
//! it (`scenarios/bonded/indentation.ron`): both are recorded, and the contact half-width
//! the particles carry agrees with Hertz's line-contact b = √(4P'R/(πE*)) to within one
//! top-coat particle spacing (SPEC.md §3.2: for a 2D line contact check b, not δ).

use tribodem_core::*;

const SPACING: f64 = 20e-6; // m, top-coat lattice spacing (r = 8–10 µm)

#[test]
fn issue_bonded_indentation_contact_width_agrees_with_hertz() {
    let path = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/scenarios/bonded/indentation.ron"
    );
    let text = std::fs::read_to_string(path).unwrap();
    let s = tribodem_scenarios::parse(&text, path).unwrap();
    let mut sim = tribodem_scenarios::build(
        &s,
        tribodem_scenarios::BuildOptions {
            file: path.into(),
            threads: 2,
            ..Default::default()
        },
    )
    .unwrap()
    .simulation;
    let outcome = sim.run(s.total_steps(), |_| {});
    assert!(
        matches!(outcome, RunOutcome::Completed { .. }),
        "{outcome:?}"
    );
    let store = sim.world.resource::<ParticleStore>();
    let contacts = sim.world.resource::<ContactStore>();
    let indenter = store.len() - 1;
    assert!(
        store.radius[indenter] > 0.3,
        "the last particle is the indenter"
    );
    // contact points of the indenter (it owns its contacts: the larger particle)
    let n = &contacts.neighbours;
    let xs: Vec<f64> = (n.offsets[indenter] as usize..n.offsets[indenter + 1] as usize)
        .filter(|&k| contacts.force[k].length() > 0.0)
        .map(|k| store.position[n.partners[k] as usize].x)
        .collect();
    assert!(
        xs.len() >= 4,
        "the contact is resolved by several particles: {xs:?}"
    );
    let (lo, hi) = xs
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &x| {
            (a.min(x), b.max(x))
        });
    // each loaded particle stands for half a spacing on either side
    let b_dem = 0.5 * (hi - lo) + 0.5 * SPACING;
    // Hertz for the load the DEM measures, as the analytics system records it
    let mut bodies = sim.world.query::<(&RigidBody, &Reaction)>();
    let load = bodies.iter(&sim.world).next().unwrap().1 .0.y / 1e-3; // N/m
    let table = sim.world.resource::<MaterialTable>();
    let (wc, lzo) = (
        &table.materials[table.index_of("WC").unwrap() as usize],
        &table.materials[table.index_of("LZO").unwrap() as usize],
    );
    let e_star = tribodem_materials::effective_modulus(wc, Some(lzo));
    let b_hertz = (4.0 * load * 0.32 / (std::f64::consts::PI * e_star)).sqrt();
    assert!((2.5e3..3.0e3).contains(&load), "servo load {load} N/m");
    eprintln!(
        "P' = {load:.1} N/m: b_DEM = {b_dem:.4e} m ({} loaded particles), Hertz b = {b_hertz:.4e} m",
        xs.len()
    );
    assert!(
        (b_dem - b_hertz).abs() <= SPACING,
        "b_DEM = {b_dem:e} m vs Hertz {b_hertz:e} m ({} loaded particles)",
        xs.len()
    );
    // the coating stayed elastic at this load
    assert_eq!(sim.world.resource::<BondStore>().breaks, [0, 0]);
}
