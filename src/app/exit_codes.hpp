// Internal: the exit-code convention of every verb (docs/CONVENTIONS.md §9) in one place.
#pragma once

#include <spdlog/spdlog.h>

#include <functional>

#include "core/core.hpp"

namespace symgrasp::app {

/// Runs a verb: its own return value, 2 on InputError (bad input), 1 on any other exception.
inline int run_verb(const std::function<int()>& verb) {
  try {
    return verb();
  } catch (const InputError& e) {
    spdlog::error("{}", e.what());
    return int(ExitCode::kBadInput);
  } catch (const std::exception& e) {
    spdlog::error("internal error: {}", e.what());
    return int(ExitCode::kInternal);
  }
}

}  // namespace symgrasp::app
