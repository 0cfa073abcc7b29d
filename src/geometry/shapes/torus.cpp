#include "geometry/shapes/torus.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>
#include <string>

#include "geometry/shape_params.hpp"
#include "geometry/tessellate.hpp"
#include "math/errors.hpp"
#include "math/roots.hpp"

namespace crossray {
namespace {

// The bounding slab and sphere are padded by this fraction of the torus's size: they touch
// the torus (the sphere along the outer equator, the slab along the top and bottom
// circles), and rounding in the clip must not cut off a ray grazing it there.
constexpr double kBoundsPadding = 1e-6;

std::string number(double value) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.17g", value);
  return buffer;
}

double validMajor(double r1) { return requirePositive("torus", "majorRadius", r1); }

double validMinor(double r1, double r2) {
  requirePositive("torus", "minorRadius", r2);
  if (!(r2 < r1)) {
    throw InputError(
        "torus: minorRadius must be smaller than majorRadius (horn and spindle "
        "tori are not supported), got minorRadius " +
        number(r2) + " and majorRadius " + number(r1));
  }
  return r2;
}

}  // namespace

Torus::Torus(double majorRadius, double minorRadius)
    : r1_(validMajor(majorRadius)), r2_(validMinor(majorRadius, minorRadius)) {}

bool Torus::intersect(const Ray& ray, double tMin, double tMax, ShapeHit& hit) const {
  const Vec3& S = ray.origin;
  const double length2 = glm::dot(ray.direction, ray.direction);
  if (!(length2 > 0.0) || !(tMin < tMax)) return false;
  // Work along the unit direction D with s = t |V| (6.82 needs unit V); t = s / |V| at the end.
  const double invLength = 1.0 / std::sqrt(length2);
  const double length = length2 * invLength;
  const Vec3 D = ray.direction * invLength;
  const double outer = r1_ + r2_;
  const double pad = kBoundsPadding * outer;

  // Bounding sphere |P| <= r1 + r2 and slab |z| <= r2 clip [sMin, sMax] (§6.1: cull first).
  // The sphere's chord is measured from the foot of the perpendicular from the centre, which
  // does not cancel for far origins.
  const double along = glm::dot(S, D);
  const Vec3 foot = S - along * D;
  const double radius = outer + pad;
  const double halfChord2 = radius * radius - glm::dot(foot, foot);
  if (!(halfChord2 >= 0.0)) return false;
  const double halfChord = std::sqrt(halfChord2);
  double s0 = std::max(tMin * length, -along - halfChord);
  double s1 = std::min(tMax * length, -along + halfChord);
  const double zMax = r2_ + pad;
  if (D.z != 0.0) {
    const double inverse = 1.0 / D.z;
    double za = (-zMax - S.z) * inverse;
    double zb = (zMax - S.z) * inverse;
    if (za > zb) std::swap(za, zb);
    s0 = std::max(s0, za);
    s1 = std::min(s1, zb);
  } else if (std::abs(S.z) > zMax) {
    return false;
  }
  if (!(s0 <= s1)) return false;

  // The quartic (6.80) with unit D (6.82), from the shifted origin O = S + s0 D, in u = s - s0.
  // e is f(O) of (6.78), the same polynomial as (6.81)'s e written out.
  const Vec3 O = S + s0 * D;
  const double R2 = r1_ * r1_;
  const double r2 = r2_ * r2_;
  const double OD = glm::dot(O, D);
  const double OO = glm::dot(O, O);
  const double k = OO + R2 - r2;
  const double b = 4.0 * OD;
  const double c = 2.0 * k - 4.0 * R2 * (D.x * D.x + D.y * D.y) + 4.0 * OD * OD;
  const double d = 8.0 * R2 * O.z * D.z + 4.0 * OD * (OO - R2 - r2);
  const double e = k * k - 4.0 * R2 * (O.x * O.x + O.y * O.y);
  // Roots at or below uLow are behind tMin (the origin's own root for a secondary ray).
  double uLow = tMin * length - s0;
  for (int attempt = 0; attempt < 4; ++attempt) {
    double u = 0.0;
    if (!smallestQuarticRootAbove(b, c, d, e, uLow, u)) return false;
    const double root = u;
    // One Newton step on the implicit function along the ray, in the distance form
    // g = (rho - r1)^2 + z^2 - r2^2 (6.75-6.76), which is evaluated from the point itself
    // rather than from the quartic's rounded coefficients. A step longer than a millionth of
    // the torus (a near-tangent root, where g' vanishes) is not taken.
    Vec3 P = O + u * D;
    double rho = std::sqrt(P.x * P.x + P.y * P.y);
    const double w = rho - r1_;
    const double g = w * w + P.z * P.z - r2;
    const double drho = (P.x * D.x + P.y * D.y) / rho;
    const double step = g / (2.0 * (w * drho + P.z * D.z));
    if (std::abs(step) <= 1e-6 * outer) { u -= step; }
    const double t = (s0 + u) * invLength;
    if (!(t > tMin)) {  // the polish moved it to tMin or below: the next root
      uLow = root;
      continue;
    }
    if (!(t < tMax)) return false;
    hit.t = t;
    hit.uv = Vec2(0.0);  // surface() computes uv: two atan2 are a fifth of a hit's cost
    hit.part = 0;
    return true;
  }
  return false;
}

