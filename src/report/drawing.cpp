// Renderer draw calls: meshes (flat-shaded, per-face normals), points, lines and boxes. Geometry
// is converted to float vertex arrays, uploaded to stream buffers and drawn at once.
#include <cmath>
#include <stdexcept>
#include <string>

#include "report/renderer_impl.hpp"

namespace symgrasp::report {
namespace {

// Points and lines move this fraction of their distance toward the camera (2 mm at 1 m): enough
// to win the depth test against the surface they were sampled on, too little to hide behind it.
constexpr float kTowardEye = 0.002f;

void push(std::vector<float>& out, const Vec3& p) {
  out.push_back(float(p.x()));
  out.push_back(float(p.y()));
  out.push_back(float(p.z()));
}

void push(std::vector<float>& out, const Colour& c) {
  out.push_back(c.r);
  out.push_back(c.g);
  out.push_back(c.b);
  out.push_back(c.a);
}

/// The 12 outward triangles of an oriented box.
Mesh box_mesh(const Pose& world_T_box, const Vec3& h) {
  Mesh m;
  for (int i = 0; i < 8; ++i)  // bit 0: +x, bit 1: +y, bit 2: +z
    m.vertices.push_back(world_T_box * Vec3((i & 1) ? h.x() : -h.x(), (i & 2) ? h.y() : -h.y(),
                                            (i & 4) ? h.z() : -h.z()));
  // Each face as a quad, counter-clockwise seen from outside.
  static const int quads[6][4] = {{0, 4, 6, 2}, {1, 3, 7, 5},   // -x, +x
                                  {0, 1, 5, 4}, {2, 6, 7, 3},   // -y, +y
                                  {0, 2, 3, 1}, {4, 5, 7, 6}};  // -z, +z
  for (const auto& q : quads) {
    m.faces.emplace_back(q[0], q[1], q[2]);
    m.faces.emplace_back(q[0], q[2], q[3]);
  }
  return m;
}

}  // namespace

void Renderer::Impl::upload(const std::vector<float>& positions, const std::vector<float>& normals,
                            const std::vector<float>& colours, const Colour& constant) {
  const detail::Gl& g = gl();
  g.glBindVertexArray(vao);
  // Orphaning (glBufferData with new contents) lets the driver keep an earlier draw's data.
  g.glBindBuffer(GL_ARRAY_BUFFER, position_buffer);
  g.glBufferData(GL_ARRAY_BUFFER, GLsizeiptr(positions.size() * sizeof(float)), positions.data(), GL_STREAM_DRAW);
  g.glVertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, 0, nullptr);
  g.glEnableVertexAttribArray(0);
  if (normals.empty()) {
    g.glDisableVertexAttribArray(1);
    g.glVertexAttrib3f(1, 0.0f, 0.0f, 1.0f);
  } else {
    g.glBindBuffer(GL_ARRAY_BUFFER, normal_buffer);
    g.glBufferData(GL_ARRAY_BUFFER, GLsizeiptr(normals.size() * sizeof(float)), normals.data(), GL_STREAM_DRAW);
    g.glVertexAttribPointer(1, 3, GL_FLOAT, GL_FALSE, 0, nullptr);
    g.glEnableVertexAttribArray(1);
  }
  if (colours.empty()) {
    g.glDisableVertexAttribArray(2);
    g.glVertexAttrib4f(2, constant.r, constant.g, constant.b, constant.a);
  } else {
    g.glBindBuffer(GL_ARRAY_BUFFER, colour_buffer);
    g.glBufferData(GL_ARRAY_BUFFER, GLsizeiptr(colours.size() * sizeof(float)), colours.data(), GL_STREAM_DRAW);
    g.glVertexAttribPointer(2, 4, GL_FLOAT, GL_FALSE, 0, nullptr);
    g.glEnableVertexAttribArray(2);
  }
  g.glBindBuffer(GL_ARRAY_BUFFER, 0);
}

void Renderer::Impl::draw(GLenum mode, GLsizei count, const DrawStyle& style) {
  const detail::Gl& g = gl();
  const bool lines = mode == GL_LINES;
  const GLuint p = lines ? line_program : program;
  const ProgramUniforms& u = lines ? line_uniforms : program_uniforms;
  g.glUseProgram(p);
  g.glUniformMatrix4fv(u.clip_T_world, 1, GL_FALSE, clip_T_world.data());  // column-major, as Eigen
  g.glUniform3f(u.eye, eye.x(), eye.y(), eye.z());
  g.glUniform3f(u.light, light.x(), light.y(), light.z());
  g.glUniform1f(u.toward_eye, style.toward_eye);
  g.glUniform1f(u.point_size, style.point_size);
  g.glUniform1i(u.lit, style.lit ? 1 : 0);
  g.glUniform1i(u.round, style.round ? 1 : 0);
  if (lines) {
    g.glUniform2f(u.viewport, float(width), float(height));
    g.glUniform1f(u.half_width, style.half_width);
  }
  // Translucent geometry blends over what is there and leaves the depth buffer alone, so
  // whatever is drawn behind it later still shows through.
  if (style.blend) {
    g.glEnable(GL_BLEND);
    g.glDepthMask(GL_FALSE);
  } else {
    g.glDisable(GL_BLEND);
    g.glDepthMask(GL_TRUE);
  }
  g.glDrawArrays(mode, 0, count);
  g.glDepthMask(GL_TRUE);
  g.glDisable(GL_BLEND);
  detail::check_gl(g, lines ? "draw_lines" : mode == GL_POINTS ? "draw_points" : "draw_mesh");
}

