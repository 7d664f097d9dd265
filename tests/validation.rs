//! docs/VALIDATION.md cases as tests, one per id (expected values, sources and tolerances are in
//! `crates/validation`).

fn assert_case(id: &str) {
    let checks = tribodem_validation::run(id);
    assert!(!checks.is_empty(), "{id}: no checks ran");
    let failed: Vec<String> = checks
        .iter()
        .filter(|c| !c.passed)
        .map(|c| {
            format!(
                "{} {}: expected {:.6e}, got {:.6e} ({:?}) [{}]",
                c.id, c.quantity, c.expected, c.got, c.tolerance, c.source
            )
        })
        .collect();
    assert!(failed.is_empty(), "{}", failed.join("\n"));
}

macro_rules! case {
    ($name:ident, $id:expr) => {
        #[test]
        fn $name() {
            assert_case($id);
        }
    };
}

case!(benchmark_co_1a_glass_spheres, "CO-1a");
case!(benchmark_co_1b_limestone_spheres, "CO-1b");
case!(benchmark_co_2a_al_alloy_on_plane, "CO-2a");
case!(benchmark_co_2b_mg_alloy_on_plane, "CO-2b");
case!(benchmark_co_3a_restitution_al_oxide, "CO-3a");
case!(benchmark_co_3b_restitution_cast_iron, "CO-3b");
case!(benchmark_co_4a_oblique_al_oxide, "CO-4a");
case!(benchmark_co_4b_oblique_al_alloy, "CO-4b");
case!(analytic_ex_1_energy_conservation, "EX-1");
case!(analytic_ex_2_critical_time_step, "EX-2");
case!(analytic_ex_3_lsd_restitution, "EX-3");
case!(analytic_ex_4_hertz_damping, "EX-4");
case!(analytic_ex_5_rayleigh_time_step, "EX-5");
case!(analytic_ex_6_hertz_duration, "EX-6");
case!(analytic_ex_7_slip_to_roll, "EX-7");
case!(analytic_ex_8_static_stack, "EX-8");
case!(analytic_hz_1_effective_modulus, "HZ-1");
case!(analytic_hz_2_point_contact, "HZ-2");
case!(analytic_hz_3_subsurface_shear, "HZ-3");
case!(analytic_hz_4_edge_tension, "HZ-4");
case!(analytic_hz_5_line_contact, "HZ-5");
case!(analytic_hz_6_dem_hertz_push, "HZ-6");
case!(benchmark_co_6_spin_sliding_branch, "CO-6");
case!(benchmark_co_7_co_moving_spin, "CO-7");
case!(benchmark_co_5_oblique_constant_vn, "CO-5");
case!(benchmark_co_8_spin_onto_large_sphere, "CO-8");
case!(bonded_bpm_1_parallel_bond_tension, "BPM-1");
case!(bonded_bpm_2_parallel_bond_bending, "BPM-2");
case!(bonded_bpm_3_parallel_bond_shear, "BPM-3");
case!(bonded_bpm_4_tension_and_bending, "BPM-4");
case!(bonded_bpm_5_hexagonal_lattice_elasticity, "BPM-5");
case!(bonded_bpm_6_cantilever_chain, "BPM-6");
case!(bonded_bpm_7_ucs_reading_on_ideal_lattice, "BPM-7");
case!(bonded_bpm_8_brazilian_formula, "BPM-8");
case!(bonded_bpm_9_bending_and_senb_formulas, "BPM-9");
case!(
    bonded_cb_1_gapped_contact_bond_compression_and_tension,
    "CB-1"
);
case!(bonded_cb_2_gapped_lattice_confined_modulus, "CB-2");
case!(bonded_cb_3_contact_bond_shear_strength, "CB-3");
case!(nscd_ns_1_block_on_incline, "NS-1");
case!(nscd_ns_2_disc_rolling_on_incline, "NS-2");
case!(nscd_ns_3_column_of_discs, "NS-3");
case!(nscd_ns_4_binary_collision, "NS-4");
case!(nscd_ns_5_newtons_cradle, "NS-5");
case!(nscd_ns_6_cohesive_pull_off, "NS-6");
case!(nscd_ns_7_cohesive_incline, "NS-7");
case!(nscd_ns_8_free_rolling, "NS-8");
case!(nscd_ns_9_local_solver, "NS-9");
case!(adhesion_ad_1_dmt_pull_off, "AD-1");
case!(adhesion_ad_2_jkr_load_control, "AD-2");
case!(adhesion_ad_3_jkr_fixed_grip, "AD-3");
case!(adhesion_ad_4_afm_inversion, "AD-4");
case!(adhesion_ad_5_tabor_regime, "AD-5");
