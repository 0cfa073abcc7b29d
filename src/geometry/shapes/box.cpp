#include "geometry/shapes/box.hpp"

#include <algorithm>
#include <memory>

#include "geometry/shape_params.hpp"
#include "geometry/tessellate.hpp"

namespace crossray {

Box::Box(double rx, double ry, double rz)
    : size_(requirePositive("box", "rx", rx), requirePositive("box", "ry", ry),
            requirePositive("box", "rz", rz)) {}

namespace {

// (6.64): the point of plane `axis` at t lies within the face's rectangle (bounds inclusive,
// so edges and corners belong to both faces that meet there).
inline bool onFace(const Ray& ray, double t, int axis, const Vec3& size) {
  const int b = (axis + 1) % 3;
  const int c = (axis + 2) % 3;
  const double pb = ray.origin[b] + t * ray.direction[b];
  const double pc = ray.origin[c] + t * ray.direction[c];
  return pb >= 0.0 && pb <= size[b] && pc >= 0.0 && pc <= size[c];
}

}  // namespace

bool Box::intersect(const Ray& ray, double tMin, double tMax, ShapeHit& hit) const {
  const Vec3& S = ray.origin;
  const Vec3& V = ray.direction;
  // §6.2.2: per axis only the plane facing the ray can be entered (V_a > 0: the plane 0, V_a < 0:
  // the plane r_a, V_a = 0: neither), so at most three planes (6.63); the line enters the box
  // through one face only, hence the first plane whose point passes (6.64) is the entry.
  // Its t is not checked against tMin yet: a backward entry tells an inside origin apart.
  int entryFace = -1;
  double entryT = 0.0;
  for (int a = 0; a < 3; ++a) {
    if (V[a] == 0.0) continue;
    const bool upper = V[a] < 0.0;
    const double t = ((upper ? size_[a] : 0.0) - S[a]) / V[a];
    if (onFace(ray, t, a, size_)) {
      entryFace = 2 * a + (upper ? 1 : 0);
      entryT = t;
      break;
    }
  }
  if (entryFace >= 0 && entryT > tMin) {
    if (!(entryT < tMax)) return false;
    hit.t = entryT;
    hit.uv = Vec2(0.0);  // computed by surface()
    hit.part = entryFace;
    return true;
  }
  // No entry ahead of tMin. Either the line misses the box, or the origin is inside (or on
  // the surface): then the hit is on an exit plane, the opposite ones (not in §6.2.2). The
  // containment test keeps an inside origin whose backward entry fell on an edge and failed
  // (6.64) by rounding from being reported as a miss.
  if (entryFace < 0 &&
      !(glm::all(glm::greaterThanEqual(S, Vec3(0.0))) && glm::all(glm::lessThanEqual(S, size_)))) {
    return false;
  }
  for (int a = 0; a < 3; ++a) {
    if (V[a] == 0.0) continue;
    const bool upper = V[a] > 0.0;
    const double t = ((upper ? size_[a] : 0.0) - S[a]) / V[a];
    if (t > tMin && t < tMax && onFace(ray, t, a, size_)) {
      hit.t = t;
      hit.uv = Vec2(0.0);
      hit.part = 2 * a + (upper ? 1 : 0);
      return true;
    }
  }
  return false;
}

SurfaceGeometry Box::surfaceAt(const Ray& ray, const ShapeHit& hit, SurfaceDetail detail) const {
  const int a = hit.part / 2;
  const bool upper = (hit.part % 2) == 1;
  const int b = (a + 1) % 3;
  const int c = (a + 2) % 3;
  SurfaceGeometry g;
  g.point = glm::clamp(ray.at(hit.t), Vec3(0.0), size_);
  g.point[a] = upper ? size_[a] : 0.0;  // re-projected onto the face's plane
  g.normal[a] = upper ? 1.0 : -1.0;
  if (detail == SurfaceDetail::Shading) return g;
  g.uv = Vec2(g.point[b] / size_[b], g.point[c] / size_[c]);
  g.dpdu[b] = 1.0;
  g.dpds[b] = size_[b];
  g.dpdt[c] = size_[c];
  return g;
}

Bounds3 Box::bounds() const { return {Vec3(0.0), size_}; }

TriangleMesh Box::tessellate(int /*level*/) const {
  TriangleMesh mesh;
  for (int face = 0; face < 6; ++face) {
    const int a = face / 2;
    const bool upper = (face % 2) == 1;
    const int b = (a + 1) % 3;
    const int c = (a + 2) % 3;
    Vec3 normal(0.0);
    normal[a] = upper ? 1.0 : -1.0;
    // One quad per face from the same (u, v) corners as surface(): every corner coordinate is
    // 0 or the box size, so the faces meeting at an edge share its positions exactly.
    appendParametricGrid(mesh, 1, 1, [&](int i, int j) {
      Vec3 p(0.0);
      p[a] = upper ? size_[a] : 0.0;
      p[b] = i * size_[b];
      p[c] = j * size_[c];
      return SurfaceSample{p, normal, Vec2(i, j)};
    });
  }
  orientTriangles(mesh, 0);
  return mesh;
}

const ShapeSpec& Box::spec() {
  static const ShapeSpec spec{
      "box",
      {{"size", ParameterKind::PositiveVector, Vec3(1.0)}},
      [](const ShapeArguments& a) -> ShapePtr {
        const Vec3 size = a.vector("size");
        return std::make_shared<Box>(size.x, size.y, size.z);
      },
      // Three different edges: a mix-up of axes shows.
      {{"Box", {{"size", Vec3(1.0, 2.0, 3.0)}}}},
  };
  return spec;
}

}  // namespace crossray
