# SPDX-License-Identifier: GPL-3.0-or-later
# ctest driver: builds one consumer project and runs it on a sample mesh.
#   -DMODE=find_package|subdirectory|engine -DSOURCE=<meshmrf src> -DBUILD=<meshmrf build>
#   -DWORK=<scratch dir> -DMESH=<mesh file> -DGENERATOR=<generator>
function(run)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "failed (${rc}): ${ARGN}\n${out}\n${err}")
  endif()
  set(last_output "${out}" PARENT_SCOPE)
endfunction()

file(REMOVE_RECURSE ${WORK})
set(consumer_build ${WORK}/consumer)
# The program is a C++ block of docs/library.md, so the documented examples
# are the ones compiled: the first block (the mesh adapter's example) for
# find_package, the second (the engine's) for engine and subdirectory (which
# then builds the engine alone from the source tree).
file(READ ${SOURCE}/docs/library.md rest)
if(NOT MODE STREQUAL "find_package")
  set(skip 1)
else()
  set(skip 0)
endif()
foreach(i RANGE ${skip})
  string(FIND "${rest}" "```cpp\n" start)
  if(start EQUAL -1)
    message(FATAL_ERROR "docs/library.md has fewer than ${skip} + 1 ```cpp blocks")
  endif()
  math(EXPR start "${start} + 7")
  string(SUBSTRING "${rest}" ${start} -1 rest)
endforeach()
string(FIND "${rest}" "```" stop)
string(SUBSTRING "${rest}" 0 ${stop} program)
file(WRITE ${WORK}/consumer.cpp "${program}")
if(MODE STREQUAL "find_package" OR MODE STREQUAL "engine")
  if(MODE STREQUAL "engine")
    set(consumer_source ${SOURCE}/tests/package/engine_consumer)
  else()
    set(consumer_source ${SOURCE}/tests/package/find_package_consumer)
  endif()
  # Staged under DESTDIR: the Python package's destination is the
  # interpreter's site-packages, an absolute path that --prefix does not move,
  # and a test must not write into the system.
  run(${CMAKE_COMMAND} -E env DESTDIR=${WORK}/stage ${CMAKE_COMMAND} --install ${BUILD} --prefix /prefix)
  run(${CMAKE_COMMAND} -S ${consumer_source} -B ${consumer_build} -G ${GENERATOR}
      -DCMAKE_BUILD_TYPE=Release -DCMAKE_PREFIX_PATH=${WORK}/stage/prefix -DCONSUMER_SOURCE=${WORK}/consumer.cpp)
else()
  run(${CMAKE_COMMAND} -S ${SOURCE}/tests/package/subdirectory_consumer -B ${consumer_build} -G ${GENERATOR}
      -DCMAKE_BUILD_TYPE=Release -DMESHMRF_SOURCE_DIR=${SOURCE} -DCONSUMER_SOURCE=${WORK}/consumer.cpp)
endif()
run(${CMAKE_COMMAND} --build ${consumer_build} -j 2)
if(NOT MODE STREQUAL "find_package")
  run(${consumer_build}/consumer)
  set(expected "^sites 40 regions 2 labels 20 20")
else()
  run(${consumer_build}/consumer ${MESH})
  set(expected "^faces [0-9]+ regions [0-9]+ labels [0-9]+ [0-9]+ [0-9]+")
endif()
if(NOT last_output MATCHES "${expected}")
  message(FATAL_ERROR "unexpected consumer output: ${last_output}")
endif()
message(STATUS "consumer (${MODE}): ${last_output}")
