// The parameter table itself: defaults are the paper's (DESIGN.md section 3).
#include "model/config/params.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <limits>

namespace we::config {
namespace {

using D = Dimension;
using T = ParamType;
constexpr double kBig = 1e15;

const std::vector<ParamSpec> kTable = {
    {"nodes",
     T::integer,
     "4",
     D::none,
     "",
     1,
     1024,
     {},
     "WarpEngine nodes on the ring (one node a region at most is useful)",
     "2.4, 3.3"},
    {"output.resolution",
     T::resolution,
     "VGA",
     D::none,
     "",
     1,
     16384,
     {},
     "desired-image size: VGA (720x486), XVGA (1280x1024), HDTV (2000x1000) or WxH in pixels",
     "3.1"},
    {"output.fov",
     T::real,
     "70 deg",
     D::angle,
     "deg",
     1,
     179,
     {},
     "horizontal field of view of the desired image",
     "3.1"},
    {"output.intrinsics",
     T::text,
     "fov",
     D::none,
     "",
     0,
     0,
     {},
     "the desired camera's intrinsics 'fx fy cx cy' in pixels (a real camera's, as its calibration gives them: "
     "see output.convention), or fov: square pixels, the principal point at the centre, fx from output.fov",
     ""},
    {"output.convention", T::choice, "opencv", D::none, "", 0, 0, "opencv|pixel_corner",
     "where output.intrinsics puts pixel centres: opencv (and TUM, Open3D) at integers, so cx = 319.5 is the centre "
     "of a 640-wide image; pixel_corner (ours, what scene files hold) at i + 0.5",
     ""},
    {"output.rate",
     T::real,
     "30 Hz",
     D::frequency,
     "Hz",
     1,
     1000,
     {},
     "target frame rate: sets the per-frame budget of every link in the closed forms",
     "3.2"},
    {"tile.size",
     T::integer,
     "16",
     D::none,
     "",
     2,
     64,
     {},
     "side of a tile in reference-image samples (a tile is size x size samples)",
     "3.1"},
    {"tile.sample_bytes",
     T::real,
     "8 B",
     D::size,
     "B",
     1,
     64,
     {},
     "bytes a reference-image sample takes (colour and depth)",
     "3.2"},
    {"tile.apron",
     T::integer,
     "0",
     D::none,
     "",
     0,
     4,
     {},
     "samples a tile carries beyond its side, shared with its neighbours, so the warp array can interpolate "
     "across the seam: 1 makes a 16 x 16 tile 17 x 17 samples on every link and in the tile cache (0: the paper's "
     "2 KB tile)",
     "3.2"},
    {"region.width",
     T::integer,
     "128",
     D::none,
     "",
     1,
     4096,
     {},
     "screen-region width in pixels (a multiple of tile.size)",
     "3.1"},
    {"region.height",
     T::integer,
     "128",
     D::none,
     "",
     1,
     4096,
     {},
     "screen-region height in pixels (a multiple of tile.size)",
     "3.1"},
    {"warpbuffer.supersampling",
     T::integer,
     "2",
     D::none,
     "",
     1,
     4,
     {},
     "warpbuffer locations a pixel along each axis (2 means 2x2)",
     "1.2"},
    {"warpbuffer.access_bytes",
     T::real,
     "10 B",
     D::size,
     "B",
     1,
     64,
     {},
     "average warpbuffer bytes accessed a subsample (8-byte subsamples, depth complexity 2)",
     "1.2"},
    {"warp_array.clock",
     T::real,
     "300 MHz",
     D::frequency,
     "MHz",
     1e6,
     1e11,
     {},
     "clock of the 16x16 SIMD warp array",
     "3.3"},
    {"warp_array.warp_cycles",
     T::integer,
     "2000",
     D::none,
     "",
     0,
     1e7,
     {},
     "cycles to warp one tile, before any subsample is output",
     "3.3"},
    {"warp_array.output_cycles",
     T::integer,
     "256",
     D::none,
     "",
     1,
     1e6,
     {},
     "cycles to output one subsample of every sample of a tile (a tile costs warp_cycles + n x this)",
     "3.3"},
    {"warp_array.subsamples",
     T::real,
     "8",
     D::none,
     "",
     1,
     256,
     {},
     "subsamples a sample (n) assumed where they are predicted, not measured",
     "1.2, 3.3"},
    {"region_accumulator.sample_processors",
     T::integer,
     "4",
     D::none,
     "",
     1,
     64,
     {},
     "sample processors resolving visibility in the warpbuffer (its locations interleaved over them)",
     "2.4"},
    {"region_accumulator.subsample_cycles",
     T::integer,
     "4",
     D::none,
     "",
     1,
     1e4,
     {},
     "cycles (warp-array clock) a sample processor takes to resolve one subsample; at 4 with 4 processors they "
     "keep up with the warp array's subsample a cycle when the subsamples spread evenly (at fidelity)",
     "2.4"},
    {"region_accumulator.queue_depth",
     T::integer,
     "64",
     D::none,
     "",
     0,
     1e6,
     {},
     "subsamples each sample processor's input queue holds: the warp array goes on while a processor works off "
     "this backlog (at fidelity; the paper gives no figure)",
     ""},
    {"region_accumulator.clear_cycles_per_pixel",
     T::real,
     "0",
     D::none,
     "",
     0,
     1000,
     {},
     "cycles each sample processor spends a pixel clearing a warpbuffer half after the swap (0: the reconstruction "
     "buffer's read clears it; at fidelity)",
     "2.4"},
    {"tile_cache.capacity",
     T::real,
     "256 Mbit",
     D::size,
     "Mbit",
     1,
     kBig,
     {},
     "storage of one tile-cache chip (256 Mbit SDRAM holds 16 Ktiles of 2 KB)",
     "3.2"},
    {"tile_cache.chips",
     T::integer,
     "1",
     D::none,
     "",
     1,
     4,
     {},
     "memory chips a tile cache: 1, 2 or 4 (capacity and bandwidth scale with it)",
     "3.2"},
    {"tile_cache.bandwidth",
     T::real,
     "266 MB/s",
     D::bandwidth,
     "MB/s",
     1,
     kBig,
     {},
     "bandwidth of one tile-cache chip (16 pins at 133 MHz)",
     "3.2"},
    {"tile_cache.instruction_share",
     T::real,
     "0.5",
     D::none,
     "",
     0,
     0.99,
     {},
     "share of tile-cache bandwidth kept for warp-array instructions",
     "3.2"},
    {"tile_cache.warp_reads",
     T::boolean,
     "false",
     D::none,
     "",
     0,
     0,
     {},
     "charge the warp array's load of every tile it renders to the tile-cache port (the paper counts only "
     "arrivals and forwards)",
     "3.2"},
    {"agp.bandwidth",
     T::real,
     "533 MB/s",
     D::bandwidth,
     "MB/s",
     1,
     kBig,
     {},
     "host-to-engine link: AGP 2x is 533 MB/s, AGP 4x 1066 MB/s",
     "3.2"},
    {"agp.latency",
     T::real,
     "1 us",
     D::time,
     "us",
     0,
     1,
     {},
     "latency of one host-to-engine transfer, before its bytes flow",
     ""},
    {"ring.bandwidth",
     T::real,
     "8 Gb/s",
     D::bandwidth,
     "Gb/s",
     1,
     kBig,
     {},
     "bandwidth of each ring link between nodes (8 to 64 Gb/s attainable)",
     "3.2"},
    {"ring.hop_latency", T::real, "10 ns", D::time, "ns", 0, 1, {}, "latency of one ring hop, stop to stop", ""},
    {"ring.buffer_depth",
     T::integer,
     "8",
     D::none,
     "",
     2,
     1e6,
     {},
     "messages a ring stop's transit buffer holds, and its injection buffer (the host's messages, a node's forwarded "
     "tiles); a full stop holds what feeds it; at least 2, for the bubble rule that keeps the ring free of deadlock "
     "(at fidelity)",
     "2.4"},
    {"reconstruction.method", T::choice, "forward", D::none, "", 0, 0, "forward|splat",
     "forward rasterization with subsample offsets (the WarpEngine's), or the one-location splat baseline", "2.4"},
    {"reconstruction.cycles_per_pixel",
     T::real,
     "1",
     D::none,
     "",
     0.01,
     1000,
     {},
     "reconstruction-buffer cycles (warp-array clock) to filter one output pixel of a region",
     ""},
    {"reconstruction.steal_cycles_per_pixel",
     T::real,
     "1",
     D::none,
     "",
     0,
     1000,
     {},
     "warpbuffer cycles each sample processor gives the reconstruction buffer a pixel, to read the finished half "
     "while the next region accumulates (at fidelity)",
     "2.4"},
    {"frame_buffer.pixel_bytes",
     T::real,
     "4 B",
     D::size,
     "B",
     1,
     64,
     {},
     "bytes a finished pixel takes on its way to the frame buffer",
     ""},
    {"sim.detail", T::choice, "image", D::none, "", 0, 0, "image|counts|predicted",
     "functional work: render the frame, count every tile's subsamples only, or predict them (n = "
     "warp_array.subsamples)",
     ""},
    {"sim.trace",
     T::boolean,
     "true",
     D::none,
     "",
     0,
     0,
     {},
     "write a trace (node states, link busy, frame) at lt and at: trace.vcd, or trace.fst by sim.trace_format",
     ""},
    {"sim.trace_format", T::choice, "vcd", D::none, "", 0, 0, "vcd|fst",
     "the trace's file: trace.vcd, or trace.fst (GTKWave's compressed format, converted from the VCD with "
     "vcd2fst from Debian's gtkwave package; trace.gtkw opens whichever is written)",
     ""},
    {"sim.trace_level", T::choice, "regions", D::none, "", 0, 0, "regions|tiles",
     "trace.vcd's detail: each node's state and region a region at a time and every link's and port's busy (and "
     "at at what waits for it), or also every tile's states (large on long paths)",
     ""},
    {"sim.frames",
     T::integer,
     "0",
     D::none,
     "",
     0,
     1e6,
     {},
     "frames of the path to simulate, from its start (0: all)",
     ""},
    {"sim.fidelity", T::choice, "lt", D::none, "", 0, 0, "analytic|lt|at|auto",
     "engine timing: closed form per node, TLM loosely timed (no contention), with contention on links and ports, "
     "or auto (the cheapest whose frame time stays within sim.auto_bound of at's on 3 calibration frames)",
     ""},
    {"sim.auto_bound",
     T::real,
     "2",
     D::none,
     "%",
     0,
     100,
     {},
     "sim.fidelity auto: the largest frame-time error against at, in % on any calibration frame, of the fidelity "
     "chosen",
     ""},
    {"sim.quantum",
     T::real,
     "100 us",
     D::time,
     "us",
     1e-12,
     1,
     {},
     "the lt fidelity's temporal-decoupling quantum, and the window its resources are charged by bandwidth in "
     "(shorter: contention seen sooner, slower)",
     ""},
    {"sim.threads",
     T::integer,
     "0",
     D::none,
     "",
     0,
     256,
     {},
     "worker threads of the ray caster (reference images, ground truth), the golden renderer, the host's tile reading, "
     "boxes and counting warps, and the run's image detail (0: one a core of the process's affinity mask); results "
     "do not depend on it",
     ""},
    {"scene.name",
     T::text,
     "town",
     D::none,
     "",
     0,
     0,
     {},
     "built-in scene (town, helicopter, room, plane, box, step, sphere, sky), scene file, or mesh (.obj, .ply, .gltf, "
     ".glb)",
     "3"},
    {"scene.path",
     T::text,
     "typ",
     D::none,
     "",
     0,
     0,
     {},
     "camera path of the scene (typ: a walk, rot: 90 degrees a second)",
     "3.2"},
    {"scene.scale",
     T::real,
     "1",
     D::none,
     "",
     0.001,
     4,
     {},
     "reference-image resolution factor (1: sampled at the output's rate, as in the paper); a scene file's "
     "generator samples at its own scale times this",
     "3.1"},
    {"host.bin_header_bytes",
     T::real,
     "16 B",
     D::size,
     "B",
     0,
     4096,
     {},
     "bytes of a region job's bin command over AGP and the ring, besides its entries (the region, its tile count)",
     ""},
    {"host.bin_entry_bytes",
     T::real,
     "8 B",
     D::size,
     "B",
     1,
     4096,
     {},
     "bytes a bin command takes for each tile the node warps in the region (the tile, its primitive)",
     ""},
    {"host.forward_request_bytes",
     T::real,
     "16 B",
     D::size,
     "B",
     1,
     4096,
     {},
     "bytes of the host's request that a node forward a tile from its cache to a peer",
     ""},
    {"host.mode", T::choice, "vfc", D::none, "", 0, 0, "vfc|vfcts|oc",
     "tile selection: view-frustum culling, the same on tile segments, or segments with occlusion culling and "
     "coincident-tile arbitration",
     "3"},
    {"host.oc_divisor",
     T::integer,
     "2",
     D::none,
     "",
     1,
     64,
     {},
     "desired pixels along a side of the block one sample of the occlusion-culling depth buffer stands for (oc)",
     "3"},
    {"host.oc_coincidence",
     T::real,
     "0.05",
     D::none,
     "",
     0,
     1,
     {},
     "relative depth within which a segment covered by a better-sampled one counts as the same surface (oc)",
     "3"},
    {"host.segments",
     T::integer,
     "8",
     D::none,
     "",
     1,
     8,
     {},
     "most depth segments a tile is split into (vfcts, oc)",
     "3"},
    {"host.allocation", T::choice, "static", D::none, "", 0, 0, "static|greedy|quasi_static|split",
     "region-to-node allocation: interleaved, greedy every frame, quasi-static (moves regions only past a bound), or "
     "greedy with only the bottleneck regions cut into quadrants",
     "3.2, 3.3"},
    {"host.imbalance_bound",
     T::real,
     "1.2",
     D::none,
     "",
     1,
     100,
     {},
     "predicted busiest/least-busy ratio above which quasi-static allocation reassigns regions",
     ""},
    {"host.cache_policy", T::choice, "drop_unused", D::none, "", 0, 0, "drop_unused|lru",
     "tile-cache replacement: drop a tile not used in a frame (the paper's), or capacity-bounded LRU", "3.2"},
};

std::size_t edit_distance(std::string_view a, std::string_view b) {
  std::vector<std::size_t> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diag = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t up = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diag + (a[i - 1] == b[j - 1] ? 0 : 1)});
      diag = up;
    }
  }
  return row[b.size()];
}

