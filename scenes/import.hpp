// A user's own data: meshes (OBJ, PLY, glTF 2.0) become scenes with reference images placed around the
// object; RGB-D frames (colour PNG/JPEG, 16-bit depth PNG, intrinsics and pose in YAML or JSON)
// become reference images directly. Formats: scenes/README.md.
#pragma once

#include <map>
#include <optional>
#include <string>

#include "model/ibrw/image.hpp"
#include "scenes/mesh.hpp"
#include "scenes/scene_file.hpp"

namespace we::scenes {

// Reads a triangle mesh through Assimp, by extension: OBJ (with its MTL: colours, map_Kd textures),
// PLY (vertex colours; ASCII or binary) or glTF 2.0 (.gltf, .glb: base-colour factors and textures,
// embedded or beside it; node transforms applied). Polygons are split into n - 2 triangles in
// linear time (fans for quads; a long polygon halved recursively, so that its triangles are not
// slivers across it). A file that is not a regular file, one Assimp cannot read, a face of fewer
// than 3 vertices, a texture that cannot be read, a vertex not finite or past 1e12 (where the ray
// caster's single precision gives out), or a mesh whose triangles all have zero area is refused.
// Colours: vertex colours (sRGB in OBJ and PLY, linear in glTF), else the material's texture
// (decoded from sRGB) times its factor, else the material's own colour; a mesh without any gets a
// procedural colour field, so that its surfaces are textured.
// `y_up`: the file's world has +y up (common for scans); it is turned to our +z up. Unset: glTF's
// (+y up by its specification) is turned, the others are taken as +z up.
// Throws SceneError naming the file.
// `mtl_kd_multiplies`: an OBJ's textured material is its MTL's Kd times its map_Kd texture (the
// MTL specification's product) rather than the texture alone (what Blender, which writes Kd 0.8
// beside a texture, means; a Kd other than white left out is warned of on stderr).
Mesh read_mesh(const std::string& path, std::optional<bool> y_up = std::nullopt, bool mtl_kd_multiplies = false);

// The output camera a mesh's built-in layout plans for: its size and horizontal field of view
// (a run's `output.*`; a calibrated camera's is 2 atan(width / 2 fx)).
struct OutputView {
  int width = 720, height = 486;
  double fov_deg = 70;
};

struct MeshLayout {
  // ring: images on a ring around the object (and one above), for an object seen from outside;
  // inside: cube panoramas on a grid inside its bounds, cells between them, for a level or a room.
  enum class Kind { ring, inside };
  Kind kind = Kind::ring;
  int images = 8;         // ring: reference images around the object
  double distance = 2.5;  // ring: its radius, in bounding-sphere radii
  double elevation = 20;  // ring: degrees above the object's centre
  bool top = true;        // ring: one more image from straight above
  double spacing = 0;     // inside: the panoramas' pitch; 0: a third of the longer horizontal side
  int size = 0;           // image side in pixels; 0: the output's rate (reference_size at scale)
  double scale = 1;
  std::optional<bool> y_up;        // read_mesh's: unset, glTF's +y up is turned to +z
  bool mtl_kd_multiplies = false;  // read_mesh's: an OBJ's Kd times its map_Kd texture (option mtl_kd)
};

// A mesh's options (images, distance, elevation, top, inside, spacing, size, y_up, mtl_kd: scenes/README.md)
// as a layout at `scale`. Throws SceneError naming `origin` for an unknown or out-of-range one.
MeshLayout mesh_layout(const std::map<std::string, double>& options, double scale, const std::string& origin);

// The layout of a scene around (or inside) `mesh` for an output of width x height pixels and
// `fov_deg` horizontally: the ring's images are wider than the output by the ring's angle between
// neighbours, so that its field of view, background included, is covered from the path; one cell
// holding them all (inside: a cell between each 2 x 2 x 2 panoramas), a `typ` path (an orbit; inside:
// a walk along the longer side) and a `rot` turn. The scene's name is `name`.
SceneDesc mesh_scene_layout(const Mesh& mesh, const std::string& name, const MeshLayout& layout, int width = 720,
                            int height = 486, double fov_deg = 70);

// Reads an RGB-D frame description (YAML or JSON) and the images it names. Its intrinsics are
// OpenCV's (pixel centres at integers) unless `convention: pixel_corner` (ours, centres at i + 0.5):
// OpenCV's principal point is moved by half a pixel into ours. Depth 0 (no measurement) becomes
// NaN: no sample (disparity_of). Throws SceneError naming the file (and line, key).
ibrw::DepthImage read_rgbd_frame(const std::string& path);
// The images of a frame described in memory (a sequence's); errors name `origin`.
ibrw::DepthImage read_rgbd_images(const RgbdFrame& frame, const std::string& origin);
// Only its camera (reads the description, not the images).
ibrw::Camera read_rgbd_camera(const std::string& path);

// A photograph of a view, to judge a rendered frame by: PNG or JPEG (sRGB, decoded to linear
// light) or EXR (linear R, G, B). Throws SceneError naming the file.
ibrw::Image read_photo(const std::string& path);

// Whether a file name is an RGB-D frame description (.yaml, .yml, .json) rather than an EXR.
bool is_rgbd_frame(const std::string& path);
bool is_mesh_file(const std::string& path);

}  // namespace we::scenes
