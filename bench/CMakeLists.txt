# SPDX-License-Identifier: GPL-3.0-or-later
# Benchmarks: each bench/*.cpp is one executable linked against the adapter.
file(GLOB MESHMRF_BENCH_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
foreach(src ${MESHMRF_BENCH_SOURCES})
  get_filename_component(name ${src} NAME_WE)
  add_executable(bench_${name} ${src})
  target_link_libraries(bench_${name} PRIVATE meshmrf::mesh_adapter)
  target_compile_definitions(bench_${name} PRIVATE MESHMRF_DATA_DIR="${MESHMRF_DATA_DIR}")
endforeach()

# The default roughness finds a noised half of real meshes (docs/attributes.md):
# fails when a share is below 0.95. A few seconds, so `slow`.
if(MESHMRF_BUILD_TESTS)
  add_test(NAME bench.roughness_localisation COMMAND bench_roughness_localisation --check)
  set_tests_properties(bench.roughness_localisation PROPERTIES TIMEOUT 600 LABELS slow)
endif()
