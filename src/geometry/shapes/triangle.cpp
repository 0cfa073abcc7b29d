#include "geometry/shapes/triangle.hpp"

#include <algorithm>
#include <cmath>
#include <memory>
#include <sstream>
#include <string>

#include "geometry/triangle.hpp"
#include "math/errors.hpp"

namespace crossray {

namespace {

std::string describe(const Vec3& p) {
  std::ostringstream out;
  out.precision(17);
  out << "(" << p.x << ", " << p.y << ", " << p.z << ")";
  return out.str();
}

}  // namespace

Triangle::Triangle(const Vec3& p0, const Vec3& p1, const Vec3& p2) : p_{p0, p1, p2} {
  for (int i = 0; i < 3; ++i) {
    if (!std::isfinite(p_[i].x) || !std::isfinite(p_[i].y) || !std::isfinite(p_[i].z)) {
      throw InputError("triangle: vertex p" + std::to_string(i) + " must be finite, got " +
                       describe(p_[i]));
    }
  }
  const Vec3 n = glm::cross(p1 - p0, p2 - p0);  // (6.52)
  const double longest2 = std::max(
      {glm::dot(p1 - p0, p1 - p0), glm::dot(p2 - p1, p2 - p1), glm::dot(p0 - p2, p0 - p2)});
  const double area2 = glm::length(n);  // twice the area
  if (!(area2 > kMinimumAreaRatio * longest2) || !std::isfinite(area2)) {
    throw InputError("triangle: vertices p0 " + describe(p0) + ", p1 " + describe(p1) + ", p2 " +
                     describe(p2) + " are (nearly) collinear or coincident");
  }
  normal_ = n / area2;
}

bool Triangle::intersect(const Ray& ray, double tMin, double tMax, ShapeHit& hit) const {
  double t, w1, w2;
  if (!intersectTriangle(p_[0], p_[1], p_[2], ray, tMin, tMax, t, w1, w2)) return false;
  hit.t = t;
  hit.uv = Vec2(w1, w2);
  hit.part = 0;
  return true;
}

SurfaceGeometry Triangle::surfaceAt(const Ray& /*ray*/, const ShapeHit& hit,
                                    SurfaceDetail detail) const {
  SurfaceGeometry g;
  const double w1 = hit.uv.x;
  const double w2 = hit.uv.y;
  // (6.61) interpolation of the positions: the point on the plane, not the ray's rounding.
  g.point = (1.0 - w1 - w2) * p_[0] + w1 * p_[1] + w2 * p_[2];
  g.normal = normal_;
  if (detail == SurfaceDetail::Shading) return g;
  g.uv = hit.uv;
  g.dpdu = glm::normalize(p_[1] - p_[0]);
  // uv = (w1, w2): P = P0 + w1 (P1 - P0) + w2 (P2 - P0).
  g.dpds = p_[1] - p_[0];
  g.dpdt = p_[2] - p_[0];
  return g;
}

Bounds3 Triangle::bounds() const {
  Bounds3 b;
  for (const Vec3& p : p_) b.extend(p);
  return b;
}

TriangleMesh Triangle::tessellate(int /*level*/) const {
  TriangleMesh mesh;
  mesh.positions = {p_[0], p_[1], p_[2]};
  mesh.normals = {normal_, normal_, normal_};
  mesh.uvs = {Vec2(0.0, 0.0), Vec2(1.0, 0.0), Vec2(0.0, 1.0)};
  mesh.triangles = {{0, 1, 2}};
  return mesh;
}

const ShapeSpec& Triangle::spec() {
  static const ShapeSpec spec{
      "triangle",
      {{"p0", ParameterKind::Point, std::nullopt},
       {"p1", ParameterKind::Point, std::nullopt},
       {"p2", ParameterKind::Point, std::nullopt}},
      [](const ShapeArguments& a) -> ShapePtr {
        return std::make_shared<Triangle>(a.vector("p0"), a.vector("p1"), a.vector("p2"));
      },
      // Scalene and tilted: no edge or normal along an axis.
      {{"Triangle",
        {{"p0", Vec3(1.0, -2.0, 0.5)}, {"p1", Vec3(3.0, 1.0, 2.0)}, {"p2", Vec3(-1.0, 2.0, 1.0)}}}},
  };
  return spec;
}

}  // namespace crossray
