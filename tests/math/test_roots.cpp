#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include "math/roots.hpp"

namespace crossray {
namespace {

constexpr double kEps = std::numeric_limits<double>::epsilon();

std::vector<double> quadratic(double a, double b, double c) {
  double r[2];
  const int n = solveQuadratic(a, b, c, r);
  return {r, r + n};
}
std::vector<double> cubic(double a, double b, double c, double d) {
  double r[3];
  const int n = solveCubic(a, b, c, d, r);
  return {r, r + n};
}
std::vector<double> quartic(double a, double b, double c, double d, double e) {
  double r[4];
  const int n = solveQuartic(a, b, c, d, e, r);
  return {r, r + n};
}

// Roots of small integer polynomials are recovered to a few ulps: the closed forms round a
// handful of times and the Newton polish then lands within Horner's rounding of the root.
constexpr double kFewUlps = 8.0 * kEps;

void expectRoots(const std::vector<double>& got, const std::vector<double>& want,
                 double relTolerance) {
  ASSERT_EQ(got.size(), want.size());
  for (std::size_t i = 0; i < want.size(); ++i) {
    EXPECT_NEAR(got[i], want[i], relTolerance * std::max(1.0, std::abs(want[i]))) << "root " << i;
  }
  EXPECT_TRUE(std::is_sorted(got.begin(), got.end()));
}

// --- Quadratic (6.2) -----------------------------------------------------------------------

TEST(SolveQuadratic, TwoRootsOneRootNone) {
  expectRoots(quadratic(1, -3, 2), {1, 2}, 0.0);  // exact in binary
  expectRoots(quadratic(1, -2, 1), {1}, 0.0);     // D = 0 (6.5): reported once
  expectRoots(quadratic(1, 0, 1), {}, 0.0);       // D < 0
  expectRoots(quadratic(-2, 0, 8), {-2, 2}, 0.0);
}

TEST(SolveQuadratic, NoCancellationForTheSmallRoot) {
  // t^2 + 1e8 t + 1: the textbook formula loses about half the digits of the root near
  // -1e-8; the c/q form gets it to an ulp (exact roots -1e-8 - 1e-24 and -1e8 + 1e-8).
  const auto r = quadratic(1, 1e8, 1);
  ASSERT_EQ(r.size(), 2u);
  EXPECT_NEAR(r[0], -1e8, 2 * kEps * 1e8);
  EXPECT_NEAR(r[1], -1e-8, 2 * kEps * 1e-8);
}

TEST(SolveQuadratic, DegenerateAndNonFiniteCoefficients) {
  expectRoots(quadratic(0, 2, -3), {1.5}, 0.0);  // linear
  expectRoots(quadratic(0, 0, 1), {}, 0.0);
  expectRoots(quadratic(0, 0, 0), {}, 0.0);
  expectRoots(quadratic(std::nan(""), 1, 1), {}, 0.0);
  expectRoots(quadratic(1, std::numeric_limits<double>::infinity(), 1), {}, 0.0);
  // Tiny leading coefficient: the stable form still gives both roots (-1e20 and -1).
  const auto r = quadratic(1e-20, 1, 1);
  ASSERT_EQ(r.size(), 2u);
  EXPECT_NEAR(r[0], -1e20, 2 * kEps * 1e20);
  EXPECT_NEAR(r[1], -1.0, 2 * kEps);
}

// --- Cubic (6.7-6.26) ---------------------------------------------------------------------

TEST(SolveCubic, ThreeDistinctRealRootsTrigonometricBranch) {
  expectRoots(cubic(1, -6, 11, -6), {1, 2, 3}, kFewUlps);
  expectRoots(cubic(2, -12, 22, -12), {1, 2, 3}, kFewUlps);  // divided by the leading coefficient
  expectRoots(cubic(1, 0, -7, 6), {-3, 1, 2}, kFewUlps);     // p' < 0 without a shift
}

TEST(SolveCubic, DoubleRootWhereDPrimeIsNotExactlyZero) {
  // A double root: t^3 - 4t^2 + 5t - 2 = (t-1)^2 (t-2) has D' = 0, but in double
  // D' evaluates to +1.4e-17, which the exact-zero test would send to the trigonometric
  // branch. The double root at 1 is reported once. Its copies scatter by ~sqrt(eps), so the
  // double root is only good to ~1e-8 (the conditioning of a double root, not the solver).
  const auto r = cubic(1, -4, 5, -2);
  ASSERT_EQ(r.size(), 2u);
  EXPECT_NEAR(r[0], 1.0, 1e-7);
  EXPECT_NEAR(r[1], 2.0, kFewUlps * 2);
  // Its mirror (t-1)(t-2)^2 rounds to D' = -1.0e-17 (the one-real-root side).
  const auto s = cubic(1, -5, 8, -4);
  ASSERT_EQ(s.size(), 2u);
  EXPECT_NEAR(s[0], 1.0, kFewUlps);
  EXPECT_NEAR(s[1], 2.0, 2e-7);
}

TEST(SolveCubic, OneRealRootUsesTheRealCubeRoot) {
  // t^3 + 8 = 0: pow(-8, 1/3) is NaN, cbrt gives -2.
  expectRoots(cubic(1, 0, 0, 8), {-2}, kFewUlps);
  expectRoots(cubic(1, 2, 1, 2), {-2}, kFewUlps);  // (t+2)(t^2+1)
  expectRoots(cubic(-1, 0, 0, -27), {-3}, kFewUlps);
  expectRoots(cubic(1, -3, 3, -1), {1}, 1e-5);  // triple root (t-1)^3, reported once
}

TEST(SolveCubic, DegenerateLeadingCoefficient) {
  expectRoots(cubic(0, 1, -3, 2), {1, 2}, 0.0);  // exactly a quadratic
  // 1e-12 t^3 + (t-1)(t-2): the t^3 term is negligible near 1 and 2 and adds one huge root
  // (the roots sum to -1e12, so it is -1e12 - 3 up to 1e-12 relative corrections).
  const auto r = cubic(1e-12, 1, -3, 2);
  ASSERT_EQ(r.size(), 3u);
  EXPECT_NEAR(r[0], -1e12 - 3.0, 1e-12 * 1e12);
  EXPECT_NEAR(r[1], 1.0 + 1e-12, 1e-15);  // p(1) = 1e-12, p'(1) = -1
  EXPECT_NEAR(r[2], 2.0 - 8e-12, 1e-14);  // p(2) = 8e-12, p'(2) = +1
  expectRoots(cubic(std::nan(""), 1, 1, 1), {}, 0.0);
}

// --- Quartic (6.27-6.33) -----------------------------------------------------------------

TEST(SolveQuartic, FourDistinctRoots) {
  expectRoots(quartic(1, -10, 35, -50, 24), {1, 2, 3, 4}, kFewUlps);
  expectRoots(quartic(-3, 30, -105, 150, -72), {1, 2, 3, 4}, kFewUlps);
}

TEST(SolveQuartic, BothFactorOrientations) {
  // (t-1)(t-2)(t-4)(t-7): after the shift (6.28) q = -8 < 0, the factors of (6.33);
  // the mirrored roots give q = +8 and the factors of (6.32).
  expectRoots(quartic(1, -14, 63, -106, 56), {1, 2, 4, 7}, kFewUlps);
  expectRoots(quartic(1, 14, 63, 106, 56), {-7, -4, -2, -1}, kFewUlps);
  // (t+3)(t+1)(t-1)^2: q = 3 > 0 and a double root at 1, reported once.
  const auto r = quartic(1, 2, -4, -2, 3);
  ASSERT_EQ(r.size(), 3u);
  EXPECT_NEAR(r[0], -3.0, kFewUlps * 3);
  EXPECT_NEAR(r[1], -1.0, kFewUlps);
  EXPECT_NEAR(r[2], 1.0, 1e-7);  // a double root is only determined to ~sqrt(eps)
}

TEST(SolveQuartic, NeedsTheLargestResolventRoot) {
  // t^4 - 8t^3 + 27t^2 - 50t + 50 has roots 1 +- 2i and 3 +- i. Its resolvent (6.31)
  // has the real roots -3, 1 and 3.5; y = 1 gives 2y - p = -1 and y^2 - r = -9 (complex
  // factor coefficients), y = 3.5 gives the real factors (t^2 - 2t + 5)(t^2 - 6t + 10).
  expectRoots(quartic(1, -8, 27, -50, 50), {}, 0.0);
  // Roots 1 +- i, -1 +- i/2: resolvent roots -1.5, -0.5, 1.625; only the last is usable.
  expectRoots(quartic(1, 0, -0.75, 1.5, 2.5), {}, 0.0);
}

TEST(SolveQuartic, BiquadraticQIsZero) {
  // (t^2 - 1)(t^2 - 4): q = 0 exactly (every ray perpendicular to a torus's axis).
  expectRoots(quartic(1, 0, -5, 0, 4), {-2, -1, 1, 2}, kFewUlps);
  // (t-1)(t-2)(t-4)(t-5): symmetric about 3, so q = 0 only after the shift (6.28).
  expectRoots(quartic(1, -12, 49, -78, 40), {1, 2, 4, 5}, kFewUlps);
  expectRoots(quartic(1, 0, 3, 0, 2), {}, 0.0);            // (t^2 + 1)(t^2 + 2)
  expectRoots(quartic(1, 0, 5, 0, 4), {}, 0.0);            // (t^2 + 1)(t^2 + 4)
  expectRoots(quartic(1, 0, -2, 0, 1), {-1, 1}, 1e-7);     // (t^2 - 1)^2: two double roots
  expectRoots(quartic(1, 0, -1, 0, 0), {-1, 0, 1}, 1e-7);  // t^2 (t^2 - 1)
}

TEST(SolveQuartic, TwoOrNoRealRoots) {
  expectRoots(quartic(1, 0, 0, 0, -1), {-1, 1}, kFewUlps);  // (t^2 - 1)(t^2 + 1)
  expectRoots(quartic(1, 0, 0, 0, 1), {}, 0.0);             // t^4 + 1
  // (t - 1)(t - 3)(t^2 + 2t + 5): two real roots and the pair -1 +- 2i.
  expectRoots(quartic(1, -2, 0, -14, 15), {1, 3}, kFewUlps);
}

// Newton in long double on the exact coefficients: a reference root ~2000x more precise
// than double, for cases without a closed form.
double referenceRoot(const std::vector<double>& c, double guess) {
  long double t = guess;
  for (int i = 0; i < 100; ++i) {
    long double p = 0, dp = 0;
    for (double ck : c) {
      dp = dp * t + p;
      p = p * t + ck;
    }
    if (dp == 0) break;
    const long double next = t - p / dp;
    if (next == t) break;
    t = next;
  }
  return static_cast<double>(t);
}

TEST(SolveQuartic, DegenerateLeadingCoefficient) {
  expectRoots(quartic(0, 1, -6, 11, -6), {1, 2, 3}, kFewUlps);  // exactly the cubic
  // a t^4 + (t-1)(t-2)(t-3): one huge root near -1/a - 6 (the roots sum to -1/a) and the
  // cubic's roots moved by about -a t^4 / p'(t). a = 1e-12 is below the threshold (-b/a =
  // 1e12 exceeds 1e8 times the cubic's root bound 12) and degrades to the cubic; a = 1e-7
  // takes the general path. Both must give the roots to a few ulps of the reference.
  for (double a : {1e-12, 1e-7}) {
    const std::vector<double> c{a, 1, -6, 11, -6};
    const auto r = quartic(a, 1, -6, 11, -6);
    ASSERT_EQ(r.size(), 4u) << a;
    const double guesses[4] = {-1.0 / a - 6.0, 1.0, 2.0, 3.0};
    for (int i = 0; i < 4; ++i) {
      const double want = referenceRoot(c, guesses[i]);
      EXPECT_NEAR(r[i], want, kFewUlps * std::abs(want)) << "a = " << a << ", root " << i;
    }
    EXPECT_NEAR(r[1], 1.0 - a / 2.0, 1e-10);  // the first-order estimate, as a sanity check
  }
  expectRoots(quartic(1, 2, 3, std::numeric_limits<double>::infinity(), 1), {}, 0.0);
}

TEST(PolishRootNewton, ConvergesQuadraticallyAndNeverWorsens) {
  const double c[3] = {1.0, 0.0, -2.0};  // t^2 - 2
  // From 1.5: 1.41667, 1.4142157, 1.41421356237469, then sqrt(2) to an ulp (6.43).
  EXPECT_NEAR(polishRootNewton(c, 2, 1.5, 1), 17.0 / 12.0, kEps * 2);
  EXPECT_NEAR(polishRootNewton(c, 2, 1.5, 5), std::sqrt(2.0), kEps * 2);
  // At the exact double root of (t-1)^2 the derivative is zero: the root is kept.
  const double d[3] = {1.0, -2.0, 1.0};
  EXPECT_EQ(polishRootNewton(d, 2, 1.0, 2), 1.0);
  // Degree 4, the polish used by the quartic: from 3.999 toward the root 4 of
  // (t-1)(t-2)(t-3)(t-4). Horner's rounding near t = 4 is ~4 eps sum|c_k| 4^k = 1.5e-12 and
  // p'(4) = 6, so the root is determined to ~2.5e-13.
  const double q[5] = {1, -10, 35, -50, 24};
  EXPECT_NEAR(polishRootNewton(q, 4, 3.999, 3), 4.0, 2.5e-13);
}

// --- Random polynomials from known roots --------------------------------------------------
//
// The roots are drawn, the coefficients expanded in long double and rounded once to double.
// A simple root t of the rounded polynomial then lies within about
// (eps/2) sum|c_k||t|^k / |p'(t)| of the drawn root (first-order perturbation by the
// coefficient rounding), and a backward-stable solver adds an error of the same form
// (Horner's rounding in the final Newton step is <= n eps sum|c_k||t|^k). The assertion
// allows 8 times that condition-number bound, i.e. 8 eps sum|c_k||t|^k / |p'(t)|: an error
// bound that is tight where the root is well conditioned and loose only where the root
// itself is ill-determined, which no fixed relative tolerance can express. A double root is
// only determined to sqrt(2 * that / |p''|) and is checked against that. (Over 1.2 million
// extra trials per family with other seeds, the worst error was 0.25 of this bound.)

constexpr double kInfinityRatio = std::numeric_limits<double>::infinity();

using Poly = std::vector<long double>;  // highest degree first

Poly expand(double lead, const std::vector<double>& realRoots,
            const std::vector<std::pair<double, double>>& complexPairs) {
  Poly p{static_cast<long double>(lead)};
  auto multiply = [&](const Poly& f) {
    Poly out(p.size() + f.size() - 1, 0.0L);
    for (std::size_t i = 0; i < p.size(); ++i) {
      for (std::size_t j = 0; j < f.size(); ++j) out[i + j] += p[i] * f[j];
    }
    p = out;
  };
  for (double r : realRoots) multiply({1.0L, -static_cast<long double>(r)});
  for (auto [re, im] : complexPairs) {
    const long double a = re, b = im;
    multiply({1.0L, -2.0L * a, a * a + b * b});
  }
  return p;
}

struct Conditioning {
  long double bound;  // sum |c_k| |t|^k
  long double d1;     // p'(t)
  long double d2;     // p''(t)
};

Conditioning conditioning(const std::vector<double>& c, long double t) {
  long double p = 0, d1 = 0, d2 = 0, bound = 0;
  for (double ck : c) {
    d2 = d2 * t + 2 * d1;
    d1 = d1 * t + p;
    p = p * t + ck;
    bound = bound * std::fabs(t) + std::fabs(static_cast<long double>(ck));
  }
  return {bound, d1, d2};
}

std::vector<double> solve(const std::vector<double>& c) {
  double r[4];
  int n = 0;
  if (c.size() == 5) n = solveQuartic(c[0], c[1], c[2], c[3], c[4], r);
  if (c.size() == 4) n = solveCubic(c[0], c[1], c[2], c[3], r);
  return {r, r + n};
}

struct KnownRoots {
  std::vector<double> c;      // the rounded coefficients handed to the solver
  std::vector<double> roots;  // distinct real roots, ascending
  std::vector<int> multiplicity;
  std::vector<long double> slack;  // added to a root's allowed error (a merged pair's half gap)
  // A near-double pair that double precision cannot resolve (see runFamily) may also come
  // out as one root: the alternative expectation.
  std::vector<KnownRoots> alternative;
};

KnownRoots build(double lead, std::vector<double> real,
                 const std::vector<std::pair<double, double>>& pairs) {
  KnownRoots k;
  for (long double x : expand(lead, real, pairs)) k.c.push_back(static_cast<double>(x));
  std::sort(real.begin(), real.end());
  for (double r : real) {
    if (!k.roots.empty() && k.roots.back() == r) {
      ++k.multiplicity.back();
    } else {
      k.roots.push_back(r);
      k.multiplicity.push_back(1);
      k.slack.push_back(0.0L);
    }
  }
  return k;
}

// A pair of distinct roots t0 < t1 is resolvable in double only if p between them is
// clearly outside its own rounding: the solver merges when |p(mid)| <= 2 n eps sum|c_k||t|^k
// (roots.cpp); a pair whose dip is below twice that may legitimately be merged.
void allowMergeIfUnresolvable(KnownRoots& k, double t0, double t1) {
  const long double mid = 0.5L * (static_cast<long double>(t0) + t1);
  long double p = 0, bound = 0;
  for (double ck : k.c) {
    p = p * mid + ck;
    bound = bound * std::fabs(mid) + std::fabs(static_cast<long double>(ck));
  }
  const int n = static_cast<int>(k.c.size()) - 1;
  if (std::fabs(p) > 4.0L * n * kEps * bound) return;
  KnownRoots merged = k;
  merged.alternative.clear();
  const auto i0 =
      std::find(merged.roots.begin(), merged.roots.end(), std::min(t0, t1)) - merged.roots.begin();
  merged.roots[i0] = static_cast<double>(mid);
  merged.multiplicity[i0] = 2;
  merged.slack[i0] = 0.5L * std::fabs(static_cast<long double>(t1) - t0);
  merged.roots.erase(merged.roots.begin() + i0 + 1);
  merged.multiplicity.erase(merged.multiplicity.begin() + i0 + 1);
  merged.slack.erase(merged.slack.begin() + i0 + 1);
  k.alternative.push_back(merged);
}

// Largest error in units of the allowed bound (infinity when the count is wrong).
double errorRatio(const KnownRoots& k, std::string* why) {
  const std::vector<double> got = solve(k.c);
  if (got.size() != k.roots.size() && !k.alternative.empty() &&
      got.size() == k.alternative[0].roots.size()) {
    return errorRatio(k.alternative[0], why);
  }
  if (got.size() != k.roots.size()) {
    *why = "found " + std::to_string(got.size()) + " roots, expected " +
           std::to_string(k.roots.size());
    return kInfinityRatio;
  }
  double worst = 0.0;
  for (std::size_t i = 0; i < k.roots.size(); ++i) {
    const Conditioning q = conditioning(k.c, k.roots[i]);
    const long double allowed = k.multiplicity[i] == 1
                                    ? 8.0L * kEps * q.bound / std::fabs(q.d1)
                                    : std::sqrt(2.0L * 8.0L * kEps * q.bound / std::fabs(q.d2));
    const long double err = std::fabs(static_cast<long double>(got[i]) - k.roots[i]) - k.slack[i];
    const double ratio = static_cast<double>(err / allowed);
    if (ratio > worst) {
      worst = ratio;
      *why = "root " + std::to_string(k.roots[i]) + " got " + std::to_string(got[i]);
    }
  }
  return worst;
}

enum class Family { Distinct, Magnitudes, DoubleRoot, NearDouble, ComplexPair, NoRealRoot };

const char* name(Family f) {
  switch (f) {
    case Family::Distinct: return "distinct roots in [-10, 10]";
    case Family::Magnitudes: return "magnitudes 1e-3 .. 1e3";
    case Family::DoubleRoot: return "a double root";
    case Family::NearDouble: return "a near-double root (relative gap 1e-5 .. 1e-3)";
    case Family::ComplexPair: return "a complex pair";
    case Family::NoRealRoot: return "no real root";
  }
  return "";
}

class RandomPolynomial {
 public:
  explicit RandomPolynomial(std::uint64_t seed) : rng_(seed) {}

