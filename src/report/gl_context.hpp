// Internal to src/report: the OSMesa context and the table of GL entry points the renderer uses.
// Every entry point is fetched through OSMesaGetProcAddress rather than called by its exported
// name: if a system libGL (glvnd) ever gets into the process ahead of libOSMesa, the exported
// names would bind to it and render black with no error (docs/BUILDING.md, pitfall 4); the pointers
// from OSMesa always dispatch to the OSMesa context.
#pragma once

#define GL_GLEXT_PROTOTYPES 1  // prototypes only feed decltype below; nothing calls them by name
#include <GL/osmesa.h>         // includes GL/gl.h and GL/glext.h

#include <string>
#include <vector>

namespace symgrasp::report::detail {

// X-macro list of the entry points used (GL 1.0 to 3.3 core).
#define SYMGRASP_GL_FUNCTIONS(X)                                                                  \
  X(glGetString) X(glGetError) X(glGetIntegerv) X(glViewport) X(glEnable) X(glDisable)            \
  X(glClearColor) X(glClearDepth) X(glClear) X(glBlendFunc) X(glDepthMask) X(glDepthFunc)         \
  X(glReadPixels) X(glPixelStorei) X(glFinish) X(glDrawArrays)                                    \
  X(glCreateShader) X(glShaderSource) X(glCompileShader) X(glGetShaderiv) X(glGetShaderInfoLog)   \
  X(glDeleteShader) X(glCreateProgram) X(glAttachShader) X(glLinkProgram) X(glGetProgramiv)       \
  X(glGetProgramInfoLog) X(glDeleteProgram) X(glUseProgram) X(glGetUniformLocation)               \
  X(glUniformMatrix4fv) X(glUniform1f) X(glUniform1i) X(glUniform2f) X(glUniform3f)               \
  X(glGenVertexArrays) X(glBindVertexArray) X(glDeleteVertexArrays) X(glGenBuffers)               \
  X(glBindBuffer) X(glBufferData) X(glDeleteBuffers) X(glVertexAttribPointer)                     \
  X(glEnableVertexAttribArray) X(glDisableVertexAttribArray) X(glVertexAttrib3f)                  \
  X(glVertexAttrib4f) X(glGenFramebuffers) X(glBindFramebuffer) X(glDeleteFramebuffers)           \
  X(glFramebufferRenderbuffer) X(glCheckFramebufferStatus) X(glGenRenderbuffers)                  \
  X(glBindRenderbuffer) X(glRenderbufferStorage) X(glRenderbufferStorageMultisample)              \
  X(glDeleteRenderbuffers) X(glBlitFramebuffer)

/// GL entry points as function pointers (members named like the GL functions).
struct Gl {
#define SYMGRASP_GL_MEMBER(name) decltype(&::name) name = nullptr;
  SYMGRASP_GL_FUNCTIONS(SYMGRASP_GL_MEMBER)
#undef SYMGRASP_GL_MEMBER
};

/// An OSMesa 3.3 core-profile context with a tiny window buffer: the renderer draws into its own
/// framebuffer objects, so the window buffer only has to exist for OSMesaMakeCurrent.
class GlContext {
 public:
  /// Creates the context, makes it current, loads `gl()` and checks glGetString(GL_VERSION).
  /// Throws std::runtime_error naming what failed.
  GlContext();
  ~GlContext();
  GlContext(const GlContext&) = delete;
  GlContext& operator=(const GlContext&) = delete;

  /// Makes this context current on the calling thread (cheap when it already is).
  void make_current() const;
  const Gl& gl() const { return gl_; }
  /// GL_VERSION and GL_RENDERER as reported at start-up.
  const std::string& version() const { return version_; }
  const std::string& renderer() const { return renderer_; }

 private:
  OSMesaContext context_ = nullptr;
  mutable std::vector<unsigned char> window_;  // 1 × 1 RGBA; OSMesa writes into it
  Gl gl_;
  std::string version_, renderer_;
};

/// Throws std::runtime_error("report: <what>: GL error 0x...") if glGetError reports one.
void check_gl(const Gl& gl, const char* what);

/// Compiles and links a program from vertex, optional geometry (nullptr = none) and fragment
/// sources; throws std::runtime_error with the info log on failure.
unsigned compile_program(const Gl& gl, const char* vertex, const char* geometry, const char* fragment);

/// GLSL sources (shaders.cpp).
extern const char* const kVertexShader;
extern const char* const kLineGeometryShader;
extern const char* const kFragmentShader;

}  // namespace symgrasp::report::detail
