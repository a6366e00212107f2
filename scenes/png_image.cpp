// sRGB PNG previews of linear images, and the sRGB transfer functions.
#include "scenes/png_image.hpp"

#include <fmt/format.h>
#include <stb/stb_image_write.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <system_error>
#include <vector>

#include "scenes/atomic_file.hpp"
#include "scenes/error.hpp"

namespace we::scenes {

float srgb_encode(float x) {
  x = std::clamp(x, 0.0f, 1.0f);
  return x <= 0.0031308f ? 12.92f * x : 1.055f * std::pow(x, 1.0f / 2.4f) - 0.055f;
}

float srgb_decode(float x) {
  x = std::clamp(x, 0.0f, 1.0f);
  return x <= 0.04045f ? x / 12.92f : std::pow((x + 0.055f) / 1.055f, 2.4f);
}

void write_png(const std::string& path, const ibrw::Image& image) {
  if (image.width <= 0 || image.height <= 0) throw SceneError(fmt::format("{}: cannot write an empty image", path));
  std::vector<unsigned char> bytes(image.rgb.size() * 3);
  for (std::size_t p = 0; p < image.rgb.size(); ++p)
    for (int k = 0; k < 3; ++k)
      bytes[3 * p + k] = static_cast<unsigned char>(std::lround(255.0f * srgb_encode(image.rgb[p][k])));
  const auto tmp = temporary_beside(path);
  if (!stbi_write_png(tmp.c_str(), image.width, image.height, 3, bytes.data(), image.width * 3)) {
    std::error_code ec;
    std::filesystem::remove(tmp, ec);
    throw SceneError(fmt::format("{}: cannot write PNG", path));
  }
  commit_file(tmp, path);
}

}  // namespace we::scenes
