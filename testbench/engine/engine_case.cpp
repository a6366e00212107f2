// One case of the differential test (testbench/engine/des): reads a case file (config keys and
// frame jobs, the format des/README.md gives), runs it through the engine at `at`, and prints each
// frame's end and each node's finish in picoseconds from the start, the form des.py prints.
#include <yaml-cpp/yaml.h>

#include <cmath>
#include <cstdio>
#include <exception>
#include <map>
#include <string>
#include <vector>

#include "model/engine/warp_engine.hpp"

using namespace we;

namespace {

// The case's subsample loads, per region job: given ones, else timing.md's even spread.
class CaseSpread final : public model::SubsampleSpread {
 public:
  std::map<const contract::RegionJob*, std::vector<model::BankLoad>> loads;
  void spread(const contract::RegionJob& region, const model::WarpbufferBanks&,
              std::vector<model::BankLoad>& out) override {
    out = loads.at(&region);
  }
};

contract::TileId tile_id(const YAML::Node& n) { return contract::TileId{n.as<std::uint32_t>(), 0, 0, 0}; }

long long ps(double seconds) { return std::llround(seconds * 1e12); }

}  // namespace

int sc_main(int argc, char* argv[]) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: engine_case CASE.yaml\n");
    return 2;
  }
  try {
    const YAML::Node root = YAML::LoadFile(argv[1]);
    config::Config cfg;
    for (const auto& kv : root["config"]) cfg.set(kv.first.as<std::string>() + "=" + kv.second.as<std::string>());
    cfg.set("sim.fidelity=at");
    cfg.validate();
    const auto procs = static_cast<std::size_t>(cfg.integer("region_accumulator.sample_processors"));

    std::vector<contract::FrameJob> frames;
    for (const auto& f : root["frames"]) {
      contract::FrameJob& job = frames.emplace_back();
      job.frame = f["frame"].as<int>();
      for (const auto& n : f["nodes"]) {
        contract::NodeJob& nj = job.nodes.emplace_back();
        for (const auto& d : n["deliveries"]) {
          const auto source = d[1].as<std::string>();
          nj.deliveries.push_back({tile_id(d[0]),
                                   source == "host"   ? contract::TileSource::host
                                   : source == "peer" ? contract::TileSource::peer
                                                      : contract::TileSource::cache,
                                   contract::NodeId(d[2].as<int>())});
        }
        for (const auto& r : n["regions"]) {
          contract::RegionJob& rj = nj.regions.emplace_back();
          rj.region = contract::RegionId(r["region"].as<int>());
          rj.quadrant = r["quadrant"].as<int>();
          for (const auto& t : r["tiles"]) rj.tiles.push_back({tile_id(t[0]), 0, 256, t[1].as<std::uint32_t>()});
          ++job.regions;
        }
      }
    }
    // Loads by region job, once the jobs no longer move.
    CaseSpread spread;
    std::size_t fi = 0;
    for (const auto& f : root["frames"]) {
      std::size_t ni = 0;
      for (const auto& n : f["nodes"]) {
        std::size_t ri = 0;
        for (const auto& r : n["regions"]) {
          const contract::RegionJob& rj = frames[fi].nodes[ni].regions[ri++];
          auto& out = spread.loads[&rj];
          for (const auto& t : r["tiles"]) {
            const auto subsamples = t[1].as<std::uint64_t>();
            model::BankLoad load(procs, subsamples / procs);
            for (std::size_t p = 0; p < subsamples % procs; ++p) ++load[p];
            if (t.size() > 2) load = t[2].as<std::vector<std::uint64_t>>();
            out.push_back(load);
          }
        }
        ++ni;
      }
      ++fi;
    }

    contract::FrameList list(frames);
    const auto stats = model::simulate(cfg, list, {}, &spread);
    long long t0 = 0;  // the frame's start
    for (const auto& st : stats) {
      std::printf("frame %d end %lld\n", st.frame, t0 + ps(st.frame_time_s));
      for (std::size_t n = 0; n < st.nodes.size(); ++n)
        std::printf("node %zu finish %lld\n", n, t0 + ps(st.nodes[n].finish_s));
      t0 += ps(st.frame_time_s);
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "%s: %s\n", argv[1], e.what());
    return 1;
  }
  return 0;
}
