// Internal: rendering the experiments' figures (one offscreen renderer per thread) and the
// cameras they are seen from.
#pragma once

#include <string>
#include <utility>
#include <vector>

#include "app/app.hpp"

namespace symgrasp::app {

/// What one 3-D figure shows, world frame.
struct SceneFigure {
  std::vector<std::pair<Mesh, report::Colour>> meshes;  ///< opaque ones first, translucent after
  std::vector<std::pair<std::vector<Vec3>, report::Colour>> points;
  std::vector<std::pair<std::pair<Pose, Vec3>, report::Colour>> boxes;  ///< (world_T_box, half extents)
  std::vector<std::pair<std::vector<std::pair<Vec3, Vec3>>, report::Colour>> lines;
  bool table = true;          ///< the table top around the focus
  Vec3 focus = Vec3::Zero();  ///< what the camera looks at, m
  double radius = 0.1;        ///< size of what must fit in the view, m
  /// From the focus toward the camera: behind the table edge, above, a little to the robot's left.
  Vec3 direction = Vec3(-0.75, 0.3, 0.6);
  int width = 1024, height = 768;
};

/// Renders a SceneFigure from the robot's side, above and a little to the left of the focus.
Image<report::Rgb> render_scene(const SceneFigure& figure);

/// The colours every figure uses for the same things.
namespace colours {
inline const report::Colour truth{0.55f, 0.75f, 0.55f, 0.45f};       ///< ground truth, translucent green
inline const report::Colour completion{0.95f, 0.55f, 0.15f, 0.75f};  ///< completion, orange
inline const report::Colour observed{0.15f, 0.35f, 0.85f, 1.0f};     ///< observed points, blue
inline const report::Colour mirrored{0.85f, 0.2f, 0.6f, 1.0f};       ///< mirrored points, magenta
inline const report::Colour clutter{0.6f, 0.6f, 0.6f, 1.0f};         ///< other objects, grey
inline const report::Colour table{0.85f, 0.8f, 0.7f, 1.0f};          ///< the table top
inline const report::Colour gripper{0.2f, 0.2f, 0.25f, 1.0f};        ///< the executed grasp's gripper
inline const report::Colour grasp_lines{0.1f, 0.55f, 0.25f, 1.0f};   ///< closing lines of planned grasps
}  // namespace colours

}  // namespace symgrasp::app
