// Image metrics against ground truth: PSNR, SSIM and the hole fraction.
#pragma once

#include <cstdint>
#include <vector>

#include "model/ibrw/image.hpp"

namespace we::ibrw {

// PSNR in dB over R, G and B clamped to [0, 1] (peak 1); +inf for identical images. `skip`
// (image-sized, e.g. the holes) leaves out the pixels where it is non-zero; NaN when none is left.
double psnr(const Image& a, const Image& b, const std::vector<std::uint8_t>* skip = nullptr);

// Mean SSIM (Wang, Bovik, Sheikh, Simoncelli 2004) of the luma Y = 0.2126 R + 0.7152 G + 0.0722 B of
// the clamped colours: 11x11 Gaussian window, sigma 1.5, C1 = (0.01)^2, C2 = (0.03)^2 (dynamic range
// 1), averaged over every window that lies wholly inside the image (the whole image as one window,
// centred at (width / 2, height / 2), when it is smaller than 11 pixels). `skip` leaves out the
// windows whose centre pixel it marks; NaN when none is left.
double ssim(const Image& a, const Image& b, const std::vector<std::uint8_t>* skip = nullptr);

// Share of pixels marked as holes (non-zero).
double hole_fraction(const std::vector<std::uint8_t>& holes);

}  // namespace we::ibrw
