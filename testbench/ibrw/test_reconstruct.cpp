// Reconstruction: the tent on subsamples' true positions, the hole rule, the splat baseline.
#include <catch2/catch.hpp>

#include "model/ibrw/raster.hpp"
#include "model/ibrw/reconstruct.hpp"
#include "model/ibrw/warpbuffer.hpp"

using namespace we::ibrw;

namespace {

// Puts one subsample at global location (lx, ly) + (qx, qy) / 16 with 8-bit colour (r, g, b).
void put(Warpbuffer& wb, int lx, int ly, int qx, int qy, int r, int g, int b, float inv_z = 1.f) {
  SubsampleChannels p;
  p.x = ((lx - wb.x0()) << 16) + (qx << 12);
  p.y = ((ly - wb.y0()) << 16) + (qy << 12);
  p.r = r << 13;
  p.g = g << 13;
  p.b = b << 13;
  p.z = inv_z;
  wb.span<true>(p, SubsampleChannels{}, 1);
}

}  // namespace

TEST_CASE("ibrw reconstruct: a pixel weights its subsamples by their true positions", "[ibrw][reconstruct]") {
  KernelParams p;  // 2x2, tent radius 1 location
  const RegionLayout layout = RegionLayout::of(4, 4, p, 4, 4);
  Warpbuffer wb;
  layout.prepare(wb, 0, 0);
  // Pixel (1, 1): locations 2..3, centre (3, 3). Red at (2.75, 2.75), blue at (3.5, 3.5).
  put(wb, 2, 2, 12, 12, 255, 0, 0);
  put(wb, 3, 3, 8, 8, 0, 0, 255);
  // Every other pixel gets a grey subsample on its centre, so only pixel (1, 1) is tested.
  for (int j = 0; j < 4; ++j)
    for (int i = 0; i < 4; ++i)
      if (i != 1 || j != 1) put(wb, 2 * i + 1, 2 * j + 1, 0, 0, 100, 100, 100);
  RegionReconstructor recon(p);
  Image out(4, 4);
  std::vector<std::uint8_t> holes(16, 0);
  const ReconstructCounts c = recon.reconstruct(wb, layout, 0, 0, out, &holes);
  const double w_red = 0.75 * 0.75, w_blue = 0.5 * 0.5;
  CHECK(out.at(1, 1).r == Approx(w_red / (w_red + w_blue)).epsilon(1e-5));
  CHECK(out.at(1, 1).b == Approx(w_blue / (w_red + w_blue)).epsilon(1e-5));
  CHECK(out.at(0, 0).g == Approx(100 / 255.0).epsilon(1e-5));
  CHECK(c.hole_pixels == 0);
  CHECK(c.empty_locations == 64 - 17);
  // The splat baseline ignores offsets: the plain mean of the pixel's non-empty locations.
  KernelParams sp = p;
  sp.reconstruction = Reconstruction::splat;
  RegionReconstructor splat(sp);
  splat.reconstruct(wb, layout, 0, 0, out);
  CHECK(out.at(1, 1).r == Approx(0.5).epsilon(1e-5));
  CHECK(out.at(1, 1).b == Approx(0.5).epsilon(1e-5));
}

TEST_CASE("ibrw reconstruct: holes are found, filled from their neighbours, and the rest is black",
          "[ibrw][reconstruct]") {
  KernelParams p;
  const RegionLayout layout = RegionLayout::of(6, 4, p, 6, 4);
  Warpbuffer wb;
  layout.prepare(wb, 0, 0);
  // Only pixel (0, 0) has a subsample (white, on its centre); pixel (1, 0) has one at a location
  // of its own but a whole location from its centre along x: zero weight, so still a hole.
  put(wb, 1, 1, 0, 0, 255, 255, 255);
  put(wb, 2, 3, 0, 0, 0, 0, 255);
  RegionReconstructor recon(p);
  Image out(6, 4);
  std::vector<std::uint8_t> holes(24, 0);
  KernelParams one_pass = p;
  one_pass.hole_fill_passes = 1;
  RegionReconstructor recon1(one_pass);
  const ReconstructCounts c = recon1.reconstruct(wb, layout, 0, 0, out, &holes);
  CHECK(c.hole_pixels == 23);
  CHECK(holes[0] == 0);
  CHECK(holes[1] == 1);
  // One pass fills the 8-neighbours of (0, 0) with its colour; farther holes stay black.
  CHECK(out.at(1, 0).r == Approx(1.0));
  CHECK(out.at(1, 1).g == Approx(1.0));
  CHECK(out.at(0, 1).b == Approx(1.0));
  CHECK(out.at(2, 0).r == 0);
  CHECK(out.at(5, 3).r == 0);
  // With the default passes the white spreads over the whole region.
  recon.reconstruct(wb, layout, 0, 0, out);
  for (int j = 0; j < 4; ++j)
    for (int i = 0; i < 6; ++i) CHECK(out.at(i, j).r == Approx(1.0));
}
