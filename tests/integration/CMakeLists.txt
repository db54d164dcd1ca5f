# Command-line integration tests: help/version, bad input (clear error, exit 1, no
# output), a deliberately unstable scene (diagnosis, exit 3), and the output set.
set(DMHS_BIN $<TARGET_FILE:dmhs>)
set(SC ${CMAKE_CURRENT_SOURCE_DIR}/scenes)
set(EXPECT ${CMAKE_CURRENT_SOURCE_DIR}/expect_failure.sh)
set(OUT ${CMAKE_CURRENT_BINARY_DIR}/out)

add_test(NAME cli_version COMMAND ${DMHS_BIN} --version)
set_tests_properties(cli_version PROPERTIES PASS_REGULAR_EXPRESSION "dmhs [0-9]+\\.[0-9]+")
foreach(sub "" run check geometry)
  add_test(NAME cli_help_${sub} COMMAND ${DMHS_BIN} ${sub} --help)
  set_tests_properties(cli_help_${sub} PROPERTIES PASS_REGULAR_EXPRESSION "Usage")
endforeach()
add_test(NAME cli_check_prints_derived COMMAND ${DMHS_BIN} check ${SC}/base.toml)
set_tests_properties(cli_check_prints_derived PROPERTIES
  PASS_REGULAR_EXPRESSION "dx = .*sound speed .*time step .*limited by the viscous criterion.*particle-steps")

function(bad_input name regex)
  add_test(NAME cli_bad_${name} COMMAND ${EXPECT} 1 "${regex}" ${OUT}/bad_${name} ${DMHS_BIN} run ${ARGN} --out ${OUT}/bad_${name})
endfunction()
bad_input(malformed "malformed TOML" ${SC}/malformed.toml)
bad_input(missing_key "fluid.viscosity: missing required key" ${SC}/missing_key.toml)
bad_input(unknown_key "output.snapshot_every: unknown key" ${SC}/unknown_key.toml)
bad_input(missing_file "cannot open scene file" ${SC}/does_not_exist.toml)
bad_input(negative_viscosity "fluid.viscosity: value -0.001 is out of range; allowed \\(0, inf\\) Pa s" ${SC}/base.toml --set fluid.viscosity=-0.001)
bad_input(too_few_particles "resolution.particles_across: value 8 is out of range" ${SC}/base.toml --set resolution.particles_across=8)
bad_input(dt_above_limit "numerics.dt = 0.01 s exceeds the stability limit" ${SC}/base.toml --set numerics.dt=0.01)
bad_input(wrong_type "forcing.acceleration: expected a number, got a string" ${SC}/base.toml --set forcing.acceleration=fast)

add_test(NAME cli_unstable_scene_diagnosed COMMAND ${EXPECT} 3 "sound speed too low for the observed velocity"
  ${OUT}/unstable ${DMHS_BIN} run ${SC}/base.toml --out ${OUT}/unstable --quiet
  --set numerics.sound_speed=6.25e-7 --set run.end_time=1.0)
# Failure modes of the stability map (issue 8), each a small scene that must stop with
# the right diagnosis. The explicit fluid-leaflet coupling limits the step (added
# mass: dt omega <= 0.25, omega = c0 sqrt(2 rho_f / (dx rho_s d)), the two leaflets'
# relative mode; runs failed from 0.34, scene/resolve.cpp): a light leaflet
# (150 kg/m^3) runs at its derived step and fails at 3 x it (dt omega = 0.75) with
# that criterion named. Forced past it (beyond_limits) to dt = 5.42e-5 s: a 1 kg/m^3
# leaflet (dt omega = 11.3) blows up at once (faster than sound at step 10); at
# 30 kg/m^3 (dt omega = 2.1) the fluid fails first (density deviation at step 20)
# with the leaflets named as the cause (at 100 kg/m^3, dt omega = 1.15, the leaflets
# are no longer named since the tip caps lost their lever, session 29: the fluid
# fails at step 70 with the leaflets below twice its speed). With the impedance step
# (numerics.leaflet_impedance = true, membrane/leaflet_coupling.hpp) the same light
# leaflets run: 150 kg/m^3 at 8e-5 s (dt omega = 1.39), where the explicit kicks fail
# (at step 50, the leaflets named as the cause), and 1 kg/m^3 at 5.42e-5 s.
set(LIGHT ${SC}/valve_mass_spring.toml --quiet --set run.end_time=0.02)
set(IMPEDANCE --set numerics.leaflet_impedance=true)
add_test(NAME added_mass_limit_runs_a_light_leaflet COMMAND ${DMHS_BIN} run ${LIGHT} --out ${OUT}/light_leaflet_limit
  --overwrite --set membrane.density=150.0)
