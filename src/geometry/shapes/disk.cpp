#include "geometry/shapes/disk.hpp"

#include <algorithm>
#include <cmath>
#include <memory>

#include "geometry/shape_params.hpp"
#include "geometry/shapes/revolution.hpp"

namespace crossray {

Disk::Disk(double radius) : radius_(requirePositive("disk", "radius", radius)) {}

bool Disk::intersect(const Ray& ray, double tMin, double tMax, ShapeHit& hit) const {
  const Vec3& S = ray.origin;
  const Vec3& V = ray.direction;
  if (V.z == 0.0) return false;  // parallel to the plane: L . V = 0 (as in 6.53)
  const double t = -S.z / V.z;   // (6.53) with L = <0, 0, 1, 0>
  if (!(t > tMin) || !(t < tMax)) return false;
  const double x = S.x + t * V.x;
  const double y = S.y + t * V.y;
  if (!(x * x + y * y <= radius_ * radius_)) return false;
  hit.t = t;
  hit.uv = Vec2(0.0);  // computed by surface()
  hit.part = 0;
  return true;
}

SurfaceGeometry Disk::surfaceAt(const Ray& ray, const ShapeHit& hit, SurfaceDetail detail) const {
  SurfaceGeometry g;
  const Vec3 p = ray.at(hit.t);
  g.point = Vec3(p.x, p.y, 0.0);
  g.normal = Vec3(0.0, 0.0, 1.0);
  if (detail == SurfaceDetail::Shading) return g;
  g.uv = Vec2(azimuthU(p.x, p.y), std::min(std::sqrt(p.x * p.x + p.y * p.y) / radius_, 1.0));
  g.dpdu = azimuthTangent(p.x, p.y);
  g.dpds = azimuthDerivative(p.x, p.y);
  g.dpdt = radialDerivative(p.x, p.y, radius_);
  return g;
}

Bounds3 Disk::bounds() const {
  return {Vec3(-radius_, -radius_, 0.0), Vec3(radius_, radius_, 0.0)};
}

TriangleMesh Disk::tessellate(int level) const {
  TriangleMesh mesh;
  appendDiskGrid(mesh, radius_, 0.0, 1.0, segmentsAround(level), std::max(level, 1));
  return mesh;
}

const ShapeSpec& Disk::spec() {
  static const ShapeSpec spec{
      "disk",
      {{"radius", ParameterKind::PositiveNumber, 1.0}},
      [](const ShapeArguments& a) -> ShapePtr {
        return std::make_shared<Disk>(a.number("radius"));
      },
      {{"Disk", {{"radius", 2.0}}}},
  };
  return spec;
}

}  // namespace crossray
