#include "math/roots.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>

namespace crossray {
namespace {

constexpr double kEpsilon = std::numeric_limits<double>::epsilon();
constexpr double kInf = std::numeric_limits<double>::infinity();

// The leading term is dropped when -b/a exceeds this multiple of the other roots' bound
// (see roots.hpp). Dropping it moves the moderate roots by about 1/kNegligibleLeading
// relative, which the Newton polish on the full polynomial removes. Below the threshold the
// general path is used, and deflation (deflateIfDominant) recovers the moderate roots from
// the closed forms' shift by the huge one; above it, b/a and its powers would overflow long
// before a reaches zero.
constexpr double kNegligibleLeading = 1e5;

// In the resolvent, a complex pair whose imaginary part is below ~1e-3 of the roots' scale
// may be a real double root pushed off the axis by rounding (see monicCubic).
constexpr double kNearRealSquared = 1e-6;

// The closed forms' accuracy relative to the largest root, with a margin over sqrt(eps).
constexpr double kClosedFormResolution = 1e-6;

// Up to this many Newton steps per root; the polish stops as soon as a step would not
// decrease |p|, which is usually after one or two.
constexpr int kPolishSteps = 4;

struct Evaluation {
  double value;  // p(t)
  double d1;     // p'(t)
  double d2;     // p''(t)
  double bound;  // sum |c_k| |t|^k: Horner's rounding error is at most ~ n eps times this
};

// Horner's rule for p, p' and p'' together.
Evaluation evaluate(const double* c, int degree, double t) {
  double p = c[0], d1 = 0.0, half2 = 0.0, bound = std::abs(c[0]);
  const double at = std::abs(t);
  for (int k = 1; k <= degree; ++k) {
    half2 = half2 * t + d1;
    d1 = d1 * t + p;
    p = p * t + c[k];
    bound = bound * at + std::abs(c[k]);
  }
  return {p, d1, 2.0 * half2, bound};
}

// Horner's rounding error is at most gamma_2n sum|c_k||t|^k ~ n eps bound (Higham, Accuracy
// and Stability of Numerical Algorithms, 5.1); twice that also covers the rounding of the
// coefficients themselves (eps/2 each). Within it p(t) is indistinguishable from zero.
double roundingBound(int degree, const Evaluation& e) { return 2.0 * degree * kEpsilon * e.bound; }

// Newton (6.35), keeping only steps that reduce |p| and are no longer than maxStep (half
// the gap to a neighbouring root, so a root cannot jump onto its neighbour).
double polish(const double* c, int degree, double root, int iterations, double maxStep) {
  Evaluation e = evaluate(c, degree, root);
  for (int i = 0; i < iterations; ++i) {
    if (e.value == 0.0 || e.d1 == 0.0) break;
    const double step = e.value / e.d1;
    if (!(std::abs(step) <= maxStep)) break;  // also rejects inf and NaN
    const double next = root - step;
    const Evaluation en = evaluate(c, degree, next);
    if (!(std::abs(en.value) < std::abs(e.value))) break;
    root = next;
    e = en;
  }
  return root;
}

void sortAscending(double* roots, int n) {
  for (int i = 1; i < n; ++i) {
    for (int j = i; j > 0 && roots[j] < roots[j - 1]; --j) std::swap(roots[j], roots[j - 1]);
  }
}

// Whether t is a root within rounding: |p(t)| at most 8x the rounding bound.
bool verified(const double* c, int degree, double t) {
  const Evaluation e = evaluate(c, degree, t);
  return std::abs(e.value) <= 8.0 * roundingBound(degree, e);
}

// Two candidates much closer to each other than to any other root: a double root, a pair of
// near-double real roots, or a near-real complex pair, which the closed forms cannot tell
// apart. The quadratic model of p around its extremum between them decides: its value there
// within rounding of zero gives one (double) root, the wrong sign for a crossing gives none,
// otherwise the model's two roots are polished separately. The model is trusted only where
// it stays inside the cluster (vertex within `radius`, roots within `window`, half the
// distance to the neighbouring candidates); otherwise each candidate is polished on its own
// and kept only if it then verifies as a root.
int resolveCluster(const double* c, int degree, double t0, double t1, double radius, double window,
                   double* out) {
  const double mid = 0.5 * (t0 + t1);
  double m = mid;
  Evaluation e = evaluate(c, degree, m);
  for (int k = 0; k < 2 && e.d2 != 0.0; ++k) {  // Newton on p' toward the extremum
    const double step = e.d1 / e.d2;
    if (!(std::abs(step) <= radius)) break;
    m -= step;
    e = evaluate(c, degree, m);
  }
  const double vertex = (e.d2 != 0.0) ? m - e.d1 / e.d2 : kInf;
  if (std::abs(vertex - mid) <= radius) {
    const double extremum = e.value - 0.5 * e.d1 * e.d1 / e.d2;
    if (std::abs(extremum) <= roundingBound(degree, e)) {
      out[0] = vertex;
      return 1;
    }
    if ((extremum > 0.0) == (e.d2 > 0.0)) return 0;
    const double h = std::sqrt(-2.0 * extremum / e.d2);
    if (h <= window) {
      int n = 0;
      for (const double t : {vertex - h, vertex + h}) {
        const double root = polish(c, degree, t, kPolishSteps, h);
        if (verified(c, degree, root)) out[n++] = root;
      }
      return n;
    }
  }
  int n = 0;
  for (const double t : {t0, t1}) {
    const double root = polish(c, degree, t, kPolishSteps, window);
    if (verified(c, degree, root)) out[n++] = root;
  }
  return n;
}

// Turns candidates (unpolished, unsorted, double roots as two equal values) into the final
// roots: sorted, each polished on the original polynomial, clusters resolved, and copies
// that are numerically one root merged (see roots.hpp). `resolution` is the candidates'
// accuracy relative to the largest of them: about sqrt(eps) for the closed forms, which see
// every root through the shift by the roots' mean; zero for roots already resolved by a
// lower-degree solve after deflation. Returns the count written to out.
int finishRoots(const double* c, int degree, double* candidates, int n, double* out,
                double resolution) {
  int m = 0;
  for (int i = 0; i < n; ++i) {
    if (std::isfinite(candidates[i])) candidates[m++] = candidates[i];
  }
  n = m;
  sortAscending(candidates, n);
  const double scale = (n > 0) ? std::max(-candidates[0], candidates[n - 1]) : 0.0;
  const auto gap = [&](int i) {  // from candidate i to i + 1
    return (i >= 0 && i + 1 < n) ? candidates[i + 1] - candidates[i] : kInf;
  };
  int count = 0;
  for (int i = 0; i < n; ++i) {
    const double g = gap(i);
    // A cluster: two candidates within 1e-4 of their own magnitude or within the
    // resolution, and four times closer to each other than to any other candidate.
    const double radius = (i + 1 < n) ? std::max(1e-4 * std::max(-candidates[i], candidates[i + 1]),
                                                 resolution * scale)
                                      : 0.0;
    if (g <= radius && g <= 0.25 * gap(i - 1) && g <= 0.25 * gap(i + 1)) {
      count += resolveCluster(c, degree, candidates[i], candidates[i + 1], radius + g,
                              0.5 * std::min(gap(i - 1), gap(i + 1)), out + count);
      ++i;
      continue;
    }
    out[count++] = polish(c, degree, candidates[i], kPolishSteps, 0.5 * std::min(g, gap(i - 1)));
  }
  sortAscending(out, count);
  m = 0;
  for (int i = 0; i < count; ++i) {
    if (m > 0) {
      const double mid = 0.5 * (out[m - 1] + out[i]);
      const Evaluation e = evaluate(c, degree, mid);
      if (std::abs(e.value) <= roundingBound(degree, e)) {
        out[m - 1] = mid;
        continue;
      }
    }
    out[m++] = out[i];
  }
  return m;
}

bool allFinite(const double* c, int count) {
  for (int i = 0; i < count; ++i) {
    if (!std::isfinite(c[i])) return false;
  }
  return true;
}

// Whether c[0] t^n is negligible (see roots.hpp): |c1/c0| against a Fujiwara-type bound
// 2 max_k |c_{1+k}/c_1|^(1/k) on the roots of the remaining polynomial. Scale-invariant:
// substituting t = s t' scales both sides alike.
bool leadingNegligible(const double* c, int degree) {
  if (c[0] == 0.0) return true;
  if (c[1] == 0.0) return false;
  double bound = std::abs(c[2] / c[1]);
  if (degree >= 3) bound = std::max(bound, std::sqrt(std::abs(c[3] / c[1])));
  if (degree >= 4) bound = std::max(bound, std::cbrt(std::abs(c[4] / c[1])));
  return std::abs(c[1] / c[0]) > kNegligibleLeading * 2.0 * bound;
}

// Appends the huge root of a polynomial whose leading term was dropped: the roots sum to
// -c1/c0 and those of the lower-degree rest sum to -c2/c1.
int appendHugeRoot(const double* c, double* roots, int n) {
  if (c[0] == 0.0) return n;
  const double t = -c[1] / c[0] + c[2] / c[1];
  if (std::isfinite(t)) roots[n++] = t;
  return n;
}

// Candidate roots of the monic cubic t^3 + A t^2 + B t + C (6.7), unpolished, in no
// particular order (up to 3). With largestOnly, just the largest real root (for the
// quartic's resolvent, 6.31).
int monicCubic(double A, double B, double C, double* roots, bool largestOnly) {
  const double A2 = A * A;
  const double p = -A2 / 9.0 + B / 3.0;                    // p' (6.14)
  const double q = A2 * A / 27.0 - A * B / 6.0 + 0.5 * C;  // q' (6.14)
  const double shift = -A / 3.0;                           // t = x - A/3 (6.8)
  const double disc = -(p * p * p + q * q);                // D' (6.16)
  // Rounding bound of D' from those of p' and q' (each a few eps times the sum of its terms'
  // magnitudes) times a safety factor: within it D' is treated as zero (6.18).
  const double pScale = A2 / 9.0 + std::abs(B) / 3.0;
  const double qScale = std::abs(A2 * A) / 27.0 + std::abs(A * B) / 6.0 + 0.5 * std::abs(C);
  const double tolerance = 16.0 * kEpsilon * (p * p * pScale + std::abs(q) * qScale);
  if (disc < -tolerance) {
    // One real root x = r + s (6.13, 6.17). The cube root of larger magnitude is taken (its
    // radicand does not cancel) and the other follows from r s = -p'.
    const double r = std::cbrt(-q - std::copysign(std::sqrt(-disc), q));
    const double s = (r != 0.0) ? -p / r : 0.0;
    roots[0] = r + s + shift;
    // The complex pair -(r+s)/2 +- i sqrt(3)/2 (r-s) becomes a candidate double root (see
    // monicQuadratic). For the resolvent, a nearly real pair may be its largest real root
    // pushed off the axis by rounding (a quartic with a double root has a resolvent with a
    // double root): taken if its real part is a root within rounding.
    const double pair = -0.5 * (r + s) + shift;
    if (largestOnly) {
      const double d = r - s;
      const double cubic[4] = {1.0, A, B, C};
      if (pair > roots[0] && d * d <= kNearRealSquared * (r * r + s * s) &&
          verified(cubic, 3, pair)) {
        roots[0] = pair;
      }
      return 1;
    }
    roots[1] = roots[2] = pair;
    return 3;
  }
  if (disc <= tolerance) {
    // D' = 0: x1 = 2r, x2 = x3 = -r (6.18) with r = cbrt(-q').
    const double r = std::cbrt(-q);
    if (largestOnly) {
      roots[0] = std::max(2.0 * r, -r) + shift;
      return 1;
    }
    roots[0] = 2.0 * r + shift;
    roots[1] = roots[2] = -r + shift;
    return 3;
  }
  // Three distinct real roots; D' > 0 implies p' < 0 (6.19-6.26). The acos argument is
  // clamped against rounding.
  const double m = std::sqrt(-p);
  const double theta = std::acos(std::clamp(-q / (m * m * m), -1.0, 1.0)) / 3.0;  // (6.23)
  roots[0] = 2.0 * m * std::cos(theta) + shift;  // (6.24), the largest: theta in [0, pi/3]
  if (largestOnly) return 1;
  constexpr double kThird = 2.0 * 3.14159265358979323846 / 3.0;
  roots[1] = 2.0 * m * std::cos(theta + kThird) + shift;  // (6.26)
  roots[2] = 2.0 * m * std::cos(theta - kThird) + shift;
  return 3;
}

// Candidate roots of x^2 + b x + c. A complex pair (or a double root) becomes its real
// part, twice: rounding in the closed forms can push a real double root (a grazing ray) or
// a pair of near-double roots off the axis by far more than the discriminant's own rounding
// when the polynomial's roots cluster, and no tolerance fits every case. resolveCluster
// then decides on the original polynomial, which has no such error.
int monicQuadratic(double b, double c, double* roots) {
  const double disc = b * b - 4.0 * c;
  if (disc <= 0.0) {
    roots[0] = roots[1] = -0.5 * b;
    return 2;
  }
  const double q = -0.5 * (b + std::copysign(std::sqrt(disc), b));  // as solveQuadratic
  roots[0] = q;
  roots[1] = c / q;
  return 2;
}

// Candidates of a t^2 + b t + c (a != 0), as monicQuadratic.
int quadraticCandidates(double a, double b, double c, double* roots) {
  if (a == 0.0) {
    if (b == 0.0) return 0;
    roots[0] = -c / b;
    return 1;
  }
  return monicQuadratic(b / a, c / a, roots);
}

// Fujiwara-type bound 2 max_k |c_k/c_0|^(1/k) on the magnitudes of the roots.
double rootBound(const double* c, int degree) {
  double bound = std::abs(c[1] / c[0]);
  if (degree >= 2) bound = std::max(bound, std::sqrt(std::abs(c[2] / c[0])));
  if (degree >= 3) bound = std::max(bound, std::cbrt(std::abs(c[3] / c[0])));
  return 2.0 * bound;
}

int solveCubicCandidates(const double* c, double* candidates);

// When the largest root dominates the others, the closed forms (which shift by the mean of
// the roots) see the remaining roots as a tight cluster and lose them to its eps^(1/k)
// conditioning; dividing out the large root first (backward synthetic division, stable for
// the root of largest magnitude) and solving the lower degree restores their accuracy.
int deflateIfDominant(const double* c, int degree, double* roots, int count) {
  if (count == 0) return 0;
  double big = roots[0];
  for (int i = 1; i < count; ++i) {
    if (std::abs(roots[i]) > std::abs(big)) big = roots[i];
  }
  if (big == 0.0) return count;
  double q[4];  // c(t) = (t - big) q(t), q of degree - 1
  q[degree - 1] = -c[degree] / big;
  for (int j = degree - 2; j >= 0; --j) q[j] = (q[j + 1] - c[j + 1]) / big;
  if (q[0] == 0.0 || !allFinite(q, degree)) return count;
  if (!(std::abs(big) > 10.0 * rootBound(q, degree - 1))) return count;
  double candidates[4];
  int n = (degree == 4) ? solveCubicCandidates(q, candidates)
                        : quadraticCandidates(q[0], q[1], q[2], candidates);
  candidates[n++] = big;
  return finishRoots(c, degree, candidates, n, roots, 0.0);
}

// Roots of the cubic c[0] t^3 + ... + c[3], finished (polished, sorted, merged) and, if one
// root dominates, recomputed after deflation (see deflateIfDominant).
int solveCubicCandidates(const double* c, double* candidates) {
  int n = 0;
  if (leadingNegligible(c, 3)) {
    n = quadraticCandidates(c[1], c[2], c[3], candidates);
    n = appendHugeRoot(c, candidates, n);
  } else {
    n = monicCubic(c[1] / c[0], c[2] / c[0], c[3] / c[0], candidates, false);  // (6.7)
  }
  double roots[4];
  const int count = deflateIfDominant(
      c, 3, roots, finishRoots(c, 3, candidates, n, roots, kClosedFormResolution));
  std::copy(roots, roots + count, candidates);
  return count;
}

}  // namespace

int solveQuadratic(double a, double b, double c, double roots[2]) {
  const double coefficients[3] = {a, b, c};
  if (!allFinite(coefficients, 3)) return 0;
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

int solveCubic(double a, double b, double c, double d, double roots[3]) {
  const double coefficients[4] = {a, b, c, d};
  if (!allFinite(coefficients, 4)) return 0;
  double finished[4];
  const int count = solveCubicCandidates(coefficients, finished);
  std::copy(finished, finished + count, roots);
  return count;
}

int solveMonicQuarticUnpolished(double b, double c, double d, double e, double roots[4]) {
  const double A = b, B = c, C = d, D = e;  // t^4 + A t^3 + B t^2 + C t + D (6.27)
  const double A2 = A * A;
  const double p = -0.375 * A2 + B;  // (6.30)
  const double q = 0.125 * A2 * A - 0.5 * A * B + C;
  const double r = -3.0 / 256.0 * A2 * A2 + 0.0625 * A2 * B - 0.25 * A * C + D;
  const double shift = -0.25 * A;  // t = x - A/4 (6.28)
  double x[4];
  int n = 0;
  const double qScale = 0.125 * std::abs(A2 * A) + 0.5 * std::abs(A * B) + std::abs(C);
  if (std::abs(q) <= 8.0 * kEpsilon * qScale) {
    // q = 0 up to rounding: the biquadratic x^4 + p x^2 + r, a quadratic in z = x^2.
    // A double z (or the real part of a complex pair) gives each x twice; z <= 0 gives the
    // candidate double root x = 0 (the real part of x = +-i sqrt(-z)).
    double z[2];
    const int nz = monicQuadratic(p, r, z);
    for (int i = 0; i < nz; ++i) {
      if (z[i] > 0.0) {
        const double root = std::sqrt(z[i]);
        x[n++] = root;
        x[n++] = -root;
      } else {
        x[n++] = 0.0;
        x[n++] = 0.0;
      }
    }
  } else {
    // The resolvent cubic (6.31) and its largest real root, which keeps 2y - p >= 0 and
    // y^2 - r >= 0 (6.31-6.33); one Newton step on the resolvent sharpens it.
    const double resolvent[4] = {1.0, -0.5 * p, -r, 0.125 * (4.0 * r * p - q * q)};
    double y = 0.0;
    monicCubic(resolvent[1], resolvent[2], resolvent[3], &y, true);
    // The step is capped at a millionth of the resolvent's scale, so that a double
    // resolvent root (a quartic with a double root) cannot be polished onto another root.
    y = polish(resolvent, 3, y, 1, 1e-6 * (std::abs(y) + std::abs(p) + std::sqrt(std::abs(r))));
    // x^4 + p x^2 + q x + r = (x^2 + u x + y - w)(x^2 - u x + y + w) with u^2 = 2y - p,
    // w^2 = y^2 - r and 2 u w = q: the two factors of (6.32), or of (6.33) when q < 0 (the
    // sign of w carries the case). Of u and w, the one whose radicand cancels less (relative
    // to its terms) comes from its square root and the other from q = 2 u w; tiny negative
    // radicands are clamped to zero.
    const double u2 = 2.0 * y - p;
    const double w2 = y * y - r;
    const double uScale = 2.0 * std::abs(y) + std::abs(p);
    const double wScale = y * y + std::abs(r);
    double u = 0.0, w = 0.0;
    if (u2 * wScale >= w2 * uScale) {
      u = std::sqrt(std::max(u2, 0.0));
      w = (u > 0.0) ? q / (2.0 * u) : 0.0;
    } else {
      w = std::copysign(std::sqrt(std::max(w2, 0.0)), q);
      u = (w != 0.0) ? q / (2.0 * w) : 0.0;
    }
    n += monicQuadratic(u, y - w, x + n);
    n += monicQuadratic(-u, y + w, x + n);
  }
  for (int i = 0; i < n; ++i) roots[i] = x[i] + shift;
  return n;
}

int solveQuartic(double a, double b, double c, double d, double e, double roots[4]) {
  const double coefficients[5] = {a, b, c, d, e};
  if (!allFinite(coefficients, 5)) return 0;
  double candidates[4];
  int n = 0;
  if (leadingNegligible(coefficients, 4)) {
    n = solveCubicCandidates(coefficients + 1, candidates);
    n = appendHugeRoot(coefficients, candidates, n);
  } else {
    n = solveMonicQuarticUnpolished(b / a, c / a, d / a, e / a, candidates);
  }
  const int count = finishRoots(coefficients, 4, candidates, n, roots, kClosedFormResolution);
  return deflateIfDominant(coefficients, 4, roots, count);
}

bool smallestQuarticRootAbove(double b, double c, double d, double e, double low, double& root) {
  const double coefficients[5] = {1.0, b, c, d, e};
  double candidates[4];
  const int n = solveMonicQuarticUnpolished(b, c, d, e, candidates);
  sortAscending(candidates, n);
  if (n == 0) return false;
  const double scale = std::max(-candidates[0], candidates[n - 1]);
  // A dominant root calls for deflation: take the full solver's path (rare for ray casting,
  // whose roots all lie within a bounding volume).
  const int largest = (-candidates[0] >= candidates[n - 1]) ? 0 : n - 1;
  double second = 0.0;
  for (int i = 0; i < n; ++i) {
    if (i != largest) second = std::max(second, std::abs(candidates[i]));
  }
  if (n >= 2 && scale > 20.0 * second) {
    double roots[4];
    const int count = solveQuartic(1.0, b, c, d, e, roots);
    for (int i = 0; i < count; ++i) {
      if (roots[i] > low) {
        root = roots[i];
        return true;
      }
    }
    return false;
  }
  // As finishRoots, in ascending order, stopping at the first root above `low`; candidates
  // well below it are not polished.
  const auto gap = [&](int i) {
    return (i >= 0 && i + 1 < n) ? candidates[i + 1] - candidates[i] : kInf;
  };
  for (int i = 0; i < n; ++i) {
    const double g = gap(i);
    const double radius = (i + 1 < n) ? std::max(1e-4 * std::max(-candidates[i], candidates[i + 1]),
                                                 kClosedFormResolution * scale)
                                      : 0.0;
    const bool cluster = g <= radius && g <= 0.25 * gap(i - 1) && g <= 0.25 * gap(i + 1);
    const double last = cluster ? candidates[i + 1] : candidates[i];
    if (last < low - 1e-6 * scale) {  // far enough below that no polish can lift it above
      if (cluster) ++i;
      continue;
    }
    double found[2];
    int m = 0;
    if (cluster) {
      m = resolveCluster(coefficients, 4, candidates[i], candidates[i + 1], radius + g,
                         0.5 * std::min(gap(i - 1), gap(i + 1)), found);
      ++i;
    } else {
      found[m++] =
          polish(coefficients, 4, candidates[i], kPolishSteps, 0.5 * std::min(g, gap(i - 1)));
    }
    for (int k = 0; k < m; ++k) {
      if (found[k] > low) {
        root = found[k];
        return true;
      }
    }
  }
  return false;
}

double polishRootNewton(const double* coefficients, int degree, double root, int iterations) {
  return polish(coefficients, degree, root, iterations, kInf);
}

}  // namespace crossray
