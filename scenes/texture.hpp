// Procedural surface colours: every surface is textured (so image error means something) and
// lit by a fixed sun, so a surface's colour does not depend on the viewer (diffuse, as IBRW assumes).
#pragma once

#include <cstdint>
#include <glm/glm.hpp>

#include "scenes/mesh.hpp"

namespace we::scenes {

// Linear RGB of material `m` at world point `p` with unit normal `n` (either side).
glm::vec3 shade(Material m, const glm::vec3& p, const glm::vec3& n);

// Diffuse lighting of a base colour (for vertex colours): ambient plus a fixed sun.
glm::vec3 light(const glm::vec3& base, const glm::vec3& n);

// A deterministic hash of integer coordinates to [0, 1).
float hash01(std::int32_t x, std::int32_t y, std::int32_t z, std::uint32_t seed = 0);

// Smooth value noise in [0, 1) at p (one octave, unit period).
float value_noise(const glm::vec3& p, std::uint32_t seed = 0);

}  // namespace we::scenes
