// A user's own data: meshes (PLY, OBJ) become scenes with reference images placed around the
// object; RGB-D frames (colour PNG/JPEG, 16-bit depth PNG, intrinsics and pose in YAML or JSON)
// become reference images directly. Formats: scenes/README.md.
#pragma once

#include <string>

#include "model/ibrw/image.hpp"
#include "scenes/mesh.hpp"
#include "scenes/scene_file.hpp"

namespace we::scenes {

// Reads a triangle mesh: PLY (ASCII or binary, either byte order) or OBJ, by extension. Polygons
// are split into n - 2 triangles in linear time (fans for quads; a long polygon halved recursively,
// so that its triangles are not slivers across it). A file that is not a regular file, a vertex
// not finite or past 1e12 (where the ray caster's single precision gives out), or a mesh whose
// triangles all have zero area is refused. Vertex colours are kept where present (PLY
// red/green/blue, OBJ "v x y z r g b"); a mesh without them gets a procedural colour field, so that
// its surfaces are textured.
// `y_up`: the file's world has +y up (common for scans); it is turned to our +z up.
// Throws SceneError naming the file (and line, for OBJ).
Mesh read_mesh(const std::string& path, bool y_up = false);

struct MeshLayout {
  int images = 8;          // reference images on a ring around the object
  double distance = 2.5;   // ring radius, in bounding-sphere radii
  double elevation = 20;   // degrees above the object's centre
  bool top = true;         // one more image from straight above
  int size = 0;            // image side in pixels; 0: the output's rate (reference_size at scale)
  double scale = 1;
};

// The layout of a scene around `mesh`: images around it (and above), one cell holding them all,
// a `typ` orbit and a `rot` turn. The scene's name is `name`.
SceneDesc mesh_scene_layout(const Mesh& mesh, const std::string& name, const MeshLayout& layout);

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
