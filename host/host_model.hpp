// The host (paper 2.4): for each desired camera it selects tiles or tile segments of the camera's
// cell's reference images (tile_selection.hpp: vfc, vfcts, oc), pre-transforms each to its conservative warpbuffer box,
// bins the boxes into regions, allocates regions to nodes, asks the tile-cache directory where each
// node's tiles come from, and writes the frame's job for the engine. It measures the paper's host
// figures as it goes.
#pragma once

#include <cstdint>
#include <map>
#include <memory>
#include <optional>
#include <vector>

#include "host/allocation.hpp"
#include "host/region_grid.hpp"
#include "host/tile_cache_directory.hpp"
#include "host/tile_records.hpp"
#include "host/tile_selection.hpp"
#include "model/config/config.hpp"
#include "model/contract/frame_job.hpp"
#include "model/contract/warpbuffer_banks.hpp"
#include "model/ibrw/camera.hpp"
#include "model/ibrw/image.hpp"
#include "model/ibrw/params.hpp"
#include "model/ibrw/render.hpp"
#include "model/ibrw/tile.hpp"
#include "scenes/scene.hpp"

namespace we::host {

// The kernels' parameters a config implies (supersampling, tile size, reconstruction).
ibrw::KernelParams kernel_params(const config::Config& cfg);

// The worker threads sim.threads asks for (0: one a core).
int worker_threads(const config::Config& cfg);

// The golden renderer's parameters for the config: its kernels, regions, segments (host.mode vfcts,
// at most host.segments a tile) and worker_threads (any count gives the same image).
ibrw::RenderParams render_params(const config::Config& cfg);

// The desired camera of a path camera at the config's output resolution and intrinsics (output.intrinsics,
// or square pixels centred at output.fov).
ibrw::Camera output_camera(const config::Config& cfg, const ibrw::Camera& path_camera);

// The desired cameras of the config's scene.path at output.rate, cut to sim.frames (0: all).
std::vector<ibrw::Camera> output_path(const config::Config& cfg, const scenes::Scene& scene);
// How many output_path makes, counted without making them.
std::size_t output_frames(const config::Config& cfg, const scenes::Scene& scene);

// A selected tile or tile segment: what a bin entry points to.
struct SelectedPrimitive {
  std::uint32_t image = 0;  // scene image index
  ibrw::TileCoord tile;
  std::uint8_t segment = 0;
  const std::uint8_t* mask = nullptr;  // segment samples (null: the whole tile)
  int samples = 0;
  std::int64_t subsamples = 0;  // generated (counted or predicted)
};

// The paper's host figures for one frame (section 3.1, appendix 1).
struct HostFigures {
  std::size_t selected_primitives = 0;  // tiles (vfc) or segments (vfcts, oc) the selection keeps
  std::size_t selected_tiles = 0;       // distinct tiles among them ("Sel. Tiles")
  std::size_t binned = 0;               // primitives in all bins, with repeats
  double overlap = 1;                   // binned / selected_primitives
  double tiles_per_pixel = 0;           // selected_tiles / output pixels
  std::size_t rendered_nowhere = 0;     // bin entries with no sample in their region (counted detail)
  double error_percent = -1;            // rendered_nowhere / binned x 100; -1 when not counted
  std::size_t host_tiles = 0, peer_tiles = 0, cache_hits = 0;
  std::int64_t samples = 0, subsamples = 0;
  double predicted_imbalance = 1;  // busiest / least busy node by predicted cycles
};

// Where each tile job of a frame puts its subsamples among the region accumulator's sample
// processors, counted from its primitive's counting warp (HostModel::plan with PlanDetail::counted(banks)): the warp
// rasterized into a BankCounter (bank_loads.hpp) of each bin entry's warpbuffer, guard band
// included. Every entry of every bin is counted before allocation, whole regions' and, under split
// allocation, quadrants', so whichever jobs allocation makes have their loads without a warp of
// their own.
struct TileJobLoads {
  int processors = 0;                 // 0: not counted
  std::vector<std::uint64_t> counts;  // `processors` a bin entry, the bins in order
  // The first entry of region job (region r, quadrant q)'s bin: first[5 r + q + 1] (q = -1: whole).
  std::vector<std::size_t> first;
  // Tile job k of `job` (a job of the frame): its counts, processor by processor.
  const std::uint64_t* of(const contract::RegionJob& job, std::size_t k) const {
    return counts.data() +
           (first[5 * static_cast<std::size_t>(job.region.value) + static_cast<std::size_t>(job.quadrant + 1)] + k) *
               static_cast<std::size_t>(processors);
  }
};

struct HostFrame {
  contract::FrameJob job;
  HostFigures figures;
  ibrw::Camera camera;
  std::vector<SelectedPrimitive> primitives;                                // the frame's selection
  std::map<std::uint32_t, std::shared_ptr<const ibrw::DepthImage>> images;  // held for the frame
  std::map<std::uint32_t, ibrw::WarpTransform> transforms;                  // each image's warp to the desired view
  TileJobLoads loads;                                                       // counted when plan was given `banks`
};

// One bin entry as the warp that rendered it counted it: its primitive's subsamples (the same in
// every entry of the primitive) and whether any of the primitive's own samples lands in the
// entry's region (when none does, the entry is the paper's error, 3.1).
struct EntryCounts {
  std::int64_t subsamples = 0;
  bool landed = false;
};

// What renders a frame's bins before allocation at the image detail (FrameRenderer), so that the
// counted figures come from the rendering warps and no primitive is warped only to be counted.
class BinRenderer {
 public:
  virtual ~BinRenderer() = default;
  // Renders region r of `frame` whole from bins.tiles[r] for every region; out[r][k]: the counts of
  // the k-th entry of region r's bin. `frame` has its camera, primitives, images and transforms.
  virtual void render_bins(const HostFrame& frame, const Bins& bins, std::vector<std::vector<EntryCounts>>& out) = 0;
};

// How plan() knows each selected primitive's subsamples and the error figure (sim.detail).
// - predicted: from its samples and warp_array.subsamples, no pixel read, no error figure;
// - counted: each primitive warped once, count-only, over sim.threads threads; with `loads` (the
//   counts detail where the engine queues the sample processors) the warp is set up for
//   rasterizing too and counts its bin entries' loads on those processors (HostFrame::loads);
// - rendered: from `renderer`'s render of the bins (the image detail; every primitive is in a bin:
//   boxes are clipped to the screen).
// The figures are the same for counted and rendered, and for any thread count.
class PlanDetail {
 public:
  static PlanDetail predicted() { return PlanDetail(); }
  static PlanDetail counted(const contract::WarpbufferBanks* loads = nullptr) {
    PlanDetail d;
    d.counts_ = true;
    d.loads_ = loads;
    return d;
  }
  static PlanDetail rendered(BinRenderer& renderer) {
    PlanDetail d;
    d.counts_ = true;
    d.renderer_ = &renderer;
    return d;
  }
  bool counts() const { return counts_; }                            // counted or rendered
  BinRenderer* renderer() const { return renderer_; }                // rendered only
  const contract::WarpbufferBanks* loads() const { return loads_; }  // counted with loads only

