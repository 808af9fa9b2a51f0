// Resolving a config's `objects` list against the datasets.
#include <cstdlib>
#include <fmt/format.h>

#include "app/app.hpp"

namespace symgrasp::app {
namespace {

std::vector<io::ObjectSpec> dataset_objects(const std::string& name, const io::DatasetPaths& paths) {
  if (name == "household") return io::load_household_dataset(paths.household_manifest);
  if (name == "ycb") return io::load_ycb_dataset(paths.ycb_folder);
  throw InputError("unknown dataset '" + name + "' (expected household or ycb)");
}

io::ObjectSpec object_from_mapping(const io::ConfigSection& item) {
  io::ObjectSpec spec;
  spec.dataset = "file";
  spec.name = item.required_string("name", "object name for tables and file names");
  spec.mesh_path = item.file_path("mesh", "", "mesh file, relative to the config file");
  if (spec.mesh_path.empty()) item.fail("mesh", "is required for an object given by its mesh");
  std::error_code ec;
  if (!fs::exists(spec.mesh_path, ec)) item.fail("mesh", "file not found: " + spec.mesh_path.string());
  try {
    spec.import.units = io::parse_length_unit(item.string("units", "auto", "mm | cm | m | auto", {"auto", "mm", "cm", "m"}));
  } catch (const InputError& e) {
    item.fail("units", e.what());
  }
  spec.import.up = item.string("up", "auto", "file axis that points up; auto = y for glTF/Collada, z otherwise",
                               {"auto", "x", "y", "z", "-x", "-y", "-z"});
  spec.import.scale_to_max_extent =
      item.number("scale_to", 0.0, "rescale so that the largest extent is this many metres (0: keep)", 0.0, 5.0);
  spec.truth.category = item.string("category", "unknown", "rotational | linear | irregular | unknown",
                                    {"rotational", "linear", "irregular", "unknown"});
  spec.truth.graspable_width = item.number("graspable_width", std::nan(""), "graspable width in metres, if known", 0.0, 1.0);
  spec.description = item.string("description", "", "free text");
  spec.shape_kind = "mesh";
  return spec;
}

}  // namespace

ObjectResolver::ObjectResolver(const io::ConfigSection& config, const std::optional<fs::path>& meshes)
    : paths_(io::DatasetPaths::defaults()) {
  const io::ConfigSection ds = config.section("datasets", "where the datasets live");
  if (ds.has("household")) paths_.household_manifest = ds.file_path("household", "", "household dataset manifest");
  else (void)ds.file_path("household", "", "household dataset manifest (default datasets/household.yaml)");
  const char* env = std::getenv("SYMGRASP_MESHES");
  ycb_origin_ = env && *env ? "from $SYMGRASP_MESHES" : "the default, ../shared/meshes beside the checkout";
  if (ds.has("ycb")) {
    paths_.ycb_folder = ds.file_path("ycb", "", "folder holding MANIFEST.yaml");
    ycb_origin_ = fmt::format("from key 'datasets.ycb' at {}", ds.location("ycb"));
  } else {
    (void)ds.file_path("ycb", "", "folder holding MANIFEST.yaml (default $SYMGRASP_MESHES, else ../shared/meshes)");
  }
  if (meshes) {
    paths_.ycb_folder = *meshes;
    ycb_origin_ = "from --meshes";
  }
  default_dataset_ = config.string("dataset", "household", "dataset of objects named without a dataset/ prefix",
                                   {"household", "ycb"});
}

const std::vector<io::ObjectSpec>& ObjectResolver::dataset(const std::string& name) const {
  auto it = cache_.find(name);
  if (it == cache_.end()) {
    try {
      it = cache_.emplace(name, dataset_objects(name, paths_)).first;
    } catch (const InputError& e) {
      if (name != "ycb") throw;
      // Say which setting chose the folder: the config key, --meshes, the environment or the default.
      throw InputError(fmt::format("{} (dataset 'ycb' folder {}, {})", e.what(), paths_.ycb_folder.string(), ycb_origin_));
    }
  }
  return it->second;
}

std::vector<io::ObjectSpec> ObjectResolver::resolve(const std::string& ref) const {
  const auto slash = ref.find('/');
  const std::string ds_name = slash == std::string::npos ? default_dataset_ : ref.substr(0, slash);
  const std::string obj = slash == std::string::npos ? ref : ref.substr(slash + 1);
  const std::vector<io::ObjectSpec>& objects = dataset(ds_name);
  if (obj == "*") return objects;
  for (const auto& o : objects)
    if (o.name == obj) return {o};
  std::string names;
  for (const auto& o : objects) names += (names.empty() ? "" : ", ") + o.name;
  throw InputError(fmt::format("no object '{}' in dataset '{}' (it has: {})", obj, ds_name, names));
}

std::vector<io::ObjectSpec> resolve_objects(const io::ConfigSection& config, const ObjectResolver& resolver) {
  std::vector<io::ObjectSpec> out;
  const auto items = config.list("objects", "objects to use: names, dataset/name, dataset/* or {name, mesh, ...}");
  if (!config.has("objects")) return resolver.resolve(resolver.default_dataset() + "/*");
  if (items.empty()) config.fail("objects", "the list is empty");
  for (const auto& item : items) {
    if (!item.scalar()) {
      out.push_back(object_from_mapping(item));
      continue;
    }
    try {
      const auto found = resolver.resolve(*item.scalar());
      out.insert(out.end(), found.begin(), found.end());
    } catch (const InputError& e) {
      item.fail("", e.what());
    }
  }
  for (std::size_t i = 0; i < out.size(); ++i)
    for (std::size_t j = 0; j < i; ++j)
      if (out[i].full_name() == out[j].full_name())
        config.fail("objects", "'" + out[i].full_name() + "' is listed twice");
  return out;
}

}  // namespace symgrasp::app
