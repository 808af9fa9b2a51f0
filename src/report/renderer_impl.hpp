// Internal to src/report: the state behind Renderer (shared by renderer.cpp, which owns the
// context, framebuffers and camera, and drawing.cpp, which uploads and draws geometry).
#pragma once

#include <vector>

#include "report/gl_context.hpp"
#include "report/report.hpp"

namespace symgrasp::report {

/// Uniform locations of one program (-1 where the program has no such uniform).
struct ProgramUniforms {
  GLint clip_T_world = -1, eye = -1, toward_eye = -1, point_size = -1;
  GLint lit = -1, round = -1, light = -1, viewport = -1, half_width = -1;
};

/// How one draw call shades its geometry.
struct DrawStyle {
  bool lit = false;          ///< Lambert with the normals (else flat colour)
  bool round = false;        ///< round point sprites
  bool blend = false;        ///< some alpha < 1: blend, keep depth
  float toward_eye = 0.0f;   ///< fraction of the distance to the eye to move vertices
  float point_size = 1.0f;   ///< pixels
  float half_width = 1.0f;   ///< lines: pixels
};

struct Renderer::Impl {
  detail::GlContext context;  // first member: created first, destroyed last
  int width = 0, height = 0, samples = 1;
  RenderCamera camera;
  Eigen::Matrix4f clip_T_world = Eigen::Matrix4f::Identity();
  Eigen::Vector3f eye = Eigen::Vector3f::Zero();    // camera centre, world
  Eigen::Vector3f light = Eigen::Vector3f::UnitZ(); // world, unit, toward the light

  GLuint program = 0, line_program = 0;
  ProgramUniforms program_uniforms, line_uniforms;
  GLuint vao = 0;
  GLuint position_buffer = 0, normal_buffer = 0, colour_buffer = 0;
  GLuint fbo = 0, colour_rb = 0, depth_rb = 0;  // drawn into; multisampled when samples > 1
  GLuint resolve_fbo = 0, resolve_rb = 0;       // samples > 1: resolved into before reading

  Impl(int width, int height, int samples);
  ~Impl();

  const detail::Gl& gl() const { return context.gl(); }

  /// Uploads vertex arrays: positions (xyz per vertex), normals (same count, or empty: constant
  /// +z), colours (rgba per vertex, or empty: `constant` for all).
  void upload(const std::vector<float>& positions, const std::vector<float>& normals,
              const std::vector<float>& colours, const Colour& constant);
  /// Draws `count` vertices as `mode` (GL_TRIANGLES, GL_POINTS or GL_LINES) with `style`.
  void draw(GLenum mode, GLsizei count, const DrawStyle& style);
};

}  // namespace symgrasp::report
