// SPDX-License-Identifier: GPL-3.0-or-later
#include <png.h>

#include <csetjmp>
#include <cstdio>
#include <ostream>
#include <string>

#include <mrf/error.hpp>
#include <mrf/mesh/render.hpp>
#include <mrf/text_io.hpp>

#include "render_internal.hpp"

namespace mrf::mesh {
namespace {

struct PngSink {
  std::ostream* os;
  char message[256];
};

void png_write_cb(png_structp png, png_bytep data, png_size_t size) {
  auto* sink = static_cast<PngSink*>(png_get_io_ptr(png));
  sink->os->write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  if (!*sink->os) png_error(png, "write failed");
}

void png_flush_cb(png_structp png) { static_cast<PngSink*>(png_get_io_ptr(png))->os->flush(); }

void png_error_cb(png_structp png, png_const_charp message) {
  auto* sink = static_cast<PngSink*>(png_get_error_ptr(png));
  std::snprintf(sink->message, sizeof sink->message, "%s", message ? message : "libpng error");
  png_longjmp(png, 1);
}

void png_warning_cb(png_structp, png_const_charp) {}  // library code never prints

// Encodes image into os; false with sink.message on failure. Only C objects
// live in this frame, so longjmp skips no destructor.
bool encode_png(std::ostream& os, const Image& image, PngSink& sink) {
  sink.os = &os;
  sink.message[0] = '\0';
  png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, &sink, png_error_cb, png_warning_cb);
  if (!png) {
    std::snprintf(sink.message, sizeof sink.message, "out of memory");
    return false;
  }
  png_infop info = png_create_info_struct(png);
  if (!info) {
    png_destroy_write_struct(&png, nullptr);
    std::snprintf(sink.message, sizeof sink.message, "out of memory");
    return false;
  }
  if (setjmp(png_jmpbuf(png))) {
    png_destroy_write_struct(&png, &info);
    return false;
  }
  png_set_write_fn(png, &sink, png_write_cb, png_flush_cb);
  png_set_IHDR(png, info, png_uint_32(image.width), png_uint_32(image.height), 8, PNG_COLOR_TYPE_RGB,
               PNG_INTERLACE_NONE, PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
  png_write_info(png, info);
  for (int y = 0; y < image.height; ++y)
    png_write_row(png, image.rgb.data() + std::size_t(y) * std::size_t(image.width) * 3);
  png_write_end(png, info);
  png_destroy_write_struct(&png, &info);
  return true;
}

}  // namespace

void write_png(const std::string& path, const Image& image) {
  detail::check_size(image.width, image.height, path);
  if (image.rgb.size() != std::size_t(image.width) * std::size_t(image.height) * 3)
    throw Error(path + ": image has " + std::to_string(image.rgb.size()) + " bytes, expected " +
                std::to_string(std::size_t(image.width) * std::size_t(image.height) * 3));
  write_file_atomically(
      path,
      [&](std::ostream& os) {
        PngSink sink{};
        if (!encode_png(os, image, sink)) throw Error(path + ": cannot write PNG (" + sink.message + ")");
      },
      true);
}

}  // namespace mrf::mesh
