// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// Reads everything written into a named pipe, on a thread, without ever
// hanging: the reader holds a write end of its own until finish(), so it sees
// the end of the data only once both that end and every other writer are
// closed (and at once if nobody else ever opened the pipe).

#include <fcntl.h>
#include <unistd.h>

#include <stdexcept>
#include <string>
#include <thread>

namespace mrf::test {

class FifoReader {
 public:
  explicit FifoReader(const std::string& fifo) {
    read_fd_ = ::open(fifo.c_str(), O_RDONLY | O_NONBLOCK);  // does not wait for a writer
    if (read_fd_ < 0) throw std::runtime_error(fifo + ": cannot open for reading");
    write_fd_ = ::open(fifo.c_str(), O_WRONLY);  // a reader exists, so this does not wait either
    if (write_fd_ < 0) throw std::runtime_error(fifo + ": cannot open for writing");
    ::fcntl(read_fd_, F_SETFL, ::fcntl(read_fd_, F_GETFL) & ~O_NONBLOCK);
    thread_ = std::thread([this] {
      char buf[65536];
      for (ssize_t n; (n = ::read(read_fd_, buf, sizeof buf)) > 0;) data_.append(buf, std::size_t(n));
    });
  }
  // Call after the writer is done: returns all it wrote.
  std::string finish() {
    if (write_fd_ >= 0) ::close(write_fd_), write_fd_ = -1;
    if (thread_.joinable()) thread_.join();
    return data_;
  }
  ~FifoReader() {
    finish();
    ::close(read_fd_);
  }
  FifoReader(const FifoReader&) = delete;
  FifoReader& operator=(const FifoReader&) = delete;

 private:
  int read_fd_ = -1, write_fd_ = -1;
  std::thread thread_;
  std::string data_;
};

}  // namespace mrf::test