 private:
  PlanDetail() = default;
  bool counts_ = false;
  BinRenderer* renderer_ = nullptr;
  const contract::WarpbufferBanks* loads_ = nullptr;
};

// Every bin entry of a list of bins (numbered bin by bin, each bin's in order), listed by
// primitive too, so that a primitive's one counting warp counts the loads of all its entries.
struct PrimitiveEntries {
  struct At {
    std::uint32_t bin;
    std::size_t entry;
  };
  std::vector<std::size_t> first;  // bin b's first entry; the last, one past every entry
  std::vector<std::size_t> start;  // primitive i's entries are at[start[i], start[i + 1])
  std::vector<At> at;

  PrimitiveEntries() = default;
  PrimitiveEntries(const std::vector<const std::vector<std::uint32_t>*>& bins, std::size_t primitives)
      : first{0}, start(primitives + 1, 0) {
    for (const auto* b : bins) {
      first.push_back(first.back() + b->size());
      for (std::uint32_t i : *b) ++start[i + 1];
    }
    for (std::size_t i = 0; i < primitives; ++i) start[i + 1] += start[i];
    at.resize(first.back());
    std::vector<std::size_t> next(start.begin(), start.end() - 1);
    for (std::size_t b = 0; b < bins.size(); ++b)
      for (std::size_t k = 0; k < bins[b]->size(); ++k)
        at[next[(*bins[b])[k]]++] = {static_cast<std::uint32_t>(b), first[b] + k};
  }
};

class HostModel {
 public:
  HostModel(const config::Config& cfg, const scenes::Scene& scene);
  ~HostModel();  // saves the records the run added (save_records)
  HostModel(const HostModel&) = delete;
  HostModel& operator=(const HostModel&) = delete;

