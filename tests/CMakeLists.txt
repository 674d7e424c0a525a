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
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)
endfunction()

meshmrf_test_suite(engine_tests engine meshmrf::engine)
meshmrf_test_suite(mesh_adapter_tests mesh_adapter meshmrf::mesh_adapter)
if(TARGET meshmrf)
  meshmrf_test_suite(cli_tests cli meshmrf::mesh_adapter)
  add_dependencies(cli_tests meshmrf)
endif()

# Package consumers: an installed meshmrf found with find_package, and the
# source tree used with add_subdirectory. Both build the docs/library.md example.
foreach(mode find_package subdirectory)
  add_test(NAME package.${mode}
           COMMAND ${CMAKE_COMMAND} -DMODE=${mode} -DSOURCE=${PROJECT_SOURCE_DIR} -DBUILD=${PROJECT_BINARY_DIR}
                   -DWORK=${CMAKE_CURRENT_BINARY_DIR}/package_${mode} -DMESH=${MESHMRF_DATA_DIR}/elephant.off
                   -DGENERATOR=${CMAKE_GENERATOR} -P ${CMAKE_CURRENT_SOURCE_DIR}/package/run_consumer.cmake)
  # Not RUN_SERIAL: ctest would hold them until the sanitized build below
  # ends, and start nothing beside them.
  set_tests_properties(package.${mode} PROPERTIES TIMEOUT 1800)
endforeach()

# The unit tests once more, built with g++ -fsanitize=address,undefined in a
# sub-build (tests/sanitize/run_sanitized.cmake). Excluded there: the tests
# that check speed or statistics over many large runs (10 to 50 times slower
# under the sanitizers, and exercising no code the others do not).
# On by default: it is the suite's check for memory errors and undefined
# behaviour in every test run (its cost in CI: see docs/cli.md).
option(MESHMRF_SANITIZER_TEST "Also build and run the unit tests under ASan + UBSan (ctest sanitizers.unit_tests)" ON)
if(MESHMRF_SANITIZER_TEST AND CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND TARGET meshmrf)
  set(MESHMRF_SANITIZER_EXCLUDE
      "TextIo.MillionRowsAreFast:Fields/DerinElliottRecovery.*:AttributeCli.RoughnessLocalisesNoisedHalf")
  add_test(NAME sanitizers.unit_tests
           COMMAND ${CMAKE_COMMAND} -DSOURCE=${PROJECT_SOURCE_DIR} -DWORK=${CMAKE_CURRENT_BINARY_DIR}/sanitized
                   -DGENERATOR=${CMAKE_GENERATOR} -DCXX=${CMAKE_CXX_COMPILER} -DDATA=${MESHMRF_DATA_DIR}
                   -DJOBS=2 -DEXCLUDE=${MESHMRF_SANITIZER_EXCLUDE}
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/sanitize/run_sanitized.cmake)
  # Started first (highest cost), so that the rest of the suite runs beside it.
  set_tests_properties(sanitizers.unit_tests PROPERTIES TIMEOUT 3600 COST 10000)
endif()
