#include "geometry/shapes/cone.hpp"

#include <algorithm>
#include <cmath>
#include <memory>

#include "geometry/shape_params.hpp"
#include "geometry/shapes/revolution.hpp"
#include "geometry/tessellate.hpp"
#include "math/roots.hpp"

namespace crossray {

Cone::Cone(double radius, double height, bool capped)
    : radius_(requirePositive("cone", "radius", radius)),
      height_(requirePositive("cone", "height", height)),
      capped_(capped),
      slope_(radius_ / height_),
      normalScale_(1.0 / std::sqrt(1.0 + slope_ * slope_)) {}

template <bool kAnyHit>
int Cone::firstHit(const Ray& ray, double tMin, double tMax, double& tHit) const {
  const Vec3& S = ray.origin;
  const Vec3& V = ray.direction;
  const double k = slope_;
  const double r = radius_;
  double best = tMax;  // a local: writes through tHit could alias the ray
  int part = -1;
  // Exercise 6.7: the double cone x^2 + y^2 = (r - k z)^2 along the ray.
  const double a = V.x * V.x + V.y * V.y - k * k * V.z * V.z;
  const double b = 2.0 * (S.x * V.x + S.y * V.y + k * V.z * (r - k * S.z));
  const double c = S.x * S.x + S.y * S.y + k * S.z * (2.0 * r - k * S.z) - r * r;
  // a = 0 (ray parallel to a generator) leaves one root; solveQuadratic takes the linear case.
  double roots[2];
  const int count = solveQuadratic(a, b, c, roots);
  // Ascending roots: the first one ahead of tMin inside 0 <= z <= h is the hit. The z range
  // both bounds the cone and discards the upper nappe beyond the apex; when the near root
  // fails it the far one may still pass (as for the cylinder, §6.2.4).
  for (int n = 0; n < count; ++n) {
    const double t = roots[n];
    if (!(t > tMin) || !(t < best)) continue;
    const double z = S.z + t * V.z;
    if (z >= 0.0 && z <= height_) {
      best = t;
      part = kLateral;
      break;
    }
  }
  if (kAnyHit && part >= 0) {
    tHit = best;
    return part;
  }
  if (capped_ && V.z != 0.0) {
    const double t = -S.z / V.z;  // the base plane z = 0
    if (t > tMin && t < best) {
      const double x = S.x + t * V.x;
      const double y = S.y + t * V.y;
      if (x * x + y * y <= r * r) {
        best = t;
        part = kBaseCap;
      }
    }
  }
  tHit = best;
  return part;
}

bool Cone::intersect(const Ray& ray, double tMin, double tMax, ShapeHit& hit) const {
  double best = 0.0;
  const int part = firstHit<false>(ray, tMin, tMax, best);
  if (part < 0) return false;
  hit.t = best;
  hit.uv = Vec2(0.0);  // computed by surface()
  hit.part = part;
  return true;
}

bool Cone::occluded(const Ray& ray, double tMin, double tMax) const {
  double best = 0.0;
  return firstHit<true>(ray, tMin, tMax, best) >= 0;
}

SurfaceGeometry Cone::surfaceAt(const Ray& ray, const ShapeHit& hit, SurfaceDetail detail) const {
  SurfaceGeometry g;
  const Vec3 p = ray.at(hit.t);
  const double rho = std::sqrt(p.x * p.x + p.y * p.y);
  const bool full = detail == SurfaceDetail::Full;
  if (full) g.dpdu = azimuthTangent(p.x, p.y);
  if (hit.part == kBaseCap) {
    g.normal = Vec3(0.0, 0.0, -1.0);
    g.point = Vec3(p.x, p.y, 0.0);
    if (!full) return g;
    g.uv = Vec2(azimuthU(p.x, p.y), std::min(rho / radius_, 1.0));
    g.dpds = azimuthDerivative(p.x, p.y);
    g.dpdt = radialDerivative(p.x, p.y, radius_);
    return g;
  }
  const double z = std::clamp(p.z, 0.0, height_);
  if (full) g.uv = Vec2(azimuthU(p.x, p.y), z / height_);
  if (rho == 0.0) {  // the apex: the gradient vanishes, +z is the axis' outward direction
    g.normal = Vec3(0.0, 0.0, 1.0);
    g.point = Vec3(0.0, 0.0, height_);
    return g;
  }
  // grad f = 2 <x, y, k (r - k z)> (§6.3) and r - k z = rho on the surface, so the unit normal
  // is <x/rho, y/rho, k> / sqrt(1 + k^2): the same direction, and still defined next to the
  // apex where the gradient itself underflows to nothing.
  const double cx = p.x / rho;
  const double cy = p.y / rho;
  g.normal = normalScale_ * Vec3(cx, cy, slope_);
  // Re-projected along the radial direction; max: k h may round above r next to the apex.
  const double radiusAtZ = std::max(radius_ - slope_ * z, 0.0);
  g.point = Vec3(radiusAtZ * cx, radiusAtZ * cy, z);
  if (!full) return g;
  // P = ((r - k z) cos(2 pi u), (r - k z) sin(2 pi u), z) with z = h v.
  g.dpds = azimuthDerivative(g.point.x, g.point.y);
  g.dpdt = height_ * Vec3(-slope_ * cx, -slope_ * cy, 1.0);
  return g;
}

Bounds3 Cone::bounds() const {
  return {Vec3(-radius_, -radius_, 0.0), Vec3(radius_, radius_, height_)};
}

TriangleMesh Cone::tessellate(int level) const {
  const int nu = segmentsAround(level);
  const int nv = std::max(level, 1);
  TriangleMesh mesh;
  appendParametricGrid(mesh, nu, nv, [&](int i, int j) {
    const double v = double(j) / nv;
    // The normal is constant along a generator, so the apex vertices (one per column, all at
    // exactly (0,0,h)) carry their column's normal rather than the apex's arbitrary +z.
    const Vec3 around = circlePoint(1.0, i, nu, 0.0);
    const Vec3 normal = normalScale_ * Vec3(around.x, around.y, slope_);
    const double rho = j == nv ? 0.0 : radius_ * (1.0 - v);  // exactly r at j = 0, 0 at j = nv
    return SurfaceSample{circlePoint(rho, i, nu, height_ * v), normal, Vec2(double(i) / nu, v)};
  });
  orientTriangles(mesh, 0);
  if (capped_) appendDiskGrid(mesh, radius_, 0.0, -1.0, nu, nv);
  return mesh;
}

const ShapeSpec& Cone::spec() {
  static const ShapeSpec spec{
      "cone",
      {{"radius", ParameterKind::PositiveNumber, 1.0},
       {"height", ParameterKind::PositiveNumber, 1.0},
       {"capped", ParameterKind::Boolean, true}},
      [](const ShapeArguments& a) -> ShapePtr {
        return std::make_shared<Cone>(a.number("radius"), a.number("height"), a.boolean("capped"));
      },
      // A tall one and a flat one: the slope r / h either side of 1.
      {{"CappedCone", {{"radius", 1.0}, {"height", 2.0}}},
       {"OpenCone", {{"radius", 2.0}, {"height", 0.5}, {"capped", false}}}},
  };
  return spec;
}

}  // namespace crossray
