// The shared BRDF compiled as GLSL (float, llvmpipe) gives the values the C++ build (double)
// gives, for the same inputs: one source file, two compilers.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>
#include <vector>

#include "raster/raster_render.hpp"
#include "shading/brdf.hpp"

namespace crossray {
namespace {

// Per case: function, N, L, V, T, diffuse, specular, m (shininess or slope), my, k, flag.
constexpr int kParams = 22;
constexpr int kPerFunction = 200;
constexpr int kFunctions = 4;

const char* const kProbeBody = R"(
  int f = int(param(caseIndex, 0));
  vec3 N = vec3(param(caseIndex, 1), param(caseIndex, 2), param(caseIndex, 3));
  vec3 L = vec3(param(caseIndex, 4), param(caseIndex, 5), param(caseIndex, 6));
  vec3 V = vec3(param(caseIndex, 7), param(caseIndex, 8), param(caseIndex, 9));
  vec3 T = vec3(param(caseIndex, 10), param(caseIndex, 11), param(caseIndex, 12));
  vec3 D = vec3(param(caseIndex, 13), param(caseIndex, 14), param(caseIndex, 15));
  vec3 S = vec3(param(caseIndex, 16), param(caseIndex, 17), param(caseIndex, 18));
  float m = param(caseIndex, 19);
  float my = param(caseIndex, 20);
  float k = param(caseIndex, 21);
  bool normalized = (caseIndex / 4) % 2 == 1;
  if (f == 0) {
    result = vec4(BlinnPhong_PerLight(N, L, V, D, S, m, normalized), 0.0);
  } else if (f == 1) {
    result = vec4(CookTorrance_PerLight(N, L, V, D, vec3(1.0), eta_FromSpecular(S), m, k, normalized), 0.0);
  } else if (f == 2) {
    result = vec4(CookTorranceAnisotropic_PerLight(N, T, L, V, D, vec3(1.0), eta_FromSpecular(S),
                                                   m, my, k, normalized), 0.0);
  } else {
    result = vec4(F_Dielectric(m, my), 0.0, 0.0, 0.0);
  }
)";

Vec3 randomUnit(std::mt19937_64& rng) {
  std::normal_distribution<double> g;
  return glm::normalize(Vec3(g(rng), g(rng), g(rng)));
}

// Rounds to float so the C++ side sees exactly the GLSL side's inputs.
Vec3 f3(const Vec3& v) { return Vec3(Vec3f(v)); }
double f1(double v) { return double(float(v)); }

TEST(GlslBrdf, MatchesTheCppEvaluation) {
  std::mt19937_64 rng(20261212);
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  const int cases = kPerFunction * kFunctions;
  std::vector<float> params;
  std::vector<Vec3> expected;
  std::vector<double> condition;
  for (int c = 0; c < cases; ++c) {
    const int f = c % kFunctions;
    const bool normalized = (c / 4) % 2 == 1;
    const Vec3 N = f3(randomUnit(rng));
    // Most cases above the surface (N.L, N.V > 0); one in eight below, to check the zeros.
    Vec3 L = randomUnit(rng), V = randomUnit(rng);
    if (c % 8 != 7 && glm::dot(N, L) < 0.0) L = -L;
    if (c % 8 != 7 && glm::dot(N, V) < 0.0) V = -V;
    L = f3(L);
    V = f3(V);
    const Vec3 T = f3(glm::normalize(glm::cross(N, randomUnit(rng))));
    const Vec3 D = f3(Vec3(u01(rng), u01(rng), u01(rng)));
    const Vec3 S = f3(Vec3(u01(rng), u01(rng), u01(rng)) * 0.9);
    double m = 0, my = 0;
    if (f == 0) m = f1(1.0 + 63.0 * u01(rng));          // Blinn exponent
    else if (f == 3) m = f1(u01(rng)), my = f1(0.5 + 2.5 * u01(rng));  // L.H, eta
    else m = f1(0.05 + 0.6 * u01(rng)), my = f1(0.05 + 0.6 * u01(rng));  // Beckmann slopes
    const double k = f1(u01(rng));
    const float row[kParams] = {float(f), float(N.x), float(N.y), float(N.z), float(L.x),
                                float(L.y), float(L.z), float(V.x), float(V.y), float(V.z),
                                float(T.x), float(T.y), float(T.z), float(D.x), float(D.y),
                                float(D.z), float(S.x), float(S.y), float(S.z), float(m),
                                float(my), float(k)};
    params.insert(params.end(), row, row + kParams);
    Vec3 e(0.0);
    if (f == 0) e = brdf::BlinnPhong_PerLight(N, L, V, D, S, m, normalized);
    else if (f == 1) e = brdf::CookTorrance_PerLight(N, L, V, D, Vec3(1.0), brdf::eta_FromSpecular(S), m, k, normalized);
    else if (f == 2) e = brdf::CookTorranceAnisotropic_PerLight(N, T, L, V, D, Vec3(1.0), brdf::eta_FromSpecular(S), m, my, k, normalized);
    else e = Vec3(brdf::F_Dielectric(m, my), 0.0, 0.0);
    expected.push_back(e);
    // Condition number of the case: how much a relative error of the inputs is amplified.
    // pow(N.H, m) turns d(N.H)/N.H into m times that; the Beckmann exponential
    // exp(-(1 - (N.H)^2) / (m^2 (N.H)^2)) into 2 / (m^2 (N.H)^2) times that (7.71, 7.72).
    const double NoH = std::max(glm::dot(N, brdf::HalfVector(L, V)), 1e-3);
    const double slope = std::min(m, my);
    condition.push_back(f == 0 ? m : f == 3 ? 1.0 : 2.0 / (slope * slope * NoH * NoH));
  }
  const std::vector<float> got = evaluateGlslProbe(kProbeBody, kParams, params, cases);
  ASSERT_EQ(got.size(), std::size_t(4 * cases));
  // Float evaluation: the inputs are exact, but H = normalize(L + V), N.H and the other dot
  // products carry a few float roundings, about 4 x 2^-24 = 2.4e-7 relative, which the case's
  // condition number amplifies; llvmpipe's exp/pow add a few ulps of their result and the
  // remaining operations ~20 roundings (1.2e-6). Hence 1e-5 + 2.4e-7 x condition relative.
  // Values below 1e-4 of the case's largest channel are compared against that scale
  // (cancellation in small differences of terms is absolute, not relative).
  int compared = 0;
  double worst = 0.0;
  for (int c = 0; c < cases; ++c) {
    const Vec3& e = expected[std::size_t(c)];
    const double scale = std::max({std::abs(e.x), std::abs(e.y), std::abs(e.z)});
    const double relative = 1e-5 + 2.4e-7 * condition[std::size_t(c)];
    for (int i = 0; i < 3; ++i) {
      const double g = got[std::size_t(4 * c + i)];
      const double reference = std::max(std::abs(e[i]), 1e-4 * scale);
      const double tolerance = relative * reference + 1e-30;
      if (reference > 0.0) worst = std::max(worst, std::abs(g - e[i]) / (relative * reference));
      EXPECT_NEAR(g, e[i], tolerance) << "case " << c << " function " << c % kFunctions << " channel " << i;
      ++compared;
    }
  }
  std::printf("largest error / tolerance: %.3f\n", worst);
  EXPECT_EQ(compared, 3 * cases);
}

}  // namespace
}  // namespace crossray
