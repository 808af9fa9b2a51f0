// The OSMesa context: creation as OpenGL 3.3 core, GL entry points through OSMesaGetProcAddress,
// and the start-up check that GL answers at all (docs/BUILDING.md, pitfall 4).
#include "report/gl_context.hpp"

#include <cstdio>
#include <stdexcept>

namespace symgrasp::report::detail {
namespace {

// The context this thread made current last through make_current. OSMesaGetCurrentContext alone
// is not enough: a context created after another was destroyed may reuse its address.
thread_local const GlContext* t_current = nullptr;

std::string gl_string(const Gl& gl, GLenum name) {
  const GLubyte* s = gl.glGetString(name);
  return s ? reinterpret_cast<const char*>(s) : std::string();
}

}  // namespace

GlContext::GlContext() : window_(4, 0) {
  const int attributes[] = {OSMESA_FORMAT, OSMESA_RGBA,
                            OSMESA_DEPTH_BITS, 0,  // depth lives in the renderer's framebuffer
                            OSMESA_STENCIL_BITS, 0,
                            OSMESA_ACCUM_BITS, 0,
                            OSMESA_PROFILE, OSMESA_CORE_PROFILE,
                            OSMESA_CONTEXT_MAJOR_VERSION, 3,
                            OSMESA_CONTEXT_MINOR_VERSION, 3,
                            0};
  context_ = OSMesaCreateContextAttribs(attributes, nullptr);
  if (!context_)
    throw std::runtime_error(
        "report: OSMesaCreateContextAttribs could not create an OpenGL 3.3 core-profile context "
        "(is libOSMesa from Mesa >= 12 with llvmpipe installed?)");
  if (!OSMesaMakeCurrent(context_, window_.data(), GL_UNSIGNED_BYTE, 1, 1)) {
    OSMesaDestroyContext(context_);
    throw std::runtime_error("report: OSMesaMakeCurrent failed for a new OSMesa context");
  }
  t_current = this;

  std::string missing;
#define SYMGRASP_GL_LOAD(name)                                                   \
  gl_.name = reinterpret_cast<decltype(&::name)>(OSMesaGetProcAddress(#name)); \
  if (!gl_.name) missing += std::string(missing.empty() ? "" : ", ") + #name;
  SYMGRASP_GL_FUNCTIONS(SYMGRASP_GL_LOAD)
#undef SYMGRASP_GL_LOAD
  if (!missing.empty()) {
    OSMesaDestroyContext(context_);
    t_current = nullptr;
    throw std::runtime_error("report: OSMesaGetProcAddress found no GL entry point for " + missing);
  }

  version_ = gl_string(gl_, GL_VERSION);
  renderer_ = gl_string(gl_, GL_RENDERER);
  if (version_.empty()) {
    OSMesaDestroyContext(context_);
    t_current = nullptr;
    throw std::runtime_error(
        "report: glGetString(GL_VERSION) returned null after making the OSMesa context current: "
        "GL calls do not reach OSMesa (a system libGL/libOpenGL linked ahead of libOSMesa? "
        "docs/BUILDING.md, pitfall 4)");
  }
}

GlContext::~GlContext() {
  if (t_current == this) t_current = nullptr;
  OSMesaDestroyContext(context_);
}

void GlContext::make_current() const {
  if (t_current == this && OSMesaGetCurrentContext() == context_) return;
  if (!OSMesaMakeCurrent(context_, window_.data(), GL_UNSIGNED_BYTE, 1, 1))
    throw std::runtime_error("report: OSMesaMakeCurrent failed");
  t_current = this;
}

void check_gl(const Gl& gl, const char* what) {
  const GLenum e = gl.glGetError();
  if (e == GL_NO_ERROR) return;
  char code[16];
  std::snprintf(code, sizeof code, "0x%04x", unsigned(e));
  throw std::runtime_error(std::string("report: ") + what + ": GL error " + code);
}

}  // namespace symgrasp::report::detail
