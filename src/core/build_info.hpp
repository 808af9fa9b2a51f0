// Build information (generated at build time by cmake/WriteBuildInfo.cmake).
#pragma once

#include <string>
#include <utility>
#include <vector>

namespace symgrasp {

struct BuildInfo {
  std::string version;   ///< symgrasp version (project version in CMakeLists.txt)
  std::string revision;  ///< short git revision, "-dirty" appended for local changes, or "unknown"
  std::vector<std::pair<std::string, std::string>> libraries;  ///< name, version found at build
};
const BuildInfo& build_info();

}  // namespace symgrasp
