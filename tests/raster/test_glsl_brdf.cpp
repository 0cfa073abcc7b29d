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

// Per case: function, N, L, V, T, diffuse, specular, m (shininess, slope or GGX alpha), my,
// k (or metallic), flag.
constexpr int kParams = 22;
constexpr int kPerFunction = 200;
constexpr int kFunctions = 6;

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
  } else if (f == 3) {
    result = vec4(F_Dielectric(m, my), 0.0, 0.0, 0.0);
  } else if (f == 4) {
    result = vec4(Phong_PerLight(N, L, V, D, S, m, normalized), 0.0);
  } else {
    result = vec4(GltfMetallicRoughness_PerLight(N, L, V, D, k, m), 0.0);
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
    if (f == 0 || f == 4)
      m = f1(1.0 + 63.0 * u01(rng));  // Blinn's or Phong's exponent
    else if (f == 3)
      m = f1(u01(rng)), my = f1(0.5 + 2.5 * u01(rng));  // L.H, eta
    else if (f == 5)
      m = f1(0.05 + 0.95 * u01(rng));  // GGX alpha (k is the metallic factor)
    else
      m = f1(0.05 + 0.6 * u01(rng)), my = f1(0.05 + 0.6 * u01(rng));  // Beckmann slopes
    const double k = f1(u01(rng));
    const float row[kParams] = {float(f),   float(N.x), float(N.y), float(N.z), float(L.x),
                                float(L.y), float(L.z), float(V.x), float(V.y), float(V.z),
                                float(T.x), float(T.y), float(T.z), float(D.x), float(D.y),
                                float(D.z), float(S.x), float(S.y), float(S.z), float(m),
                                float(my),  float(k)};
    params.insert(params.end(), row, row + kParams);
    Vec3 e(0.0);
    if (f == 0)
      e = brdf::BlinnPhong_PerLight(N, L, V, D, S, m, normalized);
    else if (f == 1)
      e = brdf::CookTorrance_PerLight(N, L, V, D, Vec3(1.0), brdf::eta_FromSpecular(S), m, k,
                                      normalized);
    else if (f == 2)
      e = brdf::CookTorranceAnisotropic_PerLight(N, T, L, V, D, Vec3(1.0),
                                                 brdf::eta_FromSpecular(S), m, my, k, normalized);
    else if (f == 3)
      e = Vec3(brdf::F_Dielectric(m, my), 0.0, 0.0);
    else if (f == 4)
      e = brdf::Phong_PerLight(N, L, V, D, S, m, normalized);
    else
      e = brdf::GltfMetallicRoughness_PerLight(N, L, V, D, k, m);
    expected.push_back(e);
    // Condition number of the case: how much a relative error of the inputs is amplified.
    // pow(N.H, m) and pow(R.L, m) turn d(N.H)/N.H and d(R.L)/R.L into m times that; the Beckmann
    // exponential exp(-(1 - (N.H)^2) / (m^2 (N.H)^2)) into 2 / (m^2 (N.H)^2) times that
    // (7.71, 7.72); GGX's D = a^2 / (pi (NoH^2 (a^2 - 1) + 1)^2) (glTF Appendix B) into
    // 4 NoH^2 |a^2 - 1| / (NoH^2 (a^2 - 1) + 1) times that.
    const double NoH = std::max(glm::dot(N, brdf::HalfVector(L, V)), 1e-3);
    const double slope = std::min(m, my);
    const double ggx = NoH * NoH * (m * m - 1.0) + 1.0;
    condition.push_back(f == 0 || f == 4 ? m
                        : f == 3         ? 1.0
                        : f == 5         ? 1.0 + 4.0 * NoH * NoH * std::abs(m * m - 1.0) / ggx
                                         : 2.0 / (slope * slope * NoH * NoH));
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
      EXPECT_NEAR(g, e[i], tolerance)
          << "case " << c << " function " << c % kFunctions << " channel " << i;
      ++compared;
    }
  }
  std::printf("largest error / tolerance: %.3f\n", worst);
  EXPECT_EQ(compared, 3 * cases);
}

