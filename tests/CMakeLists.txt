# SPDX-License-Identifier: GPL-3.0-or-later
find_package(GTest REQUIRED)
include(GoogleTest)

# One executable per library, so that adding a test file needs no CMake edit.
function(meshmrf_test_suite name dir)
  set(cli "$<$<TARGET_EXISTS:meshmrf>:$<TARGET_FILE:meshmrf>>")
  file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/*.cpp)
  # The paths live in one generated file (support/test_paths.hpp), so that the
  # other objects do not depend on where the tree and the build are.
  set(paths ${CMAKE_CURRENT_BINARY_DIR}/${name}_paths.cpp)
  file(GENERATE OUTPUT ${paths} CONTENT "#include \"test_paths.hpp\"
namespace mrf::test {
const char* cli_path() { return R\"(${cli})\"; }
const char* data_dir() { return R\"(${MESHMRF_DATA_DIR})\"; }
const char* test_data_dir() { return R\"(${CMAKE_CURRENT_SOURCE_DIR}/data)\"; }
}
")
  add_executable(${name} ${sources} ${paths})
  target_link_libraries(${name} PRIVATE ${ARGN} GTest::gtest GTest::gtest_main)
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/support)
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600 LABELS fast)
endfunction()

meshmrf_test_suite(engine_tests engine meshmrf::engine)
# The engine's internal headers, for the tests of its fast path.
target_include_directories(engine_tests PRIVATE ${PROJECT_SOURCE_DIR}/engine/src)
meshmrf_test_suite(mesh_adapter_tests mesh_adapter meshmrf::mesh_adapter)
if(TARGET meshmrf)
  meshmrf_test_suite(cli_tests cli meshmrf::mesh_adapter)
  add_dependencies(cli_tests meshmrf)
  # The executable's operator new, tested where it is linked the same way.
  target_sources(cli_tests PRIVATE ${PROJECT_SOURCE_DIR}/cli/huge_page_new.cpp)
endif()

# Package consumers: an installed meshmrf found with find_package (whole, and
# its engine component alone), and the source tree used with add_subdirectory.
# Each builds an example of docs/library.md; they configure and build projects
# of their own, so they are `slow`.
foreach(mode find_package engine subdirectory)
  add_test(NAME package.${mode}
           COMMAND ${CMAKE_COMMAND} -DMODE=${mode} -DSOURCE=${PROJECT_SOURCE_DIR} -DBUILD=${PROJECT_BINARY_DIR}
                   -DWORK=${CMAKE_CURRENT_BINARY_DIR}/package_${mode} -DMESH=${MESHMRF_DATA_DIR}/elephant.off
                   -DGENERATOR=${CMAKE_GENERATOR} -P ${CMAKE_CURRENT_SOURCE_DIR}/package/run_consumer.cmake)
  set_tests_properties(package.${mode} PROPERTIES TIMEOUT 1800 LABELS slow)
endforeach()

# The Python module's pytest suite (tests/python, docs/python.md), one ctest
# test per file; they compare the module with the tool built here.
if(MESHMRF_PYTHON)
  # Where `cmake --install` puts the package (test_install.py stages it under DESTDIR).
  set(python_site ${MESHMRF_PYTHON_INSTALL_DIR})
  if(NOT IS_ABSOLUTE "${python_site}")
    set(python_site ${CMAKE_INSTALL_PREFIX}/${python_site})
  endif()
  file(GLOB python_tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/python/test_*.py)
  foreach(file IN LISTS python_tests)
    get_filename_component(name ${file} NAME_WE)
    add_test(NAME python.${name} COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider ${file})
    set_tests_properties(python.${name} PROPERTIES LABELS fast TIMEOUT 600 ENVIRONMENT
      "PYTHONPATH=${PROJECT_BINARY_DIR}/python;MESHMRF_CLI=$<TARGET_FILE:meshmrf>;MESHMRF_DATA_DIR=${MESHMRF_DATA_DIR};MESHMRF_SOURCE_DIR=${PROJECT_SOURCE_DIR};MESHMRF_BUILD_DIR=${PROJECT_BINARY_DIR};MESHMRF_CMAKE=${CMAKE_COMMAND};MESHMRF_PYTHON_SITE=${python_site}")
  endforeach()
endif()
