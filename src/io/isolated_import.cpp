// Meshes in the formats without our own pre-check (glTF, Collada, DirectX, ...) are imported by a
// helper process (symgrasp-import) under memory, CPU-time and wall-clock limits, and inside it
// assimp sees only a file system confined to the mesh's own folder. Debian's assimp 5.2.5 crashes,
// aborts, hangs or allocates without bound on malformed files of several of these formats: in the
// helper each becomes a refusal naming the file; `bench` itself never runs their readers.
#include <fcntl.h>
#include <fmt/format.h>
#include <poll.h>
#include <signal.h>
#include <spawn.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstring>

#include "io/io.hpp"

extern char** environ;  // NOLINT: POSIX

namespace symgrasp::io {
namespace {

constexpr char kMagic[] = "symgrasp-mesh 1\n";

std::string errno_text(int e) { return std::strerror(e); }

std::string signal_text(int sig) {
  const char* name = ::strsignal(sig);
  return fmt::format("signal {}{}", sig, name ? std::string(", ") + name : "");
}

// Where the helper is: $SYMGRASP_IMPORTER, beside the running executable, or where the build put it.
fs::path helper_path() {
  if (const char* env = std::getenv("SYMGRASP_IMPORTER"); env && *env) return env;
  std::error_code ec;
  const fs::path self = fs::read_symlink("/proc/self/exe", ec);
  if (!ec) {
    const fs::path beside = self.parent_path() / "symgrasp-import";
    if (fs::is_regular_file(beside, ec)) return beside;
  }
#ifdef SYMGRASP_IMPORTER_BUILD_PATH
  return SYMGRASP_IMPORTER_BUILD_PATH;
#else
  return "symgrasp-import";
#endif
}

std::uintmax_t env_bytes(const char* name, std::uintmax_t fallback) {
  const char* v = std::getenv(name);
  if (!v || !*v) return fallback;
  char* end = nullptr;
  errno = 0;
  const unsigned long long x = std::strtoull(v, &end, 10);
  if (errno || end == v || *end || x == 0)
    throw InputError(fmt::format("${}: '{}' is not a positive whole number of bytes", name, v));
  return x;
}

double env_seconds(const char* name, double fallback) {
  const char* v = std::getenv(name);
  if (!v || !*v) return fallback;
  char* end = nullptr;
  const double x = std::strtod(v, &end);
  if (end == v || *end || !(x > 0) || !(x <= 86400))
    throw InputError(fmt::format("${}: '{}' is not a time in seconds (0 to 86400)", name, v));
  return x;
}

}  // namespace

const ImportLimits& import_limits() {
  static const ImportLimits limits = [] {
    ImportLimits l;
    l.max_file_bytes = env_bytes("SYMGRASP_MAX_FILE_BYTES", l.max_file_bytes);
    l.memory_bytes = env_bytes("SYMGRASP_IMPORT_MEMORY_BYTES", l.memory_bytes);
    l.cpu_seconds = l.wall_seconds = env_seconds("SYMGRASP_IMPORT_SECONDS", l.wall_seconds);
    return l;
  }();
  return limits;
}

std::string encode_mesh(const Mesh& mesh) {
  std::string out(kMagic);
  const std::uint64_t nv = mesh.vertices.size(), nf = mesh.faces.size();
  out.append(reinterpret_cast<const char*>(&nv), sizeof nv);
  out.append(reinterpret_cast<const char*>(&nf), sizeof nf);
  for (const Vec3& v : mesh.vertices) out.append(reinterpret_cast<const char*>(v.data()), 3 * sizeof(double));
  for (const auto& f : mesh.faces) {
    const std::int32_t idx[3] = {f[0], f[1], f[2]};
    out.append(reinterpret_cast<const char*>(idx), sizeof idx);
  }
  return out;
}

Mesh decode_mesh(const std::string& bytes, const std::string& source) {
  const std::size_t header = sizeof(kMagic) - 1;
  auto bad = [&](const std::string& what) { return InputError(source + ": the importer's answer is malformed (" + what + ")"); };
  if (bytes.size() < header + 16 || bytes.compare(0, header, kMagic) != 0) throw bad("no header");
  std::uint64_t nv = 0, nf = 0;
  std::memcpy(&nv, bytes.data() + header, sizeof nv);
  std::memcpy(&nf, bytes.data() + header + 8, sizeof nf);
  const std::size_t body = bytes.size() - header - 16;
  if (nv > body / 24 || nf > body / 12 || nv * 24 + nf * 12 != body) throw bad("sizes do not match the bytes");
  Mesh mesh;
  mesh.vertices.resize(nv);
  mesh.faces.resize(nf);
  const char* p = bytes.data() + header + 16;
  for (auto& v : mesh.vertices) std::memcpy(v.data(), p, 24), p += 24;
  for (auto& f : mesh.faces) {
    std::int32_t idx[3];
    std::memcpy(idx, p, 12);
    p += 12;
    for (int k = 0; k < 3; ++k) {
      if (idx[k] < 0 || std::uint64_t(idx[k]) >= nv) throw bad("a face index out of range");
      f[k] = idx[k];
    }
  }
  return mesh;
}

namespace {

/// The helper's command line: the program, its limits (and test fault), then `--` and the mesh.
std::vector<std::string> helper_arguments(const std::string& helper, const ImportLimits& limits, const std::string& file) {
  std::vector<std::string> args{helper,
                                "--memory-bytes", std::to_string(limits.memory_bytes),
                                "--cpu-seconds", std::to_string(limits.cpu_seconds),
                                "--max-file-bytes", std::to_string(limits.max_file_bytes)};
  if (!limits.test_fault.empty()) {
    args.push_back("--test-fault");
    args.push_back(limits.test_fault);
  }
  args.push_back("--");
  args.push_back(file);
  return args;
}

/// The environment as it is, except that a sanitizer build's helper dies of its signals like a
/// release build's (ASan would catch SIGSEGV and exit 1) and skips the leak check of a crash.
std::vector<std::string> helper_environment() {
  std::vector<std::string> env_strings;
  std::string asan = "ASAN_OPTIONS=handle_segv=0:handle_sigbus=0:handle_abort=0:detect_leaks=0";
  for (char** e = environ; e && *e; ++e) {
    if (std::strncmp(*e, "ASAN_OPTIONS=", 13) == 0) asan = std::string(*e) + ":handle_segv=0:handle_sigbus=0:handle_abort=0:detect_leaks=0";
    else env_strings.emplace_back(*e);
  }
  env_strings.push_back(asan);
  return env_strings;
}

/// Null-terminated pointers to `strings`, as posix_spawn takes argv and envp.
std::vector<char*> c_strings(std::vector<std::string>& strings) {
  std::vector<char*> out;
  for (auto& s : strings) out.push_back(s.data());
  out.push_back(nullptr);
  return out;
}

/// The read (0) and write (1) ends of the pipes for the helper's standard output and error.
struct HelperPipes {
  int out[2], err[2];
};

/// Opens both pipes (close-on-exec), closing the first if the second fails.
HelperPipes open_pipes() {
  HelperPipes p;
  if (::pipe2(p.out, O_CLOEXEC) != 0) throw std::runtime_error("cannot create a pipe: " + errno_text(errno));
  if (::pipe2(p.err, O_CLOEXEC) != 0) {
    const int e = errno;
    ::close(p.out[0]), ::close(p.out[1]);
    throw std::runtime_error("cannot create a pipe: " + errno_text(e));
  }
  return p;
}

/// Starts the helper with standard input from /dev/null and its output and errors into the
/// pipes, whose write ends are closed here.
pid_t spawn_helper(const std::string& helper, std::vector<std::string> args, std::vector<std::string> env,
                   const HelperPipes& pipes) {
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, 0, "/dev/null", O_RDONLY, 0);
  posix_spawn_file_actions_adddup2(&actions, pipes.out[1], 1);
  posix_spawn_file_actions_adddup2(&actions, pipes.err[1], 2);
  std::vector<char*> argv = c_strings(args), envp = c_strings(env);
  pid_t pid = -1;
  const int spawned = ::posix_spawn(&pid, helper.c_str(), &actions, nullptr, argv.data(), envp.data());
  posix_spawn_file_actions_destroy(&actions);
  ::close(pipes.out[1]);
  ::close(pipes.err[1]);
  if (spawned != 0) {
    ::close(pipes.out[0]), ::close(pipes.err[0]);
    throw std::runtime_error("cannot start the mesh importer " + helper + ": " + errno_text(spawned));
  }
  return pid;
}

/// What the helper wrote, and why reading stopped early if it did.
struct HelperOutput {
  std::string out, err;
  bool timed_out = false, too_large = false;
};

/// Reads both pipes until they close, the answer grows past `max_answer` (errors past 64 KiB are
/// dropped), or `wall_seconds` run out. Closed pipes get fd -1; the rest stay open.
HelperOutput read_helper_output(pollfd (&fds)[2], double wall_seconds, std::size_t max_answer) {
  HelperOutput o;
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(wall_seconds);
  int open_fds = 2;
  char buffer[1 << 16];
  while (open_fds > 0) {
    const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(deadline - std::chrono::steady_clock::now()).count();
    if (left <= 0) {
      o.timed_out = true;
      break;
    }
    const int ready = ::poll(fds, 2, int(std::min<long long>(left, 1000)));
    if (ready < 0 && errno == EINTR) continue;
    if (ready < 0) break;
    for (int k = 0; k < 2; ++k) {
      if (fds[k].fd < 0 || !(fds[k].revents & (POLLIN | POLLHUP | POLLERR))) continue;
      const ssize_t n = ::read(fds[k].fd, buffer, sizeof buffer);
      if (n > 0) {
        std::string& sink = k == 0 ? o.out : o.err;
        if (sink.size() + std::size_t(n) > (k == 0 ? max_answer : std::size_t(1) << 16)) {
          if (k == 0) o.too_large = true;
        } else {
          sink.append(buffer, std::size_t(n));
        }
      } else if (n == 0 || (errno != EINTR && errno != EAGAIN)) {
        ::close(fds[k].fd);
        fds[k].fd = -1;
        --open_fds;
      }
    }
    if (o.too_large) break;
  }
  return o;
}

/// Ends the helper: killed when it was cut off, its pipes closed, its exit status collected.
int finish_helper(pid_t pid, pollfd (&fds)[2], bool kill) {
  if (kill) ::kill(pid, SIGKILL);
  for (auto& f : fds)
    if (f.fd >= 0) ::close(f.fd);
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  return status;
}

/// The helper's error output without its trailing newlines and spaces.
std::string trimmed(std::string m) {
  while (!m.empty() && (m.back() == '\n' || m.back() == ' ')) m.pop_back();
  return m;
}

/// Throws the refusal (InputError naming the file) or failure that the helper's end means:
/// cut off, a signal (CPU limit, kill, crash), out of memory, not runnable, its own refusal, a
/// failure; returns for a clean exit.
void check_helper_end(int status, const HelperOutput& o, const std::string& name, const std::string& helper,
                      const ImportLimits& limits, std::size_t max_answer) {
  if (o.timed_out) throw InputError(fmt::format("{}: the importer timed out after {:g} s", name, limits.wall_seconds));
  if (o.too_large) throw InputError(fmt::format("{}: the importer's answer exceeded {} bytes", name, max_answer));
  if (WIFSIGNALED(status)) {
    const int sig = WTERMSIG(status);
    if (sig == SIGXCPU)
      throw InputError(fmt::format("{}: the importer exceeded its CPU time ({:g} s, {})", name, limits.cpu_seconds, signal_text(sig)));
    if (sig == SIGKILL)
      throw InputError(fmt::format("{}: the importer was killed ({}: its CPU-time limit of {:g} s, or the system's "
                                   "out-of-memory killer)", name, signal_text(sig), limits.cpu_seconds));
    throw InputError(fmt::format("{}: the importer crashed ({})", name, signal_text(sig)));
  }
  const int code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  if (code == kImporterOutOfMemory)
    throw InputError(fmt::format("{}: the importer exceeded {:.3g} GB of memory", name, double(limits.memory_bytes) / 1e9));
  const std::string message = trimmed(o.err);
  if (code == 127) throw std::runtime_error("cannot run the mesh importer " + helper + ": " + message);
  if (code == 2 && !message.empty()) throw InputError(message);  // the helper's refusal names the file
  if (code != 0) {
    const std::string first = message.substr(0, message.find('\n'));
    throw InputError(fmt::format("{}: the importer failed (exit {}){}", name, code, first.empty() ? "" : ": " + first));
  }
}

}  // namespace

Mesh import_mesh_isolated(const fs::path& path, const ImportLimits& limits) {
  const std::string name = path.string();
  const std::string helper = helper_path().string();
  const HelperPipes pipes = open_pipes();
  const pid_t pid = spawn_helper(helper, helper_arguments(helper, limits, name), helper_environment(), pipes);
  const std::size_t max_answer = std::size_t(limits.memory_bytes);
  pollfd fds[2] = {{pipes.out[0], POLLIN, 0}, {pipes.err[0], POLLIN, 0}};
  const HelperOutput o = read_helper_output(fds, limits.wall_seconds, max_answer);
  const int status = finish_helper(pid, fds, o.timed_out || o.too_large);
  check_helper_end(status, o, name, helper, limits, max_answer);
  return decode_mesh(o.out, name);
}

}  // namespace symgrasp::io
