// SPDX-License-Identifier: GPL-3.0-or-later
#include <mrf/pgm.hpp>

#include <algorithm>
#include <cctype>
#include <charconv>
#include <limits>
#include <ostream>
#include <string>

#include <mrf/error.hpp>
#include <mrf/text_io.hpp>

namespace mrf {
namespace {

// Reads the header and samples of a PGM held in memory.
class PgmParser {
 public:
  PgmParser(std::string_view data, const std::string& name) : data_(data), name_(name) {}

  // Next header token, skipping white space and '#' comments; the one white
  // space character that ends it is consumed.
  std::string header_token() {
    std::string token;
    while (pos_ < data_.size()) {
      const char c = data_[pos_++];
      if (c == '#') {
        while (pos_ < data_.size() && data_[pos_++] != '\n') {
        }
        continue;
      }
      if (std::isspace(static_cast<unsigned char>(c))) {
        if (!token.empty()) break;
        continue;
      }
      token.push_back(c);
    }
    if (token.empty()) throw Error(name_ + ": truncated PGM header");
    return token;
  }

  std::size_t header_number(const char* what, std::size_t max) {
    const std::string tok = header_token();
    std::size_t v = 0;
    for (char ch : tok) {
      if (!std::isdigit(static_cast<unsigned char>(ch)))
        throw Error(name_ + ": PGM " + what + " " + quote_input(tok) + " is not a number");
      v = v * 10 + static_cast<std::size_t>(ch - '0');
      if (v > max) throw Error(name_ + ": PGM " + what + " " + quote_input(tok) + " is too large");
    }
    return v;
  }

  std::string_view rest() const { return data_.substr(pos_); }

  // Next ASCII sample, or false at the end of the data or on a non-number.
  bool ascii_sample(std::size_t& value) {
    while (pos_ < data_.size() && std::isspace(static_cast<unsigned char>(data_[pos_]))) ++pos_;
    if (pos_ == data_.size()) return false;
    const char* begin = data_.data() + pos_;
    const char* end = data_.data() + data_.size();
    const auto [stop, ec] = std::from_chars(begin, end, value);
    if (stop == begin) return false;
    if (ec == std::errc::result_out_of_range) value = std::numeric_limits<std::size_t>::max();
    else if (ec != std::errc()) return false;
    if (stop != end && !std::isspace(static_cast<unsigned char>(*stop))) return false;
    pos_ = static_cast<std::size_t>(stop - data_.data());
    return true;
  }

 private:
  std::string_view data_;
  const std::string& name_;
  std::size_t pos_ = 0;
};

}  // namespace

GreyImage read_pgm(const std::string& path) {
  return read_pgm_data(read_file(path), path);
}

GreyImage read_pgm_data(std::string_view data, const std::string& name) {
  PgmParser parser(data, name);
  const std::string magic = parser.header_token();
  if (magic != "P5" && magic != "P2") throw Error(name + ": not a PGM file (magic " + quote_input(magic) + ")");
  GreyImage img;
  img.width = parser.header_number("width", 1u << 20);
  img.height = parser.header_number("height", 1u << 20);
  img.maxval = static_cast<std::uint16_t>(parser.header_number("maxval", 65535));
  if (img.width == 0 || img.height == 0) throw Error(name + ": PGM has no pixel");
  if (img.maxval == 0) throw Error(name + ": PGM maxval must be at least 1");
  if (img.width * img.height > (std::size_t{1} << 28)) throw Error(name + ": PGM larger than 2^28 pixels");
  const std::size_t n = img.width * img.height;
  if (magic == "P5") {
    // The size is checked before the pixels are allocated.
    const std::size_t bytes = img.maxval > 255 ? 2 : 1;
    const std::string_view samples = parser.rest();
    if (samples.size() < n * bytes)
      throw Error(name + ": truncated PGM data (" + std::to_string(samples.size() / bytes) + " of " +
                  std::to_string(n) + " pixels)");
    img.pixels.resize(n);
    for (std::size_t i = 0; i < n; ++i)
      img.pixels[i] = bytes == 1 ? static_cast<unsigned char>(samples[i])
                                 : static_cast<std::uint16_t>(static_cast<unsigned char>(samples[2 * i]) << 8 |
                                                              static_cast<unsigned char>(samples[2 * i + 1]));
  } else {
    // A sample takes at least two bytes with its separator: no more are reserved.
    img.pixels.reserve(std::min(n, parser.rest().size() / 2 + 1));
    for (std::size_t i = 0; i < n; ++i) {
      std::size_t v = 0;
      if (!parser.ascii_sample(v))
        throw Error(name + ": truncated or non-numeric PGM data at pixel " + std::to_string(i));
      if (v > 65535) throw Error(name + ": pixel " + std::to_string(i) + " out of range");
      img.pixels.push_back(static_cast<std::uint16_t>(v));
    }
  }
  for (std::size_t i = 0; i < n; ++i)
    if (img.pixels[i] > img.maxval)
      throw Error(name + ": pixel " + std::to_string(i) + " is " + std::to_string(img.pixels[i]) +
                  ", above maxval " + std::to_string(img.maxval));
  return img;
}

void write_pgm(const std::string& path, const GreyImage& img) {
  if (img.pixels.size() != img.width * img.height) throw Error(path + ": image size mismatch");
  write_file_atomically(
      path,
      [&](std::ostream& os) {
        os << "P5\n" << img.width << " " << img.height << "\n" << img.maxval << "\n";
        for (std::uint16_t v : img.pixels) {
          if (img.maxval > 255) os.put(static_cast<char>(v >> 8));
          os.put(static_cast<char>(v & 0xff));
        }
      },
      true);
}

}  // namespace mrf