add_test(NAME added_mass_impedance_step_runs_where_explicit_kicks_fail COMMAND ${DMHS_BIN} run ${LIGHT} ${IMPEDANCE}
  --out ${OUT}/light_leaflet_impedance_8e-5 --overwrite --set membrane.density=150.0
  --set numerics.beyond_limits=true --set numerics.dt=8e-5)
add_test(NAME failure_explicit_kicks_at_the_impedance_steps_test COMMAND ${EXPECT} 3
  "likely cause: the leaflets move at .* a leaflet blow-up -- the explicitly coupled leaflet is unstable"
  ${OUT}/light_leaflet_explicit_8e-5 ${DMHS_BIN} run ${LIGHT} --out ${OUT}/light_leaflet_explicit_8e-5
  --set membrane.density=150.0 --set numerics.beyond_limits=true --set numerics.dt=8e-5)
add_test(NAME added_mass_impedance_step_runs_a_leaflet_a_thousand_times_lighter_than_blood COMMAND ${DMHS_BIN} run
  ${LIGHT} ${IMPEDANCE} --out ${OUT}/light_leaflet_impedance_1 --overwrite --set membrane.density=1.0
  --set numerics.beyond_limits=true --set numerics.dt=5.42e-5)
add_test(NAME failure_time_step_beyond_added_mass_limit COMMAND ${EXPECT} 3
  "the time step is 3 x its stability limit, the added mass criterion's"
  ${OUT}/light_leaflet_3x ${DMHS_BIN} run ${LIGHT} --out ${OUT}/light_leaflet_3x --set membrane.density=150.0
  --set numerics.beyond_limits=true --set numerics.dt_factor=3)
add_test(NAME failure_light_leaflet_blows_up COMMAND ${EXPECT} 3 "leaflet blow-up: a leaflet particle moves at .* m/s, faster than the sound speed"
  ${OUT}/light_leaflet ${DMHS_BIN} run ${LIGHT} --out ${OUT}/light_leaflet
  --set membrane.density=1.0 --set numerics.beyond_limits=true --set numerics.dt=5.42e-5)
add_test(NAME failure_light_leaflet_named_as_cause COMMAND ${EXPECT} 3 "likely cause: the leaflets move at .* a leaflet blow-up -- the explicitly coupled leaflet is unstable"
  ${OUT}/light_leaflet_30 ${DMHS_BIN} run ${LIGHT} --out ${OUT}/light_leaflet_30
  --set membrane.density=30.0 --set numerics.beyond_limits=true --set numerics.dt=5.42e-5)
set_tests_properties(added_mass_limit_runs_a_light_leaflet added_mass_impedance_step_runs_where_explicit_kicks_fail
  failure_explicit_kicks_at_the_impedance_steps_test
  added_mass_impedance_step_runs_a_leaflet_a_thousand_times_lighter_than_blood
  failure_time_step_beyond_added_mass_limit PROPERTIES LABELS cli)
