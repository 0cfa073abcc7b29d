#include "geometry/shapes/torus.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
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

namespace {

constexpr double kEpsilon = std::numeric_limits<double>::epsilon();

// The quartic (6.80) with unit direction (6.82), monic: u^4 + b u^3 + c u^2 + d u + e.
struct Quartic {
  double b, c, d, e;

  double value(double u) const { return (((u + b) * u + c) * u + d) * u + e; }
  // Horner's rounding error at u is at most ~ 2 n eps sum |c_k| |u|^k (Higham 5.1), doubled
  // for the rounding of the coefficients themselves: within it q(u) is indistinguishable
  // from zero.
  double roundingBound(double u) const {
    const double a = std::abs(u);
    return 8.0 * kEpsilon *
           ((((a + std::abs(b)) * a + std::abs(c)) * a + std::abs(d)) * a + std::abs(e));
  }
};

// q on [u0, u0 + w] in the Bernstein basis of degree 4, x = (u - u0) / w: q is a convex
// combination of the control values, so all of one sign rules out a root, and the number of
// sign changes bounds the number of roots (Descartes' rule for the Bernstein basis).
struct Piece {
  double beta[5];
  double u0, w;
};

Piece bernstein(const Quartic& q, double u0, double w) {
  // Taylor coefficients at u0, scaled by w^k. At u0 = 0, where every ray's search begins,
  // they are q's own: the same values without Horner's chain of dependent operations.
  double a0 = q.e, a1 = q.d * w, a2 = q.c * w * w, a3 = q.b * w * w * w;
  if (u0 != 0.0) {
    a0 = q.value(u0);
    a1 = (((4.0 * u0 + 3.0 * q.b) * u0 + 2.0 * q.c) * u0 + q.d) * w;
    a2 = ((6.0 * u0 + 3.0 * q.b) * u0 + q.c) * w * w;
    a3 = (4.0 * u0 + q.b) * w * w * w;
  }
  const double a4 = w * w * w * w;
  return {{a0, a0 + 0.25 * a1, a0 + 0.5 * a1 + a2 / 6.0, a0 + 0.75 * a1 + 0.5 * a2 + 0.25 * a3,
           a0 + a1 + a2 + a3 + a4},
          u0,
          w};
}

// de Casteljau at x = 1/2: the two halves.
void split(const Piece p, Piece& left, Piece& right) {  // p by value: left may alias it
  const double* b = p.beta;
  const double m0 = 0.5 * (b[0] + b[1]), m1 = 0.5 * (b[1] + b[2]), m2 = 0.5 * (b[2] + b[3]),
               m3 = 0.5 * (b[3] + b[4]);
  const double n0 = 0.5 * (m0 + m1), n1 = 0.5 * (m1 + m2), n2 = 0.5 * (m2 + m3);
  const double o0 = 0.5 * (n0 + n1), o1 = 0.5 * (n1 + n2);
  const double mid = 0.5 * (o0 + o1);
  const double half = 0.5 * p.w;
  left = {{b[0], m0, n0, o0, mid}, p.u0, half};
  right = {{mid, o1, n2, m3, b[4]}, p.u0 + half, half};
}

// Where the first root of q lies: in [lo, hi], q having the sign of the ray's start
// (`outside`: q > 0 there) at lo and the other at hi; or, for a touch (a double root within
// rounding), exactly at lo = hi. `isolated`: [lo, hi] is a piece with one sign change, whose
// control values are `beta`.
struct Bracket {
  double lo, hi;
  bool outside;
  bool isolated;
  double beta[5];
};

// The first root of q in [u0, u0 + w] (q's roots are the ray's crossings of the torus in
// order along it, so this is the first hit). Bernstein subdivision, left half first: a piece
// whose control values are all of one sign (beyond the rounding of q, `tolerance`) holds no
// root, and has the sign q has at u0, since the pieces before it were ruled out too; one
// with a single sign change holds exactly one; others are halved. A piece down to a
// millionth of the interval that still cannot be decided holds a cluster of roots (a ray
// near tangency): the quadratic model of q around its extremum there decides, as the
// polynomial solver does for clustered roots: one double root if the extremum is zero within
// Horner's rounding, a crossing if it has the other sign, none otherwise.
bool firstRoot(const Quartic& q, double u0, double w, Bracket& bracket) {
  const double tolerance = q.roundingBound(std::max(std::abs(u0), std::abs(u0 + w)));
  const double smallest = 1e-6 * w;
  Piece stack[64];
  int depth = 0;
  Piece piece = bernstein(q, u0, w);
  const bool outside = piece.beta[0] > 0.0;
  const double sign = outside ? 1.0 : -1.0;
  for (;;) {
    const double* beta = piece.beta;
    // Counted without branches: which way each control value falls is unpredictable.
    int same = 0, other = 0, changes = 0;
    bool previous = true;
    for (int i = 0; i < 5; ++i) {
      const double v = sign * beta[i];  // > 0 on the start's side
      const bool here = v > tolerance;
      same += here;
      other += v < -tolerance;
      changes += here != previous;
      previous = here;
    }
    const double lo = piece.u0, hi = piece.u0 + piece.w;
    bool next = false;  // this piece has no root: go on with the next one
    // (Changes are counted as if every value were certain; they are used only when it is.)
    if (same == 5) {
      next = true;
    } else if (same + other == 5 && changes == 1) {
      bracket = {lo, hi, outside, true, {beta[0], beta[1], beta[2], beta[3], beta[4]}};
      return true;
    } else if (piece.w <= smallest || depth == 64) {
      if (sign * beta[4] < -tolerance) {  // crossed by the end of the piece
        bracket = {lo, hi, outside, false, {}};
        return true;
      }
      // Newton on q' toward the extremum, from the middle of the piece.
      double m = 0.5 * (lo + hi), value = 0.0, d1 = 0.0, d2 = 0.0;
      for (int k = 0; k < 3; ++k) {
        value = q.value(m);
        d1 = ((4.0 * m + 3.0 * q.b) * m + 2.0 * q.c) * m + q.d;
        d2 = (12.0 * m + 6.0 * q.b) * m + 2.0 * q.c;
        if (k == 2 || !(std::abs(d1) <= std::abs(d2) * piece.w)) break;
        m -= d1 / d2;
      }
      const double vertex = m - d1 / d2;
      const double extremum = value - 0.5 * d1 * d1 / d2;
      if (vertex >= lo - 0.5 * piece.w && vertex <= hi + 0.5 * piece.w) {
        if (std::abs(extremum) <= q.roundingBound(vertex)) {
          bracket = {vertex, vertex, outside, false, {}};
          return true;
        }
        if (sign * extremum < 0.0) {  // dips through zero: the first of the two roots
          bracket = {lo, std::max(lo, std::min(vertex, hi)), outside, false, {}};
          return true;
        }
      }
      next = true;
    } else {
      split(piece, piece, stack[depth]);
      ++depth;
    }
    if (next) {
      if (depth == 0) return false;
      piece = stack[--depth];
    }
  }
}

// The root in a bracket: Halley's method (Newton's (6.35) with q'' added, cubic convergence)
// from the control polygon's crossing, kept inside the bracket by bisecting where a step would
// leave it. It stops once the error its last step leaves (estimated below) is under 2e-13 of
// the torus's size, without the extra step that would only confirm it.
double solveInBracket(const Quartic& q, const Bracket& bracket, double scale) {
  if (bracket.lo == bracket.hi) return bracket.lo;
  double lo = bracket.lo, hi = bracket.hi;
  double u = 0.5 * (lo + hi);
  if (bracket.isolated) {
    // The control polygon's crossing of zero, which subdivision brings to q's root
    // quadratically: closer than the chord's.
    const double* beta = bracket.beta;
    for (int i = 0; i < 4; ++i) {
      if ((beta[i] > 0.0) != (beta[i + 1] > 0.0)) {
        u = lo + 0.25 * (i + beta[i] / (beta[i] - beta[i + 1])) * (hi - lo);
        break;
      }
    }
    if (!(u > lo && u < hi)) u = 0.5 * (lo + hi);  // also NaN
  }
  const double tolerance = 2e-13 * scale;
  for (int i = 0; i < 100; ++i) {
    const double value = q.value(u);
    if (value == 0.0) return u;
    ((value > 0.0) == bracket.outside ? lo : hi) = u;
    const double slope = ((4.0 * u + 3.0 * q.b) * u + 2.0 * q.c) * u + q.d;
    const double curvature = (12.0 * u + 6.0 * q.b) * u + 2.0 * q.c;
    const double step = 2.0 * value * slope / (2.0 * slope * slope - value * curvature);  // Halley
    const double next = u - step;
    if (!(next > lo && next < hi)) {
      u = 0.5 * (lo + hi);
      if (!(lo < u && u < hi)) break;
      continue;
    }
    u = next;
    // Halley's error after a step h is about (K^2 + |q'''/(6 q')|) |h|^3, K = |q''/(2 q')|:
    // times 4 q'^2, without a division.
    const double third = 24.0 * u + 6.0 * q.b;
    const double h = std::abs(step);
    if (h * h * h * (curvature * curvature + (2.0 / 3.0) * std::abs(third * slope)) <=
        4.0 * tolerance * slope * slope) {
      break;
    }
  }
  return u;
}

// The ray clipped to the bounds and the quartic along it, or false for a miss of the bounds.
struct Setup {
  Quartic q;
  double s0;         // the clipped interval [s0, s1] along the unit direction
  double uLow;       // roots at or below this are behind tMin (u = s - s0)
  double uHigh;      // s1 - s0
  double invLength;  // 1 / |V|
  Vec3 O, D;         // the quartic's origin S + s0 D and the unit direction
};

bool setUp(double r1, double rMinor, const Ray& ray, double tMin, double tMax, Setup& setup) {
  const Vec3& S = ray.origin;
  const double length2 = glm::dot(ray.direction, ray.direction);
  if (!(length2 > 0.0) || !(tMin < tMax)) return false;
  // Work along the unit direction D with s = t |V| (6.82 needs unit V); t = s / |V| at the end.
  const double invLength = 1.0 / std::sqrt(length2);
  const double length = length2 * invLength;
  const Vec3 D = ray.direction * invLength;
  const double outer = r1 + rMinor;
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
  const double zMax = rMinor + pad;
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
  const double R2 = r1 * r1;
  const double r2 = rMinor * rMinor;
  const double OD = glm::dot(O, D);
  const double OO = glm::dot(O, O);
  const double k = OO + R2 - r2;
  setup.q.b = 4.0 * OD;
  setup.q.c = 2.0 * k - 4.0 * R2 * (D.x * D.x + D.y * D.y) + 4.0 * OD * OD;
  setup.q.d = 8.0 * R2 * O.z * D.z + 4.0 * OD * (OO - R2 - r2);
  setup.q.e = k * k - 4.0 * R2 * (O.x * O.x + O.y * O.y);
  setup.s0 = s0;
  setup.uLow = tMin * length - s0;
  setup.uHigh = s1 - s0;
  setup.invLength = invLength;
  setup.O = O;
  setup.D = D;
  return true;
}

// The first root of the quartic above `previous` (a root the polish moved to tMin or below;
// -infinity at first) that can be a hit, by the torus's method: the book's closed forms
// (§6.2.5), which solve for all four roots, or the bracket of the first root in the clipped
// interval (docs/conventions.md, "The torus's first root").
bool nextRoot(TorusRoots roots, const Setup& setup, double outer, double previous, double& u) {
  const Quartic& q = setup.q;
  if (roots == TorusRoots::ClosedForm) {
    // Roots at or below uLow are behind tMin (the origin's own root for a secondary ray).
    return smallestQuarticRootAbove(q.b, q.c, q.d, q.e, std::max(setup.uLow, previous), u);
  }
  // Roots lie in the clipped interval [0, uHigh]; the origin's own root for a secondary ray
  // is at or below uLow <= 0.
  const double uStart = std::max(0.0, previous + 1e-6 * outer);
  if (!(uStart <= setup.uHigh)) return false;
  Bracket bracket;
  if (!firstRoot(q, uStart, setup.uHigh - uStart, bracket)) return false;
  u = solveInBracket(q, bracket, outer);
  return true;
}

}  // namespace

