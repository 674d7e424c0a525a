// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// Picture options shared by `render` (--size, --view, --up, --flat, --smooth,
// --crease) and by `label`/`attribute` (--render-size, --render-view, --render-up).

#include <string>

#include <CLI/CLI.hpp>

#include <mrf/mesh/render.hpp>

namespace meshmrf_cli {

struct PictureArgs {
  std::string size = "1024x768", view = "auto", up = "y";
  double crease = 30.0;
  bool flat = false, smooth = false;
};

/// Adds --PREFIXsize, --PREFIXview and --PREFIXup to cmd; with shading, also
/// --flat, --smooth and --crease (mutually exclusive).
void add_picture_options(CLI::App* cmd, PictureArgs& a, const std::string& prefix, bool shading);

/// Whether any of the --PREFIX... options of add_picture_options was given.
bool any_picture_option_given(const CLI::App* cmd, const std::string& prefix);

/// Throws mrf::Error when a --PREFIX... picture option was given without a
/// picture to draw (`render` empty).
void require_picture(const CLI::App* cmd, const std::string& prefix, const std::string& render);

/// The render options of a; throws mrf::Error for a malformed size.
mrf::mesh::RenderOptions render_options(const PictureArgs& a, const std::string& prefix);

}  // namespace meshmrf_cli
