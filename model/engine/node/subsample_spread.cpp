// Interleaving warpbuffer locations over the sample processors.
#include "model/engine/node/subsample_spread.hpp"

namespace we::model {

WarpbufferBanks::WarpbufferBanks(int processors) {
  for (int b = 1; b * b <= processors; ++b)
    if (processors % b == 0) b_ = b;
  a_ = processors / b_;
}

}  // namespace we::model
