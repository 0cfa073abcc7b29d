#include "geometry/shapes/rectangle.hpp"

#include <algorithm>
#include <cmath>
#include <memory>

#include "geometry/shape_params.hpp"
#include "geometry/tessellate.hpp"

namespace crossray {

Rectangle::Rectangle(double width, double height)
    : width_(requirePositive("rectangle", "width", width)),
      height_(requirePositive("rectangle", "height", height)) {}

bool Rectangle::intersect(const Ray& ray, double tMin, double tMax, ShapeHit& hit) const {
  const Vec3& S = ray.origin;
  const Vec3& V = ray.direction;
  if (V.z == 0.0) return false;  // parallel to the plane: L . V = 0 (as in 6.53)
  const double t = -S.z / V.z;   // (6.53) with L = <0, 0, 1, 0>
  if (!(t > tMin) || !(t < tMax)) return false;
  // Bounds inclusive, as the box's faces (6.64).
  if (!(std::abs(S.x + t * V.x) <= 0.5 * width_)) return false;
  if (!(std::abs(S.y + t * V.y) <= 0.5 * height_)) return false;
  hit.t = t;
  hit.uv = Vec2(0.0);  // computed by surface()
  hit.part = 0;
  return true;
}

SurfaceGeometry Rectangle::surfaceAt(const Ray& ray, const ShapeHit& hit,
                                     SurfaceDetail detail) const {
  SurfaceGeometry g;
  const Vec3 p = ray.at(hit.t);
  g.point = Vec3(std::clamp(p.x, -0.5 * width_, 0.5 * width_),
                 std::clamp(p.y, -0.5 * height_, 0.5 * height_), 0.0);
  g.normal = Vec3(0.0, 0.0, 1.0);
  if (detail == SurfaceDetail::Shading) return g;
  g.uv = Vec2(std::clamp(g.point.x / width_ + 0.5, 0.0, 1.0),
              std::clamp(g.point.y / height_ + 0.5, 0.0, 1.0));
  g.dpdu = Vec3(1.0, 0.0, 0.0);
  g.dpds = Vec3(width_, 0.0, 0.0);
  g.dpdt = Vec3(0.0, height_, 0.0);
  return g;
}

Bounds3 Rectangle::bounds() const {
  return {Vec3(-0.5 * width_, -0.5 * height_, 0.0), Vec3(0.5 * width_, 0.5 * height_, 0.0)};
}

TriangleMesh Rectangle::tessellate(int /*level*/) const {
  TriangleMesh mesh;
  appendParametricGrid(mesh, 1, 1, [&](int i, int j) {
    const Vec3 p((i - 0.5) * width_, (j - 0.5) * height_, 0.0);
    return SurfaceSample{p, Vec3(0.0, 0.0, 1.0), Vec2(i, j)};
  });
  orientTriangles(mesh, 0);
  return mesh;
}

const ShapeSpec& Rectangle::spec() {
  static const ShapeSpec spec{
      "rectangle",
      {{"width", ParameterKind::PositiveNumber, 1.0},
       {"height", ParameterKind::PositiveNumber, 1.0}},
      [](const ShapeArguments& a) -> ShapePtr {
        return std::make_shared<Rectangle>(a.number("width"), a.number("height"));
      },
      {{"Rectangle", {{"width", 4.0}, {"height", 2.0}}}},
  };
  return spec;
}

}  // namespace crossray
