// Importing a user's data: meshes through Assimp (OBJ, PLY, glTF 2.0), and RGB-D frames (PNG/JPEG
// colour, 16-bit PNG depth).
#include "scenes/import.hpp"

#include <assimp/DefaultIOSystem.h>
#include <assimp/material.h>
#include <assimp/postprocess.h>
#include <assimp/scene.h>
#include <fmt/format.h>
#include <stb/stb_image.h>

#include <algorithm>
#include <assimp/Importer.hpp>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <limits>
#include <memory>
#include <optional>
#include <sstream>
#include <vector>

#include "scenes/depth_image_io.hpp"
#include "scenes/error.hpp"
#include "scenes/generators.hpp"
#include "scenes/input_file.hpp"
#include "scenes/png_image.hpp"
#include "scenes/texture.hpp"
#include "scenes/yaml_reader.hpp"

namespace we::scenes {
namespace fs = std::filesystem;

namespace {

std::string extension(const std::string& path) {
  std::string e = fs::path(path).extension().string();
  for (auto& c : e) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return e;
}

// ---- Meshes, through Assimp --------------------------------------------------------------------

enum class Format { obj, ply, gltf };

std::optional<Format> mesh_format(const std::string& path) {
  const auto e = extension(path);
  if (e == ".obj") return Format::obj;
  if (e == ".ply") return Format::ply;
  if (e == ".gltf" || e == ".glb") return Format::gltf;
  return std::nullopt;
}

// Assimp's file access, opening only regular files: an MTL or a glTF buffer that names a FIFO
// would block the open for good, a device stream forever (as for every other input, scenes/README.md).
// It remembers the first file it was asked for and could not give: Assimp goes on without a
// missing MTL, silently.
class RegularFiles : public Assimp::DefaultIOSystem {
 public:
  bool Exists(const char* file) const override { return usable(file); }
  Assimp::IOStream* Open(const char* file, const char* mode) override {
    return usable(file) ? Assimp::DefaultIOSystem::Open(file, mode) : nullptr;
  }
  // The first file asked for that is not there or not a regular file, and why; empty if none.
  std::string missing() const { return missing_; }

