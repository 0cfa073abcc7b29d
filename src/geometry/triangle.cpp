#include "geometry/triangle.hpp"

namespace crossray {

bool intersectTriangle(const Vec3& p0, const Vec3& p1, const Vec3& p2, const Ray& ray, double tMin,
                       double tMax, double& t, double& w1, double& w2) {
  const Vec3 q1 = p1 - p0;  // (6.56)
  const Vec3 q2 = p2 - p0;
  const Vec3 n = glm::cross(q1, q2);  // (6.52)
  // L = <N, -N.P0>: L.S = N.(S - P0) and L.V = N.V, the direction having w = 0 (§4.4.2).
  const double lv = glm::dot(n, ray.direction);
  if (lv == 0.0) return false;  // parallel to the plane (or a degenerate triangle)
  const double tHit = -glm::dot(n, ray.origin - p0) / lv;  // (6.53)
  // The book has no range test in (6.53); it goes first as the cheapest rejection.
  if (!(tHit > tMin) || !(tHit < tMax)) return false;
  const Vec3 r = ray.at(tHit) - p0;  // (6.56)
  const double q11 = glm::dot(q1, q1);
  const double q22 = glm::dot(q2, q2);
  const double q12 = glm::dot(q1, q2);
  const double rq1 = glm::dot(r, q1);
  const double rq2 = glm::dot(r, q2);
  const double inverseDet = 1.0 / (q11 * q22 - q12 * q12);  // (6.60)
  const double b1 = inverseDet * (q22 * rq1 - q12 * rq2);
  const double b2 = inverseDet * (q11 * rq2 - q12 * rq1);
  const double b0 = 1.0 - b1 - b2;
  // Inside iff every w_i >= 0; written so that NaN (zero area: 0 * inf) fails.
  if (!(b1 >= 0.0 && b2 >= 0.0 && b0 >= 0.0)) return false;
  t = tHit;
  w1 = b1;
  w2 = b2;
  return true;
}

}  // namespace crossray