  // Plans frame `frame` for `camera` (already at the output resolution): the cell's images held
  // (1), the primitives selected (2-3), binned (4), their subsamples known as `detail` says, the
  // regions allocated (5), and the nodes' jobs and deliveries made from the directory (6-7).
  HostFrame plan(const ibrw::Camera& camera, int frame, const PlanDetail& detail);

  // plan()'s steps, in order, each filling in `hf` (its camera and frame set first) and leaving
  // the next what it needs; plan() is exactly these calls.
  // The selected primitives (candidates' indices, in the order of hf.primitives) and their boxes.
  struct Selection {
    std::vector<std::size_t> selected;
    std::vector<ScreenBox> boxes;
    // A tile's segments are consecutive candidates, and the selection keeps their order: a
    // primitive starts a new distinct tile when its tile is not the previous one's. tile_of: its
    // tile's number.
    std::vector<std::uint32_t> tile_of;
    std::uint32_t distinct_tiles = 0;
  };
  // Binning's bins (step 4): the regions' and, under split allocation, the half-size grid's, whose
  // regions are the quadrants; and, when loads are counted, every entry of both listed by primitive.
  struct Binned {
    Bins bins, quadrant_bins;
    PrimitiveEntries entries;  // whole bins [0, regions), then the quadrant bins
  };
  // 1. The camera's cell's images, opened as they enter; the other cells' let go.
  std::vector<std::uint32_t> hold_cell(const ibrw::Camera& camera);
  // 2-3. The primitives whose boxes meet the screen, and the selector's choice of them
  // (hf.primitives); `counts`: their pixels are read for counting warps.
  Selection select(const std::vector<std::uint32_t>& images, bool counts, HostFrame& hf);
  // 4. The selection's boxes binned into the regions (hf.figures' binned and overlap).
  Binned bin(const Selection& sel, HostFrame& hf) const;
  // Each primitive's subsamples and the error figure, as `detail` says.
  void count(const Selection& sel, const PlanDetail& detail, Binned& binned, HostFrame& hf);
  // 5. The regions (or quadrants) given to nodes from their predicted cycles.
  std::vector<WorkUnit> allocate(const Binned& binned, HostFrame& hf);
  // 6-7. Each node's region jobs and the tiles delivered to it, from the tile cache's directory.
  void make_jobs(const std::vector<WorkUnit>& units, const Selection& sel, const Binned& binned, bool loads,
                 HostFrame& hf);

  const RegionGrid& grid() const { return grid_; }

