// SPDX-License-Identifier: GPL-3.0-or-later
#include <mrf/text_io.hpp>

#include <locale.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <ostream>
#include <system_error>
#include <vector>

#include <mrf/error.hpp>
#include <mrf/memory_limit.hpp>

namespace mrf {
namespace {

namespace fs = std::filesystem;

std::string errno_text(int err) { return std::error_code(err, std::generic_category()).message(); }

bool is_blank(char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\v' || c == '\f'; }

// from_chars leaves ERANGE values unset and cannot tell overflow from underflow;
// strtod_l with an explicit C locale can, independently of the global locale.
double parse_out_of_range(const std::string& token, bool& overflow) {
  static const locale_t c_locale = newlocale(LC_ALL_MASK, "C", locale_t(0));
  const double value = strtod_l(token.c_str(), nullptr, c_locale);
  overflow = std::isinf(value);
  return value;
}

// memchr is vectorised; a byte loop (std::count at -O2) is several times slower.
std::size_t count_lines(const char* p, const char* end) {
  std::size_t lines = 0;
  while ((p = static_cast<const char*>(std::memchr(p, '\n', end - p)))) ++lines, ++p;
  return lines;
}

struct LineParser {
  const std::string& path;
  std::size_t line_number = 0;

  [[noreturn]] void fail(const std::string& what) const {
    throw Error(path + ":" + std::to_string(line_number) + ": " + what);
  }

  // Appends the values of [begin, end) to out and returns how many there were.
  std::size_t parse(const char* begin, const char* end, std::vector<double>& out) const {
    std::size_t count = 0;
    const char* p = begin;
    bool need_value = false;  // just after a comma
    while (true) {
      while (p != end && is_blank(*p)) ++p;
      if (p == end) {
        if (need_value) fail("empty field after the last comma");
        return count;
      }
      if (*p == ',') {
        if (count == 0 || need_value) fail("empty field before a comma");
        need_value = true;
        ++p;
        continue;
      }
      p = parse_value(p, end, out);
      ++count;
      need_value = false;
    }
  }

  static bool ends_token(const char* p, const char* end) { return p == end || is_blank(*p) || *p == ','; }

  // Parses the token at begin, appends its value to out and returns its end.
  // from_chars finds the end itself; a token is scanned only to quote it in an error.
  const char* parse_value(const char* begin, const char* end, std::vector<double>& out) const {
    const char* start = begin;
    // from_chars rejects a leading '+', which data files do contain.
    if (end - start > 1 && *start == '+' && start[1] != '-' && start[1] != '+') ++start;
    double value = 0;
    const auto [stop, ec] = std::from_chars(start, end, value);
    if (ec == std::errc() && ends_token(stop, end) && std::isfinite(value)) {
      out.push_back(value);
      return stop;
    }
    const char* token_end = begin;
    while (!ends_token(token_end, end)) ++token_end;
    const std::string token(begin, token_end);
    if (ec == std::errc::invalid_argument || stop != token_end) fail("not a number: " + quote_input(token));
    if (ec == std::errc::result_out_of_range) {
      bool overflow = false;
      value = parse_out_of_range(std::string(start, token_end), overflow);
      if (overflow) fail("value out of range: " + quote_input(token));
    }
    if (!std::isfinite(value)) fail("NaN or infinite value: " + quote_input(token));
    out.push_back(value);
    return token_end;
  }
};

}  // namespace

namespace {

Eigen::MatrixXd parse_matrix(const char* p, const char* const end, const std::string& path,
                             std::optional<std::size_t> expected_rows, std::string_view row_noun) {
  if (end - p >= 3 && std::memcmp(p, "\xEF\xBB\xBF", 3) == 0) p += 3;

  LineParser parser{path};
  std::vector<double> values;
  std::size_t columns = 0, rows = 0, first_line = 0;
  while (p != end) {
    ++parser.line_number;
    const char* line_end = static_cast<const char*>(std::memchr(p, '\n', end - p));
    if (!line_end) line_end = end;
    const char* first = p;
    while (first != line_end && is_blank(*first)) ++first;
    if (first != line_end && *first != '#') {
      const std::size_t count = parser.parse(first, line_end, values);
      if (rows == 0) {
        columns = count;
        first_line = parser.line_number;
        // At most one row per remaining line: reserve once instead of regrowing,
        // unless that bound (comment lines count in it) exceeds the memory.
        const std::size_t bound = 1 + count_lines(line_end, end);
        if (columns > 0 && bound <= memory_budget() / sizeof(double) / columns) values.reserve(columns * bound);
      } else if (count != columns) {
        parser.fail("line " + std::to_string(parser.line_number) + " has " + std::to_string(count) +
                    " columns, expected " + std::to_string(columns) + " as on line " +
                    std::to_string(first_line));
      }
      ++rows;
    }
    p = line_end == end ? end : line_end + 1;
  }
  if (rows == 0) throw Error(path + ": no data rows (empty file or only comments)");
  if (expected_rows && rows != *expected_rows)
    throw Error(path + ": " + std::to_string(rows) + " rows, expected " +
                std::to_string(*expected_rows) + " (one per " + std::string(row_noun) + ")");

  using RowMajor = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
  return Eigen::Map<const RowMajor>(values.data(), static_cast<Eigen::Index>(rows),
                                    static_cast<Eigen::Index>(columns));
}

}  // namespace

std::string read_file(const std::string& path) {
  std::error_code ec;
  if (fs::is_directory(path, ec)) throw Error(path + ": is a folder, not a file");
  std::unique_ptr<std::FILE, int (*)(std::FILE*)> file(std::fopen(path.c_str(), "rb"), &std::fclose);
  if (!file) throw Error(path + ": cannot open (" + errno_text(errno) + ")");
  std::size_t capacity = fs::file_size(path, ec);
  if (ec) capacity = 0;
  check_fits_in_memory(path + ": a file of " + std::to_string(capacity) + " bytes", capacity, 1);
  capacity += 1 << 16;  // room to notice growth, or to read a file without a size
  // Sized once and filled in place: appending to a string, or a stream's
  // rdbuf, copies the bytes again as it grows.
  std::string data(capacity, '\0');
  std::size_t size = 0;
  while (true) {
    size += std::fread(data.data() + size, 1, capacity - size, file.get());
    if (size < capacity) break;
    capacity *= 2;
    data.resize(capacity);
  }
  if (std::ferror(file.get())) throw Error(path + ": read error (" + errno_text(errno) + ")");
  data.resize(size);
  return data;
}

Eigen::MatrixXd read_matrix_file(const std::string& path, std::optional<std::size_t> expected_rows,
                                 std::string_view row_noun) {
  const std::string data = read_file(path);
  return parse_matrix(data.data(), data.data() + data.size(), path, expected_rows, row_noun);
}

Eigen::MatrixXd read_matrix_data(std::string_view text, const std::string& name,
                                 std::optional<std::size_t> expected_rows, std::string_view row_noun) {
  return parse_matrix(text.data(), text.data() + text.size(), name, expected_rows, row_noun);
}

void write_labels_file(const std::string& path, std::span<const std::uint8_t> labels) {
  write_file_atomically(
      path,
      [&](std::ostream& os) {
        std::string text;
        text.reserve(labels.size() * 3);
        char digits[4];
        for (std::uint8_t label : labels) {
          const auto [stop, ec] = std::to_chars(digits, digits + sizeof digits, unsigned(label));
          text.append(digits, stop);
          text.push_back('\n');
        }
        os.write(text.data(), static_cast<std::streamsize>(text.size()));
      },
      false);
}

namespace {

fs::path folder_of(const std::string& path) {
  fs::path folder = fs::path(path).parent_path();
  return folder.empty() ? fs::path(".") : folder;
}

mode_t new_file_mode(const std::string& path) {
  struct stat st {};
  if (::stat(path.c_str(), &st) == 0 && S_ISREG(st.st_mode)) return st.st_mode & 07777;
  // umask can only be read by setting it; the window is two system calls long.
  const mode_t mask = ::umask(0);
  ::umask(mask);
  return 0666 & ~mask;
}

}  // namespace

OutputTarget resolve_output(const std::string& path) {
  if (path == "-") return {OutputTarget::Kind::standard_output, path};
  // stat follows every link, also the kernel's own (/dev/stdout ->
  // /proc/self/fd/1 -> "pipe:[N]", which is no path a program could follow).
  struct stat st {};
  if (::stat(path.c_str(), &st) == 0) {
    if (S_ISDIR(st.st_mode)) throw Error(path + ": is a folder, not a file");
    if (!S_ISREG(st.st_mode)) return {OutputTarget::Kind::in_place, path};
    struct stat own {};
    if (::lstat(path.c_str(), &own) == 0 && S_ISREG(own.st_mode)) return {OutputTarget::Kind::regular, path};
    std::error_code ec;
    const fs::path real = fs::canonical(path, ec);
    return {OutputTarget::Kind::regular, ec ? path : real.string()};
  }
  if (errno == ELOOP) throw Error(path + ": too many levels of symbolic links");
  // No file, or a dangling link: a new file at the end of the chain of links
  // (relative targets from the link's folder), whose folder the callers check.
  fs::path p(path);
  for (int links = 0; links <= 40; ++links) {
    struct stat own {};
    if (::lstat(p.c_str(), &own) != 0 || !S_ISLNK(own.st_mode)) return {OutputTarget::Kind::regular, p.string()};
    std::error_code ec;
    const fs::path target = fs::read_symlink(p, ec);
    if (ec) return {OutputTarget::Kind::regular, p.string()};
    p = target.is_absolute() ? target : p.parent_path() / target;
  }
  throw Error(path + ": too many levels of symbolic links");
}

namespace {

// Runs write on os, then flushes and checks it; the messages name path.
void fill_stream(const std::string& path, std::ostream& os, const std::function<void(std::ostream&)>& write) {
  try {
    write(os);
  } catch (const Error&) {
    throw;
  } catch (const std::exception& e) {
    throw Error(path + ": write failed: " + e.what());
  }
  os.flush();
  if (!os) throw Error(path + ": write failed (" + errno_text(errno) + ")");
}

void write_in_place(const std::string& path, const std::string& file,
                    const std::function<void(std::ostream&)>& write, bool binary) {
  errno = 0;
  std::ofstream os(file, binary ? std::ios::out | std::ios::binary : std::ios::out);
  if (!os) throw Error(path + ": cannot open for writing (" + errno_text(errno) + ")");
  fill_stream(path, os, write);
  os.close();
  if (os.fail()) throw Error(path + ": write failed on close (" + errno_text(errno) + ")");
}

void write_replacing(const std::string& path, const std::string& file,
                     const std::function<void(std::ostream&)>& write, bool binary) {
  const fs::path target(file);
  if (target.filename().empty()) throw Error(path + ": not a file name");
  std::string temp = (folder_of(file) / ("." + target.filename().string() + ".tmp.XXXXXX")).string();
  const int fd = ::mkstemp(temp.data());
  if (fd < 0)
    throw Error(path + ": cannot create a file in '" + folder_of(file).string() + "' (" + errno_text(errno) + ")");

  // Owns the temporary file until the rename succeeds.
  struct TempGuard {
    const std::string& name;
    int fd;
    bool armed = true;
    ~TempGuard() {
      if (fd >= 0) ::close(fd);
      if (armed) ::unlink(name.c_str());
    }
  } guard{temp, fd};

  ::fchmod(fd, new_file_mode(file));  // mkstemp creates 0600; a failure here is harmless
  {
    std::ofstream os(temp, binary ? std::ios::out | std::ios::trunc | std::ios::binary
                                  : std::ios::out | std::ios::trunc);
    if (!os) throw Error(path + ": cannot open temporary file '" + temp + "' for writing");
    fill_stream(path, os, write);
    os.close();
    if (os.fail()) throw Error(path + ": write failed on close (" + errno_text(errno) + ")");
  }
  // fsync before rename, so that a crash never leaves a renamed but empty file.
  if (::fsync(fd) != 0) throw Error(path + ": cannot sync (" + errno_text(errno) + ")");
  ::close(guard.fd);
  guard.fd = -1;
  if (std::rename(temp.c_str(), file.c_str()) != 0)
    throw Error(path + ": cannot replace (" + errno_text(errno) + ")");
  guard.armed = false;
}

}  // namespace

void write_file_atomically(const std::string& path, const std::function<void(std::ostream&)>& write,
                           bool binary) {
  if (fs::path(path).filename().empty()) throw Error(path + ": not a file name");
  const OutputTarget target = resolve_output(path);
  switch (target.kind) {
    case OutputTarget::Kind::standard_output:
      fill_stream("standard output", std::cout, write);
      return;
    case OutputTarget::Kind::in_place: write_in_place(path, target.path, write, binary); return;
    case OutputTarget::Kind::regular: write_replacing(path, target.path, write, binary); return;
  }
}

void check_writable(const std::string& path) {
  if (path == "-") return;
  if (fs::path(path).filename().empty()) throw Error(path + ": not a file name");
  const OutputTarget target = resolve_output(path);
  if (target.kind == OutputTarget::Kind::in_place) {
    if (::access(target.path.c_str(), W_OK) != 0) throw Error(path + ": not writable (" + errno_text(errno) + ")");
    return;
  }
  std::error_code ec;
  const fs::path folder = folder_of(target.path);
  if (!fs::exists(folder, ec)) throw Error(path + ": folder '" + folder.string() + "' does not exist");
  if (!fs::is_directory(folder, ec)) throw Error(path + ": '" + folder.string() + "' is not a folder");
  if (::access(folder.c_str(), W_OK | X_OK) != 0)
    throw Error(path + ": folder '" + folder.string() + "' is not writable (" + errno_text(errno) + ")");
  // access() says yes to root everywhere, and knows nothing of read-only mounts
  // or file systems that take no new files (/proc): create a file and remove it.
  std::string probe = (folder / ("." + fs::path(target.path).filename().string() + ".check.XXXXXX")).string();
  const int fd = ::mkstemp(probe.data());
  if (fd < 0)
    throw Error(path + ": folder '" + folder.string() + "' is not writable (" + errno_text(errno) + ")");
  ::close(fd);
  ::unlink(probe.c_str());
}

void check_distinct(const std::string& output, const std::string& input) {
  if (output == "-") return;  // standard output is no file of ours, even beside a file named '-'
  std::error_code ec;
  bool same = fs::equivalent(output, input, ec);  // hard links, symbolic links; false if one is missing
  if (ec) {
    ec.clear();
    const fs::path a = fs::weakly_canonical(output, ec);
    std::error_code ec2;
    const fs::path b = fs::weakly_canonical(input, ec2);
    same = !ec && !ec2 && a == b;
  }
  if (same) throw Error(output + ": output would overwrite the input '" + input + "'");
}

std::string lowercase_ascii(std::string_view text) {
  std::string s(text);
  for (char& c : s)
    if (c >= 'A' && c <= 'Z') c = static_cast<char>(c - 'A' + 'a');
  return s;
}

std::string lowercase_extension(std::string_view path) {
  return lowercase_ascii(fs::path(path).extension().string());
}

}  // namespace mrf