  double uniform(double lo, double hi) {
    return std::uniform_real_distribution<double>(lo, hi)(rng_);
  }
  double sign() { return uniform(0, 1) < 0.5 ? -1.0 : 1.0; }
  double moderate() { return uniform(-10, 10); }
  double magnitude() { return sign() * std::pow(10.0, uniform(-3, 3)); }

  // Adds real roots separated from every root already present by 1e-3 relative, so the
  // distinct families really are distinct (closer roots are the near-double family's job).
  void addSeparated(std::vector<double>& roots, int count, bool wide) {
    while (count > 0) {
      const double r = wide ? magnitude() : moderate();
      bool ok = true;
      for (double s : roots)
        ok = ok && std::abs(r - s) >= 1e-3 * std::max(std::abs(r), std::abs(s));
      if (!ok) continue;
      roots.push_back(r);
      --count;
    }
  }

  KnownRoots draw(Family family, int degree) {
    const double lead = sign() * std::pow(10.0, uniform(-1, 1));
    std::vector<double> real;
    std::vector<std::pair<double, double>> pairs;
    auto pair = [&] { pairs.emplace_back(moderate(), std::pow(10.0, uniform(-1, 1))); };
    switch (family) {
      case Family::Distinct: addSeparated(real, degree, false); break;
      case Family::Magnitudes: addSeparated(real, degree, true); break;
      case Family::DoubleRoot: {
        addSeparated(real, 1, uniform(0, 1) < 0.5);
        real.push_back(real[0]);
        addSeparated(real, degree - 2, uniform(0, 1) < 0.5);
        break;
      }
      case Family::NearDouble: {
        addSeparated(real, 1, false);
        const double gap = sign() * std::pow(10.0, uniform(-5, -3));
        real.push_back(real[0] * (1.0 + gap));
        addSeparated(real, degree - 2, false);
        KnownRoots k = build(lead, real, pairs);
        allowMergeIfUnresolvable(k, real[0], real[1]);
        return k;
      }
      case Family::ComplexPair:
        pair();
        addSeparated(real, degree - 2, uniform(0, 1) < 0.5);
        break;
      case Family::NoRealRoot:
        pair();
        pair();
        break;
    }
    return build(lead, real, pairs);
  }

