// Atomic file writes: temporary name in the same folder, then rename (atomic on POSIX). Every
// failure names the file with the system's reason and leaves no temporary behind.
#include <fcntl.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstring>
#include <filesystem>

#include "core/core.hpp"

namespace symgrasp {
namespace {

namespace fs = std::filesystem;

std::atomic<unsigned long> g_temporaries{0};

[[noreturn]] void write_failed(const std::string& path, int error) {
  throw InputError("cannot write " + path + ": " + std::strerror(error));
}

/// Writes all of `content` to `fd`; the errno of the first failure (0 when all went out).
int write_all(int fd, const std::string& content) {
  std::size_t done = 0;
  while (done < content.size()) {
    const ssize_t n = ::write(fd, content.data() + done, content.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) return n < 0 ? errno : ENOSPC;  // a write of 0 bytes: nothing more fits
    done += std::size_t(n);
  }
  return 0;
}

}  // namespace

std::string temporary_suffix() { return ".tmp" + std::to_string(::getpid()); }

bool is_temporary_file(const std::string& name) {
  const auto at = name.rfind(".tmp");
  if (at == std::string::npos || at + 4 >= name.size()) return false;
  for (std::size_t i = at + 4; i < name.size(); ++i)
    if (!(std::isdigit(static_cast<unsigned char>(name[i])) || name[i] == '.')) return false;
  return true;
}

void write_file_atomic(const std::string& path, const std::string& content) {
  const fs::path target(path);
  std::error_code ec;
  if (target.has_parent_path()) fs::create_directories(target.parent_path(), ec);
  // The pid and a counter keep concurrent writers (shards, parallel trials) from sharing a temporary.
  const std::string tmp = path + temporary_suffix() + "." + std::to_string(g_temporaries++);
  const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) write_failed(path, errno);
  int error = write_all(fd, content);
  if (::close(fd) != 0 && !error) error = errno;
  if (!error && ::rename(tmp.c_str(), path.c_str()) != 0) error = errno;
  if (error) {
    ::unlink(tmp.c_str());
    write_failed(path, error);
  }
}

void append_file(const std::string& path, const std::string& content) {
  const int fd = ::open(path.c_str(), O_WRONLY | O_CREAT | O_APPEND | O_CLOEXEC, 0644);
  if (fd < 0) write_failed(path, errno);
  int error = write_all(fd, content);
  if (!error && ::fdatasync(fd) != 0) error = errno;
  if (::close(fd) != 0 && !error) error = errno;
  if (error) write_failed(path, error);
}

}  // namespace symgrasp
