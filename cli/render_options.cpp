// SPDX-License-Identifier: GPL-3.0-or-later
#include "render_options.hpp"

#include <charconv>

#include <mrf/error.hpp>

#include "common.hpp"

namespace meshmrf_cli {

void add_picture_options(CLI::App* cmd, PictureArgs& a, const std::string& prefix, bool shading) {
  cmd->add_option("--" + prefix + "size", a.size, "Picture size WIDTHxHEIGHT in pixels, each 1..16384")
      ->capture_default_str();
  add_enum_option(cmd, "--" + prefix + "view", a.view, mrf::mesh::render_view_names,
                  "Direction the mesh is seen from, relative to the up axis: ");
  add_enum_option(cmd, "--" + prefix + "up", a.up, mrf::mesh::render_up_names, "World axis drawn upwards: ");
  if (!shading) return;
  CLI::Option* flat = cmd->add_flag("--flat", a.flat, "Flat shading: every face one shade (crease angle 0)");
  CLI::Option* smooth =
      cmd->add_flag("--smooth", a.smooth, "Smooth shading over every edge (crease angle 180, Gouraud)");
  CLI::Option* crease = cmd->add_option("--crease", a.crease,
                                        "Crease angle in degrees: shading is smooth across edges whose faces' "
                                        "normals differ by at most this, flat across sharper ones")
                            ->capture_default_str()
                            ->check(CLI::Range(0.0, 180.0));
  flat->excludes(smooth)->excludes(crease);
  smooth->excludes(crease);
}

bool any_picture_option_given(const CLI::App* cmd, const std::string& prefix) {
  for (const char* name : {"size", "view", "up"})
    if (cmd->count("--" + prefix + name) > 0) return true;
  return false;
}

void require_picture(const CLI::App* cmd, const std::string& prefix, const std::string& render) {
  if (any_picture_option_given(cmd, prefix) && render.empty())
    throw mrf::Error("--" + prefix + "size, --" + prefix + "view and --" + prefix + "up need --" +
                     prefix.substr(0, prefix.size() - 1) + " FILE.png");
}

mrf::mesh::RenderOptions render_options(const PictureArgs& a, const std::string& prefix) {
  using O = mrf::mesh::RenderOptions;
  O o;
  const std::string& text = a.size;
  const auto bad = [&] {
    return mrf::Error("--" + prefix + "size '" + text + "': expected WIDTHxHEIGHT, each 1..16384");
  };
  const std::size_t x = text.find('x');
  if (x == std::string::npos) throw bad();
  const char* end = text.data() + text.size();
  const auto w = std::from_chars(text.data(), text.data() + x, o.width);
  const auto h = std::from_chars(text.data() + x + 1, end, o.height);
  if (w.ec != std::errc() || w.ptr != text.data() + x || h.ec != std::errc() || h.ptr != end) throw bad();
  if (o.width < 1 || o.width > 16384 || o.height < 1 || o.height > 16384) throw bad();
  o.view = mrf::parse_enum(mrf::mesh::render_view_names, a.view, "--" + prefix + "view");
  o.up = mrf::parse_enum(mrf::mesh::render_up_names, a.up, "--" + prefix + "up");
  o.crease_degrees = a.flat ? 0.0 : a.smooth ? 180.0 : a.crease;
  return o;
}

}  // namespace meshmrf_cli