std::string_view last_part(std::string_view key) {
  const auto dot = key.rfind('.');
  return dot == std::string_view::npos ? key : key.substr(dot + 1);
}

}  // namespace

const std::vector<ParamSpec>& param_table() { return kTable; }

const ParamSpec* find_param(std::string_view key) {
  for (const auto& p : kTable)
    if (p.key == key) return &p;
  return nullptr;
}

std::vector<std::string_view> similar_keys(std::string_view key) {
  std::vector<std::pair<std::size_t, std::string_view>> scored;
  const std::size_t bound = std::max<std::size_t>(2, key.size() / 4);
  // The distance is at least the difference in length: a key far longer than any (50 MB) is not
  // compared character by character with each.
  const auto distance = [&](std::string_view a, std::string_view b) {
    return (a.size() > b.size() ? a.size() - b.size() : b.size() - a.size()) > bound ? bound + 1 : edit_distance(a, b);
  };
  for (const auto& p : kTable) {
    // A misspelt leaf under the right section, or the right leaf under the wrong section.
    const std::size_t d = std::min(distance(key, p.key), distance(last_part(key), last_part(p.key)) + 2);
    if (d <= bound) scored.emplace_back(d, p.key);
  }
  std::stable_sort(scored.begin(), scored.end(), [](auto& a, auto& b) { return a.first < b.first; });
  std::vector<std::string_view> out;  // only the closest, so the hint points somewhere
  for (std::size_t i = 0; i < scored.size() && i < 3 && scored[i].first == scored[0].first; ++i)
    out.push_back(scored[i].second);
  return out;
}

