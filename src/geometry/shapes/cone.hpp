#pragma once
#include "geometry/shape_spec.hpp"

namespace crossray {

// Lateral surface x^2 + y^2 = (r/h)^2 (h - z)^2, 0 <= z <= h (Exercise 6.7): base of radius
// r centred at the origin in the xy-plane, apex at (0,0,h). The base cap is the disk
// z = 0, normal -z, present when `capped`. The normal is the gradient of
// x^2 + y^2 - (r/h)^2 (h - z)^2 (§6.3); at the apex, where it vanishes, it is +z.
// part: 0 lateral, 1 base cap.
// uv: lateral (azimuth / 2pi from +x, z / h); cap (azimuth / 2pi, distance from the axis / r).
// dpdu: the unit tangent of increasing azimuth ((0,1,0) on the axis).
class Cone final : public Shape {
 public:
  // Throws InputError unless radius and height are finite and > 0.
  Cone(double radius, double height, bool capped = true);

  // `shape: cone` in a scene file: its parameters and defaults, and test examples.
  static const ShapeSpec& spec();
  std::string_view typeName() const override { return spec().name; }
  bool intersect(const Ray& ray, double tMin, double tMax, ShapeHit& hit) const override;
  // Stops at the first part hit in (tMin, tMax), nearest or not.
  bool occluded(const Ray& ray, double tMin, double tMax) const override;
  Bounds3 bounds() const override;
  bool isClosed() const override { return capped_; }
  // Lateral: 4n segments around, n along the height; the cap: 4n around, n rings.
  TriangleMesh tessellate(int level) const override;

  double radius() const { return radius_; }
  double height() const { return height_; }
  bool capped() const { return capped_; }

  static constexpr int kLateral = 0;
  static constexpr int kBaseCap = 1;

 protected:
  SurfaceGeometry surfaceAt(const Ray& ray, const ShapeHit& hit,
                            SurfaceDetail detail) const override;

 private:
  // The part hit (or -1) and its t: the nearest, or with kAnyHit the first one found.
  template <bool kAnyHit>
  int firstHit(const Ray& ray, double tMin, double tMax, double& tHit) const;

  double radius_;
  double height_;
  bool capped_;
  double slope_;        // k = r / h, the radius lost per unit of height
  double normalScale_;  // 1 / sqrt(1 + k^2): normalizes <cos, sin, k>
};

}  // namespace crossray
