# SPDX-License-Identifier: GPL-3.0-or-later
find_package(CLI11 REQUIRED)
find_package(nlohmann_json 3.10 REQUIRED)

# Everything but main() is a static library, which the Python module links
# too: its options, labelling steps and report are the tool's own.
file(GLOB MESHMRF_CLI_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
list(REMOVE_ITEM MESHMRF_CLI_SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/main.cpp ${CMAKE_CURRENT_SOURCE_DIR}/huge_page_new.cpp)
add_library(meshmrf_app STATIC ${MESHMRF_CLI_SOURCES})
target_include_directories(meshmrf_app PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(meshmrf_app PUBLIC meshmrf::mesh_adapter CLI11::CLI11 nlohmann_json::nlohmann_json)
target_compile_definitions(meshmrf_app PUBLIC MESHMRF_VERSION="${PROJECT_VERSION}")
if(MESHMRF_PYTHON)
  set_target_properties(meshmrf_app PROPERTIES POSITION_INDEPENDENT_CODE ON)
endif()

add_executable(meshmrf main.cpp huge_page_new.cpp)
target_link_libraries(meshmrf PRIVATE meshmrf_app)
install(TARGETS meshmrf RUNTIME DESTINATION bin)
