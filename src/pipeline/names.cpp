// The registry of completion methods and the names of every enum of the pipeline.
#include <array>

#include "pipeline/pipeline.hpp"

namespace symgrasp::pipeline {
namespace {

template <typename E, std::size_t N>
bool parse(const std::array<const char*, N>& names, const std::string& name, E* value) {
  for (std::size_t i = 0; i < N; ++i)
    if (name == names[i]) {
      *value = E(i);
      return true;
    }
  return false;
}

template <typename E, std::size_t N>
std::string name_of(const std::array<const char*, N>& names, E value) {
  const std::size_t i = std::size_t(value);
  if (i >= N) throw std::logic_error("pipeline: enum value out of range");
  return names[i];
}

constexpr std::array<const char*, std::size_t(Method::kCount)> kMethodNames{
    "superquadric", "superquadric+symmetry", "extrusion", "visible-only"};
constexpr std::array<const char*, std::size_t(Kind::kCount)> kKindNames{
    "none", "superquadric", "superquadric+mirror", "rotational", "linear", "visible"};
constexpr std::array<const char*, std::size_t(Status::kCount)> kStatusNames{"ok", "suspect", "failed"};
constexpr std::array<const char*, std::size_t(ExtrusionMesh::kCount)> kMeshNames{"lathe", "poisson", "none"};

}  // namespace

std::string MethodToString(Method method) { return name_of(kMethodNames, method); }
bool StringToMethod(const std::string& name, Method* method) { return parse(kMethodNames, name, method); }
std::string KindToString(Kind kind) { return name_of(kKindNames, kind); }
bool StringToKind(const std::string& name, Kind* kind) { return parse(kKindNames, name, kind); }
std::string StatusToString(Status status) { return name_of(kStatusNames, status); }
bool StringToStatus(const std::string& name, Status* status) { return parse(kStatusNames, name, status); }
std::string ExtrusionMeshToString(ExtrusionMesh mesh) { return name_of(kMeshNames, mesh); }
bool StringToExtrusionMesh(const std::string& name, ExtrusionMesh* mesh) { return parse(kMeshNames, name, mesh); }

const std::vector<MethodInfo>& methods() {
  static const std::vector<MethodInfo> registry = {
      {Method::kSuperquadric, "superquadric", "a superquadric fitted to the observed cloud (paper §III-A, eq. 2)"},
      {Method::kSuperquadricSymmetry, "superquadric+symmetry",
       "symmetry mirroring (Bohg et al. 2011), then the superquadric fit (paper §III-A)"},
      {Method::kExtrusion, "extrusion", "rotational or linear extrusion, whichever explains the normals (paper §III-B)"},
      {Method::kVisibleOnly, "visible-only", "the observed points alone (the reference every completion must beat)"},
  };
  return registry;
}

std::string method_names() {
  std::string names;
  for (const auto& m : methods()) names += (names.empty() ? "" : ", ") + m.name;
  return names;
}

}  // namespace symgrasp::pipeline
