// GLSL 3.30 core sources of the renderer and their compilation. One program shades triangles
// and points (flat colour or two-sided Lambert); a second one adds a geometry shader that turns
// each line segment into a screen-aligned quad of any pixel width, because a core profile may
// refuse glLineWidth > 1.
#include <algorithm>
#include <stdexcept>
#include <string>
#include <vector>

#include "report/gl_context.hpp"

namespace symgrasp::report::detail {

const char* const kVertexShader = R"glsl(#version 330 core
layout(location = 0) in vec3 a_position;  // world, metres
layout(location = 1) in vec3 a_normal;    // world, unit (used when u_lit == 1)
layout(location = 2) in vec4 a_colour;    // 0..1
uniform mat4 u_clip_T_world;
uniform vec3 u_eye;          // camera centre, world
uniform float u_toward_eye;  // fraction of the way to the eye to move along the viewing ray
uniform float u_point_size;  // pixels
out VertexData { vec3 normal; vec4 colour; vec3 to_eye; } vs_out;
void main() {
  // Moving along the viewing ray changes depth only, never the pixel: points and lines lying on
  // a drawn surface win the depth test without shifting on screen.
  vec3 p = a_position + u_toward_eye * (u_eye - a_position);
  gl_Position = u_clip_T_world * vec4(p, 1.0);
  gl_PointSize = u_point_size;
  vs_out.normal = a_normal;
  vs_out.colour = a_colour;
  vs_out.to_eye = u_eye - p;
}
)glsl";

const char* const kLineGeometryShader = R"glsl(#version 330 core
layout(lines) in;
layout(triangle_strip, max_vertices = 4) out;
uniform vec2 u_viewport;     // pixels
uniform float u_half_width;  // pixels
in VertexData { vec3 normal; vec4 colour; vec3 to_eye; } gs_in[];
out VertexData { vec3 normal; vec4 colour; vec3 to_eye; } gs_out;
void emit(vec4 p, vec2 offset_px, int i) {
  gs_out.normal = gs_in[i].normal;
  gs_out.colour = gs_in[i].colour;
  gs_out.to_eye = gs_in[i].to_eye;
  // A window offset in pixels is an NDC offset of 2/viewport per pixel; times w in clip space,
  // so the quad keeps the segment's perspective-correct depth.
  gl_Position = p + vec4(offset_px * 2.0 / u_viewport * p.w, 0.0, 0.0);
  EmitVertex();
}
void main() {
  vec4 a = gl_in[0].gl_Position, b = gl_in[1].gl_Position;
  // Clip at the near plane (z >= -w) before the perspective divide, which is meaningless behind
  // the camera; GL's own clipper handles the other planes after this shader.
  float da = a.z + a.w, db = b.z + b.w;
  if (da < 0.0 && db < 0.0) return;
  if (da < 0.0) a = mix(a, b, da / (da - db));
  if (db < 0.0) b = mix(b, a, db / (db - da));
  vec2 sa = a.xy / a.w * 0.5 * u_viewport, sb = b.xy / b.w * 0.5 * u_viewport;
  vec2 d = sb - sa;
  float len = length(d);
  d = len > 1e-6 ? d / len : vec2(1.0, 0.0);
  vec2 n = vec2(-d.y, d.x) * u_half_width;
  d *= u_half_width;  // square caps: corners of a polyline close
  emit(a, -d + n, 0);
  emit(a, -d - n, 0);
  emit(b, d + n, 1);
  emit(b, d - n, 1);
  EndPrimitive();
}
)glsl";

const char* const kFragmentShader = R"glsl(#version 330 core
in VertexData { vec3 normal; vec4 colour; vec3 to_eye; } fs_in;
uniform int u_lit;     // 1: ambient + Lambert with the normal, two-sided
uniform int u_round;   // 1: round point sprites (discard outside the inscribed disc)
uniform vec3 u_light;  // world, unit, toward the light
out vec4 f_colour;
void main() {
  if (u_round == 1) {
    vec2 d = gl_PointCoord - vec2(0.5);
    if (dot(d, d) > 0.25) discard;
  }
  vec3 rgb = fs_in.colour.rgb;
  if (u_lit == 1) {
    vec3 n = normalize(fs_in.normal);
    if (dot(n, fs_in.to_eye) < 0.0) n = -n;  // the side facing the camera: open meshes, clouds
    rgb *= 0.35 + 0.65 * max(dot(n, u_light), 0.0);
  }
  f_colour = vec4(rgb, fs_in.colour.a);
}
)glsl";

namespace {

GLuint compile_shader(const Gl& gl, GLenum type, const char* source, const char* kind) {
  const GLuint s = gl.glCreateShader(type);
  gl.glShaderSource(s, 1, &source, nullptr);
  gl.glCompileShader(s);
  GLint ok = GL_FALSE;
  gl.glGetShaderiv(s, GL_COMPILE_STATUS, &ok);
  if (ok != GL_TRUE) {
    GLint length = 0;
    gl.glGetShaderiv(s, GL_INFO_LOG_LENGTH, &length);
    std::string log(std::size_t(std::max(length, 1)), '\0');
    gl.glGetShaderInfoLog(s, GLsizei(log.size()), nullptr, log.data());
    gl.glDeleteShader(s);
    throw std::runtime_error(std::string("report: the ") + kind + " shader does not compile: " + log.c_str());
  }
  return s;
}

}  // namespace

unsigned compile_program(const Gl& gl, const char* vertex, const char* geometry, const char* fragment) {
  std::vector<GLuint> shaders;
  try {
    shaders.push_back(compile_shader(gl, GL_VERTEX_SHADER, vertex, "vertex"));
    if (geometry) shaders.push_back(compile_shader(gl, GL_GEOMETRY_SHADER, geometry, "geometry"));
    shaders.push_back(compile_shader(gl, GL_FRAGMENT_SHADER, fragment, "fragment"));
  } catch (...) {
    for (GLuint s : shaders) gl.glDeleteShader(s);
    throw;
  }
  const GLuint p = gl.glCreateProgram();
  for (GLuint s : shaders) gl.glAttachShader(p, s);
  gl.glLinkProgram(p);
  for (GLuint s : shaders) gl.glDeleteShader(s);  // flagged; freed with the program
  GLint ok = GL_FALSE;
  gl.glGetProgramiv(p, GL_LINK_STATUS, &ok);
  if (ok != GL_TRUE) {
    GLint length = 0;
    gl.glGetProgramiv(p, GL_INFO_LOG_LENGTH, &length);
    std::string log(std::size_t(std::max(length, 1)), '\0');
    gl.glGetProgramInfoLog(p, GLsizei(log.size()), nullptr, log.data());
    gl.glDeleteProgram(p);
    throw std::runtime_error(std::string("report: a shader program does not link: ") + log.c_str());
  }
  return p;
}

}  // namespace symgrasp::report::detail
