// Experiment `captures`: segmented views from elsewhere — a real sensor's capture set, or the
// folders `simulate` writes with outputs.captures — completed by the pipeline exactly as
// `bench complete` completes each file. Measured the way a user with their own sensor can:
// sizes and their spread across views, what lies below the table, how much taller than what was
// seen, how well the completion covers the observation; with truth.yaml also accuracy and
// completeness. Layout (docs/CONFIG.md "Experiment captures"): NAME_K.pcd | NAME_K.ply, NAME_K.txt
// (the table plane `a b c d`), optional sizes.yaml and truth.yaml.
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <map>
#include <regex>
#include <sstream>

#include "app/experiments.hpp"
#include "app/figures.hpp"
#include "app/measures.hpp"
#include "app/sim_config.hpp"
#include "app/split_tables.hpp"
#include "eval/eval.hpp"
#include "pipeline/pipeline.hpp"

namespace symgrasp::app {
namespace {

using results::TrialRecord;

const std::vector<std::string> kColumns{
    "object", "view", "method", "kind", "points", "table", "table_flipped", "size_1_mm", "size_2_mm", "size_3_mm",
    "size_error_max", "size_error_mean", "below_table_mm", "free_space", "observed_height_mm", "completed_height_mm", "height_ratio", "fit_to_observed_mm",
    "accuracy_mm", "completeness_mm", "chamfer_l1_mm", "fscore_5mm", "completion_ms", "digest"};

struct CaptureView {
  std::string object;
  int index = 0;
  fs::path cloud, plane;  // plane: "" when the view has no NAME_K.txt
};

struct Truth {
  Mesh mesh;  // in the cloud's frame (world_T_object applied)
  std::string category = "unknown";
};

struct CapturesSettings {
  fs::path folder;
  double metres_per_unit = 1.0;
  Vec3 viewpoint = Vec3::Zero();
  Vec3 up = -Vec3::UnitY();
  std::string table_mode = "plane";
  std::vector<std::string> methods;
  pipeline::CompletionSpec completion;
  int normal_neighbours = perception::kNeighboursFromCloud;
  std::vector<CaptureView> views;
  std::vector<std::string> objects;           // sorted names
  std::map<std::string, Vec3> sizes;          // metres, sorted descending
  std::map<std::string, Truth> truth;
  std::size_t eval_samples = 20000;
};

/// The views of a capture folder, by (object, index); none when `folder` is not a folder.
std::vector<CaptureView> list_views(const fs::path& folder) {
  std::error_code ec;
  if (!fs::is_directory(folder, ec)) return {};
  static const std::regex name(R"(^(.+)_([0-9]{1,6})\.(pcd|ply)$)");
  std::vector<CaptureView> views;
  for (const auto& e : fs::directory_iterator(folder, ec)) {
    if (!e.is_regular_file(ec)) continue;
    std::smatch m;
    const std::string file = e.path().filename().string();
    if (!std::regex_match(file, m, name)) continue;
    CaptureView v;
    v.object = m[1];
    v.index = std::stoi(m[2]);
    v.cloud = e.path();
    const fs::path plane = folder / fmt::format("{}_{}.txt", v.object, m[2].str());
    if (fs::is_regular_file(plane, ec)) v.plane = plane;
    views.push_back(v);
  }
  std::sort(views.begin(), views.end(), [](const CaptureView& a, const CaptureView& b) {
    return std::tie(a.object, a.index, a.cloud) < std::tie(b.object, b.index, b.cloud);
  });
  return views;
}

/// One line "a b c d" of finite numbers.
Eigen::Vector4d read_plane(const fs::path& path) {
  const std::vector<double> v = read_number_file(path, 4, path.string(), "one line 'a b c d'");
  return Eigen::Vector4d(v[0], v[1], v[2], v[3]);
}

/// 4 x 4 from a YAML list of 16 numbers (row by row) or of four rows.
Pose pose_of(const io::ConfigSection& s, const std::string& key) {
  std::vector<double> m;
  const auto rows = s.list(key, "4 x 4 world_T_object, row by row");
  for (const auto& r : rows) {
    double x = std::nan("");
    try {
      if (r.scalar()) x = std::stod(*r.scalar());
    } catch (const std::exception&) {
    }
    if (!std::isfinite(x)) s.fail(key, "expected 16 finite numbers (the 4 x 4 matrix row by row)");
    m.push_back(x);
  }
  if (m.size() != 16) s.fail(key, "expected 16 numbers (the 4 x 4 matrix row by row)");
  Eigen::Matrix4d M;
  for (int i = 0; i < 16; ++i) M(i / 4, i % 4) = m[std::size_t(i)];
  const Eigen::Matrix3d R = M.topLeftCorner<3, 3>();
  if (!M.allFinite() || (R.transpose() * R - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff() > 1e-6)
    s.fail(key, "is not a rigid transform");
  Pose T = Pose::Identity();
  T.linear() = R;
  T.translation() = M.topRightCorner<3, 1>();
  return T;
}

/// The rigid transform taking the view's frame to the table's: the plane z = 0 with +z its normal
/// (toward the sensor), the origin under `centre` — the frame the figures draw the table in.
Pose table_frame(const Plane& table, const Vec3& centre) {
  const Vec3 z = table.normal.normalized();
  const Vec3 x = z.unitOrthogonal();
  Eigen::Matrix3d R;
  R.row(0) = x.transpose();
  R.row(1) = z.cross(x).transpose();
  R.row(2) = z.transpose();
  Pose T = Pose::Identity();
  T.linear() = R;
  T.translation() = -R * (centre - table.signed_distance(centre) * z);
  return T;
}

/// The view's figure: its points (blue), the completion (orange) and the table, from the sensor and
/// from the side (a quarter turn about the table normal, a little above).
void add_view_figure(ExperimentContext& ctx, const CapturesSettings& s, const CaptureView& v, const std::string& method,
                     const Cloud& cloud, const Plane& table, const pipeline::Completion& c) {
  const Pose T = table_frame(table, bounding_box(cloud.points).center());
  std::vector<Vec3> points;
  for (const Vec3& p : cloud.points) points.push_back(T * p);
  Box3 box = bounding_box(points);
  SceneFigure f;
  f.width = 640;
  f.height = 480;
  if (!c.mesh.empty()) {
    Mesh mesh = transformed(c.mesh, T);
    for (const Vec3& p : mesh.vertices) box.extend(p);
    f.meshes.emplace_back(std::move(mesh), colours::completion);
  } else if (!c.completed.points.empty()) {
    std::vector<Vec3> completed;
    for (const Vec3& p : c.completed.points) completed.push_back(T * p), box.extend(completed.back());
    f.points.emplace_back(std::move(completed), colours::completion);
  }
  f.points.emplace_back(std::move(points), colours::observed);
  f.focus = box.center();
  f.radius = 0.5 * box.extents().maxCoeff() + 0.02;
  const Vec3 sensor = T * s.viewpoint - f.focus;
  f.direction = sensor.norm() > 1e-9 ? sensor : Vec3::UnitZ();
  std::vector<Image<report::Rgb>> panels{render_scene(f)};
  const Vec3 level(sensor.x(), sensor.y(), 0.0);
  const Vec3 side = level.norm() > 1e-9 ? Vec3(-level.y(), level.x(), 0.0).normalized() : Vec3::UnitX();
  f.direction = side + Vec3(0, 0, 0.35);
  panels.push_back(render_scene(f));
  ctx.add_figure("Views", report::side_by_side(panels), fmt::format("captures_{}_{}_{}.png", io::safe_file_stem(v.object), v.index, method),
                 fmt::format("{} view {}, {}: observed points (blue), completion (orange, {}), the table; from the sensor "
                             "and from the side",
                             v.object, v.index, method, pipeline::StatusToString(c.status)));
}

/// The view's cloud (in metres) and its table: the plane file turned toward the sensor, else with
/// `captures.table: lowest-point` the plane through the lowest point. False, with `r` a failed row,
/// when either cannot be read or the view has no table.
bool read_view(const CapturesSettings& s, const CaptureView& v, TrialRecord& r, Cloud& cloud, std::optional<Plane>& table) {
  try {
    io::CloudUnits units;
    units.metres_per_unit = s.metres_per_unit;
    cloud = io::read_cloud(v.cloud, nullptr, units);
    if (!v.plane.empty()) {
      Eigen::Vector4d abcd = read_plane(v.plane);
      abcd[3] *= s.metres_per_unit;
      const bool flip = turn_toward_viewpoint(abcd, s.viewpoint);
      table = pipeline::checked_table(abcd, s.viewpoint, v.plane.string());
      r.set("table", "file");
      r.set("table_flipped", flip);
    } else if (s.table_mode == "lowest-point") {
      table = lowest_point_table(cloud.points, s.up);
      r.set("table", "lowest-point");
    } else {
      r.status = "failed";
      r.reason = "no table plane (" + fmt::format("{}_{}.txt", v.object, v.index) + " is missing; captures.table: lowest-point guesses one)";
      return false;
    }
  } catch (const std::exception& e) {
    r.status = "failed";
    r.reason = e.what();
    return false;
  }
  return true;
}

/// Measures of a completion a user can take without the truth: its footprint size (and the errors
/// against sizes.yaml), what lies below the table, the free-space verdict, the heights, and the
/// observed points' mean distance to the completion's mesh.
void set_truth_free_columns(TrialRecord& r, const CapturesSettings& s, const CaptureView& v, const Cloud& cloud,
                            const Plane& table, const pipeline::Completion& c) {
  const std::vector<Vec3>& shape = c.mesh.vertices.empty() ? c.completed.points : c.mesh.vertices;
  const Vec3 size = pipeline::footprint_size(shape, table);
  r.set("size_1_mm", size[0] * 1e3);
  r.set("size_2_mm", size[1] * 1e3);
  r.set("size_3_mm", size[2] * 1e3);
  if (const auto it = s.sizes.find(v.object); it != s.sizes.end()) {
    const SizeErrors e = size_errors(size, it->second);
    r.set("size_error_max", e.max);
    r.set("size_error_mean", e.mean);
  }
  r.set("below_table_mm", c.below_table * 1e3);
  r.set("free_space", c.free_space);
  const Heights h = heights_above_table(cloud.points, shape, table);
  r.set("observed_height_mm", h.observed * 1e3);  // from the table: includes what a segmenter cut away
  r.set("completed_height_mm", h.completed * 1e3);
  if (h.observed > 0) r.set("height_ratio", h.completed / h.observed);
  if (!c.mesh.empty()) {
    const eval::MeshDistance d(c.mesh);
    double sum = 0;
    for (const double x : d.distances(cloud.points)) sum += x;
    r.set("fit_to_observed_mm", sum / double(cloud.size()) * 1e3);
  }
}

/// Accuracy and completeness against truth.yaml: the view's own truth (NAME_K, as simulate writes
/// it) or the object's (NAME); nothing where neither is known.
void set_truth_columns(TrialRecord& r, const ExperimentContext& ctx, const CapturesSettings& s, const CaptureView& v,
                       const pipeline::Completion& c) {
  auto it = s.truth.find(fmt::format("{}_{}", v.object, v.index));
  if (it == s.truth.end()) it = s.truth.find(v.object);
  if (it == s.truth.end()) return;
  RandomStream rng(StreamKey{ctx.seed(), "captures", v.object, "-", v.index, "eval"});
  eval::SurfaceMetricsOptions eo;
  eo.ground_truth_samples = s.eval_samples;
  const eval::SurfaceMetrics m = c.mesh.empty() ? eval::compare_to_mesh(c.completed.points, it->second.mesh, rng, eo)
                                                : eval::compare_meshes(c.mesh, it->second.mesh, rng, eo);
  r.set("accuracy_mm", m.accuracy.mean * 1e3);
  r.set("completeness_mm", m.completeness.mean * 1e3);
  r.set("chamfer_l1_mm", m.chamfer_l1 * 1e3);
  r.set("fscore_5mm", m.fscore_at(0.005));
}

/// One view completed by one method as `bench complete` completes it, and measured.
TrialRecord capture_trial(ExperimentContext& ctx, const CapturesSettings& s, const CaptureView& v, const std::string& method) {
  TrialRecord r;
  r.set("view", v.index);
  r.set("method", method);
  Cloud cloud;
  std::optional<Plane> table;
  if (!read_view(s, v, r, cloud, table)) return r;
  const View view = pipeline::observe_cloud(cloud, s.viewpoint, table, table->normal, s.normal_neighbours);
  pipeline::CompletionSpec spec = s.completion;
  pipeline::StringToMethod(method, &spec.method);
  const pipeline::Completion c = pipeline::complete(view, table, spec);
  r.set("points", cloud.size());
  r.set("kind", pipeline::KindToString(c.kind));
  r.set("digest", c.digest);
  r.set("completion_ms", c.times.total_ms);
  r.status = pipeline::StatusToString(c.status);
  r.reason = c.reason;
  if (ctx.report()) add_view_figure(ctx, s, v, method, cloud, *table, c);
  if (!c.completed_shape() || method == "visible-only") return r;
  set_truth_free_columns(r, s, v, cloud, *table, c);
  set_truth_columns(r, ctx, s, v, c);
  return r;
}

/// The object's category from truth.yaml (its own entry NAME or any view's NAME_K), else "unknown".
std::string category_of(const CapturesSettings& s, const std::string& object) {
  if (const auto it = s.truth.find(object); it != s.truth.end()) return it->second.category;
  const auto it = s.truth.lower_bound(object + "_");
  if (it != s.truth.end() && it->first.rfind(object + "_", 0) == 0) return it->second.category;
  return "unknown";
}

/// An object's completions by one method across its views.
struct SizeSpread {
  std::string sizes = "–";   ///< "mean ± std" per dimension, mm
  double cv_max = std::nan("");  ///< the largest std/mean of the three dimensions
};

SizeSpread size_spread(const std::vector<TrialRecord>& subset) {
  SizeSpread out;
  std::string sizes;
  for (int k = 1; k <= 3; ++k) {
    std::vector<double> v;
    for (const auto& r : subset) {
      const double x = r.number(fmt::format("size_{}_mm", k));
      if (r.status != "failed" && std::isfinite(x)) v.push_back(x);
    }
    if (v.empty()) continue;
    double mean = 0, var = 0;
    for (double x : v) mean += x;
    mean /= double(v.size());
    for (double x : v) var += (x - mean) * (x - mean);
    const double sd = v.size() > 1 ? std::sqrt(var / double(v.size() - 1)) : 0.0;
    sizes += fmt::format("{}{:.0f} ± {:.0f}", sizes.empty() ? "" : " × ", mean, sd);
    if (mean > 0) out.cv_max = std::isnan(out.cv_max) ? sd / mean : std::max(out.cv_max, sd / mean);
  }
  if (!sizes.empty()) out.sizes = sizes;
  return out;
}

/// The must-show bars of a capture benchmark per object and method: the mean |size/true − 1| over
/// the completed views and the cross-view coefficient of variation, each at most this.
constexpr double kSizeBar = 0.10;

/// With a split: each half and category per method (refusals, size error and spread, accuracy),
/// also as summaries HALF/CATEGORY/METHOD.
std::string split_markdown(ExperimentContext& ctx, const CapturesSettings& s) {
  if (ctx.halves.empty()) return "";
  using results::format_number;
  std::vector<std::vector<std::string>> rows;
  for (const auto& half : split_halves())
    for (const auto& category : split_categories())
      for (const auto& method : s.methods) {
        std::vector<TrialRecord> subset;
        std::size_t objects = 0, meeting = 0;
        for (std::size_t o = 0; o < ctx.objects.size(); ++o) {
          if (ctx.halves[o] != half || !in_split_group(ctx.objects[o].spec.truth.category, category)) continue;
          std::vector<TrialRecord> of_object;
          for (const auto& r : ctx.records)
            if (r.text("object") == ctx.objects[o].spec.full_name() && r.text("method") == method) of_object.push_back(r);
          if (of_object.empty()) continue;
          ++objects;
          const double error = results::summarize(of_object, "", "size_error_mean", "mean", results::SummaryRows::kCompleted).value;
          const double cv = size_spread(of_object).cv_max;
          meeting += error <= kSizeBar && cv <= kSizeBar;
          subset.insert(subset.end(), of_object.begin(), of_object.end());
        }
        if (subset.empty()) continue;
        std::size_t ok = 0, suspect = 0, failed = 0, garbage = 0;
        for (const auto& r : subset) {
          ok += r.status == "ok", suspect += r.status == "suspect", failed += r.status == "failed";
          garbage += r.status == "ok" && r.number("accuracy_mm") > 15.0;
        }
        auto mean_of = [&](const char* c) { return results::summarize(subset, "", c, "mean", results::SummaryRows::kCompleted).value; };
        auto mean_ok = [&](const char* c) { return results::summarize(subset, "", c, "mean", results::SummaryRows::kOk).value; };
        const std::string group = half + "/" + category + "/" + method;
        if (auto e = results::summarize(subset, group, "size_error_mean", "mean"); e.count) ctx.summaries.push_back(e);
        for (const char* metric : {"size_error_mean", "size_error_max", "accuracy_mm", "completeness_mm"}) {
          auto e = results::summarize(subset, group + "-completed", metric, "mean", results::SummaryRows::kCompleted);
          if (e.count) ctx.summaries.push_back(e);
        }
        ctx.summaries.push_back({group, "failed_trials", "value", double(failed), subset.size()});
        ctx.summaries.push_back({group, "garbage_ok_trials", "value", double(garbage), subset.size()});
        rows.push_back({half, category, method, std::to_string(objects), fmt::format("{}/{}/{}", ok, suspect, failed),
                        format_number(100.0 * double(failed) / double(subset.size()), 1),
                        format_number(mean_of("size_error_mean"), 3), format_number(mean_of("size_error_max"), 3),
                        format_number(mean_ok("size_error_mean"), 3), fmt::format("{}/{}", meeting, objects), format_number(mean_of("accuracy_mm"), 2),
                        format_number(mean_of("completeness_mm"), 2), std::to_string(garbage)});
      }
  const std::vector<std::string> header{"half", "category", "method", "objects", "views ok/suspect/failed", "refused (%)",
                                        "|size/true − 1| mean", "|size/true − 1| max dim", "|size/true − 1| mean, ok views",
                                        "objects within 0.10 (size and CV)",
                                        "accuracy (mm)", "completeness (mm)", "ok views > 15 mm"};
  const std::string caption =
      "Objects sorted by name: the first half (rounded up) tunes, the second is held aside. Refused: views the method "
      "did not complete (failed). |size/true − 1|: per view the mean (and the largest) over the three sorted "
      "dimensions, then the mean over the completed views (ok and suspect; and over the ok views alone: what a user "
      "who discards suspect completions measures); an object is within 0.10 when both that mean and its "
      "cross-view coefficient of variation (largest of the three) are at most 0.10.";
  ctx.add_table("Tuning and held-aside halves", caption, header, rows);
  return "\n## Tuning and held-aside halves\n\n" + caption + "\n\n" + results::markdown_table(header, rows);
}

std::string markdown(ExperimentContext& ctx, const CapturesSettings& s) {
  using results::format_number;
  std::vector<std::vector<std::string>> rows;
  for (const auto& object : s.objects)
    for (const auto& method : s.methods) {
      std::vector<TrialRecord> subset;
      for (const auto& r : ctx.records)
        if (r.text("object") == "captures/" + object && r.text("method") == method) subset.push_back(r);
      int ok = 0, suspect = 0, failed = 0, below = 0;
      for (const auto& r : subset) {
        ok += r.status == "ok", suspect += r.status == "suspect", failed += r.status == "failed";
        below += r.status != "failed" && r.number("below_table_mm") > 5.0;
      }
      const SizeSpread spread = size_spread(subset);
      auto mean_of = [&](const char* c) { return results::summarize(subset, "", c, "mean", results::SummaryRows::kCompleted).value; };
      rows.push_back({object, method, fmt::format("{}/{}/{}", ok, suspect, failed), spread.sizes,
                      format_number(spread.cv_max, 3), format_number(mean_of("size_error_mean"), 3),
                      format_number(mean_of("size_error_max"), 3), std::to_string(below),
                      format_number(mean_of("height_ratio"), 2), format_number(mean_of("fit_to_observed_mm"), 2),
                      format_number(results::summarize(subset, "", "completion_ms", "median", results::SummaryRows::kCompleted).value, 1),
                      format_number(mean_of("accuracy_mm"), 2), format_number(mean_of("completeness_mm"), 2),
                      format_number(mean_of("fscore_5mm"), 3)});
    }
  const std::vector<std::string> header{"object", "method", "views ok/suspect/failed", "size (mm, mean ± std)", "CV max",
                                        "|size/true − 1| mean", "|size/true − 1| max dim", "> 5 mm below table", "height ratio",
                                        "fit to observed (mm)", "time (ms)", "accuracy (mm)", "completeness (mm)", "F@5mm"};
  ctx.add_table("Captures", "Per object and method, over its views (captures.md).", header, rows);
  return fmt::format("# Captures ({})\n\nEvery view of `{}` completed by each method as `bench complete` completes it "
                     "(the stored table plane turned toward the sensor). Size: the sorted extents of the completion's "
                     "minimum-area footprint rectangle on the table and its height along the normal, mean ± std over the "
                     "views; CV max: the largest std/mean of the three; |size/true − 1| from sizes.yaml; height ratio: "
                     "completed height ÷ the observed top's height above the table; fit to observed: mean distance of the "
                     "observed points to the completion's mesh; accuracy and completeness from truth.yaml. Means over "
                     "ok and suspect views.\n\n",
                     ctx.name(), s.folder.string()) +
         results::markdown_table(header, rows);
}

/// The folder's views, sizes.yaml and truth.yaml into `s`; InputError naming the file or the key.
void load_folder(CapturesSettings& s) {
  s.views = list_views(s.folder);
  if (s.views.empty()) {
    std::error_code ec;
    throw InputError("captures.folder: '" + s.folder.string() +
                     (fs::is_directory(s.folder, ec) ? "' holds no NAME_K.pcd or NAME_K.ply views" : "' is not a folder"));
  }
  s.objects.clear();
  for (const auto& v : s.views)
    if (s.objects.empty() || s.objects.back() != v.object) s.objects.push_back(v.object);
  std::error_code ec;
  if (fs::is_regular_file(s.folder / "sizes.yaml", ec)) {
    const io::ConfigSection sizes = io::ConfigSection::load_file(s.folder / "sizes.yaml");
    for (const auto& name : sizes.keys()) {
      std::vector<double> d = sizes.numbers(name, {}, "sorted extents, mm");
      if (d.size() != 3 || !(d[0] > 0 && d[1] > 0 && d[2] > 0)) sizes.fail(name, "expected [d1, d2, d3] in mm, each > 0");
      std::sort(d.begin(), d.end(), std::greater<>());
      s.sizes[name] = Vec3(d[0], d[1], d[2]) * 1e-3;
    }
    sizes.check_no_unknown_keys();
  }
  if (fs::is_regular_file(s.folder / "truth.yaml", ec)) {
    const io::ConfigSection truth = io::ConfigSection::load_file(s.folder / "truth.yaml");
    for (const auto& name : truth.keys()) {
      const io::ConfigSection t = truth.section(name, "the object's truth");
      const fs::path mesh = t.file_path("mesh", "", "the object's mesh (metres, object frame)");
      io::MeshImportOptions import;
      import.units = io::LengthUnit::kMetre;
      import.up = "z";
      Truth entry;
      entry.mesh = transformed(io::load_mesh(mesh, import).mesh, pose_of(t, "world_T_object"));
      entry.category = t.string("category", "unknown", "rotational | linear | irregular | unknown: the rows' category",
                                {"rotational", "linear", "irregular", "unknown"});
      s.truth[name] = std::move(entry);
    }
    truth.check_no_unknown_keys();
  }
}

/// Every view × method of the folder, the summaries, captures.csv and captures.md.
void run_captures(ExperimentContext& ctx, const CapturesSettings& s) {
  ctx.objects.clear();
  std::vector<io::ObjectSpec> specs;
  for (const auto& name : s.objects) {
    LoadedObject o;
    o.spec.dataset = "captures";
    o.spec.name = name;
    o.spec.truth.category = category_of(s, name);
    specs.push_back(o.spec);
    ctx.objects.push_back(std::move(o));
  }
  ctx.halves = object_halves(specs, ctx.split);
  std::vector<TrialSpec> trials;
  std::map<std::pair<std::string, int>, const CaptureView*> by_key;
  for (const auto& v : s.views) {
    const std::size_t object = std::size_t(std::find(s.objects.begin(), s.objects.end(), v.object) - s.objects.begin());
    by_key[{v.object, v.index}] = &v;
    for (const auto& m : s.methods) trials.push_back(TrialSpec{object, "-", v.index, m});
  }
  ctx.run_trials(trials, [&](const TrialSpec& t) {
    return capture_trial(ctx, s, *by_key.at({s.objects[t.object], t.trial}), t.variant);
  });
  for (const auto& method : s.methods) {
    std::vector<TrialRecord> subset;
    for (const auto& r : ctx.records)
      if (r.text("method") == method) subset.push_back(r);
    for (const char* metric : {"size_error_max", "size_error_mean", "height_ratio", "fit_to_observed_mm", "accuracy_mm", "completeness_mm", "fscore_5mm"}) {
      auto e = results::summarize(subset, method, metric, "mean");
      if (e.count) ctx.summaries.push_back(e);
    }
    std::size_t suspect = 0, failed = 0;
    for (const auto& r : subset) suspect += r.status == "suspect", failed += r.status == "failed";
    ctx.summaries.push_back({method, "suspect_trials", "value", double(suspect), subset.size()});
    ctx.summaries.push_back({method, "failed_trials", "value", double(failed), subset.size()});
  }
  ctx.write_output("captures.csv", results::to_csv(ctx.records, split_columns(ctx, kColumns)));
  ctx.write_output("captures.md", markdown(ctx, s) + split_markdown(ctx, s));
}

bool simulates_folder(const io::ConfigSection& config) {
  return config.section("captures", "a folder of segmented views with their table planes")
      .boolean("simulate", false, "simulate the folder first, as simulate's outputs.captures writes it (<out>/captures), "
               "from the objects, locations, trials, camera, sensor and captures.cut_bottom_mm / voxel");
}

std::function<void(ExperimentContext&)> prepare_captures(const io::ConfigSection& config) {
  CapturesSettings s;
  const io::ConfigSection c = config.section("captures", "a folder of segmented views with their table planes");
  const bool simulate = simulates_folder(config);
  s.folder = c.file_path("folder", "", "folder of NAME_K.pcd / NAME_K.ply views with NAME_K.txt table planes "
                         "(required unless captures.simulate)");
  if (simulate && !s.folder.empty()) c.fail("folder", "is not read with captures.simulate: true (the folder is <out>/captures)");
  if (!simulate && s.folder.empty()) c.fail("folder", "is required: the capture folder (or captures.simulate: true)");
  const std::string units = c.string("units", "m", "units of the clouds and planes: m, cm or mm", {"m", "cm", "mm"});
  s.metres_per_unit = io::metres_per_unit(io::parse_length_unit(units));
  const std::vector<double> vp = c.numbers("viewpoint", {0, 0, 0}, "sensor position in the clouds' frame (Kinect clouds: the origin)");
  if (vp.size() != 3) c.fail("viewpoint", "expected [x, y, z]");
  s.viewpoint = Vec3(vp[0], vp[1], vp[2]) * s.metres_per_unit;
  s.table_mode = c.string("table", "plane", "plane: each view's NAME_K.txt (a view without one is a failed row); "
                          "lowest-point: guess the plane through the lowest point along `up` where the file is missing",
                          {"plane", "lowest-point"});
  const std::vector<double> up = c.numbers("up", {0, -1, 0}, "up direction for table: lowest-point (camera frame: -y)");
  if (up.size() != 3 || Vec3(up[0], up[1], up[2]).norm() < 1e-9) c.fail("up", "expected a non-zero [x, y, z]");
  s.up = Vec3(up[0], up[1], up[2]);
  s.methods = c.strings("methods", {"superquadric+symmetry", "superquadric", "extrusion"},
                        "completion methods: " + pipeline::method_names());
  for (const auto& m : s.methods) {
    pipeline::Method parsed;
    if (!pipeline::StringToMethod(m, &parsed)) c.fail("methods", "'" + m + "' is not one of " + pipeline::method_names());
  }
  s.eval_samples = std::size_t(c.integer("eval_samples", 20000, "ground-truth surface samples for the metrics", 100, 10000000));
  s.completion = pipeline::read_completion_spec(config);
  const io::ConfigSection p = config.section("perception", "normal estimation of the views");
  s.normal_neighbours = read_normal_neighbours(p);
  if (!simulate) {
    if (!fs::is_directory(s.folder)) c.fail("folder", "'" + s.folder.string() + "' is not a folder");
    load_folder(s);
    return [s](ExperimentContext& ctx) { run_captures(ctx, s); };
  }
  if (units != "m" || vp != std::vector<double>{0, 0, 0})
    c.fail(units != "m" ? "units" : "viewpoint", "is not read with captures.simulate: true (metres, the camera at the origin)");
  auto simulation = prepare_simulated_captures(config);
  return [s, simulation](ExperimentContext& ctx) {
    if (ctx.sharded()) throw InputError("captures.simulate: a sharded run would simulate part of the folder; simulate "
                                        "it first (experiment simulate, outputs.captures: true) and shard captures on it");
    simulation(ctx);
    ctx.records.clear();  // the frames' rows are simulate.csv's; the run's rows are the views'
    ctx.summaries.clear();
    CapturesSettings folder = s;
    folder.folder = ctx.out_dir() / "captures";
    load_folder(folder);
    run_captures(ctx, folder);
  };
}

}  // namespace

Experiment captures_experiment() {
  Experiment e{"captures", "segmented views from a capture folder (a real sensor's, or simulate's outputs.captures), "
               "completed as bench complete completes them: sizes across views, the table, fit; truth where known",
               false, prepare_captures};
  e.uses_objects = false;
  e.simulates_scene = simulates_folder;
  return e;
}

}  // namespace symgrasp::app