Torus::Torus(double majorRadius, double minorRadius, TorusRoots roots)
    : r1_(validMajor(majorRadius)), r2_(validMinor(majorRadius, minorRadius)), roots_(roots) {}

bool Torus::intersect(const Ray& ray, double tMin, double tMax, ShapeHit& hit) const {
  Setup setup;
  if (!setUp(r1_, r2_, ray, tMin, tMax, setup)) return false;
  const double outer = r1_ + r2_;
  const double r2 = r2_ * r2_;
  const Vec3& O = setup.O;
  const Vec3& D = setup.D;
  double previous = -std::numeric_limits<double>::infinity();
  for (int attempt = 0; attempt < 4; ++attempt) {
    double u = 0.0;
    if (!nextRoot(roots_, setup, outer, previous, u)) return false;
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
    const double t = (setup.s0 + u) * setup.invLength;
    if (!(t > tMin)) {  // the polish moved it to tMin or below: the next root
      previous = root;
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

bool Torus::occluded(const Ray& ray, double tMin, double tMax) const {
  ShapeHit hit;
  // The closed forms give every root at once: nothing is saved by stopping early.
  if (roots_ == TorusRoots::ClosedForm) return intersect(ray, tMin, tMax, hit);
  Setup setup;
  if (!setUp(r1_, r2_, ray, tMin, tMax, setup)) return false;
  Bracket bracket;
  if (!firstRoot(setup.q, 0.0, setup.uHigh, bracket)) return false;
  // intersect() polishes the root in the bracket and moves it by at most a millionth of the
  // torus; a bracket that far inside (tMin, tMax) is a hit whatever the polish does.
  const double margin = 2e-6 * (r1_ + r2_);
  const double uMax = tMax / setup.invLength - setup.s0;
  if (bracket.lo - margin > setup.uLow && bracket.hi + margin < uMax) return true;
  return intersect(ray, tMin, tMax, hit);
}

SurfaceGeometry Torus::surfaceAt(const Ray& ray, const ShapeHit& hit, SurfaceDetail detail) const {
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
  if (detail == SurfaceDetail::Shading) return g;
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
