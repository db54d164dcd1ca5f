# Comparator library: reads particle snapshots and OpenFOAM results (files only,
# never solver internals), puts the particle fields on the mesh and measures errors.
file(GLOB_RECURSE DMHS_COMPARE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(dmhs_compare STATIC ${DMHS_COMPARE_SOURCES})
target_include_directories(dmhs_compare PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/src)
find_package(Eigen3 REQUIRED NO_MODULE)
target_link_libraries(dmhs_compare
  PUBLIC fmt::fmt nlohmann_json::nlohmann_json
  PRIVATE dmhs_warnings Eigen3::Eigen tomlplusplus::tomlplusplus ${VTK_LIBRARIES})
vtk_module_autoinit(TARGETS dmhs_compare MODULES ${VTK_LIBRARIES})
