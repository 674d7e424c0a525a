# SPDX-License-Identifier: GPL-3.0-or-later
# Consumes only the engine component of an installed meshmrf: Boost and Eigen,
# no CGAL and no libpng.
cmake_minimum_required(VERSION 3.20)
project(meshmrf_engine_consumer CXX)
find_package(meshmrf 0.1 REQUIRED COMPONENTS engine)
if(TARGET meshmrf::mesh_adapter OR TARGET CGAL::CGAL OR TARGET PNG::PNG)
  message(FATAL_ERROR "find_package(meshmrf COMPONENTS engine) brought in the mesh adapter's dependencies")
endif()
set(CONSUMER_SOURCE "" CACHE FILEPATH "The example program (extracted from docs/library.md)")
add_executable(consumer ${CONSUMER_SOURCE})
target_link_libraries(consumer PRIVATE meshmrf::engine)
