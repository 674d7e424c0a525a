# SPDX-License-Identifier: GPL-3.0-or-later
# Consumes meshmrf's source tree with add_subdirectory: EXCLUDE_FROM_ALL, so
# that only what the program links (the engine) is built.
cmake_minimum_required(VERSION 3.20)
project(meshmrf_subdirectory_consumer CXX)
set(MESHMRF_SOURCE_DIR "" CACHE PATH "meshmrf source tree")
add_subdirectory(${MESHMRF_SOURCE_DIR} meshmrf EXCLUDE_FROM_ALL)
set(CONSUMER_SOURCE "" CACHE FILEPATH "The example program (extracted from docs/library.md)")
add_executable(consumer ${CONSUMER_SOURCE})
target_link_libraries(consumer PRIVATE meshmrf::engine)
