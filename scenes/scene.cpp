// Scenes made lazily: an image is ray cast on first use, cached on disk by a hash of everything it
// depends on, and kept in memory only while used.
#include "scenes/scene.hpp"

#include <fmt/format.h>
#include <sys/stat.h>

#include <algorithm>
#include <atomic>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <iterator>
#include <map>
#include <mutex>

#include "scenes/atomic_file.hpp"
#include "scenes/depth_image_io.hpp"
#include "scenes/error.hpp"
#include "scenes/input_file.hpp"
#include "scenes/sequence.hpp"

namespace we::scenes {
namespace fs = std::filesystem;

namespace {
// Bump when generators, textures or the ray caster change what they make: old cache entries then
// simply stop matching.
constexpr const char* kGeneratorVersion = "scenes-v4";

std::string exact(double v) { return fmt::format("{:.17g}", v); }

// A file image whose scene file also gives its camera must be that camera's size: the host and
// the warp array index its pixels by the camera.
void check_file_size(const ImageSpec& s, const ibrw::Camera& file_camera) {
  if (s.camera && (s.camera->width() != file_camera.width() || s.camera->height() != file_camera.height()))
    throw SceneError(fmt::format("{}: is {}x{} but the scene file's camera is {}x{}; expected the same size", s.file,
                                 file_camera.width(), file_camera.height(), s.camera->width(), s.camera->height()));
}
}  // namespace

fs::path scene_cache_dir() {
  if (const char* env = std::getenv("WARPENGINE_CACHE"); env && *env) return fs::path(env) / "scenes";
  const char* home = std::getenv("HOME");
  return fs::path(home && *home ? home : "/tmp") / ".cache" / "warpengine-sim" / "scenes";
}

void warn_cache_unwritable(const std::string& what) {
  static std::atomic<bool> warned{false};
  if (!warned.exchange(true))
    std::fprintf(stderr, "warpengine-sim: warning: %s; going on without the scene cache\n", what.c_str());
}

std::string hash_hex(const std::string& text) {
  std::uint64_t h = 1469598103934665603ull;
  for (unsigned char c : text) {
    h ^= c;
    h *= 1099511628211ull;
  }
  return fmt::format("{:016x}", h);
}

namespace {
constexpr std::uint64_t kP1 = 11400714785074694791ull, kP2 = 14029467366897019727ull, kP3 = 1609587929392839161ull,
                        kP4 = 9650029242287828579ull;
std::uint64_t rotl(std::uint64_t x, int r) { return (x << r) | (x >> (64 - r)); }
}  // namespace

void ContentHash::update(const void* data, std::size_t bytes) {
  const auto* p = static_cast<const unsigned char*>(data);
  total_ += bytes;
  auto stripe = [&](const unsigned char* s) {
    for (int lane = 0; lane < 4; ++lane) {
      std::uint64_t w;
      std::memcpy(&w, s + 8 * lane, 8);
      lanes_[lane] = rotl(lanes_[lane] + w * kP2, 31) * kP1;
    }
  };
  if (pending_bytes_ > 0) {  // complete the stripe left over from the last piece
    const std::size_t take = std::min(bytes, 32 - pending_bytes_);
    std::memcpy(pending_ + pending_bytes_, p, take);
    pending_bytes_ += take, p += take, bytes -= take;
    if (pending_bytes_ < 32) return;
    stripe(pending_);
    pending_bytes_ = 0;
  }
  for (; bytes >= 32; p += 32, bytes -= 32) stripe(p);
  std::memcpy(pending_, p, bytes);
  pending_bytes_ = bytes;
}

std::uint64_t ContentHash::digest() const {
  std::uint64_t h = rotl(lanes_[0], 1) + rotl(lanes_[1], 7) + rotl(lanes_[2], 12) + rotl(lanes_[3], 18);
  for (std::size_t k = 0; k < pending_bytes_; ++k) h = (h ^ pending_[k]) * kP3;
  h = (h ^ total_) * kP4;
  return h ^ (h >> 29);
}

std::uint64_t file_content_hash(const std::string& path) {
  // Remembered by the file's identity and its last change: the scene cache's check and the host's
  // tile records both ask for a cached image's hash, and a file is read once for both.
  struct Seen {
    dev_t dev;
    ino_t ino;
    off_t size;
    long mtime_s, mtime_ns;
    std::uint64_t hash;
  };
  static std::mutex seen_mutex;
  static std::map<std::string, Seen> seen;
  struct stat st {};
  const bool known = ::stat(path.c_str(), &st) == 0;
  const auto same = [&](const Seen& s) {
    return s.dev == st.st_dev && s.ino == st.st_ino && s.size == st.st_size && s.mtime_s == st.st_mtim.tv_sec &&
           s.mtime_ns == st.st_mtim.tv_nsec;
  };
  if (known) {
    const std::lock_guard<std::mutex> lock(seen_mutex);
    if (const auto it = seen.find(path); it != seen.end() && same(it->second)) return it->second.hash;
  }
  std::FILE* f = std::fopen(path.c_str(), "rb");
  if (!f) throw SceneError(fmt::format("{}: cannot open to hash its content", path));
  ContentHash h;
  // One buffer a thread, kept: a fresh one each file would be fresh pages, faulted in by every read.
  constexpr std::size_t kChunk = std::size_t{1} << 18;
  thread_local const std::unique_ptr<unsigned char[]> buf(new unsigned char[kChunk]);
  for (std::size_t got; (got = std::fread(buf.get(), 1, kChunk, f)) > 0;) h.update(buf.get(), got);
  const bool failed = std::ferror(f) != 0;
  std::fclose(f);
  if (failed) throw SceneError(fmt::format("{}: cannot read to hash its content", path));
  const std::uint64_t hash = h.digest();
  if (known) {
    const std::lock_guard<std::mutex> lock(seen_mutex);
    seen[path] = {st.st_dev, st.st_ino, st.st_size, st.st_mtim.tv_sec, st.st_mtim.tv_nsec, hash};
  }
  return hash;
}

Scene::Scene(SceneDesc desc, std::shared_ptr<const Mesh> mesh, RenderOptions render)
    : desc_(std::move(desc)), mesh_(std::move(mesh)), render_(render) {
  if (desc_.generator) {
    geometry_key_ =
        fmt::format("{};{};scale={}", kGeneratorVersion, desc_.generator->name, exact(desc_.generator->scale));
    for (const auto& [k, v] : desc_.generator->options) geometry_key_ += fmt::format(";{}={}", k, exact(v));
  }
  geometry_key_ += fmt::format(";noise={};seed={}", exact(render_.depth_noise), render_.noise_seed);
  if (mesh_ && !desc_.generator) {
    // Imported geometry: the hash covers the mesh itself.
    std::string bytes(reinterpret_cast<const char*>(mesh_->positions.data()),
                      mesh_->positions.size() * sizeof(glm::vec3));
    bytes.append(reinterpret_cast<const char*>(mesh_->triangles.data()), mesh_->triangles.size() * sizeof(glm::uvec3));
    bytes.append(reinterpret_cast<const char*>(mesh_->colors.data()), mesh_->colors.size() * sizeof(glm::vec3));
    bytes.append(reinterpret_cast<const char*>(mesh_->uvs.data()), mesh_->uvs.size() * sizeof(glm::vec2));
    bytes.append(reinterpret_cast<const char*>(mesh_->texture_of.data()),
                 mesh_->texture_of.size() * sizeof(std::int32_t));
    geometry_key_ += ";mesh=" + hash_hex(bytes);
    for (const Texture& t : mesh_->textures) {  // texels by ContentHash: a texture is megabytes
      ContentHash h;
      h.update(t.texels.data(), t.texels.size() * sizeof(glm::vec3));
      geometry_key_ += fmt::format(";texture={}x{}:{:016x}:{},{},{}", t.width, t.height, h.digest(), exact(t.factor.x),
                                   exact(t.factor.y), exact(t.factor.z));
    }
  }
}

Scene Scene::from_generator(const GeneratorSpec& spec) {
  GeneratedScene g = scenes::generate(spec);
  return Scene(std::move(g.desc), std::make_shared<const Mesh>(std::move(g.mesh)), g.render);
}

Scene Scene::from_file(const std::string& path, double scale, const std::map<std::string, double>& options,
                       const std::optional<OutputView>& output) {
  SceneDesc d = load_scene_file(path);
  if (d.geometry) return from_geometry(std::move(d), path, scale, options, output);
  if (!d.generator) {
    if (!options.empty())
      throw SceneError(
          fmt::format("{}: option {}: the scene is images only; expected no options (or a generator or "
                      "geometry to take them)",
                      path, options.begin()->first));
    return Scene(std::move(d));
  }
  d.generator->scale *= scale;
  for (const auto& [k, v] : options) d.generator->options[k] = v;  // the command line's win
  GeneratedScene g;
  try {
    g = scenes::generate(*d.generator, d.width, d.height, d.fov_deg);
  } catch (const SceneError& e) {
    throw SceneError(fmt::format("{}: {}", path, e.what()));
  }
  own_layout(g.desc, std::move(d), path);
  return Scene(std::move(g.desc), std::make_shared<const Mesh>(std::move(g.mesh)), g.render);
}

void Scene::own_layout(SceneDesc& made, SceneDesc&& file, const std::string& path) {
  // The file's own layout wins where it has one.
  if (!file.images.empty()) {
    made.images = std::move(file.images);
    made.cells = std::move(file.cells);
  } else if (!file.cells.empty()) {
    throw SceneError(fmt::format("{}: cells: listed without images; cells name the file's own images", path));
  }
  if (!file.paths.empty()) made.paths = std::move(file.paths);
  made.name = file.name;
  made.origin = file.origin;
  if (file.geometry) made.geometry = std::move(file.geometry);
}

Scene Scene::from_geometry(SceneDesc d, const std::string& path, double scale,
                           const std::map<std::string, double>& options, const std::optional<OutputView>& output) {
  std::map<std::string, double> opts = d.geometry->options;
  for (const auto& [k, v] : options) opts[k] = v;  // the command line's win
  const MeshLayout layout = mesh_layout(opts, scale, path);
  auto mesh = std::make_shared<const Mesh>(read_mesh(d.geometry->file, layout.y_up, layout.mtl_kd_multiplies));
  // The run's output camera where it is given, else the file's own.
  const OutputView view = output.value_or(OutputView{d.width, d.height, d.fov_deg});
  SceneDesc made = mesh_scene_layout(*mesh, d.name, layout, view.width, view.height, view.fov_deg);
  own_layout(made, std::move(d), path);
  return Scene(std::move(made), std::move(mesh));
}

Scene Scene::from_mesh(const std::string& path, const MeshLayout& layout, const std::optional<OutputView>& output) {
  auto mesh = std::make_shared<const Mesh>(read_mesh(path, layout.y_up, layout.mtl_kd_multiplies));
  const OutputView view = output.value_or(OutputView{});
  SceneDesc d = mesh_scene_layout(*mesh, fs::path(path).stem().string(), layout, view.width, view.height, view.fov_deg);
  d.origin = path;
  return Scene(std::move(d), std::move(mesh));
}

Scene Scene::open(const std::string& name_or_file, double scale, const std::map<std::string, double>& options,
                  const std::optional<OutputView>& output) {
  if (find_generator(name_or_file)) return from_generator({name_or_file, scale, options});
  if (is_mesh_file(name_or_file)) return from_mesh(name_or_file, mesh_layout(options, scale, name_or_file), output);
  if (is_tum_sequence(name_or_file)) {
    SequenceOptions so;
    for (const auto& [k, v] : options) {
      if (k == "every" && v >= 1 && v == std::floor(v))
        so.every = static_cast<int>(v);
      else if (k == "fx" && v > 0)
        so.k.fx = v;
      else if (k == "fy" && v > 0)
        so.k.fy = v;
      else if (k == "cx")
        so.k.cx = v;
      else if (k == "cy")
        so.k.cy = v;
      else if (k == "depth_factor" && v > 0)
        so.depth_factor = v;
      else
        throw SceneError(
            fmt::format("{}: option {}={}: unknown or out of range; expected every (a whole number >= 1), "
                        "fx, fy, cx, cy (OpenCV's, pixels), depth_factor (> 0)",
                        name_or_file, k, v));
    }
    return Scene(read_tum_sequence(name_or_file, so));
  }
  // A folder `scene generate --out` wrote stands for its scene.yaml.
  if (fs::is_directory(name_or_file) && fs::exists(fs::path(name_or_file) / "scene.yaml"))
    return from_file((fs::path(name_or_file) / "scene.yaml").string(), scale, options, output);
  if (fs::exists(name_or_file)) {
    require_regular_file(name_or_file);
    return from_file(name_or_file, scale, options, output);
  }
  std::string names;
  for (const auto& g : generator_list()) names += (names.empty() ? "" : ", ") + g.name;
  throw SceneError(fmt::format("{}: no such scene file or generator; expected a scene file (YAML) or one of {}",
                               name_or_file, names));
}

ibrw::Camera Scene::image_camera(std::size_t i) const {
  const ImageSpec& s = desc_.images.at(i);
  if (s.camera) return *s.camera;
  return is_rgbd_frame(s.file) ? read_rgbd_camera(s.file) : read_depth_image_camera(s.file);
}

std::string Scene::image_key(std::size_t i) const {
  const ibrw::Camera c = *desc_.images.at(i).camera;
  const auto& k = c.intrinsics();
  std::string key =
      fmt::format("{};camera={}x{};k={},{},{},{};c={},{},{};r=", geometry_key_, c.width(), c.height(), exact(k.fx),
                  exact(k.fy), exact(k.cx), exact(k.cy), exact(c.center().x), exact(c.center().y), exact(c.center().z));
  for (int a = 0; a < 3; ++a)
    for (int b = 0; b < 3; ++b) key += exact(c.rotation()[a][b]) + ",";
  return key;
}

fs::path Scene::cache_path(std::size_t i) const {
  const ImageSpec& s = desc_.images.at(i);
  if (!s.file.empty() || !mesh_) return {};
  return scene_cache_dir() / fmt::format("{}-{}-{}.exr", desc_.name, s.name, hash_hex(image_key(i)));
}

namespace {
// Beside each cache entry, the ContentHash of its bytes: a damaged byte anywhere in it (the header's
// camera or depth ranges as much as the pixels, which only deflate's own check would notice) makes
// the entry be made again, as a truncated one is.
fs::path checksum_file(const fs::path& entry) { return entry.string() + ".sum"; }
std::string checksum_of(const fs::path& entry) { return fmt::format("{:016x}\n", file_content_hash(entry.string())); }

// Whether the cache holds the entry as it was written.
bool intact(const fs::path& entry) {
  if (!config::regular_file_problem(entry.string()).empty() ||
      !config::regular_file_problem(checksum_file(entry).string()).empty())
    return false;
  std::ifstream in(checksum_file(entry), std::ios::binary);
  const std::string stored{std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
  try {
    return stored == checksum_of(entry);
  } catch (const SceneError&) {
    return false;  // unreadable
  }
}

// Writes a made image and its checksum into the cache, or warns (once) and leaves the cache alone.
void store(const fs::path& entry, const ibrw::DepthImage& image) {
  try {
    write_depth_image(entry.string(), image);
    write_file_atomically(checksum_file(entry), checksum_of(entry));
  } catch (const std::exception& e) {  // SceneError, or the filesystem's when the folder cannot be made
    warn_cache_unwritable(e.what());
  }
}
}  // namespace

bool Scene::cached(std::size_t i) const {
  const auto p = cache_path(i);
  return !p.empty() && intact(p);
}

const RayCaster& Scene::caster() const {
  // Called with mutex_ held.
  if (!caster_) caster_ = std::make_shared<RayCaster>(*mesh_);
  return *caster_;
}

std::shared_ptr<const ibrw::DepthImage> Scene::made_locked(std::size_t i) const {
  const ImageSpec& s = desc_.images.at(i);
  if (!mesh_ || !s.camera)
    throw SceneError(fmt::format("{}: image {}: no file and no geometry to ray cast it from", desc_.origin, s.name));
  const fs::path cache = cache_path(i);
  if (intact(cache)) return std::make_shared<const ibrw::DepthImage>(read_depth_image(cache.string()));
  auto made = std::make_shared<ibrw::DepthImage>(caster().render(*s.camera, render_));
  check_depths_reach_hither(fmt::format("{}: image {}", desc_.origin, s.name), made->depth);
  store(cache, *made);
  return made;
}

std::shared_ptr<const ibrw::DepthImage> Scene::image(std::size_t i) const {
  const ImageSpec& s = desc_.images.at(i);
  std::lock_guard<std::mutex> lock(*mutex_);
  if (auto held = loaded_[i].lock()) return held;
  std::shared_ptr<const ibrw::DepthImage> img;
  if (s.file.empty())
    img = made_locked(i);
  else if (s.rgbd)
    img = std::make_shared<const ibrw::DepthImage>(read_rgbd_images(*s.rgbd, desc_.origin));
  else
    img = std::make_shared<const ibrw::DepthImage>(is_rgbd_frame(s.file) ? read_rgbd_frame(s.file)
                                                                         : read_depth_image(s.file));
  if (!s.file.empty()) check_file_size(s, img->camera);
  loaded_[i] = img;
  return img;
}

std::shared_ptr<const DepthImageReader> Scene::reader(std::size_t i) const {
  const ImageSpec& s = desc_.images.at(i);
  {
    std::lock_guard<std::mutex> lock(*mutex_);
    if (auto held = readers_[i].lock()) return held;
  }
  // Opened without the lock, so that several threads open several images' headers at once; only
  // ray casting (made_locked) holds it.
  std::shared_ptr<const DepthImageReader> r;
  if (s.rgbd) {
    r = std::make_shared<const DepthImageReader>(
        std::make_shared<const ibrw::DepthImage>(read_rgbd_images(*s.rgbd, desc_.origin)));
  } else if (!s.file.empty() && is_rgbd_frame(s.file)) {
    r = std::make_shared<const DepthImageReader>(std::make_shared<const ibrw::DepthImage>(read_rgbd_frame(s.file)));
  } else if (!s.file.empty()) {
    r = std::make_shared<const DepthImageReader>(s.file);
  } else {
    const fs::path cache = cache_path(i);
    std::shared_ptr<const ibrw::DepthImage> made;
    bool in_cache = intact(cache);
    if (!in_cache) {
      std::lock_guard<std::mutex> lock(*mutex_);
      made = made_locked(i);  // read back when another thread made it meanwhile
      in_cache = intact(cache);
    }
    // From the file when the cache holds it, so that only the tiles a run selects are in memory;
    // in memory when the cache cannot be written.
    r = in_cache ? std::make_shared<const DepthImageReader>(cache.string())
                 : std::make_shared<const DepthImageReader>(made);
  }
  if (!s.file.empty()) check_file_size(s, r->camera());
  std::lock_guard<std::mutex> lock(*mutex_);
  if (auto held = readers_[i].lock()) return held;  // another thread opened it meanwhile
  readers_[i] = r;
  return r;
}

std::optional<std::size_t> Scene::cell_of(const glm::dvec3& p) const {
  for (std::size_t c = 0; c < desc_.cells.size(); ++c)
    if (desc_.cells[c].contains(p)) return c;
  return std::nullopt;
}

std::vector<std::size_t> Scene::images_for(const glm::dvec3& eye) const {
  if (desc_.cells.empty()) {
    std::vector<std::size_t> all(desc_.images.size());
    for (std::size_t i = 0; i < all.size(); ++i) all[i] = i;
    return all;
  }
  const auto c = cell_of(eye);
  if (!c) return {};
  return desc_.cells[*c].images;
}

const CameraPath& Scene::path(const std::string& name) const {
  if (const auto* p = desc_.find_path(name)) return *p;
  std::string names;
  for (const auto& p : desc_.paths) names += (names.empty() ? "" : ", ") + p.name;
  throw SceneError(fmt::format("{}: no path named '{}'; expected one of {}", desc_.origin, name,
                               names.empty() ? "(the scene has no paths)" : names));
}

std::vector<ibrw::Camera> Scene::path_cameras(const std::string& name, double rate_hz, std::size_t max_frames) const {
  return scenes::path_cameras(desc_, path(name), rate_hz, max_frames);
}

std::size_t Scene::path_frames(const std::string& name, double rate_hz) const {
  return scenes::path_frames(path(name), rate_hz);
}

std::vector<std::size_t> Scene::cells_visited(const std::string& name, double rate_hz) const {
  // Pose by pose: a long path's cameras are never held at once.
  const CameraPath& p = path(name);
  std::vector<std::size_t> cells;
  for (std::size_t k = 0, n = scenes::path_frames(p, rate_hz); k < n; ++k) {
    if (const auto c = cell_of(p.eye_at(static_cast<double>(k) / rate_hz));
        c && std::find(cells.begin(), cells.end(), *c) == cells.end())
      cells.push_back(*c);
  }
  return cells;
}

ibrw::DepthImage Scene::ground_truth(const ibrw::Camera& camera, int samples) const {
  if (!mesh_)
    throw SceneError(fmt::format("{}: no geometry, so no ground truth (the scene is images only)", desc_.origin));
  std::lock_guard<std::mutex> lock(*mutex_);
  RenderOptions exact_depth;  // the truth has no range-finder noise
  exact_depth.threads = render_.threads;
  exact_depth.samples = samples;
  return caster().render(camera, exact_depth);
}

void Scene::generate(const std::vector<std::size_t>& images,
                     const std::function<void(std::size_t, std::size_t)>& progress) const {
  std::size_t done = 0;
  for (auto i : images) {
    if (desc_.images.at(i).file.empty() && !cached(i)) {  // files are there already
      std::lock_guard<std::mutex> lock(*mutex_);
      made_locked(i);
    }
    if (progress) progress(++done, images.size());
  }
}

}  // namespace we::scenes
