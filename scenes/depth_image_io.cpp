// OpenEXR depth images with their camera in the header, and sRGB PNG previews.
#include "scenes/depth_image_io.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <optional>
#include <vector>

#include <fmt/format.h>

#include <Imath/half.h>
#include <OpenEXR/ImfChannelList.h>
#include <OpenEXR/ImfFrameBuffer.h>
#include <OpenEXR/ImfHeader.h>
#include <OpenEXR/ImfInputFile.h>
#include <OpenEXR/ImfMatrixAttribute.h>
#include <OpenEXR/ImfOutputFile.h>
#include <OpenEXR/ImfStandardAttributes.h>
#include <stb/stb_image_write.h>

#include "scenes/atomic_file.hpp"
#include "scenes/error.hpp"

namespace we::scenes {
namespace {

constexpr const char* kExactWorldToCamera = "weWorldToCamera";
constexpr const char* kIntrinsics = "weIntrinsics";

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

std::string fail(const std::string& path, const std::string& what) { return fmt::format("{}: {}", path, what); }

ibrw::Camera camera_from_header(const std::string& path, const Imf::Header& header, int width, int height) {
  glm::dmat3 rotation(1.0);
  glm::dvec3 center(0.0);
  std::optional<Imath::M44d> w2c;
  if (const auto* a = header.findTypedAttribute<Imf::M44dAttribute>(kExactWorldToCamera)) w2c = a->value();
  else if (Imf::hasWorldToCamera(header)) w2c = Imath::M44d(Imf::worldToCamera(header));
  if (!w2c)
    throw SceneError(fail(path, "no camera: the header has neither worldToCamera nor weWorldToCamera; expected a "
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
    const Imath::M44d p = e.inverse() * ndc;       // row-vector form of P4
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

// Opens the file, turning OpenEXR's exceptions into one-line errors naming the file.
template <typename F>
auto with_exr_errors(const std::string& path, F&& f) {
  if (!std::filesystem::exists(path)) throw SceneError(fail(path, "no such file"));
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

}  // namespace

void round_to_half(ibrw::Image& image) {
  for (auto& c : image.rgb)
    for (int k = 0; k < 3; ++k) c[k] = static_cast<float>(Imath::half(c[k]));
}

void write_depth_image(const std::string& path, const ibrw::DepthImage& image) {
  const int w = image.width(), h = image.height();
  const std::size_t n = static_cast<std::size_t>(w) * h;
  if (w <= 0 || h <= 0 || image.color.rgb.size() != n || image.depth.size() != n)
    throw SceneError(fail(path, fmt::format("cannot write a {}x{} image with {} colours and {} depths", w, h,
                                            image.color.rgb.size(), image.depth.size())));
  if (image.camera.width() != w || image.camera.height() != h)
    throw SceneError(fail(path, fmt::format("camera is {}x{} but the image is {}x{}", image.camera.width(),
                                            image.camera.height(), w, h)));
  std::vector<Imath::half> rgb(3 * n);
  for (std::size_t p = 0; p < n; ++p)
    for (int k = 0; k < 3; ++k) rgb[3 * p + k] = Imath::half(image.color.rgb[p][k]);

  Imf::Header header(w, h);
  header.compression() = Imf::ZIP_COMPRESSION;  // lossless, for half and float alike
  for (const char* c : {"R", "G", "B"}) header.channels().insert(c, Imf::Channel(Imf::HALF));
  header.channels().insert("Z", Imf::Channel(Imf::FLOAT));
  const Imath::M44d w2c = world_to_camera(image.camera);
  Imf::addWorldToCamera(header, Imath::M44f(w2c));
  Imf::addWorldToNDC(header, Imath::M44f(world_to_ndc(image.camera)));
  header.insert(kExactWorldToCamera, Imf::M44dAttribute(w2c));
  header.insert(kIntrinsics, Imf::M33dAttribute(intrinsics_matrix(image.camera)));

  Imf::FrameBuffer fb;
  const std::size_t px = 3 * sizeof(Imath::half);
  const char* names[3] = {"R", "G", "B"};
  for (int k = 0; k < 3; ++k)
    fb.insert(names[k], Imf::Slice(Imf::HALF, reinterpret_cast<char*>(rgb.data() + k), px, px * w));
  // OpenEXR's Slice takes a mutable pointer even for writing; it does not write through it.
  fb.insert("Z", Imf::Slice(Imf::FLOAT, reinterpret_cast<char*>(const_cast<float*>(image.depth.data())),
                            sizeof(float), sizeof(float) * w));
  const auto tmp = temporary_beside(path);
  try {
    Imf::OutputFile out(tmp.c_str(), header);
    out.setFrameBuffer(fb);
    out.writePixels(h);
  } catch (const std::exception& e) {
    std::error_code ec;
    std::filesystem::remove(tmp, ec);
    throw SceneError(fail(path, fmt::format("cannot write: {}", e.what())));
  }
  commit_file(tmp, path);
}

ibrw::Camera read_depth_image_camera(const std::string& path) {
  return with_exr_errors(path, [&] {
    Imf::InputFile in(path.c_str());
    const auto& dw = in.header().dataWindow();
    return camera_from_header(path, in.header(), dw.max.x - dw.min.x + 1, dw.max.y - dw.min.y + 1);
  });
}

ibrw::DepthImage read_depth_image(const std::string& path) {
  return with_exr_errors(path, [&] {
    Imf::InputFile in(path.c_str());
    const Imf::Header& header = in.header();
    const auto& dw = header.dataWindow();
    const int w = dw.max.x - dw.min.x + 1, h = dw.max.y - dw.min.y + 1;
    for (const char* c : {"R", "G", "B", "Z"}) {
      const Imf::Channel* ch = header.channels().findChannel(c);
      if (!ch)
        throw SceneError(fail(path, fmt::format("missing channel {}; expected R, G, B (colour) and Z (depth)", c)));
      if (ch->xSampling != 1 || ch->ySampling != 1)
        throw SceneError(fail(path, fmt::format("channel {} is subsampled {}x{}, so the channels have different sizes; "
                                                "expected every channel at full resolution",
                                                c, ch->xSampling, ch->ySampling)));
    }
    ibrw::DepthImage img;
    img.camera = camera_from_header(path, header, w, h);
    if (!in.isComplete()) throw SceneError(fail(path, "truncated: some of its scanlines are missing"));

    const std::size_t n = static_cast<std::size_t>(w) * h;
    img.color = ibrw::Image(w, h);
    img.depth.assign(n, 0.0f);
    // Slices are addressed relative to the data window's origin.
    const std::ptrdiff_t origin = static_cast<std::ptrdiff_t>(dw.min.y) * w + dw.min.x;
    Imf::FrameBuffer fb;
    char* rgb = reinterpret_cast<char*>(img.color.rgb.data() - origin);
    const std::size_t px = sizeof(glm::vec3);
    fb.insert("R", Imf::Slice(Imf::FLOAT, rgb, px, px * w));
    fb.insert("G", Imf::Slice(Imf::FLOAT, rgb + sizeof(float), px, px * w));
    fb.insert("B", Imf::Slice(Imf::FLOAT, rgb + 2 * sizeof(float), px, px * w));
    fb.insert("Z", Imf::Slice(Imf::FLOAT, reinterpret_cast<char*>(img.depth.data() - origin), sizeof(float),
                              sizeof(float) * w));
    in.setFrameBuffer(fb);
    in.readPixels(dw.min.y, dw.max.y);

    for (std::size_t p = 0; p < n; ++p) {
      const float z = img.depth[p];
      if (std::isnan(z) || z < 0)
        throw SceneError(fail(path, fmt::format("bad depth {} at pixel ({}, {}); expected a depth >= 0 or +inf (sky)",
                                                z, p % w, p / w)));
    }
    return img;
  });
}

float srgb_encode(float x) {
  x = std::clamp(x, 0.0f, 1.0f);
  return x <= 0.0031308f ? 12.92f * x : 1.055f * std::pow(x, 1.0f / 2.4f) - 0.055f;
}

float srgb_decode(float x) {
  x = std::clamp(x, 0.0f, 1.0f);
  return x <= 0.04045f ? x / 12.92f : std::pow((x + 0.055f) / 1.055f, 2.4f);
}

void write_png(const std::string& path, const ibrw::Image& image) {
  if (image.width <= 0 || image.height <= 0) throw SceneError(fail(path, "cannot write an empty image"));
  std::vector<unsigned char> bytes(image.rgb.size() * 3);
  for (std::size_t p = 0; p < image.rgb.size(); ++p)
    for (int k = 0; k < 3; ++k)
      bytes[3 * p + k] = static_cast<unsigned char>(std::lround(255.0f * srgb_encode(image.rgb[p][k])));
  const auto tmp = temporary_beside(path);
  if (!stbi_write_png(tmp.c_str(), image.width, image.height, 3, bytes.data(), image.width * 3)) {
    std::error_code ec;
    std::filesystem::remove(tmp, ec);
    throw SceneError(fail(path, "cannot write PNG"));
  }
  commit_file(tmp, path);
}

}  // namespace we::scenes
