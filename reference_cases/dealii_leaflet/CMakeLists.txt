# The deal.II continuum reference of the leaflet (built by the main project as an
# external project when deal.II 9.4 is found; deal.II sets its own compiler flags).
cmake_minimum_required(VERSION 3.13)
find_package(deal.II 9.4 REQUIRED HINTS ${DEAL_II_DIR} /usr/share/cmake/deal.II)
deal_ii_initialize_cached_variables()
project(dealii_leaflet CXX)
add_executable(leaflet_strip leaflet_strip.cc)
deal_ii_setup_target(leaflet_strip)
