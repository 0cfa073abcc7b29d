#pragma once
// The camera both pipelines share (§5.3, §5.5). Camera space: +x right, +y up, looking down
// -z. The ray tracer's primary ray through raster position (x, y) — x to the right, y down
// from the top row, pixel centres at half-integers — and the rasterizer's view/projection
// matrices are derived from the same numbers, so the two images overlay pixel for pixel.
#include <array>

#include "geometry/ray.hpp"
#include "math/types.hpp"
#include "scene/scene.hpp"

namespace crossray {

class Camera {
 public:
  // Throws InputError for eye == lookAt, up parallel to the view direction, a field of
  // view outside (0, 180) degrees, non-positive size, or near/far not 0 < near < far.
  Camera(const CameraDesc& desc, int width, int height);

  // Primary ray through raster position (x, y) in [0, width] x [0, height]; (0, 0) is the
  // top-left corner of the image, the centre of pixel (i, j) is (i + 0.5, j + 0.5).
  // Perspective: direction <x_ndc, a y_ndc, -e> in camera space (from 5.38), not normalized.
  // Inline (below): every camera ray and ray differential calls it.
  Ray generateRay(double x, double y) const;

  // World to camera (the book's M_camera^-1), for the raster path.
  Mat4 viewMatrix() const;
  // glFrustum (5.52) with l,r = -+n/e, b,t = -+a n/e, or glOrtho (5.58) with the same
  // rectangle; maps to GL clip space (§5.5).
  Mat4 projectionMatrix() const;

  // The corners of the view volume in world space: the near rectangle (x = +-n/e, y = +-a n/e
  // at z = -n, or the orthographic one) then the far one (5.52, 5.58), each in the order
  // (-x -y), (+x -y), (-x +y), (+x +y).
  std::array<Vec3, 8> frustumCorners() const;

  double focalLength() const { return e_; }  // e = 1 / tan(alpha/2) (5.27)
  double aspect() const { return a_; }       // a = height / width (5.28)
  const CameraDesc& desc() const { return desc_; }
  Vec3 right() const { return u_; }
  Vec3 upVector() const { return v_; }
  Vec3 back() const { return w_; }  // camera +z in world space

 private:
  CameraDesc desc_;
  int width_, height_;
  double e_ = 1.0, a_ = 1.0;
  Vec3 u_{1, 0, 0}, v_{0, 1, 0}, w_{0, 0, 1};
};

inline Ray Camera::generateRay(double x, double y) const {
  const double xNdc = 2.0 * x / width_ - 1.0;
  const double yNdc = 1.0 - 2.0 * y / height_;  // raster y runs down, NDC y up
  if (desc_.projection == Projection::Perspective) {
    const Vec3 d = xNdc * u_ + (a_ * yNdc) * v_ - e_ * w_;  // <x, a y, -e> (from 5.38)
    return {desc_.eye, d};
  }
  const double h = desc_.orthoHalfWidth;
  const Vec3 origin = desc_.eye + (xNdc * h) * u_ + (a_ * yNdc * h) * v_;
  return {origin, -w_};
}

}  // namespace crossray
