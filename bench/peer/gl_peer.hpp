// The llvmpipe peer: the reference depth images the golden renderer warps, drawn instead
// as triangle meshes by Mesa's llvmpipe (software OpenGL, headless through EGL surfaceless).
//
// Each reference image is one mesh uploaded once: a vertex a sample (its reference pixel centre
// (u, v), its disparity d = 1/z and its 8-bit colour) and two triangles a 2x2-sample quad, each
// triangle kept only when its three disparities connect (the kernels' max_disparity_step rule, so
// a disocclusion is a gap, not a rubber sheet). The quads are stored tile by tile (a quad belongs
// to the tile of its top-left sample, as in the kernels), so a frame draws exactly the tiles the
// golden renderer selects (those with a non-empty box), as runs of consecutive tiles in one
// glMultiDrawElements an image. The vertex shader does the McMillan-Bishop warp h = A (u, v, 1) +
// d b with the warp as uniforms; clip space is (2 h.x / W - h.z, h.z - 2 h.y / H, hither d, h.z),
// so the hither test is the near clip plane and window depth is hither / z (reversed, in a 32-bit
// float depth buffer with glClipControl's zero-to-one range; the depth test keeps the largest).
//
// Supersampling, two ways (render() takes either): `x2` renders at twice the width and height and box-filters down (a
// linear blit at exactly 2:1 averages each 2x2 block), like the warpbuffer's 2x2 locations and its
// radius-1 tent; `msaa4` renders at the output size with 4x multisampling and resolves.
#pragma once

#include <cstdint>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "model/ibrw/image.hpp"
#include "model/ibrw/params.hpp"
#include "model/ibrw/tile.hpp"

namespace we::peer {

enum class Supersampling { x2, msaa4 };

// Thrown when there is no usable llvmpipe context (no EGL, no surfaceless platform, not llvmpipe).
struct GlError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// What one frame drew.
struct PeerFrameStats {
  std::int64_t tiles = 0;        // tiles drawn (non-empty box)
  std::int64_t samples = 0;      // their samples (tile size squared each, clipped at the image edge)
  std::int64_t triangles = 0;    // their connected triangles
  std::int64_t draw_ranges = 0;  // runs of consecutive tiles, one glMultiDrawElements entry each
};

class GlPeer {
 public:
  // An EGL surfaceless OpenGL 4.5 core context on llvmpipe, and render targets for width x height
  // output (both supersampling ways). Throws GlError when the renderer is not llvmpipe.
  GlPeer(int width, int height, const ibrw::KernelParams& params);
  ~GlPeer();
  GlPeer(const GlPeer&) = delete;
  GlPeer& operator=(const GlPeer&) = delete;

  const std::string& renderer() const { return renderer_; }  // GL_RENDERER, e.g. "llvmpipe (LLVM 15.0.6, 256 bits)"

  // Uploads a reference image's mesh and its tiles' frusta (untimed preparation); returns its handle.
  int add_image(const ibrw::DepthImage& ref);
  // Frees every mesh (handles are reused from 0).
  void clear_images();

  // Draws `desired` from the given images (handles of add_image): selects tiles by their box, as the
  // golden renderer does, draws them, filters or resolves to the output size, and waits for it
  // (glFinish). The result stays on the GPU side until read(). With `edge_rule`, a geometry shader
  // also drops triangles with a warped edge beyond max_edge_locations or a corner behind the hither
  // plane (the kernels' per-frame rule; not part of the plain peer).
  PeerFrameStats render(const std::vector<int>& images, const ibrw::Camera& desired, Supersampling ss,
                        bool edge_rule = false);

  // The last frame's output image (linear RGB, row 0 at the top).
  ibrw::Image read() const;

 private:
  struct Mesh;
  // One way's render target: colour and depth, at s times the output size, `samples` a pixel.
  struct Target {
    int scale = 1, samples = 0;
    unsigned fbo = 0, color = 0, depth = 0;
  };
  // A linked shader program and its uniforms' locations.
  struct Program {
    unsigned id = 0;
    int a = -1, b = -1, size = -1, hither = -1, max_edge = -1;
  };
  void make_context();
  static Program make_program(bool edge_rule);
  Target make_target(int scale, int samples) const;

  int width_, height_;
  ibrw::KernelParams params_;
  std::string renderer_;
  void* display_ = nullptr;
  void* context_ = nullptr;
  unsigned fbo_out_ = 0, rb_out_ = 0;
  Program plain_, edges_;
  Target x2_, msaa4_;
  std::vector<std::unique_ptr<Mesh>> meshes_;
  // Per frame, reused: the draw ranges of one image.
  std::vector<int> counts_;
  std::vector<const void*> offsets_;
};

}  // namespace we::peer
