// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// Where the tests find the meshmrf executable and their data. Defined in a
// source file that CMake generates per test executable (tests/CMakeLists.txt),
// so that no other test file depends on the build's own paths.

namespace mrf::test {

/// The meshmrf executable ("" where the CLI is not built).
const char* cli_path();
/// The folder of CGAL's sample meshes (MESHMRF_DATA_DIR).
const char* data_dir();
/// tests/data of the source tree.
const char* test_data_dir();

}  // namespace mrf::test
