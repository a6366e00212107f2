// The llvmpipe peer: EGL surfaceless context, the reference images' meshes, a frame's draw.
#include "bench/peer/gl_peer.hpp"

#define GL_GLEXT_PROTOTYPES 1
#define EGL_EGLEXT_PROTOTYPES 1
#include <EGL/egl.h>
#include <EGL/eglext.h>
#include <GL/gl.h>
#include <GL/glext.h>
#include <dlfcn.h>
#include <fmt/format.h>
#include <link.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <string>
#include <vector>

#include "model/ibrw/box.hpp"
#include "model/ibrw/warp.hpp"
#include "model/ibrw/warpbuffer.hpp"

namespace we::peer {

namespace {

constexpr const char* kVertexShader = R"(#version 330 core
layout(location = 0) in vec3 uvd;    // reference pixel centre (u, v) and disparity d = 1/z (0: sky)
layout(location = 1) in vec4 color;  // 8-bit linear RGB
uniform mat3 A;                      // h = A (u, v, 1) + d b, in render-target pixels
uniform vec3 b;
uniform vec2 size;                   // render target, pixels
uniform float hither;
out vec3 RGB_OUT;
void main() {
  vec3 h = A * vec3(uvd.xy, 1.0) + uvd.z * b;
  // x_ndc = 2 x / W - 1, y_ndc = 1 - 2 y / H (image v is down), depth = hither d / h.z = hither / z:
  // the clip test 0 <= z_clip <= w is the hither test h.z >= hither d.
  gl_Position = vec4(2.0 * h.x / size.x - h.z, h.z - 2.0 * h.y / size.y, hither * uvd.z, h.z);
  RGB_OUT = color.rgb;
}
)";

// The kernels' per-frame disocclusion rule, for the edge-rule variant: a triangle with a corner
// behind the hither plane, or a warped edge longer than max_edge render-target pixels (Chebyshev),
// is dropped.
constexpr const char* kGeometryShader = R"(#version 330 core
layout(triangles) in;
layout(triangle_strip, max_vertices = 3) out;
in vec3 vs_rgb[];
out vec3 rgb;
uniform vec2 size;
uniform float max_edge;
void main() {
  vec2 p[3];
  for (int k = 0; k < 3; ++k) {
    vec4 c = gl_in[k].gl_Position;
    if (!(c.w > 0.0) || c.z > c.w) return;
    p[k] = (c.xy / c.w) * 0.5 * size;
  }
  vec2 e0 = abs(p[1] - p[0]), e1 = abs(p[2] - p[1]), e2 = abs(p[0] - p[2]);
  if (max(max(max(e0.x, e0.y), max(e1.x, e1.y)), max(e2.x, e2.y)) > max_edge) return;
  for (int k = 0; k < 3; ++k) {
    gl_Position = gl_in[k].gl_Position;
    rgb = vs_rgb[k];
    EmitVertex();
  }
  EndPrimitive();
}
)";

std::string vertex_shader(const char* rgb_out) {
  std::string s = kVertexShader;
  for (std::size_t at; (at = s.find("RGB_OUT")) != std::string::npos;) s.replace(at, 7, rgb_out);
  return s;
}

constexpr const char* kFragmentShader = R"(#version 330 core
in vec3 rgb;
out vec4 frag;
void main() { frag = vec4(rgb, 1.0); }
)";

struct Vertex {
  float u, v, d;
  std::uint8_t rgba[4];
};
static_assert(sizeof(Vertex) == 16, "vertex layout");

std::uint8_t to_byte(float c) { return std::uint8_t(std::clamp(c, 0.0f, 1.0f) * 255.0f + 0.5f); }

unsigned compile(GLenum kind, const std::string& source) {
  const GLuint s = glCreateShader(kind);
  const char* text = source.c_str();
  glShaderSource(s, 1, &text, nullptr);
  glCompileShader(s);
  GLint ok = 0;
  glGetShaderiv(s, GL_COMPILE_STATUS, &ok);
  if (!ok) {
    char log[1024] = {};
    glGetShaderInfoLog(s, sizeof log, nullptr, log);
    throw GlError(fmt::format("peer: shader does not compile: {}", log));
  }
  return s;
}

}  // namespace