std::vector<std::string_view> split_choices(std::string_view choices) {
  std::vector<std::string_view> out;
  while (!choices.empty()) {
    const auto bar = choices.find('|');
    out.push_back(choices.substr(0, bar));
    if (bar == std::string_view::npos) break;
    choices.remove_prefix(bar + 1);
  }
  return out;
}

std::string_view type_name(const ParamSpec& p) {
  switch (p.type) {
    case T::integer:
      return "integer";
    case T::real:
      return p.dim == D::none ? "number" : dimension_name(p.dim);
    case T::boolean:
      return "boolean";
    case T::choice:
      return "choice";
    case T::resolution:
      return "resolution";
    case T::text:
      return "text";
  }
  return "";
}

std::string valid_values(const ParamSpec& p) {
  switch (p.type) {
    case T::choice: {
      const auto c = split_choices(p.choices);
      std::string s;
      for (std::size_t i = 0; i < c.size(); ++i)
        s += fmt::format("{}{}", i == 0 ? "" : (i + 1 == c.size() ? " or " : ", "), c[i]);
      return s;
    }
    case T::boolean:
      return "true or false";
    case T::text:
      return "a name or a path";
    case T::resolution:
      return fmt::format("VGA, XVGA, HDTV or WxH (each 1 to {:g})", p.max);
    case T::integer:
    case T::real:
      if (p.max >= kBig) return fmt::format("at least {}", format_quantity(p.min, p.dim, p.unit));
      return fmt::format("{} to {}", format_quantity(p.min, p.dim, p.unit), format_quantity(p.max, p.dim, p.unit));
  }
  return {};
}

