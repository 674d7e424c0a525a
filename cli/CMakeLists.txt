# SPDX-License-Identifier: GPL-3.0-or-later
find_package(CLI11 REQUIRED)
find_package(nlohmann_json 3.10 REQUIRED)

file(GLOB MESHMRF_CLI_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(meshmrf ${MESHMRF_CLI_SOURCES})
target_link_libraries(meshmrf PRIVATE meshmrf::mesh_adapter CLI11::CLI11 nlohmann_json::nlohmann_json)
target_compile_definitions(meshmrf PRIVATE MESHMRF_VERSION="${PROJECT_VERSION}")
install(TARGETS meshmrf RUNTIME DESTINATION bin)
