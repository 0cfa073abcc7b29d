#pragma once
#include "geometry/shape_spec.hpp"

namespace crossray {

// The box 0 <= x <= rx, 0 <= y <= ry, 0 <= z <= rz (6.62): corner at the origin, not centred
// (§6.2.2). part = face index 2 * axis + (1 on the upper plane): 0 x=0, 1 x=rx, 2 y=0, 3 y=ry,
// 4 z=0, 5 z=rz; the normal is -axis on even faces and +axis on odd ones.
// uv on a face of axis a uses the next two axes in cyclic order, b = a+1 and c = a+2 (mod 3):
// u = P_b / r_b, v = P_c / r_c, so x faces (y/ry, z/rz), y faces (z/rz, x/rx), z faces
// (x/rx, y/ry); dpdu = +axis b.
class Box final : public Shape {
 public:
  Box(double rx, double ry, double rz);  // throws InputError unless each is finite and > 0

  // `shape: box` in a scene file: its parameters and defaults, and test examples.
  static const ShapeSpec& spec();
  std::string_view typeName() const override { return spec().name; }
  bool intersect(const Ray& ray, double tMin, double tMax, ShapeHit& hit) const override;
  Bounds3 bounds() const override;
  bool isClosed() const override { return true; }
  // 12 triangles, 4 vertices per face with the face normal; positions shared by value.
  TriangleMesh tessellate(int level) const override;

  const Vec3& size() const { return size_; }

 protected:
  SurfaceGeometry surfaceAt(const Ray& ray, const ShapeHit& hit,
                            SurfaceDetail detail) const override;

 private:
  Vec3 size_;
};

}  // namespace crossray
