#include "bench/render/scene_renderer.h"

#include <epoxy/gl.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include "bench/render/bitmap_font.h"
#include "bench/render/gl_check.h"
#include "bench/render/mesh_data.h"

namespace deltabench::render {

namespace {

constexpr int kShadowSize = 1024;  // px, square shadow map

// ---- GL helpers ---------------------------------------------------------------------

struct GpuMesh {
  GLuint vao{0};
  GLuint vbo{0};
  GLuint ebo{0};
  GLsizei count{0};
};

// A vertex array over one new buffer of interleaved floats: attribute 0 of size0 floats,
// then attribute 1 of size1. Leaves both bound.
void MakeVertexArray(GLint size0, GLint size1, GLuint* vao, GLuint* vbo) {
  glGenVertexArrays(1, vao);
  glBindVertexArray(*vao);
  glGenBuffers(1, vbo);
  glBindBuffer(GL_ARRAY_BUFFER, *vbo);
  const auto stride = static_cast<GLsizei>(static_cast<std::size_t>(size0 + size1) * sizeof(float));
  glEnableVertexAttribArray(0);
  glVertexAttribPointer(0, size0, GL_FLOAT, GL_FALSE, stride, nullptr);
  glEnableVertexAttribArray(1);
  glVertexAttribPointer(
      1, size1, GL_FLOAT, GL_FALSE, stride,
      reinterpret_cast<const void*>(static_cast<std::size_t>(size0) * sizeof(float)));
}

GpuMesh Upload(const MeshData& data) {
  GpuMesh m;
  MakeVertexArray(3, 3, &m.vao, &m.vbo);  // position, normal
  glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(data.vertices.size() * sizeof(float)),
               data.vertices.data(), GL_STATIC_DRAW);
  glGenBuffers(1, &m.ebo);
  glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, m.ebo);
  glBufferData(GL_ELEMENT_ARRAY_BUFFER,
               static_cast<GLsizeiptr>(data.indices.size() * sizeof(std::uint32_t)),
               data.indices.data(), GL_STATIC_DRAW);
  glBindVertexArray(0);
  m.count = static_cast<GLsizei>(data.indices.size());
  return m;
}

// A 2D texture of width x height texels from `pixels` (nullptr: left undefined), sampled
// with `filter` both ways and clamped at the edges. Leaves it bound.
GLuint MakeTexture(GLint internal_format, GLsizei width, GLsizei height, GLenum format, GLenum type,
                   const void* pixels, GLint filter) {
  GLuint texture = 0;
  glGenTextures(1, &texture);
  glBindTexture(GL_TEXTURE_2D, texture);
  glTexImage2D(GL_TEXTURE_2D, 0, internal_format, width, height, 0, format, type, pixels);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, filter);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, filter);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
  return texture;
}

void DrawMesh(const GpuMesh& m) {
  glBindVertexArray(m.vao);
  glDrawElements(GL_TRIANGLES, m.count, GL_UNSIGNED_INT, nullptr);
}

// Throws, with the info log, where the compile of shader `object` (program false) or the
// link of program `object` failed, deleting the object first.
void CheckBuilt(GLuint object, bool program, const char* name) {
  GLint ok = 0;
  if (program) {
    glGetProgramiv(object, GL_LINK_STATUS, &ok);
  } else {
    glGetShaderiv(object, GL_COMPILE_STATUS, &ok);
  }
  if (ok != 0) return;
  std::array<char, 4096> log{};
  const auto size = static_cast<GLsizei>(log.size());
  if (program) {
    glGetProgramInfoLog(object, size, nullptr, log.data());
    glDeleteProgram(object);
  } else {
    glGetShaderInfoLog(object, size, nullptr, log.data());
    glDeleteShader(object);
  }
  throw std::runtime_error(std::string("render: ") + (program ? "program '" : "shader '") + name +
                           (program ? "' does not link: " : "' does not compile: ") + log.data());
}

GLuint CompileShader(GLenum type, const std::string& source, const char* name) {
  const GLuint shader = glCreateShader(type);
  const char* text = source.c_str();
  glShaderSource(shader, 1, &text, nullptr);
  glCompileShader(shader);
  CheckBuilt(shader, false, name);
  return shader;
}

GLuint LinkProgram(const std::string& vs, const std::string& gs, const std::string& fs,
                   const char* name) {
  const GLuint program = glCreateProgram();
  std::vector<GLuint> shaders{CompileShader(GL_VERTEX_SHADER, vs, name),
                              CompileShader(GL_FRAGMENT_SHADER, fs, name)};
  if (!gs.empty()) shaders.push_back(CompileShader(GL_GEOMETRY_SHADER, gs, name));
  for (GLuint s : shaders) glAttachShader(program, s);
  glLinkProgram(program);
  for (GLuint s : shaders) glDeleteShader(s);
  CheckBuilt(program, true, name);
  return program;
}

GLint Loc(GLuint program, const char* name) { return glGetUniformLocation(program, name); }

void SetMat4(GLuint p, const char* name, const Eigen::Matrix4f& m) {
  glUniformMatrix4fv(Loc(p, name), 1, GL_FALSE, m.data());
}
void SetMat3(GLuint p, const char* name, const Eigen::Matrix3f& m) {
  glUniformMatrix3fv(Loc(p, name), 1, GL_FALSE, m.data());
}
void SetVec3(GLuint p, const char* name, const Eigen::Vector3f& v) {
  glUniform3f(Loc(p, name), v.x(), v.y(), v.z());
}
void SetVec3(GLuint p, const char* name, const Eigen::Vector3d& v) {
  SetVec3(p, name, Eigen::Vector3f(v.cast<float>()));
}
void SetFloat(GLuint p, const char* name, double v) {
  glUniform1f(Loc(p, name), static_cast<float>(v));
}
void SetInt(GLuint p, const char* name, int v) { glUniform1i(Loc(p, name), v); }

// ---- shaders ------------------------------------------------------------------------

// lighting shared by the bodies and the ground; colours are sRGB in, linear inside
const char* const kLighting = R"(
uniform vec3 u_eye;
uniform vec3 u_light_dir;
uniform vec3 u_fill_dir;
uniform sampler2DShadow u_shadow;
uniform int u_shadow_on;
uniform float u_shadow_texel;
uniform vec3 u_horizon;
uniform float u_fog_distance;