 private:
  std::mt19937_64 rng_;
};

void runFamily(int degree, Family family) {
  RandomPolynomial random(0x5eed0000u + 16u * static_cast<unsigned>(degree) +
                          static_cast<unsigned>(family));
  constexpr int kCount = 20000;
  double worst = 0.0;
  int failures = 0, unresolvable = 0;
  for (int i = 0; i < kCount; ++i) {
    const KnownRoots k = random.draw(family, degree);
    unresolvable += k.alternative.empty() ? 0 : 1;
    std::string why;
    const double ratio = errorRatio(k, &why);
    worst = std::max(worst, ratio);
    if (!(ratio <= 1.0) && ++failures <= 5) {
      ADD_FAILURE() << name(family) << ", degree " << degree << ": " << why << " (" << ratio
                    << " x the bound), coefficients " << k.c[0] << " " << k.c[1] << " " << k.c[2]
                    << " " << k.c[3] << " " << (degree == 4 ? k.c[4] : 0.0);
    }
  }
  EXPECT_EQ(failures, 0) << name(family) << ", degree " << degree;
  std::printf(
      "[   stats  ] degree %d, %s: worst error = %.3g x the bound (%d of %d pairs "
      "unresolvable in double)\n",
      degree, name(family), worst, unresolvable, kCount);
}

TEST(SolveCubic, RandomPolynomialsFromKnownRoots) {
  for (Family f : {Family::Distinct, Family::Magnitudes, Family::DoubleRoot, Family::NearDouble,
                   Family::ComplexPair}) {
    runFamily(3, f);
  }
}

TEST(SolveQuartic, RandomPolynomialsFromKnownRoots) {
  for (Family f : {Family::Distinct, Family::Magnitudes, Family::DoubleRoot, Family::NearDouble,
                   Family::ComplexPair, Family::NoRealRoot}) {
    runFamily(4, f);
  }
}

// smallestQuarticRootAbove (the torus's entry point) must give the first real root above
// the bound, to the same accuracy as solveQuartic: checked on the same random families with
// the bound placed below all roots, between two roots (at their midpoint) and above all.
TEST(SmallestQuarticRootAbove, IsTheFirstRootAboveTheBound) {
  int checked = 0, failures = 0;
  for (Family family : {Family::Distinct, Family::Magnitudes, Family::DoubleRoot,
                        Family::NearDouble, Family::ComplexPair, Family::NoRealRoot}) {
    RandomPolynomial random(0xab0e0000u + static_cast<unsigned>(family));
    for (int i = 0; i < 5000; ++i) {
      const KnownRoots k = random.draw(family, 4);
      if (!k.alternative.empty()) continue;  // an unresolvable pair: either answer is right
      const double b = k.c[1] / k.c[0], c = k.c[2] / k.c[0], d = k.c[3] / k.c[0],
                   e = k.c[4] / k.c[0];
      const std::vector<double> monic{1.0, b, c, d, e};
      std::vector<double> lows{-1e4};
      for (std::size_t j = 0; j + 1 < k.roots.size(); ++j) {
        lows.push_back(0.5 * (k.roots[j] + k.roots[j + 1]));
      }
      if (!k.roots.empty()) lows.push_back(k.roots.back() + 1.0);
      for (double low : lows) {
        ++checked;
        double root = 0.0;
        const bool found = smallestQuarticRootAbove(b, c, d, e, low, root);
        const auto next = std::upper_bound(k.roots.begin(), k.roots.end(), low);
        if (next == k.roots.end()) {
          if (found && ++failures <= 5) ADD_FAILURE() << name(family) << ": found " << root;
          continue;
        }
        // The rounded monic coefficients have their own error; the bound is as in
        // errorRatio, for the monic polynomial.
        const Conditioning q = conditioning(monic, *next);
        const int multiplicity = k.multiplicity[next - k.roots.begin()];
        const long double allowed = multiplicity == 1
                                        ? 8.0L * kEps * q.bound / std::fabs(q.d1)
                                        : std::sqrt(2.0L * 8.0L * kEps * q.bound / std::fabs(q.d2));
        if (!found || !(std::fabs(root - static_cast<long double>(*next)) <= allowed)) {
          if (++failures <= 5) {
            ADD_FAILURE() << name(family) << ": low " << low << " expected " << *next
                          << (found ? " got " + std::to_string(root) : " got none");
          }
        }
      }
    }
  }
  EXPECT_EQ(failures, 0);
  EXPECT_GT(checked, 60000);
}

}  // namespace
}  // namespace crossray
