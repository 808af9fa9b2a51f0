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

/// The perceived View that covers most pixels of scene object `object_id` in the clean render's id
/// image (ground truth used only to say which cluster is the object under test); nullptr if none.
const View* object_view(const perception::Perception& seen, const Image<int>& object_id, int id);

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
