// SPDX-License-Identifier: GPL-3.0-or-later
// Tests of mrf/text_io.hpp: matrix files, label files, atomic writes.

#include <mrf/text_io.hpp>

#include <sys/stat.h>
#include <unistd.h>

#include <fcntl.h>
#include <sys/sysmacros.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include <mrf/error.hpp>

#include "fifo_reader.hpp"
#include "temp_dir.hpp"

namespace {

namespace fs = std::filesystem;

using mrf::test::error_of;
using mrf::test::TempDir;
using mrf::test::write_text;
std::string slurp(const std::string& path) { return mrf::test::read_text(path); }

TEST(TextIo, ReadsSpaceTabCommaSeparatedRowsWithComments) {
  TempDir dir;
  const std::string path = dir.write("a.txt",
                                     "# header comment\n"
                                     "1 2 3\n"
                                     "\n"
                                     "  4\t5,6  \r\n"
                                     "   # indented comment\n"
                                     "7.5 , -8e-1,+9\n"
                                     "1e3\t\t2   3");  // no final newline
  const Eigen::MatrixXd m = mrf::read_matrix_file(path);
  ASSERT_EQ(m.rows(), 4);
  ASSERT_EQ(m.cols(), 3);
  EXPECT_EQ(m(0, 0), 1);
  EXPECT_EQ(m(0, 2), 3);
  EXPECT_EQ(m(1, 0), 4);
  EXPECT_EQ(m(1, 1), 5);
  EXPECT_EQ(m(1, 2), 6);
  EXPECT_EQ(m(2, 0), 7.5);
  EXPECT_EQ(m(2, 1), -0.8);
  EXPECT_EQ(m(2, 2), 9);
  EXPECT_EQ(m(3, 0), 1000);
}

TEST(TextIo, ReadsOneColumnCrlfAndBom) {
  TempDir dir;
  const std::string path = dir.write("a.csv", "\xEF\xBB\xBF" "0.25\r\n-1\r\n3\r\n");
  const Eigen::MatrixXd m = mrf::read_matrix_file(path, 3);
  ASSERT_EQ(m.rows(), 3);
  ASSERT_EQ(m.cols(), 1);
  EXPECT_EQ(m(0, 0), 0.25);
  EXPECT_EQ(m(1, 0), -1);
  EXPECT_EQ(m(2, 0), 3);
}

TEST(TextIo, ValuesRoundTripExactly) {
  TempDir dir;
  const std::string path = dir.write("a.txt", "0.1 1.7976931348623157e308 4.9e-324 -0\n");
  const Eigen::MatrixXd m = mrf::read_matrix_file(path);
  EXPECT_EQ(m(0, 0), 0.1);
  EXPECT_EQ(m(0, 1), 1.7976931348623157e308);
  EXPECT_EQ(m(0, 2), 4.9e-324);
  EXPECT_EQ(m(0, 3), 0.0);
}

TEST(TextIo, UnderflowIsAcceptedAsZero) {
  TempDir dir;
  const Eigen::MatrixXd m = mrf::read_matrix_file(dir.write("a.txt", "1e-400\n"));
  EXPECT_EQ(m(0, 0), 0.0);
}

TEST(TextIo, MissingFile) {
  TempDir dir;
  const std::string path = dir.file("nope.txt");
  const std::string msg = error_of([&] { mrf::read_matrix_file(path); });
  EXPECT_NE(msg.find(path + ": cannot open"), std::string::npos) << msg;
}

TEST(TextIo, FolderInsteadOfFile) {
  TempDir dir;
  const std::string msg = error_of([&] { mrf::read_matrix_file(dir.path().string()); });
  EXPECT_NE(msg.find("is a folder"), std::string::npos) << msg;
}

TEST(TextIo, EmptyOrCommentOnlyFile) {
  TempDir dir;
  for (const char* content : {"", "\n\n", "# only\n#comments\n"}) {
    const std::string path = dir.write("e.txt", content);
    const std::string msg = error_of([&] { mrf::read_matrix_file(path); });
    EXPECT_NE(msg.find(path + ": no data rows"), std::string::npos) << msg;
  }
}

TEST(TextIo, NonNumericTokenNamesLineAndToken) {
  TempDir dir;
  const std::string path = dir.write("a.txt", "1 2\n3 4\n5 abc\n");
  const std::string msg = error_of([&] { mrf::read_matrix_file(path); });
  EXPECT_EQ(msg, path + ":3: not a number: 'abc'");
}

TEST(TextIo, TrailingGarbageInTokenIsRejected) {
  TempDir dir;
  for (const char* bad : {"1.5x", "0x10", "--1", "+", "1e5e5", "1;2"}) {
    const std::string path = dir.write("a.txt", std::string("0\n") + bad + "\n");
    const std::string msg = error_of([&] { mrf::read_matrix_file(path); });
    EXPECT_NE(msg.find(path + ":2: not a number: '" + bad + "'"), std::string::npos) << msg;
  }
}

TEST(TextIo, NanAndInfinityAreRejected) {
  TempDir dir;
  for (const char* bad : {"nan", "NaN", "inf", "-inf", "infinity"}) {
    const std::string path = dir.write("a.txt", std::string("1 2\n3 ") + bad + "\n");
    const std::string msg = error_of([&] { mrf::read_matrix_file(path); });
    EXPECT_NE(msg.find(path + ":2: NaN or infinite value: '" + bad + "'"), std::string::npos) << msg;
  }
}

TEST(TextIo, OverflowIsRejected) {
  TempDir dir;
  const std::string path = dir.write("a.txt", "1\n\n-1e400\n");
  const std::string msg = error_of([&] { mrf::read_matrix_file(path); });
  EXPECT_EQ(msg, path + ":3: value out of range: '-1e400'");
}

TEST(TextIo, RaggedRowNamesLine) {
  TempDir dir;
  const std::string path = dir.write("a.txt", "# c\n1 2 3\n4 5 6\n7 8\n");
  const std::string msg = error_of([&] { mrf::read_matrix_file(path); });
  EXPECT_NE(msg.find(path + ":4: line 4 has 2 columns, expected 3"), std::string::npos) << msg;
}

TEST(TextIo, EmptyCommaFieldsAreErrors) {
  TempDir dir;
  for (const char* bad : {"1,,2", "1,2,", ",1,2", "1, ,2", "1,\t"}) {
    const std::string path = dir.write("a.txt", std::string("5,6,7\n") + bad + "\n");
    const std::string msg = error_of([&] { mrf::read_matrix_file(path); });
    EXPECT_NE(msg.find(path + ":2: empty field"), std::string::npos) << bad << " -> " << msg;
  }
}

TEST(TextIo, WrongRowCountUsesNoun) {
  TempDir dir;
  const std::string path = dir.write("a.txt", "1\n2\n");
  const std::string msg = error_of([&] { mrf::read_matrix_file(path, 3916, "vertex"); });
  EXPECT_EQ(msg, path + ": 2 rows, expected 3916 (one per vertex)");
  const std::string generic = error_of([&] { mrf::read_matrix_file(path, 1); });
  EXPECT_EQ(generic, path + ": 2 rows, expected 1 (one per site)");
}

// A million rows parse to the values written (their speed: bench_read_speed).
TEST(TextIo, MillionRowsParse) {
  TempDir dir;
  const std::string path = dir.file("big.txt");
  {
    std::string text;
    text.reserve(1'000'000 * 30);
    for (int i = 0; i < 1'000'000; ++i)
      text += std::to_string(i * 0.001) + " " + std::to_string(-i) + " 1.5e-3\n";
    std::ofstream(path, std::ios::binary) << text;
  }
  const Eigen::MatrixXd m = mrf::read_matrix_file(path, 1'000'000);
  ASSERT_EQ(m.rows(), 1'000'000);
  ASSERT_EQ(m.cols(), 3);
  EXPECT_EQ(m(999'999, 1), -999'999);
  EXPECT_EQ(m(123'456, 0), 123.456);
  EXPECT_EQ(m(12, 2), 1.5e-3);
}

TEST(TextIo, LabelsFileIsOneIntegerPerLine) {
  TempDir dir;
  const std::string path = dir.file("labels.txt");
  const std::vector<std::uint8_t> labels{0, 3, 255, 1};
  mrf::write_labels_file(path, labels);
  EXPECT_EQ(slurp(path), "0\n3\n255\n1\n");
  const Eigen::MatrixXd back = mrf::read_matrix_file(path, 4);
  EXPECT_EQ(back(2, 0), 255);
  // Only the output file remains: the temporary was renamed.
  EXPECT_EQ(dir.entries(), std::vector<std::string>{"labels.txt"});
}

TEST(TextIo, AtomicWriteReplacesExistingFileAndKeepsItsMode) {
  TempDir dir;
  const std::string path = dir.write("out.txt", "old content\n");
  ::chmod(path.c_str(), 0640);
  mrf::write_file_atomically(path, [](std::ostream& os) { os << "new\n"; }, false);
  EXPECT_EQ(slurp(path), "new\n");
  struct stat st {};
  ASSERT_EQ(::stat(path.c_str(), &st), 0);
  EXPECT_EQ(st.st_mode & 0777, 0640u);
}

TEST(TextIo, AtomicWriteNewFileIsNotPrivate) {
  TempDir dir;
  const std::string path = dir.file("new.txt");
  const mode_t mask = ::umask(022);
  mrf::write_file_atomically(path, [](std::ostream& os) { os << "x"; }, true);
  ::umask(mask);
  struct stat st {};
  ASSERT_EQ(::stat(path.c_str(), &st), 0);
  EXPECT_EQ(st.st_mode & 0777, 0644u);  // not mkstemp's 0600
}

TEST(TextIo, AtomicWriteLeavesNothingWhenWriterThrows) {
  TempDir dir;
  const std::string path = dir.file("out.txt");
  const std::string msg = error_of([&] {
    mrf::write_file_atomically(
        path,
        [](std::ostream& os) {
          os << "partial";
          throw std::runtime_error("boom");
        },
        false);
  });
  EXPECT_EQ(msg, path + ": write failed: boom");
  EXPECT_TRUE(dir.entries().empty());
}

TEST(TextIo, AtomicWriteKeepsOldFileWhenWriterThrows) {
  TempDir dir;
  const std::string path = dir.write("out.txt", "old\n");
  EXPECT_THROW(mrf::write_file_atomically(
                   path, [](std::ostream&) { throw mrf::Error("writer says no"); }, false),
               mrf::Error);
  EXPECT_EQ(slurp(path), "old\n");
  EXPECT_EQ(dir.entries(), std::vector<std::string>{"out.txt"});
}

TEST(TextIo, AtomicWriteRethrowsMrfErrorUnchanged) {
  TempDir dir;
  const std::string msg = error_of([&] {
    mrf::write_file_atomically(
        dir.file("x"), [](std::ostream&) { throw mrf::Error("own message"); }, false);
  });
  EXPECT_EQ(msg, "own message");
}

TEST(TextIo, AtomicWriteIntoMissingFolderFails) {
  TempDir dir;
  const std::string path = dir.file("missing/out.txt");
  const std::string msg =
      error_of([&] { mrf::write_file_atomically(path, [](std::ostream& os) { os << 1; }, false); });
  EXPECT_EQ(msg.rfind(path + ": cannot create a file in", 0), 0u) << msg;
  EXPECT_TRUE(dir.entries().empty());
}

TEST(TextIo, AtomicWriteIntoReadOnlyFolderFails) {
  if (::geteuid() == 0) GTEST_SKIP() << "root ignores folder permissions";
  TempDir dir;
  fs::create_directory(dir.path() / "ro");
  fs::permissions(dir.path() / "ro", fs::perms::owner_read | fs::perms::owner_exec);
  const std::string path = dir.file("ro/out.txt");
  EXPECT_THROW(mrf::write_file_atomically(path, [](std::ostream& os) { os << 1; }, false), mrf::Error);
  const std::string msg = error_of([&] { mrf::check_writable(path); });
  EXPECT_NE(msg.find("is not writable"), std::string::npos) << msg;
  fs::permissions(dir.path() / "ro", fs::perms::owner_all);
  EXPECT_TRUE(fs::is_empty(dir.path() / "ro"));
}

TEST(TextIo, AtomicWriteOntoFolderFailsAndCleansUp) {
  TempDir dir;
  fs::create_directory(dir.path() / "sub");
  const std::string path = dir.file("sub");
  EXPECT_THROW(mrf::write_file_atomically(path, [](std::ostream& os) { os << 1; }, false), mrf::Error);
  EXPECT_EQ(dir.entries(), std::vector<std::string>{"sub"});
}

// Writes "new\n" to path through write_file_atomically.
void write_new(const std::string& path) {
  mrf::write_file_atomically(path, [](std::ostream& os) { os << "new\n"; }, false);
}

TEST(TextIo, SymlinkToRegularFileIsWrittenThroughAndKept) {
  TempDir dir;
  const std::string target = dir.write("target.txt", "old\n");
  fs::create_symlink("target.txt", dir.file("link.txt"));  // relative to the link's folder
  write_new(dir.file("link.txt"));
  EXPECT_TRUE(fs::is_symlink(dir.file("link.txt")));
  EXPECT_EQ(fs::read_symlink(dir.file("link.txt")), fs::path("target.txt"));
  EXPECT_EQ(slurp(target), "new\n");
  EXPECT_EQ(dir.count(), 2u);  // no temporary file left
}

TEST(TextIo, ChainOfSymlinksIsFollowedToItsEnd) {
  TempDir dir;
  fs::create_directory(dir.path() / "sub");
  const std::string target = dir.write("sub/target.txt", "old\n");
  fs::create_symlink(target, dir.file("sub/first"));
  fs::create_symlink("sub/first", dir.file("second"));
  write_new(dir.file("second"));
  EXPECT_TRUE(fs::is_symlink(dir.file("second")));
  EXPECT_TRUE(fs::is_symlink(dir.file("sub/first")));
  EXPECT_EQ(slurp(target), "new\n");
  EXPECT_EQ(mrf::resolve_output(dir.file("second")).path, target);
}

TEST(TextIo, DanglingSymlinkCreatesItsTarget) {
  TempDir dir;
  fs::create_directory(dir.path() / "sub");
  fs::create_symlink("sub/made.txt", dir.file("link.txt"));
  EXPECT_NO_THROW(mrf::check_writable(dir.file("link.txt")));
  write_new(dir.file("link.txt"));
  EXPECT_TRUE(fs::is_symlink(dir.file("link.txt")));
  EXPECT_EQ(slurp(dir.file("sub/made.txt")), "new\n");
  EXPECT_EQ(dir.count(), 2u);
  // A link into a folder that does not exist is refused, naming that folder.
  fs::create_symlink("nowhere/x.txt", dir.file("bad.txt"));
  const std::string msg = error_of([&] { mrf::check_writable(dir.file("bad.txt")); });
  EXPECT_CONTAINS(msg, dir.file("bad.txt") + ": folder '");
  EXPECT_CONTAINS(msg, "nowhere' does not exist");
}

TEST(TextIo, SymlinkLoopIsAnError) {
  TempDir dir;
  fs::create_symlink("b", dir.file("a"));
  fs::create_symlink("a", dir.file("b"));
  const std::string msg = error_of([&] { mrf::check_writable(dir.file("a")); });
  EXPECT_CONTAINS(msg, dir.file("a") + ": too many levels of symbolic links");
  EXPECT_THROW(write_new(dir.file("a")), mrf::Error);
  EXPECT_TRUE(fs::is_symlink(dir.file("a")));
  EXPECT_TRUE(fs::is_symlink(dir.file("b")));
}

TEST(TextIo, NamedPipeIsWrittenInPlace) {
  TempDir dir;
  const std::string fifo = dir.file("pipe");
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  EXPECT_NO_THROW(mrf::check_writable(fifo));
  EXPECT_EQ(mrf::resolve_output(fifo).kind, mrf::OutputTarget::Kind::in_place);
  mrf::test::FifoReader reader(fifo);
  std::string big(1 << 20, 'x');  // more than a pipe buffer: the reader must drain while we write
  mrf::write_file_atomically(fifo, [&](std::ostream& os) { os << big; }, true);
  EXPECT_EQ(reader.finish(), big);
  EXPECT_TRUE(fs::is_fifo(fifo));
  EXPECT_EQ(dir.count(), 1u);
  // Through a link too: the link and the pipe both stay.
  fs::create_symlink("pipe", dir.file("to-pipe"));
  mrf::test::FifoReader again(fifo);
  write_new(dir.file("to-pipe"));
  EXPECT_EQ(again.finish(), "new\n");
  EXPECT_TRUE(fs::is_symlink(dir.file("to-pipe")));
  EXPECT_TRUE(fs::is_fifo(fifo));
}

TEST(TextIo, ReadOnlySpecialFileIsRefused) {
  if (::geteuid() == 0) GTEST_SKIP() << "root may write any special file";
  TempDir dir;
  const std::string fifo = dir.file("pipe");
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0400), 0);
  const std::string msg = error_of([&] { mrf::check_writable(fifo); });
  EXPECT_CONTAINS(msg, fifo + ": not writable");
}

TEST(TextIo, CharacterDeviceIsWrittenInPlaceAndStaysADevice) {
  if (::geteuid() != 0) GTEST_SKIP() << "mknod of a character device needs root";
  TempDir dir;
  const std::string null = dir.file("null"), full = dir.file("full");
  if (::mknod(null.c_str(), S_IFCHR | 0666, makedev(1, 3)) != 0 ||
      ::mknod(full.c_str(), S_IFCHR | 0666, makedev(1, 7)) != 0)
    GTEST_SKIP() << "this file system takes no device nodes";
  EXPECT_NO_THROW(mrf::check_writable(null));
  write_new(null);
  EXPECT_TRUE(fs::is_character_file(null));
  // A device that refuses the bytes (a copy of /dev/full): an error naming it,
  // and the device node is still there.
  const std::string msg = error_of([&] {
    mrf::write_file_atomically(full, [](std::ostream& os) { os << std::string(1 << 16, 'x'); }, true);
  });
  EXPECT_CONTAINS(msg, full + ": write failed");
  EXPECT_TRUE(fs::is_character_file(full));
  EXPECT_EQ(dir.count(), 2u);
}

TEST(TextIo, DashIsStandardOutput) {
  EXPECT_NO_THROW(mrf::check_writable("-"));
  EXPECT_EQ(mrf::resolve_output("-").kind, mrf::OutputTarget::Kind::standard_output);
  // In a folder holding a file named '-': that file is neither written nor
  // taken for the output.
  TempDir dir;
  const fs::path cwd = fs::current_path();
  fs::current_path(dir.path());
  write_text("-", "file\n");
  testing::internal::CaptureStdout();
  const std::vector<std::uint8_t> labels{2, 0, 1};
  mrf::write_labels_file("-", labels);
  const std::string out = testing::internal::GetCapturedStdout();
  EXPECT_NO_THROW(mrf::check_distinct("-", "-"));
  fs::current_path(cwd);
  EXPECT_EQ(out, "2\n0\n1\n");
  EXPECT_EQ(slurp(dir.file("-")), "file\n");
  EXPECT_EQ(dir.count(), 1u);
}

TEST(TextIo, CheckWritable) {
  TempDir dir;
  EXPECT_NO_THROW(mrf::check_writable(dir.file("fine.txt")));
  const std::string missing = dir.file("no/such/out.txt");
  const std::string msg = error_of([&] { mrf::check_writable(missing); });
  EXPECT_NE(msg.find(missing + ": folder '"), std::string::npos) << msg;
  EXPECT_NE(msg.find("does not exist"), std::string::npos) << msg;
  EXPECT_THROW(mrf::check_writable(dir.path().string()), mrf::Error);  // a folder
  const std::string file = dir.write("f", "x");
  EXPECT_THROW(mrf::check_writable(file + "/out.txt"), mrf::Error);  // parent is a file
}

TEST(TextIo, CheckDistinct) {
  TempDir dir;
  const std::string input = dir.write("in.off", "x");
  EXPECT_NO_THROW(mrf::check_distinct(dir.file("out.ply"), input));
  EXPECT_THROW(mrf::check_distinct(input, input), mrf::Error);
  EXPECT_THROW(mrf::check_distinct((dir.path() / "." / "in.off").string(), input), mrf::Error);
  fs::create_directory(dir.path() / "sub");
  EXPECT_THROW(mrf::check_distinct((dir.path() / "sub" / ".." / "in.off").string(), input), mrf::Error);
  fs::create_hard_link(input, dir.file("hard.off"));
  EXPECT_THROW(mrf::check_distinct(dir.file("hard.off"), input), mrf::Error);
  fs::create_symlink(input, dir.file("soft.off"));
  EXPECT_THROW(mrf::check_distinct(dir.file("soft.off"), input), mrf::Error);
  const std::string msg = error_of([&] { mrf::check_distinct(input, input); });
  EXPECT_NE(msg.find("overwrite the input"), std::string::npos) << msg;
}

TEST(TextIo, LowercaseExtension) {
  EXPECT_EQ(mrf::lowercase_ascii("MeSh-\xC3\x89.PLY"), "mesh-\xC3\x89.ply");  // only ASCII letters change
  EXPECT_EQ(mrf::lowercase_extension("dir/Mesh.PLY"), ".ply");
  EXPECT_EQ(mrf::lowercase_extension("a.tar.GZ"), ".gz");
  EXPECT_EQ(mrf::lowercase_extension("dir.OFF/mesh"), "");
  EXPECT_EQ(mrf::lowercase_extension("dir/.ply"), "");  // a dot file has no extension
  EXPECT_EQ(mrf::lowercase_extension("mesh."), ".");
  EXPECT_EQ(mrf::lowercase_extension(""), "");
}

}  // namespace