struct GlPeer::Mesh {
  int width = 0, height = 0;
  ibrw::Camera camera;
  GLuint vao = 0, vbo = 0, ibo = 0;
  std::vector<ibrw::TileCoord> tiles;       // row-major
  std::vector<ibrw::TileFrustum> frusta;    // per tile, reference-only: made once
  std::vector<std::uint32_t> first, count;  // per tile, its triangles' indices in the index buffer
  std::vector<int> samples;                 // per tile
};

GlPeer::GlPeer(int width, int height, const ibrw::KernelParams& params)
    : width_(width), height_(height), params_(params) {
  make_context();
  plain_ = make_program(false);
  edges_ = make_program(true);
  x2_ = make_target(2, 0);
  msaa4_ = make_target(1, 4);
  glGenRenderbuffers(1, &rb_out_);
  glBindRenderbuffer(GL_RENDERBUFFER, rb_out_);
  glRenderbufferStorage(GL_RENDERBUFFER, GL_RGBA8, width_, height_);
  glGenFramebuffers(1, &fbo_out_);
  glBindFramebuffer(GL_FRAMEBUFFER, fbo_out_);
  glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, rb_out_);
  if (glCheckFramebufferStatus(GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE)
    throw GlError("peer: output target incomplete");
  glClipControl(GL_LOWER_LEFT, GL_ZERO_TO_ONE);
  glEnable(GL_DEPTH_TEST);
  glDepthFunc(GL_GEQUAL);  // window depth is hither / z: larger is nearer; sky (0) passes the cleared 0
  glDisable(GL_CULL_FACE);
  glEnable(GL_MULTISAMPLE);  // affects only the multisampled target
  if (glGetError() != GL_NO_ERROR) throw GlError("peer: setting up the render targets failed");
}

