#pragma once
// Real roots of polynomials (book §6.1, F36-F40, errata E13/E14, P22).
// Every solver returns the number of real roots written to `roots`, in ascending order;
// a repeated root is reported once per multiplicity the solver can distinguish (a double
// root of a quadratic is reported once).

namespace crossray {

// a t^2 + b t + c = 0 (6.2-6.6), without catastrophic cancellation: the root of larger
// magnitude comes from q = -(b + sgn(b) sqrt(D)) / 2, the other as c / q.
// a == 0 degenerates to the linear equation.
int solveQuadratic(double a, double b, double c, double roots[2]);

// a t^3 + b t^2 + c t + d = 0 (6.7-6.26), all three discriminant cases, with tolerances
// relative to the coefficients' magnitude instead of exact-zero tests (E14).
int solveCubic(double a, double b, double c, double d, double roots[3]);

// a t^4 + b t^3 + c t^2 + d t + e = 0 by the book's resolvent method (6.27-6.33) using the
// largest real root of the resolvent cubic (E13), each root polished by Newton (F39).
int solveQuartic(double a, double b, double c, double d, double e, double roots[4]);

// Newton's method (6.35) on the polynomial with `degree + 1` coefficients, highest first.
// Stops after `iterations` steps or when a step no longer changes the root.
double polishRootNewton(const double* coefficients, int degree, double root, int iterations = 2);

}  // namespace crossray