 private:
  bool usable(const char* file) const {
    const std::string what = config::regular_file_problem(file);
    if (!what.empty() && missing_.empty()) missing_ = fmt::format("{} (named by it): {}", file, what);
    return what.empty();
  }
  mutable std::string missing_;
};

// What is wrong with a PLY file's header that Assimp 5.2's PLY reader would spin on for good or
// overrun the heap with (all found by fuzzing), or "": no `end_header` line within the first MiB
// (corpus/fuzz/mesh/ply_without_end_header); an end_header that ends the file, with no line end
// after it (corpus/fuzz/mesh/end_header_ends_file: spun after a malformed line); a `property` line
// before any `element` line, whose property has no element to belong to
// (corpus/fuzz/mesh/property_before_element: spun when the file ended at its end_header); an
// element declared twice (corpus/fuzz/mesh/element_declared_twice:
// Assimp sized its vertex array by one declaration and filled it by the other, writing past the
// block; valgrind saw it, AddressSanitizer only later, in a block freed next to it); an element
// line without its count, or with one past the file's size (every instance takes a byte at
// least; corpus/fuzz/mesh/element_without_count: Assimp took the name for the count and asked
// for 11 GB).
std::string ply_header_problem(const std::string& path) {
  std::error_code ec;
  const std::uintmax_t bytes = fs::file_size(path, ec);
  std::ifstream in(path, std::ios::binary);
  std::string line;
  bool element = false;
  std::map<std::string, std::size_t> elements;  // each element's name, its line
  std::size_t n = 0;
  for (std::size_t read = 0; read < (std::size_t{1} << 20) && std::getline(in, line); read += line.size() + 1) {
    ++n;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    // Every hang found ended the file at its end_header, after a malformed line.
    if (line == "end_header")
      return in.eof() ? fmt::format(
                            "header line {}: end_header ends the file without a line end; expected a line "
                            "end after it, then the data (is the file truncated?)",
                            n)
                      : "";
    std::istringstream words(line);
    std::string word, name, count, extra;
    words >> word >> name >> count >> extra;
    if (word == "element") {
      element = true;
      const bool whole =
          !count.empty() && count.size() <= 19 && count.find_first_not_of("0123456789") == std::string::npos;
      if (!whole || !extra.empty())
        return fmt::format("header line {}: {}: expected element NAME COUNT, the count a whole number", n,
                           config::quoted(line));
      if (!ec && std::stoull(count) > bytes)
        return fmt::format(
            "header line {}: element {} of {} instances in a file of {} bytes; expected at most "
            "one instance a byte (is the count corrupt?)",
            n, config::quoted(name), count, bytes);
      if (const auto [at, first] = elements.emplace(name, n); !first)
        return fmt::format("header line {}: element {} declared again (first on line {}); expected each element once",
                           n, config::quoted(name), at->second);
    }
    if (word == "property" && !element)
      return fmt::format(
          "header line {}: a property before any element; expected each property line after the "
          "element line it belongs to",
          n);
  }
  return "no end_header line in its first MiB; expected a PLY header ending in end_header (a truncated header?)";
}

// What is wrong with a binary glTF's (GLB's) header or chunks, or "" (also for JSON glTF): a
// declared length or a chunk past the file's end. Assimp 5.2 allocates a chunk's declared length
// before reading it (found by fuzzing: corpus/fuzz/mesh/glb_chunk_past_end asked for 4 GB).
std::string glb_problem(const std::string& path) {
  std::error_code ec;
  const std::uintmax_t bytes = fs::file_size(path, ec);
  std::ifstream in(path, std::ios::binary);
  unsigned char h[12];
  if (ec || !in.read(reinterpret_cast<char*>(h), sizeof h) || std::memcmp(h, "glTF", 4) != 0) return "";
  const auto u32 = [](const unsigned char* p) {
    return std::uint32_t{p[0]} | std::uint32_t{p[1]} << 8 | std::uint32_t{p[2]} << 16 | std::uint32_t{p[3]} << 24;
  };
  if (u32(h + 8) > bytes)
    return fmt::format("GLB header declares {} bytes but the file has {}; expected its own length (is it truncated?)",
                       u32(h + 8), bytes);
  for (std::uintmax_t at = 12; at + 8 <= bytes;) {
    unsigned char c[8];
    in.seekg(static_cast<std::streamoff>(at));
    if (!in.read(reinterpret_cast<char*>(c), sizeof c)) break;
    const std::uintmax_t end = at + 8 + u32(c);
    if (end > bytes)
      return fmt::format(
          "GLB chunk at byte {} declares {} bytes, past the file's end at {}; expected chunks within "
          "the file (is it truncated?)",
          at, u32(c), bytes);
    at = end;
  }
  return "";
}

// One line of Assimp's message (a few of its parsers end theirs with a newline).
std::string one_line(std::string s) {
  for (auto& c : s)
    if (c == '\n' || c == '\r') c = ' ';
  while (!s.empty() && s.back() == ' ') s.pop_back();
  return s;
}

// The polygon's vertices idx[i..j], closed by the edge from idx[j] to idx[i], as triangles: those of
// the part before its middle vertex, the middle one's, then the part after. A triangle or a quad
// comes out as a fan from its first vertex. A long polygon's triangles stay about as wide as they
// are long, where a fan's are slivers across the whole polygon whose boxes every ray meets: a convex
// 100000-vertex polygon took 17 s to ray cast as a fan (one frame, scale 1), 0.8 s split so. Time
// and triangles (n - 2) are linear in n; the recursion is log2(n) deep. (Assimp's own
// aiProcess_Triangulate clips ears: a 400000-vertex polygon took over a minute.)
void add_polygon_part(Mesh& m, const unsigned* idx, std::size_t i, std::size_t j, unsigned base) {
  while (j - i >= 2) {
    const std::size_t mid = (i + j + 1) / 2;
    add_polygon_part(m, idx, i, mid, base);
    m.triangles.push_back(glm::uvec3(idx[i], idx[mid], idx[j]) + glm::uvec3(base));
    i = mid;
  }
}

// Texels of an image file or of a model's embedded image, decoded from sRGB to linear light.
Texture decode_texture(const std::string& name, const std::unique_ptr<stbi_uc, void (*)(void*)>& px, int w, int h) {
  Texture t;
  t.name = name;
  t.width = w, t.height = h;
  t.texels.resize(static_cast<std::size_t>(w) * h);
  float lut[256];
  for (int i = 0; i < 256; ++i) lut[i] = srgb_decode(static_cast<float>(i) / 255.0f);
  for (std::size_t p = 0; p < t.texels.size(); ++p)
    t.texels[p] = {lut[px.get()[3 * p]], lut[px.get()[3 * p + 1]], lut[px.get()[3 * p + 2]]};
  return t;
}

// The base-colour texture a material names: embedded ("*0" in a .glb, or by file name) or a file
// beside the model. Throws SceneError naming the model and the texture.
Texture load_texture(const aiScene& scene, const std::string& model, const std::string& file) {
  using Pixels = std::unique_ptr<stbi_uc, void (*)(void*)>;
  int w = 0, h = 0, n = 0;
  // Held as linear floats, 12 bytes a texel: 16384 a side is 3.2 GB.
  constexpr unsigned kLargestSide = 16384;
  const auto check_size = [&](const std::string& name, unsigned tw, unsigned th) {
    if (tw > kLargestSide || th > kLargestSide)
      throw SceneError(
          fmt::format("{}: {}: {}x{} texels; expected at most {} a side", model, name, tw, th, kLargestSide));
  };
  if (const aiTexture* e = scene.GetEmbeddedTexture(file.c_str())) {
    const std::string name = fmt::format("embedded texture {}", config::quoted(file));
    if (!e->pcData || e->mWidth == 0 || e->mWidth > static_cast<unsigned>(std::numeric_limits<int>::max()))
      throw SceneError(fmt::format("{}: {}: no data; expected an image", model, name));
    if (e->mHeight > 0) check_size(name, e->mWidth, e->mHeight);
    if (e->mHeight == 0) {  // a compressed image (PNG, JPEG) of mWidth bytes
      const auto* bytes = reinterpret_cast<const stbi_uc*>(e->pcData);
      if (stbi_info_from_memory(bytes, static_cast<int>(e->mWidth), &w, &h, &n))
        check_size(name, static_cast<unsigned>(w), static_cast<unsigned>(h));
      Pixels px(stbi_load_from_memory(bytes, static_cast<int>(e->mWidth), &w, &h, &n, 3), stbi_image_free);
      if (!px)
        throw SceneError(
            fmt::format("{}: {}: cannot decode: {}; expected a PNG or JPEG image", model, name, stbi_failure_reason()));
      return decode_texture(name, px, w, h);
    }
    Pixels px(static_cast<stbi_uc*>(std::malloc(3 * static_cast<std::size_t>(e->mWidth) * e->mHeight)), std::free);
    if (!px) throw SceneError(fmt::format("{}: {}: {}x{} texels: out of memory", model, name, e->mWidth, e->mHeight));
    for (std::size_t p = 0; p < static_cast<std::size_t>(e->mWidth) * e->mHeight; ++p)
      px.get()[3 * p] = e->pcData[p].r, px.get()[3 * p + 1] = e->pcData[p].g, px.get()[3 * p + 2] = e->pcData[p].b;
    return decode_texture(name, px, static_cast<int>(e->mWidth), static_cast<int>(e->mHeight));
  }
  std::string rel = file;
  std::replace(rel.begin(), rel.end(), '\\', '/');  // MTL files written on Windows
  const std::string path = (fs::path(model).parent_path() / rel).string();
  if (const std::string what = config::regular_file_problem(path); !what.empty())
    throw SceneError(fmt::format("{}: texture {}: {}", model, path, what));
  if (stbi_info(path.c_str(), &w, &h, &n)) check_size(path, static_cast<unsigned>(w), static_cast<unsigned>(h));
  Pixels px(stbi_load(path.c_str(), &w, &h, &n, 3), stbi_image_free);
  if (!px)
    throw SceneError(fmt::format("{}: texture {}: cannot read: {}; expected a PNG or JPEG image", model, path,
                                 stbi_failure_reason()));
  return decode_texture(path, px, w, h);
}

// A material's base colour (glTF's baseColorFactor, else the diffuse colour) and its texture's
// file, if any.
glm::vec3 material_color(const aiMaterial& mat, std::string& texture) {
  aiString file;
  texture.clear();
  if (mat.GetTexture(aiTextureType_BASE_COLOR, 0, &file) == AI_SUCCESS ||
      mat.GetTexture(aiTextureType_DIFFUSE, 0, &file) == AI_SUCCESS)
    texture = file.C_Str();
  aiColor4D c(1, 1, 1, 1);
  if (mat.Get(AI_MATKEY_BASE_COLOR, c) != AI_SUCCESS) mat.Get(AI_MATKEY_COLOR_DIFFUSE, c);
  return {c.r, c.g, c.b};
}

// A mesh without colours gets a procedural field over its own size: textured, like the generators.
void color_field(Mesh& m, const std::vector<bool>& where) {
  glm::vec3 lo(std::numeric_limits<float>::max()), hi(-std::numeric_limits<float>::max());
  for (const auto& p : m.positions) lo = glm::min(lo, p), hi = glm::max(hi, p);
  const float scale = 12.0f / std::max(glm::length(hi - lo), 1e-6f);
  for (std::size_t v = 0; v < m.positions.size(); ++v) {
    if (!where[v]) continue;
    const glm::vec3 q = (m.positions[v] - lo) * scale;
    const float a = value_noise(q, 3), b = value_noise(2.7f * q, 5);
    m.colors[v] = glm::mix(glm::vec3(0.75f, 0.6f, 0.35f), glm::vec3(0.2f, 0.35f, 0.6f), a) * (0.6f + 0.5f * b);
  }
}

// The meshes' data as Assimp read it, before anything uses it: every array there, every index in range.
void check_indices(const aiScene& scene, const std::string& path) {
  if (scene.mNumMeshes > 0 && !scene.mMeshes)
    throw SceneError(fmt::format("{}: no mesh data; expected a mesh with faces", path));
  for (unsigned mi = 0; mi < scene.mNumMeshes; ++mi) {
    const aiMesh* a = scene.mMeshes[mi];
    if (!a || (a->mNumVertices > 0 && !a->mVertices) || (a->mNumFaces > 0 && !a->mFaces))
      throw SceneError(fmt::format("{}: mesh {}: no vertex or face data; expected a mesh with faces", path, mi));
    for (unsigned f = 0; f < a->mNumFaces; ++f) {
      const aiFace& face = a->mFaces[f];
      if (face.mNumIndices > 0 && !face.mIndices)
        throw SceneError(fmt::format("{}: face {}: no vertex indices; expected a polygon", path, f));
      for (unsigned k = 0; k < face.mNumIndices; ++k)
        if (face.mIndices[k] >= a->mNumVertices)
          throw SceneError(
              fmt::format("{}: face {}: vertex index {} out of range ({} vertices); expected indices below {} "
                          "(is the file truncated or corrupt?)",
                          path, f, face.mIndices[k], a->mNumVertices, a->mNumVertices));
    }
  }
}

// The mesh as Assimp read it; `field`: the vertices the procedural colour field is for (coloured
// once the positions are checked).
Mesh convert(const aiScene& scene, const std::string& path, Format format, bool mtl_kd_multiplies,
             std::vector<bool>& field) {
  Mesh m;
  // Colours, by what the file gives: a mesh's vertex colours (sRGB in OBJ and PLY, linear in
  // glTF), else its material's texture (times its factor), else a colour of the file's own
  // material, else (no colour anywhere: Assimp's default material) the procedural field.
  std::vector<int> texture_of_material(scene.mNumMaterials, -2);  // -2: not loaded yet, -1: none
  for (unsigned mi = 0; mi < scene.mNumMeshes; ++mi) {
    const aiMesh& a = *scene.mMeshes[mi];
    const auto base = static_cast<unsigned>(m.positions.size());
    if (static_cast<std::size_t>(base) + a.mNumVertices > std::numeric_limits<unsigned>::max())
      throw SceneError(fmt::format("{}: more than {} vertices", path, std::numeric_limits<unsigned>::max()));
    const aiMaterial* mat = a.mMaterialIndex < scene.mNumMaterials ? scene.mMaterials[a.mMaterialIndex] : nullptr;
    std::string texture_file;
    glm::vec3 factor(1.0f);
    bool own_color = false;
    if (mat) {
      factor = material_color(*mat, texture_file);
      own_color = format != Format::ply && mat->GetName() != aiString(AI_DEFAULT_MATERIAL_NAME);
    }
    int texture = -1;
    if (!a.HasVertexColors(0) && !texture_file.empty() && a.HasTextureCoords(0)) {
      int& t = texture_of_material[a.mMaterialIndex];
      if (t == -2) {
        m.textures.push_back(load_texture(scene, path, texture_file));
        // An MTL's Kd beside its map_Kd: the MTL specification multiplies them, but Blender writes
        // its base colour's default (Kd 0.8) beside a texture and reads the texture alone back, so
        // the product renders Blender's exports 20% darker. The texture alone, as Blender and most
        // exporters mean it, unless `mtl_kd` 1 asks for the product; said once a material.
        if (format == Format::obj && !mtl_kd_multiplies && factor != glm::vec3(1.0f)) {
          std::fprintf(stderr,
                       "warpengine-sim: warning: %s: material %s: Kd %g %g %g left out beside its map_Kd texture (the "
                       "texture is the colour, as Blender means it; option mtl_kd=1 multiplies them)\n",
                       path.c_str(), config::quoted(mat->GetName().C_Str()).c_str(), factor.x, factor.y, factor.z);
          factor = glm::vec3(1.0f);
        }
        m.textures.back().factor = factor;
        t = static_cast<int>(m.textures.size()) - 1;
      }
      texture = t;
    }
    for (unsigned v = 0; v < a.mNumVertices; ++v) {
      const aiVector3D& p = a.mVertices[v];
      m.positions.emplace_back(p.x, p.y, p.z);
      if (a.HasVertexColors(0)) {
        const aiColor4D& c = a.mColors[0][v];
        m.colors.push_back(format == Format::gltf ? glm::vec3(c.r, c.g, c.b)
                                                  : glm::vec3(srgb_decode(c.r), srgb_decode(c.g), srgb_decode(c.b)));
      } else {
        m.colors.push_back(own_color ? factor : glm::vec3(0.5f));
      }
      field.push_back(!a.HasVertexColors(0) && texture < 0 && !own_color);
      m.uvs.push_back(a.HasTextureCoords(0) ? glm::vec2(a.mTextureCoords[0][v].x, a.mTextureCoords[0][v].y)
                                            : glm::vec2(0.0f));
    }
    for (unsigned f = 0; f < a.mNumFaces; ++f) {
      const aiFace& face = a.mFaces[f];
      if (face.mNumIndices < 3)
        throw SceneError(fmt::format("{}: face {}{}: {} {}; expected at least 3 (a polygon; is the file truncated?)",
                                     path, f, scene.mNumMeshes > 1 ? fmt::format(" of mesh {}", mi) : "",
                                     face.mNumIndices, face.mNumIndices == 1 ? "vertex" : "vertices"));
      const std::size_t before = m.triangles.size();
      add_polygon_part(m, face.mIndices, 0, face.mNumIndices - 1, base);
      m.materials.insert(m.materials.end(), m.triangles.size() - before,
                         texture >= 0 ? Material::textured : Material::vertex_color);
      m.texture_of.insert(m.texture_of.end(), m.triangles.size() - before, texture);
    }
  }
  if (m.textures.empty()) m.uvs.clear(), m.texture_of.clear();
  return m;
}

}  // namespace

bool is_mesh_file(const std::string& path) { return mesh_format(path).has_value(); }

bool is_rgbd_frame(const std::string& path) {
  const auto e = extension(path);
  return e == ".yaml" || e == ".yml" || e == ".json";
}

Mesh read_mesh(const std::string& path, std::optional<bool> y_up, bool mtl_kd_multiplies) {
  const auto format = mesh_format(path);
  if (!format) throw SceneError(fmt::format("{}: not a mesh file; expected .obj, .ply, .gltf or .glb", path));
  require_regular_file(path);
  Assimp::Importer importer;
  auto* files = new RegularFiles;
  importer.SetIOHandler(files);  // the importer owns it
  const auto unreadable = [&] {
    return SceneError(fmt::format("{}: cannot read the mesh: {}; expected an OBJ, PLY, glTF 2.0 or GLB file with faces",
                                  path, one_line(importer.GetErrorString())));
  };
  if (*format == Format::ply)
    if (const std::string what = ply_header_problem(path); !what.empty())
      throw SceneError(fmt::format("{}: {}", path, what));
  if (*format == Format::gltf)
    if (const std::string what = glb_problem(path); !what.empty()) throw SceneError(fmt::format("{}: {}", path, what));
  const aiScene* scene = importer.ReadFile(path, 0);
  // A file the model names (an MTL, a glTF buffer) that is not there: refused, not left out.
  if (const std::string what = files->missing(); !what.empty()) throw SceneError(fmt::format("{}: {}", path, what));
  if (!scene) throw unreadable();
  // Every index checked before Assimp's post-processing, which trusts them (joining vertices with
  // a PLY face's index past the vertices crashed: corpus/fuzz/mesh/float_index_past_long), and
  // here rather than by aiProcess_ValidateDataStructure, which refuses a polygon of more than
  // 32767 vertices and an OBJ's two-vertex face for its own primitive flags.
  check_indices(*scene, path);
  // Vertices shared again (OBJ's are one a face corner) and node transforms applied (glTF's).
  // Polygons are split here (add_polygon_part), not by aiProcess_Triangulate.
  scene = importer.ApplyPostProcessing(aiProcess_JoinIdenticalVertices | aiProcess_PreTransformVertices);
  if (!scene) throw unreadable();
  std::vector<bool> field;
  Mesh m = convert(*scene, path, *format, mtl_kd_multiplies, field);
  if (m.triangles.empty()) throw SceneError(fmt::format("{}: no faces; expected a triangle or polygon mesh", path));
  // The ray caster works in single precision: a unit cube scaled by 1e12 keeps its 81 selected
  // tiles, by 1e13 it kept 38, by 1e18 Embree aborted on an invalid ray (a double read into a
  // float is +inf past 3.4e38).
  constexpr float kLargestCoordinate = 1e12f;
  for (const glm::vec3& p : m.positions) {
    if (!(std::max({std::fabs(p.x), std::fabs(p.y), std::fabs(p.z)}) <= kLargestCoordinate))
      throw SceneError(
          fmt::format("{}: vertex ({}, {}, {}): not finite or too large; expected coordinates within +-{:g}", path, p.x,
                      p.y, p.z, kLargestCoordinate));
  }
  const auto has_area = [&](const glm::uvec3& t) {
    const glm::dvec3 a(m.positions[t.x]), b(m.positions[t.y]), c(m.positions[t.z]);
    return glm::length(glm::cross(b - a, c - a)) > 0;
  };
  if (std::none_of(m.triangles.begin(), m.triangles.end(), has_area))
    throw SceneError(
        fmt::format("{}: all {} triangles have zero area (their vertices coincide or are collinear); "
                    "expected a surface",
                    path, m.triangles.size()));
  if (std::find(field.begin(), field.end(), true) != field.end()) color_field(m, field);  // of finite positions
  // glTF's world is +y up (its specification); a scan's often is too (`y_up`).
  if (y_up.value_or(*format == Format::gltf))
    for (auto& p : m.positions) p = glm::vec3(p.x, -p.z, p.y);  // +y up becomes +z up, right-handed
  return m;
}

MeshLayout mesh_layout(const std::map<std::string, double>& options, double scale, const std::string& origin) {
  MeshLayout l;
  l.scale = scale;
  for (const auto& [k, v] : options) {
    if (k == "images" && v >= 1 && v <= 64 && v == std::floor(v))
      l.images = static_cast<int>(v);
    else if (k == "distance" && v > 1 && v <= 1e6)
      l.distance = v;
    else if (k == "elevation" && std::abs(v) < 90)
      l.elevation = v;
    else if (k == "top" && (v == 0 || v == 1))
      l.top = v != 0;
    else if (k == "inside" && (v == 0 || v == 1))
      l.kind = v != 0 ? MeshLayout::Kind::inside : MeshLayout::Kind::ring;
    else if (k == "spacing" && v > 0 && v <= 1e12)
      l.spacing = v;
    else if (k == "size" && v >= 1 && v <= 65536 && v == std::floor(v))
      l.size = static_cast<int>(v);
    else if (k == "y_up" && (v == 0 || v == 1))
      l.y_up = v != 0;
    else if (k == "mtl_kd" && (v == 0 || v == 1))
      l.mtl_kd_multiplies = v != 0;
    else
      throw SceneError(
          fmt::format("{}: option {}={}: unknown or out of range; expected images (1 to 64), distance "
                      "(> 1 radii), elevation (deg), top (0 or 1), inside (0 or 1), spacing (> 0), size "
                      "(pixels), y_up (0 or 1), mtl_kd (0 or 1)",
                      origin, k, v));
  }
  return l;
}

namespace {

// The mesh's axis-aligned bounds, their centre and the bounding sphere's radius.
struct MeshBounds {
  glm::dvec3 lo{std::numeric_limits<double>::max()}, hi{-std::numeric_limits<double>::max()}, c;
  double r = 0;
};

MeshBounds mesh_bounds(const Mesh& mesh) {
  MeshBounds b;
  for (const auto& p : mesh.positions) b.lo = glm::min(b.lo, glm::dvec3(p)), b.hi = glm::max(b.hi, glm::dvec3(p));
  b.c = 0.5 * (b.lo + b.hi);
  b.r = std::max(0.5 * glm::length(b.hi - b.lo), 1e-6);
  return b;
}

// The side of a square image of `fov` degrees sampled at the output's rate (times scale), whole
// 16-pixel tiles.
int image_side(const MeshLayout& l, const SceneDesc& d, double fov) {
  const double f_out = d.width / (2 * std::tan(glm::radians(d.fov_deg) / 2));
  return l.size > 0
             ? l.size
             : std::max(16,
                        16 * static_cast<int>(std::lround(l.scale * f_out * 2 * std::tan(glm::radians(fov) / 2) / 16)));
}

// Panoramas on a grid inside the bounds (the town's layout): n a side along each axis, at the
// centres of n equal parts.
struct PanoramaGrid {
  glm::dvec3 lo, hi, ext;
  int n[3];
  std::vector<glm::ivec3> place;  // each image's panorama's place on the grid