GlPeer::~GlPeer() {
  clear_images();
  for (Target* t : {&x2_, &msaa4_}) {
    glDeleteRenderbuffers(1, &t->color);
    glDeleteRenderbuffers(1, &t->depth);
    glDeleteFramebuffers(1, &t->fbo);
  }
  glDeleteRenderbuffers(1, &rb_out_);
  glDeleteFramebuffers(1, &fbo_out_);
  glDeleteProgram(plain_.id);
  glDeleteProgram(edges_.id);
  auto dpy = static_cast<EGLDisplay>(display_);
  eglMakeCurrent(dpy, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
  eglDestroyContext(dpy, static_cast<EGLContext>(context_));
  eglTerminate(dpy);
}

void GlPeer::clear_images() {
  for (auto& m : meshes_) {
    glDeleteVertexArrays(1, &m->vao);
    glDeleteBuffers(1, &m->vbo);
    glDeleteBuffers(1, &m->ibo);
  }
  meshes_.clear();
}

namespace {
// Keeps every shared object loaded so far mapped until the process exits: Mesa loads its driver
// (llvmpipe) while the context is made and unloads it at exit, and once its data is unmapped
// LeakSanitizer calls the blocks only that data pointed to leaked (112 bytes). Names first, then
// dlopen: the loader's list is not walked while it is opened again.
void pin_loaded_objects() {
  std::vector<std::string> names;
  dl_iterate_phdr(
      [](dl_phdr_info* info, std::size_t, void* out) {
        if (info->dlpi_name && *info->dlpi_name)
          static_cast<std::vector<std::string>*>(out)->emplace_back(info->dlpi_name);
        return 0;
      },
      &names);
  for (const std::string& n : names) dlopen(n.c_str(), RTLD_NOW | RTLD_NOLOAD | RTLD_NODELETE);  // never closed
}
}  // namespace

void GlPeer::make_context() {
  // Mesa's software rasterizer, llvmpipe, even where a GPU is present (the caller's choice wins).
  ::setenv("LIBGL_ALWAYS_SOFTWARE", "1", 0);
  ::setenv("GALLIUM_DRIVER", "llvmpipe", 0);
  EGLDisplay dpy = eglGetPlatformDisplay(EGL_PLATFORM_SURFACELESS_MESA, EGL_DEFAULT_DISPLAY, nullptr);
  if (dpy == EGL_NO_DISPLAY) throw GlError("peer: no EGL surfaceless display (is Mesa's libegl-mesa0 installed?)");
  EGLint major = 0, minor = 0;
  if (!eglInitialize(dpy, &major, &minor)) throw GlError("peer: eglInitialize failed on the surfaceless platform");
  display_ = dpy;
  if (!eglBindAPI(EGL_OPENGL_API)) throw GlError("peer: EGL has no desktop OpenGL");
  const EGLint attribs[] = {
      EGL_CONTEXT_MAJOR_VERSION,           4,       EGL_CONTEXT_MINOR_VERSION, 5, EGL_CONTEXT_OPENGL_PROFILE_MASK,
      EGL_CONTEXT_OPENGL_CORE_PROFILE_BIT, EGL_NONE};
  EGLContext ctx = eglCreateContext(dpy, EGL_NO_CONFIG_KHR, EGL_NO_CONTEXT, attribs);
  if (ctx == EGL_NO_CONTEXT)
    throw GlError(fmt::format("peer: no OpenGL 4.5 core context (EGL error 0x{:x})", eglGetError()));
  context_ = ctx;
  if (!eglMakeCurrent(dpy, EGL_NO_SURFACE, EGL_NO_SURFACE, ctx))
    throw GlError("peer: eglMakeCurrent without a surface failed");
  pin_loaded_objects();
  const char* r = reinterpret_cast<const char*>(glGetString(GL_RENDERER));
  renderer_ = r ? r : "";
  if (renderer_.find("llvmpipe") == std::string::npos)
    throw GlError(fmt::format("peer: the renderer is '{}', not llvmpipe", renderer_));
}

GlPeer::Program GlPeer::make_program(bool edge_rule) {
  std::vector<GLuint> shaders{compile(GL_VERTEX_SHADER, vertex_shader(edge_rule ? "vs_rgb" : "rgb")),
                              compile(GL_FRAGMENT_SHADER, kFragmentShader)};
  if (edge_rule) shaders.push_back(compile(GL_GEOMETRY_SHADER, kGeometryShader));
  Program p;
  p.id = glCreateProgram();
  for (GLuint sh : shaders) glAttachShader(p.id, sh);
  glLinkProgram(p.id);
  for (GLuint sh : shaders) glDeleteShader(sh);
  GLint ok = 0;
  glGetProgramiv(p.id, GL_LINK_STATUS, &ok);
  if (!ok) throw GlError("peer: shader program does not link");
  p.a = glGetUniformLocation(p.id, "A");
  p.b = glGetUniformLocation(p.id, "b");
  p.size = glGetUniformLocation(p.id, "size");
  p.hither = glGetUniformLocation(p.id, "hither");
  p.max_edge = glGetUniformLocation(p.id, "max_edge");
  return p;
}

GlPeer::Target GlPeer::make_target(int scale, int samples) const {
  Target t;
  t.scale = scale;
  t.samples = samples;
  glGenRenderbuffers(1, &t.color);
  glBindRenderbuffer(GL_RENDERBUFFER, t.color);
  glRenderbufferStorageMultisample(GL_RENDERBUFFER, samples, GL_RGBA8, scale * width_, scale * height_);
  glGenRenderbuffers(1, &t.depth);
  glBindRenderbuffer(GL_RENDERBUFFER, t.depth);
  glRenderbufferStorageMultisample(GL_RENDERBUFFER, samples, GL_DEPTH_COMPONENT32F, scale * width_, scale * height_);
  glGenFramebuffers(1, &t.fbo);
  glBindFramebuffer(GL_FRAMEBUFFER, t.fbo);
  glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, t.color);
  glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_RENDERBUFFER, t.depth);
  if (glCheckFramebufferStatus(GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE)
    throw GlError(fmt::format("peer: render target {}x, {} samples incomplete", scale, samples));
  return t;
}

