# SPDX-License-Identifier: GPL-3.0-or-later
find_package(CGAL 5.5 REQUIRED)
find_package(PNG REQUIRED)
find_package(embree 3.12 REQUIRED)  # rays of the shape diameter function

file(GLOB MESHMRF_ADAPTER_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(meshmrf_mesh_adapter ${MESHMRF_ADAPTER_SOURCES})
add_library(meshmrf::mesh_adapter ALIAS meshmrf_mesh_adapter)
set_target_properties(meshmrf_mesh_adapter PROPERTIES EXPORT_NAME mesh_adapter OUTPUT_NAME meshmrf_mesh_adapter)
target_include_directories(meshmrf_mesh_adapter PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:include>)
target_link_libraries(meshmrf_mesh_adapter PUBLIC meshmrf::engine CGAL::CGAL PRIVATE PNG::PNG embree)
