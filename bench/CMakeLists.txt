# SPDX-License-Identifier: GPL-3.0-or-later
# Benchmarks: each bench/*.cpp is one executable linked against the adapter.
file(GLOB MESHMRF_BENCH_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
foreach(src ${MESHMRF_BENCH_SOURCES})
  get_filename_component(name ${src} NAME_WE)
  add_executable(bench_${name} ${src})
  target_link_libraries(bench_${name} PRIVATE meshmrf::mesh_adapter)
  target_compile_definitions(bench_${name} PRIVATE MESHMRF_DATA_DIR="${MESHMRF_DATA_DIR}")
endforeach()
