// Renderer lifecycle: the OSMesa context, the framebuffer objects drawn into (multisampled on
// request), the camera, clearing, and reading the image back top-down.
#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "report/renderer_impl.hpp"

namespace symgrasp::report {
namespace {

constexpr int kMaxSize = 8192;

void check_size(int width, int height, int samples) {
  if (width < 1 || height < 1 || width > kMaxSize || height > kMaxSize)
    throw InputError("report::Renderer: image size " + std::to_string(width) + " x " +
                     std::to_string(height) + " px is outside 1.." + std::to_string(kMaxSize));
  if (samples < 1)
    throw InputError("report::Renderer: samples must be >= 1 (1 = no multisampling), got " +
                     std::to_string(samples));
}

ProgramUniforms uniforms_of(const detail::Gl& gl, GLuint program) {
  ProgramUniforms u;
  u.clip_T_world = gl.glGetUniformLocation(program, "u_clip_T_world");
  u.eye = gl.glGetUniformLocation(program, "u_eye");
  u.toward_eye = gl.glGetUniformLocation(program, "u_toward_eye");
  u.point_size = gl.glGetUniformLocation(program, "u_point_size");
  u.lit = gl.glGetUniformLocation(program, "u_lit");
  u.round = gl.glGetUniformLocation(program, "u_round");
  u.light = gl.glGetUniformLocation(program, "u_light");
  u.viewport = gl.glGetUniformLocation(program, "u_viewport");
  u.half_width = gl.glGetUniformLocation(program, "u_half_width");
  return u;
}

}  // namespace

Renderer::Impl::Impl(int w, int h, int s) : width(w), height(h), samples(s) {
  const detail::Gl& g = gl();
  GLint max_samples = 1;
  g.glGetIntegerv(GL_MAX_SAMPLES, &max_samples);
  if (samples > std::max(max_samples, 1))
    throw InputError("report::Renderer: " + std::to_string(samples) +
                     " samples requested, this GL (" + context.renderer() + ") offers at most " +
                     std::to_string(max_samples));
  GLint max_rb = 0;
  g.glGetIntegerv(GL_MAX_RENDERBUFFER_SIZE, &max_rb);
  if (width > max_rb || height > max_rb)
    throw std::runtime_error("report::Renderer: " + std::to_string(width) + " x " +
                             std::to_string(height) + " px exceeds GL_MAX_RENDERBUFFER_SIZE " +
                             std::to_string(max_rb));

  // Framebuffer drawn into. With samples == 1 plain renderbuffers, so that a silhouette is
  // exactly the set of pixels whose centres the geometry covers.
  g.glGenFramebuffers(1, &fbo);
  g.glGenRenderbuffers(1, &colour_rb);
  g.glGenRenderbuffers(1, &depth_rb);
  g.glBindFramebuffer(GL_FRAMEBUFFER, fbo);
  g.glBindRenderbuffer(GL_RENDERBUFFER, colour_rb);
  if (samples > 1)
    g.glRenderbufferStorageMultisample(GL_RENDERBUFFER, samples, GL_RGBA8, width, height);
  else
    g.glRenderbufferStorage(GL_RENDERBUFFER, GL_RGBA8, width, height);
  g.glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, colour_rb);
  g.glBindRenderbuffer(GL_RENDERBUFFER, depth_rb);
  if (samples > 1)
    g.glRenderbufferStorageMultisample(GL_RENDERBUFFER, samples, GL_DEPTH_COMPONENT24, width, height);
  else
    g.glRenderbufferStorage(GL_RENDERBUFFER, GL_DEPTH_COMPONENT24, width, height);
  g.glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_RENDERBUFFER, depth_rb);
  if (g.glCheckFramebufferStatus(GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE)
    throw std::runtime_error("report::Renderer: the framebuffer object is incomplete");
  if (samples > 1) {
    g.glGenFramebuffers(1, &resolve_fbo);
    g.glGenRenderbuffers(1, &resolve_rb);
    g.glBindFramebuffer(GL_FRAMEBUFFER, resolve_fbo);
    g.glBindRenderbuffer(GL_RENDERBUFFER, resolve_rb);
    g.glRenderbufferStorage(GL_RENDERBUFFER, GL_RGBA8, width, height);
    g.glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, resolve_rb);
    if (g.glCheckFramebufferStatus(GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE)
      throw std::runtime_error("report::Renderer: the resolve framebuffer object is incomplete");
    g.glBindFramebuffer(GL_FRAMEBUFFER, fbo);
  }
  detail::check_gl(g, "creating the framebuffer");

  program = detail::compile_program(g, detail::kVertexShader, nullptr, detail::kFragmentShader);
  line_program = detail::compile_program(g, detail::kVertexShader, detail::kLineGeometryShader,
                                         detail::kFragmentShader);
  program_uniforms = uniforms_of(g, program);
  line_uniforms = uniforms_of(g, line_program);

  g.glGenVertexArrays(1, &vao);
  g.glBindVertexArray(vao);
  g.glGenBuffers(1, &position_buffer);
  g.glGenBuffers(1, &normal_buffer);
  g.glGenBuffers(1, &colour_buffer);

  g.glViewport(0, 0, width, height);
  g.glEnable(GL_DEPTH_TEST);
  g.glDepthFunc(GL_LESS);
  g.glEnable(GL_PROGRAM_POINT_SIZE);  // sizes come from the vertex shader
  g.glBlendFunc(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA);
  g.glPixelStorei(GL_PACK_ALIGNMENT, 1);
  detail::check_gl(g, "setting up the renderer");
}

