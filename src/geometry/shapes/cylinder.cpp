#include "geometry/shapes/cylinder.hpp"

#include <algorithm>
#include <cmath>
#include <memory>
#include <utility>

#include "geometry/shape_params.hpp"
#include "geometry/shapes/revolution.hpp"
#include "geometry/tessellate.hpp"

namespace crossray {

Cylinder::Cylinder(double radius, double height, bool capped)
    : radius_(requirePositive("cylinder", "radius", radius)),
      height_(requirePositive("cylinder", "height", height)),
      capped_(capped) {}

template <bool kAnyHit>
int Cylinder::firstHit(const Ray& ray, double tMin, double tMax, double& tHit) const {
  const Vec3& S = ray.origin;
  const Vec3& V = ray.direction;
  double best = tMax;  // a local: writes through tHit could alias the ray
  int part = -1;
  // (6.74) with m = 1 and b halved: a t^2 + 2 bh t + c = 0. a = 0 means the ray is parallel to
  // the axis: its line lies on the lateral surface or never meets it, and only caps count.
  const double a = V.x * V.x + V.y * V.y;
  if (a > 0.0) {
    const double bh = S.x * V.x + S.y * V.y;
    const double c = S.x * S.x + S.y * S.y - radius_ * radius_;
    // As in Sphere: bh^2 - a c is formed as a (r^2 - d^2), d the distance of the line from the
    // axis in the xy-plane, because the textbook difference cancels catastrophically for
    // origins far from the cylinder (grazing rays from a distant camera). So solveQuadratic
    // is not used here; the root pair is formed the same cancellation-free way it uses.
    const double s = bh / a;
    const double dx = S.x - s * V.x;
    const double dy = S.y - s * V.y;
    const double quarterD = a * (radius_ * radius_ - (dx * dx + dy * dy));
    if (quarterD >= 0.0) {  // D < 0: the line misses the infinite cylinder (§6.1.1)
      const double q = -(bh + std::copysign(std::sqrt(quarterD), bh));
      // q == 0 only for an origin on the surface moving tangentially: double root t = 0.
      double t0 = q != 0.0 ? c / q : 0.0;
      double t1 = q != 0.0 ? q / a : 0.0;
      if (t0 > t1) std::swap(t0, t1);
      // Near root first; if it is behind tMin or outside 0 <= z <= h the far root may still
      // be on the finite cylinder (a case §6.2.4 leaves out).
      for (const double t : {t0, t1}) {
        if (!(t > tMin) || !(t < best)) continue;
        const double z = S.z + t * V.z;
        if (z >= 0.0 && z <= height_) {
          best = t;
          part = kLateral;
          break;
        }
      }
    }
  }
  if (kAnyHit && part >= 0) {
    tHit = best;
    return part;
  }
  if (capped_ && V.z != 0.0) {
    // The cap planes z = 0 and z = h; a cap point must satisfy x^2 + y^2 <= r^2.
    const double invVz = 1.0 / V.z;
    const double r2 = radius_ * radius_;
    for (const int cap : {kBottomCap, kTopCap}) {
      const double t = ((cap == kTopCap ? height_ : 0.0) - S.z) * invVz;
      if (!(t > tMin) || !(t < best)) continue;
      const double x = S.x + t * V.x;
      const double y = S.y + t * V.y;
      if (x * x + y * y <= r2) {
        best = t;
        part = cap;
        if (kAnyHit) break;
      }
    }
  }
  tHit = best;
  return part;
}

bool Cylinder::intersect(const Ray& ray, double tMin, double tMax, ShapeHit& hit) const {
  double best = 0.0;
  const int part = firstHit<false>(ray, tMin, tMax, best);
  if (part < 0) return false;
  hit.t = best;
  hit.uv = Vec2(0.0);  // computed by surface(): atan2 is too dear for every candidate hit
  hit.part = part;
  return true;
}

bool Cylinder::occluded(const Ray& ray, double tMin, double tMax) const {
  double best = 0.0;
  return firstHit<true>(ray, tMin, tMax, best) >= 0;
}

SurfaceGeometry Cylinder::surfaceAt(const Ray& ray, const ShapeHit& hit,
                                    SurfaceDetail detail) const {
  SurfaceGeometry g;
  const Vec3 p = ray.at(hit.t);
  const double rho = std::sqrt(p.x * p.x + p.y * p.y);
  const bool full = detail == SurfaceDetail::Full;
  if (hit.part == kLateral) {
    // N = <x, m^2 y, 0> normalized (§6.2.4) with m = 1; rho >= r - rounding > 0 on this part.
    g.normal = Vec3(p.x / rho, p.y / rho, 0.0);
    g.point = Vec3(radius_ * g.normal.x, radius_ * g.normal.y, std::clamp(p.z, 0.0, height_));
    if (!full) return g;
    g.uv = Vec2(azimuthU(p.x, p.y), g.point.z / height_);
    g.dpdt = Vec3(0.0, 0.0, height_);
  } else {
    const bool top = hit.part == kTopCap;
    g.normal = Vec3(0.0, 0.0, top ? 1.0 : -1.0);
    g.point = Vec3(p.x, p.y, top ? height_ : 0.0);
    if (!full) return g;
    g.uv = Vec2(azimuthU(p.x, p.y), std::min(rho / radius_, 1.0));
    g.dpdt = radialDerivative(p.x, p.y, radius_);
  }
  g.dpdu = azimuthTangent(p.x, p.y);
  g.dpds = azimuthDerivative(g.point.x, g.point.y);
  return g;
}

Bounds3 Cylinder::bounds() const {
  return {Vec3(-radius_, -radius_, 0.0), Vec3(radius_, radius_, height_)};
}

TriangleMesh Cylinder::tessellate(int level) const {
  const int nu = segmentsAround(level);
  const int nv = std::max(level, 1);
  TriangleMesh mesh;
  appendParametricGrid(mesh, nu, nv, [&](int i, int j) {
    const double v = double(j) / nv;  // exactly 0 and 1 at the rims, as on the caps
    const Vec3 rim = circlePoint(1.0, i, nu, 0.0);
    return SurfaceSample{circlePoint(radius_, i, nu, height_ * v), rim, Vec2(double(i) / nu, v)};
  });
  orientTriangles(mesh, 0);
  if (capped_) {
    appendDiskGrid(mesh, radius_, 0.0, -1.0, nu, nv);
    appendDiskGrid(mesh, radius_, height_, 1.0, nu, nv);
  }
  return mesh;
}

const ShapeSpec& Cylinder::spec() {
  static const ShapeSpec spec{
      "cylinder",
      {{"radius", ParameterKind::PositiveNumber, 1.0},
       {"height", ParameterKind::PositiveNumber, 1.0},
       {"capped", ParameterKind::Boolean, true}},
      [](const ShapeArguments& a) -> ShapePtr {
        return std::make_shared<Cylinder>(a.number("radius"), a.number("height"),
                                          a.boolean("capped"));
      },
      {{"CappedCylinder", {{"radius", 1.0}, {"height", 2.0}}},
       {"OpenCylinder", {{"radius", 0.75}, {"height", 1.5}, {"capped", false}}}},
  };
  return spec;
}

}  // namespace crossray