const vec3 kKey = vec3(1.40, 1.35, 1.26);
const vec3 kFill = vec3(0.20, 0.22, 0.26);
const vec3 kSky = vec3(0.44, 0.49, 0.58);
const vec3 kBounce = vec3(0.21, 0.20, 0.18);

vec3 ToLinear(vec3 c) { return pow(c, vec3(2.2)); }
vec3 ToSrgb(vec3 c) { return pow(clamp(c, 0.0, 1.0), vec3(1.0 / 2.2)); }
// filmic shoulder (a fit of the ACES curve) so that highlights roll off instead of clipping
vec3 ToneMap(vec3 c) {
  c *= 1.15;
  return clamp((c * (2.51 * c + 0.03)) / (c * (2.43 * c + 0.59) + 0.14), 0.0, 1.0);
}

float ShadowFactor(vec4 light_clip) {
#ifdef DELTABENCH_UNSHADOWED
  return 1.0;  // a variant for the ground outside the shadow map's footprint
#endif
  if (u_shadow_on == 0) return 1.0;
  vec3 p = light_clip.xyz / light_clip.w * 0.5 + 0.5;
  if (p.x <= 0.0 || p.x >= 1.0 || p.y <= 0.0 || p.y >= 1.0) return 1.0;
  float ref = clamp(p.z, 0.0, 1.0);
  float sum = 0.0;
  for (int i = -2; i <= 1; ++i) {
    for (int j = -2; j <= 1; ++j) {
      vec2 o = (vec2(float(i), float(j)) + 0.5) * 2.0 * u_shadow_texel;
      sum += texture(u_shadow, vec3(p.xy + o, ref));
    }
  }
  return sum / 16.0;
}

vec3 Shade(vec3 albedo, vec3 n, vec3 p, float specular, float shadow) {
  vec3 v = normalize(u_eye - p);
  float ndl = max(dot(n, u_light_dir), 0.0);
  vec3 hemi = mix(kBounce, kSky, 0.5 + 0.5 * n.z);
  vec3 h = normalize(u_light_dir + v);
  float spec = ndl > 0.0 ? pow(max(dot(n, h), 0.0), 60.0) * specular : 0.0;
  float fill = max(dot(n, u_fill_dir), 0.0);
  float rim = pow(1.0 - max(dot(n, v), 0.0), 3.0) * 0.12;
  return albedo * (hemi + fill * kFill + kKey * ndl * shadow) + kKey * spec * shadow +
         vec3(rim);
}

// linear colour -> display sRGB, fading into the horizon with distance
vec3 Display(vec3 c, vec3 p) {
  float d = length(p - u_eye) / u_fog_distance;
  return mix(ToSrgb(ToneMap(c)), u_horizon, 1.0 - exp(-d * d));
}
)";

const char* const kBodyVs = R"(#version 330 core
layout(location = 0) in vec3 a_pos;
layout(location = 1) in vec3 a_normal;
uniform mat4 u_model;
uniform mat3 u_normal_matrix;
uniform mat4 u_view_proj;
uniform mat4 u_light_view_proj;
out vec3 v_pos;
out vec3 v_normal;
out vec4 v_light;
void main() {
  vec4 world = u_model * vec4(a_pos, 1.0);
  v_pos = world.xyz;
  v_normal = normalize(u_normal_matrix * a_normal);
  v_light = u_light_view_proj * vec4(world.xyz + v_normal * 0.0015, 1.0);
  gl_Position = u_view_proj * world;
}
)";

const char* const kBodyFsHead = R"(#version 330 core
in vec3 v_pos;
in vec3 v_normal;
in vec4 v_light;
uniform vec3 u_colour;
uniform float u_opacity;
uniform float u_specular;
uniform int u_unlit;
out vec4 frag;
)";

const char* const kBodyFsMain = R"(
void main() {
  if (u_unlit != 0) {
    frag = vec4(u_colour, 1.0);
    return;
  }
  vec3 n = normalize(v_normal);
  if (!gl_FrontFacing) n = -n;
  vec3 c = Shade(ToLinear(u_colour), n, v_pos, u_specular, ShadowFactor(v_light));
  frag = vec4(Display(c, v_pos), u_opacity);
}
)";

const char* const kDepthVs = R"(#version 330 core
layout(location = 0) in vec3 a_pos;
uniform mat4 u_model;
uniform mat4 u_light_view_proj;
void main() { gl_Position = u_light_view_proj * u_model * vec4(a_pos, 1.0); }
)";

const char* const kDepthFs = R"(#version 330 core
void main() {}
)";

const char* const kGroundVs = R"(#version 330 core
layout(location = 0) in vec3 a_pos;
uniform vec4 u_rect;  // x0, y0, x1, y1 [m]: the part of the ground this draw covers
uniform float u_ground_z;
uniform mat4 u_view_proj;
uniform mat4 u_light_view_proj;
out vec3 v_pos;
out vec4 v_light;
void main() {
  // corners picked, not interpolated, so that neighbouring parts share exact edges
  vec3 world = vec3(a_pos.x < 0.0 ? u_rect.x : u_rect.z, a_pos.y < 0.0 ? u_rect.y : u_rect.w,
                    u_ground_z);
  v_pos = world;
  v_light = u_light_view_proj * vec4(world, 1.0);
  gl_Position = u_view_proj * vec4(world, 1.0);
}
)";

const char* const kGroundFsHead = R"(#version 330 core
in vec3 v_pos;
in vec4 v_light;
uniform float u_spacing;
out vec4 frag;
)";

