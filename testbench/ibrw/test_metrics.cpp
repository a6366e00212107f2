// Image metrics: PSNR and SSIM against their formulas computed here, hole fraction.
#include <catch2/catch.hpp>
#include <cmath>
#include <random>

#include "model/ibrw/metrics.hpp"

using namespace we::ibrw;

TEST_CASE("ibrw metrics: PSNR of a uniform error and of identical images", "[ibrw][metrics]") {
  Image a(40, 30), b(40, 30);
  for (std::size_t k = 0; k < a.rgb.size(); ++k) {
    a.rgb[k] = glm::vec3(0.25f + 0.5f * float(k % 7) / 7);
    b.rgb[k] = a.rgb[k] + glm::vec3(0.01f, -0.01f, 0.01f);
  }
  CHECK(std::isinf(psnr(a, a)));
  CHECK(psnr(a, b) == Approx(40.0).margin(1e-3));  // MSE 1e-4
  // Values beyond [0, 1] are clamped first.
  Image c = a;
  for (auto& v : c.rgb) v += glm::vec3(5.f);
  Image ones(40, 30);
  for (auto& v : ones.rgb) v = glm::vec3(1.f);
  CHECK(psnr(c, ones) == Approx(std::numeric_limits<double>::infinity()));
}

TEST_CASE("ibrw metrics: SSIM against the formula, and its bounds", "[ibrw][metrics]") {
  // Images smaller than the window: one window with equal weights; compute the formula here.
  std::mt19937 rng(3);
  std::uniform_real_distribution<float> U(0, 1);
  Image a(8, 6), b(8, 6);
  for (std::size_t k = 0; k < a.rgb.size(); ++k) {
    a.rgb[k] = glm::vec3(U(rng));
    b.rgb[k] = glm::vec3(0.5f * a.rgb[k].r + 0.3f * U(rng));
  }
  double mx = 0, my = 0;
  const double n = double(a.rgb.size());
  for (std::size_t k = 0; k < a.rgb.size(); ++k) {
    mx += a.rgb[k].r / n;  // grey: luma equals the channel
    my += b.rgb[k].r / n;
  }
  double vx = 0, vy = 0, cxy = 0;
  for (std::size_t k = 0; k < a.rgb.size(); ++k) {
    vx += (a.rgb[k].r - mx) * (a.rgb[k].r - mx) / n;
    vy += (b.rgb[k].r - my) * (b.rgb[k].r - my) / n;
    cxy += (a.rgb[k].r - mx) * (b.rgb[k].r - my) / n;
  }
  const double c1 = 1e-4, c2 = 9e-4;
  const double expected = (2 * mx * my + c1) * (2 * cxy + c2) / ((mx * mx + my * my + c1) * (vx + vy + c2));
  CHECK(ssim(a, b) == Approx(expected).epsilon(1e-6));
  CHECK(ssim(a, a) == Approx(1.0));

  // Larger images: 1 for identical, lower with noise, lower still with more.
  Image x(64, 48), y1(64, 48), y2(64, 48);
  for (std::size_t k = 0; k < x.rgb.size(); ++k) {
    const float v = 0.5f + 0.4f * std::sin(float(k % 64) * 0.3f) * std::cos(float(k / 64) * 0.2f);
    x.rgb[k] = glm::vec3(v, v * 0.8f, 1 - v);
    y1.rgb[k] = x.rgb[k] + glm::vec3(0.02f * (U(rng) - 0.5f));
    y2.rgb[k] = x.rgb[k] + glm::vec3(0.3f * (U(rng) - 0.5f));
  }
  CHECK(ssim(x, x) == Approx(1.0));
  const double s1 = ssim(x, y1), s2 = ssim(x, y2);
  CHECK(s1 < 1.0);
  CHECK(s2 < s1);
  CHECK(s2 > -1.0);
  CHECK_THROWS(ssim(x, a));
}

TEST_CASE("ibrw metrics: hole fraction", "[ibrw][metrics]") {
  CHECK(hole_fraction({}) == 0);
  CHECK(hole_fraction({0, 1, 0, 1, 1, 0, 0, 0}) == Approx(3.0 / 8));
}

// Against a real photograph only the pixels the warp covered say how good the warp is: a mask
// (the holes) leaves pixels out of PSNR, and windows centred on them out of SSIM.
TEST_CASE("ibrw metrics: PSNR and SSIM leave out the masked pixels", "[ibrw][metrics]") {
  Image a(40, 30), b(40, 30);
  std::vector<std::uint8_t> holes(a.rgb.size(), 0);
  for (std::size_t k = 0; k < a.rgb.size(); ++k) {
    a.rgb[k] = glm::vec3(0.25f + 0.5f * float(k % 7) / 7);
    const bool hole = k % 40 < 10;  // the left quarter: black in b, as an unfilled hole
    b.rgb[k] = hole ? glm::vec3(0.f) : a.rgb[k] + glm::vec3(0.01f, -0.01f, 0.01f);
    holes[k] = hole;
  }
  CHECK(psnr(a, b) < 20);
  CHECK(psnr(a, b, &holes) == Approx(40.0).margin(1e-3));
  CHECK(ssim(a, b) < ssim(a, b, &holes));
  const std::vector<std::uint8_t> none(a.rgb.size(), 0), all(a.rgb.size(), 1);
  CHECK(psnr(a, b, &none) == psnr(a, b));
  CHECK(ssim(a, b, &none) == ssim(a, b));
  CHECK(std::isnan(psnr(a, b, &all)));
  CHECK(std::isnan(ssim(a, b, &all)));
  const std::vector<std::uint8_t> short_mask(10, 0);
  CHECK_THROWS(psnr(a, b, &short_mask));
}
