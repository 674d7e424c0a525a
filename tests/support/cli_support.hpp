// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// Running the meshmrf executable from tests.

#include <sys/wait.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include <gtest/gtest.h>

#include "temp_dir.hpp"
#include "test_paths.hpp"

namespace mrf::test {

struct Run {
  int exit_code = -1;
  std::string err;  // stderr
  std::string out;  // stdout, for run_cli_capturing_stdout
};

// A path or word in single quotes for the shell (test paths hold no quote).
inline std::string q(const std::string& s) { return "'" + s + "'"; }

// Runs `meshmrf ARGS` (ARGS already shell-quoted), capturing stderr.
inline Run run_cli(const TempDir& dir, const std::string& args) {
  const std::string err_file = dir / ".stderr";
  const std::string cmd = std::string("'") + cli_path() + "' " + args + " 2>'" + err_file + "' >/dev/null";
  const int status = std::system(cmd.c_str());
  Run r;
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + (WIFSIGNALED(status) ? WTERMSIG(status) : 0);
  r.err = read_text(err_file);
  std::filesystem::remove(err_file);
  return r;
}

// Runs `meshmrf ARGS` as run_cli does, also capturing stdout (in a file).
inline Run run_cli_capturing_stdout(const TempDir& dir, const std::string& args) {
  const std::string err_file = dir / ".stderr", out_file = dir / ".stdout";
  const std::string cmd = std::string("'") + cli_path() + "' " + args + " 2>'" + err_file + "' >'" + out_file + "'";
  const int status = std::system(cmd.c_str());
  Run r;
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + (WIFSIGNALED(status) ? WTERMSIG(status) : 0);
  r.err = read_text(err_file);
  r.out = read_text(out_file);
  std::filesystem::remove(err_file);
  std::filesystem::remove(out_file);
  return r;
}

inline std::string sample_mesh(const std::string& name) {
  const std::string p = std::string(data_dir()) + "/" + name;
  if (!std::filesystem::exists(p))
    ADD_FAILURE() << "sample mesh " << p << " missing: run `bash .ci/test` (it extracts libcgal-demo's meshes)";
  return p;
}

}  // namespace mrf::test
