// Reading and writing reference depth images (OpenEXR) and colour previews (PNG).
//
// EXR layout: channels R, G, B (half, linear) and Z (float, view-axis depth, +inf = no surface), one
// scanline part, ZIP (lossless). The camera is in the header twice: the standard OpenEXR attributes
// `worldToCamera` and `worldToNDC` (M44f, row vectors, camera space left-handed with y up, NDC (0,0)
// the display window's top-left corner and (1,1) its bottom-right), for other tools; and exactly, in
// double precision, as `weWorldToCamera` (M44d, same convention) and `weIntrinsics` (M33d: K, the
// pixel-space intrinsics of camera.hpp, as Imath row-vector matrix, i.e. K transposed). A reader
// takes the exact attributes when present and falls back to the standard ones.
#pragma once

#include <string>

#include "model/ibrw/camera.hpp"
#include "model/ibrw/image.hpp"

namespace we::scenes {

// Writes `image` (its colour rounded to half) to `path`, atomically: a temporary name beside it,
// then a rename. Throws SceneError.
void write_depth_image(const std::string& path, const ibrw::DepthImage& image);

// Reads and validates a depth image: R, G, B and Z present, all full resolution, a camera whose size
// matches the data window, no NaN or negative depth, the file complete. Throws SceneError naming the
// file and what is wrong.
ibrw::DepthImage read_depth_image(const std::string& path);

// Only the camera of a depth image (reads the header, not the pixels). Throws SceneError.
ibrw::Camera read_depth_image_camera(const std::string& path);

// The colour rounded to half precision, as write_depth_image stores it (so an image made in memory
// and the one read back compare equal bit for bit).
void round_to_half(ibrw::Image& image);

// An 8-bit sRGB PNG preview of a linear image (clamped to [0, 1]), written atomically.
void write_png(const std::string& path, const ibrw::Image& image);

// The sRGB encoding of a linear value in [0, 1] (clamped).
float srgb_encode(float linear);
float srgb_decode(float encoded);

}  // namespace we::scenes
