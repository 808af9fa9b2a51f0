// Atomic file writes: temporary name in the same folder, then rename (atomic on POSIX).
#include <filesystem>
#include <fstream>

#include <unistd.h>

#include "core/core.hpp"

namespace symgrasp {

void write_file_atomic(const std::string& path, const std::string& content) {
  namespace fs = std::filesystem;
  const fs::path target(path);
  std::error_code ec;
  if (target.has_parent_path()) fs::create_directories(target.parent_path(), ec);
  // The pid keeps concurrent writers (shards, parallel trials) from sharing a temporary.
  const fs::path tmp = target.string() + ".tmp" + std::to_string(::getpid());
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    out.write(content.data(), std::streamsize(content.size()));
    out.flush();
    if (!out) throw std::runtime_error("cannot write " + tmp.string());
  }
  fs::rename(tmp, target, ec);
  if (ec) {
    fs::remove(tmp, ec);
    throw std::runtime_error("cannot rename a temporary file to " + path);
  }
}

}  // namespace symgrasp
