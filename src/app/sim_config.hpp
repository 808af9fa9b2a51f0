// Internal: config sections shared by the experiments that simulate a sensor (camera, sensor,
// cut, perception, clutter). Each reader documents its keys and defaults as it reads them.
#pragma once

#include "app/app.hpp"
#include "perception/perception.hpp"
#include "sim/sim.hpp"

namespace symgrasp::app {

/// `camera:` intrinsics, structured-light constants, range and pose (position + look_at).
sim::KinectCamera read_camera(const io::ConfigSection& config);
/// `sensor:` noise model and each sensor effect.
sim::SensorOptions read_sensor(const io::ConfigSection& config);
/// `cut:` the paper's synthetic partial-view protocol.
sim::CutOptions read_cut(const io::ConfigSection& config);
/// `perception:` table RANSAC, clustering, normals, downsampling.
perception::PerceptionOptions read_perception(const io::ConfigSection& config);
/// `perception.normal_neighbours`: `auto` (the default, perception::kNeighboursFromCloud) or k in 3-1000.
int read_normal_neighbours(const io::ConfigSection& perception);

/// The perceived View that covers most pixels of scene object `object_id` in the clean render's id
/// image (ground truth used only to say which cluster is the object under test); nullptr if none.
const View* object_view(const perception::Perception& seen, const Image<int>& object_id, int id);

/// The whitespace-separated numbers of a small text file (at most 4096 bytes): exactly `count`
/// finite values, else an InputError starting with `what` (the file, or the option and the file)
/// and saying what was `expected`.
std::vector<double> read_number_file(const fs::path& path, std::size_t count, const std::string& what,
                                     const std::string& expected);

/// "NAME_LOCATION_tTRIAL": the stem of a trial's files.
std::string trial_stem(const ExperimentContext& ctx, const TrialSpec& t);

/// `outputs:` files that let `bench complete` repeat a trial's completion on the same View.
struct FrameOutputs {
  /// Write each trial's input: frames/STEM_depth.tiff and STEM_camera.txt for a depth frame
  /// (`bench complete --scene ... --camera-pose ...`), views/STEM.ply (double precision, with
  /// normals), STEM_table.txt and STEM_viewpoint.txt for a cloud (`bench complete --cloud ...`).
  bool write = false;
};
FrameOutputs read_frame_outputs(const io::ConfigSection& config);
/// frames/STEM_depth.tiff (float metres, exact) and frames/STEM_camera.txt (world_T_camera, 4 x 4).
void write_frame(ExperimentContext& ctx, const std::string& stem, const Image<float>& depth, const sim::KinectCamera& camera);
/// views/STEM.ply (double precision), views/STEM_table.txt (a b c d), views/STEM_viewpoint.txt.
void write_view(ExperimentContext& ctx, const std::string& stem, const View& view);

/// One clutter object of `clutter:` (dataset reference and where it stands).
struct ClutterSpec {
  std::string object;  ///< dataset reference, e.g. household/soup_can
  TableLocation location;
};
std::vector<ClutterSpec> read_clutter(const io::ConfigSection& config);
/// Loads the clutter meshes (InputError on bad references or files).
std::vector<LoadedObject> load_clutter(const std::vector<ClutterSpec>& clutter, const ObjectResolver& resolver,
                                       const fs::path& mesh_cache);

}  // namespace symgrasp::app
