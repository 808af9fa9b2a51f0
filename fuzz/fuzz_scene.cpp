// libFuzzer target: untrusted glTF / GLB / Collada bytes -> io::check_scene_file, the pre-check
// before the isolated importer (in process, where libFuzzer sees its coverage; the isolation
// itself is tested apart, tests/io/test_isolation.cpp).
//
// The first byte picks the format ('g' .gltf, 'b' .glb, 'd' .dae; other bytes by value), the rest
// is the file. External buffers resolve against an empty folder (so they are refused or missing).
// Property checked: the pre-check returns or throws an InputError; nothing else escapes.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <string>

#include "io/io.hpp"

namespace {

const char* extension(std::uint8_t b) {
  switch (b) {
    case 'g': return ".gltf";
    case 'b': return ".glb";
    case 'd': return ".dae";
    default: break;
  }
  static const char* all[] = {".gltf", ".glb", ".dae"};
  return all[b % 3];
}

const std::filesystem::path& empty_folder() {
  static const std::filesystem::path folder = [] {
    const auto p = std::filesystem::temp_directory_path() / "symgrasp_fuzz_scene_empty";
    std::filesystem::create_directories(p);
    return p;
  }();
  return folder;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < 1) return 0;
  const std::string bytes(reinterpret_cast<const char*>(data + 1), size - 1);
  try {
    symgrasp::io::check_scene_file(bytes, extension(data[0]), "fuzz", empty_folder(), 1 << 20);
  } catch (const symgrasp::InputError&) {
  }
  return 0;
}