// The texture-map functions of the shared source (TexCoord_Transform, NormalMap_Decode,
// BumpMap_Normal, TangentSpace_ToWorld, Material_Apply), GLSL against C++.
constexpr int kMapParams = 28;
constexpr int kMapFunctions = 7;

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
    MaterialFactors factors;
    factors.model = int(p[0]);
    factors.emission = vec3(p[1], p[2], p[3]);
    factors.diffuse = vec3(p[4], p[5], p[6]);
    factors.specular = vec3(p[7], p[8], p[9]);
    factors.shininess = p[10];
    factors.mx = p[11];
    factors.my = p[12];
    factors.k = p[13];
    factors.metallic = p[14];
    factors.roughness = p[15];
    factors.occlusionStrength = 0.5;
    MaterialTexels texels;
    texels.diffuse = vec3(p[16], p[17], p[18]);
    texels.gloss = vec3(p[19], p[20], p[21]);
    texels.emission = vec3(p[22], p[23], p[24]);
    texels.roughness = vec3(p[25], p[26], 0.5);
    texels.occlusion = 0.75;
    MaterialPoint m = Material_Apply(factors, texels);
    result = f == 4   ? vec4(m.diffuse * m.occlusion + m.emission, m.mx)
             : f == 5 ? vec4(m.specular * m.gloss, m.k + float(m.model))
                      : vec4(m.metallic, m.alpha, m.occlusion, float(m.model));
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
      p[4] = f1(6.0 * p[4] - 3.0);                               // rotation
      p[5] = f1(8.0 * p[5] - 4.0), p[6] = f1(8.0 * p[6] - 4.0);  // scale, either sign
    } else if (f == 2) {
      p[4] = f1(8.0 * p[4]);  // bump scale a
    } else if (f == 3) {
      const Vec3 N = f3(randomUnit(rng));
      Vec3 T = randomUnit(rng);
      while (glm::length(glm::cross(N, T)) < 0.2) T = randomUnit(rng);  // not near parallel
      const Vec3 n = f3(randomUnit(rng));
      const double values[10] = {n.x, n.y, n.z, T.x, T.y, T.z, p[6] < 0.5 ? -1.0 : 1.0,
                                 N.x, N.y, N.z};
      for (int i = 0; i < 10; ++i) p[std::size_t(i)] = f1(values[i]);
    } else if (f >= 4) {
      p[0] = double(c / kMapFunctions % 6);  // the six kModel* constants
      p[10] = f1(1.0 + 60.0 * p[10]);        // shininess
    }
    std::vector<float> row = {float(f)};
    for (double v : p) row.push_back(float(v));
    params.insert(params.end(), row.begin(), row.end());
    Vec4 e(0.0);
    if (f == 0) {
      e = Vec4(brdf::TexCoord_Transform(Vec2(p[0], p[1]), Vec2(p[2], p[3]), p[4], Vec2(p[5], p[6])),
               0.0, 0.0);
    } else if (f == 1) {
      e = Vec4(brdf::NormalMap_Decode(Vec3(p[0], p[1], p[2]), p[3]), 0.0);
    } else if (f == 2) {
      e = Vec4(brdf::BumpMap_Normal(p[0], p[1], p[2], p[3], p[4]), 0.0);
    } else if (f == 3) {
      e = Vec4(brdf::TangentSpace_ToWorld(Vec3(p[0], p[1], p[2]), Vec3(p[3], p[4], p[5]), p[6],
                                          Vec3(p[7], p[8], p[9]), 1e-5),
               0.0);
    } else {
      brdf::MaterialFactors factors;
      factors.model = int(p[0]);
      factors.emission = Vec3(p[1], p[2], p[3]);
      factors.diffuse = Vec3(p[4], p[5], p[6]);
      factors.specular = Vec3(p[7], p[8], p[9]);
      factors.shininess = p[10];
      factors.mx = p[11];
      factors.my = p[12];
      factors.k = p[13];
      factors.metallic = p[14];
      factors.roughness = p[15];
      factors.occlusionStrength = 0.5;
      brdf::MaterialTexels texels;
      texels.diffuse = Vec3(p[16], p[17], p[18]);
      texels.gloss = Vec3(p[19], p[20], p[21]);
      texels.emission = Vec3(p[22], p[23], p[24]);
      texels.roughness = Vec3(p[25], p[26], 0.5);
      texels.occlusion = 0.75;
      const brdf::MaterialPoint m = brdf::Material_Apply(factors, texels);
      e = f == 4   ? Vec4(m.diffuse * m.occlusion + m.emission, m.mx)
          : f == 5 ? Vec4(m.specular * m.gloss, m.k + m.model)
                   : Vec4(m.metallic, m.alpha, m.occlusion, double(m.model));
    }
    expected.push_back(e);
  }
  const std::vector<float> got = evaluateGlslProbe(kMapProbeBody, kMapParams, params, cases);
  ASSERT_EQ(got.size(), std::size_t(4 * cases));
  // Exact float inputs and a handful of roundings (products, a normalization, llvmpipe's
  // cos/sin within a few ulps of arguments up to 3): 2e-6 relative to the case's scale.
  for (int c = 0; c < cases; ++c) {
    const Vec4& e = expected[std::size_t(c)];
    const double scale =
        std::max({1.0, std::abs(e.x), std::abs(e.y), std::abs(e.z), std::abs(e.w)});
    for (int i = 0; i < 4; ++i) {
      EXPECT_NEAR(got[std::size_t(4 * c + i)], e[i], 2e-6 * scale)
          << "case " << c << " function " << c % kMapFunctions << " component " << i;
    }
  }
}