set_tests_properties(failure_light_leaflet_blows_up failure_light_leaflet_named_as_cause PROPERTIES LABELS cli)
add_test(NAME cli_run_writes_outputs COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/check_run_outputs.sh ${DMHS_BIN} ${SC}/base.toml ${OUT}/outputs)
# Valve scenes: impossible shapes and under-resolved leaflets are refused by name.
set(VALVE ${CMAKE_SOURCE_DIR}/reference_cases/valve_fixed_0.2.toml)
bad_input(valve_small_chamber "valve.chamber_radius = 0.01 m must exceed geometry.half_width" ${VALVE} --set valve.chamber_radius=0.01)
bad_input(valve_long_leaflet "the leaflet tips must lie inside the chamber" ${VALVE} --set valve.leaflet_length=0.05)
bad_input(valve_thin_leaflet "valve.leaflet_thickness = 0.001 m is thinner than the kernel support minus one spacing.*allowed resolution.particles_across >= 40" ${VALVE} --set resolution.particles_across=30)
bad_input(foam_bad_boundary "foam.boundary" ${SC}/base.toml --set foam.boundary=\"bogus\")
bad_input(valve_key_in_channel "\\[valve\\]: only allowed with geometry.type" ${SC}/base.toml --set valve.chamber_radius=0.02)
add_test(NAME cli_geometry_writes_outputs COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/check_geometry_outputs.sh ${DMHS_BIN} ${VALVE} ${OUT}/geometry)
set_tests_properties(cli_bad_valve_small_chamber cli_bad_valve_long_leaflet cli_bad_valve_thin_leaflet
  cli_bad_valve_key_in_channel cli_geometry_writes_outputs cli_help_geometry PROPERTIES LABELS cli)
set_tests_properties(cli_bad_malformed cli_bad_missing_key cli_bad_unknown_key cli_bad_missing_file
  cli_bad_negative_viscosity cli_bad_too_few_particles cli_bad_dt_above_limit cli_bad_wrong_type
  cli_unstable_scene_diagnosed cli_run_writes_outputs cli_version cli_check_prints_derived
  PROPERTIES LABELS cli)
bad_input(initial_file_missing "initial.file: cannot open" ${VALVE} --set initial.velocity=\"file\" --set initial.file=\"/no/such/file.vtp\")
set_tests_properties(cli_bad_initial_file_missing PROPERTIES LABELS cli)
# Analysis scripts of reports/ against synthetic series and a known decay bound.
add_test(NAME reports_tools_known_answers COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/test_report_tools.py
  ${CMAKE_SOURCE_DIR}/reports)
set_tests_properties(reports_tools_known_answers PROPERTIES LABELS cli)

# OpenFOAM cases generated from the scenes (needs Debian's openfoam and gmsh, which
# scripts/bootstrap installs).
set(FOAM_CHECK ${CMAKE_CURRENT_SOURCE_DIR}/check_foam_case.sh)
add_test(NAME foam_channel_matched_matches_poiseuille COMMAND ${FOAM_CHECK} exact ${DMHS_BIN} ${SC}/foam_channel.toml ${OUT}/foam_channel)
add_test(NAME foam_channel_constant_g_matches_poiseuille COMMAND ${FOAM_CHECK} exact ${DMHS_BIN} ${SC}/foam_channel_constant_g.toml ${OUT}/foam_channel_g)
add_test(NAME foam_channel_sinusoidal_g_matches_womersley COMMAND ${FOAM_CHECK} exact ${DMHS_BIN} ${SC}/foam_channel_womersley.toml ${OUT}/foam_channel_w)
add_test(NAME foam_valve_level0_runs COMMAND ${FOAM_CHECK} valve ${DMHS_BIN} ${VALVE} ${OUT}/foam_valve)
add_test(NAME foam_valve_paper_level0_runs COMMAND ${FOAM_CHECK} paper ${DMHS_BIN} ${VALVE} ${OUT}/foam_paper)
add_test(NAME foam_valve_meshes_pass_checkmesh_at_every_level COMMAND ${FOAM_CHECK} levels ${DMHS_BIN} ${VALVE} ${OUT}/foam_levels)
add_test(NAME foam_broken_case_reported_failed COMMAND ${FOAM_CHECK} broken ${DMHS_BIN} ${VALVE} ${OUT}/foam_broken)
add_test(NAME cli_foam_help COMMAND ${DMHS_BIN} foam generate --help)
set_tests_properties(cli_foam_help PROPERTIES PASS_REGULAR_EXPRESSION "--level")
set_tests_properties(foam_channel_matched_matches_poiseuille foam_channel_constant_g_matches_poiseuille
  foam_channel_sinusoidal_g_matches_womersley foam_valve_level0_runs foam_valve_paper_level0_runs
  foam_broken_case_reported_failed foam_valve_meshes_pass_checkmesh_at_every_level
  PROPERTIES LABELS foam TIMEOUT 600)
# A scene the mesh generator cannot mesh: refused by name, exit 1, no case written.
add_test(NAME foam_bad_scene_refused COMMAND ${EXPECT} 1 "valve.root_fillet_radius = 0: the mesh needs root fillets"
  ${OUT}/foam_bad ${DMHS_BIN} foam generate ${VALVE} --out ${OUT}/foam_bad --set valve.root_fillet_radius=0)
# The inlet/outlet set-up imposes forcing.mean_velocity at the inlet: a prescribed
# g(t) there is refused by name (it runs in the matched set-up).
add_test(NAME foam_paper_with_prescribed_force_refused COMMAND ${EXPECT} 1 "foam.boundary = .paper.: a fixed inlet velocity needs"
  ${OUT}/foam_bad_paper ${DMHS_BIN} foam generate ${SC}/foam_channel_constant_g.toml --out ${OUT}/foam_bad_paper
  --set foam.boundary=\"paper\")
set_tests_properties(foam_bad_scene_refused foam_paper_with_prescribed_force_refused PROPERTIES LABELS foam)

# The validation chain on the coarse suite: runs, OpenFOAM level 0, comparison,
# thresholds and report (scripts/validate --level ci), and refused bad comparisons.
add_test(NAME validate_ci_suite_produces_report COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/check_validation_ci.sh ${DMHS_BIN} ${OUT}/validate_ci)
set_tests_properties(validate_ci_suite_produces_report PROPERTIES LABELS foam TIMEOUT 600)
add_test(NAME cli_help_compare COMMAND ${DMHS_BIN} compare --help)
set_tests_properties(cli_help_compare PROPERTIES PASS_REGULAR_EXPRESSION "Usage" LABELS cli)

# Mass-spring leaflets: dmhs check prints both sides of the chain mapping;
# export-lammps writes a leaflet that Debian's lmp runs; a rigid-leaflet scene is refused.
add_test(NAME cli_check_prints_membrane_mapping COMMAND ${DMHS_BIN} check ${SC}/valve_mass_spring.toml)
set_tests_properties(cli_check_prints_membrane_mapping PROPERTIES LABELS cli
  PASS_REGULAR_EXPRESSION "EI = F = .*k_a = EI/\\(2 l\\) = .*d = sqrt\\(12 k_a/k_b\\) = 0.001 m")
add_test(NAME cli_export_lammps_runs_in_lmp COMMAND sh -c
  "'${DMHS_BIN}' export-lammps '${SC}/valve_mass_spring.toml' --out '${OUT}/lammps_leaflet' --overwrite && cd '${OUT}/lammps_leaflet' && lmp -in in.leaflet -log log.lammps -screen none && grep -q 'ITEM: ATOMS' trajectory.txt")
set_tests_properties(cli_export_lammps_runs_in_lmp PROPERTIES LABELS "cli;lammps")
add_test(NAME cli_export_lammps_refuses_rigid_leaflets COMMAND ${EXPECT} 1 "membrane.model" ${OUT}/lammps_rigid
  ${DMHS_BIN} export-lammps ${DMHS_SCENES}/valve_fixed_0.2.toml --out ${OUT}/lammps_rigid)
set_tests_properties(cli_export_lammps_refuses_rigid_leaflets PROPERTIES LABELS cli)

# The flexible membrane scenes: dmhs check prints the similarity groups, which
# limit sets the chain's step (the hard membrane is sub-cycled at 50 across at the
# derived sound speed) and
# the contact law.
add_test(NAME cli_check_prints_membrane_groups_and_substeps COMMAND ${DMHS_BIN} check ${DMHS_SCENES}/valve_hard.toml
  --set resolution.particles_across=50 --set numerics.max_velocity=1.0)
set_tests_properties(cli_check_prints_membrane_groups_and_substeps PROPERTIES LABELS cli
  PASS_REGULAR_EXPRESSION "chain sub-steps per fluid step \\(the chain's limit is active\\).*N_R = Re N_f = 1\\.92[0-9]*e-08.*contact: r_c = t \\+ dx")

# The paper's flexible membranes over two cycles at the coarse level (25 across,
# about 5 minutes each on 2 threads), checked on leaflets.csv
# (check_valve_outcome.py): intermediate opens, closes and is not reversed; soft is
# reversed by the backflow; hard does not open fully (the paper's other half, its
# tips sliding past each other, is not reproduced with d = 1 mm: they meet
# symmetrically; at the same N_R it appears in a narrow band of F around 8e-4 N m,
# d = 0.775 mm: README, "Where the paper's hard outcome lives").
set(OUTCOME ${CMAKE_CURRENT_SOURCE_DIR}/run_valve_outcome.sh)
add_test(NAME valve_intermediate_opens_and_closes COMMAND ${OUTCOME} ${DMHS_BIN}
  ${CMAKE_SOURCE_DIR}/reference_cases/valve_intermediate.toml ${OUT}/valve_intermediate_outcome opens closes not_reversed)
add_test(NAME valve_soft_reversed_by_the_backflow COMMAND ${OUTCOME} ${DMHS_BIN}
  ${CMAKE_SOURCE_DIR}/reference_cases/valve_soft.toml ${OUT}/valve_soft_outcome opens reversed)
add_test(NAME valve_hard_does_not_open_fully COMMAND ${OUTCOME} ${DMHS_BIN}
  ${CMAKE_SOURCE_DIR}/reference_cases/valve_hard.toml ${OUT}/valve_hard_outcome not_opens closes not_reversed)
set_tests_properties(valve_intermediate_opens_and_closes valve_soft_reversed_by_the_backflow
  valve_hard_does_not_open_fully PROPERTIES LABELS valve_outcome TIMEOUT 1500)

# dmhs groups: the Table 1 audit finds the printed slips; a scene's groups; bad input.
add_test(NAME cli_groups_table1_audit COMMAND ${DMHS_BIN} groups --table1 ${DMHS_SCENES}/table1.toml)
set_tests_properties(cli_groups_table1_audit PROPERTIES LABELS cli
  PASS_REGULAR_EXPRESSION "experiments +soft +N_R/\\(Re N_f\\) +1.96e-07 +1.959e-06 +0.1 +OFF.*printed exponent is one too low")
add_test(NAME cli_groups_scene COMMAND ${DMHS_BIN} groups ${DMHS_SCENES}/valve_hard.toml)
set_tests_properties(cli_groups_scene PROPERTIES LABELS cli
  PASS_REGULAR_EXPRESSION "U = 0.9 m/s \\(forcing.peak_velocity\\).*N_R += Re N_f += 1.92")
add_test(NAME cli_groups_table1_missing COMMAND ${EXPECT} 1 "table1: file not found" ${OUT}/groups_missing
  ${DMHS_BIN} groups --table1 ${OUT}/no_such_table1.toml)
add_test(NAME cli_groups_needs_a_scene COMMAND ${EXPECT} 1 "give a scene file, --run DIR or --table1" ${OUT}/groups_none
  ${DMHS_BIN} groups)
set_tests_properties(cli_groups_table1_missing cli_groups_needs_a_scene PROPERTIES LABELS cli)

# dmhs similarity end to end on two scenes of the shipped set, briefly (the
# pipeline: runs, normalised motions, distances, verdict, report; it asserts no
# scientific conclusion, the report states that).
add_test(NAME cli_similarity_pipeline COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/check_similarity_pipeline.sh ${DMHS_BIN}
  ${DMHS_SCENES}/similarity ${OUT}/similarity)
set_tests_properties(cli_similarity_pipeline PROPERTIES LABELS cli TIMEOUT 600)
add_test(NAME cli_stability_pipeline COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/check_stability_pipeline.sh ${DMHS_BIN}
  ${SC}/stability_tiny.toml ${OUT}/stability)
set_tests_properties(cli_stability_pipeline PROPERTIES LABELS cli TIMEOUT 600)
add_test(NAME foam_stability_map COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/check_stability_foam.sh ${DMHS_BIN}
  ${SC}/stability_foam_tiny.toml ${OUT}/stability_foam)
set_tests_properties(foam_stability_map PROPERTIES LABELS foam TIMEOUT 600)
add_test(NAME foam_sweep_pipeline COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/check_sweep_pipeline.sh ${DMHS_BIN}
  ${SC}/sweep_tiny.toml ${DMHS_SCENES}/poiseuille_valve_reynolds.toml ${OUT}/sweep)
set_tests_properties(foam_sweep_pipeline PROPERTIES LABELS foam TIMEOUT 600)
add_test(NAME foam_sweep_valve_against_a_mesh_level COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/check_sweep_valve.sh
  ${DMHS_BIN} ${SC}/sweep_valve_tiny.toml ${OUT}/sweep_valve)
set_tests_properties(foam_sweep_valve_against_a_mesh_level PROPERTIES LABELS foam TIMEOUT 600)
add_test(NAME cli_sweep_mesh_reference_must_be_in_the_manifest COMMAND ${EXPECT} 1
  "map valve_dmhs.reference = .valve_openfoam.: must name a one-axis OpenFOAM map of this manifest"
  ${OUT}/sweep_bad_reference ${DMHS_BIN} sweep ${SC}/sweep_bad_reference.toml --out ${OUT}/sweep_bad_reference)
set_tests_properties(cli_sweep_mesh_reference_must_be_in_the_manifest PROPERTIES LABELS cli)
# A fit extrapolated below the scene's own limit (the curated valve sweep at 1 %:
# fewer particles across than the 1 mm leaflet allows) is named as refused and is
# not the cheapest choice.
add_test(NAME cli_target_error_names_a_refused_resolution COMMAND bash -c
  "mkdir -p ${OUT}/curated_sweep && cp ${CMAKE_SOURCE_DIR}/reports/examples_sweep.json ${OUT}/curated_sweep/sweep.json && out=$(${DMHS_BIN} check ${DMHS_SCENES}/valve_fixed_0.2.toml --target-error 0.01 --sweep ${OUT}/curated_sweep) && grep -E 'note: the scene check refuses [0-9]+ across for this scene: valve.leaflet_thickness' <<<\"$out\" && grep 'cheapest: openfoam' <<<\"$out\"")
set_tests_properties(cli_target_error_names_a_refused_resolution PROPERTIES LABELS cli)
add_test(NAME cli_target_error_needs_a_sweep COMMAND ${EXPECT} 1 "--sweep: .*/no_sweep has no sweep.json"
  ${OUT}/no_sweep ${DMHS_BIN} check ${DMHS_SCENES}/poiseuille_valve_reynolds.toml --target-error 0.01 --sweep ${OUT}/no_sweep)
set_tests_properties(cli_target_error_needs_a_sweep PROPERTIES LABELS cli)
add_test(NAME cli_stability_bad_manifest COMMAND ${EXPECT} 1 "map channel.threshold: must be a number > 0"
  ${OUT}/stability_bad ${DMHS_BIN} stability ${SC}/stability_bad.toml --out ${OUT}/stability_bad)
set_tests_properties(cli_stability_bad_manifest PROPERTIES LABELS cli)
# The explicit density diffusion's forward-Euler bound (the derived limit is 0.8 of
# it): 1.3 x the limit is 1.04 x the bound and must stop with the time step named.
# The same with the diffusion in 2 Runge-Kutta-Legendre stages, whose bound is 3 x
# the forward-Euler one (sph/rkl_stages.hpp): 1.2 x its limit runs, 1.3 x fails.
add_test(NAME failure_time_step_beyond_diffusion_bound COMMAND ${EXPECT} 3
  "likely cause: the time step is 1.3 x its stability limit"
  ${OUT}/dt_beyond ${DMHS_BIN} run ${DMHS_SCENES}/poiseuille_valve_reynolds.toml --out ${OUT}/dt_beyond
  --quiet --set resolution.particles_across=25 --set numerics.beyond_limits=true --set numerics.dt_factor=1.3
  --set numerics.diffusion_stages=1 --set run.end_time=0.1 --set "reference.times=[0.1]")
add_test(NAME failure_time_step_beyond_rkl_diffusion_bound COMMAND ${EXPECT} 3
  "likely cause: the time step is 1.3 x its stability limit"
  ${OUT}/dt_beyond_rkl ${DMHS_BIN} run ${DMHS_SCENES}/poiseuille_valve_reynolds.toml --out ${OUT}/dt_beyond_rkl
  --quiet --set resolution.particles_across=25 --set numerics.beyond_limits=true --set numerics.dt_factor=1.3
  --set numerics.diffusion_stages=2 --set run.end_time=0.1 --set "reference.times=[0.1]")
add_test(NAME rkl_diffusion_inside_its_bound_runs COMMAND ${DMHS_BIN} run ${DMHS_SCENES}/poiseuille_valve_reynolds.toml
  --out ${OUT}/dt_inside_rkl --overwrite --quiet --set resolution.particles_across=25 --set numerics.beyond_limits=true
  --set numerics.dt_factor=1.2 --set numerics.diffusion_stages=2 --set run.end_time=0.1 --set "reference.times=[0.1]")
set_tests_properties(failure_time_step_beyond_diffusion_bound failure_time_step_beyond_rkl_diffusion_bound
  rkl_diffusion_inside_its_bound_runs PROPERTIES LABELS cli)
# Another failure mode of the time-step map (reference_cases/stability, map
# timestep_mach at 25 across): at twice the limit and Mach 0.3 a particle is pushed
# through the wall by step 30, named as the time step's doing. (Mach 0.02 went
# non-finite within 40 steps until the viscous term was tensor-normalised; it now
# fails by wall penetration too, and the NaN diagnosis is tested directly:
# StabilityGuard.NonFiniteStateIsNamedAsNaN.)
set(CHANNEL_BEYOND ${DMHS_SCENES}/poiseuille_valve_reynolds.toml --quiet --set resolution.particles_across=25
  --set numerics.beyond_limits=true --set numerics.dt_factor=2 --set numerics.diffusion_stages=1 --set run.end_time=0.05
  --set "reference.times=[0.05]" --set output.snapshots=1)
add_test(NAME failure_wall_penetration_diagnosed COMMAND ${EXPECT} 3 "left the fluid domain through a wall"
  ${OUT}/dt_wall ${DMHS_BIN} run ${CHANNEL_BEYOND} --out ${OUT}/dt_wall --set numerics.mach=0.3)
set_tests_properties(failure_wall_penetration_diagnosed PROPERTIES LABELS cli)
add_test(NAME cli_dt_factor_beyond_limit_refused COMMAND ${EXPECT} 1 "numerics.dt_factor: value 1.3 is out of range; allowed \\(0, 1\\]"
  ${OUT}/dt_refused ${DMHS_BIN} run ${DMHS_SCENES}/poiseuille_valve_reynolds.toml --out ${OUT}/dt_refused
  --quiet --set numerics.dt_factor=1.3)
set_tests_properties(cli_dt_factor_beyond_limit_refused PROPERTIES LABELS cli)
add_test(NAME cli_similarity_unknown_level COMMAND ${EXPECT} 1 "--level ultra is not in similarity.toml; allowed: coarse"
  ${OUT}/similarity_bad ${DMHS_BIN} similarity ${DMHS_SCENES}/similarity --out ${OUT}/similarity_bad --level ultra)
set_tests_properties(cli_similarity_unknown_level PROPERTIES LABELS cli)