const char* const kGroundFsMain = R"(
void main() {
  // anti-aliased grid: distance to the nearest line in pixels; lines closer together than
  // a few pixels fade out instead of aliasing
  vec2 coord = v_pos.xy / u_spacing;
  vec2 fw = max(fwidth(coord), vec2(1e-6));
  float density = max(fw.x, fw.y);
  vec2 g = abs(fract(coord - 0.5) - 0.5) / fw;
  float minor = (1.0 - clamp(min(g.x, g.y), 0.0, 1.0)) * (1.0 - smoothstep(0.12, 0.35, density));
  vec2 gm = abs(fract(0.25 * coord - 0.5) - 0.5) / (0.25 * fw);
  float major = (1.0 - clamp(min(gm.x, gm.y) - 0.3, 0.0, 1.0)) *
                (1.0 - smoothstep(0.12, 0.35, 0.25 * density));
  float fade = clamp(1.0 - length(v_pos - u_eye) / 16.0, 0.0, 1.0);
  fade *= fade;
  vec3 albedo = ToLinear(vec3(0.74, 0.745, 0.74));
  albedo = mix(albedo, ToLinear(vec3(0.60, 0.61, 0.63)), minor * fade * 0.85);
  albedo = mix(albedo, ToLinear(vec3(0.42, 0.44, 0.48)), major * fade * 0.9);
  // Shade() for n = +z, no highlight
  vec3 ambient = kSky + max(u_fill_dir.z, 0.0) * kFill;
  vec3 key = kKey * max(u_light_dir.z, 0.0);
  vec3 c = albedo * (ambient + key * ShadowFactor(v_light));
  frag = vec4(Display(c, v_pos), 1.0);
}
)";

// sky: a full-screen strip drawn last at the far plane (only where nothing else is), its
// gradient evaluated per vertex (rows of the strip) so the fragment work is nil
const char* const kSkyVs = R"(#version 330 core
uniform mat4 u_inv_view_proj;
uniform vec3 u_eye;
uniform vec3 u_horizon;
uniform vec3 u_zenith;
uniform int u_rows;
out vec3 v_colour;
void main() {
  int row = gl_VertexID / 2;
  vec2 p = vec2(float(gl_VertexID % 2) * 2.0 - 1.0, float(row) / float(u_rows) * 2.0 - 1.0);
  vec4 far_point = u_inv_view_proj * vec4(0.0, p.y, 1.0, 1.0);  // colour per row
  vec3 dir = normalize(far_point.xyz / far_point.w - u_eye);
  v_colour = mix(u_horizon, u_zenith, smoothstep(0.0, 0.7, dir.z));
  gl_Position = vec4(p, 1.0, 1.0);
}
)";

const char* const kSkyFs = R"(#version 330 core
in vec3 v_colour;
out vec4 frag;
void main() { frag = vec4(v_colour, 1.0); }
)";

const char* const kLineVs = R"(#version 330 core
layout(location = 0) in vec3 a_pos;
layout(location = 1) in float a_arc;
uniform mat4 u_view_proj;
out float v_arc;
void main() {
  v_arc = a_arc;
  gl_Position = u_view_proj * vec4(a_pos, 1.0);
}
)";

const char* const kLineGs = R"(#version 330 core
layout(lines) in;
layout(triangle_strip, max_vertices = 4) out;
uniform vec2 u_viewport;
uniform float u_half_width;
uniform float u_extend;
in float v_arc[];
out float g_arc;
void main() {
  const float eps = 1e-3;
  vec4 a = gl_in[0].gl_Position;
  vec4 b = gl_in[1].gl_Position;
  float arc_a = v_arc[0];
  float arc_b = v_arc[1];
  if (a.w < eps && b.w < eps) return;
  if (a.w < eps) {
    float t = (eps - a.w) / (b.w - a.w);
    a = mix(a, b, t);
    arc_a = mix(arc_a, arc_b, t);
  } else if (b.w < eps) {
    float t = (eps - b.w) / (a.w - b.w);
    b = mix(b, a, t);
    arc_b = mix(arc_b, arc_a, t);
  }
  vec2 half_vp = 0.5 * u_viewport;
  vec2 d = b.xy / b.w * half_vp - a.xy / a.w * half_vp;
  float len = length(d);
  d = len > 1e-6 ? d / len : vec2(1.0, 0.0);
  vec2 n = vec2(-d.y, d.x) * u_half_width / half_vp;
  vec2 e = d * u_half_width * u_extend / half_vp;
  gl_Position = vec4(a.xy + (-e + n) * a.w, a.zw); g_arc = arc_a; EmitVertex();
  gl_Position = vec4(a.xy + (-e - n) * a.w, a.zw); g_arc = arc_a; EmitVertex();
  gl_Position = vec4(b.xy + (e + n) * b.w, b.zw); g_arc = arc_b; EmitVertex();
  gl_Position = vec4(b.xy + (e - n) * b.w, b.zw); g_arc = arc_b; EmitVertex();
  EndPrimitive();
}
)";

const char* const kLineFs = R"(#version 330 core
in float g_arc;
uniform vec3 u_colour;
uniform int u_dashed;
uniform float u_dash;
out vec4 frag;
void main() {
  if (u_dashed != 0 && fract(g_arc / u_dash) > 0.55) discard;
  frag = vec4(u_colour, 1.0);
}
)";

const char* const kTextVs = R"(#version 330 core
layout(location = 0) in vec2 a_px;
layout(location = 1) in vec2 a_uv;
uniform vec2 u_viewport;
out vec2 v_uv;
void main() {
  v_uv = a_uv;
  gl_Position = vec4(a_px.x / u_viewport.x * 2.0 - 1.0, 1.0 - a_px.y / u_viewport.y * 2.0,
                     0.0, 1.0);
}
)";

const char* const kTextFs = R"(#version 330 core
in vec2 v_uv;
uniform sampler2D u_atlas;
uniform int u_glyphs;
uniform vec4 u_colour;
out vec4 frag;
void main() {
  if (u_glyphs != 0 && texture(u_atlas, v_uv).r < 0.5) discard;
  frag = u_colour;
}
)";

// ---- draw lists ---------------------------------------------------------------------

// the round meshes come in two tessellations; a body drawn smaller than kDetailPx on
// screen (and every body in the shadow map) uses the coarse one, so that the many small
// rods and joints of the arm cost a fraction of the triangles (llvmpipe is bound by them)
enum class MeshId { kBox, kCylinder, kSphere, kCone, kCylinderCoarse, kSphereCoarse, kConeCoarse };
constexpr std::size_t kMeshCount = 7;
constexpr double kDetailPx = 24.0;  // projected bounding radius [px] above which a body is fine

MeshId Coarse(MeshId id) {
  switch (id) {
    case MeshId::kCylinder:
      return MeshId::kCylinderCoarse;
    case MeshId::kSphere:
      return MeshId::kSphereCoarse;
    case MeshId::kCone:
      return MeshId::kConeCoarse;
    default:
      return id;
  }
}