// The shared shading equation and its glue (lights.glsl, materials.glsl,
// shading_equation.glsl) on fixed cases, the GLSL build and the C++ build (which
// equationCasesInCpp mirrors case by case) each against values worked out by hand.
const char* const kEquationProbeBody = R"(
  Light point;
  point.type = kLightPoint;
  point.position = vec3(0.0, 0.0, 3.0);
  point.direction = vec3(0.0, 0.0, -1.0);
  point.color = vec3(3.0);
  point.attenuation = vec3(1.0, 0.5, 0.25);
  point.spotExponent = 1.0;
  point.spotFalloff = kSpotExponent;
  point.cosInner = 1.0;
  point.cosOuter = 0.0;
  Light spot = point;
  spot.type = kLightSpot;
  spot.direction = vec3(0.6, 0.0, -0.8);
  spot.color = vec3(1.0);
  spot.attenuation = vec3(1.0, 0.0, 0.0);
  spot.spotExponent = 2.0;
  Light sun = point;
  sun.type = kLightDirectional;
  sun.direction = vec3(-0.6, 0.0, -0.8);
  sun.color = vec3(2.0);
  vec3 P = vec3(0.0, 0.0, 1.0);
  vec3 N = vec3(0.0, 0.0, 1.0);
  MaterialPoint m;
  m.model = kModelBlinnPhong;
  m.emission = vec3(0.1, 0.2, 0.3);
  m.diffuse = vec3(0.8, 0.6, 0.4);
  m.specular = vec3(0.0);
  m.gloss = vec3(1.0);
  m.shininess = 8.0;
  m.mx = 0.3;
  m.my = 0.3;
  m.k = 0.5;
  m.occlusion = 0.5;
  SurfaceFrame frame;
  frame.N = N;
  frame.V = vec3(0.0, 0.0, 1.0);
  frame.tangent = vec3(1.0, 0.0, 1.0);
  if (caseIndex == 0) {
    LightSample s = Light_At(point, P);
    result = vec4(s.color, s.distance);
  } else if (caseIndex == 1) {
    LightSample s = Light_At(spot, P);
    result = vec4(s.color, s.distance);
  } else if (caseIndex == 2) {
    LightSample s = Light_At(sun, P);
    result = vec4(s.L, s.distance);
  } else if (caseIndex == 3) {
    Light behind = sun;
    behind.direction = vec3(0.0, 0.0, 1.0);
    Light black = sun;
    black.color = vec3(0.0);
    result = vec4(Light_Skipped(N, Light_At(behind, P)) ? 1.0 : 0.0,
                  Light_Skipped(N, Light_At(black, P)) ? 1.0 : 0.0,
                  Light_Skipped(N, Light_At(sun, P)) ? 1.0 : 0.0, 0.0);
  } else if (caseIndex == 4) {
    result = vec4(ShadingEquation_Unlit(m, vec3(0.5)), 0.0);
  } else if (caseIndex == 5) {
    result = vec4(ShadingEquation_AddLight(vec3(0.1), m, frame, Light_At(sun, P), false), 0.0);
  } else if (caseIndex == 6) {
    result = vec4(Material_Tangent(kModelCookTorranceAnisotropic, frame.tangent, N),
                  Material_Tangent(kModelCookTorrance, frame.tangent, N).z);
  } else if (caseIndex == 7) {
    CookTorranceParameters c = MetallicRoughness_ToCookTorrance(vec3(0.5, 0.25, 0.125), 0.3, 0.6);
    result = vec4(c.specular, c.m);
  } else if (caseIndex == 8) {
    CookTorranceParameters c = MetallicRoughness_ToCookTorrance(vec3(0.5, 0.25, 0.125), 0.3, 0.6);
    CookTorranceParameters clamped = MetallicRoughness_ToCookTorrance(vec3(0.5), 1.5, 0.05);
    result = vec4(c.k, clamped.k, clamped.m, clamped.specular.x);
  } else {
    NormalMaps maps;
    maps.hasNormalMap = true;
    maps.normalTexel = vec3(1.0, 0.5, 0.5);  // tangent-space +x
    maps.normalScale = 1.0;
    maps.hasHeightMap = true;  // the normal map wins
    maps.heights = vec4(1.0, 0.0, 0.0, 0.0);
    maps.bumpScale = 1.0;
    NormalMaps none = maps;
    none.hasNormalMap = false;
    none.hasHeightMap = false;
    result = vec4(NormalMaps_Apply(maps, vec3(1.0, 0.0, 0.0), 1.0, N),
                  NormalMaps_Apply(none, vec3(1.0, 0.0, 0.0), 1.0, N).z);
  }
)";