void Renderer::draw_mesh(const Mesh& world_mesh, const Colour& c) {
  if (world_mesh.faces.empty()) return;
  const auto n_vertices = static_cast<long>(world_mesh.vertices.size());
  std::vector<float> positions, normals;
  positions.reserve(world_mesh.faces.size() * 9);
  normals.reserve(world_mesh.faces.size() * 9);
  for (const Eigen::Vector3i& f : world_mesh.faces) {
    for (int k = 0; k < 3; ++k)
      if (f[k] < 0 || f[k] >= n_vertices)
        throw std::invalid_argument("report::Renderer::draw_mesh: face index " + std::to_string(f[k]) +
                                    " outside the " + std::to_string(n_vertices) + " vertices");
    const Vec3& a = world_mesh.vertices[f[0]];
    const Vec3& b = world_mesh.vertices[f[1]];
    const Vec3& d = world_mesh.vertices[f[2]];
    Vec3 n = (b - a).cross(d - a);
    const double len = n.norm();
    n = len > 0.0 ? Vec3(n / len) : Vec3::UnitZ();  // a zero-area face covers no pixel anyway
    for (const Vec3* p : {&a, &b, &d}) {
      push(positions, *p);
      push(normals, n);
    }
  }
  impl_->context.make_current();
  impl_->upload(positions, normals, {}, c);
  DrawStyle style;
  style.lit = true;
  style.blend = c.a < 1.0f;
  impl_->draw(GL_TRIANGLES, GLsizei(positions.size() / 3), style);
}

void Renderer::draw_points(const std::vector<Vec3>& world_points, const Colour& c, float size_px) {
  if (world_points.empty()) return;
  if (!(size_px > 0.0f)) throw std::invalid_argument("report::Renderer::draw_points: size_px must be > 0");
  std::vector<float> positions;
  positions.reserve(world_points.size() * 3);
  for (const Vec3& p : world_points) push(positions, p);
  impl_->context.make_current();
  impl_->upload(positions, {}, {}, c);
  DrawStyle style;
  style.round = size_px >= 3.0f;  // a smaller disc would lose the pixels of off-centre points
  style.blend = c.a < 1.0f;
  style.toward_eye = kTowardEye;
  style.point_size = size_px;
  impl_->draw(GL_POINTS, GLsizei(world_points.size()), style);
}

void Renderer::draw_points(const Cloud& cloud, const std::vector<Colour>& per_point, float size_px) {
  if (per_point.size() != 1 && per_point.size() != cloud.size())
    throw std::invalid_argument("report::Renderer::draw_points: " + std::to_string(per_point.size()) +
                                " colours for " + std::to_string(cloud.size()) +
                                " points (need one per point, or one for all)");
  if (cloud.points.empty()) return;
  if (!(size_px > 0.0f)) throw std::invalid_argument("report::Renderer::draw_points: size_px must be > 0");
  std::vector<float> positions, normals, colours;
  positions.reserve(cloud.size() * 3);
  for (const Vec3& p : cloud.points) push(positions, p);
  if (cloud.has_normals()) {
    normals.reserve(cloud.size() * 3);
    for (const Vec3& n : cloud.normals) push(normals, n);
  }
  bool blend = false;
  if (per_point.size() == cloud.size() && cloud.size() > 1) {
    colours.reserve(cloud.size() * 4);
    for (const Colour& c : per_point) {
      push(colours, c);
      blend = blend || c.a < 1.0f;
    }
  } else {
    blend = per_point.front().a < 1.0f;
  }
  impl_->context.make_current();
  impl_->upload(positions, normals, colours, per_point.front());
  DrawStyle style;
  style.lit = cloud.has_normals();
  style.round = size_px >= 3.0f;
  style.blend = blend;
  style.toward_eye = kTowardEye;
  style.point_size = size_px;
  impl_->draw(GL_POINTS, GLsizei(cloud.size()), style);
}

void Renderer::draw_lines(const std::vector<std::pair<Vec3, Vec3>>& segments, const Colour& c,
                          float width_px) {
  if (segments.empty()) return;
  if (!(width_px > 0.0f)) throw std::invalid_argument("report::Renderer::draw_lines: width_px must be > 0");
  std::vector<float> positions;
  positions.reserve(segments.size() * 6);
  for (const auto& [a, b] : segments) {
    push(positions, a);
    push(positions, b);
  }
  impl_->context.make_current();
  impl_->upload(positions, {}, {}, c);
  DrawStyle style;
  style.blend = c.a < 1.0f;
  style.toward_eye = kTowardEye;
  style.half_width = 0.5f * width_px;
  impl_->draw(GL_LINES, GLsizei(segments.size() * 2), style);
}

void Renderer::draw_box(const Pose& world_T_box, const Vec3& half_extents, const Colour& c) {
  if (!(half_extents.array() > 0.0).all())
    throw std::invalid_argument("report::Renderer::draw_box: half extents must be > 0 (metres)");
  draw_mesh(box_mesh(world_T_box, half_extents), c);
}

void Renderer::draw_table(double x0, double x1, double y0, double y1, const Colour& c) {
  if (!(x0 < x1 && y0 < y1))
    throw std::invalid_argument("report::Renderer::draw_table: need x0 < x1 and y0 < y1 (metres)");
  constexpr double kThickness = 0.02;  // m; top face at z = 0 as the world frame defines
  Pose world_T_slab = Pose::Identity();
  world_T_slab.translation() = Vec3(0.5 * (x0 + x1), 0.5 * (y0 + y1), -0.5 * kThickness);
  draw_box(world_T_slab, Vec3(0.5 * (x1 - x0), 0.5 * (y1 - y0), 0.5 * kThickness), c);
}

}  // namespace symgrasp::report
