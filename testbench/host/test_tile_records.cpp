// Tile records (host/tile_records.hpp): what a file gives back is what the kernels make from the
// pixels, bit for bit; a damaged or stale file is never taken; and a host that starts from the files
// plans the frames of one that makes every tile from the pixels.
#include <catch2/catch.hpp>
#include <cstring>
#include <fstream>
#include <iterator>

#include "host/host_model.hpp"
#include "host/tile_records.hpp"
#include "model/ibrw/segment.hpp"
#include "scenes/scene.hpp"
#include "testbench/scenes/test_util.hpp"

using namespace we;

namespace {

bool same_frustum(const ibrw::TileFrustum& a, const ibrw::TileFrustum& b) { return std::memcmp(&a, &b, sizeof a) == 0; }

std::string bytes_of(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

void write_bytes(const std::filesystem::path& p, const std::string& b) { std::ofstream(p, std::ios::binary) << b; }

struct Made {
  host::TileRecordsKey key;
  host::TileRecords records;
  int tiles_x = 0, tiles_y = 0;
};

// Every tile of `ref` segmented (or taken whole) into fresh records.
Made make_all(const ibrw::DepthImage& ref, bool segments) {
  Made m;
  const ibrw::KernelParams kp;
  m.key.content = 42;
  m.key.width = ref.width(), m.key.height = ref.height();
  m.key.tile_size = kp.tile_size;
  m.key.segments = segments;
  m.key.max_disparity_step = kp.max_disparity_step;
  m.tiles_x = (ref.width() + kp.tile_size - 1) / kp.tile_size;
  m.tiles_y = (ref.height() + kp.tile_size - 1) / kp.tile_size;
  m.records = host::TileRecords(m.tiles_x, m.tiles_y, kp.tile_size);
  for (int ty = 0; ty < m.tiles_y; ++ty)
    for (int tx = 0; tx < m.tiles_x; ++tx) {
      if ((tx + ty) % 3 == 0) continue;  // some tiles never made: the file holds only the known ones
      const std::size_t k = static_cast<std::size_t>(ty) * m.tiles_x + tx;
      const ibrw::TileCoord tile{tx * kp.tile_size, ty * kp.tile_size, kp.tile_size};
      if (segments) {
        m.records.set_segments(k, ibrw::segment_tile(ref, tile, kp, m.key.max_segments));
      } else {
        const int samples =
            std::min(kp.tile_size, ref.width() - tile.i0) * std::min(kp.tile_size, ref.height() - tile.j0);
        m.records.set_whole(k, samples, ibrw::tile_frustum(ref, tile, kp));
      }
    }
  return m;
}

// A town image (256 x 256): depth edges (facades against the sky and the street).
std::shared_ptr<const ibrw::DepthImage> town_image() {
  const scenes::Scene scene = scenes::Scene::open("town", 0.25);
  return scene.image(scene.images_for(scene.path_cameras("typ").front().center()).front());
}

}  // namespace

TEST_CASE("host: tile records read back are the kernels' segments and frusta, bit for bit", "[host][records]") {
  const scenes::test::TempDir dir;
  const auto ref = town_image();
  const ibrw::KernelParams kp;
  for (const bool segments : {false, true}) {
    const Made m = make_all(*ref, segments);
    const auto file = dir.path() / (segments ? "seg.tiles" : "whole.tiles");
    m.records.save(file, m.key);
    host::TileRecords back(m.tiles_x, m.tiles_y, kp.tile_size);
    REQUIRE(back.load(file, m.key));
    CHECK_FALSE(back.changed());
    std::size_t tiles = 0, multi = 0;
    for (int ty = 0; ty < m.tiles_y; ++ty)
      for (int tx = 0; tx < m.tiles_x; ++tx) {
        const std::size_t k = static_cast<std::size_t>(ty) * m.tiles_x + tx;
        INFO("tile " << tx << ", " << ty << (segments ? ", segments" : ", whole"));
        REQUIRE(back.known(k) == ((tx + ty) % 3 != 0));
        if (!back.known(k)) continue;
        ++tiles;
        // Against the kernels run again, not against the records that were saved.
        const ibrw::TileCoord tile{tx * kp.tile_size, ty * kp.tile_size, kp.tile_size};
        if (!segments) {
          REQUIRE(back.count(k) == 1);
          CHECK(back.begin(k)->mask == nullptr);
          CHECK(back.begin(k)->samples ==
                std::min(kp.tile_size, ref->width() - tile.i0) * std::min(kp.tile_size, ref->height() - tile.j0));
          CHECK(same_frustum(back.begin(k)->frustum, ibrw::tile_frustum(*ref, tile, kp)));
          continue;
        }
        const auto segs = ibrw::segment_tile(*ref, tile, kp, m.key.max_segments);
        REQUIRE(back.count(k) == segs.size());
        multi += segs.size() > 1;
        for (std::size_t s = 0; s < segs.size(); ++s) {
          const host::TileRecords::SegmentRecord& p = back.begin(k)[s];
          CHECK(p.segment == s);
          CHECK(p.samples == segs[s].samples);
          CHECK(same_frustum(p.frustum, segs[s].frustum));
          REQUIRE(p.mask != nullptr);
          CHECK(std::equal(segs[s].mask.begin(), segs[s].mask.end(), p.mask));
        }
      }
    CHECK(tiles > 10);
    if (segments) CHECK(multi > 0);  // some tile spans two surfaces, so masks are exercised
  }
}

TEST_CASE("host: damaged or stale tile records are not taken", "[host][records]") {
  const scenes::test::TempDir dir;
  const auto ref = town_image();
  const Made m = make_all(*ref, true);
  const auto file = dir.path() / "a.tiles";
  m.records.save(file, m.key);
  const std::string good = bytes_of(file);
  auto taken = [&](const host::TileRecordsKey& key) {
    host::TileRecords r(m.tiles_x, m.tiles_y, key.tile_size);
    const bool ok = r.load(file, key);
    bool any = false;
    for (std::size_t k = 0; k < static_cast<std::size_t>(m.tiles_x) * m.tiles_y; ++k) any = any || r.known(k);
    CHECK(ok == any);  // a refused file leaves nothing behind
    return ok;
  };
  REQUIRE(taken(m.key));
  SECTION("truncated") {
    write_bytes(file, good.substr(0, good.size() - 1));
    CHECK_FALSE(taken(m.key));
    write_bytes(file, good.substr(0, good.size() / 2));
    CHECK_FALSE(taken(m.key));
  }
  SECTION("a byte changed") {
    for (const std::size_t at : {std::size_t{60}, good.size() / 2, good.size() - 3}) {
      std::string bad = good;
      bad[at] = static_cast<char>(bad[at] ^ 0x10);
      write_bytes(file, bad);
      INFO("byte " << at);
      CHECK_FALSE(taken(m.key));
    }
  }
  SECTION("another image or other parameters") {
    host::TileRecordsKey k = m.key;
    k.content ^= 1;
    CHECK_FALSE(taken(k));
    k = m.key;
    k.max_disparity_step = 0.2;
    CHECK_FALSE(taken(k));
    k = m.key;
    k.max_segments = 4;
    CHECK_FALSE(taken(k));
    k = m.key;
    k.segments = false;
    CHECK_FALSE(taken(k));
    CHECK(host::TileRecords::file_for(k) != host::TileRecords::file_for(m.key));
  }
  SECTION("missing") {
    std::filesystem::remove(file);
    CHECK_FALSE(taken(m.key));
  }
}

TEST_CASE(
    "host: planning from saved tile records gives the frames of planning from pixels, and damaged records are made "
    "again",
    "[host][records]") {
  const scenes::test::TempDir dir;  // a cache of its own: its records start absent
  const scenes::Scene scene = scenes::Scene::open("town", 0.05);
  const auto tiles_dir = scenes::scene_cache_dir() / "tiles";
  for (const char* mode : {"vfc", "vfcts", "oc"}) {
    config::Config cfg;
    cfg.set("scene.name=town");
    cfg.set("scene.scale=0.05");
    cfg.set("output.resolution=200x136");
    cfg.set(std::string("host.mode=") + mode);
    const auto cameras = host::output_path(cfg, scene);
    // The frames, and their primitives' masks copied (they point into the host's records).
    struct Planned {
      std::vector<host::HostFrame> frames;
      std::vector<std::vector<std::string>> masks;
    };
    auto plan_all = [&] {
      Planned out;
      host::HostModel h(cfg, scene);
      for (std::size_t k = 0; k < cameras.size(); k += cameras.size() / 6) {
        out.frames.push_back(h.plan(cameras[k], static_cast<int>(k),
                                    k % 2 == 1 ? host::PlanDetail::counted() : host::PlanDetail::predicted()));
        auto& m = out.masks.emplace_back();
        for (const host::SelectedPrimitive& p : out.frames.back().primitives)
          m.push_back(p.mask ? std::string(reinterpret_cast<const char*>(p.mask), 16 * 16) : std::string());
      }
      return out;  // h saves its records here
    };
    std::filesystem::remove_all(tiles_dir);
    const Planned from_pixels = plan_all();
    std::vector<std::filesystem::path> files;
    for (const auto& e : std::filesystem::directory_iterator(tiles_dir)) files.push_back(e.path());
    REQUIRE(files.size() >= 4);
    std::vector<std::string> saved;
    for (const auto& f : files) saved.push_back(bytes_of(f));
    const Planned from_records = plan_all();
    for (const auto& f : files) write_bytes(f, bytes_of(f).substr(0, 100));  // damaged
    const Planned remade = plan_all();
    for (std::size_t f = 0; f < files.size(); ++f) CHECK(bytes_of(files[f]) == saved[f]);  // written again, whole
    for (const auto* other : {&from_records, &remade}) {
      REQUIRE(other->frames.size() == from_pixels.frames.size());
      for (std::size_t i = 0; i < from_pixels.frames.size(); ++i) {
        const host::HostFrame &a = from_pixels.frames[i], &b = other->frames[i];
        INFO(mode << ", frame " << a.job.frame);
        REQUIRE(a.primitives.size() == b.primitives.size());
        for (std::size_t p = 0; p < a.primitives.size(); ++p) {
          const host::SelectedPrimitive &x = a.primitives[p], &y = b.primitives[p];
          CHECK((x.image == y.image && x.tile.i0 == y.tile.i0 && x.tile.j0 == y.tile.j0 && x.segment == y.segment &&
                 x.samples == y.samples && x.subsamples == y.subsamples));
          CHECK(from_pixels.masks[i][p] == other->masks[i][p]);
        }
        CHECK(a.figures.binned == b.figures.binned);
        CHECK(a.figures.rendered_nowhere == b.figures.rendered_nowhere);
        CHECK(a.figures.host_tiles == b.figures.host_tiles);
        CHECK(a.figures.peer_tiles == b.figures.peer_tiles);
        CHECK(a.figures.predicted_imbalance == b.figures.predicted_imbalance);
        // Frames that warp nothing (predicted, vfc or vfcts) hold no pixels.
        const bool warps = a.job.frame % 2 == 1 || std::string(mode) == "oc";
        CHECK(b.images.empty() == !warps);
      }
    }
  }
}