std::vector<Vec4> equationCasesInCpp() {
  using namespace brdf;
  Light point;
  point.type = kLightPoint;
  point.position = Vec3(0.0, 0.0, 3.0);
  point.direction = Vec3(0.0, 0.0, -1.0);
  point.color = Vec3(3.0);
  point.attenuation = Vec3(1.0, 0.5, 0.25);
  point.spotExponent = 1.0;
  point.spotFalloff = kSpotExponent;
  point.cosInner = 1.0;
  point.cosOuter = 0.0;
  Light spot = point;
  spot.type = kLightSpot;
  spot.direction = Vec3(0.6, 0.0, -0.8);
  spot.color = Vec3(1.0);
  spot.attenuation = Vec3(1.0, 0.0, 0.0);
  spot.spotExponent = 2.0;
  Light sun = point;
  sun.type = kLightDirectional;
  sun.direction = Vec3(-0.6, 0.0, -0.8);
  sun.color = Vec3(2.0);
  const Vec3 P(0.0, 0.0, 1.0), N(0.0, 0.0, 1.0);
  MaterialPoint m;
  m.model = kModelBlinnPhong;
  m.emission = Vec3(0.1, 0.2, 0.3);
  m.diffuse = Vec3(0.8, 0.6, 0.4);
  m.specular = Vec3(0.0);
  m.gloss = Vec3(1.0);
  m.shininess = 8.0;
  m.mx = m.my = 0.3;
  m.k = 0.5;
  m.occlusion = 0.5;
  SurfaceFrame frame;
  frame.N = N;
  frame.V = Vec3(0.0, 0.0, 1.0);
  frame.tangent = Vec3(1.0, 0.0, 1.0);
  std::vector<Vec4> out;
  LightSample s = Light_At(point, P);
  out.emplace_back(s.color, s.distance);
  s = Light_At(spot, P);
  out.emplace_back(s.color, s.distance);
  s = Light_At(sun, P);
  out.emplace_back(s.L, s.distance);
  Light behind = sun;
  behind.direction = Vec3(0.0, 0.0, 1.0);
  Light black = sun;
  black.color = Vec3(0.0);
  out.emplace_back(Light_Skipped(N, Light_At(behind, P)) ? 1.0 : 0.0,
                   Light_Skipped(N, Light_At(black, P)) ? 1.0 : 0.0,
                   Light_Skipped(N, Light_At(sun, P)) ? 1.0 : 0.0, 0.0);
  out.emplace_back(ShadingEquation_Unlit(m, Vec3(0.5)), 0.0);
  out.emplace_back(ShadingEquation_AddLight(Vec3(0.1), m, frame, Light_At(sun, P), false), 0.0);
  out.emplace_back(Material_Tangent(kModelCookTorranceAnisotropic, frame.tangent, N),
                   Material_Tangent(kModelCookTorrance, frame.tangent, N).z);
  const CookTorranceParameters c =
      MetallicRoughness_ToCookTorrance(Vec3(0.5, 0.25, 0.125), 0.3, 0.6);
  out.emplace_back(c.specular, c.m);
  const CookTorranceParameters clamped = MetallicRoughness_ToCookTorrance(Vec3(0.5), 1.5, 0.05);
  out.emplace_back(c.k, clamped.k, clamped.m, clamped.specular.x);
  NormalMaps maps;
  maps.hasNormalMap = true;
  maps.normalTexel = Vec3(1.0, 0.5, 0.5);
  maps.normalScale = 1.0;
  maps.hasHeightMap = true;
  maps.heights = Vec4(1.0, 0.0, 0.0, 0.0);
  maps.bumpScale = 1.0;
  NormalMaps none = maps;
  none.hasNormalMap = false;
  none.hasHeightMap = false;
  out.emplace_back(NormalMaps_Apply(maps, Vec3(1.0, 0.0, 0.0), 1.0, N),
                   NormalMaps_Apply(none, Vec3(1.0, 0.0, 0.0), 1.0, N).z);
  return out;
}