struct DrawItem {
  MeshId mesh;
  Eigen::Matrix4f model;
  Eigen::Matrix3f normal_matrix;
  Eigen::Vector3f colour;
  float opacity;
  float specular;
  bool unlit;
  bool caster;
  Eigen::Vector3d centre;  // m, for sorting and shadow bounds
  double radius;           // m, bounding radius
};

DrawItem MakeItem(MeshId mesh, const Eigen::Vector3d& p, const Eigen::Matrix3d& R,
                  const Eigen::Vector3d& scale, const Eigen::Vector3f& colour, float opacity,
                  float specular) {
  DrawItem item{};
  item.mesh = mesh;
  Eigen::Matrix4d m = Eigen::Matrix4d::Identity();
  m.topLeftCorner<3, 3>() = R * scale.asDiagonal();
  m.topRightCorner<3, 1>() = p;
  item.model = m.cast<float>();
  const Eigen::Vector3d inv = scale.cwiseMax(1e-9).cwiseInverse();
  item.normal_matrix = (R * inv.asDiagonal()).cast<float>();
  item.colour = colour;
  item.opacity = opacity;
  item.specular = specular;
  item.unlit = false;
  item.caster = opacity >= 1.0f;
  item.centre = p;
  item.radius = 0.5 * scale.norm() * (mesh == MeshId::kBox ? 1.0 : 2.0);
  return item;
}

void AddBody(const SceneBody& body, std::vector<DrawItem>* items) {
  const Eigen::Matrix3d R = body.q_W.normalized().toRotationMatrix();
  const Eigen::Vector3d& s = body.size;
  const float a = std::clamp(body.opacity, 0.0f, 1.0f);
  if (a <= 0.0f) return;
  switch (body.kind) {
    case SceneBody::Kind::kBox:
      items->push_back(MakeItem(MeshId::kBox, body.p_W, R, s, body.colour, a, body.specular));
      break;
    case SceneBody::Kind::kCylinder:
      items->push_back(MakeItem(MeshId::kCylinder, body.p_W, R, {s.x(), s.x(), s.y()}, body.colour,
                                a, body.specular));
      break;
    case SceneBody::Kind::kSphere:
      items->push_back(MakeItem(MeshId::kSphere, body.p_W, R, {s.x(), s.x(), s.x()}, body.colour, a,
                                body.specular));
      break;
    case SceneBody::Kind::kCapsule: {
      const Eigen::Vector3d axis = R.col(2) * (0.5 * s.y());
      items->push_back(MakeItem(MeshId::kCylinder, body.p_W, R, {s.x(), s.x(), s.y()}, body.colour,
                                a, body.specular));
      for (double sign : {-1.0, 1.0}) {
        items->push_back(MakeItem(MeshId::kSphere, body.p_W + sign * axis, R, {s.x(), s.x(), s.x()},
                                  body.colour, a, body.specular));
      }
      break;
    }
  }
}

void AddWindArrow(const WindArrow& w, std::vector<DrawItem>* items) {
  const double speed = w.wind_W.norm();
  const double length = std::min(w.metres_per_mps * speed, w.max_length);
  if (!(speed > 1e-9) || !(length > 1e-3)) return;
  const Eigen::Vector3d dir = w.wind_W / speed;
  const Eigen::Matrix3d R =
      Eigen::Quaterniond::FromTwoVectors(Eigen::Vector3d::UnitZ(), dir).toRotationMatrix();
  const double head = std::min(0.35 * length, 0.07);
  const double shaft = length - head;
  const double r = 0.008;
  if (shaft > 1e-4) {
    items->push_back(MakeItem(MeshId::kCylinder, w.origin_W + 0.5 * shaft * dir, R, {r, r, shaft},
                              w.colour, 1.0f, 0.4f));
  }
  items->push_back(MakeItem(MeshId::kCone, w.origin_W + shaft * dir, R, {2.6 * r, 2.6 * r, head},
                            w.colour, 1.0f, 0.4f));
}

Eigen::Matrix4f Ortho(double half, double near_clip, double far_clip) {
  Eigen::Matrix4d m = Eigen::Matrix4d::Identity();
  m(0, 0) = 1.0 / half;
  m(1, 1) = 1.0 / half;
  m(2, 2) = -2.0 / (far_clip - near_clip);
  m(2, 3) = -(far_clip + near_clip) / (far_clip - near_clip);
  return m.cast<float>();
}

const Eigen::Vector3d kLightDir = Eigen::Vector3d(-0.55, -0.35, 0.85).normalized();
const Eigen::Vector3d kFillDir = Eigen::Vector3d(0.55, 0.35, 0.35).normalized();
const Eigen::Vector3f kHorizon{0.955f, 0.960f, 0.968f};
const Eigen::Vector3f kZenith{0.74f, 0.81f, 0.90f};

// ---- one frame ----------------------------------------------------------------------

// what the passes of one frame share: the camera's matrices and the target's size
struct FrameView {
  Eigen::Matrix4d view_proj_d;
  Eigen::Matrix4f view_proj;
  Eigen::Matrix4f inv_view_proj;
  double scale;     // widths are given at 720 px
  double focal_px;  // P(1,1) * (h / 2): projected size [px] of 1 m at clip w = 1
  int width;        // px
  int height;       // px
};

FrameView MakeFrameView(const Camera& camera, int w, int h) {
  FrameView view{};
  const double aspect = static_cast<double>(w) / static_cast<double>(h);
  view.view_proj_d = camera.Projection(aspect) * camera.View();
  view.view_proj = view.view_proj_d.cast<float>();
  view.inv_view_proj = view.view_proj_d.inverse().cast<float>();
  view.scale = static_cast<double>(h) / 720.0;
  view.focal_px = camera.Projection(aspect)(1, 1) * 0.5 * static_cast<double>(h);
  view.width = w;
  view.height = h;
  return view;
}

// the bodies, the wind arrow and the markers (unlit, casting no shadow)
std::vector<DrawItem> DrawList(const Scene& scene) {
  std::vector<DrawItem> items;
  items.reserve(scene.bodies.size() * 2 + scene.markers.size() + 2);
  for (const SceneBody& body : scene.bodies) AddBody(body, &items);
  if (scene.wind) AddWindArrow(*scene.wind, &items);
  for (const Marker& marker : scene.markers) {
    DrawItem item = MakeItem(MeshId::kSphere, marker.p_W, Eigen::Matrix3d::Identity(),
                             Eigen::Vector3d::Constant(marker.radius), marker.colour, 1.0f, 0.0f);
    item.unlit = true;
    item.caster = false;
    items.push_back(item);
  }
  return items;
}

