// symgrasp-import: the helper process that runs assimp on a mesh of a format without our own
// pre-check (io::import_mesh_isolated starts it). It limits itself first (address space, CPU
// time, no files written, no core dumps), imports with a file system confined to the mesh's
// folder, and writes the mesh to its standard output (io::encode_mesh). Exit 0 with the mesh;
// 2 with the refusal on stderr; 3 (kImporterOutOfMemory) when an allocation failed.
//
//   symgrasp-import --memory-bytes N --cpu-seconds S --max-file-bytes N [--test-fault F] -- FILE
#include <sys/resource.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <new>
#include <string>
#include <thread>
#include <vector>

#include "io/io.hpp"

namespace {

#if defined(__SANITIZE_ADDRESS__)
constexpr bool kAddressSanitizer = true;
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
constexpr bool kAddressSanitizer = true;
#else
constexpr bool kAddressSanitizer = false;
#endif
#else
constexpr bool kAddressSanitizer = false;
#endif

void limit(int resource, rlim_t value) {
  rlimit r{value, value};
  setrlimit(resource, &r);
}

/// Faults the tests provoke to prove each outcome of the isolation.
[[noreturn]] void test_fault(const std::string& fault) {
  if (fault == "crash") {
    volatile int* p = nullptr;
    *p = 1;
  }
  if (fault == "abort") std::abort();
  if (fault == "hang")
    for (;;) std::this_thread::sleep_for(std::chrono::seconds(1));
  if (fault == "spin")
    for (volatile unsigned long i = 0;; i = i + 1) {
    }
  if (fault == "allocate") {
    std::vector<char*> blocks;
    for (;;) {
      char* b = new char[1 << 24];
      std::memset(b, 1, 1 << 24);
      blocks.push_back(b);
    }
  }
  std::fprintf(stderr, "symgrasp-import: unknown test fault '%s'\n", fault.c_str());
  std::exit(64);
}

}  // namespace

int main(int argc, char** argv) {
  symgrasp::io::ImportLimits limits;
  std::string file, fault;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto value = [&]() -> std::string {
      if (i + 1 >= argc) {
        std::fprintf(stderr, "symgrasp-import: %s needs a value\n", a.c_str());
        std::exit(64);
      }
      return argv[++i];
    };
    if (a == "--memory-bytes") limits.memory_bytes = std::strtoull(value().c_str(), nullptr, 10);
    else if (a == "--cpu-seconds") limits.cpu_seconds = std::strtod(value().c_str(), nullptr);
    else if (a == "--max-file-bytes") limits.max_file_bytes = std::strtoull(value().c_str(), nullptr, 10);
    else if (a == "--test-fault") fault = value();
    else if (a == "--" && i + 1 < argc) file = argv[++i];
    else {
      std::fprintf(stderr, "usage: symgrasp-import --memory-bytes N --cpu-seconds S --max-file-bytes N -- FILE\n");
      return 64;
    }
  }
  if (file.empty()) {
    std::fprintf(stderr, "symgrasp-import: no file given\n");
    return 64;
  }
  // ASan reserves terabytes of address space: the memory limit is left to the wall clock there.
  if (!kAddressSanitizer) limit(RLIMIT_AS, rlim_t(limits.memory_bytes));
  // SIGXCPU at the soft limit, SIGKILL a second later should it be caught.
  {
    const rlim_t cpu = rlim_t(std::max(1.0, limits.cpu_seconds));
    rlimit r{cpu, cpu + 1};
    setrlimit(RLIMIT_CPU, &r);
  }
  limit(RLIMIT_FSIZE, 0);  // it writes no file (its answer goes to a pipe)
  limit(RLIMIT_CORE, 0);
  try {
    if (!fault.empty()) test_fault(fault);
    const std::string answer = symgrasp::io::encode_mesh(symgrasp::io::import_mesh_confined(file, limits));
    std::size_t written = 0;
    while (written < answer.size()) {
      const ssize_t n = ::write(1, answer.data() + written, answer.size() - written);
      if (n <= 0) return 5;
      written += std::size_t(n);
    }
    return 0;
  } catch (const std::bad_alloc&) {
    return symgrasp::io::kImporterOutOfMemory;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "%s\n", e.what());
    return 2;
  }
}