int GlPeer::add_image(const ibrw::DepthImage& ref) {
  auto m = std::make_unique<Mesh>();
  const int w = ref.width(), h = ref.height(), ts = params_.tile_size;
  const double t = params_.max_disparity_step;
  m->width = w;
  m->height = h;
  m->camera = ref.camera;
  std::vector<Vertex> vertices(std::size_t(w) * h);
  std::vector<double> d(vertices.size());
  for (int j = 0; j < h; ++j)
    for (int i = 0; i < w; ++i) {
      const std::size_t k = std::size_t(j) * w + i;
      d[k] = ibrw::disparity_of(ref.depth[k]);
      const glm::vec3& c = ref.color.rgb[k];
      vertices[k] = {float(i + 0.5), float(j + 0.5), float(d[k]), {to_byte(c.r), to_byte(c.g), to_byte(c.b), 255}};
    }
  std::vector<std::uint32_t> indices;
  indices.reserve(std::size_t(w) * h * 6);
  for (int j0 = 0; j0 < h; j0 += ts)
    for (int i0 = 0; i0 < w; i0 += ts) {
      const ibrw::TileCoord tile{i0, j0, ts};
      m->tiles.push_back(tile);
      m->frusta.push_back(ibrw::tile_frustum(ref, tile, params_));
      m->first.push_back(std::uint32_t(indices.size()));
      m->samples.push_back(std::min(ts, w - i0) * std::min(ts, h - j0));
      // The quads whose top-left sample is the tile's; each triangle only if its disparities connect.
      for (int j = j0; j < std::min(j0 + ts, h - 1); ++j)
        for (int i = i0; i < std::min(i0 + ts, w - 1); ++i) {
          const std::uint32_t k00 = std::uint32_t(j) * w + i, k10 = k00 + 1, k01 = k00 + w, k11 = k01 + 1;
          auto connect = [&](std::uint32_t a, std::uint32_t b, std::uint32_t c) {
            const double lo = std::min({d[a], d[b], d[c]}), hi = std::max({d[a], d[b], d[c]});
            return hi - lo <= t * hi;  // the kernels' disparities_connect, over three samples
          };
          if (connect(k00, k10, k01)) indices.insert(indices.end(), {k00, k10, k01});
          if (connect(k10, k11, k01)) indices.insert(indices.end(), {k10, k11, k01});
        }
      m->count.push_back(std::uint32_t(indices.size()) - m->first.back());
    }
  glGenVertexArrays(1, &m->vao);
  glBindVertexArray(m->vao);
  glGenBuffers(1, &m->vbo);
  glBindBuffer(GL_ARRAY_BUFFER, m->vbo);
  glBufferData(GL_ARRAY_BUFFER, GLsizeiptr(vertices.size() * sizeof(Vertex)), vertices.data(), GL_STATIC_DRAW);
  glVertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, sizeof(Vertex), reinterpret_cast<const void*>(offsetof(Vertex, u)));
  glVertexAttribPointer(1, 4, GL_UNSIGNED_BYTE, GL_TRUE, sizeof(Vertex),
                        reinterpret_cast<const void*>(offsetof(Vertex, rgba)));
  glEnableVertexAttribArray(0);
  glEnableVertexAttribArray(1);
  glGenBuffers(1, &m->ibo);
  glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, m->ibo);
  glBufferData(GL_ELEMENT_ARRAY_BUFFER, GLsizeiptr(indices.size() * sizeof(std::uint32_t)), indices.data(),
               GL_STATIC_DRAW);
  glBindVertexArray(0);
  if (glGetError() != GL_NO_ERROR) throw GlError("peer: uploading a mesh failed (out of memory?)");
  meshes_.push_back(std::move(m));
  return int(meshes_.size()) - 1;
}

