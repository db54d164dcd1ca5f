# OpenFOAM reference cases generated from a dmhs scene: gmsh geometry from the shared
# boundary loop, case dictionaries, initial fields, runner with failure detection.
file(GLOB_RECURSE DMHS_FOAM_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(dmhs_foam STATIC ${DMHS_FOAM_SOURCES})
target_include_directories(dmhs_foam PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(dmhs_foam PUBLIC dmhs_core PRIVATE dmhs_warnings ${VTK_LIBRARIES})
vtk_module_autoinit(TARGETS dmhs_foam MODULES ${VTK_LIBRARIES})
