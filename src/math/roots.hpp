#pragma once
// Real roots of polynomials (book §6.1, F36-F40, errata E13/E14, P22).
// Every solver returns the number of real roots written to `roots`, in ascending order.
//
// Repeated roots: a root is reported once when its computed copies are numerically
// indistinguishable, i.e. when the polynomial at their midpoint is within the rounding
// bound of its own evaluation there (the copies of a double root scatter by about
// sqrt(epsilon) of the root's scale, so an exact comparison would keep both). Distinct
// roots closer than that are inseparable in double precision anyway and are reported once,
// at the midpoint of the merged copies.
//
// Degenerate leading coefficient: when a == 0, or when the leading term is negligible in the
// scale-invariant sense that -b/a exceeds 1e8 times a bound on the roots of the remaining
// lower-degree polynomial, the equation degrades to that lower degree; if a != 0 the one
// huge root near -b/a is kept (estimated from the sum of the roots, then polished).
// Non-finite coefficients give no roots.

namespace crossray {

// a t^2 + b t + c = 0 (6.2-6.6), without catastrophic cancellation: the root of larger
// magnitude comes from q = -(b + sgn(b) sqrt(D)) / 2, the other as c / q.
// a == 0 degenerates to the linear equation (the formula stays accurate for tiny a).
int solveQuadratic(double a, double b, double c, double roots[2]);

// a t^3 + b t^2 + c t + d = 0 (6.7-6.26), all three discriminant cases, with tolerances
// relative to the coefficients' magnitude instead of exact-zero tests (E14); roots polished
// by Newton (F39) on the original polynomial.
int solveCubic(double a, double b, double c, double d, double roots[3]);

// a t^4 + b t^3 + c t^2 + d t + e = 0 by the book's resolvent method (6.27-6.33) using the
// largest real root of the resolvent cubic (E13), each root polished by Newton (F39).
int solveQuartic(double a, double b, double c, double d, double e, double roots[4]);

// The same quartic method for a monic quartic t^4 + b t^3 + c t^2 + d t + e, without the
// Newton polish and without merging: up to four roots in no particular order. For callers
// (the torus) that polish only the root they use, on a better-conditioned function.
int solveMonicQuarticUnpolished(double b, double c, double d, double e, double roots[4]);

// The smallest real root above `low` of the monic quartic t^4 + b t^3 + c t^2 + d t + e,
// judged and polished as solveQuartic's roots are, computing only as far as needed (the
// first hit along a ray). Returns false if there is none.
bool smallestQuarticRootAbove(double b, double c, double d, double e, double low, double& root);

// Newton's method (6.35) on the polynomial with `degree + 1` coefficients, highest first.
// Stops after `iterations` steps, or earlier when a step would not decrease |f| (at a
// multiple root, or once rounding dominates), so polishing never makes a root worse.
double polishRootNewton(const double* coefficients, int degree, double root, int iterations = 2);

}  // namespace crossray
