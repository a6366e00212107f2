// Ray casting a triangle mesh with Embree: reference images and ground truth alike.
#pragma once

#include <cstdint>
#include <functional>
#include <memory>

#include "model/ibrw/image.hpp"
#include "scenes/mesh.hpp"

namespace we::scenes {

struct RenderOptions {
  // Range-finder noise: Gaussian, standard deviation in scene units, added to depth only (the
  // colour stays the surface's), deterministic in `noise_seed` and the pixel.
  double depth_noise = 0;
  std::uint32_t noise_seed = 0;
  int threads = 0;  // 0: all cores
  // Colour from samples x samples stratified rays a pixel (antialiasing, for ground truth); depth
  // always from the ray through the pixel centre, the sample a reference image holds.
  int samples = 1;
};

class RayCaster {
 public:
  explicit RayCaster(Mesh mesh);  // builds the BVH
  ~RayCaster();
  RayCaster(const RayCaster&) = delete;
  RayCaster& operator=(const RayCaster&) = delete;

  // One ray through every pixel centre: colour (rounded to half, as the EXR stores it), view-axis
  // depth (+inf and the sky's colour where nothing is hit) and the camera.
  ibrw::DepthImage render(const ibrw::Camera& camera, const RenderOptions& options = {}) const;

  // The colour of the sky in world direction `d` (a gradient: view-independent, like the surfaces).
  static glm::vec3 sky(const glm::dvec3& d);

  const Mesh& mesh() const { return mesh_; }

 private:
  struct Embree;
  Mesh mesh_;
  std::unique_ptr<Embree> embree_;
};

}  // namespace we::scenes
