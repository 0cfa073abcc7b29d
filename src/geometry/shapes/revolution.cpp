#include "geometry/shapes/revolution.hpp"

#include <algorithm>
#include <cmath>

#include "geometry/tessellate.hpp"

namespace crossray {

double azimuthU(double x, double y) {
  const double u = std::atan2(y, x) / (2.0 * kPi);
  return u < 0.0 ? u + 1.0 : u;
}

Vec3 azimuthTangent(double x, double y) {
  const double rho = std::sqrt(x * x + y * y);
  return rho > 0.0 ? Vec3(-y / rho, x / rho, 0.0) : Vec3(0.0, 1.0, 0.0);
}

Vec3 radialDerivative(double x, double y, double radius) {
  const double rho = std::sqrt(x * x + y * y);
  return rho > 0.0 ? (radius / rho) * Vec3(x, y, 0.0) : Vec3(0.0);
}

int segmentsAround(int level) { return 4 * std::max(level, 1); }

Vec3 circlePoint(double rho, int i, int nu, double z) {
  if (rho == 0.0) return {0.0, 0.0, z};
  const double phi = 2.0 * kPi * (i % nu) / nu;
  return {rho * std::cos(phi), rho * std::sin(phi), z};
}

void appendDiskGrid(TriangleMesh& mesh, double radius, double z, double normalZ, int nu, int nv) {
  const std::size_t first = mesh.triangles.size();
  const Vec3 normal(0.0, 0.0, normalZ);
  appendParametricGrid(mesh, nu, nv, [&](int i, int j) {
    const double v = double(j) / nv;  // exactly 1 on the rim, so rho is exactly radius there
    return SurfaceSample{circlePoint(radius * v, i, nu, z), normal, Vec2(double(i) / nu, v)};
  });
  orientTriangles(mesh, first);
}

}  // namespace crossray
