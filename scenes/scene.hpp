// A scene as the host and renderer use it: its layout, its reference images made (or read) on
// first use and cached on disk by a hash of their inputs, the cell of a camera, the cameras of a
// path, and ground truth for any camera.
#pragma once

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "model/ibrw/image.hpp"
#include "scenes/depth_image_io.hpp"
#include "scenes/generators.hpp"
#include "scenes/import.hpp"
#include "scenes/raycaster.hpp"
#include "scenes/scene_file.hpp"

namespace we::scenes {

// The cache folder of generated images: $WARPENGINE_CACHE/scenes, or ~/.cache/warpengine-sim/scenes.
std::filesystem::path scene_cache_dir();

// Says once a process, on stderr, that a write into the scene cache failed (`what`) and the run goes
// on without it: the cache only saves work, so a read-only or full cache folder costs time, never
// the run. Used by the image cache and the host's tile records.
void warn_cache_unwritable(const std::string& what);

// 64-bit FNV-1a of `text`, as 16 hex digits.
std::string hash_hex(const std::string& text);

// A 64-bit hash of bytes, fed in pieces (XXH64's rounds over 32-byte stripes, about 8 bytes an
// instruction: a 1.3 MB reference image in well under a millisecond); the same bytes give the same
// hash however they are cut. For keys and checksums of cache entries, not for security.
class ContentHash {
 public:
  void update(const void* data, std::size_t bytes);
  std::uint64_t digest() const;

 private:
  std::uint64_t lanes_[4] = {11400714785074694791ull + 14029467366897019727ull, 14029467366897019727ull, 0,
                             0 - 11400714785074694791ull};
  unsigned char pending_[32] = {};
  std::size_t pending_bytes_ = 0;
  std::uint64_t total_ = 0;
};

// ContentHash of a file's bytes: what a scene-cache entry derived from the file
// (host/tile_records.hpp) is keyed by. Throws SceneError naming the file when it cannot be read.
std::uint64_t file_content_hash(const std::string& path);

class Scene {
 public:
  // A built-in generator by name, a mesh file (.obj, .ply, .gltf, .glb; options images, distance,
  // elevation, top, inside, spacing, size, y_up, mtl_kd), a scene file, or a folder holding scene.yaml; a
  // scene file that names a generator or a mesh (`geometry:`) takes its geometry (and, where it
  // lists none, its images, cells and paths), a generator at its scale times `scale`; `options`
  // override the file's generator or geometry options. Throws SceneError.
  // `output`: the run's output camera, which a mesh's built-in layout (ring, inside) plans for; unset,
  // the scene file's `output` (or VGA at 70 degrees).
  static Scene open(const std::string& name_or_file, double scale = 1,
                    const std::map<std::string, double>& options = {},
                    const std::optional<OutputView>& output = std::nullopt);
  static Scene from_generator(const GeneratorSpec& spec);
  static Scene from_file(const std::string& path, double scale = 1, const std::map<std::string, double>& options = {},
                         const std::optional<OutputView>& output = std::nullopt);
  // A mesh (OBJ, PLY, glTF) with reference images placed around or inside it (import.hpp's MeshLayout)
  // for `output` (VGA at 70 degrees when unset).
  static Scene from_mesh(const std::string& path, const MeshLayout& layout = {},
                         const std::optional<OutputView>& output = std::nullopt);
  // A scene of ready data (file images) and, optionally, geometry to ray cast.
  Scene(SceneDesc desc, std::shared_ptr<const Mesh> mesh = nullptr, RenderOptions render = {});

  // Worker threads of its ray casting (0: one a core); the images do not depend on it.
  void set_threads(int threads) { render_.threads = threads; }

  const SceneDesc& desc() const { return desc_; }
  const std::string& name() const { return desc_.name; }
  std::size_t image_count() const { return desc_.images.size(); }
  const ImageSpec& image_spec(std::size_t i) const { return desc_.images.at(i); }

  // An image's camera without its pixels (for files, from the header).
  ibrw::Camera image_camera(std::size_t i) const;
  // An image's pixels: read from its file, or from the cache, or ray cast now (and cached). Held
  // only as long as a caller holds it, so memory follows what is in use.
  std::shared_ptr<const ibrw::DepthImage> image(std::size_t i) const;
  // Random access to an image's tiles, with each 16 x 16 tile's depth range from the header, so a
  // run loads only the tiles it selects (a ray-cast image is made and cached first). Held only as
  // long as a caller holds it.
  std::shared_ptr<const DepthImageReader> reader(std::size_t i) const;
  // Where a ray-cast image is cached (its checksum beside it, in `<path>.sum`); empty for file images.
  std::filesystem::path cache_path(std::size_t i) const;
  // Whether the cache holds the image as it was written (its checksum matches).
  bool cached(std::size_t i) const;

  // The cell containing p (the first listed, where cells touch), if any.
  std::optional<std::size_t> cell_of(const glm::dvec3& p) const;
  const Cell& cell(std::size_t c) const { return desc_.cells.at(c); }
  // The images a camera renders from: its cell's, or every image when the scene has no cells.
  std::vector<std::size_t> images_for(const glm::dvec3& eye) const;

  const CameraPath& path(const std::string& name) const;  // throws SceneError naming the paths
  // The path's first `max_frames` cameras (0: all); path_frames counts them all without making them.
  std::vector<ibrw::Camera> path_cameras(const std::string& name, double rate_hz = 30,
                                         std::size_t max_frames = 0) const;
  std::size_t path_frames(const std::string& name, double rate_hz = 30) const;
  // The cells the path's frames are in, in order of first visit.
  std::vector<std::size_t> cells_visited(const std::string& name, double rate_hz = 30) const;

  bool has_geometry() const { return mesh_ != nullptr; }
  // The camera's true image, ray cast, its colour from samples x samples rays a pixel (depth from
  // the centre ray). Throws SceneError when the scene has no geometry.
  ibrw::DepthImage ground_truth(const ibrw::Camera& camera, int samples = 1) const;

  // Makes (or finds cached) the given images; `progress` is told (done, total) after each.
  void generate(const std::vector<std::size_t>& images,
                const std::function<void(std::size_t, std::size_t)>& progress = {}) const;

 private:
  // A scene file's geometry: the mesh and, where the file lists none, its layout.
  static Scene from_geometry(SceneDesc file, const std::string& path, double scale,
                             const std::map<std::string, double>& options, const std::optional<OutputView>& output);
  // The file's own images and cells, paths, name and origin in place of the made ones.
  static void own_layout(SceneDesc& made, SceneDesc&& file, const std::string& path);
  const RayCaster& caster() const;
  // A ray-cast image from the cache, or made now and cached (where the cache can be written); with
  // mutex_ held.
  std::shared_ptr<const ibrw::DepthImage> made_locked(std::size_t i) const;
  std::string image_key(std::size_t i) const;

  SceneDesc desc_;
  std::shared_ptr<const Mesh> mesh_;
  RenderOptions render_;
  std::string geometry_key_;  // what the geometry depends on, for the cache's hash
  mutable std::shared_ptr<std::mutex> mutex_ = std::make_shared<std::mutex>();
  mutable std::shared_ptr<RayCaster> caster_;  // built on the first ray cast
  mutable std::map<std::size_t, std::weak_ptr<const ibrw::DepthImage>> loaded_;
  mutable std::map<std::size_t, std::weak_ptr<const DepthImageReader>> readers_;
};

}  // namespace we::scenes
