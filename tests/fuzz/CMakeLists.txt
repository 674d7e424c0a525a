# SPDX-License-Identifier: GPL-3.0-or-later
# libFuzzer targets, one per parser (see run.sh). Configured only with
# -DMESHMRF_BUILD_FUZZERS=ON and clang; the top-level CMakeLists.txt then
# instruments every library with -fsanitize=fuzzer-no-link,address,undefined.
set(MESHMRF_FUZZ_TARGETS read_off read_ply read_obj read_stl read_matrix read_cliques read_pgm)
foreach(name ${MESHMRF_FUZZ_TARGETS})
  add_executable(fuzz_${name} ${CMAKE_CURRENT_SOURCE_DIR}/fuzz_${name}.cpp)
  if(name MATCHES "^read_(off|ply|obj|stl)$")
    target_link_libraries(fuzz_${name} PRIVATE meshmrf::mesh_adapter)
  else()
    target_link_libraries(fuzz_${name} PRIVATE meshmrf::engine)
  endif()
  target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer,address,undefined)
endforeach()
list(TRANSFORM MESHMRF_FUZZ_TARGETS PREPEND fuzz_)
add_custom_target(fuzzers DEPENDS ${MESHMRF_FUZZ_TARGETS})
