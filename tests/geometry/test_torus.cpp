#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <functional>
#include <limits>
#include <map>
#include <random>
#include <string>
#include <utility>

#include "geometry/shapes/torus.hpp"
#include "math/errors.hpp"

namespace crossray {
namespace {

constexpr double kEps = std::numeric_limits<double>::epsilon();

// The intersection tests run for both ways of finding the quartic's first root.
class TorusMethod : public ::testing::TestWithParam<TorusRoots> {};

INSTANTIATE_TEST_SUITE_P(Roots, TorusMethod,
                         ::testing::Values(TorusRoots::ClosedForm, TorusRoots::Bracketed),
                         [](const ::testing::TestParamInfo<TorusRoots>& roots) {
                           return roots.param == TorusRoots::ClosedForm ? "ClosedForm"
                                                                        : "Bracketed";
                         });

// --- Hand-computed cases -------------------------------------------------------------------

TEST(Torus, RejectsBadParameters) {
  EXPECT_THROW(Torus(0.0, 0.5), InputError);
  EXPECT_THROW(Torus(-1.0, 0.5), InputError);
  EXPECT_THROW(Torus(std::nan(""), 0.5), InputError);
  EXPECT_THROW(Torus(3.0, 0.0), InputError);
  EXPECT_THROW(Torus(3.0, -1.0), InputError);
  EXPECT_THROW(Torus(3.0, std::numeric_limits<double>::infinity()), InputError);
  EXPECT_THROW(Torus(3.0, 3.0), InputError);  // horn torus
  EXPECT_THROW(Torus(3.0, 4.0), InputError);  // spindle torus
  try {
    Torus(3.0, 4.0);
  } catch (const InputError& e) {
    const std::string message = e.what();
    EXPECT_NE(message.find("minorRadius"), std::string::npos) << message;
    EXPECT_NE(message.find("majorRadius"), std::string::npos) << message;
    EXPECT_NE(message.find('4'), std::string::npos) << message;
  }
  try {
    Torus(-2.0, 1.0);
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("majorRadius"), std::string::npos) << e.what();
  }
  EXPECT_NO_THROW(Torus(3.0, 2.999));
}

// Along the x axis from (10, 0, 0) towards the origin a torus with r1 = 3, r2 = 1 is crossed
// at x = 4, 2, -2, -4: t = 10 - (r1 + r2), 10 - (r1 - r2), 10 + (r1 - r2), 10 + (r1 + r2).
// These points are exact in binary and the roots come out within a few ulps of them.
TEST_P(TorusMethod, AlongTheXAxisHitsAllFourCrossingsInOrder) {
  const Torus torus(3.0, 1.0, GetParam());
  const Ray ray{Vec3(10, 0, 0), Vec3(-1, 0, 0)};
  const double expected[4] = {6.0, 8.0, 12.0, 14.0};
  const double normalX[4] = {1.0, -1.0, 1.0, -1.0};
  double tMin = 1e-9;
  for (int i = 0; i < 4; ++i) {
    ShapeHit hit;
    ASSERT_TRUE(torus.intersect(ray, tMin, kInfinity, hit)) << i;
    EXPECT_NEAR(hit.t, expected[i], 8 * kEps * 14) << i;
    const SurfaceGeometry g = torus.surface(ray, hit);
    EXPECT_NEAR(g.normal.x, normalX[i], 1e-12) << i;
    EXPECT_NEAR(g.normal.y, 0.0, 1e-12) << i;
    EXPECT_NEAR(g.normal.z, 0.0, 1e-12) << i;
    tMin = hit.t + 1e-9;
  }
  ShapeHit hit;
  EXPECT_FALSE(torus.intersect(ray, tMin, kInfinity, hit));
  // tMax cuts off: the first crossing is at 6.
  EXPECT_FALSE(torus.intersect(ray, 1e-9, 5.9, hit));
}

TEST_P(TorusMethod, ParameterIsInTheRaysOwnUnits) {
  // A non-unit direction (object-space rays are not renormalized, 6.51): t halves.
  const Torus torus(3.0, 1.0, GetParam());
  ShapeHit hit;
  ASSERT_TRUE(torus.intersect({Vec3(10, 0, 0), Vec3(-2, 0, 0)}, 1e-9, kInfinity, hit));
  EXPECT_NEAR(hit.t, 3.0, 8 * kEps * 3);
  ASSERT_TRUE(torus.intersect({Vec3(10, 0, 0), Vec3(-1e-3, 0, 0)}, 1e-9, kInfinity, hit));
  EXPECT_NEAR(hit.t, 6000.0, 8 * kEps * 6000);
}

TEST_P(TorusMethod, FromAboveOntoTheTopAndThroughTheHole) {
  const Torus torus(3.0, 1.0, GetParam());
  ShapeHit hit;
  // Straight down onto the top circle (rho = r1, z = r2): t = 10 - r2, normal +z.
  const Ray down{Vec3(3, 0, 10), Vec3(0, 0, -1)};
  ASSERT_TRUE(torus.intersect(down, 1e-9, kInfinity, hit));
  EXPECT_NEAR(hit.t, 9.0, 8 * kEps * 9);
  const SurfaceGeometry g = torus.surface(down, hit);
  EXPECT_NEAR(g.normal.z, 1.0, 1e-12);
  EXPECT_NEAR(g.uv.y, 0.25, 1e-12);  // v: a quarter turn from the outer equator
  EXPECT_NEAR(g.uv.x, 0.0, 1e-12);
  // Down the z axis through the hole (rho = 0 < r1 - r2): no hit.
  EXPECT_FALSE(torus.intersect({Vec3(0, 0, 10), Vec3(0, 0, -1)}, 1e-9, kInfinity, hit));
  // In the plane z = 0 through the hole, diagonally: hits the ring at rho = 4 first,
  // t = 10 sqrt(2) - 4.
  const Ray diagonal{Vec3(-10, -10, 0), Vec3(1, 1, 0) / std::sqrt(2.0)};
  ASSERT_TRUE(torus.intersect(diagonal, 1e-9, kInfinity, hit));
  EXPECT_NEAR(hit.t, 10 * std::sqrt(2.0) - 4.0, 1e-14 * 10);
  const SurfaceGeometry diagonalHit = torus.surface(diagonal, hit);
  EXPECT_NEAR(diagonalHit.uv.x, 0.625, 1e-12);  // atan2(-1, -1) = -3pi/4 -> u = 5/8
  EXPECT_NEAR(diagonalHit.uv.y, 0.0, 1e-12);    // on the outer equator
}

// A ray parallel to the y axis at x = r1, z = r2 - delta passes just under the top circle.
// Its distance from the tube's centre circle is sqrt((rho - r1)^2 + z^2), so it is inside
// the tube while rho - r1 < sqrt(2 delta - delta^2), i.e. it enters at
// rho = r1 + sqrt(2 delta - delta^2), t = 10 - sqrt(rho^2 - r1^2). The top circle is where
// the torus's Gaussian curvature vanishes: the contact is of fourth order, so the quartic
// has four clustered roots there, the hardest tangent case. At z = r2 + delta: a miss.
TEST_P(TorusMethod, GrazingTheTopCircleOfZeroCurvature) {
  const Torus torus(3.0, 1.0, GetParam());
  for (double delta : {1e-2, 1e-4, 1e-6, 1e-8, 1e-10, 1e-11}) {
    const double z = 1.0 - delta;
    const Ray ray{Vec3(3, -10, z), Vec3(0, 1, 0)};
    ShapeHit hit;
    ASSERT_TRUE(torus.intersect(ray, 1e-9, kInfinity, hit)) << delta;
    const long double exact = 1.0L - z;  // the delta the double z really has
    const long double rho = 3.0L + std::sqrt(2.0L * exact - exact * exact);
    const long double y = std::sqrt(rho * rho - 9.0L);
    // The signed distance grows along the ray at about y^3 / 18 there, so a root accurate
    // to 64 eps (r1 + r2) in distance is accurate to that over y^3 / 18 in t.
    const double tolerance = static_cast<double>(64 * kEps * 4 / (y * y * y / 18));
    EXPECT_NEAR(hit.t, static_cast<double>(10.0L - y), tolerance) << delta;
    EXPECT_FALSE(torus.intersect({Vec3(3, -10, 1.0 + delta), Vec3(0, 1, 0)}, 1e-9, kInfinity, hit))
        << delta;
  }
}

TEST_P(TorusMethod, RayFromInsideTheTubeFindsTheExit) {
  const Torus torus(3.0, 1.0, GetParam());
  ShapeHit hit;
  // From the tube's centre circle every direction in the tube's cross-section exits at 1.
  for (const Vec3 d : {Vec3(1, 0, 0), Vec3(-1, 0, 0), Vec3(0, 0, 1), Vec3(0.6, 0, -0.8)}) {
    const Ray ray{Vec3(3, 0, 0), d};
    ASSERT_TRUE(torus.intersect(ray, 1e-9, kInfinity, hit)) << d.x << " " << d.z;
    EXPECT_NEAR(hit.t, 1.0, 8 * kEps);
    const SurfaceGeometry g = torus.surface(ray, hit);
    EXPECT_NEAR(glm::dot(g.normal, d), 1.0, 1e-12);  // leaving: normal along the ray
  }
  // Along the ring's tangent (0, 1, 0) from (3, 0, 0): exits where rho^2 = 9 + t^2 = 16.
  ASSERT_TRUE(torus.intersect({Vec3(3, 0, 0), Vec3(0, 1, 0)}, 1e-9, kInfinity, hit));
  EXPECT_NEAR(hit.t, std::sqrt(7.0), 8 * kEps * 3);
}

TEST_P(TorusMethod, RayStartingOnTheSurfaceDoesNotReHitItself) {
  const Torus torus(3.0, 1.0, GetParam());
  ShapeHit hit;
  // From (4, 0, 0) into the tube: the exit at (2, 0, 0), not the origin's own root at 0.
  ASSERT_TRUE(torus.intersect({Vec3(4, 0, 0), Vec3(-1, 0, 0)}, 1e-9, kInfinity, hit));
  EXPECT_NEAR(hit.t, 2.0, 8 * kEps * 2);
  // Outward from (4, 0, 0): nothing else on that ray.
  EXPECT_FALSE(torus.intersect({Vec3(4, 0, 0), Vec3(1, 0, 0)}, 1e-9, kInfinity, hit));
  // Outward and up from the top: nothing; down through the tube: exit at z = -1.
  EXPECT_FALSE(torus.intersect({Vec3(3, 0, 1), Vec3(0, 0, 1)}, 1e-9, kInfinity, hit));
  ASSERT_TRUE(torus.intersect({Vec3(3, 0, 1), Vec3(0, 0, -1)}, 1e-9, kInfinity, hit));
  EXPECT_NEAR(hit.t, 2.0, 8 * kEps * 2);
}

// --- Geometry in long double, independent of the quartic --------------------------------------

using LD = long double;

struct LVec {
  LD x, y, z;
};
LVec operator+(LVec a, LVec b) { return {a.x + b.x, a.y + b.y, a.z + b.z}; }
LVec operator-(LVec a, LVec b) { return {a.x - b.x, a.y - b.y, a.z - b.z}; }
LVec operator*(LD s, LVec a) { return {s * a.x, s * a.y, s * a.z}; }
LD dot(LVec a, LVec b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
LVec toL(const Vec3& v) { return {v.x, v.y, v.z}; }

// The torus as the set of points within r2 of the centre circle (6.75-6.76): its signed
// distance, 1-Lipschitz, and the gradient of the implicit function (6.78).
struct TorusGeometry {
  LD R, r;

  struct Distance {
    LD signedDistance;  // distance to the centre circle minus r
    LVec gradient;      // unit gradient of the signed distance (zero on the axis)
    LD rho;             // distance from the z axis
  };
  Distance at(LVec p) const {
    const LD rho = std::sqrt(p.x * p.x + p.y * p.y);
    const LD w = rho - R;
    const LD distance = std::sqrt(w * w + p.z * p.z);
    LVec g{0, 0, 0};
    if (rho > 0 && distance > 0) g = (1 / distance) * LVec{w * p.x / rho, w * p.y / rho, p.z};
    return {distance - r, g, rho};
  }
  // f of (6.78) and its gradient.
  LD implicit(LVec p) const {
    const LD k = dot(p, p) + R * R - r * r;
    return k * k - 4 * R * R * (p.x * p.x + p.y * p.y);
  }
  LVec implicitGradient(LVec p) const {
    const LD k = dot(p, p) + R * R - r * r;
    return LVec{4 * k * p.x - 8 * R * R * p.x, 4 * k * p.y - 8 * R * R * p.y, 4 * k * p.z};
  }
  // First-order distance of p from the surface, |f| / |grad f|.
  LD residual(LVec p) const {
    const LVec g = implicitGradient(p);
    return std::fabs(implicit(p)) / std::sqrt(dot(g, g));
  }
};

// The oracle: the first crossing of a ray with the torus, found by marching along the ray
// with steps that provably cannot pass a surface, then bisection. Outside the torus a step
// may be as long as the signed distance (it is 1-Lipschitz), or longer where a second-order
// bound allows: along a unit direction the distance to the centre circle has second
// derivative at most 1/d + 1/rho (d the distance, rho the distance from the axis), so
// sd(s + h) >= sd + sd' h - K h^2 / 2 with K = 1/r2 + 2/rho on a step of at most rho/2; the
// step stops short of that bound's first zero. This makes grazing rays cheap (steps of
// sqrt(sd r2) instead of sd) without giving up the guarantee. Inside, steps are |sd|.
// Everything is in long double (64-bit mantissa), so the oracle's own rounding is ~2000x
// below the solver's.
struct Crossing {
  bool hit = false;
  LD s = 0;  // along the unit direction
  bool unresolved = false;
};

class Oracle {
 public:
  explicit Oracle(const TorusGeometry& geometry) : geo_(geometry) {}

  // The first crossing in (sStart, sEnd) of S + s D, |D| = 1.
  Crossing march(LVec S, LVec D, LD sStart, LD sEnd) const {
    const LD scale = geo_.R + geo_.r;
    const LD contact = 1e-15L * scale;  // closer than this counts as on the surface
    Crossing out;
    LD s = sStart;
    // Which side the march is on. An origin on the surface counts as being on the side it
    // is heading into (its own root is excluded by tMin).
    const auto first = geo_.at(S + s * D);
    bool outside = std::fabs(first.signedDistance) > contact ? first.signedDistance > 0
                                                             : dot(first.gradient, D) > 0;
    for (int iteration = 0; iteration < 200000; ++iteration) {
      if (!(s < sEnd)) return out;
      const auto d = geo_.at(S + s * D);
      const LD slope = dot(d.gradient, D);
      const LD side = outside ? d.signedDistance : -d.signedDistance;  // > 0 on our side
      if (side <= contact) {
        // At the surface: a crossing if a point just ahead is on the other side.
        const LD approach = outside ? -slope : slope;  // > 0 when heading through
        const LD ahead = s + 4 * contact / std::max(approach, 1e-6L) + contact;
        const LD aheadDistance = geo_.at(S + ahead * D).signedDistance;
        if (ahead < sEnd && (outside ? aheadDistance < 0 : aheadDistance > 0)) {
          out.hit = true;
          out.s = bisect(S, D, s, ahead, outside);
          return out;
        }
        s = ahead;  // a touch; a chord shorter than this is below any resolution we claim
        continue;
      }
      LD step = side;  // the ball of radius |sd| lies on our side
      if (outside && d.rho > 0) {
        const LD K = 1 / geo_.r + 2 / d.rho;
        const LD quadratic = (slope + std::sqrt(slope * slope + 2 * K * side)) / K * (1 - 1e-12L);
        step = std::max(step, std::min(quadratic, d.rho / 2));
      }
      s += step;
    }
    out.unresolved = true;
    return out;
  }

 private:
  // The crossing in [lo, hi], lo on the side `outside` says, hi on the other.
  LD bisect(LVec S, LVec D, LD lo, LD hi, bool outside) const {
    for (int i = 0; i < 100; ++i) {
      const LD mid = 0.5L * (lo + hi);
      if (mid <= lo || mid >= hi) break;
      const bool midOutside = geo_.at(S + mid * D).signedDistance > 0;
      (midOutside == outside ? lo : hi) = mid;
    }
    return 0.5L * (lo + hi);
  }

  TorusGeometry geo_;
};

// How far the segment S + s D, s in [s0, s1], misses the solid torus (negative: how deep
// it goes): min over the centre circle C(phi) of the distance to the segment, minus r2.
// Densely sampled in phi, then refined by golden section around every sample that could
// hold the minimum. Used to judge disagreements (is the ray within the ambiguity band?).
LD segmentMargin(const TorusGeometry& geo, LVec S, LVec D, LD s0, LD s1) {
  const auto distance2 = [&](LD phi) {
    const LVec C{geo.R * std::cos(phi), geo.R * std::sin(phi), 0};
    const LD s = std::clamp(dot(C - S, D), s0, s1);
    const LVec q = S + s * D - C;
    return dot(q, q);
  };
  constexpr int kSamples = 4096;
  const LD step = 2 * 3.14159265358979323846264338327950288L / kSamples;
  static const auto table = [step] {
    std::array<std::pair<LD, LD>, kSamples> cs;
    for (int i = 0; i < kSamples; ++i) cs[i] = {std::cos(i * step), std::sin(i * step)};
    return cs;
  }();
  std::array<LD, kSamples> f;
  for (int i = 0; i < kSamples; ++i) {
    const LVec C{geo.R * table[i].first, geo.R * table[i].second, 0};
    const LD s = std::clamp(dot(C - S, D), s0, s1);
    const LVec q = S + s * D - C;
    f[i] = dot(q, q);
  }
  LD best = *std::min_element(f.begin(), f.end());
  for (int i = 0; i < kSamples; ++i) {
    const LD prev = f[(i + kSamples - 1) % kSamples], next = f[(i + 1) % kSamples];
    if (f[i] > prev || f[i] > next) continue;  // refine each sampled local minimum
    LD lo = (i - 1) * step, hi = (i + 1) * step;
    const LD g = 0.6180339887498948482L;
    LD a = hi - g * (hi - lo), b = lo + g * (hi - lo);
    LD fa = distance2(a), fb = distance2(b);
    for (int k = 0; k < 80; ++k) {
      if (fa < fb) {
        hi = b;
        b = a;
        fb = fa;
        a = hi - g * (hi - lo);
        fa = distance2(a);
      } else {
        lo = a;
        a = b;
        fa = fb;
        b = lo + g * (hi - lo);
        fb = distance2(b);
      }
    }
    best = std::min({best, fa, fb});
  }
  return std::sqrt(best) - geo.r;
}

// --- A million random rays --------------------------------------------------------------------
//
// Every ray's hit or miss is compared with the oracle; a disagreement counts as a
// misclassification unless the ray passes within the ambiguity band of tangency:
// |segmentMargin| <= kBand * (r1 + r2) = 1e-12 (r1 + r2). Rays that close are ambiguous in
// double precision itself: the ray's origin and the shift to the bounding sphere carry
// rounding of ~eps |S|, 2e-13 (r1 + r2) for origins 1000 radii away. (Probing with offsets
// down to 1e-15, the solver's first disagreements appear at margins of 1.0-1.5e-13
// (r1 + r2).) For hits, the solver's t must match the oracle's first crossing, and the hit
// point must lie on the surface: its normalized residual |f| / |grad f| of (6.78) in long
// double is bounded by kResidual (see below).

constexpr double kBand = 1e-12;

struct Stats {
  long rays = 0, hits = 0, misses = 0, ambiguous = 0, misclassified = 0, wrongT = 0,
       badResidual = 0, unresolved = 0;
  double worstResidual = 0.0;  // relative to r1 + r2 + |S|
  double worstT = 0.0;         // |s - s_oracle| / (r1 + r2)
  int reported = 0;
};

class RayCheck {
 public:
  RayCheck(const Torus& torus, Stats& stats)
      : torus_(torus),
        geo_{torus.majorRadius(), torus.minorRadius()},
        oracle_(geo_),
        stats_(stats) {}

  void check(const Ray& ray, double tMin, const char* family) {
    ++stats_.rays;
    ShapeHit hit;
    const bool solverHit = torus_.intersect(ray, tMin, kInfinity, hit);
    const LVec S = toL(ray.origin);
    const LD length = std::sqrt(dot(toL(ray.direction), toL(ray.direction)));
    const LVec D = (1 / length) * toL(ray.direction);
    // The oracle marches within the bounding sphere only (no crossing exists outside it).
    const LD scale = geo_.R + geo_.r;
    const LD along = dot(S, D);
    const LVec foot = S - along * D;
    const LD chord2 = scale * scale * (1 + 1e-9L) - dot(foot, foot);
    Crossing crossing;
    const LD sStart = static_cast<LD>(tMin) * length;
    if (chord2 > 0) {
      const LD half = std::sqrt(chord2);
      const LD sEnd = -along + half;
      if (sEnd > sStart) crossing = oracle_.march(S, D, std::max(sStart, -along - half), sEnd);
    }
    if (crossing.unresolved) ++stats_.unresolved;
    const LD sizeAndOrigin = scale + std::sqrt(dot(S, S));
    if (solverHit != crossing.hit) {
      const LD margin = segmentMargin(geo_, S, D, sStart, sStart + 4 * sizeAndOrigin);
      if (std::fabs(margin) <= kBand * scale) {
        ++stats_.ambiguous;
      } else {
        ++stats_.misclassified;
        report(ray, tMin, family, solverHit ? "solver hit, oracle miss" : "solver miss, oracle hit",
               static_cast<double>(margin / scale), hit.t,
               static_cast<double>(crossing.s / length));
      }
      return;
    }
    if (!solverHit) {
      ++stats_.misses;
      return;
    }
    ++stats_.hits;
    const LD sSolver = static_cast<LD>(hit.t) * length;
    const double dt = static_cast<double>(std::fabs(sSolver - crossing.s) / scale);
    // 1e-6 (r1 + r2) is ten times below the shortest chord of a ray outside the band
    // (2 sqrt(2 kBand r2) ~ 3e-6 r2 for kBand = 1e-12) and far above the error of a root
    // (the worst, a near-tangent entry, is printed). A different crossing is excused only if
    // the ray before the later of the two crossings passes within the band of tangency:
    // then the earlier one is a touch that double precision cannot resolve.
    if (!(dt <= 1e-6)) {
      const LD later = std::max(sSolver, crossing.s) - 0.5e-6L * scale;
      const LD margin = segmentMargin(geo_, S, D, sStart, later);
      if (std::fabs(margin) <= kBand * scale) {
        ++stats_.ambiguous;
        return;
      }
      ++stats_.wrongT;
      report(ray, tMin, family, "t differs from the oracle's first crossing", dt, hit.t,
             static_cast<double>(crossing.s / length));
      return;
    }
    stats_.worstT = std::max(stats_.worstT, dt);
    const LD residual = geo_.residual(S + sSolver * D) / sizeAndOrigin;
    if (!(residual <= kResidual)) {
      // A tangent hit reported at the touching point is off the surface by up to the ray's
      // closest approach: within the band that is not an error.
      const LD margin = segmentMargin(geo_, S, D, sStart, sStart + 4 * sizeAndOrigin);
      if (std::fabs(margin) <= kBand * scale) {
        ++stats_.ambiguous;
        return;
      }
      ++stats_.badResidual;
      report(ray, tMin, family, "residual", static_cast<double>(residual), hit.t, 0.0);
    }
    stats_.worstResidual = std::max(stats_.worstResidual, static_cast<double>(residual));
  }

  // |f| / |grad f| at the hit, relative to r1 + r2 + |S|: the hit point S + t V is formed
  // from |S| and |t V| (<= |S| + 2 (r1 + r2) for rays that hit), each with relative rounding
  // eps/2, and the root itself is accurate to a few ulps of the torus's size; 4 eps covers
  // both (the worst seen, printed, is about 1.4 eps).
  static constexpr double kResidual = 4 * kEps;

 private:
  void report(const Ray& ray, double tMin, const char* family, const char* what, double value,
              double tSolver, double tOracle) {
    if (++stats_.reported > 10) return;
    ADD_FAILURE() << family << ": " << what << " (" << value << "), origin (" << ray.origin.x
                  << ", " << ray.origin.y << ", " << ray.origin.z << ") direction ("
                  << ray.direction.x << ", " << ray.direction.y << ", " << ray.direction.z
                  << ") tMin " << tMin << ", solver t " << tSolver << ", oracle t " << tOracle;
  }

  const Torus& torus_;
  TorusGeometry geo_;
  Oracle oracle_;
  Stats& stats_;
};

void printStats(const char* what, const Stats& s) {
  std::printf(
      "[   stats  ] %s: %ld rays, %ld hits, %ld misses, %ld ambiguous (within %.0e of tangency), "
      "%ld misclassified, %ld wrong t, worst |dt| %.2e, worst residual %.2e (x (r1+r2+|S|))\n",
      what, s.rays, s.hits, s.misses, s.ambiguous, kBand, s.misclassified, s.wrongT, s.worstT,
      s.worstResidual);
}

void expectClean(const Stats& s) {
  EXPECT_EQ(s.misclassified, 0);
  EXPECT_EQ(s.wrongT, 0);
  EXPECT_EQ(s.badResidual, 0);
  EXPECT_EQ(s.unresolved, 0);
}

class RandomRays {
 public:
  RandomRays(const Torus& torus, std::uint64_t seed)
      : R_(torus.majorRadius()), r_(torus.minorRadius()), rng_(seed) {}

  double uniform(double lo, double hi) {
    return std::uniform_real_distribution<double>(lo, hi)(rng_);
  }
  Vec3 unitVector() {
    const double z = uniform(-1, 1), phi = uniform(0, 2 * kPi), s = std::sqrt(1 - z * z);
    return {s * std::cos(phi), s * std::sin(phi), z};
  }
  // A direction of random length (object-space rays are not unit, 6.51).
  Vec3 scaled(const Vec3& unit) { return unit * std::pow(10.0, uniform(-2, 2)); }
  Vec3 inBox() {
    const double outer = R_ + r_;
    return {uniform(-outer, outer), uniform(-outer, outer), uniform(-r_, r_)};
  }
  // A point on the surface and its outward normal (6.75: the parametrization of the tube).
  std::pair<Vec3, Vec3> onSurface() {
    const double phi = uniform(0, 2 * kPi), theta = uniform(0, 2 * kPi);
    const Vec3 n(std::cos(theta) * std::cos(phi), std::cos(theta) * std::sin(phi), std::sin(theta));
    const double ring = R_ + r_ * std::cos(theta);
    return {Vec3(ring * std::cos(phi), ring * std::sin(phi), r_ * std::sin(theta)), n};
  }

  // From a distance of `distance` (r1 + r2) towards a point of the bounding box.
  Ray towardsTheBox(double distance) {
    const Vec3 origin = unitVector() * (distance * (R_ + r_));
    return {origin, scaled(glm::normalize(inBox() - origin))};
  }
  // A tangent line at a random surface point, pushed off along the normal by a signed
  // offset of 1e-12 .. 1e-2 (r1 + r2) (log-uniform), from `distance` (r1 + r2) away.
  Ray grazing(double distance) {
    auto [q, n] = onSurface();
    Vec3 t = glm::cross(n, unitVector());
    t = glm::normalize(t);
    const double offset =
        (uniform(0, 1) < 0.5 ? -1 : 1) * std::pow(10.0, uniform(-12, -2)) * (R_ + r_);
    const Vec3 p = q + offset * n;
    return {p - t * (distance * (R_ + r_)), scaled(t)};
  }
  // Through the hole: towards a point within rho < r1 - r2, |z| < r2.
  Ray throughTheHole(double distance) {
    const double a = uniform(0, 2 * kPi), rho = (R_ - r_) * std::sqrt(uniform(0, 1));
    const Vec3 target(rho * std::cos(a), rho * std::sin(a), uniform(-r_, r_));
    const Vec3 origin = unitVector() * (distance * (R_ + r_));
    return {origin, scaled(glm::normalize(target - origin))};
  }
  // Perpendicular to the axis (q = 0 after the shift when through the axis), or along it.
  Ray special(double distance) {
    const int kind = static_cast<int>(uniform(0, 3));
    const double a = uniform(0, 2 * kPi);
    if (kind == 0) {  // in a plane z = const, towards a point of the box at that height
      const Vec3 target = inBox();
      const Vec3 origin(distance * (R_ + r_) * std::cos(a), distance * (R_ + r_) * std::sin(a),
                        target.z);
      return {origin, scaled(glm::normalize(target - origin))};
    }
    if (kind == 1) {  // through the axis in a plane z = const
      const Vec3 origin(distance * (R_ + r_) * std::cos(a), distance * (R_ + r_) * std::sin(a),
                        uniform(-r_, r_));
      return {origin, scaled(Vec3(-origin.x, -origin.y, 0.0))};
    }
    const double rho = uniform(0, R_ + r_);  // parallel to the axis
    return {Vec3(rho * std::cos(a), rho * std::sin(a), distance * (R_ + r_)),
            scaled(Vec3(0, 0, -1))};
  }

 private:
  double R_, r_;
  std::mt19937_64 rng_;
};

TEST_P(TorusMethod, MillionRandomRaysAgreeWithTheOracle) {
  // Two shapes: a fat torus and a thin ring. Each ray starts outside the bounding sphere.
  const std::pair<double, double> shapes[2] = {{3.0, 1.0}, {1.0, 0.05}};
  Stats all;
  for (const auto& [r1, r2] : shapes) {
    const Torus torus(r1, r2, GetParam());
    RandomRays random(torus, 0x70125u + static_cast<std::uint64_t>(r2 * 1000));
    struct Family {
      const char* name;
      int count;
      std::function<Ray()> make;
    };
    const Family families[] = {
        {"near (2-5 radii)", 100000, [&] { return random.towardsTheBox(random.uniform(2, 5)); }},
        {"far (1000 radii)", 80000, [&] { return random.towardsTheBox(1000); }},
        {"grazing, near", 100000, [&] { return random.grazing(random.uniform(2, 5)); }},
        {"grazing, far", 100000, [&] { return random.grazing(1000); }},
        {"through the hole", 60000, [&] { return random.throughTheHole(random.uniform(2, 1000)); }},
        {"axis-aligned", 60000, [&] { return random.special(random.uniform(2, 1000)); }},
    };
    for (const Family& family : families) {
      Stats stats;
      RayCheck check(torus, stats);
      for (int i = 0; i < family.count; ++i) check.check(family.make(), 0.0, family.name);
      char title[96];
      std::snprintf(title, sizeof title, "r1 %g r2 %g, %s", r1, r2, family.name);
      printStats(title, stats);
      expectClean(stats);
      all.rays += stats.rays;
    }
  }
  EXPECT_GE(all.rays, 1000000);
}

// Rays from inside the tube (refraction) and from the surface (secondary rays, tMin > 0),
// judged by the same oracle. From the surface the direction is kept at least 3 degrees off
// the tangent plane: closer, the origin's own rounding (~eps r1) is ambiguous against tMin.
TEST_P(TorusMethod, RaysFromInsideAndFromTheSurfaceAgreeWithTheOracle) {
  for (const auto& [r1, r2] : {std::pair{3.0, 1.0}, std::pair{1.0, 0.05}}) {
    const Torus torus(r1, r2, GetParam());
    RandomRays random(torus, 0x1251deu + static_cast<std::uint64_t>(r2 * 1000));
    Stats inside, surface;
    RayCheck checkInside(torus, inside), checkSurface(torus, surface);
    for (int i = 0; i < 50000; ++i) {
      // Uniform in the tube: a point of the cross-section disc around a ring point.
      const double phi = random.uniform(0, 2 * kPi), a = random.uniform(0, 2 * kPi);
      const double rad = r2 * std::sqrt(random.uniform(0, 1)) * 0.999;
      const double ring = r1 + rad * std::cos(a);
      const Vec3 origin(ring * std::cos(phi), ring * std::sin(phi), rad * std::sin(a));
      checkInside.check({origin, random.scaled(random.unitVector())}, 0.0, "inside the tube");
    }
    for (int i = 0; i < 50000; ++i) {
      const auto [q, n] = random.onSurface();
      Vec3 d = random.unitVector();
      if (std::abs(glm::dot(d, n)) < std::sin(3.0 * kPi / 180.0)) continue;
      const Ray ray{q, random.scaled(d)};
      const double tMin = 1e-9 * (r1 + r2) / glm::length(ray.direction);
      checkSurface.check(ray, tMin, "from the surface");
      // No hit at all within a millionth of the torus's size: no self-intersection.
      ShapeHit hit;
      if (torus.intersect(ray, tMin, kInfinity, hit)) {
        EXPECT_GT(hit.t * glm::length(ray.direction), 1e-6 * (r1 + r2));
      }
    }
    printStats("inside the tube", inside);
    printStats("from the surface", surface);
    expectClean(inside);
    expectClean(surface);
    EXPECT_EQ(inside.misses + inside.ambiguous, 0);  // a closed shape: every ray exits
  }
}

// The normal is the normalized gradient of (6.78), evaluated in long double at the hit; it
// is unit length, perpendicular to dpdu, and the re-projected point lies on the surface.
// Tolerances: the gradient 4 (|P|^2 + r1^2 - r2^2) P - 8 r1^2 (x, y, 0) cancels in its x and
// y parts to 8 r1 (rho - r1) (x, y) / rho, so its rounding is ~eps r1 / r2 relative to its
// length; 32 eps (1 + r1/r2) leaves room.
TEST_P(TorusMethod, NormalIsTheNormalizedGradient) {
  for (const auto& [r1, r2] : {std::pair{3.0, 1.0}, std::pair{1.0, 0.05}}) {
    const Torus torus(r1, r2, GetParam());
    const TorusGeometry geo{r1, r2};
    RandomRays random(torus, 0x404a1u + static_cast<std::uint64_t>(r2 * 1000));
    int checked = 0;
    for (int i = 0; i < 20000; ++i) {
      const Ray ray = random.towardsTheBox(random.uniform(2, 5));
      ShapeHit hit;
      if (!torus.intersect(ray, 0.0, kInfinity, hit)) continue;
      ++checked;
      const SurfaceGeometry g = torus.surface(ray, hit);
      const LVec p = toL(ray.origin) + static_cast<LD>(hit.t) * toL(ray.direction);
      const LVec grad = geo.implicitGradient(p);
      const LD length = std::sqrt(dot(grad, grad));
      const double tolerance = 32 * kEps * (1 + r1 / r2);
      EXPECT_NEAR(g.normal.x, static_cast<double>(grad.x / length), tolerance);
      EXPECT_NEAR(g.normal.y, static_cast<double>(grad.y / length), tolerance);
      EXPECT_NEAR(g.normal.z, static_cast<double>(grad.z / length), tolerance);
      EXPECT_NEAR(glm::length(g.normal), 1.0, 4 * kEps);
      EXPECT_NEAR(glm::length(g.dpdu), 1.0, 4 * kEps);
      EXPECT_NEAR(glm::dot(g.dpdu, g.normal), 0.0, tolerance);
      EXPECT_LE(static_cast<double>(geo.residual(toL(g.point))), 4 * kEps * (r1 + r2));
      // uv: the parametrization at (u, v) reproduces the point.
      const double phi = 2 * kPi * g.uv.x, theta = 2 * kPi * g.uv.y;
      const double ring = r1 + r2 * std::cos(theta);
      const Vec3 fromUv(ring * std::cos(phi), ring * std::sin(phi), r2 * std::sin(theta));
      EXPECT_LE(glm::length(fromUv - g.point), 1e-12 * (r1 + r2));
      EXPECT_GE(g.uv.x, 0.0);
      EXPECT_LT(g.uv.x, 1.0);
      EXPECT_GE(g.uv.y, 0.0);
      EXPECT_LT(g.uv.y, 1.0);
    }
    EXPECT_GT(checked, 5000);
  }
}

TEST(Torus, Bounds) {
  const Bounds3 b = Torus(3.0, 1.0).bounds();
  EXPECT_EQ(b.lower, Vec3(-4, -4, -1));
  EXPECT_EQ(b.upper, Vec3(4, 4, 1));
}

// Tessellation per the Shape contract: 4n segments around the ring and around the tube,
// vertices on the surface with analytic unit normals, seams bit-identical, closed and
// wound counter-clockwise seen from outside (7.23).
TEST(Torus, TessellationLiesOnTheSurfaceAndIsWatertight) {
  for (const auto& [r1, r2] : {std::pair{3.0, 1.0}, std::pair{1.0, 0.05}}) {
    const Torus torus(r1, r2);
    const TorusGeometry geo{r1, r2};
    for (int level : {1, 2, 7}) {
      const TriangleMesh mesh = torus.tessellate(level);
      const int n = 4 * level;
      ASSERT_EQ(mesh.positions.size(), static_cast<std::size_t>((n + 1) * (n + 1)));
      ASSERT_EQ(mesh.triangleCount(), static_cast<std::size_t>(2 * n * n));
      ASSERT_EQ(mesh.normals.size(), mesh.positions.size());
      ASSERT_EQ(mesh.uvs.size(), mesh.positions.size());
      const Bounds3 bounds = torus.bounds();
      for (std::size_t i = 0; i < mesh.positions.size(); ++i) {
        const Vec3& p = mesh.positions[i];
        // On the surface to rounding: cos and sin are accurate to an ulp.
        EXPECT_LE(static_cast<double>(geo.residual(toL(p))), 4 * kEps * (r1 + r2));
        EXPECT_NEAR(glm::length(mesh.normals[i]), 1.0, 4 * kEps);
        const LVec grad = geo.implicitGradient(toL(p));
        const LD length = std::sqrt(dot(grad, grad));
        EXPECT_NEAR(mesh.normals[i].x, static_cast<double>(grad.x / length), 1e-13 * r1 / r2);
        EXPECT_NEAR(mesh.normals[i].y, static_cast<double>(grad.y / length), 1e-13 * r1 / r2);
        EXPECT_NEAR(mesh.normals[i].z, static_cast<double>(grad.z / length), 1e-13 * r1 / r2);
        EXPECT_TRUE(glm::all(glm::greaterThanEqual(p, bounds.lower - 1e-15 * (r1 + r2))));
        EXPECT_TRUE(glm::all(glm::lessThanEqual(p, bounds.upper + 1e-15 * (r1 + r2))));
      }
      // Seams: column n repeats column 0 and row n repeats row 0, bit for bit.
      for (int k = 0; k <= n; ++k) {
        EXPECT_EQ(mesh.positions[k * (n + 1) + n], mesh.positions[k * (n + 1)]);
        EXPECT_EQ(mesh.positions[n * (n + 1) + k], mesh.positions[k]);
      }
      // Watertight: with seam copies identified by position, every edge is shared by exactly
      // two triangles, traversed in opposite directions (consistent winding).
      std::map<std::pair<std::array<double, 3>, std::array<double, 3>>, int> edges;
      const auto key = [&](std::uint32_t i) {
        const Vec3& p = mesh.positions[i];
        return std::array<double, 3>{p.x, p.y, p.z};
      };
      for (const auto& tri : mesh.triangles) {
        for (int e = 0; e < 3; ++e) ++edges[{key(tri[e]), key(tri[(e + 1) % 3])}];
        const Vec3& p0 = mesh.positions[tri[0]];
        const Vec3 geometric = glm::cross(mesh.positions[tri[1]] - p0, mesh.positions[tri[2]] - p0);
        const Vec3 shading = mesh.normals[tri[0]] + mesh.normals[tri[1]] + mesh.normals[tri[2]];
        EXPECT_GT(glm::dot(geometric, shading), 0.0);  // counter-clockwise from outside
      }
      for (const auto& [edge, count] : edges) {
        EXPECT_EQ(count, 1);
        const auto reverse = edges.find({edge.second, edge.first});
        EXPECT_TRUE(reverse != edges.end() && reverse->second == 1);
      }
      EXPECT_EQ(edges.size(), static_cast<std::size_t>(6 * n * n));
    }
  }
  EXPECT_EQ(Torus(3.0, 1.0).tessellate(0).triangleCount(), 32u);  // level clamps to 1
}

TEST_P(TorusMethod, OccludedMatchesIntersect) {
  const Torus torus(3.0, 1.0, GetParam());
  EXPECT_TRUE(torus.occluded({Vec3(10, 0, 0), Vec3(-1, 0, 0)}, 1e-9, kInfinity));
  EXPECT_FALSE(torus.occluded({Vec3(10, 0, 0), Vec3(-1, 0, 0)}, 1e-9, 5.0));
  EXPECT_FALSE(torus.occluded({Vec3(0, 0, 10), Vec3(0, 0, -1)}, 1e-9, kInfinity));
}

// The two ways of finding the first root give the same hit or miss on every ray of the
// oracle test's families and from the surface, and the same t to within the tolerance of
// docs/conventions.md ("The torus's first root"): 1e-8 (r1 + r2) along the unit direction.
// occluded() agrees with intersect() for both.
TEST(Torus, ClosedFormAndBracketedRootsAgree) {
  for (const auto& [r1, r2] : {std::pair{3.0, 1.0}, std::pair{1.0, 0.05}}) {
    const Torus closed(r1, r2, TorusRoots::ClosedForm), bracketed(r1, r2, TorusRoots::Bracketed);
    RandomRays random(closed, 0xa9ee5u + static_cast<std::uint64_t>(r2 * 1000));
    const std::function<Ray()> families[] = {
        [&] { return random.towardsTheBox(random.uniform(2, 5)); },
        [&] { return random.towardsTheBox(1000); },
        [&] { return random.grazing(random.uniform(2, 5)); },
        [&] { return random.grazing(1000); },
        [&] { return random.throughTheHole(random.uniform(2, 1000)); },
        [&] { return random.special(random.uniform(2, 1000)); },
    };
    int hits = 0, rays = 0, disagreements = 0;
    double largest = 0.0;  // the largest |t difference| along the unit direction / (r1 + r2)
    const auto compare = [&](const Ray& ray, double tMin) {
      ShapeHit a, b;
      const bool hitA = closed.intersect(ray, tMin, kInfinity, a);
      const bool hitB = bracketed.intersect(ray, tMin, kInfinity, b);
      ++rays;
      disagreements += hitA != hitB;
      disagreements += closed.occluded(ray, tMin, kInfinity) != hitA;
      disagreements += bracketed.occluded(ray, tMin, kInfinity) != hitB;
      if (hitA && hitB) {
        ++hits;
        largest = std::max(largest, std::abs(a.t - b.t) * glm::length(ray.direction) / (r1 + r2));
      }
    };
    for (const auto& family : families) {
      for (int i = 0; i < 20000; ++i) compare(family(), 0.0);
    }
    for (int i = 0; i < 20000; ++i) {
      const auto [q, n] = random.onSurface();
      const Vec3 d = random.unitVector();
      if (std::abs(glm::dot(d, n)) < std::sin(3.0 * kPi / 180.0)) continue;
      const Ray ray{q, random.scaled(d)};
      compare(ray, 1e-9 * (r1 + r2) / glm::length(ray.direction));
    }
    std::printf("r1 %g r2 %g: %d rays, %d hits, largest t difference %.3g (r1 + r2)\n", r1, r2,
                rays, hits, largest);
    EXPECT_EQ(disagreements, 0);
    EXPECT_GT(hits, rays / 4);
    EXPECT_LE(largest, 1e-8);
  }
}

}  // namespace
}  // namespace crossray