  PanoramaGrid(const MeshBounds& b, const MeshLayout& l)
      : lo(b.lo), hi(b.hi), ext(glm::max(b.hi - b.lo, glm::dvec3(1e-6))) {
    const double pitch = l.spacing > 0 ? l.spacing : std::max(ext.x, ext.y) / 3;
    for (int a = 0; a < 3; ++a) n[a] = static_cast<int>(std::clamp(std::lround(ext[a] / pitch), 1L, 16L));
  }
  double at(int a, int i) const { return lo[a] + (i + 0.5) * ext[a] / n[a]; }
  int segments(int a) const { return std::max(1, n[a] - 1); }

  void add_panoramas(SceneDesc& d, int face) {
    for (int k = 0; k < n[2]; ++k)
      for (int j = 0; j < n[1]; ++j)
        for (int i = 0; i < n[0]; ++i) {
          d.add_panorama(fmt::format("p{}_{}_{}", i, j, k), {at(0, i), at(1, j), at(2, k)}, face);
          place.resize(d.images.size(), glm::ivec3(i, j, k));
        }
  }

  // A cell between each 2 x 2 x 2 of them (fewer on an axis of one), the outer cells reaching the bounds.
  void add_cells(SceneDesc& d) const {
    for (int ck = 0; ck < segments(2); ++ck)
      for (int cj = 0; cj < segments(1); ++cj)
        for (int ci = 0; ci < segments(0); ++ci) {
          const int s[3] = {ci, cj, ck};
          Cell cell;
          cell.name = fmt::format("c{}_{}_{}", ci, cj, ck);
          for (int a = 0; a < 3; ++a) {
            cell.lo[a] = s[a] == 0 ? lo[a] : at(a, s[a]);
            cell.hi[a] = s[a] == segments(a) - 1 ? hi[a] : at(a, s[a] + 1);
          }
          for (std::size_t im = 0; im < d.images.size(); ++im) {
            bool corner = true;
            for (int a = 0; a < 3; ++a)
              corner = corner && (place[im][a] == s[a] || (n[a] > 1 && place[im][a] == s[a] + 1));
            if (corner) cell.images.push_back(im);
          }
          d.cells.push_back(cell);
        }
  }

