// Where a region's subsamples land among the region accumulator's sample processors (paper 2.4):
// the warpbuffer's locations are interleaved over the processors, and a tile's subsamples load
// each processor by how many of them fall on its locations. The engine asks a SubsampleSpread;
// the ones that measure it with the kernels are the harness's (testbench/harness). Plain C++.
#pragma once

#include <cstdint>
#include <vector>

#include "model/contract/frame_job.hpp"

namespace we::model {

// The interleaving of warpbuffer locations over P sample processors: an a x b block repeated over
// the warpbuffer (a x b = P, b the largest divisor of P not above its square root), so with four
// processors and 2x2 supersampling a pixel's four locations sit on four different processors.
class WarpbufferBanks {
 public:
  explicit WarpbufferBanks(int processors);
  int processors() const { return a_ * b_; }
  int block_width() const { return a_; }  // the a of the a x b block
  // The processor of global warpbuffer location (x, y).
  int of(int x, int y) const { return mod(x, a_) + a_ * mod(y, b_); }

 private:
  static int mod(int v, int m) { return ((v % m) + m) % m; }
  int a_ = 1, b_ = 1;
};

// A tile's subsamples per sample processor, indexed by processor.
using BankLoad = std::vector<std::uint64_t>;

// Where each tile of a region puts its subsamples: known where the detail warps tiles (image,
// counts). Without one the engine assumes them spread evenly over the processors.
class SubsampleSpread {
 public:
  virtual ~SubsampleSpread() = default;
  // out[k][p]: the subsamples of the region's k-th tile (bin order) that reach processor p.
  virtual void spread(const contract::RegionJob& region, const WarpbufferBanks& banks, std::vector<BankLoad>& out) = 0;
};

}  // namespace we::model