 private:
  // An image as the host holds it while it is in the cell: its reader (the header: camera and each
  // tile's depth range), its tiles' primitives (segments, samples, frusta and masks: from the scene
  // cache's records file, or made from the pixels), and the pixels of the tiles that needed them so
  // far, read block by block into a full-size image (blocks never needed hold nothing but zeros, and
  // an image no tile of which needed pixels is never allocated).
  struct ImageTiles {
    std::shared_ptr<const scenes::DepthImageReader> reader;
    std::shared_ptr<ibrw::DepthImage> image;  // null until a tile's pixels are needed
    int tiles_x = 0, tiles_y = 0;
    bool bounded = false;           // the header has the tiles' depth ranges (header_bound)
    std::vector<glm::vec2> ranges;  // when bounded: each tile's (min, max) depth, row-major
    // The header bound for the whole image and for each group of kGroup x kGroup tiles (row-major):
    // each holds its tiles' bounds, so a view its box misses skips all of them at once.
    ibrw::TileFrustum image_bound;
    int groups_x = 0;
    std::vector<ibrw::TileFrustum> group_bound;
    std::vector<std::uint8_t> block_loaded;  // per kBlock x kBlock block of pixels
    std::vector<std::uint8_t> pixels_in;     // per tile: its footprint's pixels read
    std::vector<std::uint8_t> one_surface;   // per tile: occlusion culling's memo (Candidate::one_surface)
    TileRecords records;
    std::optional<TileRecordsKey> key;  // the records file's key (none for an image in memory)
  };
  // An image of the cell as it enters: its header opened, its records loaded, its bounds made.
  ImageTiles open_image(std::uint32_t image) const;
  // A tile's frustum bound from the header's depth ranges (needs it.bounded).
  ibrw::TileFrustum header_bound(const ImageTiles& it, int tx, int ty) const;
  // The tile's primitives made, from its pixels (its footprint, apron included), unless the records
  // have them; and with `pixels`, its pixels read in for the kernels. Touches only `it`: images are
  // prepared on several threads, each image on one.
  void prepare(ImageTiles& it, int tx, int ty, bool pixels);
  // select()'s candidates (candidates_, origin_): the primitives whose boxes meet the screen.
  void gather_candidates(const std::vector<std::uint32_t>& images, bool pixels, HostFrame& hf);
  // gather_candidates' last step: the reaching tiles' primitives whose boxes meet the screen.
  void box_candidates(const std::vector<std::uint32_t>& images, const std::vector<ImageTiles*>& held,
                      const std::vector<std::vector<std::uint32_t>>& reaching, bool pixels, HostFrame& hf);
  // count()'s host warps: subsamples, landed regions (`landed`, per primitive) and, with `banks`, loads.
  void count_warps(const Selection& sel, const contract::WarpbufferBanks* banks, Binned& binned,
                   std::vector<std::vector<std::uint32_t>>& landed, HostFrame& hf);
  // The half-size grid's region that is quadrant q of `region` (split allocation), -1 past the screen.
  int quadrant_bin(int region, int q) const;
  // Writes an image's records file when this run made tiles it lacked (best effort: a cache that
  // cannot be written costs the next run the pixels, nothing else).
  static void save_records(const ImageTiles& it);

  const config::Config& cfg_;
  const scenes::Scene& scene_;
  ibrw::KernelParams kp_;
  RegionGrid grid_;
  std::unique_ptr<TileSelector> selector_;
  int max_segments_;
  int nodes_;
  int threads_;  // sim.threads (0: one a core): the counting warps' threads
  double predicted_n_;
  std::unique_ptr<Allocator> allocator_;
  std::optional<RegionGrid> quadrants_;  // the half-size grid whose regions are quadrants (split)
  std::vector<contract::NodeId> previous_;
  TileCacheDirectory directory_;
  std::map<std::uint32_t, ImageTiles> tiles_;
  // plan()'s scratch, kept across frames so that its large buffers are not allocated (and their
  // pages faulted in) again every frame.
  std::vector<Candidate> candidates_;
  std::vector<std::pair<std::uint32_t, std::uint8_t>> origin_;
  std::vector<ibrw::WarpbufferBox> boxes_;  // box_candidates' boxes of the reaching primitives, kept across frames
  std::vector<std::uint64_t> seen_;
};

}  // namespace we::host
