// The `analytic` fidelity: each frame's timing in closed form from the same costs the SystemC
// model uses (cycle model, link latencies and serializations, tile-cache writes, reconstruction),
// with no processes and no contention. It equals `lt` wherever nothing is contended and the
// host's stream and the nodes never wait on each other out of order; elsewhere it is the cheap
// first answer the speed/accuracy dial measures against `lt` and `at`.
#pragma once

#include <vector>

#include "model/contract/frame_job.hpp"
#include "model/engine/engine_params.hpp"
#include "model/engine/engine_stats.hpp"

namespace we::model {

std::vector<FrameStats> simulate_analytic(const EngineParams& p, contract::FrameSource& frames);

}  // namespace we::model
