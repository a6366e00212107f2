// OpenEXR depth images with their camera in the header.
#include "scenes/depth_image_io.hpp"

#include <Imath/half.h>
#include <OpenEXR/ImfChannelList.h>
#include <OpenEXR/ImfFloatVectorAttribute.h>
#include <OpenEXR/ImfFrameBuffer.h>
#include <OpenEXR/ImfHeader.h>
#include <OpenEXR/ImfInputFile.h>
#include <OpenEXR/ImfMatrixAttribute.h>
#include <OpenEXR/ImfOutputFile.h>
#include <OpenEXR/ImfStandardAttributes.h>
#include <OpenEXR/ImfTestFile.h>
#include <OpenEXR/ImfThreading.h>
#include <OpenEXR/ImfTiledInputFile.h>
#include <OpenEXR/ImfTiledOutputFile.h>
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <vector>

#include "model/ibrw/params.hpp"
#include "model/ibrw/threads.hpp"
#include "scenes/atomic_file.hpp"
#include "scenes/error.hpp"
#include "scenes/input_file.hpp"

namespace we::scenes {
namespace {

constexpr const char* kExactWorldToCamera = "weWorldToCamera";
constexpr const char* kIntrinsics = "weIntrinsics";
constexpr const char* kTileDepthRange = "weTileDepthRange";
constexpr int kStorageTile = 64;                 // the EXR's own tiles
constexpr int kLargestSide = 65536;              // pixels: the largest image a scene file can declare
constexpr std::uint64_t kDensestPacking = 1100;  // float bytes a file byte carries at most (deflate: 1032)

// OpenEXR's camera space has y up where ours has y down: F = diag(1, -1, 1) maps one to the other.
constexpr double kFlip[3] = {1, -1, 1};

// World to OpenEXR camera space, Imath row-vector form: [p 1] * M.
Imath::M44d world_to_camera(const ibrw::Camera& cam) {
  const glm::dmat3& r = cam.rotation();  // glm: r[col][row]
  const glm::dvec3 t = -(r * cam.center());
  Imath::M44d m;  // identity
  for (int j = 0; j < 3; ++j) {
    for (int i = 0; i < 3; ++i) m[i][j] = kFlip[j] * r[i][j];  // M[i][j] = (F R)(row j, col i)
    m[3][j] = kFlip[j] * t[j];
  }
  return m;
}

// World to NDC: x = u / width, y = v / height after the divide by w = view-axis depth; z / w is
// 1 / depth (generalized disparity).
Imath::M44d world_to_ndc(const ibrw::Camera& cam) {
  const auto& k = cam.intrinsics();
  const double w = cam.width(), h = cam.height();
  // Column form: P4 * E, E = [R, -R C; 0 1] in our camera space (y down).
  const glm::dmat3& r = cam.rotation();
  const glm::dvec3 t = -(r * cam.center());
  double e[4][4] = {};  // e[row][col]
  for (int row = 0; row < 3; ++row) {
    for (int col = 0; col < 3; ++col) e[row][col] = r[col][row];
    e[row][3] = t[row];
  }
  e[3][3] = 1;
  const double p[4][4] = {{k.fx / w, 0, k.cx / w, 0}, {0, k.fy / h, k.cy / h, 0}, {0, 0, 0, 1}, {0, 0, 1, 0}};
  Imath::M44d m;
  for (int row = 0; row < 4; ++row)
    for (int col = 0; col < 4; ++col) {
      double s = 0;
      for (int q = 0; q < 4; ++q) s += p[row][q] * e[q][col];
      m[col][row] = s;  // row-vector form is the transpose
    }
  return m;
}

Imath::M33d intrinsics_matrix(const ibrw::Camera& cam) {
  const auto& k = cam.intrinsics();
  Imath::M33d m;  // row-vector form of K: K transposed
  m[0][0] = k.fx;
  m[1][1] = k.fy;
  m[2][0] = k.cx;
  m[2][1] = k.cy;
  return m;
}

// Rotation and centre of our camera from a world-to-camera matrix in OpenEXR's convention.
void camera_pose(const Imath::M44d& m, glm::dmat3& rotation, glm::dvec3& center) {
  glm::dvec3 t;
  for (int j = 0; j < 3; ++j) {
    for (int i = 0; i < 3; ++i) rotation[i][j] = kFlip[j] * m[i][j];
    t[j] = kFlip[j] * m[3][j];
  }
  center = -(glm::transpose(rotation) * t);
}

// A frame buffer of R, G, B and Z floats into `rgb` and `z`, `stride` pixels a row, whose first
// element is file pixel `origin` (row * stride + column, in data-window coordinates).
Imf::FrameBuffer rgbz_frame_buffer(glm::vec3* rgb, float* z, std::ptrdiff_t origin, int stride) {
  Imf::FrameBuffer fb;
  char* c = reinterpret_cast<char*>(rgb - origin);  // OpenEXR addresses slices from pixel (0, 0)
  const std::size_t px = sizeof(glm::vec3);
  fb.insert("R", Imf::Slice(Imf::FLOAT, c, px, px * stride));
  fb.insert("G", Imf::Slice(Imf::FLOAT, c + sizeof(float), px, px * stride));
  fb.insert("B", Imf::Slice(Imf::FLOAT, c + 2 * sizeof(float), px, px * stride));
  if (z)
    fb.insert("Z", Imf::Slice(Imf::FLOAT, reinterpret_cast<char*>(z - origin), sizeof(float), sizeof(float) * stride));
  return fb;
}

// OpenEXR compresses and decompresses tiles on its global thread pool, which starts empty. Its
// header check refuses images (and tiles) past our largest size before allocating for them.
void use_all_cores() {
  static std::once_flag once;
  std::call_once(once, [] {
    Imf::setGlobalThreadCount(ibrw::available_cores());
    Imf::Header::setMaxImageSize(kLargestSide, kLargestSide);
    Imf::Header::setMaxTileSize(kLargestSide, kLargestSide);
  });
}

const char* pixel_type_name(Imf::PixelType t) {
  switch (t) {
    case Imf::HALF:
      return "half";
    case Imf::FLOAT:
      return "float";
    case Imf::UINT:
      return "uint";
    default:
      return "of an unknown type";
  }
}

std::string fail(const std::string& path, const std::string& what) { return fmt::format("{}: {}", path, what); }

ibrw::Camera camera_from_header(const std::string& path, const Imf::Header& header, int width, int height) {
  glm::dmat3 rotation(1.0);
  glm::dvec3 center(0.0);
  std::optional<Imath::M44d> w2c;
  if (const auto* a = header.findTypedAttribute<Imf::M44dAttribute>(kExactWorldToCamera))
    w2c = a->value();
  else if (Imf::hasWorldToCamera(header))
    w2c = Imath::M44d(Imf::worldToCamera(header));
  if (!w2c)
    throw SceneError(fail(path,
                          "no camera: the header has neither worldToCamera nor weWorldToCamera; expected a "
                          "depth image written with its camera"));
  camera_pose(*w2c, rotation, center);

  ibrw::Intrinsics k;
  if (const auto* a = header.findTypedAttribute<Imf::M33dAttribute>(kIntrinsics)) {
    const auto& m = a->value();
    k = {m[0][0], m[1][1], m[2][0], m[2][1]};
  } else if (Imf::hasWorldToNDC(header)) {
    // NDC = P4 * E (column form); the intrinsics are P4 = NDC * E^-1, E from worldToCamera.
    const Imath::M44d ndc(Imf::worldToNDC(header));
    Imath::M44d e = *w2c;
    for (int i = 0; i < 4; ++i) e[i][1] = -e[i][1];  // back to y down
    const Imath::M44d p = e.inverse() * ndc;         // row-vector form of P4
    k = {p[0][0] * width, p[1][1] * height, p[2][0] * width, p[2][1] * height};
  } else {
    throw SceneError(fail(path, "no camera intrinsics: the header has neither weIntrinsics nor worldToNDC"));
  }
  if (!(k.fx > 0) || !(k.fy > 0) || !std::isfinite(k.cx) || !std::isfinite(k.cy))
    throw SceneError(fail(path, fmt::format("bad camera intrinsics (fx {}, fy {}, cx {}, cy {}); expected positive "
                                            "focal lengths",
                                            k.fx, k.fy, k.cx, k.cy)));
  return ibrw::Camera(width, height, k, rotation, center);
}

// Walks the first header's attributes as OpenEXR's C++ reader will, and refuses a header it
// would read out of step or allocate for past the file's end: OpenEXR 3.1 allocates what an
// attribute (or a preview, or a string of a list) declares before reading it, so a 400-byte file
// made it take 1.7 GB (found by fuzzing). Sizes must fit the file; fixed-size types must have
// their size, a channel list and a string list must end where their size says.
void check_header(const std::string& path) {
  static const std::map<std::string, std::int32_t> fixed = {{"box2i", 16},      {"box2f", 16},   {"chromaticities", 32},
                                                            {"compression", 1}, {"double", 8},   {"envmap", 1},
                                                            {"float", 4},       {"int", 4},      {"keycode", 28},
                                                            {"lineOrder", 1},   {"m33f", 36},    {"m33d", 72},
                                                            {"m44f", 64},       {"m44d", 128},   {"rational", 8},
                                                            {"tiledesc", 9},    {"timecode", 8}, {"v2i", 8},
                                                            {"v2f", 8},         {"v2d", 16},     {"v3i", 12},
                                                            {"v3f", 12},        {"v3d", 24},     {"deepImageState", 1}};
  // The file is read only as far as the walk goes (a header is kilobytes, its pixels megabytes):
  // `bytes` holds the file's first bytes, `total` is its size.
  std::ifstream in(path, std::ios::binary);
  const std::size_t total = static_cast<std::size_t>(std::filesystem::file_size(path));
  std::string bytes;
  auto have = [&](std::size_t n) {  // the first min(n, total) bytes read
    if (bytes.size() >= n || bytes.size() >= total) return;
    const std::size_t old = bytes.size(), want = std::min(total, std::max(n, 2 * old + 4096));
    bytes.resize(want);
    in.read(bytes.data() + old, static_cast<std::streamsize>(want - old));
    bytes.resize(old + static_cast<std::size_t>(std::max<std::streamsize>(in.gcount(), 0)));
  };
  std::size_t at = 8;                  // past the magic number and version
  auto text = [&](std::string& out) {  // a zero-terminated name
    std::size_t end;
    while ((end = bytes.find('\0', at)) == std::string::npos && bytes.size() < total) {
      const std::size_t before = bytes.size();
      have(before + 1);
      if (bytes.size() == before) break;  // nothing more to read
    }
    if (end == std::string::npos) return false;
    out = bytes.substr(at, std::min<std::size_t>(end - at, 256));
    at = end + 1;
    return true;
  };
  auto int32 = [&](std::size_t where) {
    have(where + 4);
    std::int32_t v = 0;
    if (where + 4 <= bytes.size()) std::memcpy(&v, bytes.data() + where, 4);
    return v;
  };
  auto bad = [&](const std::string& name, const std::string& type, const std::string& what) {
    return SceneError(fail(path, fmt::format("not a readable OpenEXR file (truncated or corrupt?): header attribute "
                                             "'{}' ({}) {}",
                                             name, type, what)));
  };
  for (std::string name, type;;) {
    if (!text(name)) throw SceneError(fail(path, "truncated: the header ends before its last attribute"));
    if (name.empty()) return;  // the end of the header
    if (!text(type) || at + 4 > total) throw bad(name, "?", "is cut off by the end of the file");
    const std::int32_t size = int32(at);
    at += 4;
    if (size < 0 || static_cast<std::size_t>(size) > total - at)
      throw bad(name, type, fmt::format("declares {} bytes but {} are left in the file", size, total - at));
    const std::size_t end = at + static_cast<std::size_t>(size);
    if (const auto f = fixed.find(type); f != fixed.end() && f->second != size)
      throw bad(name, type, fmt::format("declares {} bytes; expected {}", size, f->second));
    if (type == "chlist") {  // channels: name, then 16 bytes, until an empty name
      std::string channel;
      while (at < end && text(channel) && !channel.empty()) at += 16;
      if (at != end) throw bad(name, type, "does not end where its size says");
    } else if (type == "stringvector") {  // strings, each its length then its bytes
      while (at + 4 <= end && int32(at) >= 0 && at + 4 + static_cast<std::size_t>(int32(at)) <= end)
        at += 4 + int32(at);
      if (at != end) throw bad(name, type, "has a string past its end");
    } else if (type == "preview") {  // width, height, then 4 bytes a pixel
      const std::uint64_t px = size >= 8 ? std::uint64_t(std::uint32_t(int32(at))) * std::uint32_t(int32(at + 4)) : 0;
      if (size < 8 || 8 + 4 * px != static_cast<std::uint64_t>(size)) throw bad(name, type, "does not hold its pixels");
    }
    at = end;
  }
}

// Runs f, turning OpenEXR's exceptions into one-line errors naming the file.
template <typename F>
auto with_exr_errors(const std::string& path, F&& f) {
  try {
    return f();
  } catch (const SceneError&) {
    throw;
  } catch (const std::exception& e) {
    std::string msg = e.what();
    if (const auto nl = msg.find('\n'); nl != std::string::npos) msg.resize(nl);
    throw SceneError(fail(path, fmt::format("not a readable OpenEXR file (truncated or corrupt?): {}", msg)));
  }
}

// Refuses header depth ranges that cannot be a tile's depths. The host selects tiles by them
// without reading a pixel, so trusting them silently dropped tiles: NaN, negative or inverted
// ranges took a run from 1834 selected tiles to 372, or to none (a frame of holes, exit 0).
void check_header_ranges(const std::string& path, const std::vector<float>& r, int nx, int ny) {
  const std::size_t want = 2 * static_cast<std::size_t>(nx) * ny;
  if (r.size() != want)
    throw SceneError(fail(path, fmt::format("header attribute {} holds {} numbers; expected {}, the (min, max) depth "
                                            "of each of the image's {}x{} tiles of {}x{} pixels",
                                            kTileDepthRange, r.size(), want, nx, ny, kRangeTile, kRangeTile)));
  for (std::size_t k = 0; k < want; k += 2)
    if (!(r[k] >= 0 && r[k] <= r[k + 1]))
      throw SceneError(fail(path, fmt::format("header attribute {}: tile ({}, {}) has depth range ({}, {}); expected "
                                              "0 <= min <= max (+inf for sky)",
                                              kTileDepthRange, k / 2 % nx, k / 2 / nx, r[k], r[k + 1])));
}

// Refuses an image whose surfaces all lie before the hither plane, given the (min, max) depth of
// each of its n parts at lo[k * stride], hi[k * stride] (tiles, or pixels with min = max): the warp
// culls every such sample, so every frame would be black. A part of sky and surface (max +inf)
// counts as reaching past the plane.
void check_reaches_hither(const std::string& name, const float* lo, const float* hi, std::size_t n,
                          std::size_t stride) {
  const double hither = ibrw::KernelParams{}.hither;
  float largest = -1;  // the largest depth of a surface, while all are before the plane
  for (std::size_t k = 0; k < n; ++k) {
    if (std::isinf(lo[k * stride])) continue;  // sky
    if (hi[k * stride] >= hither) return;
    largest = std::max(largest, hi[k * stride]);
  }
  if (largest >= 0)
    throw SceneError(fail(name, fmt::format("every depth is below the hither plane ({}; the largest is {}), so the "
                                            "warp would cull every sample; expected depths in scene units, some at "
                                            "least {} (a wrong depth scale?)",
                                            hither, largest, hither)));
}

}  // namespace

void check_depths_reach_hither(const std::string& name, const std::vector<float>& depth) {
  check_reaches_hither(name, depth.data(), depth.data(), depth.size(), 1);
}

void round_to_half(ibrw::Image& image) {
  for (auto& c : image.rgb)
    for (int k = 0; k < 3; ++k) c[k] = static_cast<float>(Imath::half(c[k]));
}

std::vector<float> tile_depth_ranges(const ibrw::DepthImage& image, int tile) {
  const int w = image.width(), h = image.height();
  const int nx = (w + tile - 1) / tile, ny = (h + tile - 1) / tile;
  std::vector<float> r;
  r.reserve(2 * static_cast<std::size_t>(nx) * ny);
  for (int ty = 0; ty < ny; ++ty)
    for (int tx = 0; tx < nx; ++tx) {
      float lo = std::numeric_limits<float>::infinity(), hi = 0;
      for (int j = ty * tile; j < std::min(h, (ty + 1) * tile); ++j)
        for (int i = tx * tile; i < std::min(w, (tx + 1) * tile); ++i)
          lo = std::min(lo, image.z(i, j)), hi = std::max(hi, image.z(i, j));
      // std::min and std::max pass over NaN (no sample); a tile of no samples reads as sky.
      r.push_back(lo);
      r.push_back(std::max(lo, hi));
    }
  return r;
}

namespace {

// Writes colour, the camera and, when `with_depth` is given (the same image), Z and its per-tile
// ranges: one writer for reference images and for frames.
void write_exr(const std::string& path, const ibrw::Camera& camera, const ibrw::Image& color,
               const ibrw::DepthImage* with_depth) {
  const std::vector<float>* depth = with_depth ? &with_depth->depth : nullptr;
  const int w = color.width, h = color.height;
  const std::size_t n = static_cast<std::size_t>(w) * h;
  if (w <= 0 || h <= 0 || color.rgb.size() != n || (depth && depth->size() != n))
    throw SceneError(fail(path, fmt::format("cannot write a {}x{} image with {} colours and {} depths", w, h,
                                            color.rgb.size(), depth ? depth->size() : 0)));
  if (camera.width() != w || camera.height() != h)
    throw SceneError(
        fail(path, fmt::format("camera is {}x{} but the image is {}x{}", camera.width(), camera.height(), w, h)));
  std::vector<Imath::half> rgb(3 * n);
  for (std::size_t p = 0; p < n; ++p)
    for (int k = 0; k < 3; ++k) rgb[3 * p + k] = Imath::half(color.rgb[p][k]);

  Imf::Header header(w, h);
  header.compression() = Imf::ZIP_COMPRESSION;  // lossless, for half and float alike
  // Tiled, so that a reader loads only the tiles it selects; 64 x 64 (16 engine tiles) because ZIP
  // on 16 x 16 tiles is twice as slow and 70% larger.
  header.setTileDescription(Imf::TileDescription(kStorageTile, kStorageTile, Imf::ONE_LEVEL));
  for (const char* c : {"R", "G", "B"}) header.channels().insert(c, Imf::Channel(Imf::HALF));
  if (depth) header.channels().insert("Z", Imf::Channel(Imf::FLOAT));
  const Imath::M44d w2c = world_to_camera(camera);
  Imf::addWorldToCamera(header, Imath::M44f(w2c));
  Imf::addWorldToNDC(header, Imath::M44f(world_to_ndc(camera)));
  header.insert(kExactWorldToCamera, Imf::M44dAttribute(w2c));
  header.insert(kIntrinsics, Imf::M33dAttribute(intrinsics_matrix(camera)));

  Imf::FrameBuffer fb;
  const std::size_t px = 3 * sizeof(Imath::half);
  const char* names[3] = {"R", "G", "B"};
  for (int k = 0; k < 3; ++k)
    fb.insert(names[k], Imf::Slice(Imf::HALF, reinterpret_cast<char*>(rgb.data() + k), px, px * w));
  if (depth) {
    header.insert(kTileDepthRange, Imf::FloatVectorAttribute(tile_depth_ranges(*with_depth, kRangeTile)));
    // OpenEXR's Slice takes a mutable pointer even for writing; it does not write through it.
    fb.insert("Z", Imf::Slice(Imf::FLOAT, reinterpret_cast<char*>(const_cast<float*>(depth->data())), sizeof(float),
                              sizeof(float) * w));
  }
  use_all_cores();
  const auto tmp = temporary_beside(path);
  try {
    Imf::TiledOutputFile out(tmp.c_str(), header);
    out.setFrameBuffer(fb);
    out.writeTiles(0, out.numXTiles() - 1, 0, out.numYTiles() - 1);
  } catch (const std::exception& e) {
    std::error_code ec;
    std::filesystem::remove(tmp, ec);
    throw SceneError(fail(path, fmt::format("cannot write: {}", e.what())));
  }
  commit_file(tmp, path);
}

}  // namespace

void write_depth_image(const std::string& path, const ibrw::DepthImage& image) {
  write_exr(path, image.camera, image.color, &image);
}

void write_color_image(const std::string& path, const ibrw::Camera& camera, const ibrw::Image& image) {
  write_exr(path, camera, image, nullptr);
}

ibrw::Camera read_depth_image_camera(const std::string& path) { return DepthImageReader(path).camera(); }

ibrw::Image read_color_image(const std::string& path) {
  require_regular_file(path);
  use_all_cores();
  return with_exr_errors(path, [&] {
    check_header(path);
    Imf::InputFile in(path.c_str());
    for (const char* c : {"R", "G", "B"})
      if (!in.header().channels().findChannel(c))
        throw SceneError(fail(path, fmt::format("missing channel {}; expected R, G, B (colour)", c)));
    const auto& dw = in.header().dataWindow();
    ibrw::Image img(dw.max.x - dw.min.x + 1, dw.max.y - dw.min.y + 1);
    in.setFrameBuffer(
        rgbz_frame_buffer(img.rgb.data(), nullptr, std::ptrdiff_t(dw.min.y) * img.width + dw.min.x, img.width));
    in.readPixels(dw.min.y, dw.max.y);
    return img;
  });
}

ibrw::DepthImage read_depth_image(const std::string& path) {
  const DepthImageReader reader(path);
  PixelWindow all = reader.read(0, 0, reader.width(), reader.height());
  ibrw::DepthImage img;
  img.camera = reader.camera();
  img.color = std::move(all.color);
  img.depth = std::move(all.depth);
  return img;
}

// ---- DepthImageReader --------------------------------------------------------------------------

struct DepthImageReader::File {
  std::unique_ptr<Imf::InputFile> scanlines;   // any EXR
  std::unique_ptr<Imf::TiledInputFile> tiles;  // a tiled one: windows read tile by tile
  Imath::Box2i data_window;
};

DepthImageReader::DepthImageReader(const std::string& path) : path_(path), file_(std::make_unique<File>()) {
  use_all_cores();
  require_regular_file(path);
  with_exr_errors(path, [&] {
    bool tiled = false;
    if (!Imf::isOpenExrFile(path.c_str(), tiled))
      throw SceneError(fail(path, "not a readable OpenEXR file (truncated or corrupt?): no OpenEXR magic number"));
    check_header(path);
    const Imf::Header* header = nullptr;
    if (tiled) {
      file_->tiles = std::make_unique<Imf::TiledInputFile>(path.c_str());
      header = &file_->tiles->header();
    } else {
      file_->scanlines = std::make_unique<Imf::InputFile>(path.c_str());
      header = &file_->scanlines->header();
    }
    file_->data_window = header->dataWindow();
    const auto& dw = file_->data_window;
    const int w = dw.max.x - dw.min.x + 1, h = dw.max.y - dw.min.y + 1;
    for (const char* c : {"R", "G", "B", "Z"}) {
      const Imf::Channel* ch = header->channels().findChannel(c);
      if (!ch)
        throw SceneError(fail(path, fmt::format("missing channel {}; expected R, G, B (colour) and Z (depth)", c)));
      if (ch->xSampling != 1 || ch->ySampling != 1)
        throw SceneError(fail(path, fmt::format("channel {} is subsampled {}x{}, so the channels have different sizes; "
                                                "expected every channel at full resolution",
                                                c, ch->xSampling, ch->ySampling)));
      // Depth as half keeps 11 bits (a 1 m step at 2 km): too coarse for the z-test. Integer
      // channels hold no colour or depth we know how to read.
      const bool depth = c[0] == 'Z';
      if (ch->type == Imf::UINT || (depth && ch->type != Imf::FLOAT))
        throw SceneError(fail(path, fmt::format("channel {} is {}; expected {}", c, pixel_type_name(ch->type),
                                                depth ? "float (32-bit depth)" : "half or float")));
    }
    // A header can claim any size. Its float depths alone cannot fit a file this small under any of
    // OpenEXR's compressions for float channels (deflate, the densest, packs at most about 1032 to
    // 1; lossy ones pass floats through), so such a file is corrupt: refused before allocating.
    const std::uint64_t declared = static_cast<std::uint64_t>(w) * static_cast<std::uint64_t>(h) * sizeof(float);
    const std::uintmax_t file_bytes = std::filesystem::file_size(path);
    if (declared / kDensestPacking > file_bytes)
      throw SceneError(fail(path, fmt::format("declares {}x{} pixels ({} MB of depth) in a file of {} bytes; "
                                              "expected a file of at least {} bytes (truncated or corrupt?)",
                                              w, h, declared / 1000000, file_bytes, declared / kDensestPacking)));
    camera_ = camera_from_header(path, *header, w, h);
    const bool complete = tiled ? file_->tiles->isComplete() : file_->scanlines->isComplete();
    if (!complete) throw SceneError(fail(path, "truncated: some of its pixels are missing"));
    if (const auto* a = header->findTypedAttribute<Imf::FloatVectorAttribute>(kTileDepthRange)) {
      check_header_ranges(path, a->value(), (w + kRangeTile - 1) / kRangeTile, (h + kRangeTile - 1) / kRangeTile);
      ranges_ = a->value();
    }
    return 0;
  });
  if (ranges_.empty()) {  // a file without them (a user's own): from its pixels, read once now
    ibrw::DepthImage all;
    all.camera = camera_;
    PixelWindow window = read(0, 0, width(), height());
    all.color = std::move(window.color);
    all.depth = std::move(window.depth);
    ranges_ = tile_depth_ranges(all, kRangeTile);
  }
  range_tile_ = kRangeTile;
  check_reaches_hither(path, ranges_.data(), ranges_.data() + 1, ranges_.size() / 2, 2);
}

DepthImageReader::DepthImageReader(std::shared_ptr<const ibrw::DepthImage> image)
    : path_("(in memory)"), memory_(std::move(image)), camera_(memory_->camera) {
  range_tile_ = kRangeTile;
  ranges_ = tile_depth_ranges(*memory_, kRangeTile);
}

DepthImageReader::~DepthImageReader() = default;

glm::vec2 DepthImageReader::depth_range(int tx, int ty) const {
  const int nx = (width() + range_tile_ - 1) / range_tile_;
  const std::size_t k = 2 * (static_cast<std::size_t>(ty) * nx + tx);
  return {ranges_.at(k), ranges_.at(k + 1)};
}

namespace {

// The window out of a buffer `stride` pixels wide whose pixel (dx, dy) is the window's (0, 0).
void copy_window(const glm::vec3* c, const float* z, int stride, int dx, int dy, PixelWindow& out) {
  const int ww = out.color.width, wh = out.color.height;
  for (int j = 0; j < wh; ++j)
    for (int i = 0; i < ww; ++i) {
      const std::size_t q = static_cast<std::size_t>(dy + j) * stride + dx + i;
      out.color.at(i, j) = c[q];
      out.depth[static_cast<std::size_t>(j) * ww + i] = z[q];
    }
}

void copy_from_memory(const ibrw::DepthImage& image, PixelWindow& out) {
  const int ww = out.color.width, wh = out.color.height;
  for (int j = 0; j < wh; ++j)
    for (int i = 0; i < ww; ++i) {
      out.color.at(i, j) = image.color.at(out.x0 + i, out.y0 + j);
      out.depth[static_cast<std::size_t>(j) * ww + i] = image.z(out.x0 + i, out.y0 + j);
    }
}

}  // namespace

PixelWindow DepthImageReader::read(int x0, int y0, int w, int h) const {
  // Clip to the image.
  const int x1 = std::min(width(), x0 + w), y1 = std::min(height(), y0 + h);
  x0 = std::max(0, x0), y0 = std::max(0, y0);
  PixelWindow out;
  out.x0 = x0;
  out.y0 = y0;
  const int ww = std::max(0, x1 - x0), wh = std::max(0, y1 - y0);
  out.color = ibrw::Image(ww, wh);
  out.depth.assign(static_cast<std::size_t>(ww) * wh, 0.0f);
  if (ww == 0 || wh == 0) return out;
  if (memory_) {
    copy_from_memory(*memory_, out);
    return out;
  }
  read_from_file(out);
  check_window(out);
  return out;
}

void DepthImageReader::read_from_file(PixelWindow& out) const {
  const int x0 = out.x0, y0 = out.y0, ww = out.color.width, wh = out.color.height;
  const int x1 = x0 + ww, y1 = y0 + wh;
  std::lock_guard<std::mutex> lock(mutex_);  // one file position: one read at a time
  with_exr_errors(path_, [&] {
    const auto& dw = file_->data_window;
    const int fy0 = dw.min.y + y0;
    if (file_->tiles) {
      // Only the tiles covering the window. OpenEXR writes whole tiles into the frame buffer, so
      // they go into a buffer of whole tiles and the window is copied out.
      const auto& td = file_->tiles->header().tileDescription();
      const int tx0 = x0 / static_cast<int>(td.xSize), tx1 = (x1 - 1) / static_cast<int>(td.xSize);
      const int ty0 = y0 / static_cast<int>(td.ySize), ty1 = (y1 - 1) / static_cast<int>(td.ySize);
      const int bx0 = tx0 * static_cast<int>(td.xSize), by0 = ty0 * static_cast<int>(td.ySize);
      const int bw = std::min(width(), (tx1 + 1) * static_cast<int>(td.xSize)) - bx0;
      const int bh = std::min(height(), (ty1 + 1) * static_cast<int>(td.ySize)) - by0;
      const std::ptrdiff_t bo = static_cast<std::ptrdiff_t>(dw.min.y + by0) * bw + dw.min.x + bx0;
      if (bx0 == x0 && by0 == y0 && bw == ww && bh == wh) {  // whole tiles (the whole image): no copy
        file_->tiles->setFrameBuffer(rgbz_frame_buffer(out.color.rgb.data(), out.depth.data(), bo, bw));
        file_->tiles->readTiles(tx0, tx1, ty0, ty1);
      } else {
        std::vector<glm::vec3> c(static_cast<std::size_t>(bw) * bh);
        std::vector<float> z(c.size());
        file_->tiles->setFrameBuffer(rgbz_frame_buffer(c.data(), z.data(), bo, bw));
        file_->tiles->readTiles(tx0, tx1, ty0, ty1);
        copy_window(c.data(), z.data(), bw, x0 - bx0, y0 - by0, out);
      }
    } else {
      // Scanline files come a row at a time: read the window's rows whole, keep its columns.
      std::vector<glm::vec3> c(static_cast<std::size_t>(width()) * wh);
      std::vector<float> z(c.size());
      const Imf::FrameBuffer rb =
          rgbz_frame_buffer(c.data(), z.data(), static_cast<std::ptrdiff_t>(fy0) * width() + dw.min.x, width());
      file_->scanlines->setFrameBuffer(rb);
      file_->scanlines->readPixels(fy0, dw.min.y + y1 - 1);
      copy_window(c.data(), z.data(), width(), x0, 0, out);
    }
    return 0;
  });
}

// Pixels checked like the header: a depth the host would take for a surface, a colour the
// reconstruction would spread as NaN, and a depth outside its tile's header range (a range
// narrower than its pixels hides the tile's surface from tile selection).
void DepthImageReader::check_window(const PixelWindow& out) const {
  const int nx = range_tile_ > 0 ? (width() + range_tile_ - 1) / range_tile_ : 0;
  for (int j = 0; j < out.color.height; ++j)
    for (int i = 0; i < out.color.width; ++i) {
      const float z = out.z(i, j);
      const glm::vec3& c = out.color.at(i, j);
      const int x = out.x0 + i, y = out.y0 + j;
      if (z < 0)
        throw SceneError(fail(path_, fmt::format("bad depth {} at pixel ({}, {}); expected a depth >= 0, +inf (sky) "
                                                 "or NaN (no sample)",
                                                 z, x, y)));
      if (!std::isfinite(c.r) || !std::isfinite(c.g) || !std::isfinite(c.b))
        throw SceneError(fail(path_, fmt::format("bad colour ({}, {}, {}) at pixel ({}, {}); expected finite R, G, B",
                                                 c.r, c.g, c.b, x, y)));
      if (nx == 0 || std::isnan(z)) continue;  // no sample: in no range
      const std::size_t k = 2 * (static_cast<std::size_t>(y / range_tile_) * nx + x / range_tile_);
      if (!(z >= ranges_[k] && z <= ranges_[k + 1]))
        throw SceneError(fail(path_, fmt::format("depth {} at pixel ({}, {}) is outside its tile's range ({}, {}) in "
                                                 "header attribute {}; expected the range to hold every depth of "
                                                 "its tile",
                                                 z, x, y, ranges_[k], ranges_[k + 1], kTileDepthRange)));
    }
}

}  // namespace we::scenes