// the shadow map of one frame: off where nothing casts a shadow
struct ShadowMap {
  bool on{false};
  Eigen::Matrix4f light_view_proj{Eigen::Matrix4f::Identity()};
  double texel{0.0};
  Eigen::AlignedBox2d footprint;  // where the shadow map can darken the ground (xy, m)
};

// the light's orthographic frustum fitted to the casters' bounds
ShadowMap FitShadowMap(const std::vector<DrawItem>& items, double ground_z) {
  Eigen::AlignedBox3d bounds;
  for (const DrawItem& item : items) {
    if (!item.caster) continue;
    bounds.extend(item.centre - Eigen::Vector3d::Constant(item.radius));
    bounds.extend(item.centre + Eigen::Vector3d::Constant(item.radius));
  }
  ShadowMap shadow;
  shadow.on = !bounds.isEmpty();
  if (!shadow.on) return shadow;
  const Eigen::Vector3d c = bounds.center();
  const double r = std::max(0.5 * bounds.diagonal().norm(), 0.05);
  const double height_above = std::max(c.z() - ground_z, 0.0) + r;
  const double far_clip = 2.0 * r + height_above / kLightDir.z() + 1.0;
  const Eigen::Vector3d up =
      std::abs(kLightDir.z()) > 0.99 ? Eigen::Vector3d::UnitX() : Eigen::Vector3d::UnitZ();
  shadow.light_view_proj =
      Ortho(r, 0.01, far_clip + r) * LookAt(c + kLightDir * (r + 0.01), c, up).cast<float>();
  shadow.texel = 1.0 / kShadowSize;
  // the light frustum's square cross-section, cast along the light onto the ground
  const Eigen::Vector3d f = -kLightDir;
  const Eigen::Vector3d side = f.cross(up).normalized();
  const Eigen::Vector3d upward = side.cross(f);
  const double margin = 1.02 * r;  // the PCF kernel reaches a few texels beyond the square
  for (const double a : {-1.0, 1.0}) {
    for (const double b : {-1.0, 1.0}) {
      const Eigen::Vector3d corner = c + margin * (a * side + b * upward);
      const Eigen::Vector3d on_ground =
          corner - kLightDir * ((corner.z() - ground_z) / kLightDir.z());
      shadow.footprint.extend(on_ground.head<2>());
    }
  }
  return shadow;
}

// the uniforms of the lit programs (bodies, ground): matrices, lights, fog, shadow map
void SetLighting(GLuint p, const FrameView& view, const ShadowMap& shadow, const Camera& camera) {
  const double fog_distance = 0.45 * camera.far_clip();
  SetMat4(p, "u_view_proj", view.view_proj);
  SetMat4(p, "u_light_view_proj", shadow.light_view_proj);
  SetVec3(p, "u_eye", camera.eye());
  SetVec3(p, "u_light_dir", kLightDir);
  SetVec3(p, "u_fill_dir", kFillDir);
  SetVec3(p, "u_horizon", kHorizon);
  SetFloat(p, "u_fog_distance", fog_distance);
  SetInt(p, "u_shadow_on", shadow.on ? 1 : 0);
  SetFloat(p, "u_shadow_texel", shadow.texel);
  SetInt(p, "u_shadow", 0);
}

// the ground: a square of half size far_clip around the camera target, cut into 3 x 3
// parts at xs and ys [m]; the middle part is the shadow footprint (empty without shadows)
struct GroundParts {
  std::array<double, 4> xs;
  std::array<double, 4> ys;
};

GroundParts CutGround(const Camera& camera, const ShadowMap& shadow) {
  const double half = camera.far_clip();
  const Eigen::Vector2d lo = camera.target().head<2>() - Eigen::Vector2d::Constant(half);
  const Eigen::Vector2d hi = camera.target().head<2>() + Eigen::Vector2d::Constant(half);
  Eigen::Vector2d in_lo = lo;
  Eigen::Vector2d in_hi = lo;  // empty: no shadowed part
  if (shadow.on && !shadow.footprint.isEmpty()) {
    in_lo = shadow.footprint.min().cwiseMax(lo).cwiseMin(hi);
    in_hi = shadow.footprint.max().cwiseMax(in_lo).cwiseMin(hi);
  }
  return {{lo.x(), in_lo.x(), in_hi.x(), hi.x()}, {lo.y(), in_lo.y(), in_hi.y(), hi.y()}};
}

// the overlay's vertices (pixel position, atlas uv; two triangles a quad): the panel
// behind the text and the glyphs
struct OverlayQuads {
  std::vector<float> panel;
  std::vector<float> glyphs;
};

void AddQuadPx(std::vector<float>* v, double x0, double y0, double x1, double y1, double u0,
               double v0, double u1, double v1) {
  const double corners[6][4] = {{x0, y0, u0, v0}, {x1, y0, u1, v0}, {x1, y1, u1, v1},
                                {x0, y0, u0, v0}, {x1, y1, u1, v1}, {x0, y1, u0, v1}};
  for (const auto& c : corners) {
    for (double value : c) v->push_back(static_cast<float>(value));
  }
}

// the overlay text top-left, its font scaled with the target's height h [px]
OverlayQuads LayOutOverlay(const std::vector<std::string>& overlay, int h) {
  const int s = std::max(1, static_cast<int>(std::lround(static_cast<double>(h) / 360.0)));
  const int advance = (kGlyphWidth + 1) * s;
  const int line_height = (kGlyphHeight + 4) * s;
  const int margin = 8 * s;
  const int pad = 5 * s;
  std::size_t longest = 0;
  for (const std::string& text : overlay) longest = std::max(longest, text.size());
  OverlayQuads quads;
  const double panel_w = static_cast<double>(longest) * advance - s + 2 * pad;
  const double panel_h = static_cast<double>(overlay.size()) * line_height - 4 * s + 2 * pad;
  AddQuadPx(&quads.panel, margin, margin, margin + panel_w, margin + panel_h, 0, 0, 0, 0);
  for (std::size_t row = 0; row < overlay.size(); ++row) {
    const std::string& text = overlay[row];
    for (std::size_t k = 0; k < text.size(); ++k) {
      int code = static_cast<unsigned char>(text[k]);
      if (code < 32 || code > 126) code = '?';
      if (code == ' ') continue;
      const double x0 = margin + pad + static_cast<double>(k) * advance;
      const double y0 = margin + pad + static_cast<double>(row) * line_height;
      const double u0 = static_cast<double>(code - 32) / 95.0;
      const double u1 = static_cast<double>(code - 31) / 95.0;
      AddQuadPx(&quads.glyphs, x0, y0, x0 + kGlyphWidth * s, y0 + kGlyphHeight * s, u0, 0.0, u1,
                1.0);
    }
  }
  return quads;
}

