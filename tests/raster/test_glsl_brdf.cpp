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

// The texture-map functions of the shared source (TexCoord_Transform, NormalMap_Decode,
// BumpMap_Normal, TangentSpace_ToWorld, Material_Apply), GLSL against C++.
constexpr int kMapParams = 28;
constexpr int kMapFunctions = 6;

const char* const kMapProbeBody = R"(
  int f = int(param(caseIndex, 0));
  float p[27];
  for (int i = 0; i < 27; ++i) p[i] = param(caseIndex, i + 1);
  if (f == 0) {
    result = vec4(TexCoord_Transform(vec2(p[0], p[1]), vec2(p[2], p[3]), p[4], vec2(p[5], p[6])), 0.0, 0.0);
  } else if (f == 1) {
    result = vec4(NormalMap_Decode(vec3(p[0], p[1], p[2]), p[3]), 0.0);
  } else if (f == 2) {
    result = vec4(BumpMap_Normal(p[0], p[1], p[2], p[3], p[4]), 0.0);
  } else if (f == 3) {
    result = vec4(TangentSpace_ToWorld(vec3(p[0], p[1], p[2]), vec3(p[3], p[4], p[5]), p[6],
                                       vec3(p[7], p[8], p[9]), 1e-5), 0.0);
  } else {
    MaterialPoint m = Material_Apply(int(p[0]), vec3(p[1], p[2], p[3]), vec3(p[4], p[5], p[6]),
                                     vec3(p[7], p[8], p[9]), p[10], p[11], p[12], p[13], p[14], p[15],
                                     vec3(p[16], p[17], p[18]), vec3(p[19], p[20], p[21]),
                                     vec3(p[22], p[23], p[24]), vec3(p[25], p[26], 0.5), 0.75);
    result = f == 4 ? vec4(m.diffuse * m.occlusion + m.emission, m.mx)
                    : vec4(m.specular * m.gloss, m.k + float(m.model));
  }
)";

TEST(GlslMaps, MatchTheCppEvaluation) {
  std::mt19937_64 rng(7122026);
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  const int cases = 100 * kMapFunctions;
  std::vector<float> params;
  std::vector<Vec4> expected;
  for (int c = 0; c < cases; ++c) {
    const int f = c % kMapFunctions;
    std::vector<double> p(27);
    for (double& v : p) v = f1(u01(rng));
    if (f == 0) {
      p[4] = f1(6.0 * p[4] - 3.0);                        // rotation
      p[5] = f1(8.0 * p[5] - 4.0), p[6] = f1(8.0 * p[6] - 4.0);  // scale, either sign
    } else if (f == 2) {
      p[4] = f1(8.0 * p[4]);  // bump scale a
    } else if (f == 3) {
      const Vec3 N = f3(randomUnit(rng));
      Vec3 T = randomUnit(rng);
      while (glm::length(glm::cross(N, T)) < 0.2) T = randomUnit(rng);  // not near parallel
      const Vec3 n = f3(randomUnit(rng));
      const double values[10] = {n.x, n.y, n.z, T.x, T.y, T.z, p[6] < 0.5 ? -1.0 : 1.0, N.x, N.y, N.z};
      for (int i = 0; i < 10; ++i) p[std::size_t(i)] = f1(values[i]);
    } else if (f >= 4) {
      p[0] = double(c / kMapFunctions % 4);  // model 0, 1, 2, 3
      p[10] = f1(1.0 + 60.0 * p[10]);         // shininess
    }
    std::vector<float> row = {float(f)};
    for (double v : p) row.push_back(float(v));
    params.insert(params.end(), row.begin(), row.end());
    Vec4 e(0.0);
    if (f == 0) {
      e = Vec4(brdf::TexCoord_Transform(Vec2(p[0], p[1]), Vec2(p[2], p[3]), p[4], Vec2(p[5], p[6])), 0.0, 0.0);
    } else if (f == 1) {
      e = Vec4(brdf::NormalMap_Decode(Vec3(p[0], p[1], p[2]), p[3]), 0.0);
    } else if (f == 2) {
      e = Vec4(brdf::BumpMap_Normal(p[0], p[1], p[2], p[3], p[4]), 0.0);
    } else if (f == 3) {
      e = Vec4(brdf::TangentSpace_ToWorld(Vec3(p[0], p[1], p[2]), Vec3(p[3], p[4], p[5]), p[6],
                                          Vec3(p[7], p[8], p[9]), 1e-5), 0.0);
    } else {
      const brdf::MaterialPoint m = brdf::Material_Apply(
          int(p[0]), Vec3(p[1], p[2], p[3]), Vec3(p[4], p[5], p[6]), Vec3(p[7], p[8], p[9]), p[10], p[11],
          p[12], p[13], p[14], p[15], Vec3(p[16], p[17], p[18]), Vec3(p[19], p[20], p[21]),
          Vec3(p[22], p[23], p[24]), Vec3(p[25], p[26], 0.5), 0.75);
      e = f == 4 ? Vec4(m.diffuse * m.occlusion + m.emission, m.mx) : Vec4(m.specular * m.gloss, m.k + m.model);
    }
    expected.push_back(e);
  }
  const std::vector<float> got = evaluateGlslProbe(kMapProbeBody, kMapParams, params, cases);
  ASSERT_EQ(got.size(), std::size_t(4 * cases));
  // Exact float inputs and a handful of roundings (products, a normalization, llvmpipe's
  // cos/sin within a few ulps of arguments up to 3): 2e-6 relative to the case's scale.
  for (int c = 0; c < cases; ++c) {
    const Vec4& e = expected[std::size_t(c)];
    const double scale = std::max({1.0, std::abs(e.x), std::abs(e.y), std::abs(e.z), std::abs(e.w)});
    for (int i = 0; i < 4; ++i) {
      EXPECT_NEAR(got[std::size_t(4 * c + i)], e[i], 2e-6 * scale) << "case " << c << " function " << c % kMapFunctions
                                                                   << " component " << i;
    }
  }
}

}  // namespace
}  // namespace crossray
