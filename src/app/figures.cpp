// The experiments' 3-D figures: one OSMesa renderer per thread (a Renderer is not thread-safe and
// its context is cheap to keep), a camera from the robot's side.
#include "app/figures.hpp"

#include <memory>

namespace symgrasp::app {

Image<report::Rgb> render_scene(const SceneFigure& f) {
  thread_local std::unique_ptr<report::Renderer> renderer;
  if (!renderer || renderer->width() != f.width || renderer->height() != f.height)
    renderer = std::make_unique<report::Renderer>(f.width, f.height, 4);
  report::Renderer& r = *renderer;
  const Vec3 direction = f.direction.normalized();
  const double distance = std::max(0.15, 4.0 * f.radius);
  r.set_camera(report::RenderCamera::looking_at(f.focus + distance * direction, f.focus, f.width, f.height, 35.0));
  r.clear({1.0f, 1.0f, 1.0f, 1.0f});
  if (f.table) {
    const double s = std::max(0.25, 3.0 * f.radius);
    r.draw_table(f.focus.x() - s, f.focus.x() + s, f.focus.y() - s, f.focus.y() + s, colours::table);
  }
  for (const auto& [box, c] : f.boxes) r.draw_box(box.first, box.second, c);
  for (const auto& [pts, c] : f.points) r.draw_points(pts, c, 3.0f);
  for (const auto& [segs, c] : f.lines) r.draw_lines(segs, c, 2.0f);
  // Opaque meshes before translucent ones (translucent geometry does not write depth).
  for (const auto& [m, c] : f.meshes)
    if (c.a >= 1.0f) r.draw_mesh(m, c);
  for (const auto& [m, c] : f.meshes)
    if (c.a < 1.0f) r.draw_mesh(m, c);
  return r.read();
}

}  // namespace symgrasp::app