// font atlas: 95 glyphs side by side, one texel per font pixel (255 where set)
std::vector<std::uint8_t> FontAtlas() {
  const int atlas_w = 95 * kGlyphWidth;
  std::vector<std::uint8_t> atlas(static_cast<std::size_t>(atlas_w * kGlyphHeight), 0);
  for (int g = 0; g < 95; ++g) {
    for (int row = 0; row < kGlyphHeight; ++row) {
      for (int col = 0; col < kGlyphWidth; ++col) {
        if (GlyphPixel(static_cast<char>(32 + g), col, row)) {
          atlas[static_cast<std::size_t>(row * atlas_w + g * kGlyphWidth + col)] = 255;
        }
      }
    }
  }
  return atlas;
}

}  // namespace

struct SceneRenderer::Gl {
  GLuint body_program{0};
  GLuint depth_program{0};
  GLuint ground_program{0};
  GLuint ground_unshadowed_program{0};
  GLuint sky_program{0};
  GLuint line_program{0};
  GLuint text_program{0};
  std::array<GpuMesh, kMeshCount> meshes{};
  GpuMesh quad{};
  GLuint empty_vao{0};
  GLuint line_vao{0};
  GLuint line_vbo{0};
  GLuint text_vao{0};
  GLuint text_vbo{0};
  GLuint font_texture{0};
  GLuint shadow_texture{0};
  GLuint shadow_fbo{0};

  // the passes of Draw, in the order it runs them
  void DrawShadowMap(const ShadowMap& shadow, const std::vector<DrawItem>& items) const;
  void DrawGround(const Scene& scene, const Camera& camera, const FrameView& view,
                  const ShadowMap& shadow) const;
  void DrawBody(const DrawItem& item, const FrameView& view) const;
  void DrawLines(const std::vector<Polyline>& lines, const FrameView& view) const;
  void DrawSky(const Camera& camera, const FrameView& view) const;
  void DrawTransparent(std::vector<const DrawItem*>* transparent, const Camera& camera,
                       const FrameView& view) const;
  void DrawOverlay(const std::vector<std::string>& overlay, int w, int h) const;
  void DrawTextQuads(const std::vector<float>& v, bool glyph_mode, float r, float g, float b,
                     float a) const;
};

SceneRenderer::SceneRenderer() : gl_(std::make_unique<Gl>()) {
  Gl& gl = *gl_;
  const std::string lit_head(kLighting);
  gl.body_program =
      LinkProgram(kBodyVs, "", std::string(kBodyFsHead) + lit_head + kBodyFsMain, "body");
  gl.depth_program = LinkProgram(kDepthVs, "", kDepthFs, "depth");
  gl.ground_program =
      LinkProgram(kGroundVs, "", std::string(kGroundFsHead) + lit_head + kGroundFsMain, "ground");
  // software rasterisers run both sides of a branch, so the ground outside the shadow
  // map's footprint gets its own program without the 16-tap shadow lookup
  gl.ground_unshadowed_program = LinkProgram(
      kGroundVs, "",
      std::string(kGroundFsHead) + "#define DELTABENCH_UNSHADOWED 1\n" + lit_head + kGroundFsMain,
      "ground (unshadowed)");
  gl.sky_program = LinkProgram(kSkyVs, "", kSkyFs, "sky");
  gl.line_program = LinkProgram(kLineVs, kLineGs, kLineFs, "line");
  gl.text_program = LinkProgram(kTextVs, "", kTextFs, "text");

  gl.meshes[static_cast<std::size_t>(MeshId::kBox)] = Upload(UnitBox());
  gl.meshes[static_cast<std::size_t>(MeshId::kCylinder)] = Upload(UnitCylinder(48));
  gl.meshes[static_cast<std::size_t>(MeshId::kSphere)] = Upload(UnitSphere(20, 40));
  gl.meshes[static_cast<std::size_t>(MeshId::kCone)] = Upload(UnitCone(40));
  gl.meshes[static_cast<std::size_t>(MeshId::kCylinderCoarse)] = Upload(UnitCylinder(16));
  gl.meshes[static_cast<std::size_t>(MeshId::kSphereCoarse)] = Upload(UnitSphere(8, 16));
  gl.meshes[static_cast<std::size_t>(MeshId::kConeCoarse)] = Upload(UnitCone(16));
  MeshData quad_data;
  quad_data.vertices = {-1, -1, 0, 0, 0, 1, 1, -1, 0, 0, 0, 1, 1, 1, 0, 0, 0, 1, -1, 1, 0, 0, 0, 1};
  quad_data.indices = {0, 1, 2, 0, 2, 3};
  gl.quad = Upload(quad_data);
  glGenVertexArrays(1, &gl.empty_vao);

  MakeVertexArray(3, 1, &gl.line_vao, &gl.line_vbo);  // position, arc length
  MakeVertexArray(2, 2, &gl.text_vao, &gl.text_vbo);  // pixel position, atlas uv
  glBindVertexArray(0);

  // font atlas: 95 glyphs side by side
  const int atlas_w = 95 * kGlyphWidth;
  const std::vector<std::uint8_t> atlas = FontAtlas();
  glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
  gl.font_texture =
      MakeTexture(GL_R8, atlas_w, kGlyphHeight, GL_RED, GL_UNSIGNED_BYTE, atlas.data(), GL_NEAREST);

  // shadow map
  gl.shadow_texture = MakeTexture(GL_DEPTH_COMPONENT24, kShadowSize, kShadowSize,
                                  GL_DEPTH_COMPONENT, GL_UNSIGNED_INT, nullptr, GL_LINEAR);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_COMPARE_MODE, GL_COMPARE_REF_TO_TEXTURE);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_COMPARE_FUNC, GL_LEQUAL);
  glGenFramebuffers(1, &gl.shadow_fbo);
  glBindFramebuffer(GL_FRAMEBUFFER, gl.shadow_fbo);
  glFramebufferTexture2D(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_TEXTURE_2D, gl.shadow_texture, 0);
  glDrawBuffer(GL_NONE);
  glReadBuffer(GL_NONE);
  if (glCheckFramebufferStatus(GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE) {
    throw std::runtime_error("render: shadow-map framebuffer incomplete");
  }
  glBindFramebuffer(GL_FRAMEBUFFER, 0);
  CheckGl("initialisation");
}

