// The built-in scenes: the paper's three (town, helicopter, room) as procedural analogs, and the
// unit scenes of the tests. Each is a mesh to ray cast plus the scene's layout (images, cells, paths).
#pragma once

#include <map>
#include <string>
#include <vector>

#include "scenes/mesh.hpp"
#include "scenes/raycaster.hpp"
#include "scenes/scene_file.hpp"

namespace we::scenes {

struct GeneratedScene {
  SceneDesc desc;
  Mesh mesh;
  RenderOptions render;  // how its reference images are ray cast (range-finder noise)
};

struct GeneratorInfo {
  std::string name;
  std::string description;
  std::map<std::string, double> options;  // option -> default
};

const std::vector<GeneratorInfo>& generator_list();
const GeneratorInfo* find_generator(const std::string& name);

// Builds a scene's mesh and layout (no ray casting: that is Scene's, on first use), for an output
// of width x height pixels and horizontal field of view fov_deg (the reference images sample at its
// rate). Throws SceneError for an unknown generator or option.
GeneratedScene generate(const GeneratorSpec& spec, int width = 720, int height = 486, double fov_deg = 70);

// The side of a cube face that samples at the output's rate (2 f for a w-wide image of horizontal
// field of view fov: 1028 for VGA at 70 degrees), times `scale`, rounded to a multiple of 16 (whole
// tiles; so 1024 at scale 1 for VGA), at least 16.
int reference_size(double scale, int width, double fov_deg);

}  // namespace we::scenes
