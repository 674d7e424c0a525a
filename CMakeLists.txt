# SPDX-License-Identifier: GPL-3.0-or-later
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

# The Python module meshmrf (python/, docs/python.md): on by default when
# pybind11, Python's headers and NumPy are found; it links the tool's library.
set(_meshmrf_python_found OFF)
if(MESHMRF_BUILD_CLI)
  find_package(Python3 3.8 COMPONENTS Interpreter Development.Module NumPy QUIET)
  if(Python3_FOUND)
    find_package(pybind11 CONFIG QUIET)
  endif()
  if(Python3_FOUND AND pybind11_FOUND)
    set(_meshmrf_python_found ON)
  endif()
endif()
option(MESHMRF_PYTHON "Build the Python module meshmrf (needs pybind11, Python 3 headers and NumPy)"
       ${_meshmrf_python_found})
if(MESHMRF_PYTHON AND NOT _meshmrf_python_found)
  message(FATAL_ERROR "MESHMRF_PYTHON needs the command-line tool (MESHMRF_BUILD_CLI), pybind11 (pybind11-dev), "
                      "Python 3 headers (python3-dev) and NumPy (python3-numpy)")
elseif(NOT MESHMRF_PYTHON)
  message(STATUS "meshmrf: the Python module is not built (MESHMRF_PYTHON is OFF; it needs pybind11-dev, "
                 "python3-dev and python3-numpy)")
endif()

add_subdirectory(engine)
add_subdirectory(mesh_adapter)
if(MESHMRF_PYTHON)
  # Linked into the module, a shared object. Without semantic interposition
  # the code is compiled as it would be for the executable.
  set_target_properties(meshmrf_engine meshmrf_mesh_adapter PROPERTIES POSITION_INDEPENDENT_CODE ON)
  if(CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
    target_compile_options(meshmrf_engine PRIVATE -fno-semantic-interposition)
    target_compile_options(meshmrf_mesh_adapter PRIVATE -fno-semantic-interposition)
  endif()
endif()
if(MESHMRF_BUILD_CLI)
  add_subdirectory(cli)
endif()
if(MESHMRF_PYTHON)
  add_subdirectory(python)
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
# One export set per component, so that find_package(meshmrf COMPONENTS engine)
# needs only Boost and Eigen; the adapter's set adds CGAL and libpng.
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)
set(MESHMRF_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/meshmrf)
foreach(component engine mesh_adapter)
  install(TARGETS meshmrf_${component} EXPORT meshmrf_${component}_targets
          ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
          LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
          INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
  install(EXPORT meshmrf_${component}_targets NAMESPACE meshmrf:: DESTINATION ${MESHMRF_CMAKE_DIR})
endforeach()
install(DIRECTORY engine/include/ mesh_adapter/include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
file(CONFIGURE OUTPUT ${PROJECT_BINARY_DIR}/meshmrfConfig.cmake CONTENT [[
# meshmrf CMake package. Components: engine (target meshmrf::engine: Boost,
# Eigen) and mesh_adapter (meshmrf::mesh_adapter: the engine, CGAL, libpng,
# Embree 3);
# without COMPONENTS, both.
include(CMakeFindDependencyMacro)
set(_meshmrf_components ${${CMAKE_FIND_PACKAGE_NAME}_FIND_COMPONENTS})
if(NOT _meshmrf_components)
  set(_meshmrf_components engine mesh_adapter)
endif()
foreach(_meshmrf_c IN LISTS _meshmrf_components)
  if(NOT _meshmrf_c MATCHES "^(engine|mesh_adapter)$")
    set(${CMAKE_FIND_PACKAGE_NAME}_FOUND FALSE)
    set(${CMAKE_FIND_PACKAGE_NAME}_NOT_FOUND_MESSAGE "unknown component '${_meshmrf_c}' (engine, mesh_adapter)")
    return()
  endif()
endforeach()
find_dependency(Boost 1.74)
find_dependency(Eigen3 3.3 NO_MODULE)
find_dependency(Threads)
include("${CMAKE_CURRENT_LIST_DIR}/meshmrf_engine_targets.cmake")
if("mesh_adapter" IN_LIST _meshmrf_components)
  find_dependency(CGAL 5.5)
  find_dependency(PNG)
  find_dependency(embree 3.12)
  include("${CMAKE_CURRENT_LIST_DIR}/meshmrf_mesh_adapter_targets.cmake")
endif()
foreach(_meshmrf_c IN LISTS _meshmrf_components)
  set(${CMAKE_FIND_PACKAGE_NAME}_${_meshmrf_c}_FOUND TRUE)
endforeach()
]] @ONLY)
write_basic_package_version_file(${PROJECT_BINARY_DIR}/meshmrfConfigVersion.cmake
                                 COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/meshmrfConfig.cmake ${PROJECT_BINARY_DIR}/meshmrfConfigVersion.cmake
        DESTINATION ${MESHMRF_CMAKE_DIR})
