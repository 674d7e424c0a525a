// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// Subcommands of the meshmrf tool. Each registers its options on the app and
// returns the function that runs it; no algorithm lives here.

#include <functional>

#include <CLI/CLI.hpp>

namespace meshmrf_cli {

/// Returns the runner of `meshmrf label`; it returns the process exit code.
std::function<int()> add_label_command(CLI::App& app);
/// `meshmrf attribute`: a geometric vertex attribute to a text file.
std::function<int()> add_attribute_command(CLI::App& app);
/// `meshmrf graph`: any graph from a clique file and an observation file.
std::function<int()> add_graph_command(CLI::App& app);
/// `meshmrf image`: a PGM image on its 4-neighbour grid.
std::function<int()> add_image_command(CLI::App& app);
/// `meshmrf segment`: the parts of a mesh, one id per face.
std::function<int()> add_segment_command(CLI::App& app);
/// `meshmrf render`: a PNG of a labelled mesh or of a vertex scalar field.
std::function<int()> add_render_command(CLI::App& app);

}  // namespace meshmrf_cli