TEST(GlslShadingEquation, MatchesTheCppEvaluationAndTheWorkedValues) {
  // By hand. Point light d = 2: C0 / (1 + 0.5 d + 0.25 d^2) = 3 / 3 (7.3). Spot: -R.L = 0.8,
  // 0.8^2 (7.4). Sun: L = -direction, distance -1 (infinitely far). Skipped: behind the
  // surface, black, lit. Unlit: E + occlusion D A (7.28). One Blinn-Phong light without
  // specular: 0.1 + C (D (N.L)) with N.L = 0.8. Anisotropic tangent: (1, 0, 1) made orthogonal
  // to N; other models keep it. glTF metallic 0.3, roughness 0.6: S = 0.7 x 0.04 + 0.3 base,
  // m = 0.36, k = 0.35; clamped metallic 1.5 and roughness 0.05: k = 0, m = 0.01, S = base.
  // A normal map's tangent-space +x is the tangent; no map keeps N.
  const std::vector<Vec4> worked = {
      {1.0, 1.0, 1.0, 2.0},
      {0.64, 0.64, 0.64, 2.0},
      {0.6, 0.0, 0.8, -1.0},
      {1.0, 1.0, 0.0, 0.0},
      {0.3, 0.35, 0.4, 0.0},
      {0.1 + 2.0 * 0.8 * 0.8, 0.1 + 2.0 * 0.6 * 0.8, 0.1 + 2.0 * 0.4 * 0.8, 0.0},
      {1.0, 0.0, 0.0, 1.0},
      {0.028 + 0.15, 0.028 + 0.075, 0.028 + 0.0375, 0.36},
      {0.35, 0.0, 0.01, 0.5},
      {1.0, 0.0, 0.0, 1.0},
  };
  const int cases = int(worked.size());
  const std::vector<Vec4> cpp = equationCasesInCpp();
  ASSERT_EQ(cpp.size(), worked.size());
  const std::vector<float> unused(std::size_t(cases), 0.0f);
  const std::vector<float> got = evaluateGlslProbe(kEquationProbeBody, 1, unused, cases);
  ASSERT_EQ(got.size(), std::size_t(4 * cases));
  for (int c = 0; c < cases; ++c) {
    for (int i = 0; i < 4; ++i) {
      const double w = worked[std::size_t(c)][i];
      EXPECT_NEAR(cpp[std::size_t(c)][i], w, 1e-15) << "C++, case " << c << " component " << i;
      EXPECT_NEAR(got[std::size_t(4 * c + i)], w, 1e-6) << "GLSL, case " << c << " component " << i;
    }
  }
}

}  // namespace
}  // namespace crossray