SceneRenderer::~SceneRenderer() {
  Gl& gl = *gl_;
  for (GLuint p :
       {gl.body_program, gl.depth_program, gl.ground_program, gl.ground_unshadowed_program,
        gl.sky_program, gl.line_program, gl.text_program}) {
    if (p != 0) glDeleteProgram(p);
  }
  std::vector<GpuMesh> all(gl.meshes.begin(), gl.meshes.end());
  all.push_back(gl.quad);
  for (GpuMesh& m : all) {
    glDeleteVertexArrays(1, &m.vao);
    glDeleteBuffers(1, &m.vbo);
    glDeleteBuffers(1, &m.ebo);
  }
  for (GLuint* vao : {&gl.empty_vao, &gl.line_vao, &gl.text_vao}) glDeleteVertexArrays(1, vao);
  for (GLuint* vbo : {&gl.line_vbo, &gl.text_vbo}) glDeleteBuffers(1, vbo);
  for (GLuint* tex : {&gl.font_texture, &gl.shadow_texture}) glDeleteTextures(1, tex);
  glDeleteFramebuffers(1, &gl.shadow_fbo);
}

void SceneRenderer::Gl::DrawShadowMap(const ShadowMap& shadow,
                                      const std::vector<DrawItem>& items) const {
  glBindFramebuffer(GL_FRAMEBUFFER, shadow_fbo);
  glViewport(0, 0, kShadowSize, kShadowSize);
  glClear(GL_DEPTH_BUFFER_BIT);
  glEnable(GL_POLYGON_OFFSET_FILL);
  glPolygonOffset(1.5f, 3.0f);
  glDisable(GL_CULL_FACE);
  glUseProgram(depth_program);
  SetMat4(depth_program, "u_light_view_proj", shadow.light_view_proj);
  for (const DrawItem& item : items) {
    if (!item.caster) continue;
    SetMat4(depth_program, "u_model", item.model);
    DrawMesh(meshes[static_cast<std::size_t>(Coarse(item.mesh))]);
  }
  glDisable(GL_POLYGON_OFFSET_FILL);
  glEnable(GL_CULL_FACE);
}

// the shadow footprint in the middle (shadowed program), the rest around it (unshadowed)
void SceneRenderer::Gl::DrawGround(const Scene& scene, const Camera& camera, const FrameView& view,
                                   const ShadowMap& shadow) const {
  const GroundParts parts = CutGround(camera, shadow);
  const std::array<double, 4>& xs = parts.xs;
  const std::array<double, 4>& ys = parts.ys;
  glDisable(GL_CULL_FACE);  // visible from below too
  for (const GLuint program : {ground_unshadowed_program, ground_program}) {
    glUseProgram(program);
    SetLighting(program, view, shadow, camera);
    SetFloat(program, "u_ground_z", scene.ground_z);
    SetFloat(program, "u_spacing", std::max(scene.grid_spacing, 1e-3));
    for (std::size_t i = 0; i < 3; ++i) {
      for (std::size_t j = 0; j < 3; ++j) {
        const bool middle = i == 1 && j == 1;
        if (middle != (program == ground_program)) continue;
        if (!(xs[i + 1] > xs[i]) || !(ys[j + 1] > ys[j])) continue;
        glUniform4f(Loc(program, "u_rect"), static_cast<float>(xs[i]), static_cast<float>(ys[j]),
                    static_cast<float>(xs[i + 1]), static_cast<float>(ys[j + 1]));
        DrawMesh(quad);
      }
    }
  }
  glEnable(GL_CULL_FACE);
}

// one body with the body program (in use, its lighting set), in the tessellation its
// size on screen asks for
void SceneRenderer::Gl::DrawBody(const DrawItem& item, const FrameView& view) const {
  SetMat4(body_program, "u_model", item.model);
  SetMat3(body_program, "u_normal_matrix", item.normal_matrix);
  SetVec3(body_program, "u_colour", item.colour);
  SetFloat(body_program, "u_opacity", item.opacity);
  SetFloat(body_program, "u_specular", item.specular);
  SetInt(body_program, "u_unlit", item.unlit ? 1 : 0);
  // projected bounding radius: radius * P(1,1) * (h / 2) / w_clip
  const Eigen::Vector4d clip = view.view_proj_d * item.centre.homogeneous();
  const double radius_px =
      clip.w() > 1e-6 ? item.radius * view.focal_px / clip.w() : std::numeric_limits<double>::max();
  DrawMesh(meshes[static_cast<std::size_t>(radius_px < kDetailPx ? Coarse(item.mesh) : item.mesh)]);
}

// a strip of segments per polyline, expanded to quads in the geometry shader
void SceneRenderer::Gl::DrawLines(const std::vector<Polyline>& lines, const FrameView& view) const {
  glUseProgram(line_program);
  SetMat4(line_program, "u_view_proj", view.view_proj);
  glUniform2f(Loc(line_program, "u_viewport"), static_cast<float>(view.width),
              static_cast<float>(view.height));
  glBindVertexArray(line_vao);
  glBindBuffer(GL_ARRAY_BUFFER, line_vbo);
  glEnable(GL_POLYGON_OFFSET_FILL);
  glPolygonOffset(-1.0f, -4.0f);
  glDisable(GL_CULL_FACE);
  std::vector<float> buffer;
  for (const Polyline& line : lines) {
    if (line.points_W.size() < 2) continue;
    buffer.clear();
    double arc = 0.0;
    for (std::size_t i = 0; i < line.points_W.size(); ++i) {
      if (i > 0) arc += (line.points_W[i] - line.points_W[i - 1]).norm();
      const Eigen::Vector3d& p = line.points_W[i];
      for (double v : {p.x(), p.y(), p.z(), arc}) buffer.push_back(static_cast<float>(v));
    }
    glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(buffer.size() * sizeof(float)),
                 buffer.data(), GL_STREAM_DRAW);
    SetVec3(line_program, "u_colour", line.colour);
    SetInt(line_program, "u_dashed", line.dashed ? 1 : 0);
    SetFloat(line_program, "u_dash", std::max(line.dash_length, 1e-4));
    SetFloat(line_program, "u_half_width",
             std::max(0.5 * static_cast<double>(line.width_px) * view.scale, 0.5));
    SetFloat(line_program, "u_extend", line.dashed ? 0.0 : 1.0);
    glDrawArrays(GL_LINE_STRIP, 0, static_cast<GLsizei>(line.points_W.size()));
  }
  glDisable(GL_POLYGON_OFFSET_FILL);
  glEnable(GL_CULL_FACE);
}

