// Pinhole cameras of reference and desired images, and the six faces of a cube panorama.
//
// Conventions (shared by scenes, kernels, host and model):
// - world: right-handed, +z up; lengths in scene units (metres for the generated scenes);
// - camera: x right, y down, z forward (the view axis); a world point X is R (X - C) in camera space;
// - image: continuous (u, v) in [0, width] x [0, height], v down; pixel (i, j) covers
//   [i, i+1) x [j, j+1) and its centre is (i + 0.5, j + 0.5);
// - depth: z in camera space (along the view axis, not along the ray); +inf where there is no
//   surface (sky), so generalized disparity 1/z is 0 there.
#pragma once

#include <array>
#include <glm/glm.hpp>
#include <optional>
#include <string>
#include <string_view>

namespace we::ibrw {

struct Intrinsics {
  double fx = 1, fy = 1;  // focal lengths in pixels
  double cx = 0, cy = 0;  // principal point in image coordinates
};

class Camera {
 public:
  Camera() = default;
  // `rotation` takes world directions to camera directions (its rows are the camera's x, y, z axes).
  Camera(int width, int height, const Intrinsics& k, const glm::dmat3& rotation, const glm::dvec3& center);

  // A camera at `eye` looking at `target`, `up` roughly up in the image, square pixels,
  // horizontal field of view `hfov_deg`, principal point at the image centre. Throws
  // std::invalid_argument (look_at_defect's text) when `up` gives no roll: never a silent one.
  static Camera look_at(int width, int height, double hfov_deg, const glm::dvec3& eye, const glm::dvec3& target,
                        const glm::dvec3& up = {0, 0, 1});

  int width() const { return width_; }
  int height() const { return height_; }
  const Intrinsics& intrinsics() const { return k_; }
  const glm::dmat3& K() const { return K_; }
  const glm::dmat3& K_inverse() const { return K_inv_; }
  const glm::dmat3& rotation() const { return R_; }
  const glm::dvec3& center() const { return C_; }
  // The view axis in world space.
  glm::dvec3 forward() const { return glm::transpose(R_)[2]; }
  double hfov_deg() const;

  glm::dvec3 to_camera(const glm::dvec3& world) const { return R_ * (world - C_); }

  // (u, v, z): image position and view-axis depth. Only meaningful for z > 0 (in front).
  glm::dvec3 project(const glm::dvec3& world) const;

  // World direction through image point (u, v), scaled so its view-axis component is 1: the
  // point at depth z on that ray is center() + z * ray(u, v).
  glm::dvec3 ray(double u, double v) const;

  glm::dvec3 unproject(double u, double v, double z) const { return C_ + z * ray(u, v); }

 private:
  int width_ = 0, height_ = 0;
  Intrinsics k_;
  glm::dmat3 K_{1.0}, K_inv_{1.0}, R_{1.0};
  glm::dvec3 C_{0.0};
};

// The rotation (rows: the camera's x, y, z in world space) of a camera looking along `forward`
// with `up` up in its image; none when `up` is zero or parallel to `forward` (no roll follows).
std::optional<glm::dmat3> look_at_rotation(const glm::dvec3& forward, const glm::dvec3& up);
// Why a look-at camera has no rotation ("up (0, 0, 1) is parallel to the view direction (0, 0,
// 1); expected an up vector across it"), or empty when it has one.
std::string look_at_defect(const glm::dvec3& forward, const glm::dvec3& up);

// The six 90-degree faces of a cube panorama, in a fixed order.
enum class CubeFace { pos_x, neg_x, pos_y, neg_y, pos_z, neg_z };
constexpr std::array<CubeFace, 6> kCubeFaces = {CubeFace::pos_x, CubeFace::neg_x, CubeFace::pos_y,
                                                CubeFace::neg_y, CubeFace::pos_z, CubeFace::neg_z};
std::string_view cube_face_name(CubeFace f);  // "px", "nx", "py", "ny", "pz", "nz"

// A size x size face of a cube panorama centred at `center`, looking along the face's axis.
Camera cube_face_camera(int size, CubeFace face, const glm::dvec3& center);

}  // namespace we::ibrw
