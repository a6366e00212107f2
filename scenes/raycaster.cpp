// Embree 3 ray casting: one coherent primary ray a pixel, rows spread over threads.
#include "scenes/raycaster.hpp"

#include <embree3/rtcore.h>
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "model/ibrw/threads.hpp"
#include "scenes/depth_image_io.hpp"
#include "scenes/error.hpp"
#include "scenes/texture.hpp"

namespace we::scenes {

struct RayCaster::Embree {
  RTCDevice device = nullptr;
  RTCScene scene = nullptr;
  ~Embree() {
    if (scene) rtcReleaseScene(scene);
    if (device) rtcReleaseDevice(device);
  }
};

RayCaster::RayCaster(Mesh mesh) : mesh_(std::move(mesh)), embree_(std::make_unique<Embree>()) {
  if (mesh_.materials.size() != mesh_.triangles.size())
    throw SceneError(
        fmt::format("mesh: {} triangles but {} materials", mesh_.triangles.size(), mesh_.materials.size()));
  for (std::size_t t = 0; t < mesh_.triangles.size(); ++t)
    if (mesh_.materials[t] == Material::textured &&
        (mesh_.uvs.size() != mesh_.positions.size() || t >= mesh_.texture_of.size() || mesh_.texture_of[t] < 0 ||
         static_cast<std::size_t>(mesh_.texture_of[t]) >= mesh_.textures.size() ||
         mesh_.textures[static_cast<std::size_t>(mesh_.texture_of[t])].texels.empty()))
      throw SceneError(fmt::format("mesh: triangle {} is textured without texture coordinates or a texture", t));
  embree_->device = rtcNewDevice(nullptr);
  if (!embree_->device) throw SceneError("embree: cannot create a device");
  embree_->scene = rtcNewScene(embree_->device);
  if (!mesh_.triangles.empty()) {
    RTCGeometry g = rtcNewGeometry(embree_->device, RTC_GEOMETRY_TYPE_TRIANGLE);
    auto* v = static_cast<float*>(rtcSetNewGeometryBuffer(g, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3,
                                                          3 * sizeof(float), mesh_.positions.size()));
    for (std::size_t i = 0; i < mesh_.positions.size(); ++i)
      for (int k = 0; k < 3; ++k) v[3 * i + k] = mesh_.positions[i][k];
    auto* t = static_cast<unsigned*>(rtcSetNewGeometryBuffer(g, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3,
                                                             3 * sizeof(unsigned), mesh_.triangles.size()));
    for (std::size_t i = 0; i < mesh_.triangles.size(); ++i)
      for (int k = 0; k < 3; ++k) t[3 * i + k] = mesh_.triangles[i][k];
    rtcCommitGeometry(g);
    rtcAttachGeometry(embree_->scene, g);
    rtcReleaseGeometry(g);
  }
  rtcCommitScene(embree_->scene);
}

RayCaster::~RayCaster() = default;

glm::vec3 RayCaster::sky(const glm::dvec3& d) {
  const float e = static_cast<float>(std::clamp(glm::normalize(d).z, -1.0, 1.0));
  return glm::mix(glm::vec3(0.75f, 0.82f, 0.92f), glm::vec3(0.25f, 0.45f, 0.85f), std::max(e, 0.0f));
}

ibrw::DepthImage RayCaster::render(const ibrw::Camera& cam, const RenderOptions& options) const {
  const int w = cam.width(), h = cam.height();
  ibrw::DepthImage out;
  out.camera = cam;
  out.color = ibrw::Image(w, h);
  out.depth.assign(static_cast<std::size_t>(w) * h, std::numeric_limits<float>::infinity());
  const glm::dvec3 c = cam.center();

  // One ray from the camera through image point (u, v): the hit's colour and view-axis depth (the
  // ray's view-axis component is 1, so the hit distance is the depth).
  auto cast = [&](RTCIntersectContext& ctx, double u, double v, glm::vec3& color) -> float {
    const glm::dvec3 d = cam.ray(u, v);
    RTCRayHit rh{};
    rh.ray.org_x = static_cast<float>(c.x);
    rh.ray.org_y = static_cast<float>(c.y);
    rh.ray.org_z = static_cast<float>(c.z);
    rh.ray.dir_x = static_cast<float>(d.x);
    rh.ray.dir_y = static_cast<float>(d.y);
    rh.ray.dir_z = static_cast<float>(d.z);
    rh.ray.tnear = 0;
    rh.ray.tfar = std::numeric_limits<float>::infinity();
    rh.ray.mask = ~0u;
    rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
    rh.hit.instID[0] = RTC_INVALID_GEOMETRY_ID;
    rtcIntersect1(embree_->scene, &ctx, &rh);
    if (rh.hit.geomID == RTC_INVALID_GEOMETRY_ID) {
      color = sky(d);
      return std::numeric_limits<float>::infinity();
    }
    const glm::vec3 n = glm::normalize(glm::vec3(rh.hit.Ng_x, rh.hit.Ng_y, rh.hit.Ng_z));
    const Material m = mesh_.materials[rh.hit.primID];
    if (m == Material::vertex_color && !mesh_.colors.empty()) {
      const auto& t = mesh_.triangles[rh.hit.primID];
      const float a = rh.hit.u, b = rh.hit.v;
      color = light((1 - a - b) * mesh_.colors[t[0]] + a * mesh_.colors[t[1]] + b * mesh_.colors[t[2]], n);
    } else if (m == Material::textured) {
      // Bilinear in linear light at the hit's interpolated texture coordinates.
      const auto& t = mesh_.triangles[rh.hit.primID];
      const float a = rh.hit.u, b = rh.hit.v;
      const glm::vec2 uv = (1 - a - b) * mesh_.uvs[t[0]] + a * mesh_.uvs[t[1]] + b * mesh_.uvs[t[2]];
      color = light(mesh_.textures[static_cast<std::size_t>(mesh_.texture_of[rh.hit.primID])].sample(uv), n);
    } else {
      color = shade(m, glm::vec3(c) + rh.ray.tfar * glm::vec3(d), n);
    }
    return rh.ray.tfar;
  };

  const int ss = std::max(1, options.samples);
  auto row = [&](int j) {
    RTCIntersectContext ctx;
    rtcInitIntersectContext(&ctx);
    for (int i = 0; i < w; ++i) {
      const std::size_t p = static_cast<std::size_t>(j) * w + i;
      float z = cast(ctx, i + 0.5, j + 0.5, out.color.rgb[p]);
      if (ss > 1) {
        glm::vec3 sum(0.0f), sub;
        for (int b = 0; b < ss; ++b)
          for (int a = 0; a < ss; ++a) {
            cast(ctx, i + (a + 0.5) / ss, j + (b + 0.5) / ss, sub);
            sum += sub;
          }
        out.color.rgb[p] = sum / static_cast<float>(ss * ss);
      }
      if (std::isfinite(z) && options.depth_noise > 0) {
        // Box-Muller from two per-pixel hashes: the same noise every time the image is made.
        const float u1 = std::max(hash01(i, j, 1, options.noise_seed), 1e-7f);
        const float u2 = hash01(i, j, 2, options.noise_seed);
        const float g = std::sqrt(-2.0f * std::log(u1)) * std::cos(2.0f * static_cast<float>(M_PI) * u2);
        z = std::max(0.0f, z + static_cast<float>(options.depth_noise) * g);
      }
      out.depth[p] = z;
    }
  };

  ibrw::for_each_item(options.threads > 0 ? options.threads : ibrw::available_cores(), std::size_t(std::max(h, 0)),
                      [&](std::size_t j) { row(int(j)); });
  round_to_half(out.color);
  return out;
}

}  // namespace we::scenes