// sky where nothing was drawn (depth still at the far plane); the vertical gradient
// does not depend on x for a camera whose up vector is +z, so rows suffice
void SceneRenderer::Gl::DrawSky(const Camera& camera, const FrameView& view) const {
  constexpr int kSkyRows = 48;
  glUseProgram(sky_program);
  SetMat4(sky_program, "u_inv_view_proj", view.inv_view_proj);
  SetVec3(sky_program, "u_eye", camera.eye());
  SetVec3(sky_program, "u_horizon", kHorizon);
  SetVec3(sky_program, "u_zenith", kZenith);
  SetInt(sky_program, "u_rows", kSkyRows);
  glDepthFunc(GL_LEQUAL);
  glDepthMask(GL_FALSE);
  glDisable(GL_CULL_FACE);
  glBindVertexArray(empty_vao);
  glDrawArrays(GL_TRIANGLE_STRIP, 0, 2 * (kSkyRows + 1));
  glDepthMask(GL_TRUE);
  glDepthFunc(GL_LESS);
  glEnable(GL_CULL_FACE);
}

// the transparent bodies, far to near, blended, depth not written (the body program's
// lighting still set)
void SceneRenderer::Gl::DrawTransparent(std::vector<const DrawItem*>* transparent,
                                        const Camera& camera, const FrameView& view) const {
  std::stable_sort(
      transparent->begin(), transparent->end(), [&](const DrawItem* a, const DrawItem* b) {
        return (a->centre - camera.eye()).squaredNorm() > (b->centre - camera.eye()).squaredNorm();
      });
  glUseProgram(body_program);
  glEnable(GL_BLEND);
  glBlendFunc(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA);
  glDepthMask(GL_FALSE);
  for (const DrawItem* item : *transparent) DrawBody(*item, view);
  glDepthMask(GL_TRUE);
  glDisable(GL_BLEND);
}

// the overlay text, top-left, on a translucent panel
void SceneRenderer::Gl::DrawOverlay(const std::vector<std::string>& overlay, int w, int h) const {
  const OverlayQuads quads = LayOutOverlay(overlay, h);
  glDisable(GL_DEPTH_TEST);
  glDisable(GL_CULL_FACE);
  glEnable(GL_BLEND);
  glBlendFunc(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA);
  glUseProgram(text_program);
  glUniform2f(Loc(text_program, "u_viewport"), static_cast<float>(w), static_cast<float>(h));
  SetInt(text_program, "u_atlas", 0);
  glBindTexture(GL_TEXTURE_2D, font_texture);
  glBindVertexArray(text_vao);
  glBindBuffer(GL_ARRAY_BUFFER, text_vbo);
  DrawTextQuads(quads.panel, false, 0.08f, 0.09f, 0.11f, 0.62f);
  DrawTextQuads(quads.glyphs, true, 0.97f, 0.97f, 0.97f, 1.0f);
  glDisable(GL_BLEND);
  glEnable(GL_DEPTH_TEST);
  glEnable(GL_CULL_FACE);
}

// quads of the text program (bound, with its vertex array): glyphs from the atlas, or
// solid, in colour (r, g, b, a)
void SceneRenderer::Gl::DrawTextQuads(const std::vector<float>& v, bool glyph_mode, float r,
                                      float g, float b, float a) const {
  if (v.empty()) return;
  glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(v.size() * sizeof(float)), v.data(),
               GL_STREAM_DRAW);
  SetInt(text_program, "u_glyphs", glyph_mode ? 1 : 0);
  glUniform4f(Loc(text_program, "u_colour"), r, g, b, a);
  glDrawArrays(GL_TRIANGLES, 0, static_cast<GLsizei>(v.size() / 4));
}

void SceneRenderer::Draw(const Scene& scene, const Camera& camera, unsigned int target_fbo, int w,
                         int h) {
  const Gl& gl = *gl_;
  const FrameView view = MakeFrameView(camera, w, h);
  const std::vector<DrawItem> items = DrawList(scene);
  const ShadowMap shadow = FitShadowMap(items, scene.ground_z);
  glEnable(GL_DEPTH_TEST);
  glDepthFunc(GL_LESS);
  glEnable(GL_CULL_FACE);
  glCullFace(GL_BACK);
  if (shadow.on) gl.DrawShadowMap(shadow, items);

  // main pass
  glBindFramebuffer(GL_FRAMEBUFFER, static_cast<GLuint>(target_fbo));
  glViewport(0, 0, w, h);
  glClearColor(kHorizon.x(), kHorizon.y(), kHorizon.z(), 1.0f);
  glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
  glActiveTexture(GL_TEXTURE0);
  glBindTexture(GL_TEXTURE_2D, gl.shadow_texture);
  if (scene.ground) gl.DrawGround(scene, camera, view, shadow);

  glUseProgram(gl.body_program);
  SetLighting(gl.body_program, view, shadow, camera);
  std::vector<const DrawItem*> transparent;
  for (const DrawItem& item : items) {
    if (item.opacity < 1.0f) {
      transparent.push_back(&item);
    } else {
      gl.DrawBody(item, view);
    }
  }
  if (!scene.lines.empty()) gl.DrawLines(scene.lines, view);
  gl.DrawSky(camera, view);
  if (!transparent.empty()) gl.DrawTransparent(&transparent, camera, view);
  if (!scene.overlay.empty()) gl.DrawOverlay(scene.overlay, w, h);
  glBindVertexArray(0);
  CheckGl("render");
}

}  // namespace deltabench::render
