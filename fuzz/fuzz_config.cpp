// libFuzzer target: strict YAML configs (io::ConfigSection). Any text must end in a ConfigSection
// or an InputError naming the source; every reader on every key must return a value or throw
// InputError, never anything else (an escaping exception aborts and libFuzzer reports it).
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>

#include "io/io.hpp"

namespace {

using symgrasp::InputError;
using symgrasp::io::ConfigSection;

template <typename F>
void attempt(F&& read) {
  try {
    read();
  } catch (const InputError& e) {
    if (std::string(e.what()).find("fuzz.yaml") == std::string::npos) std::abort();  // errors name the source
  }
}

// Reads every key of `s` with every reader, and descends into mappings and lists.
void exercise(const ConfigSection& s, int depth) {
  if (depth > 64) return;
  (void)s.location();
  for (const std::string& key : s.keys()) {
    (void)s.has(key);
    (void)s.location(key);
    attempt([&] { (void)s.number(key, 0.0, "fuzz", -1e6, 1e6); });
    attempt([&] { (void)s.integer(key, 0, "fuzz", -1000, 1000); });
    attempt([&] { (void)s.boolean(key, false, "fuzz"); });
    attempt([&] { (void)s.string(key, "", "fuzz", {"a", "b"}); });
    attempt([&] { (void)s.required_string(key, "fuzz"); });
    attempt([&] { (void)s.numbers(key, {}, "fuzz"); });
    attempt([&] { (void)s.points2(key, "fuzz", 2); });
    attempt([&] { (void)s.strings(key, {}, "fuzz"); });
    attempt([&] { (void)s.file_path(key, "", "fuzz"); });
    attempt([&] { exercise(s.section(key, "fuzz"), depth + 1); });
    attempt([&] {
      for (const ConfigSection& item : s.list(key, "fuzz")) {
        (void)item.scalar();
        exercise(item, depth + 1);
      }
    });
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    const ConfigSection root = ConfigSection::load_string(text, "fuzz.yaml");
    exercise(root, 0);
    attempt([&] { root.check_no_unknown_keys(); });
    (void)root.documented_keys();
  } catch (const InputError& e) {
    if (std::string(e.what()).find("fuzz.yaml") == std::string::npos) std::abort();
  }
  return 0;
}
