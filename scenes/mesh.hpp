// Triangle meshes the generators build and the importers read: positions, a material a triangle,
// optional vertex colours, texture coordinates and base-colour textures; and the shape builders
// the generators share.
#pragma once

#include <cstdint>
#include <glm/glm.hpp>
#include <string>
#include <vector>

namespace we::scenes {

// Procedural surfaces (texture.cpp). Colours are view-independent (diffuse), as IBRW assumes.
enum class Material : std::uint8_t {
  vertex_color,  // the mesh's interpolated vertex colours
  textured,      // the triangle's texture (Mesh::texture_of), sampled at its interpolated uvs
  checker,       // unit test surfaces: a checkerboard with fine noise
  brick,         // facades: brick courses with a window grid
  plaster,       // facades: painted plaster with a window grid
  roof,          // roof tiles
  asphalt,       // streets with lane marks
  pavement,      // sidewalk slabs
  grass,         // ground around the helicopter
  paint,         // the helicopter's camouflage
  metal,         // rotors and skids
  wood,          // floors, tables, shelves
  wallpaper,     // room walls
  books,         // book spines on shelves
  fabric,        // chair seats
};

// A base-colour texture in linear light (decoded from sRGB when read), times `factor`.
struct Texture {
  std::string name;  // the file, or the model's embedded "*0", for messages
  int width = 0, height = 0;
  std::vector<glm::vec3> texels;  // row-major from the top row
  glm::vec3 factor{1.0f};
  // Bilinear in linear light at (u, v), wrapping (repeat); v = 0 is the bottom row (OpenGL's, Assimp's).
  glm::vec3 sample(const glm::vec2& uv) const;
};

struct Mesh {
  std::vector<glm::vec3> positions;
  std::vector<glm::uvec3> triangles;
  std::vector<Material> materials;  // one a triangle
  std::vector<glm::vec3> colors;    // one a vertex, or empty
  std::vector<glm::vec2> uvs;       // one a vertex, or empty
  std::vector<Texture> textures;
  std::vector<std::int32_t> texture_of;  // one a triangle (-1: none), or empty

  std::size_t size() const { return triangles.size(); }
  void append(const Mesh& other);

  // A quad a, b, c, d (counter-clockwise seen from its front) as two triangles.
  void add_quad(const glm::vec3& a, const glm::vec3& b, const glm::vec3& c, const glm::vec3& d, Material m);
  // An axis-aligned box.
  void add_box(const glm::vec3& lo, const glm::vec3& hi, Material m);
  // A box of half sizes `half` rotated by `axes` (columns: its x, y, z) about `center`.
  void add_oriented_box(const glm::vec3& center, const glm::vec3& half, const glm::mat3& axes, Material m);
  // An ellipsoid of radii `radii` (a UV sphere of `segments` x segments/2 quads).
  void add_ellipsoid(const glm::vec3& center, const glm::vec3& radii, int segments, Material m);
  // A closed cylinder from a to b.
  void add_cylinder(const glm::vec3& a, const glm::vec3& b, float radius, int segments, Material m);
};

}  // namespace we::scenes
