#include "math/roots.hpp"

#include <cmath>
#include <utility>

namespace crossray {

int solveQuadratic(double a, double b, double c, double roots[2]) {
  if (a == 0.0) {
    if (b == 0.0) return 0;
    roots[0] = -c / b;
    return 1;
  }
  const double discriminant = b * b - 4.0 * a * c;  // (6.4)
  if (discriminant < 0.0) return 0;
  if (discriminant == 0.0) {
    roots[0] = -0.5 * b / a;  // (6.5)
    return 1;
  }
  // (6.3) rearranged: q has no cancellation, then t0 = q/a and t1 = c/q.
  const double q = -0.5 * (b + std::copysign(std::sqrt(discriminant), b));
  double t0 = q / a;
  double t1 = c / q;
  if (t0 > t1) std::swap(t0, t1);
  roots[0] = t0;
  roots[1] = t1;
  return 2;
}

}  // namespace crossray
