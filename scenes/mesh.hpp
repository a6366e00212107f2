// Triangle meshes the generators build and the importers read: positions, a material a triangle,
// optional vertex colours; and the shape builders the generators share.
#pragma once

#include <cstdint>
#include <vector>

#include <glm/glm.hpp>

namespace we::scenes {

// Procedural surfaces (texture.cpp). Colours are view-independent (diffuse), as IBRW assumes.
enum class Material : std::uint8_t {
  vertex_color,  // the mesh's interpolated vertex colours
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

struct Mesh {
  std::vector<glm::vec3> positions;
  std::vector<glm::uvec3> triangles;
  std::vector<Material> materials;  // one a triangle
  std::vector<glm::vec3> colors;    // one a vertex, or empty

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
