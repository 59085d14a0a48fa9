//! The checks that the library's unit tests used to run (one test per comparison, named as it was,
//! in a module named after the library file whose code it tests). Each runs its check of the
//! registry on a fresh context: a failure fails the test, a skipped one (absent test bank) passes
//! after a note on stderr, a "not met (explained)" one passes after a note. tests/validation.rs
//! runs the whole registry at once; these say which part of the library a failure is about.

/// `name: "id", …;` → a test that calls [`crossvib_validation::expect_pass`] on each id; doc
/// comments and attributes (e.g. heavy checks ignored in debug builds) are passed on.
macro_rules! checks {
    ($($(#[$attr:meta])* $name:ident: $($id:literal),+;)*) => {
        $(
            #[test]
            $(#[$attr])*
            fn $name() {
                $(
                    let r = crossvib_validation::expect_pass($id);
                    eprintln!("{}: {}", $id, r.outcome.value);
                )+
            }
        )*
    };
}

/// The checks of `src/dynamics/hertz.rs`.
mod dynamics_hertz {
    checks! {
        elliptic_integrals_match_tables: "elliptic-integrals";
        hertz_constants_of_physics_reference_5: "hertz-constant-table";
        default_contact_gives_the_seeds_1_11_gn_per_m: "seed-contact-stiffness";
    }
}

/// The checks of `src/dynamics/integrate.rs`.
mod dynamics_integrate {
    checks! {
        hertz_drop_matches_the_energy_solution_and_converges_in_dt: "hertz-drop";
    }
}

/// The checks of `src/dynamics/tests.rs`.
mod dynamics_tests {
    checks! {
        flat_rail_carries_the_static_wheel_load: "static-wheel-load";
        halving_the_step_changes_the_impact_little: "time-step-convergence";
        seed_trends_on_the_parametric_uk_crossing: "impact-magnitude", "trend-speed-force", "trend-worn-force", "trend-crossing-force", "trailing-impact";
    }
}

/// The checks of `src/dynamics/track.rs`.
mod dynamics_track {
    checks! {
        static_receptances_of_physics_reference_7_1: "track-static-receptance";
        receptance_matches_a_direct_solve_of_the_track_equations: "track-direct-solve";
    }
}

/// The checks of `src/dynamics/vehicle.rs`.
mod dynamics_vehicle {
    checks! {
        high_frequency_is_the_free_wheelset: "wheelset-free-limit";
        low_frequency_is_the_rigid_vehicle: "vehicle-rigid-limit";
    }
}

/// The checks of `src/geometry/s1002.rs`.
mod geometry_s1002 {
    checks! {
        /// Spot values of physics-reference §6.4 (computed independently there).
        spot_values: "s1002-spot-values";
    }
}

/// The checks of `src/ground/history.rs`.
mod ground_history {
    checks! {
        #[cfg_attr(debug_assertions, ignore = "heavy: runs in release (make test-native)")]
        record_energy_is_the_band_energy_on_every_preset: "time-history-parseval";
        #[cfg_attr(debug_assertions, ignore = "heavy: runs in release (make test-native)")]
        converges_in_sampling_rate_and_record_length: "time-history-convergence";
    }
}

/// The checks of `src/ground/layered.rs`.
mod ground_layered {
    checks! {
        static_halfspace_is_boussinesq: "boussinesq-static-limit";
        identical_stacked_layers_reproduce_the_halfspace: "stacked-identical-layers";
        small_wavenumbers_approach_k_zero_continuously: "soil-column-limits";
        rayleigh_equation_solver_matches_the_known_poisson_quarter_ratio: "rayleigh-equation";
        rayleigh_pole_of_a_lightly_damped_halfspace: "rayleigh-pole";
        seed_soil_rayleigh_modes_match_disba: "seed-soil-dispersion";
    }
}

/// The checks of `src/ground/map.rs`.
mod ground_map {
    checks! {
        #[cfg_attr(debug_assertions, ignore = "heavy: runs in release (make test-native)")]
        map_metric_check_passes: "map-metric";
        #[cfg_attr(debug_assertions, ignore = "heavy: runs in release (make test-native)")]
        map_checks_pass: "map-single-receiver", "map-far-field-decay", "map-sides-and-directions", "map-grid-convergence";
        #[cfg_attr(debug_assertions, ignore = "heavy: runs in release (make test-native)")]
        map_plain_line_checks_pass: "map-plain-line-single-receiver", "map-rail-joint-position";
        #[cfg_attr(debug_assertions, ignore = "heavy: runs in release (make test-native)")]
        map_flat_checks_pass: "map-wheel-flat-single-receiver";
    }
}

/// The checks of `src/ground/probes.rs`.
mod ground_probes {
    checks! {
        /// |u| √r e^{η k_R r / 2} and the phase slope over the far field of a lightly damped halfspace.
        far_field_decays_like_inverse_sqrt_r_and_travels_at_the_rayleigh_speed: "point-load-far-field";
    }
}

/// The checks of `src/ground/response.rs`.
mod ground_response {
    checks! {
        #[cfg_attr(debug_assertions, ignore = "heavy: runs in release (make test-native)")]
        band_levels_converge_in_wavenumber_step_truncation_and_frequency_sampling: "ground-convergence";
        /// Seed Fig. 4b: from 80 to 160 km/h the lowest bands rise (the quasi-static part), and the P2
        /// band near 63 Hz does not (the wheel drops less deep at the higher speed).
        #[cfg_attr(debug_assertions, ignore = "heavy: runs in release (make test-native)")]
        higher_speed_raises_the_lowest_bands_but_not_the_p2_band: "trend-speed-ground";
        /// Seed Fig. 4d: the worn wheel raises the levels over a wide range, 16–125 Hz.
        #[cfg_attr(debug_assertions, ignore = "heavy: runs in release (make test-native)")]
        worn_wheel_raises_most_bands_from_16_to_125_hz: "trend-worn-ground";
    }
}

/// The checks of `src/ground/transfer.rs`.
mod ground_transfer {
    checks! {
        rigid_ground_rail_receptance_is_the_beam_on_its_foundation: "rigid-ground-beam";
        a_constant_moving_load_deflects_the_rigid_ground_track_as_frybas_beam: "moving-load-winkler";
        evanescent_quasi_static_agrees_with_the_general_quadrature_where_both_resolve_it: "quasi-static-kernels";
        /// The moving-load track receptance (1/2π)∫ ũ_r(β, Ω − βc) dβ: by brute force (the ground solved
        /// at every Ω − βc) against `moving_receptances` (ground compliances interpolated between the
        /// frequencies of the grid), and its difference from the stationary receptance, which is not
        /// small near the track–ground resonance — hence the contact forces use the moving one.
        #[cfg_attr(debug_assertions, ignore = "heavy: runs in release (make test-native)")]
        moving_load_track_receptance_brute_force_vs_interpolated: "moving-load-receptance";
    }
}

/// The checks of `src/roughness/receptance.rs`.
mod roughness_receptance {
    checks! {
        f0_solves_eq_1: "eq1-solution";
        unit_roughness_force_peaks_near_the_p2_resonance: "p2-resonance";
    }
}

/// The checks of `src/roughness/tests.rs`.
mod roughness_tests {
    checks! {
        small_sinusoidal_roughness_gives_the_linear_model_force: "twin-matches-stage1";
        round_trip_sum_of_sines_and_random_profile_linearised_contact: "round-trip-linear";
        round_trip_with_hertz_at_small_amplitude: "round-trip-hertz";
        ballast_stiffness_changes_the_rail_but_not_the_equivalent_roughness: "ballast-insensitivity";
        a_bouncing_wheel_makes_the_equivalent_roughness_track_dependent: "bouncing-wheel";
        stage_1_defaults_are_converged_for_the_equivalent_roughness: "stage1-convergence";
        low_bands_are_flagged_and_warned_about: "low-band-flags";
        imported_force_history_replaces_stage_1: "imported-force";
        ballast_on_the_parametric_uk_crossing: "ballast-parametric";
        the_dip_response_has_a_p2_hump_near_60_hz: "p2-hump";
    }
}

/// The checks of `src/signal/bands.rs`.
mod signal_bands {
    checks! {
        table_of_physics_reference_8_1: "iec-61260-bands";
    }
}

/// The checks of `src/signal/levels.rs`.
mod signal_levels {
    checks! {
        parseval_holds_to_1e9: "parseval";
        a_pure_tone_lands_in_its_band_at_its_rms_level: "tone-band-level";
    }
}

/// The checks of `tests/geometry_testbank.rs`.
mod geometry_testbank {
    checks! {
        /// The published facts of the UK slices (physics-reference §6.3): 148 slices from −75 to 50 m, the
        /// nose appearing at about 0.12 m.
        uk_slices_parse: "uk-slices";
        /// The acceptance check of the geometry: a new S1002 at zero offset over the measured UK crossing
        /// and over the UK-like parametric default give the same dip within 0.15 mm and the same transfer
        /// within 25 mm.
        uk_slices_and_parametric_default_agree: "uk-dip-agreement", "new-crossing-dip";
        /// Facing move on the wing rail: the contact rides the diverging wing edge outwards at 1/N, so the
        /// wheel falls at tan γ/N with γ the wheel's tread slope at the contact (physics-reference §6.1):
        /// 7.2 mrad for S1002's 1:15 outer tread on 1:9.25.
        uk_facing_slope_is_tread_slope_over_n: "uk-facing-slope";
        /// CONTACT's S1002 point file (stored mirrored, y = −s) matches the analytic pieces.
        s1002_point_file_matches_the_analytic_profile: "s1002-point-file";
        /// CONTACT's UIC60 rail (canted 1:40) matches the 60E1 arcs once the cant is removed.
        uic60_point_file_matches_the_60e1_arcs: "uic60-point-file";
        /// The measured heavy-haul worn wheel (`worn_high_mileage.prw`, y from the flange back, taping line
        /// taken 70 mm from it) runs its false flange on the wing rail: it reaches the nose later and falls
        /// further than the new S1002.
        measured_worn_wheel_lands_later_and_deeper: "measured-worn-wheel";
    }
}

/// The checks of the track measures (`src/scenario/measures.rs`, both track models) and
/// `src/study/mitigate.rs`.
mod study_mitigate {
    checks! {
        resilient_element_matches_the_mass_spring_insertion_loss: "mitigation-sdof-insertion-loss";
        baseplate_matches_the_two_stage_closed_form: "mitigation-baseplate-two-stage";
        soft_pad_on_a_stiff_halfspace_approaches_the_limit: "mitigation-usp-stiff-halfspace";
        floating_slab_on_a_stiff_halfspace_approaches_the_limit: "mitigation-slab-stiff-halfspace";
        soft_elements_amplify_near_resonance_and_help_above: "mitigation-sign-pattern";
        fast_mode_agrees_with_the_full_rerun: "mitigation-fast-vs-full";
        under_ballast_mat_is_in_the_measured_range: "mitigation-ubm-plausibility";
    }
}

#[test]
fn building_checks_pass() {
    for id in ["din45672-3-tables", "din45672-annex-c", "floor-oscillator", "footprint-average", "footprint-average-field", "kurzweil-room", "floor-history-bands"] {
        let r = crossvib_validation::expect_pass(id);
        eprintln!("{id}: {}\n  {}", r.outcome.value, r.outcome.details.join("\n  "));
    }
}

/// The map with a building: `src/assessment/map.rs` through `src/building/mod.rs`.
mod assessment_map_building {
    checks! {
        #[cfg_attr(debug_assertions, ignore = "heavy: runs in release")]
        map_points_with_a_building_are_single_runs_there: "map-building-single-receiver";
    }
}

/// The checks of `src/ground/plain_line.rs`.
mod ground_plain_line {
    checks! {
        tone_band_energy_is_the_closed_path_integrated_over_the_passage: "plain-line-tone-closed-path";
        crossing_and_plain_line_add_in_energy: "plain-line-iso3095-excess";
    }
}

/// The checks of `src/ground/plain_line_history.rs` and `src/assessment/plain_line.rs`.
mod ground_plain_line_history {
    checks! {
        the_records_band_energies_are_the_plain_lines: "plain-line-history-parseval";
        both_have_the_energy_of_crossing_plus_plain_line: "plain-line-both-energy";
        the_record_is_deterministic_and_a_seed_changes_only_phases: "plain-line-history-determinism";
        the_metrics_of_each_and_the_excess: "plain-line-metrics-excess";
    }
}

/// The checks of `src/geometry/sources.rs` and the flat's and joint's stage 1.
mod geometry_sources {
    checks! {
        a_new_flat_drops_by_the_chords_sagitta: "flat-depth-sagitta";
        a_rounded_flat_has_the_cosine_shape: "rounded-flat-shape";
        flat_forces_follow_the_published_speed_trends: "flat-speed-trend";
        joint_forces_grow_as_20_lg_v: "joint-speed-trend";
    }
}
