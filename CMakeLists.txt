cmake_minimum_required(VERSION 3.20)
project(meshmrf VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(MESHMRF_BUILD_TESTS "Build the GoogleTest suite" ${PROJECT_IS_TOP_LEVEL})
option(MESHMRF_BUILD_CLI "Build the meshmrf command-line tool" ${PROJECT_IS_TOP_LEVEL})
option(MESHMRF_BUILD_BENCH "Build the benchmarks" ${PROJECT_IS_TOP_LEVEL})
# Folder holding CGAL's sample meshes (data/meshes of libcgal-demo); the test
# and demo scripts extract it into _data/ of the source tree.
set(MESHMRF_DATA_DIR "${PROJECT_SOURCE_DIR}/_data/meshes" CACHE PATH "Sample mesh folder")
# libFuzzer targets of every parser (tests/fuzz/, run by tests/fuzz/run.sh):
# clang only; everything in the build is then compiled with AddressSanitizer,
# UndefinedBehaviorSanitizer and fuzzer coverage, so use a build folder of its own.
option(MESHMRF_BUILD_FUZZERS "Build the libFuzzer targets (clang; instruments the whole build)" OFF)
if(MESHMRF_BUILD_FUZZERS)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "MESHMRF_BUILD_FUZZERS needs clang (libFuzzer): configure with -DCMAKE_CXX_COMPILER=clang++")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=undefined
                      -fno-omit-frame-pointer -g)
  add_link_options(-fsanitize=address,undefined)
endif()

add_subdirectory(engine)
add_subdirectory(mesh_adapter)
if(MESHMRF_BUILD_CLI)
  add_subdirectory(cli)
endif()
if(MESHMRF_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(MESHMRF_BUILD_BENCH)
  add_subdirectory(bench)
endif()
if(MESHMRF_BUILD_FUZZERS)
  add_subdirectory(tests/fuzz)
endif()

# --- Installation: headers, libraries and the CMake package `meshmrf` -------
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)
install(TARGETS meshmrf_engine meshmrf_mesh_adapter EXPORT meshmrfTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
        LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
        INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(DIRECTORY engine/include/ mesh_adapter/include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
set(MESHMRF_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/meshmrf)
install(EXPORT meshmrfTargets NAMESPACE meshmrf:: DESTINATION ${MESHMRF_CMAKE_DIR})
file(CONFIGURE OUTPUT ${PROJECT_BINARY_DIR}/meshmrfConfig.cmake CONTENT [[
# meshmrf CMake package: targets meshmrf::engine and meshmrf::mesh_adapter.
include(CMakeFindDependencyMacro)
find_dependency(Boost 1.74)
find_dependency(Eigen3 3.3 NO_MODULE)
find_dependency(Threads)
find_dependency(CGAL 5.5)
find_dependency(PNG)
include("${CMAKE_CURRENT_LIST_DIR}/meshmrfTargets.cmake")
]] @ONLY)
write_basic_package_version_file(${PROJECT_BINARY_DIR}/meshmrfConfigVersion.cmake
                                 COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/meshmrfConfig.cmake ${PROJECT_BINARY_DIR}/meshmrfConfigVersion.cmake
        DESTINATION ${MESHMRF_CMAKE_DIR})
