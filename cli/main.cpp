// SPDX-License-Identifier: GPL-3.0-or-later
// meshmrf: label mesh elements by MRF clustering of an attribute field.

#include <cstdio>
#include <cstring>
#include <exception>
#include <functional>
#include <new>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include <mrf/error.hpp>

#include "commands.hpp"

int main(int argc, char** argv) {
  CLI::App app{"meshmrf " MESHMRF_VERSION
               ": label the elements of a 3D mesh, or the sites of any graph, by Markov random field\n"
               "clustering of an attribute "
               "(Lavoue & Wolf, Eurographics 3DOR 2008)."};
  app.set_version_flag("--version", "meshmrf " MESHMRF_VERSION);
  app.require_subcommand(1);
  // One line per error, like every other failure of the tool.
  app.failure_message([](const CLI::App*, const CLI::Error& e) {
    return std::string("meshmrf: error: ") + e.what() + " (see --help)\n";
  });
  std::function<int()> run_label = meshmrf_cli::add_label_command(app);
  std::function<int()> run_attribute = meshmrf_cli::add_attribute_command(app);
  std::function<int()> run_graph = meshmrf_cli::add_graph_command(app);
  std::function<int()> run_image = meshmrf_cli::add_image_command(app);
  std::function<int()> run_segment = meshmrf_cli::add_segment_command(app);
  std::function<int()> run_render = meshmrf_cli::add_render_command(app);
  // The first word is the command: name a wrong one (CLI11 would only say
  // that a command is required), and take `help [COMMAND]` for --help.
  std::string commands;
  const auto is_command = [&app](const std::string& word) {
    for (const CLI::App* sub : app.get_subcommands([](CLI::App*) { return true; }))
      if (sub->check_name(word)) return true;
    return false;
  };
  for (const CLI::App* sub : app.get_subcommands([](CLI::App*) { return true; }))
    commands += (commands.empty() ? "" : ", ") + sub->get_name();
  std::vector<const char*> args(argv, argv + argc);
  if (argc > 1) {
    const std::string first = argv[1];
    if (first == "help") {
      if (argc > 2 && !is_command(argv[2])) {
        std::fprintf(stderr, "meshmrf: error: unknown command '%s' (commands: %s; see --help)\n", argv[2],
                     commands.c_str());
        return 2;
      }
      args = argc > 2 ? std::vector<const char*>{argv[0], argv[2], "--help"}
                      : std::vector<const char*>{argv[0], "--help"};
    } else if (first != "--help" && first != "-h" && first != "--version" && !is_command(first)) {
      std::fprintf(stderr, "meshmrf: error: unknown %s '%s' (expected a command: %s; see --help)\n",
                   first.starts_with("-") ? "option" : "command", first.c_str(), commands.c_str());
      return 2;
    }
  }
  try {
    app.parse(static_cast<int>(args.size()), args.data());
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  }
  try {
    if (app.got_subcommand("label")) return run_label();
    if (app.got_subcommand("attribute")) return run_attribute();
    if (app.got_subcommand("graph")) return run_graph();
    if (app.got_subcommand("image")) return run_image();
    if (app.got_subcommand("segment")) return run_segment();
    if (app.got_subcommand("render")) return run_render();
  } catch (const mrf::Error& e) {
    std::fprintf(stderr, "meshmrf: error: %s\n", e.what());
    return 1;
  } catch (const std::bad_alloc&) {
    std::fprintf(stderr, "meshmrf: error: out of memory\n");
    return 1;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "meshmrf: error: %s\n", e.what());
    return 1;
  }
  return 1;
}
