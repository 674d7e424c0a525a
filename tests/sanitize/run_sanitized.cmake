# ctest driver: configures and builds the unit tests (engine_tests,
# mesh_adapter_tests, cli_tests and the meshmrf they run) in a sub-build with
# g++ -fsanitize=address,undefined -fno-sanitize-recover=all -O1 -g, then runs
# them. Any sanitizer report (heap or stack overflow, use after free, leak,
# undefined behaviour) aborts the test binary and fails this test.
#   -DSOURCE=<meshmrf src> -DWORK=<sub-build dir> -DGENERATOR=<generator>
#   -DCXX=<g++> -DDATA=<sample mesh dir> -DJOBS=<parallel build jobs>
#   -DEXCLUDE=<gtest negative filter: tests too slow for a sanitized run>
# The sub-build is kept between runs, so a rerun only rebuilds what changed.
function(run)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    string(LENGTH "${out}" n)
    if(n GREATER 20000)
      math(EXPR start "${n} - 20000")
      string(SUBSTRING "${out}" ${start} -1 out)
    endif()
    message(FATAL_ERROR "failed (${rc}): ${ARGN}\n${out}\n${err}")
  endif()
endfunction()

set(flags "-O1 -g -fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer")
string(TIMESTAMP t0 "%s")
run(${CMAKE_COMMAND} -S ${SOURCE} -B ${WORK} -G ${GENERATOR} -DCMAKE_BUILD_TYPE=Sanitize
    -DCMAKE_CXX_COMPILER=${CXX} "-DCMAKE_CXX_FLAGS=${flags}"
    "-DCMAKE_EXE_LINKER_FLAGS=-fsanitize=address,undefined" -DMESHMRF_BUILD_BENCH=OFF
    -DMESHMRF_SANITIZER_TEST=OFF -DMESHMRF_DATA_DIR=${DATA})
run(${CMAKE_COMMAND} --build ${WORK} -j ${JOBS} --target engine_tests mesh_adapter_tests cli_tests)
string(TIMESTAMP t1 "%s")

# halt_on_error and abort_on_error turn every report into a failed run;
# detect_leaks is LeakSanitizer at exit.
set(ENV{ASAN_OPTIONS} "detect_leaks=1:abort_on_error=1:check_initialization_order=1:strict_init_order=1")
set(ENV{UBSAN_OPTIONS} "print_stacktrace=1:halt_on_error=1")
foreach(suite engine_tests mesh_adapter_tests cli_tests)
  run(${WORK}/tests/${suite} --gtest_brief=1 "--gtest_filter=-${EXCLUDE}")
endforeach()
string(TIMESTAMP t2 "%s")
math(EXPR build_s "${t1} - ${t0}")
math(EXPR test_s "${t2} - ${t1}")
message(STATUS "sanitized build ${build_s} s, sanitized tests ${test_s} s (excluded: ${EXCLUDE})")
