# The particle solver library and the `dmhs` command-line tool.
file(GLOB_RECURSE DMHS_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(dmhs_core STATIC ${DMHS_SOURCES})
# The hot pair loops, compiled for the build machine's SIMD instructions (top-level
# CMakeLists.txt; only these: Eigen-using code keeps the default target, and GCC 12
# warns falsely inside Eigen's AVX-512 code).
set_source_files_properties(src/sph/density_terms.cpp src/sph/sph_fluid.cpp src/sph/generalized_wall.cpp
  src/neighbors/neighbor_list.cpp src/integrator/simulation.cpp src/sph/transport_velocity.cpp
  src/integrator/leaflet_crossings.cpp src/integrator/stability_guard.cpp src/membrane/leaflet_chain.cpp
  src/membrane/leaflet_coupling.cpp src/sph/volume_hold.cpp src/particles/particle_set.cpp
  PROPERTIES COMPILE_OPTIONS "${DMHS_SIMD_FLAGS}")
target_include_directories(dmhs_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/src)
find_package(Eigen3 REQUIRED NO_MODULE)
target_link_libraries(dmhs_core
  PUBLIC OpenMP::OpenMP_CXX fmt::fmt tomlplusplus::tomlplusplus nlohmann_json::nlohmann_json
  PRIVATE dmhs_warnings Eigen3::Eigen ${VTK_LIBRARIES})

add_executable(dmhs app/main.cpp app/foam_map_point.cpp)
target_link_libraries(dmhs PRIVATE dmhs_core dmhs_foam dmhs_compare dmhs_warnings CLI11::CLI11)
target_compile_definitions(dmhs PRIVATE DMHS_REFERENCE_CASES="${PROJECT_SOURCE_DIR}/reference_cases"
  DMHS_REPORTS_DIR="${PROJECT_SOURCE_DIR}/reports")
vtk_module_autoinit(TARGETS dmhs_core MODULES ${VTK_LIBRARIES})
