# SPDX-License-Identifier: GPL-3.0-or-later
# Consumes an installed meshmrf through its CMake package.
cmake_minimum_required(VERSION 3.20)
project(meshmrf_find_package_consumer CXX)
find_package(meshmrf 0.1 REQUIRED)
set(CONSUMER_SOURCE "" CACHE FILEPATH "The example program (extracted from docs/library.md)")
add_executable(consumer ${CONSUMER_SOURCE})
target_link_libraries(consumer PRIVATE meshmrf::mesh_adapter)
