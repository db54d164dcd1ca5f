# GoogleTest unit tests (label "unit"), solver-accuracy tests through the library
# (label "physics"), and command-line integration tests (label "cli").
include(GoogleTest)

set(DMHS_SCENES ${PROJECT_SOURCE_DIR}/reference_cases)
set(DMHS_TEST_SCENES ${CMAKE_CURRENT_SOURCE_DIR}/integration/scenes)

function(dmhs_gtest name)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE dmhs_core dmhs_warnings GTest::gtest_main)
  target_compile_definitions(${name} PRIVATE DMHS_SCENES="${DMHS_SCENES}" DMHS_TEST_SCENES="${DMHS_TEST_SCENES}")
endfunction()

dmhs_gtest(dmhs_unit_tests
  unit/test_scene_reader.cpp
  unit/test_exact_solutions.cpp
  unit/test_kernels.cpp
  unit/test_rkl_stages.cpp
  unit/test_moment_tensor.cpp
  unit/test_neighbor_list.cpp
  unit/test_particle_set.cpp
  unit/test_harmonic_fit.cpp
  unit/test_sph_terms.cpp
  unit/test_wall_viscous_force.cpp
  unit/test_valve_geometry.cpp
  unit/test_boundary_loop.cpp
  unit/test_valve_particles.cpp
  unit/test_flow_statistics.cpp
  unit/test_foam_case_files.cpp
  unit/test_mass_spring_chain.cpp
  unit/test_leaflet_coupling.cpp
  unit/test_membrane_scenes.cpp
  unit/test_similarity.cpp
  unit/test_similarity_study.cpp
  unit/test_initial_jitter.cpp
  unit/test_sweep_fit.cpp
  unit/test_fluid_windows.cpp)
target_link_libraries(dmhs_unit_tests PRIVATE dmhs_foam)
gtest_discover_tests(dmhs_unit_tests PROPERTIES LABELS unit DISCOVERY_TIMEOUT 60)


dmhs_gtest(dmhs_physics_tests
  physics/test_poiseuille.cpp
  physics/test_womersley.cpp
  physics/test_stability_guard.cpp
  physics/test_checkpoint.cpp
  physics/test_valve.cpp
  physics/test_flexible_valve.cpp)
# TIMEOUT is a hang guard: the longest test (Womersley start from rest) takes 370-400 s
# alone on 2 cores and took 710 s in one CI run on a busier host (2026-12-17).
gtest_discover_tests(dmhs_physics_tests PROPERTIES LABELS physics TIMEOUT 1500 DISCOVERY_TIMEOUT 60)


add_subdirectory(integration)

# The comparator library alone (it links neither solver).
add_executable(dmhs_compare_tests compare/test_interpolation.cpp compare/test_metrics.cpp compare/test_readers.cpp
  compare/test_vortex_centres.cpp compare/test_wall_shear.cpp compare/test_mesh_on_mesh.cpp)
target_link_libraries(dmhs_compare_tests PRIVATE dmhs_compare dmhs_warnings GTest::gtest_main ${VTK_LIBRARIES})
gtest_discover_tests(dmhs_compare_tests PROPERTIES LABELS unit DISCOVERY_TIMEOUT 60)

# The leaflet chain against Debian's LAMMPS (lmp, installed by scripts/bootstrap).
dmhs_gtest(dmhs_lammps_tests lammps/test_lammps_crosscheck.cpp)
gtest_discover_tests(dmhs_lammps_tests PROPERTIES LABELS lammps TIMEOUT 120 DISCOVERY_TIMEOUT 60)

# The leaflet chain against the deal.II continuum reference, when deal.II is there.
if(DMHS_DEALII_LEAFLET)
  dmhs_gtest(dmhs_dealii_tests dealii/test_leaflet_vs_dealii.cpp)
  target_compile_definitions(dmhs_dealii_tests PRIVATE DMHS_DEALII_LEAFLET="${DMHS_DEALII_LEAFLET}")
  add_dependencies(dmhs_dealii_tests dealii_leaflet)
  gtest_discover_tests(dmhs_dealii_tests PROPERTIES LABELS dealii TIMEOUT 300 DISCOVERY_TIMEOUT 60)
endif()