  // A walk along the longer horizontal side at the first level, looking ahead; a turn at the centre.
  void add_paths(SceneDesc& d, const glm::dvec3& c) const {
    const int along = ext.x >= ext.y ? 0 : 1;
    glm::dvec3 a(c.x, c.y, at(2, 0)), b = a;
    a[along] = lo[along] + 0.1 * ext[along];
    b[along] = hi[along] - 0.1 * ext[along];
    const glm::dvec3 ahead = glm::normalize(b - a);
    CameraPath typ;
    typ.name = "typ";
    typ.keyframes = {Keyframe::look(0, a, a + ahead), Keyframe::look(4, b, b + ahead)};
    d.paths.push_back(typ);
    CameraPath rot;
    rot.name = "rot";
    rot.kind = CameraPath::Kind::rotation;
    rot.eye = {c.x, c.y, at(2, 0)};
    d.paths.push_back(rot);
  }
};

// Images on a ring about the object (and one from the top), one cell holding them all, and paths
// about it.
void add_ring_layout(SceneDesc& d, const MeshBounds& bounds, const MeshLayout& l) {
  const glm::dvec3 c = bounds.c;
  const double dist = std::max(l.distance, 1.05) * bounds.r;
  // The bounding sphere fills the view with a margin, and the view is wider than the output's by
  // the angle between neighbours on the ring: a frame of the path between two of them sees nothing,
  // object or background, that neither does.
  const double fit = glm::degrees(2.2 * std::asin(bounds.r / dist));
  const double fov = std::min(150.0, std::max(fit, d.fov_deg + 360.0 / l.images));
  const int size = image_side(l, d, fov);
  const double e = glm::radians(l.elevation);
  for (int k = 0; k < l.images; ++k) {
    const double a = 2 * M_PI * k / l.images;
    d.add_image(fmt::format("view{}", k),
                ibrw::Camera::look_at(
                    size, size, fov,
                    c + dist * glm::dvec3(std::cos(a) * std::cos(e), std::sin(a) * std::cos(e), std::sin(e)), c));
  }
  if (l.top) d.add_image("top", ibrw::Camera::look_at(size, size, fov, c + glm::dvec3(0, 0, dist), c, {1, 0, 0}));
  Cell cell{"all", c - glm::dvec3(1.3 * dist), c + glm::dvec3(1.3 * dist), {}};
  for (std::size_t i = 0; i < d.images.size(); ++i) cell.images.push_back(i);
  d.cells.push_back(cell);
  CameraPath typ;
  typ.name = "typ";
  for (int k = 0; k <= 8; ++k) {
    const double a = 2 * M_PI * k / 8 + M_PI / 8;
    typ.keyframes.push_back(Keyframe::look(
        1.5 * k,
        c + 1.15 * dist * glm::dvec3(std::cos(a) * std::cos(e / 2), std::sin(a) * std::cos(e / 2), std::sin(e / 2)),
        c));
  }
  d.paths.push_back(typ);
  CameraPath rot;
  rot.name = "rot";
  rot.kind = CameraPath::Kind::rotation;
  rot.eye = c + glm::dvec3(1.15 * dist, 0, 0);
  rot.yaw_deg = 180;  // starts facing the object
  d.paths.push_back(rot);
}

}  // namespace

SceneDesc mesh_scene_layout(const Mesh& mesh, const std::string& name, const MeshLayout& l, int width, int height,
                            double fov_deg) {
  const MeshBounds bounds = mesh_bounds(mesh);
  SceneDesc d;
  d.name = name;
  d.origin = "mesh " + name;
  d.width = width, d.height = height, d.fov_deg = fov_deg;
  if (l.kind == MeshLayout::Kind::inside) {
    PanoramaGrid grid(bounds, l);
    grid.add_panoramas(d, image_side(l, d, 90));  // a cube face is 2 f pixels
    grid.add_cells(d);
    grid.add_paths(d, bounds.c);
    return d;
  }
  add_ring_layout(d, bounds, l);
  return d;
}

// ---- RGB-D -------------------------------------------------------------------------------------

namespace {

// An image a frame description names, looked at before stb opens it: a FIFO would block the open.
void require_image_file(const std::string& description, const char* key, const std::string& image) {
  if (const std::string what = config::regular_file_problem(image); !what.empty())
    throw SceneError(fmt::format("{}: {}: {}: {}", description, key, image, what));
}

// Depth, or a rectified stereo pair's disparity with the baseline that turns it into depth.
void read_depth_or_disparity(const YamlReader& r, const YAML::Node& root, RgbdFrame& f) {
  if (root["depth"] && root["disparity"])
    r.fail(root["disparity"], "disparity", "given with depth; expected one of depth or disparity (with baseline)");
  if (root["disparity"]) {
    f.disparity = r.path(root["disparity"], "disparity");
    f.baseline = r.positive(r.required(root, "", "baseline"), "baseline");
    if (root["disparity_scale"]) f.disparity_scale = r.positive(root["disparity_scale"], "disparity_scale");
    if (root["disparity_offset"]) f.disparity_offset = r.number(root["disparity_offset"], "disparity_offset");
    if (root["depth_scale"])
      r.fail(root["depth_scale"], "depth_scale", "given with disparity; expected disparity_scale");
  } else {
    f.depth = r.path(r.required(root, "", "depth"), "depth");
    if (root["depth_scale"]) f.depth_scale = r.positive(root["depth_scale"], "depth_scale");
    for (const char* key : {"disparity_scale", "disparity_offset", "baseline"})
      if (root[key]) r.fail(root[key], key, "given without disparity; expected it only with a disparity image");
  }
}

// The intrinsics as written: a map, the 3x3 matrix K by rows, or [fx, fy, cx, cy]; in the file's convention.
ibrw::Intrinsics read_intrinsics(const YamlReader& r, const YAML::Node& k) {
  if (k.IsMap()) {
    r.expect_map(k, "intrinsics", {"fx", "fy", "cx", "cy"});
    return {r.positive(r.required(k, "intrinsics", "fx"), "intrinsics.fx"),
            r.positive(r.required(k, "intrinsics", "fy"), "intrinsics.fy"),
            r.number(r.required(k, "intrinsics", "cx"), "intrinsics.cx"),
            r.number(r.required(k, "intrinsics", "cy"), "intrinsics.cy")};
  }
  if (k.IsSequence() && k.size() == 3) {  // the 3x3 matrix K, by rows
    std::vector<double> m;
    for (std::size_t i = 0; i < 3; ++i)
      for (double v : r.numbers(k[i], fmt::format("intrinsics[{}]", i), 3)) m.push_back(v);
    if (!(m[0] > 0) || !(m[4] > 0) || m[1] != 0 || m[3] != 0 || m[6] != 0 || m[7] != 0 || m[8] != 1)
      r.fail(k, "intrinsics", "expected K = [[fx, 0, cx], [0, fy, cy], [0, 0, 1]]");
    return {m[0], m[4], m[2], m[5]};
  }
  const auto v = r.numbers(k, "intrinsics", 4);
  if (!(v[0] > 0) || !(v[1] > 0)) r.fail(k, "intrinsics", "expected positive focal lengths [fx, fy, cx, cy]");
  return {v[0], v[1], v[2], v[3]};
}

// OpenCV (TUM, Open3D, Kinect SDKs) puts pixel centres at integers, we at i + 1/2: its principal
// point is half a pixel short of ours (cx = 319.5 is the centre of a 640-wide image).
void apply_convention(const YamlReader& r, const YAML::Node& root, ibrw::Intrinsics& k) {
  const std::string convention = root["convention"] ? r.text(root["convention"], "convention") : "opencv";
  if (convention == "opencv") {
    k.cx += 0.5;
    k.cy += 0.5;
  } else if (convention != "pixel_corner") {
    r.fail(root["convention"], "convention",
           fmt::format("{} is not a camera convention; expected opencv (pixel centres at integers) or pixel_corner "
                       "(centres at i + 0.5)",
                       config::quoted(convention)));
  }
}

// Camera to world, 4x4 by rows (16 numbers or 4 rows); the camera is x right, y down, z forward.
void read_pose(const YamlReader& r, const YAML::Node& p, RgbdFrame& f) {
  std::vector<double> m;
  if (p.IsSequence() && p.size() == 4) {
    for (std::size_t i = 0; i < 4; ++i)
      for (double v : r.numbers(p[i], fmt::format("pose[{}]", i), 4)) m.push_back(v);
  } else {
    m = r.numbers(p, "pose", 16);
  }
  const glm::dmat3 cam_to_world = matrix_by_rows(m, 4);
  std::string why = rotation_defect(cam_to_world, 1e-4);
  if (m[12] != 0 || m[13] != 0 || m[14] != 0 || m[15] != 1) why = "last row not 0 0 0 1";
  if (!why.empty())
    r.fail(p, "pose",
           fmt::format("not a rigid camera-to-world transform ({}); expected [R t; 0 0 0 1] with R a rotation", why));
  f.rotation = glm::transpose(cam_to_world);
  f.center = {m[3], m[7], m[11]};
}

RgbdFrame read_rgbd_description(const std::string& path) {
  YamlReader r(path, fs::path(path).parent_path().string());
  const YAML::Node root = load_yaml_file(path, "RGB-D frame description");
  r.expect_map(root, "",
               {"color", "depth", "depth_scale", "disparity", "disparity_scale", "disparity_offset", "baseline",
                "convention", "intrinsics", "pose"});
  RgbdFrame f;
  f.color = r.path(r.required(root, "", "color"), "color");
  read_depth_or_disparity(r, root, f);
  f.k = read_intrinsics(r, r.required(root, "", "intrinsics"));
  apply_convention(r, root, f.k);
  if (const YAML::Node p = root["pose"]) read_pose(r, p, f);
  int n = 0;
  const char* key = f.disparity.empty() ? "depth" : "disparity";
  const std::string& file = f.disparity.empty() ? f.depth : f.disparity;
  require_image_file(path, key, file);
  if (!stbi_info(file.c_str(), &f.width, &f.height, &n))
    throw SceneError(fmt::format("{}: {}: {}: cannot read image: {}", path, key, file, stbi_failure_reason()));
  return f;
}

}  // namespace

ibrw::Camera read_rgbd_camera(const std::string& path) {
  const RgbdFrame f = read_rgbd_description(path);
  return ibrw::Camera(f.width, f.height, f.k, f.rotation, f.center);
}

ibrw::DepthImage read_rgbd_frame(const std::string& path) {
  return read_rgbd_images(read_rgbd_description(path), path);
}

namespace {

// A single-channel image of whole numbers (depth or disparity), 16-bit, or also 8-bit when
// `eight_bit_too`; throws SceneError naming the description, the key and the file.
std::vector<std::uint16_t> read_levels(const std::string& path, const char* key, const std::string& file,
                                       bool eight_bit_too, const char* expected, int& w, int& h) {
  require_image_file(path, key, file);
  const bool sixteen = stbi_is_16_bit(file.c_str()) != 0;
  if (!sixteen && !eight_bit_too)
    throw SceneError(fmt::format("{}: {}: {}: not a 16-bit image; expected {}", path, key, file, expected));
  int n = 0;
  // stbi_load_16 would widen 8-bit levels to 16 bits (v x 257): an 8-bit image is read as it is.
  void* px = sixteen ? static_cast<void*>(stbi_load_16(file.c_str(), &w, &h, &n, 1))
                     : static_cast<void*>(stbi_load(file.c_str(), &w, &h, &n, 1));
  const std::unique_ptr<void, void (*)(void*)> held(px, stbi_image_free);
  if (!px) throw SceneError(fmt::format("{}: {}: {}: cannot read: {}", path, key, file, stbi_failure_reason()));
  std::vector<std::uint16_t> levels(static_cast<std::size_t>(w) * h);
  for (std::size_t p = 0; p < levels.size(); ++p)
    levels[p] = sixteen ? static_cast<const stbi_us*>(px)[p] : static_cast<const stbi_uc*>(px)[p];
  return levels;
}

}  // namespace

ibrw::DepthImage read_rgbd_images(const RgbdFrame& f, const std::string& path) {
  int dw = 0, dh = 0, cw = 0, ch = 0, cn = 0;
  const bool stereo = !f.disparity.empty();
  const std::vector<std::uint16_t> levels =
      stereo ? read_levels(path, "disparity", f.disparity, true, "an 8- or 16-bit PNG of disparity x disparity_scale",
                           dw, dh)
             : read_levels(path, "depth", f.depth, false, "a 16-bit PNG of depth x depth_scale", dw, dh);
  require_image_file(path, "color", f.color);
  const std::unique_ptr<stbi_uc, void (*)(void*)> color(stbi_load(f.color.c_str(), &cw, &ch, &cn, 3), stbi_image_free);
  if (!color) throw SceneError(fmt::format("{}: color: {}: cannot read: {}", path, f.color, stbi_failure_reason()));
  if (cw != dw || ch != dh)
    throw SceneError(fmt::format("{}: color is {}x{} but {} is {}x{}; expected the same size (registered frames)", path,
                                 cw, ch, stereo ? "disparity" : "depth", dw, dh));
  ibrw::DepthImage img;
  img.camera = ibrw::Camera(dw, dh, f.k, f.rotation, f.center);
  img.color = ibrw::Image(dw, dh);
  img.depth.resize(static_cast<std::size_t>(dw) * dh);
  for (std::size_t p = 0; p < img.depth.size(); ++p) {
    for (int c = 0; c < 3; ++c) img.color.rgb[p][c] = srgb_decode(color.get()[3 * p + c] / 255.0f);
    const std::uint16_t z = levels[p];
    // 0: not measured (a sensor's shadow, glass, out of range; a stereo pair's occlusion), a hole;
    // +inf (sky) would keep its colour at infinity, where it stays put as the camera moves.
    if (z == 0) {
      img.depth[p] = std::numeric_limits<float>::quiet_NaN();
    } else if (!stereo) {
      img.depth[p] = static_cast<float>(z / f.depth_scale);
    } else {
      // A rectified pair's: the point is fx baseline / (its disparity in pixels) in front.
      const double d = z / f.disparity_scale + f.disparity_offset;
      if (!(d > 0))
        throw SceneError(
            fmt::format("{}: disparity: {}: pixel ({}, {}): disparity {} + disparity_offset {} is not "
                        "positive; expected a point in front of the camera",
                        path, f.disparity, p % static_cast<std::size_t>(dw), p / static_cast<std::size_t>(dw),
                        z / f.disparity_scale, f.disparity_offset));
      img.depth[p] = static_cast<float>(f.k.fx * f.baseline / d);
    }
  }
  round_to_half(img.color);
  check_depths_reach_hither(path, img.depth);
  return img;
}

ibrw::Image read_photo(const std::string& path) {
  if (extension(path) == ".exr") return read_color_image(path);
  require_regular_file(path);
  int w = 0, h = 0, n = 0;
  const std::unique_ptr<stbi_uc, void (*)(void*)> px(stbi_load(path.c_str(), &w, &h, &n, 3), stbi_image_free);
  if (!px)
    throw SceneError(
        fmt::format("{}: cannot read: {}; expected a PNG, JPEG or EXR image", path, stbi_failure_reason()));
  ibrw::Image img(w, h);
  for (std::size_t p = 0; p < img.rgb.size(); ++p)
    for (int c = 0; c < 3; ++c) img.rgb[p][c] = srgb_decode(px.get()[3 * p + c] / 255.0f);
  return img;
}

}  // namespace we::scenes
