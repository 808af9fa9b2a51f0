// Datasets: the embedded procedural household objects (datasets/household.yaml) and the YCB /
// robosuite meshes of ../shared/meshes (MANIFEST.yaml).
#include <fmt/format.h>

#include <cmath>
#include <cstdlib>

#include <cctype>

#include "io/io.hpp"

#ifndef SYMGRASP_SOURCE_DIR
#error "SYMGRASP_SOURCE_DIR must be defined by the build"
#endif

namespace symgrasp::io {

std::string safe_file_stem(const std::string& name) {
  std::string out;
  out.reserve(name.size());
  for (const char ch : name) {
    const unsigned char c = static_cast<unsigned char>(ch);
    const bool keep = (c < 0x80 && std::isalnum(c)) || c == '.' || c == '_' || c == '-';
    out += keep ? ch : '_';
  }
  if (out.empty()) out = "_";
  if (out[0] == '.') out[0] = '_';
  return out;
}

std::string ObjectSpec::file_stem() const { return safe_file_stem(name); }
namespace {

const std::vector<std::string> kCategories{"rotational", "linear", "irregular", "unknown"};

// Oblate or prolate spheroid with equatorial radius a and polar half-axis c.
double spheroid_area(double a, double c) {
  if (std::abs(a - c) < 1e-12 * a) return 4 * kPi * a * a;
  if (a > c) {
    const double e = std::sqrt(1 - c * c / (a * a));
    return 2 * kPi * a * a * (1 + (1 - e * e) / e * std::atanh(e));
  }
  const double e = std::sqrt(1 - a * a / (c * c));
  return 2 * kPi * a * a * (1 + c / (a * e) * std::asin(e));
}

std::vector<Vec2> rounded_rectangle(double w, double l, double r, int per_corner) {
  std::vector<Vec2> p;
  const Vec2 centres[4] = {{w / 2 - r, l / 2 - r}, {-w / 2 + r, l / 2 - r}, {-w / 2 + r, -l / 2 + r}, {w / 2 - r, -l / 2 + r}};
  for (int c = 0; c < 4; ++c)
    for (int k = 0; k <= per_corner; ++k) {
      const double a = kPi / 2 * (c + double(k) / per_corner);
      p.push_back(centres[c] + r * Vec2(std::cos(a), std::sin(a)));
    }
  return p;
}

bool is_simple_ccw(const std::vector<Vec2>& p) { return polygon_area(p) > 0; }

/// The object's one shape key: exactly one of revolve, spheroid, box, rounded_box, extrude.
std::string shape_kind_of(const ConfigSection& item) {
  const std::vector<std::string> kinds{"revolve", "spheroid", "box", "rounded_box", "extrude"};
  std::vector<std::string> present;
  for (const auto& k : kinds)
    if (item.has(k)) present.push_back(k);
  if (present.size() != 1)
    item.fail("", "needs exactly one shape key of: revolve, spheroid, box, rounded_box, extrude");
  return present[0];
}

/// `revolve`: a closed counter-clockwise (r, z) profile, radii >= 0, revolved about +z; volume
/// and area of the solid of revolution (Pappus).
void read_revolve(const ConfigSection& s, ProceduralShape& shape, GroundTruth& t) {
  shape.kind = "revolve";
  shape.polygon = s.points2("profile", "closed (r, z) polygon, counter-clockwise, metres", 3);
  shape.segments = int(s.integer("segments", 96, "facets around the axis (a multiple of 4)", 8, 4096));
  for (const Vec2& p : shape.polygon)
    if (p.x() < 0) s.fail("profile", "radii must be >= 0");
  if (!is_simple_ccw(shape.polygon)) s.fail("profile", "must be counter-clockwise in (r, z)");
  t.volume = revolved_profile_volume(shape.polygon);
  t.area = revolved_profile_area(shape.polygon);
}

/// `spheroid`: the meridian of a spheroid (equatorial radius a, polar half-axis c) sampled from
/// pole to pole and revolved; volume 4/3 pi a^2 c.
void read_spheroid(const ConfigSection& s, ProceduralShape& shape, GroundTruth& t) {
  const double a = s.number("radius", 0.0, "equatorial radius (m)", 1e-3, 1.0);
  const double c = s.number("half_height", 0.0, "polar half-axis (m)", 1e-3, 1.0);
  const int rings = int(s.integer("rings", 64, "profile points from pole to pole", 8, 4096));
  shape.kind = "revolve";
  shape.segments = int(s.integer("segments", 96, "facets around the axis (a multiple of 4)", 8, 4096));
  for (int i = 0; i <= rings; ++i) {
    const double phi = kPi * i / rings;
    shape.polygon.emplace_back(i == 0 || i == rings ? 0.0 : a * std::sin(phi), c * (1 - std::cos(phi)));
  }
  t.volume = 4.0 / 3.0 * kPi * a * a * c;
  t.area = spheroid_area(a, c);
}

/// `box`: an x-y rectangle extruded along z.
void read_box(const ConfigSection& s, ProceduralShape& shape, GroundTruth& t) {
  const auto size = s.numbers("size", {}, "[x, y, z] edge lengths (m)");
  if (size.size() != 3 || *std::min_element(size.begin(), size.end()) <= 0)
    s.fail("size", "expected three positive lengths [x, y, z]");
  shape.kind = "extrude";
  shape.polygon = {{-size[0] / 2, -size[1] / 2}, {size[0] / 2, -size[1] / 2}, {size[0] / 2, size[1] / 2}, {-size[0] / 2, size[1] / 2}};
  shape.length = size[2];
  t.volume = size[0] * size[1] * size[2];
  t.area = 2 * (size[0] * size[1] + size[1] * size[2] + size[0] * size[2]);
}

/// `rounded_box`: a rectangle with rounded corners in x-y, extruded along z.
void read_rounded_box(const ConfigSection& s, ProceduralShape& shape, GroundTruth& t) {
  const auto size = s.numbers("size", {}, "[x, y, z] outer sizes (m); corners rounded in x-y");
  if (size.size() != 3 || *std::min_element(size.begin(), size.end()) <= 0)
    s.fail("size", "expected three positive lengths [x, y, z]");
  const double r = s.number("corner_radius", 0.0, "radius of the vertical edges (m)", 1e-4, 1.0);
  if (2 * r >= std::min(size[0], size[1])) s.fail("corner_radius", "must be below half the shorter side");
  const int n = int(s.integer("corner_segments", 16, "facets per rounded corner", 1, 1024));
  shape.kind = "extrude";
  shape.polygon = rounded_rectangle(size[0], size[1], r, n);
  shape.length = size[2];
  const double base = size[0] * size[1] - (4 - kPi) * r * r;
  t.volume = base * size[2];
  t.area = 2 * base + (2 * (size[0] + size[1]) - 8 * r + 2 * kPi * r) * size[2];
}

/// `extrude`: a counter-clockwise (u, v) polygon extruded by `length` along `axis`.
void read_extrusion(const ConfigSection& s, ProceduralShape& shape, GroundTruth& t) {
  shape.kind = "extrude";
  shape.polygon = s.points2("polygon", "cross-section (u, v), counter-clockwise, metres", 3);
  shape.length = s.number("length", 0.0, "extrusion length (m)", 1e-3, 5.0);
  shape.axis = s.string("axis", "z", "extrusion axis; for x or y the polygon's v is the height", {"x", "y", "z"});
  if (!is_simple_ccw(shape.polygon)) s.fail("polygon", "must be counter-clockwise");
  t.volume = polygon_area(shape.polygon) * shape.length;
  t.area = 2 * polygon_area(shape.polygon) + polygon_perimeter(shape.polygon) * shape.length;
}

/// \brief Whether a revolved (r, z) profile is hollow: it never touches the axis (a roll), or some
/// horizontal line (199 levels between its lowest and highest z) crosses its off-axis edges at
/// least twice (inner walls; an overhang would too). Shifts t.profile like the mesh, to rest on z = 0.
void set_revolved_hollowness(const std::vector<Vec2>& p, GroundTruth& t) {
  bool touches_axis = false;
  for (const Vec2& q : p) touches_axis |= q.x() < 1e-12;
  int max_crossings = 0;
  const Box3 box = bounding_box([&] { std::vector<Vec3> v; for (auto& q : p) v.emplace_back(q.x(), q.y(), 0); return v; }());
  for (int k = 1; k < 200; ++k) {
    const double z = box.min.y() + (box.max.y() - box.min.y()) * k / 200.0;
    int crossings = 0;
    for (std::size_t i = 0; i < p.size(); ++i) {
      const Vec2& a = p[i];
      const Vec2& b = p[(i + 1) % p.size()];
      if ((a.y() - z) * (b.y() - z) < 0 && std::max(a.x(), b.x()) > 1e-12) ++crossings;
    }
    max_crossings = std::max(max_crossings, crossings);
  }
  t.hollow = !touches_axis || max_crossings >= 2;
  for (Vec2& q : t.profile) q.y() -= box.min.y();
}

ObjectSpec read_household_object(const ConfigSection& item) {
  ObjectSpec spec;
  spec.dataset = "household";
  spec.name = item.required_string("name", "object name, unique in the dataset");
  spec.description = item.string("description", "", "what the object is, with its real size");
  spec.license = "symgrasp (procedural)";
  spec.truth.category = item.required_string("category", "rotational | linear | irregular", kCategories);
  spec.truth.graspable_width = item.number("graspable_width", std::nan(""),
      "smallest width a parallel jaw can hold it across as it stands (m): the minimum horizontal width "
      "for solid objects, the wall thickness for hollow ones", 0.0, 1.0);
  if (std::isnan(spec.truth.graspable_width)) item.fail("graspable_width", "is required");

  spec.shape_kind = shape_kind_of(item);
  const ConfigSection s = item.section(spec.shape_kind, "shape parameters");
  ProceduralShape shape;
  GroundTruth& t = spec.truth;
  if (spec.shape_kind == "revolve") read_revolve(s, shape, t);
  else if (spec.shape_kind == "spheroid") read_spheroid(s, shape, t);
  else if (spec.shape_kind == "box") read_box(s, shape, t);
  else if (spec.shape_kind == "rounded_box") read_rounded_box(s, shape, t);
  else read_extrusion(s, shape, t);
  t.axis = procedural_axis(shape);
  t.profile = shape.polygon;
  if (shape.kind == "revolve") set_revolved_hollowness(shape.polygon, t);
  spec.procedural = shape;
  return spec;
}

}  // namespace

DatasetPaths DatasetPaths::defaults() {
  DatasetPaths p;
  p.household_manifest = fs::path(SYMGRASP_SOURCE_DIR) / "datasets" / "household.yaml";
  if (const char* env = std::getenv("SYMGRASP_MESHES"); env && *env) p.ycb_folder = env;
  else p.ycb_folder = (fs::path(SYMGRASP_SOURCE_DIR) / ".." / "shared" / "meshes").lexically_normal();
  return p;
}

std::vector<ObjectSpec> load_household_dataset(const fs::path& manifest) {
  const ConfigSection root = ConfigSection::load_file(manifest);
  const std::string name = root.string("dataset", "household", "dataset name");
  (void)root.string("description", "", "what the dataset is");
  std::vector<ObjectSpec> objects;
  for (const ConfigSection& item : root.list("objects", "the objects")) {
    if (item.scalar()) item.fail("", "expected a mapping with name, category and a shape");
    ObjectSpec spec = read_household_object(item);
    for (const auto& o : objects)
      if (o.name == spec.name) item.fail("name", "'" + spec.name + "' appears twice");
    spec.dataset = name;
    objects.push_back(std::move(spec));
  }
  if (objects.empty()) root.fail("objects", "the dataset lists no objects");
  root.check_no_unknown_keys();
  return objects;
}

std::vector<ObjectSpec> load_ycb_dataset(const fs::path& folder) {
  const fs::path manifest = folder / "MANIFEST.yaml";
  std::error_code ec;
  if (!fs::exists(manifest, ec))
    throw InputError(manifest.string() + ": YCB manifest not found (set SYMGRASP_MESHES, --meshes or "
                     "datasets.ycb to the folder holding MANIFEST.yaml)");
  const ConfigSection root = ConfigSection::load_file(manifest);
  std::vector<ObjectSpec> objects;
  // A foreign manifest: read what we use, tolerate the rest (no unknown-key check).
  for (const ConfigSection& item : root.list("objects", "the objects")) {
    ObjectSpec spec;
    spec.dataset = "ycb";
    spec.name = item.required_string("name", "object name");
    spec.mesh_path = folder / item.required_string("file", "mesh path relative to the manifest");
    spec.description = item.string("notes", "", "notes");
    spec.license = item.string("license", "", "licence");
    const std::string units = item.string("units", "metres", "length unit of the file");
    spec.import.units = units == "metres" || units == "m" ? LengthUnit::kMetre
                      : units == "millimetres" || units == "mm" ? LengthUnit::kMillimetre
                      : units == "centimetres" || units == "cm" ? LengthUnit::kCentimetre
                      : LengthUnit::kAuto;
    spec.import.up = "z";
    spec.shape_kind = "mesh";
    std::string category = item.string("category", "unknown", "category");
    // "rotational (roughly)", "rotational + handle", "rotational (6-sided)": keep the family.
    for (const auto& c : kCategories)
      if (category.rfind(c, 0) == 0) { spec.truth.category = c; break; }
    const auto ext = item.numbers("bbox_extents", {}, "axis-aligned extents in file units");
    if (ext.size() == 3) spec.expected_extents = Vec3(ext[0], ext[1], ext[2]) * metres_per_unit(
        spec.import.units == LengthUnit::kAuto ? LengthUnit::kMetre : spec.import.units);
    objects.push_back(std::move(spec));
  }
  if (objects.empty()) root.fail("objects", "the manifest lists no objects");
  return objects;
}

}  // namespace symgrasp::io