SurfaceGeometry Torus::surface(const Ray& ray, const ShapeHit& hit) const {
  SurfaceGeometry g;
  const Vec3 p = ray.at(hit.t);
  // Gradient of (6.78) (§6.3): 4 (|P|^2 + r1^2 - r2^2) P - 8 r1^2 (x, y, 0).
  const double R2 = r1_ * r1_;
  const Vec3 gradient =
      4.0 * (glm::dot(p, p) + R2 - r2_ * r2_) * p - 8.0 * R2 * Vec3(p.x, p.y, 0.0);
  g.normal = gradient / glm::length(gradient);
  // Re-projected onto the torus: the nearest point, r2 from the tube's centre circle.
  const double rho = std::sqrt(p.x * p.x + p.y * p.y);
  const Vec3 centre = (r1_ / rho) * Vec3(p.x, p.y, 0.0);
  const Vec3 radial = p - centre;
  g.point = centre + (r2_ / glm::length(radial)) * radial;
  constexpr double kInverseTwoPi = 0.5 / kPi;
  double u = std::atan2(g.point.y, g.point.x) * kInverseTwoPi;
  double v = std::atan2(g.point.z, glm::length(Vec2(g.point)) - r1_) * kInverseTwoPi;
  // Into [0, 1): a tiny negative angle plus one rounds to 1, which is the seam u = 0.
  if (u < 0.0) u += 1.0;
  if (v < 0.0) v += 1.0;
  g.uv = Vec2(u < 1.0 ? u : 0.0, v < 1.0 ? v : 0.0);
  g.dpdu = Vec3(-p.y / rho, p.x / rho, 0.0);
  // P = ((r1 + r2 cos b) cos a, (r1 + r2 cos b) sin a, r2 sin b), a = 2 pi u, b = 2 pi v:
  // dP/dv = 2 pi r2 <-sin b cos a, -sin b sin a, cos b> = 2 pi <-z cos a, -z sin a, rho - r1>.
  const Vec3& q = g.point;
  const double rhoQ = std::sqrt(q.x * q.x + q.y * q.y);
  g.dpds = 2.0 * kPi * Vec3(-q.y, q.x, 0.0);
  g.dpdt = 2.0 * kPi * Vec3(-q.z * q.x / rhoQ, -q.z * q.y / rhoQ, rhoQ - r1_);
  return g;
}

Bounds3 Torus::bounds() const {
  const double outer = r1_ + r2_;
  return {Vec3(-outer, -outer, -r2_), Vec3(outer, outer, r2_)};
}

TriangleMesh Torus::tessellate(int level) const {
  const int n = 4 * std::max(level, 1);  // segments around the ring and around the tube
  TriangleMesh mesh;
  appendParametricGrid(mesh, n, n, [&](int i, int j) {
    // i % n, j % n: the seams close up with bit-identical vertices.
    const double phi = 2.0 * kPi * (i % n) / n;    // around z
    const double theta = 2.0 * kPi * (j % n) / n;  // around the tube, from the outer equator
    const double cosTheta = std::cos(theta), sinTheta = std::sin(theta);
    const double cosPhi = std::cos(phi), sinPhi = std::sin(phi);
    const Vec3 normal(cosTheta * cosPhi, cosTheta * sinPhi, sinTheta);
    const double ring = r1_ + r2_ * cosTheta;
    const Vec3 position(ring * cosPhi, ring * sinPhi, r2_ * sinTheta);
    return SurfaceSample{position, normal, Vec2(double(i) / n, double(j) / n)};
  });
  return mesh;
}

const ShapeSpec& Torus::spec() {
  static const ShapeSpec spec{
      "torus",
      {{"major_radius", ParameterKind::PositiveNumber, 1.0},
       {"minor_radius", ParameterKind::PositiveNumber, 0.25}},
      [](const ShapeArguments& a) -> ShapePtr {
        return std::make_shared<Torus>(a.number("major_radius"), a.number("minor_radius"));
      },
      {{"Torus", {{"major_radius", 2.0}, {"minor_radius", 0.5}}}},
  };
  return spec;
}

}  // namespace crossray