Renderer::Impl::~Impl() {
  try {
    context.make_current();
  } catch (...) {
    return;  // the context goes with its objects anyway
  }
  const detail::Gl& g = gl();
  g.glDeleteBuffers(1, &position_buffer);
  g.glDeleteBuffers(1, &normal_buffer);
  g.glDeleteBuffers(1, &colour_buffer);
  g.glDeleteVertexArrays(1, &vao);
  g.glDeleteProgram(program);
  g.glDeleteProgram(line_program);
  g.glDeleteFramebuffers(1, &fbo);
  g.glDeleteRenderbuffers(1, &colour_rb);
  g.glDeleteRenderbuffers(1, &depth_rb);
  if (resolve_fbo) g.glDeleteFramebuffers(1, &resolve_fbo);
  if (resolve_rb) g.glDeleteRenderbuffers(1, &resolve_rb);
}

Renderer::Renderer(int width, int height, int samples) {
  check_size(width, height, samples);
  impl_ = std::make_unique<Impl>(width, height, samples);
  set_camera(RenderCamera{});
  clear();
}

Renderer::~Renderer() = default;
Renderer::Renderer(Renderer&&) noexcept = default;
Renderer& Renderer::operator=(Renderer&&) noexcept = default;

int Renderer::width() const { return impl_->width; }
int Renderer::height() const { return impl_->height; }
int Renderer::samples() const { return impl_->samples; }
const RenderCamera& Renderer::camera() const { return impl_->camera; }

void Renderer::set_camera(const RenderCamera& camera) {
  const Intrinsics& k = camera.intrinsics;
  if (!(camera.near > 0.0 && camera.far > camera.near && std::isfinite(camera.far)))
    throw std::invalid_argument("report::Renderer::set_camera: need 0 < near < far < inf (metres)");
  if (!(k.fx > 0.0 && k.fy > 0.0) || k.width < 1 || k.height < 1)
    throw std::invalid_argument("report::Renderer::set_camera: need fx, fy > 0 and an image size >= 1 px");
  if (!camera.world_T_camera.matrix().allFinite())
    throw std::invalid_argument("report::Renderer::set_camera: the camera pose is not finite");
  impl_->camera = camera;
  impl_->clip_T_world = clip_T_world(camera, impl_->width, impl_->height).cast<float>();
  impl_->eye = camera.world_T_camera.translation().cast<float>();
  // A headlight tilted up and to the left of the view (camera frame: x right, y down, z forward;
  // the vector points from the surface toward the light), so faces square to the view are lit
  // but not flat white and neighbouring faces of a box differ.
  const Vec3 toward_light_camera = Vec3(-0.3, -0.5, -1.0).normalized();
  impl_->light = (camera.world_T_camera.linear() * toward_light_camera).normalized().cast<float>();
}

void Renderer::clear(const Colour& background) {
  impl_->context.make_current();
  const detail::Gl& g = impl_->gl();
  g.glDepthMask(GL_TRUE);  // glClear honours the depth mask
  g.glClearColor(background.r, background.g, background.b, background.a);
  g.glClearDepth(1.0);
  g.glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
  detail::check_gl(g, "clear");
}

Image<Rgb> Renderer::read() const {
  impl_->context.make_current();
  const detail::Gl& g = impl_->gl();
  const int W = impl_->width, H = impl_->height;
  if (impl_->samples > 1) {
    g.glBindFramebuffer(GL_READ_FRAMEBUFFER, impl_->fbo);
    g.glBindFramebuffer(GL_DRAW_FRAMEBUFFER, impl_->resolve_fbo);
    g.glBlitFramebuffer(0, 0, W, H, 0, 0, W, H, GL_COLOR_BUFFER_BIT, GL_NEAREST);
    g.glBindFramebuffer(GL_READ_FRAMEBUFFER, impl_->resolve_fbo);
  }
  std::vector<std::uint8_t> rgba(std::size_t(W) * H * 4);
  g.glReadPixels(0, 0, W, H, GL_RGBA, GL_UNSIGNED_BYTE, rgba.data());
  if (impl_->samples > 1) g.glBindFramebuffer(GL_FRAMEBUFFER, impl_->fbo);
  detail::check_gl(g, "read");
  Image<Rgb> image(W, H);
  for (int v = 0; v < H; ++v) {
    const std::uint8_t* row = rgba.data() + std::size_t(H - 1 - v) * W * 4;  // GL rows bottom-up
    for (int u = 0; u < W; ++u) image.at(u, v) = Rgb{row[4 * u], row[4 * u + 1], row[4 * u + 2]};
  }
  return image;
}

}  // namespace symgrasp::report
