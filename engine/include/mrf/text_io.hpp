// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// \file text_io.hpp
/// The reading of every whole-file input, plain-text matrix input, label
/// output and the writing of every output
/// (atomic for regular files, in place for others, "-" standard output), file
/// extensions as formats are matched against them, with no mesh
/// knowledge. Every function throws mrf::Error with a one-line message that
/// names the file (and line, for parse errors).

#include <cstddef>
#include <cstdint>
#include <functional>
#include <iosfwd>
#include <optional>
#include <span>
#include <string>
#include <string_view>

#include <Eigen/Core>

namespace mrf {

/// The whole content of a file: every input that is parsed in memory (meshes,
/// matrices, clique and clique-weight files, PGM pictures) is read by this.
/// One buffer of the file's size is filled by one read loop; anything else
/// open(2) reads to its end (a named pipe, which waits for its writer, a
/// character device such as /dev/stdin) is read until the end, growing the
/// buffer.
/// \throws mrf::Error "FILE: is a folder, not a file", "FILE: cannot open
///         (REASON)", "FILE: read error (REASON)", and as check_fits_in_memory
///         (mrf/memory_limit.hpp) for a file larger than the memory
std::string read_file(const std::string& path);

/// Reads a numeric matrix, one row per line.
///
/// Values on a line are separated by spaces, tabs or commas in any mix; runs of
/// blanks count as one separator, but a comma always separates two fields, so an
/// empty field ("1,,2", "1,2," or ",1") is an error. Blank lines and lines whose
/// first non-blank character is '#' are skipped; CRLF line ends and a UTF-8 byte
/// order mark are tolerated. Numbers are parsed independently of the locale.
///
/// \param path           text file
/// \param expected_rows  if set, the number of rows the file must have
/// \param row_noun       what one row stands for, used in the row-count message
///                       ("FILE: 100 rows, expected 3916 (one per vertex)")
/// \returns #R by d matrix, d >= 1 the number of values on every row
/// \throws mrf::Error "FILE: ..." for a missing or unreadable or empty file, a
///         file larger than the memory (mrf/memory_limit.hpp) or a wrong row
///         count, and "FILE:LINE: ..." for a non-numeric token, a NaN or
///         infinite or overflowing value, an empty field, or a row whose column
///         count differs from the first row's
Eigen::MatrixXd read_matrix_file(const std::string& path,
                                 std::optional<std::size_t> expected_rows = {},
                                 std::string_view row_noun = "site");

/// Parses text already in memory exactly as read_matrix_file parses a file
/// with that content; messages name `name` instead of a path.
Eigen::MatrixXd read_matrix_data(std::string_view text, const std::string& name,
                                 std::optional<std::size_t> expected_rows = {},
                                 std::string_view row_noun = "site");

/// Writes one integer label per line (readable by numpy.loadtxt), as
/// write_file_atomically writes.
/// \param path    output file, or "-" for standard output
/// \param labels  #S labels
/// \throws mrf::Error naming path if it cannot be written
void write_labels_file(const std::string& path, std::span<const std::uint8_t> labels);

/// Where the bytes of an output path go.
struct OutputTarget {
  enum class Kind {
    standard_output,  ///< the path "-"
    in_place,         ///< an existing file that is not a regular file (pipe, device, socket, ...)
    regular,          ///< a regular file, or no file yet: replaced or created atomically
  };
  Kind kind = Kind::regular;
  /// The file written: for a regular file behind symbolic links, or a dangling
  /// link, the end of the chain; otherwise path itself ("-" for standard output).
  std::string path;
};

/// Follows path through symbolic links to what an output written to it
/// replaces or writes into. The kind is what the path finally names (stat(2),
/// so that also the kernel's links such as /dev/stdout count as what they
/// lead to); a regular file behind links resolves to its canonical path. A
/// dangling link resolves to its missing target (relative targets taken from
/// the link's folder), which the write creates; a missing path is a regular
/// file to be created (check_writable names what is wrong with its folder).
/// \throws mrf::Error naming path when it names a folder, or after 40 links
///         (a loop)
OutputTarget resolve_output(const std::string& path);

/// Writes an output, so that a regular file is either complete or untouched,
/// and nothing that is not a regular file is ever replaced. After
/// resolve_output(path):
/// - regular: write() fills a temporary file in the folder of the target
///   (".NAME.tmp.XXXXXX"), which is flushed, checked, synced and renamed onto
///   the target: a symbolic link stays and its target gets the content. A new
///   file gets the permissions an ordinary new file would get (0666 minus
///   umask); a replaced file keeps its own.
/// - in_place (a pipe, a device, ...): opened and written as it is, with no
///   temporary file and no rename; a pipe waits for its reader.
/// - standard_output ("-"): written to std::cout and flushed.
/// In place and on standard output a failure can come after part of the bytes
/// went out: those cannot be taken back.
///
/// \param path    output file, or "-"
/// \param write   fills the stream; may throw
/// \param binary  open the stream in binary mode (only matters off POSIX)
/// 	hrows mrf::Error naming path when the temporary file cannot be created
///         (missing or read-only folder), the file cannot be opened, the stream
///         fails, or the rename fails, and as resolve_output. An mrf::Error
///         thrown by write is rethrown unchanged, any other exception becomes an
///         mrf::Error naming path. The temporary file is removed in every
///         failure case.
void write_file_atomically(const std::string& path,
                           const std::function<void(std::ostream&)>& write, bool binary);

/// Fails early, before any computation, when path cannot be written. "-" always
/// can. A file written in place (resolve_output) must be writable (access(2)).
/// For a regular or new file (the target, for a symbolic link): its folder
/// must exist, be a folder and be writable (a file cannot be created in it:
/// this also catches read-only mounts, and holds for root).
/// \throws mrf::Error naming path and the reason, and as resolve_output (a
///         folder, a loop of links)
void check_writable(const std::string& path);

/// Refuses to write output over input (same file after resolving "..", symbolic
/// links and hard links). The output "-" (standard output) is never an input.
/// \throws mrf::Error naming both paths when they are the same file
void check_distinct(const std::string& output, const std::string& input);

/// text with the ASCII letters A..Z in lower case, every other byte as is
/// (independent of the locale).
std::string lowercase_ascii(std::string_view text);

/// The extension of path's file name as std::filesystem::path::extension gives
/// it, with its dot ("" for none and for a name such as ".ply" that only
/// starts with one), by lowercase_ascii: ".ply" for "dir/Mesh.PLY". Every file
/// format chosen by extension is matched against this.
std::string lowercase_extension(std::string_view path);

}  // namespace mrf