std::string markdown_table() {
  std::string s = "| key | type | default | valid | description | paper |\n|---|---|---|---|---|---|\n";
  for (const auto& p : kTable) {
    s += fmt::format("| `{}` | {} | `{}` | {} | {} | {} |\n", p.key, type_name(p), p.default_value, valid_values(p),
                     p.description, p.paper.empty() ? "" : fmt::format("§{}", p.paper));
    if (p.key == "scene.scale")  // not a declared key: a family of them (Config::scene_options)
      s += "| `scene.options.KEY` | number | (none) | what the scene takes | an option of the scene: a generator's "
           "(`blocks`, `distance`, ...), a mesh's (`images`, `inside`, `y_up`, ...) or a sequence's (`every`, ...), "
           "as `scene --option KEY=NUMBER` and `--option` of every command; scenes/README.md | |\n";
  }
  return s;
}

std::string explain(const ParamSpec& p) {
  std::string s = fmt::format("{}\n  {}\n  type:    {}\n  default: {}\n  valid:   {}\n", p.key, p.description,
                              type_name(p), p.default_value, valid_values(p));
  if (p.dim != D::none) {
    s += fmt::format("  units:   {} (shown in {}), always written with the value: {}\n", dimension_name(p.dim), p.unit,
                     unit_names(p.dim));
    if (const std::string prefixes = prefix_names(p.dim); !prefixes.empty())
      s += fmt::format("  prefixes: {}\n", prefixes);
  }
  if (!p.paper.empty()) s += fmt::format("  paper:   section {}\n", p.paper);
  return s;
}

}  // namespace we::config
