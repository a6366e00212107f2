// Image metrics against ground truth: PSNR, SSIM and the hole fraction.
#pragma once

#include <cstdint>
#include <vector>

#include "model/ibrw/image.hpp"

namespace we::ibrw {

// PSNR in dB over R, G and B clamped to [0, 1] (peak 1); +inf for identical images.
double psnr(const Image& a, const Image& b);

// Mean SSIM (Wang, Bovik, Sheikh, Simoncelli 2004) of the luma Y = 0.2126 R + 0.7152 G + 0.0722 B of
// the clamped colours: 11x11 Gaussian window, sigma 1.5, C1 = (0.01)^2, C2 = (0.03)^2 (dynamic range
// 1), averaged over every window that lies wholly inside the image (the whole image as one window
// when it is smaller than 11 pixels).
double ssim(const Image& a, const Image& b);

// Share of pixels marked as holes (non-zero).
double hole_fraction(const std::vector<std::uint8_t>& holes);

}  // namespace we::ibrw
