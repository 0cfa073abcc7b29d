#pragma once
// Real roots of polynomials (book §6.1; its traps: docs/conventions.md).
// Every solver returns the number of real roots written to `roots`, in ascending order.
//
// How the cubic and quartic get there: the book's closed forms propose candidates (a complex
// pair proposes its real part as a possible double root, since rounding can push a real
// double root off the axis); each candidate is polished by Newton (6.35) on the original
// polynomial; two candidates too close for the closed forms to separate are judged on the
// original polynomial by its quadratic model around the extremum between them (one double
// root if the extremum is zero within Horner's rounding bound, two roots if the model
// crosses zero, none otherwise); and when one root dominates the others in magnitude it is
// divided out (backward synthetic division) and the rest solved at the lower degree, which
// the closed forms' shift by the roots' mean would otherwise lose.
//
// Repeated roots are reported once: a double root, or two roots so close that the
// polynomial between them is within its own rounding (at the midpoint, reported there).
//
// Degenerate leading coefficient: when a == 0, or when -b/a exceeds 1e5 times a bound on
// the roots of the remaining lower-degree polynomial (a scale-invariant test), the equation
// degrades to that degree; if a != 0 the one huge root near -b/a is kept (estimated from
// the sum of the roots, then polished). Non-finite coefficients give no roots.

namespace crossray {

// a t^2 + b t + c = 0 (6.2-6.6), without catastrophic cancellation: the root of larger
// magnitude comes from q = -(b + sgn(b) sqrt(D)) / 2, the other as c / q.
// a == 0 degenerates to the linear equation (the formula stays accurate for tiny a). The
// discriminant is tested exactly: it carries only the rounding of b^2 - 4ac.
int solveQuadratic(double a, double b, double c, double roots[2]);

// a t^3 + b t^2 + c t + d = 0 (6.7-6.26), all three discriminant cases, with tolerances
// relative to the coefficients' magnitude instead of the book's exact-zero tests; roots polished
// by Newton (6.35) on the original polynomial.
int solveCubic(double a, double b, double c, double d, double roots[3]);

// a t^4 + b t^3 + c t^2 + d t + e = 0 by the book's resolvent method (6.27-6.33) using the
// largest real root of the resolvent cubic (6.31), each root polished by Newton (6.35).
int solveQuartic(double a, double b, double c, double d, double e, double roots[4]);

// The closed form alone for a monic quartic t^4 + b t^3 + c t^2 + d t + e: up to four
// unpolished candidates in no particular order, the roots of the two factors (6.32/6.33),
// a factor with complex roots contributing its real part twice (see above). For callers that
// judge candidates themselves, like smallestQuarticRootAbove.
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
