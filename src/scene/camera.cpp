#include "scene/camera.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <utility>

#include "math/errors.hpp"

namespace crossray {

namespace {
bool finite(const Vec3& v) {
  return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z);
}

// Every primary ray's origin and direction stay below this in each coordinate: under the
// +-1.844e18 Embree accepts in a float ray (beyond it Embree asserts), with room for the
// secondary rays' offsets.
constexpr double kLargestRayCoordinate = 1e18;
// A narrower field of view (a focal length beyond 10^5 image widths) is refused: directions
// grow as 1 / tan(fov / 2), and neighbouring pixels' rays stop being distinct in float.
constexpr double kSmallestFovDegrees = 1e-3;

bool withinRayRange(const Vec3& v) {
  return std::abs(v.x) < kLargestRayCoordinate && std::abs(v.y) < kLargestRayCoordinate &&
         std::abs(v.z) < kLargestRayCoordinate;
}

std::string shown(const Vec3& v) {
  char text[96];
  std::snprintf(text, sizeof text, "(%g, %g, %g)", v.x, v.y, v.z);
  return text;
}
}  // namespace

Camera::Camera(const CameraDesc& desc, int width, int height)
    : desc_(desc), width_(width), height_(height) {
  if (width <= 0 || height <= 0) {
    throw InputError("camera: image size must be positive, got " + std::to_string(width) + "x" +
                     std::to_string(height));
  }
  if (!finite(desc.eye) || !finite(desc.lookAt) || !finite(desc.up)) {
    throw InputError("camera: eye, look_at and up must be finite");
  }
  for (const auto& [name, point] :
       {std::pair{"eye", desc.eye}, std::pair{"look_at", desc.lookAt}}) {
    if (!withinRayRange(point)) {
      throw InputError(std::string("camera: ") + name + " " + shown(point) +
                       " is beyond the largest coordinate a ray can start from, 1e18");
    }
  }
  const Vec3 back = desc.eye - desc.lookAt;
  if (!(glm::length(back) > 0.0)) throw InputError("camera: eye and look_at are the same point");
  w_ = glm::normalize(back);
  const Vec3 side = glm::cross(desc.up, w_);
  if (!(glm::length(side) > 1e-9 * glm::length(desc.up))) {
    throw InputError("camera: up is zero or parallel to the view direction");
  }
  u_ = glm::normalize(side);
  v_ = glm::cross(w_, u_);
  a_ = double(height) / double(width);
  if (desc.projection == Projection::Perspective) {
    if (!(desc.horizontalFov > 0.0 && desc.horizontalFov < kPi)) {
      throw InputError("camera: field of view must be in (0, 180) degrees, got " +
                       std::to_string(desc.horizontalFov * 180.0 / kPi));
    }
    const double verticalFov = 2.0 * std::atan(a_ * std::tan(0.5 * desc.horizontalFov));  // (5.28)
    const double narrowest = std::min(desc.horizontalFov, verticalFov) * 180.0 / kPi;
    if (!(narrowest >= kSmallestFovDegrees)) {
      char text[160];
      std::snprintf(text, sizeof text,
                    "camera: the %s field of view is %g degrees, narrower than the smallest "
                    "crossray renders, %g degrees",
                    verticalFov < desc.horizontalFov ? "vertical" : "horizontal", narrowest,
                    kSmallestFovDegrees);
      throw InputError(text);
    }
    e_ = 1.0 / std::tan(0.5 * desc.horizontalFov);  // (5.27)
  } else if (!(desc.orthoHalfWidth > 0.0) || !std::isfinite(desc.orthoHalfWidth)) {
    throw InputError("camera: orthographic width must be positive");
  }
  if (!(desc.nearPlane > 0.0 && desc.farPlane > desc.nearPlane) || !std::isfinite(desc.farPlane)) {
    throw InputError("camera: need 0 < near < far, got near " + std::to_string(desc.nearPlane) +
                     ", far " + std::to_string(desc.farPlane));
  }
  // The corner rays bound every primary ray (origins and directions are affine in x and y).
  for (const double x : {0.0, double(width)}) {
    for (const double y : {0.0, double(height)}) {
      const Ray corner = generateRay(x, y);
      if (!withinRayRange(corner.origin) || !withinRayRange(corner.direction)) {
        throw InputError(
            "camera: the ray through the image corner (" + std::to_string(int(x)) + ", " +
            std::to_string(int(y)) + ") starts at " + shown(corner.origin) + " with direction " +
            shown(corner.direction) +
            ", beyond the largest ray coordinate, 1e18 (orthographic width or eye too large)");
      }
    }
  }
}

std::array<Vec3, 8> Camera::frustumCorners() const {
  std::array<Vec3, 8> corners;
  int k = 0;
  for (const double depth : {desc_.nearPlane, desc_.farPlane}) {
    // Half the rectangle's width at this depth: n/e scaled to the depth, or the ortho width.
    const double half =
        desc_.projection == Projection::Perspective ? depth / e_ : desc_.orthoHalfWidth;
    for (const double y : {-1.0, 1.0}) {
      for (const double x : {-1.0, 1.0}) {
        corners[std::size_t(k++)] = desc_.eye + (x * half) * u_ + (y * a_ * half) * v_ - depth * w_;
      }
    }
  }
  return corners;
}

Mat4 Camera::viewMatrix() const {
  // Rows of the rotation are the camera axes; then translate the eye to the origin.
  Mat4 m(1.0);
  for (int c = 0; c < 3; ++c) {
    m[c][0] = u_[c];
    m[c][1] = v_[c];
    m[c][2] = w_[c];
  }
  m[3] = Vec4(-glm::dot(u_, desc_.eye), -glm::dot(v_, desc_.eye), -glm::dot(w_, desc_.eye), 1.0);
  return m;
}

Mat4 Camera::projectionMatrix() const {
  const double n = desc_.nearPlane, f = desc_.farPlane;
  Mat4 p(0.0);  // column-major: p[col][row]
  if (desc_.projection == Projection::Perspective) {
    // (5.52) with r = -l = n/e and t = -b = a n/e, so 2n/(r-l) = e and 2n/(t-b) = e/a.
    p[0][0] = e_;
    p[1][1] = e_ / a_;
    p[2][2] = -(f + n) / (f - n);
    p[3][2] = -2.0 * n * f / (f - n);
    p[2][3] = -1.0;
  } else {
    // (5.58) with r = -l = h, t = -b = a h.
    const double h = desc_.orthoHalfWidth;
    p[0][0] = 1.0 / h;
    p[1][1] = 1.0 / (a_ * h);
    p[2][2] = -2.0 / (f - n);
    p[3][2] = -(f + n) / (f - n);
    p[3][3] = 1.0;
  }
  return p;
}

}  // namespace crossray
