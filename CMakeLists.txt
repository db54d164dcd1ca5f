cmake_minimum_required(VERSION 3.20)
project(dmhs VERSION 0.1.0 DESCRIPTION "Discrete multi-physics solver for flexible biological valves" LANGUAGES CXX)

# Release with -O3 by default; warnings on everywhere, errors in CI (DMHS_WERROR=ON).
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
# -fno-math-errno: std::sqrt need not set errno, so it is one instruction and the
# pair loops stay free of calls (nothing in dmhs reads errno; bench/NOTES.md).
set(CMAKE_CXX_FLAGS_RELEASE "-O3 -DNDEBUG -fno-math-errno")
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

# SIMD: the hot pair loops (the two translation units dmhs/CMakeLists.txt names) are
# compiled for the instructions of the machine that builds (as GROMACS and LAMMPS'
# KOKKOS builds choose their SIMD level at configure time): measured 2026-12-17 on the
# benchmark channel, 5-9 % less wall time on 2 threads (bench/NOTES.md). Contraction of
# a * b + c into one fused multiply-add is off everywhere, so that a build with FMA
# gives the same numbers, bit for bit, as one without (checked on channel and valve
# snapshots; vector and scalar IEEE arithmetic agree).
option(DMHS_NATIVE "Compile the pair loops for the SIMD instructions of the build machine (-march=native)" ON)
add_compile_options(-ffp-contract=off)
set(DMHS_SIMD_FLAGS "")
if(DMHS_NATIVE)
  include(CheckCXXCompilerFlag)
  check_cxx_compiler_flag(-march=native DMHS_HAS_MARCH_NATIVE)
  if(DMHS_HAS_MARCH_NATIVE)
    set(DMHS_SIMD_FLAGS -march=native)
  endif()
endif()

option(DMHS_WERROR "Treat warnings in dmhs code as errors" OFF)
option(DMHS_BUILD_TESTS "Build the GoogleTest and ctest suite" ON)
option(DMHS_BUILD_BENCH "Build the Google Benchmark programs" ON)

add_library(dmhs_warnings INTERFACE)
target_compile_options(dmhs_warnings INTERFACE -Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wno-sign-conversion)
if(DMHS_WERROR)
  target_compile_options(dmhs_warnings INTERFACE -Werror)
endif()

find_package(OpenMP REQUIRED)
find_package(fmt REQUIRED)
find_package(tomlplusplus REQUIRED)
find_package(CLI11 REQUIRED)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(VTK 9 REQUIRED COMPONENTS CommonCore CommonDataModel FiltersCore IOXML)

add_subdirectory(dmhs)
add_subdirectory(openfoam_cases)
add_subdirectory(comparators)

# The deal.II continuum reference of the leaflet (reference_cases/dealii_leaflet), a
# separate CMake project because deal.II sets its own compiler flags; built when
# deal.II is installed (scripts/bootstrap installs it), and its ctest runs then.
find_path(DMHS_DEALII_CONFIG_DIR deal.IIConfig.cmake PATHS /usr/share/cmake/deal.II /usr/lib/cmake/deal.II)
if(DMHS_DEALII_CONFIG_DIR)
  include(ExternalProject)
  ExternalProject_Add(dealii_leaflet
    SOURCE_DIR ${PROJECT_SOURCE_DIR}/reference_cases/dealii_leaflet
    BINARY_DIR ${CMAKE_BINARY_DIR}/dealii_leaflet
    CMAKE_ARGS -DCMAKE_BUILD_TYPE=Release -DDEAL_II_DIR=${DMHS_DEALII_CONFIG_DIR}
    INSTALL_COMMAND "")
  set(DMHS_DEALII_LEAFLET ${CMAKE_BINARY_DIR}/dealii_leaflet/leaflet_strip)
else()
  message(STATUS "deal.II not found: the leaflet's continuum reference and its ctest are skipped")
endif()

if(DMHS_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  add_subdirectory(tests)
endif()
if(DMHS_BUILD_BENCH)
  find_package(benchmark REQUIRED)
  add_subdirectory(bench)
endif()
