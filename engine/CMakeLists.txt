# SPDX-License-Identifier: GPL-3.0-or-later
find_package(Boost 1.74 REQUIRED)          # Boost.Graph is header-only here
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(Threads REQUIRED)

file(GLOB MESHMRF_ENGINE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(meshmrf_engine ${MESHMRF_ENGINE_SOURCES})
add_library(meshmrf::engine ALIAS meshmrf_engine)
set_target_properties(meshmrf_engine PROPERTIES EXPORT_NAME engine OUTPUT_NAME meshmrf_engine)
target_include_directories(meshmrf_engine PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:include>)
target_link_libraries(meshmrf_engine PUBLIC Boost::boost Eigen3::Eigen Threads::Threads)
target_compile_features(meshmrf_engine PUBLIC cxx_std_20)
