// Errors. The exit-code convention (docs/CONVENTIONS.md): 0 ok, 1 internal error, 2 bad input,
// 3 a regression check failed, 4 no completion.
#pragma once

#include <stdexcept>

namespace symgrasp {

/// 4: `bench complete` could not complete the cloud (the method failed on it; not an error of
/// the input's form).
enum class ExitCode : int { kOk = 0, kInternal = 1, kBadInput = 2, kRegression = 3, kNoCompletion = 4 };

/// Bad user input: a config, mesh, cloud or option that is wrong. The message names the file, key
/// or value and says what was expected. Maps to exit code 2.
class InputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace symgrasp
