// The verbs library (libsymgrasp_bench_verbs.so): every verb of `bench` and, through them, the
// pipeline's libraries (PCL, CGAL, OpenCV, assimp, Embree, MuJoCo, OSMesa: about 180 shared
// objects). The `bench` executable loads it only once a verb runs, so that `bench --version` and
// `bench VERB --help` do not pay the dynamic loader's 0.2-0.3 s for them.
#include <cstddef>
#include <cstring>

#include <spdlog/spdlog.h>

#include "app/app.hpp"

namespace symgrasp::app {

int run_bench_command(const BenchCommand& c) {
  switch (c.verb) {
    case BenchCommand::Verb::kRun: return run_command(c.run);
    case BenchCommand::Verb::kComplete: return complete_command(c.complete);
    case BenchCommand::Verb::kGrasp: return grasp_command(c.grasp);
    case BenchCommand::Verb::kMerge: return merge_command(c.merge);
    case BenchCommand::Verb::kList: return list_command(c.list_what, c.list_meshes);
    case BenchCommand::Verb::kCheck: return check_command(c.check_baseline, c.check_results, c.check_update, c.check_reason);
  }
  return int(ExitCode::kInternal);
}

}  // namespace symgrasp::app

/// The entry point `bench` looks up: `command` a symgrasp::app::BenchCommand of `size` bytes built
/// at `revision`; a library from another build (another layout) is refused with exit 1.
extern "C" __attribute__((visibility("default"))) int symgrasp_bench_verb(const void* command, std::size_t size,
                                                                          const char* revision) {
  using namespace symgrasp;
  if (size != sizeof(app::BenchCommand) || std::strcmp(revision, build_info().revision.c_str()) != 0) {
    spdlog::error("libsymgrasp_bench_verbs.so (revision {}) is not from the build of this bench (revision {}): "
                  "rebuild (scripts/build)", build_info().revision, revision);
    return int(ExitCode::kInternal);
  }
  return app::run_bench_command(*static_cast<const app::BenchCommand*>(command));
}
