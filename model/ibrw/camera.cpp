// Pinhole camera maths: projection, rays, look-at and cube-panorama faces.
#include "model/ibrw/camera.hpp"

#include <cmath>
#include <cstdio>
#include <stdexcept>

namespace we::ibrw {

Camera::Camera(int width, int height, const Intrinsics& k, const glm::dmat3& rotation, const glm::dvec3& center)
    : width_(width), height_(height), k_(k), R_(rotation), C_(center) {
  // glm is column-major: K_[col][row].
  K_ = glm::dmat3(1.0);
  K_[0][0] = k.fx;
  K_[1][1] = k.fy;
  K_[2][0] = k.cx;
  K_[2][1] = k.cy;
  K_inv_ = glm::inverse(K_);
}

std::optional<glm::dmat3> look_at_rotation(const glm::dvec3& forward, const glm::dvec3& up) {
  if (!(glm::length(forward) > 0) || !(glm::length(up) > 0)) return std::nullopt;
  const glm::dvec3 z = glm::normalize(forward);
  const glm::dvec3 across = glm::cross(z, up);
  // Within about 0.0001 degrees of the view axis the roll is set by rounding, not by the up given.
  if (!(glm::length(across) > 1e-6 * glm::length(up))) return std::nullopt;
  const glm::dvec3 x = glm::normalize(across);
  const glm::dvec3 y = glm::cross(z, x);  // image down
  // Rows of R are the camera axes; in glm's column-major storage that is the transpose.
  return glm::transpose(glm::dmat3(x, y, z));
}

std::string look_at_defect(const glm::dvec3& forward, const glm::dvec3& up) {
  if (look_at_rotation(forward, up)) return {};
  if (!(glm::length(forward) > 0)) return "looks at its own centre; expected a target away from the eye";
  if (!(glm::length(up) > 0)) return "up is zero; expected the direction up in the image";
  const glm::dvec3 f = glm::normalize(forward);
  char text[256];
  std::snprintf(text, sizeof text,
                "up (%g, %g, %g) is parallel to the view direction (%.4g, %.4g, %.4g); expected an up vector across it "
                "(an OpenCV camera looking down +z: up 0,-1,0)",
                up.x, up.y, up.z, f.x + 0.0, f.y + 0.0, f.z + 0.0);
  return text;
}

Camera Camera::look_at(int width, int height, double hfov_deg, const glm::dvec3& eye, const glm::dvec3& target,
                       const glm::dvec3& up) {
  const auto r = look_at_rotation(target - eye, up);
  if (!r) throw std::invalid_argument(look_at_defect(target - eye, up));
  const double f = 0.5 * width / std::tan(glm::radians(hfov_deg) * 0.5);
  return Camera(width, height, Intrinsics{f, f, 0.5 * width, 0.5 * height}, *r, eye);
}

double Camera::hfov_deg() const { return glm::degrees(std::atan(k_.cx / k_.fx) + std::atan((width_ - k_.cx) / k_.fx)); }

glm::dvec3 Camera::project(const glm::dvec3& world) const {
  const glm::dvec3 c = to_camera(world);
  const glm::dvec3 h = K_ * c;
  return {h.x / h.z, h.y / h.z, c.z};
}

glm::dvec3 Camera::ray(double u, double v) const {
  const glm::dvec3 c = K_inv_ * glm::dvec3(u, v, 1.0);  // z component is 1
  return glm::transpose(R_) * c;
}

std::string_view cube_face_name(CubeFace f) {
  switch (f) {
    case CubeFace::pos_x:
      return "px";
    case CubeFace::neg_x:
      return "nx";
    case CubeFace::pos_y:
      return "py";
    case CubeFace::neg_y:
      return "ny";
    case CubeFace::pos_z:
      return "pz";
    case CubeFace::neg_z:
      return "nz";
  }
  return "";
}

Camera cube_face_camera(int size, CubeFace face, const glm::dvec3& center) {
  // Side faces keep world +z up in the image; the top and bottom faces take +y as image up.
  glm::dvec3 dir{1, 0, 0}, up{0, 0, 1};
  switch (face) {
    case CubeFace::pos_x:
      dir = {1, 0, 0};
      break;
    case CubeFace::neg_x:
      dir = {-1, 0, 0};
      break;
    case CubeFace::pos_y:
      dir = {0, 1, 0};
      break;
    case CubeFace::neg_y:
      dir = {0, -1, 0};
      break;
    case CubeFace::pos_z:
      dir = {0, 0, 1};
      up = {0, 1, 0};
      break;
    case CubeFace::neg_z:
      dir = {0, 0, -1};
      up = {0, 1, 0};
      break;
  }
  return Camera::look_at(size, size, 90.0, center, center + dir, up);
}

}  // namespace we::ibrw
