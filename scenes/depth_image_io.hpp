// Reading and writing reference depth images (OpenEXR); PNG previews are png_image.hpp's.
//
// EXR layout: channels R, G, B (half, linear) and Z (float, view-axis depth, +inf = no surface), one
// part tiled in 64 x 64 tiles, ZIP (lossless), and each 16 x 16 tile's depth range in the header
// (`weTileDepthRange`, float vector: min, max a tile, row-major), so that tile selection needs no
// pixels and a run loads only the tiles it selects. Scanline files are read too. The camera is in the header twice: the
// standard OpenEXR attributes `worldToCamera` and `worldToNDC` (M44f, row vectors, camera space left-handed with y up,
// NDC (0,0) the display window's top-left corner and (1,1) its bottom-right), for other tools; and exactly, in double
// precision, as `weWorldToCamera` (M44d, same convention) and `weIntrinsics` (M33d: K, the pixel-space intrinsics of
// camera.hpp, as Imath row-vector matrix, i.e. K transposed). A reader takes the exact attributes when present and
// falls back to the standard ones.
#pragma once

#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "model/ibrw/camera.hpp"
#include "model/ibrw/image.hpp"

namespace we::scenes {

// Writes `image` (its colour rounded to half) to `path`, atomically: a temporary name beside it,
// then a rename. Throws SceneError.
void write_depth_image(const std::string& path, const ibrw::DepthImage& image);

// A rendered frame: colour and the camera, no Z (reading it as a depth image fails on the missing Z).
void write_color_image(const std::string& path, const ibrw::Camera& camera, const ibrw::Image& image);

// Reads and validates a depth image: a regular file, R, G, B and Z present, all full resolution, a
// camera whose size matches the data window, no negative depth (NaN is no sample: an unmeasured
// pixel), no NaN or infinite colour, header depth ranges that hold the pixels' depths, some depth
// past the hither plane, the file complete.
// Throws SceneError naming the file and what is wrong.
ibrw::DepthImage read_depth_image(const std::string& path);

// The colour of an EXR (R, G, B in linear light; no Z or camera needed): a rendered frame, or a
// photograph to compare one with. Throws SceneError naming the file.
ibrw::Image read_color_image(const std::string& path);

// Only the camera of a depth image (reads the header, not the pixels). Throws SceneError.
ibrw::Camera read_depth_image_camera(const std::string& path);

// A window of a depth image: colour and depth of [x0, x0 + width) x [y0, y0 + height).
struct PixelWindow {
  int x0 = 0, y0 = 0;
  ibrw::Image color;
  std::vector<float> depth;  // same layout as color.rgb
  // Window-relative pixel (i, j), i.e. image pixel (x0 + i, y0 + j).
  float z(int i, int j) const { return depth[static_cast<std::size_t>(j) * color.width + i]; }
};

// Random access to a depth image: opening reads and checks the header (the camera and the tiles'
// depth ranges: NaN, negative, inverted or too few or many refused; a file without them has them
// computed from its pixels, read once then); pixels are read only for the windows asked for, and
// only the file's (64 x 64) tiles that cover them. An image whose surfaces all lie before the hither
// plane is refused on opening (check_depths_reach_hither). Thread-safe; reads are serialized.
class DepthImageReader {
 public:
  explicit DepthImageReader(const std::string& path);                        // throws SceneError
  explicit DepthImageReader(std::shared_ptr<const ibrw::DepthImage> image);  // an image in memory
  ~DepthImageReader();
  DepthImageReader(const DepthImageReader&) = delete;
  DepthImageReader& operator=(const DepthImageReader&) = delete;

  const ibrw::Camera& camera() const { return camera_; }
  // The file read from; empty for an image in memory.
  std::string file() const { return memory_ ? std::string() : path_; }
  int width() const { return camera_.width(); }
  int height() const { return camera_.height(); }

  // The side of the tiles whose depth ranges are known without reading pixels (kRangeTile).
  int range_tile() const { return range_tile_; }
  // (min, max) depth of tile (tx, ty) of range_tile() pixels (+inf for sky and for a tile of no samples).
  glm::vec2 depth_range(int tx, int ty) const;

  // The window clipped to the image, validated: a negative depth, a NaN or infinite colour, or a
  // depth outside its tile's header range is a SceneError.
  PixelWindow read(int x0, int y0, int width, int height) const;

 private:
  struct File;
  // read()'s steps for a file: the clipped window's pixels, then their checks.
  void read_from_file(PixelWindow& out) const;
  void check_window(const PixelWindow& out) const;
  std::string path_;
  std::unique_ptr<File> file_;
  std::shared_ptr<const ibrw::DepthImage> memory_;
  ibrw::Camera camera_;
  std::vector<float> ranges_;
  int range_tile_ = 0;
  mutable std::mutex mutex_;
};

// The side of the tiles whose depth ranges write_depth_image puts in the header (the engine's).
constexpr int kRangeTile = 16;

// (min, max) depth of every tile x tile block, row-major, as written in the header.
std::vector<float> tile_depth_ranges(const ibrw::DepthImage& image, int tile);

// Refuses (SceneError naming `name`) depths of a surface that all lie before the kernels' hither
// plane (ibrw::KernelParams::hither): the warp would cull every sample and every frame be black.
// Sky (+inf) alone is not refused. DepthImageReader checks its files; images made in memory (RGB-D
// frames, ray casts) are checked where they are made.
void check_depths_reach_hither(const std::string& name, const std::vector<float>& depth);

// The colour rounded to half precision, as write_depth_image stores it (so an image made in memory
// and the one read back compare equal bit for bit).
void round_to_half(ibrw::Image& image);

}  // namespace we::scenes
