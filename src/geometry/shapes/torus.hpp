#pragma once
#include "geometry/shape_spec.hpp"

namespace crossray {

// Ring torus centred at the origin, the ring (radius r1, "majorRadius") in the xy-plane
// around z, tube radius r2 ("minorRadius"): (x^2 + y^2 + z^2 + r1^2 - r2^2)^2 = 4 r1^2 (x^2 + y^2)
// (6.75-6.78). Only ring tori are supported: r2 >= r1 (horn and spindle tori, whose
// tube reaches or crosses the axis) is rejected, as is any r1, r2 that is not finite and > 0.
//
// uv: u = angle around z from +x / 2pi (atan2(y, x)), v = angle around the tube / 2pi, from
// the outer equator (z = 0, distance r1 + r2 from the axis) towards +z, both in [0, 1).
//
// The intersection is solved in double (§6.2.5): the ray is first clipped to a bounding slab
// and sphere, the quartic (6.80-6.82) is formed from the entry point (so its coefficients
// have the torus's scale however far away the origin is), its first root is found as
// TorusRoots says, and polished by Newton on the implicit function along the ray.
//
// How the first root of the quartic is found (the scene's `render.torus_roots`; see
// docs/conventions.md, "The torus's first root"). The hit or miss is the same either way.
enum class TorusRoots {
  ClosedForm,  // the book's closed-form quartic solution (§6.2.5), the default
  Bracketed,   // bracketed in the clipped interval by Bernstein subdivision: faster; occluded()
               // stops at the bracket
};

class Torus final : public Shape {
 public:
  // Throws InputError (see above).
  Torus(double majorRadius, double minorRadius, TorusRoots roots = TorusRoots::ClosedForm);

  // `shape: torus` in a scene file: its parameters and defaults, and test examples.
  static const ShapeSpec& spec();
  std::string_view typeName() const override { return spec().name; }
  bool intersect(const Ray& ray, double tMin, double tMax, ShapeHit& hit) const override;
  bool occluded(const Ray& ray, double tMin, double tMax) const override;
  Bounds3 bounds() const override;
  bool isClosed() const override { return true; }
  // Level n: 4n segments around the ring and 4n around the tube.
  TriangleMesh tessellate(int level) const override;

  double majorRadius() const { return r1_; }
  double minorRadius() const { return r2_; }
  TorusRoots roots() const { return roots_; }

 protected:
  SurfaceGeometry surfaceAt(const Ray& ray, const ShapeHit& hit,
                            SurfaceDetail detail) const override;

 private:
  double r1_;
  double r2_;
  TorusRoots roots_;
};

}  // namespace crossray