PeerFrameStats GlPeer::render(const std::vector<int>& images, const ibrw::Camera& desired, Supersampling ss,
                              bool edge_rule) {
  PeerFrameStats stats;
  // Selection in the golden renderer's terms: warpbuffer locations at the kernels' supersampling.
  const ibrw::RegionLayout layout = ibrw::RegionLayout::of(desired.width(), desired.height(), params_);
  const Target& target = ss == Supersampling::x2 ? x2_ : msaa4_;
  const int s = target.scale;
  glBindFramebuffer(GL_FRAMEBUFFER, target.fbo);
  glViewport(0, 0, s * width_, s * height_);
  glClearColor(0, 0, 0, 1);
  glClearDepth(0);
  glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
  const Program& prog = edge_rule ? edges_ : plain_;
  glUseProgram(prog.id);
  glUniform2f(prog.size, float(s * width_), float(s * height_));
  glUniform1f(prog.hither, float(params_.hither));
  // The kernels' limit is in warpbuffer locations (kernel supersampling a pixel); the target has s.
  if (edge_rule) glUniform1f(prog.max_edge, float(params_.max_edge_locations * s / params_.supersampling));
  for (int handle : images) {
    const Mesh& m = *meshes_.at(std::size_t(handle));
    const ibrw::WarpTransform select = ibrw::WarpTransform::between(m.camera, desired, params_.supersampling);
    counts_.clear();
    offsets_.clear();
    std::size_t run_end = 0;  // index just past the last range, to merge consecutive tiles
    for (std::size_t k = 0; k < m.tiles.size(); ++k) {
      if (ibrw::frustum_box(m.frusta[k], select, params_, layout.width_locations(), layout.height_locations()).empty())
        continue;
      ++stats.tiles;
      stats.samples += m.samples[k];
      stats.triangles += m.count[k] / 3;
      if (m.count[k] == 0) continue;
      if (!counts_.empty() && m.first[k] == run_end) {
        counts_.back() += int(m.count[k]);
      } else {
        counts_.push_back(int(m.count[k]));
        offsets_.push_back(reinterpret_cast<const void*>(std::uintptr_t(m.first[k]) * sizeof(std::uint32_t)));
      }
      run_end = std::size_t(m.first[k]) + m.count[k];
    }
    if (counts_.empty()) continue;
    stats.draw_ranges += std::int64_t(counts_.size());
    const ibrw::WarpTransform w = ibrw::WarpTransform::between(m.camera, desired, s);
    float a[9];
    for (int c = 0; c < 3; ++c)
      for (int r = 0; r < 3; ++r) a[c * 3 + r] = float(w.A[c][r]);  // glm and GL are both column-major
    glUniformMatrix3fv(prog.a, 1, GL_FALSE, a);
    glUniform3f(prog.b, float(w.b.x), float(w.b.y), float(w.b.z));
    glBindVertexArray(m.vao);
    glMultiDrawElements(GL_TRIANGLES, counts_.data(), GL_UNSIGNED_INT, offsets_.data(), GLsizei(counts_.size()));
  }
  glBindVertexArray(0);
  glBindFramebuffer(GL_READ_FRAMEBUFFER, target.fbo);
  glBindFramebuffer(GL_DRAW_FRAMEBUFFER, fbo_out_);
  // x2: a linear blit at exactly 2:1 samples each output pixel between four texels, their mean;
  // msaa4: the resolve.
  glBlitFramebuffer(0, 0, s * width_, s * height_, 0, 0, width_, height_, GL_COLOR_BUFFER_BIT,
                    target.samples ? GL_NEAREST : GL_LINEAR);
  glFinish();
  if (glGetError() != GL_NO_ERROR) throw GlError("peer: drawing a frame failed");
  return stats;
}

ibrw::Image GlPeer::read() const {
  std::vector<std::uint8_t> px(std::size_t(width_) * height_ * 4);
  glBindFramebuffer(GL_READ_FRAMEBUFFER, fbo_out_);
  glPixelStorei(GL_PACK_ALIGNMENT, 1);
  glReadPixels(0, 0, width_, height_, GL_RGBA, GL_UNSIGNED_BYTE, px.data());
  ibrw::Image img(width_, height_);
  for (int j = 0; j < height_; ++j)
    for (int i = 0; i < width_; ++i) {
      const std::uint8_t* p = &px[(std::size_t(height_ - 1 - j) * width_ + i) * 4];  // GL's row 0 is the bottom
      img.at(i, j) = glm::vec3(p[0], p[1], p[2]) / 255.0f;
    }
  return img;
}

}  // namespace we::peer
