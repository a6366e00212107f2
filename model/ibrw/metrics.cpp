// PSNR, SSIM (Gaussian 11x11, sigma 1.5) and hole fraction.
#include "model/ibrw/metrics.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace we::ibrw {

namespace {

void check_same_size(const Image& a, const Image& b, const std::vector<std::uint8_t>* skip) {
  if (a.width != b.width || a.height != b.height || a.rgb.empty() || (skip && skip->size() != a.rgb.size()))
    throw std::invalid_argument("image metrics: images (and the mask) must be non-empty and the same size");
}

std::vector<double> luma(const Image& im) {
  std::vector<double> y(im.rgb.size());
  for (std::size_t k = 0; k < y.size(); ++k) {
    const glm::vec3 c = glm::clamp(im.rgb[k], glm::vec3(0.f), glm::vec3(1.f));
    y[k] = 0.2126 * c.r + 0.7152 * c.g + 0.0722 * c.b;
  }
  return y;
}

}  // namespace

double psnr(const Image& a, const Image& b, const std::vector<std::uint8_t>* skip) {
  check_same_size(a, b, skip);
  double se = 0;
  std::size_t n = 0;
  for (std::size_t k = 0; k < a.rgb.size(); ++k) {
    if (skip && (*skip)[k]) continue;
    const glm::dvec3 d = glm::dvec3(glm::clamp(a.rgb[k], glm::vec3(0.f), glm::vec3(1.f))) -
                         glm::dvec3(glm::clamp(b.rgb[k], glm::vec3(0.f), glm::vec3(1.f)));
    se += glm::dot(d, d);
    ++n;
  }
  if (n == 0) return std::numeric_limits<double>::quiet_NaN();
  const double mse = se / (3.0 * double(n));
  return mse == 0 ? std::numeric_limits<double>::infinity() : 10.0 * std::log10(1.0 / mse);
}

double ssim(const Image& a, const Image& b, const std::vector<std::uint8_t>* skip) {
  check_same_size(a, b, skip);
  const auto skipped = [&](int i, int j) { return skip && (*skip)[std::size_t(j) * a.width + i]; };
  const std::vector<double> x = luma(a), y = luma(b);
  const int w = a.width, h = a.height;
  constexpr double c1 = 0.01 * 0.01, c2 = 0.03 * 0.03;
  auto ssim_of = [&](int i0, int j0, int nx, int ny, const double* wx, const double* wy) {
    double mx = 0, my = 0, sxx = 0, syy = 0, sxy = 0, sw = 0;
    for (int j = 0; j < ny; ++j)
      for (int i = 0; i < nx; ++i) {
        const double g = wx[i] * wy[j];
        const double p = x[std::size_t(j0 + j) * w + i0 + i], q = y[std::size_t(j0 + j) * w + i0 + i];
        mx += g * p;
        my += g * q;
        sxx += g * p * p;
        syy += g * q * q;
        sxy += g * p * q;
        sw += g;
      }
    mx /= sw;
    my /= sw;
    const double vx = sxx / sw - mx * mx, vy = syy / sw - my * my, cxy = sxy / sw - mx * my;
    return ((2 * mx * my + c1) * (2 * cxy + c2)) / ((mx * mx + my * my + c1) * (vx + vy + c2));
  };
  constexpr int kWin = 11;
  if (w < kWin || h < kWin) {
    if (skipped(w / 2, h / 2)) return std::numeric_limits<double>::quiet_NaN();
    const std::vector<double> ones(std::size_t(std::max(w, h)), 1.0);
    return ssim_of(0, 0, w, h, ones.data(), ones.data());
  }
  double g[kWin];
  for (int k = 0; k < kWin; ++k) g[k] = std::exp(-0.5 * (k - 5) * (k - 5) / (1.5 * 1.5));
  double total = 0;
  std::size_t n = 0;
  for (int j = 0; j + kWin <= h; ++j)
    for (int i = 0; i + kWin <= w; ++i)
      if (!skipped(i + kWin / 2, j + kWin / 2)) total += ssim_of(i, j, kWin, kWin, g, g), ++n;
  return n == 0 ? std::numeric_limits<double>::quiet_NaN() : total / double(n);
}

double hole_fraction(const std::vector<std::uint8_t>& holes) {
  if (holes.empty()) return 0;
  std::size_t n = 0;
  for (auto h : holes) n += h != 0;
  return double(n) / double(holes.size());
}

}  // namespace we::ibrw
