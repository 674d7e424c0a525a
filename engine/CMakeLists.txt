# SPDX-License-Identifier: GPL-3.0-or-later
find_package(Boost 1.74 REQUIRED)          # Boost.Graph is header-only here
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(Threads REQUIRED)
# Kolmogorov's max-flow (Debian libmaxflow-dev): its class template is compiled
# into graph_cut.cpp from the header and graph.cpp, so only the build needs it.
find_path(MESHMRF_MAXFLOW_INCLUDE_DIR maxflow/graph.cpp PATH_SUFFIXES maxflow-3.0
          DOC "Folder holding maxflow/graph.h and maxflow/graph.cpp (Kolmogorov's max-flow 3)")
if(NOT MESHMRF_MAXFLOW_INCLUDE_DIR)
  message(FATAL_ERROR "meshmrf needs Kolmogorov's max-flow library 3.x (maxflow/graph.h and maxflow/graph.cpp): "
                      "install libmaxflow-dev, or set MESHMRF_MAXFLOW_INCLUDE_DIR to the folder holding maxflow/")
endif()

file(GLOB MESHMRF_ENGINE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(meshmrf_engine ${MESHMRF_ENGINE_SOURCES})
add_library(meshmrf::engine ALIAS meshmrf_engine)
set_target_properties(meshmrf_engine PROPERTIES EXPORT_NAME engine OUTPUT_NAME meshmrf_engine)
target_include_directories(meshmrf_engine PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:include>)
set_source_files_properties(src/graph_cut.cpp PROPERTIES INCLUDE_DIRECTORIES "${MESHMRF_MAXFLOW_INCLUDE_DIR}")
target_link_libraries(meshmrf_engine PUBLIC Boost::boost Eigen3::Eigen Threads::Threads)
target_compile_features(meshmrf_engine PUBLIC cxx_std_20)
