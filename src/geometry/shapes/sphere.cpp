#include "geometry/shapes/sphere.hpp"

#include <algorithm>
#include <cmath>
#include <memory>

#include "geometry/shape_params.hpp"
#include "geometry/tessellate.hpp"

namespace crossray {

Sphere::Sphere(double radius) : radius_(requirePositive("sphere", "radius", radius)) {}

bool Sphere::intersect(const Ray& ray, double tMin, double tMax, ShapeHit& hit) const {
  const Vec3& S = ray.origin;
  const Vec3& V = ray.direction;
  // (6.68) with b halved: a t^2 + 2 bh t + c = 0. The discriminant bh^2 - a c is formed as
  // a (r^2 - |S - (bh/a) V|^2), the squared distance from the centre to the line, which
  // does not cancel catastrophically for origins far from the sphere.
  const double a = glm::dot(V, V);
  const double bh = glm::dot(S, V);
  const double c = glm::dot(S, S) - radius_ * radius_;
  const Vec3 closest = S - (bh / a) * V;
  const double quarterD = a * (radius_ * radius_ - glm::dot(closest, closest));
  if (quarterD < 0.0) return false;  // D < 0: miss (§6.1.1)
  const double q = -(bh + std::copysign(std::sqrt(quarterD), bh));
  double t0 = c / q;
  double t1 = q / a;
  if (q == 0.0) t0 = t1 = 0.0;  // origin on the sphere moving tangentially: double root 0
  if (t0 > t1) std::swap(t0, t1);
  // Nearer root first (6.69); if it is behind tMin the origin is inside: take the far root.
  const double t = (t0 > tMin) ? t0 : t1;
  if (!(t > tMin) || !(t < tMax)) return false;
  hit.t = t;
  hit.uv = Vec2(0.0);  // computed by surface(): atan2 and acos cost 3x the test itself
  hit.part = 0;
  return true;
}

SurfaceGeometry Sphere::surfaceAt(const Ray& ray, const ShapeHit& hit, SurfaceDetail detail) const {
  SurfaceGeometry g;
  const Vec3 p = ray.at(hit.t);
  g.normal = p / glm::length(p);  // N = P / r (6.87), normalized against rounding
  g.point = radius_ * g.normal;   // re-projected onto the sphere
  if (detail == SurfaceDetail::Shading) return g;
  double u = std::atan2(g.normal.y, g.normal.x) / (2.0 * kPi);
  if (u < 0.0) u += 1.0;
  g.uv = Vec2(u, std::acos(std::clamp(g.normal.z, -1.0, 1.0)) / kPi);
  const Vec3 azimuthal(-g.normal.y, g.normal.x, 0.0);
  const double len = glm::length(azimuthal);
  g.dpdu = len > 0.0 ? azimuthal / len : Vec3(0.0, 1.0, 0.0);  // poles: any tangent
  // P = r <sin(pi v) cos(2 pi u), sin(pi v) sin(2 pi u), cos(pi v)>: dP/du = 2 pi <-y, x, 0>,
  // dP/dv = pi <z cos, z sin, -rho> with rho = r sin(pi v) the distance from the axis.
  const Vec3& q = g.point;
  g.dpds = 2.0 * kPi * Vec3(-q.y, q.x, 0.0);
  const double rho = std::sqrt(q.x * q.x + q.y * q.y);
  g.dpdt = rho > 0.0 ? kPi * Vec3(q.z * q.x / rho, q.z * q.y / rho, -rho) : Vec3(0.0);
  return g;
}

Bounds3 Sphere::bounds() const { return {Vec3(-radius_), Vec3(radius_)}; }

TriangleMesh Sphere::tessellate(int level) const {
  const int nu = 4 * std::max(level, 1);  // segments around the z axis
  const int nv = 2 * std::max(level, 1);  // segments from pole to pole
  TriangleMesh mesh;
  appendParametricGrid(mesh, nu, nv, [&](int i, int j) {
    const double phi = 2.0 * kPi * (i % nu) / nu;  // i % nu: the seam is bit-identical
    const double theta = kPi * j / nv;             // polar angle from +z
    const double sinTheta = (j == 0 || j == nv) ? 0.0 : std::sin(theta);
    const double cosTheta = (j == 0) ? 1.0 : (j == nv ? -1.0 : std::cos(theta));
    // At the poles 0 * cos(phi) would be -0.0 in half the columns: not bit-identical.
    const Vec3 n = sinTheta == 0.0
                       ? Vec3(0.0, 0.0, cosTheta)
                       : Vec3(sinTheta * std::cos(phi), sinTheta * std::sin(phi), cosTheta);
    return SurfaceSample{radius_ * n, n, Vec2(double(i) / nu, double(j) / nv)};
  });
  orientTriangles(mesh, 0);
  return mesh;
}

const ShapeSpec& Sphere::spec() {
  static const ShapeSpec spec{
      "sphere",
      {{"radius", ParameterKind::PositiveNumber, 1.0}},
      [](const ShapeArguments& a) -> ShapePtr {
        return std::make_shared<Sphere>(a.number("radius"));
      },
      {{"Sphere", {{"radius", 1.5}}}},
  };
  return spec;
}

}  // namespace crossray
