// glTF 2.0's metallic-roughness BRDF (the glTF specification's Appendix B, as the Khronos glTF
// Sample Viewer evaluates it) in the shared source, against values worked out here: a pixel's
// terms by hand, and D and V by another route through the algebra (tan^2 in place of cos^2 in
// D, Smith's Lambda functions in place of the Sample Viewer's height-correlated V), so a slip
// in the shared file does not reappear in its own test.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "math/types.hpp"
#include "shading/brdf.hpp"

namespace crossray {
namespace {

// GGX with the angle theta between N and H: 1 / (pi alpha^2 cos^4 (1 + tan^2 / alpha^2)^2).
double ggxFromAngle(double theta, double alpha) {
  const double c = std::cos(theta), t = std::tan(theta);
  const double s = 1.0 + t * t / (alpha * alpha);
  return 1.0 / (kPi * alpha * alpha * c * c * c * c * s * s);
}

// Smith's Lambda for GGX at the angle theta from N: (sqrt(1 + alpha^2 tan^2) - 1) / 2.
double lambda(double theta, double alpha) {
  const double t = std::tan(theta);
  return 0.5 * (std::sqrt(1.0 + alpha * alpha * t * t) - 1.0);
}

// Height-correlated G2 = 1 / (1 + Lambda(L) + Lambda(V)) over 4 (N.L)(N.V).
double visibilityFromLambda(double thetaL, double thetaV, double alpha) {
  const double g2 = 1.0 / (1.0 + lambda(thetaL, alpha) + lambda(thetaV, alpha));
  return g2 / (4.0 * std::cos(thetaL) * std::cos(thetaV));
}

TEST(GltfBrdf, DistributionIsGgxByTheTangentForm) {
  for (double alpha : {0.05, 0.25, 0.6, 1.0}) {
    for (double theta : {0.0, 0.1, 0.4, 0.9, 1.3}) {
      const double want = ggxFromAngle(theta, alpha);
      EXPECT_NEAR(brdf::D_GGX(std::cos(theta), alpha), want, 1e-12 * want) << alpha << " " << theta;
    }
  }
  EXPECT_EQ(brdf::D_GGX(0.0, 0.5), 0.0);  // chi+(N.H)
  EXPECT_EQ(brdf::D_GGX(-0.3, 0.5), 0.0);
  // alpha = 1: the uniform 1/pi.
  EXPECT_NEAR(brdf::D_GGX(0.37, 1.0), 1.0 / kPi, 1e-15);
}

TEST(GltfBrdf, VisibilityIsSmithHeightCorrelatedByLambda) {
  for (double alpha : {0.05, 0.25, 0.6, 1.0}) {
    for (double thetaL : {0.0, 0.3, 0.8, 1.4}) {
      for (double thetaV : {0.0, 0.5, 1.2}) {
        const double want = visibilityFromLambda(thetaL, thetaV, alpha);
        EXPECT_NEAR(brdf::V_GGX(std::cos(thetaL), std::cos(thetaV), alpha), want, 1e-12 * want);
      }
    }
  }
  EXPECT_EQ(brdf::V_GGX(0.0, 0.0, 0.5), 0.0);
}

TEST(GltfBrdf, SchlickWeightIsTheFifthPower) {
  EXPECT_EQ(brdf::Schlick_Weight(1.0), 0.0);
  EXPECT_EQ(brdf::Schlick_Weight(0.0), 1.0);
  EXPECT_NEAR(brdf::Schlick_Weight(0.5), 1.0 / 32.0, 1e-17);
  EXPECT_NEAR(brdf::Schlick_Weight(-0.5), 1.0 / 32.0, 1e-17);  // |V.H|
}

// The ground z = 0 seen from V = +z, lit from L = (0, 3, 4)/5: H = (0, 0.6, 1.8)/sqrt(3.6),
// N.L = 0.8, N.V = 1, N.H = V.H = 1.8/sqrt(3.6) = 0.9486833. Roughness 0.5: alpha = 0.25,
// D = alpha^2 / (pi ((N.H)^2 (alpha^2 - 1) + 1)^2) = 0.0625 / (pi 0.15625^2) = 0.8148733,
// V = 0.5 / (0.8 sqrt(1) + 1 sqrt(0.64 0.9375 + 0.0625)) = 0.5 / (0.8 + 0.8139410) = 0.3098007,
// weight = (1 - 0.9486833)^5 = 3.558719e-7, dielectric F = 0.04 + 0.96 weight = 0.04000034.
const brdf::real3 kN(0.0, 0.0, 1.0), kV(0.0, 0.0, 1.0), kL(0.0, 0.6, 0.8);
const brdf::real3 kBase(0.8, 0.5, 0.2);

TEST(GltfBrdf, HandWorkedTermsOfOnePoint) {
  const double NoH = 1.8 / std::sqrt(3.6);
  EXPECT_NEAR(brdf::D_GGX(NoH, 0.25), 0.0625 / (kPi * 0.15625 * 0.15625), 1e-14);
  EXPECT_NEAR(brdf::D_GGX(NoH, 0.25), 0.8148733086, 1e-10);
  EXPECT_NEAR(brdf::V_GGX(0.8, 1.0, 0.25), 0.3098006623, 1e-10);
  EXPECT_NEAR(brdf::Schlick_Weight(NoH), 3.558718906e-7, 1e-15);
}

TEST(GltfBrdf, DielectricIsFresnelMixOfLambertOverPiAndTheSpecularLayer) {
  // ((1 - F) c / pi + F D V) N.L per channel.
  const brdf::real3 got = brdf::GltfMetallicRoughness_PerLight(kN, kL, kV, kBase, 0.0, 0.25);
  EXPECT_NEAR(got.x, 0.2036479388, 1e-10);
  EXPECT_NEAR(got.y, 0.1303093671, 1e-10);
  EXPECT_NEAR(got.z, 0.0569707954, 1e-10);
}

TEST(GltfBrdf, MetalIsConductorFresnelOfTheBaseColourTimesTheSpecularLayer) {
  // (c + (1 - c) weight) D V N.L per channel: no diffuse.
  const brdf::real3 got = brdf::GltfMetallicRoughness_PerLight(kN, kL, kV, kBase, 1.0, 0.25);
  EXPECT_NEAR(got.x, 0.1615669204, 1e-10);
  EXPECT_NEAR(got.y, 0.1009793522, 1e-10);
  EXPECT_NEAR(got.z, 0.0403917840, 1e-10);
}

TEST(GltfBrdf, MetallicMixesLinearly) {
  const brdf::real3 d = brdf::GltfMetallicRoughness_PerLight(kN, kL, kV, kBase, 0.0, 0.25);
  const brdf::real3 m = brdf::GltfMetallicRoughness_PerLight(kN, kL, kV, kBase, 1.0, 0.25);
  const brdf::real3 h = brdf::GltfMetallicRoughness_PerLight(kN, kL, kV, kBase, 0.3, 0.25);
  for (int c = 0; c < 3; ++c) EXPECT_NEAR(h[c], 0.7 * d[c] + 0.3 * m[c], 1e-15);
}

TEST(GltfBrdf, RandomDirectionsAgreeWithTheIndependentRoute) {
  std::mt19937 rng(17);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  int checked = 0;
  while (checked < 200) {
    const brdf::real3 L = glm::normalize(brdf::real3(u(rng), u(rng), u(rng)));
    const brdf::real3 V = glm::normalize(brdf::real3(u(rng), u(rng), u(rng)));
    if (L.z <= 0.05 || V.z <= 0.05) continue;
    const double alpha = 0.1 + 0.9 * (0.5 + 0.5 * u(rng));
    const double metallic = 0.5 + 0.5 * u(rng);
    const brdf::real3 H = glm::normalize(L + V);
    const double D = ggxFromAngle(std::acos(H.z), alpha);
    const double Vis = visibilityFromLambda(std::acos(L.z), std::acos(V.z), alpha);
    const double w = std::pow(1.0 - glm::dot(V, H), 5.0);
    const double F = 0.04 + 0.96 * w;
    const brdf::real3 got = brdf::GltfMetallicRoughness_PerLight(kN, L, V, kBase, metallic, alpha);
    for (int c = 0; c < 3; ++c) {
      const double dielectric = (1.0 - F) * kBase[c] / kPi + F * D * Vis;
      const double metal = (kBase[c] + (1.0 - kBase[c]) * w) * D * Vis;
      const double want = ((1.0 - metallic) * dielectric + metallic * metal) * L.z;
      EXPECT_NEAR(got[c], want, 1e-11 * std::max(1.0, want));
    }
    ++checked;
  }
}

TEST(GltfBrdf, NoLightFromBehind) {
  const brdf::real3 below(0.0, 0.6, -0.8);
  EXPECT_EQ(brdf::GltfMetallicRoughness_PerLight(kN, below, kV, kBase, 0.0, 0.25),
            brdf::real3(0.0));
}

TEST(GltfBrdf, MaterialApplyKeepsTheGltfModelWithTexelTimesFactor) {
  brdf::MaterialFactors f{};
  f.model = brdf::kModelGltfMetallicRoughness;
  f.diffuse = kBase;
  f.metallic = 0.8;
  f.roughness = 0.5;
  brdf::MaterialTexels t{};
  t.diffuse = brdf::real3(0.5);
  t.gloss = brdf::real3(1.0);
  t.emission = brdf::real3(1.0);
  t.roughness = brdf::real3(1.0, 0.8, 0.5);  // glTF: G roughness, B metallic
  t.occlusion = 1.0;
  const brdf::MaterialPoint p = brdf::Material_Apply(f, t);
  EXPECT_EQ(p.model, brdf::kModelGltfMetallicRoughness);
  EXPECT_NEAR(p.metallic, 0.4, 1e-16);
  EXPECT_NEAR(p.alpha, 0.16, 1e-16);  // (0.5 0.8)^2
  EXPECT_EQ(p.diffuse, kBase * 0.5);
  // Per light, the glTF BRDF whatever the Lambert choice (the spec's diffuse is c/pi).
  const brdf::real3 T(1.0, 0.0, 0.0);
  const brdf::real3 want =
      brdf::GltfMetallicRoughness_PerLight(kN, kL, kV, p.diffuse, p.metallic, p.alpha);
  EXPECT_EQ(brdf::Material_PerLight(p, kN, T, kL, kV, false), want);
  EXPECT_EQ(brdf::Material_PerLight(p, kN, T, kL, kV, true), want);
  // Roughness 0 keeps alpha at its floor.
  f.roughness = 0.0;
  EXPECT_EQ(brdf::Material_Apply(f, t).alpha, brdf::kMinGgxAlpha);
}

TEST(GltfBrdf, TheBookMappingIsUnchanged) {
  brdf::MaterialFactors f{};
  f.model = brdf::kModelMetallicRoughness;
  f.diffuse = kBase;
  f.metallic = 0.0;
  f.roughness = 0.5;
  brdf::MaterialTexels t{};
  t.diffuse = t.gloss = t.emission = t.roughness = brdf::real3(1.0);
  t.occlusion = 1.0;
  const brdf::MaterialPoint p = brdf::Material_Apply(f, t);
  EXPECT_EQ(p.model, brdf::kModelCookTorrance);
  EXPECT_EQ(p.mx, 0.25);
  EXPECT_EQ(p.k, 0.5);
}

}  // namespace
}  // namespace crossray
