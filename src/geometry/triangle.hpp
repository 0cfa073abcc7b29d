#pragma once
// The book's ray-triangle test (§6.2.1, 6.52-6.60), shared by the analytic Triangle shape and the
// brute-force mesh accelerator, which uses it as the exact oracle for Embree.
#include "geometry/ray.hpp"
#include "math/types.hpp"

namespace crossray {

// Intersects the ray with the triangle p0 p1 p2 from either side. On a hit with
// tMin < t < tMax writes t and the barycentric coordinates w1, w2 of p1 and p2 (w0 = 1 - w1 -
// w2; Embree's u, v) and returns true; on a miss returns false and leaves t, w1, w2 untouched.
// Edges and vertices count as inside (all w_i >= 0). A zero-area triangle never hits.
bool intersectTriangle(const Vec3& p0, const Vec3& p1, const Vec3& p2, const Ray& ray, double tMin,
                       double tMax, double& t, double& w1, double& w2);

}  // namespace crossray
