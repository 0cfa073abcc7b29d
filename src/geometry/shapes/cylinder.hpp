#pragma once
#include "geometry/shape_spec.hpp"

namespace crossray {

// Lateral surface x^2 + y^2 = r^2, 0 <= z <= h (6.72 with m = 1): base centred at the origin
// in the xy-plane, axis +z. The book's elliptical cylinder (m = x radius / y radius) is
// this shape under a non-uniform scale of its instance, Transform::scale({1, 1/m, 1}).
// Caps (the book has none, §6.2.4) are the disks z = 0 and z = h, normals -z and +z, present when
// `capped`; an uncapped cylinder is an open tube (normals point away from the axis).
// part: 0 lateral, 1 cap z=0, 2 cap z=h.
// uv: lateral (azimuth / 2pi from +x, z / h); caps (azimuth / 2pi, distance from the axis / r).
// dpdu: the unit tangent of increasing azimuth.
class Cylinder final : public Shape {
 public:
  // Throws InputError unless radius and height are finite and > 0.
  Cylinder(double radius, double height, bool capped = true);

  // `shape: cylinder` in a scene file: its parameters and defaults, and test examples.
  static const ShapeSpec& spec();
  std::string_view typeName() const override { return spec().name; }
  bool intersect(const Ray& ray, double tMin, double tMax, ShapeHit& hit) const override;
  // Stops at the first part hit in (tMin, tMax), nearest or not.
  bool occluded(const Ray& ray, double tMin, double tMax) const override;
  Bounds3 bounds() const override;
  bool isClosed() const override { return capped_; }
  // Lateral: 4n segments around, n along z; each cap: 4n around, n rings.
  TriangleMesh tessellate(int level) const override;

  double radius() const { return radius_; }
  double height() const { return height_; }
  bool capped() const { return capped_; }

  static constexpr int kLateral = 0;
  static constexpr int kBottomCap = 1;
  static constexpr int kTopCap = 2;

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
};

}  // namespace crossray
