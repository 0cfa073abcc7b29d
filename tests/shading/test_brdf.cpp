// The shared BRDF (src/shading/*.glsl through shading/brdf.hpp) against closed forms worked out
// here, independently, from the book's equations: the expected values take another route
// through the algebra (tan/sin Fresnel instead of the g form, tan^2 instead of cos^2 in the
// Beckmann exponent, the tangent-space G, the identity of Ex 7.4), so a slip in the shared
// file does not reappear in its own test.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <initializer_list>
#include <random>

#include "math/types.hpp"
#include "shading/brdf.hpp"

namespace crossray {
namespace {

// Unit vector from spherical coordinates (C.13): theta azimuth from +x, phi polar from +z.
Vec3 spherical(double theta, double phi) {
  return {std::sin(phi) * std::cos(theta), std::sin(phi) * std::sin(theta), std::cos(phi)};
}

double degrees(double d) { return d * kPi / 180.0; }

// Fresnel from the angles (7.56)-(7.58) and Snell's law (6.91), eta = eta2/eta1; 1 past the
// critical angle.
double fresnelFromAngles(double theta1, double eta) {
  const double sin2 = std::sin(theta1) / eta;
  if (sin2 >= 1.0) return 1.0;
  const double theta2 = std::asin(sin2);
  const double tp = std::tan(theta1 - theta2) / std::tan(theta1 + theta2);
  const double ts = std::sin(theta1 - theta2) / std::sin(theta1 + theta2);
  return 0.5 * (tp * tp + ts * ts);
}

// (7.71) with the exponent written as -tan^2(alpha)/m^2, alpha the angle between N and H.
double beckmannFromAngle(double alpha, double m) {
  const double t = std::tan(alpha);
  const double c = std::cos(alpha);
  return std::exp(-t * t / (m * m)) / (4.0 * m * m * c * c * c * c);
}

// Relative difference, for values whose scale varies over many decades.
double relativeError(double actual, double expected) {
  return std::abs(actual - expected) / std::abs(expected);
}

// Double-precision rounding in a few dozen operations stays near 1e-15; 1e-12 leaves room for
// the conditioning of acos/asin/tan in the independent evaluations, and is still far below any
// real mistake in a formula (those change values in the first few digits).
constexpr double kRelTol = 1e-12;

// ------------------------------------------------------------------------------ Blinn-Phong

TEST(BlinnPhong, HighlightMatchesHandComputedValue) {
  const Vec3 N(0.0, 0.0, 1.0);
  const Vec3 L(0.6, 0.0, 0.8);
  const Vec3 V(0.0, 0.6, 0.8);
  const Vec3 diffuse(0.5, 0.25, 0.125);
  const Vec3 specular(1.0, 0.5, 0.25);
  const double m = 32.0;
  // Ex 7.4: (N.H)^m = [(N.L + N.V)^2 / (2 (L.V + 1))]^(m/2) = (2.56 / 3.28)^16.
  const double highlight = std::pow(2.56 / 3.28, m / 2.0);
  const Vec3 got = brdf::BlinnPhong_PerLight(N, L, V, diffuse, specular, m, false);
  for (int c = 0; c < 3; ++c) {
    EXPECT_LT(relativeError(got[c], diffuse[c] * 0.8 + specular[c] * highlight), kRelTol) << c;
  }
}

TEST(BlinnPhong, LightBehindSurfaceHasNoHighlightEvenWhenNdotHIsPositive) {
  // Ex 7.3: light just below the horizon, viewer close to the normal on the other side.
  const Vec3 N(0.0, 0.0, 1.0);
  const Vec3 L = glm::normalize(Vec3(1.0, 0.0, -0.2));
  const Vec3 V = glm::normalize(Vec3(-0.2, 0.0, 1.0));
  const Vec3 H = glm::normalize(L + V);
  ASSERT_LT(glm::dot(N, L), 0.0);
  ASSERT_GT(glm::dot(N, H), 0.7);  // (N.H)^8 alone would be about 0.06
  EXPECT_EQ(brdf::Fs_BlinnPhong(glm::dot(N, L), glm::dot(N, H), 8.0), 0.0);
  EXPECT_EQ(brdf::BlinnPhong_PerLight(N, L, V, Vec3(1.0), Vec3(1.0), 8.0, false), Vec3(0.0));
}

TEST(BlinnPhong, NormalizedLambertIsTheBookTermOverPi) {
  const Vec3 N(0.0, 0.0, 1.0);
  const Vec3 L(0.0, 0.6, 0.8);
  const Vec3 V(0.0, 0.0, 1.0);
  const Vec3 diffuse(0.9, 0.5, 0.1);
  const Vec3 book = brdf::BlinnPhong_PerLight(N, L, V, diffuse, Vec3(0.0), 10.0, false);
  const Vec3 normalized = brdf::BlinnPhong_PerLight(N, L, V, diffuse, Vec3(0.0), 10.0, true);
  for (int c = 0; c < 3; ++c) {
    EXPECT_LT(relativeError(book[c], diffuse[c] * 0.8), kRelTol);
    EXPECT_LT(relativeError(normalized[c], diffuse[c] * 0.8 / kPi), kRelTol);
  }
}

TEST(BlinnPhong, ViewerOppositeTheLightLeavesOnlyTheDiffuseTerm) {
  // L = -V: H is undefined; the shared code must not turn that into a NaN.
  const Vec3 N(0.0, 0.0, 1.0);
  const Vec3 L(0.6, 0.0, 0.8);
  const Vec3 got = brdf::BlinnPhong_PerLight(N, L, -L, Vec3(0.5), Vec3(1.0), 16.0, false);
  EXPECT_EQ(got, Vec3(0.5 * 0.8));
}

// ------------------------------------------------------------------------------------ Phong

TEST(Phong, HighlightInThePlaneOfIncidenceIsTheCosineOfTheAngleToTheMirrorDirection) {
  // V 30 degrees from N on one side, L 60 degrees on the other, all in the xz plane: R, the
  // reflection of V (7.7), is 30 degrees from N on L's side, so R.L = cos(30 deg) and
  // (R.L)^8 = (3/4)^4 exactly. H is 15 degrees from N: Blinn's (N.H)^8 = cos^8(15 deg).
  const Vec3 N(0.0, 0.0, 1.0);
  const Vec3 V = spherical(kPi, degrees(30.0));
  const Vec3 L = spherical(0.0, degrees(60.0));
  const Vec3 diffuse(0.5, 0.25, 0.125);
  const Vec3 specular(1.0, 0.5, 0.25);
  const double m = 8.0;
  const double RoL = glm::dot(brdf::Reflect_Mirror(N, V), L);
  EXPECT_LT(relativeError(RoL, std::sqrt(3.0) / 2.0), kRelTol);
  EXPECT_LT(relativeError(brdf::Fs_Phong(glm::dot(N, L), RoL, m), 81.0 / 256.0), kRelTol);
  const Vec3 phong = brdf::Phong_PerLight(N, L, V, diffuse, specular, m, false);
  const Vec3 blinn = brdf::BlinnPhong_PerLight(N, L, V, diffuse, specular, m, false);
  for (int c = 0; c < 3; ++c) {
    EXPECT_LT(relativeError(phong[c], diffuse[c] * 0.5 + specular[c] * 81.0 / 256.0), kRelTol);
    // The same light and viewer under Blinn-Phong: the lobe about H is wider for the same m.
    const double blinnLobe = std::pow(std::cos(degrees(15.0)), m);
    EXPECT_LT(relativeError(blinn[c], diffuse[c] * 0.5 + specular[c] * blinnLobe), kRelTol);
    EXPECT_LT(relativeError(blinn[c] - phong[c], specular[c] * (blinnLobe - 81.0 / 256.0)), 1e-11);
  }
}

TEST(Phong, OutOfPlaneHighlightIsViewerDotReflectedLight) {
  // The other form of (7.7): R.L = V.R_L with R_L = 2 (N.L) N - L the reflection of L, here
  // (-0.6, 0, 0.8), so R.L = 0.64 for V = (0, 0.6, 0.8).
  const Vec3 N(0.0, 0.0, 1.0);
  const Vec3 L(0.6, 0.0, 0.8);
  const Vec3 V(0.0, 0.6, 0.8);
  const Vec3 diffuse(0.5, 0.25, 0.125);
  const Vec3 specular(1.0, 0.5, 0.25);
  const Vec3 got = brdf::Phong_PerLight(N, L, V, diffuse, specular, 32.0, false);
  for (int c = 0; c < 3; ++c) {
    EXPECT_LT(relativeError(got[c], diffuse[c] * 0.8 + specular[c] * std::pow(0.64, 32.0)), kRelTol)
        << c;
  }
}

TEST(Phong, LightMoreThanARightAngleFromTheMirrorDirectionLeavesOnlyTheDiffuseTerm) {
  // R 30 degrees from N toward +x, L 70 degrees toward -x: 100 degrees apart, R.L < 0.
  const Vec3 N(0.0, 0.0, 1.0);
  const Vec3 V = spherical(kPi, degrees(30.0));
  const Vec3 L = spherical(kPi, degrees(70.0));
  ASSERT_LT(glm::dot(brdf::Reflect_Mirror(N, V), L), 0.0);
  EXPECT_EQ(brdf::Fs_Phong(glm::dot(N, L), glm::dot(brdf::Reflect_Mirror(N, V), L), 4.0), 0.0);
  const Vec3 diffuse(0.5, 0.25, 0.125);
  const Vec3 got = brdf::Phong_PerLight(N, L, V, diffuse, Vec3(1.0), 4.0, false);
  for (int c = 0; c < 3; ++c) {
    EXPECT_LT(relativeError(got[c], diffuse[c] * std::cos(degrees(70.0))), kRelTol) << c;
  }
}

TEST(Phong, LightBehindTheSurfaceGivesNothingEvenWhenRdotLIsPositive) {
  // L 95 degrees from N on R's side: 65 degrees from R, so (R.L)^4 alone would be about 0.03.
  const Vec3 N(0.0, 0.0, 1.0);
  const Vec3 V = spherical(kPi, degrees(30.0));
  const Vec3 L = spherical(0.0, degrees(95.0));
  const double RoL = glm::dot(brdf::Reflect_Mirror(N, V), L);
  ASSERT_LT(glm::dot(N, L), 0.0);
  ASSERT_GT(RoL, 0.4);
  EXPECT_EQ(brdf::Fs_Phong(glm::dot(N, L), RoL, 4.0), 0.0);
  EXPECT_EQ(brdf::Phong_PerLight(N, L, V, Vec3(1.0), Vec3(1.0), 4.0, false), Vec3(0.0));
}

TEST(Phong, NormalizedLambertAndNoSpecularColourLeaveTheDiffuseTermOverPi) {
  const Vec3 N(0.0, 0.0, 1.0);
  const Vec3 L(0.0, 0.6, 0.8);
  const Vec3 diffuse(0.9, 0.5, 0.1);
  // V the mirror image of L: R = L, the peak of the lobe; S = 0 has none.
  const Vec3 V(0.0, -0.6, 0.8);
  ASSERT_EQ(brdf::Reflect_Mirror(N, V), L);
  const Vec3 got = brdf::Phong_PerLight(N, L, V, diffuse, Vec3(0.0), 10.0, true);
  for (int c = 0; c < 3; ++c) EXPECT_LT(relativeError(got[c], diffuse[c] * 0.8 / kPi), kRelTol);
}

// ---------------------------------------------------------------------------------- Fresnel

TEST(Fresnel, NormalIncidenceIsTheSquaredIndexRatio) {
  for (double eta : {1.0 / 1.33, 1.33, 1.5, 2.4}) {
    const double expected = (eta - 1.0) * (eta - 1.0) / ((eta + 1.0) * (eta + 1.0));  // (7.69)
    EXPECT_NEAR(brdf::F_Dielectric(1.0, eta), expected, 1e-15) << eta;
  }
}

TEST(Fresnel, GrazingIncidenceReflectsEverything) {
  for (double eta : {1.33, 1.5, 2.4}) {
    EXPECT_EQ(brdf::F_Dielectric(0.0, eta), 1.0);
    // dF/d(L.H) at 0 is about -4/sqrt(eta^2 - 1), so 1e-8 from grazing F is within 1e-7 of 1.
    EXPECT_NEAR(brdf::F_Dielectric(1e-8, eta), 1.0, 1e-7);
  }
}

TEST(Fresnel, ExactFormEqualsTanSinFormAtRandomAngles) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> angle(0.01, kPi / 2.0 - 0.01);
  std::uniform_real_distribution<double> index(1.05, 3.0);
  for (int i = 0; i < 2000; ++i) {
    const double theta1 = angle(rng);
    // Half the samples leave the denser medium (eta < 1), some of them past the critical angle.
    const double eta = (i % 2 == 0) ? index(rng) : 1.0 / index(rng);
    const double expected = fresnelFromAngles(theta1, eta);
    // Absolute: F is in [0, 1] and tan/sin lose a few digits near Brewster's angle.
    EXPECT_NEAR(brdf::F_Dielectric(std::cos(theta1), eta), expected, 1e-12)
        << "theta1 " << theta1 << " eta " << eta;
  }
}

TEST(Fresnel, TotalInternalReflectionGivesOne) {
  const double eta = 1.0 / 1.33;  // water to air
  const double critical = std::asin(eta);
  EXPECT_EQ(brdf::F_Dielectric(std::cos(critical + 1e-3), eta), 1.0);
  EXPECT_EQ(brdf::F_Dielectric(std::cos(degrees(80.0)), eta), 1.0);
  EXPECT_LT(brdf::F_Dielectric(std::cos(critical - 1e-3), eta), 1.0);
}

TEST(Fresnel, PerChannelMatchesScalar) {
  const Vec3 eta(1.2, 1.5, 2.0);
  const Vec3 F = brdf::F_Dielectric(0.4, eta);
  for (int c = 0; c < 3; ++c) { EXPECT_EQ(F[c], brdf::F_Dielectric(0.4, eta[c])); }
}

TEST(Fresnel, IndexFromSpecularColourRoundTrips) {
  // (7.70): S = 0.04 is the classic glass, sqrt(S) = 0.2, eta = 1.2 / 0.8 = 1.5.
  EXPECT_NEAR(brdf::eta_FromSpecular(0.04), 1.5, 1e-15);
  for (double S : {0.0, 0.02, 0.04, 0.25, 0.5, 0.9}) {
    const double eta = brdf::eta_FromSpecular(S);
    EXPECT_LT(std::abs(eta - (1.0 + std::sqrt(S)) / (1.0 - std::sqrt(S))), 1e-14 * eta);
    EXPECT_NEAR(brdf::F_Dielectric(1.0, eta), S, 1e-15) << S;  // (7.69) inverts (7.70)
  }
  const Vec3 eta = brdf::eta_FromSpecular(Vec3(0.02, 0.04, 0.9));
  EXPECT_EQ(eta.y, brdf::eta_FromSpecular(0.04));
}

TEST(Fresnel, FullSpecularColourIsClampedNotInfinite) {
  const double eta = brdf::eta_FromSpecular(1.0);
  ASSERT_TRUE(std::isfinite(eta));
  // The clamp at S = 0.9999 (7.70 divides by zero at 1) survives the round trip.
  EXPECT_NEAR(brdf::F_Dielectric(1.0, eta), 0.9999, 1e-12);
  EXPECT_EQ(brdf::eta_FromSpecular(1.5), eta);
}

// --------------------------------------------------------------------------------- Beckmann

TEST(Beckmann, PeakUsesTheBookConstant) {
  // (7.71) at N.H = 1: 1/(4 m^2), not the normalized 1/(pi m^2).
  for (double m : {0.1, 0.25, 0.6, 1.0}) {
    EXPECT_LT(relativeError(brdf::D_Beckmann(1.0, m), 1.0 / (4.0 * m * m)), 1e-15) << m;
  }
}

TEST(Beckmann, MatchesTheTangentFormOffPeak) {
  for (double m : {0.1, 0.25, 0.6, 1.0}) {
    for (double alpha : {0.05, 0.2, 0.5, 1.0, 1.4}) {
      const double expected = beckmannFromAngle(alpha, m);
      if (expected < 1e-280) continue;  // underflows for the sharp lobes far out
      EXPECT_LT(relativeError(brdf::D_Beckmann(std::cos(alpha), m), expected), kRelTol)
          << "m " << m << " alpha " << alpha;
    }
  }
}

TEST(Beckmann, BackFacingFacetsHaveNoDensity) {
  EXPECT_EQ(brdf::D_Beckmann(0.0, 0.3), 0.0);
  EXPECT_EQ(brdf::D_Beckmann(-0.5, 0.3), 0.0);
  EXPECT_EQ(brdf::D_BeckmannAnisotropic(-0.5, 0.3, 0.2, 0.4), 0.0);
}

TEST(Beckmann, GrazingHalfVectorUnderflowsToZeroNotNaN) {
  // (N.H)^2 = 1e-340 underflows to 0 in double, as (N.H)^4 does in float for N.H < 1e-10.
  EXPECT_EQ(brdf::D_Beckmann(1e-170, 0.3), 0.0);
  EXPECT_EQ(brdf::D_BeckmannAnisotropic(1e-170, 0.5, 0.2, 0.4), 0.0);
  EXPECT_EQ(brdf::D_Beckmann(1e-3, 0.3), 0.0);  // exp(-1.1e7) is 0 but (N.H)^4 is not
}

TEST(BeckmannAnisotropic, EqualSlopesGiveTheIsotropicDistribution) {
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  const Vec3 N(0.0, 0.0, 1.0);
  const Vec3 T(1.0, 0.0, 0.0);
  for (int i = 0; i < 500; ++i) {
    const Vec3 H = spherical(2.0 * kPi * unit(rng), 1.5 * unit(rng));
    const double m = 0.05 + unit(rng);
    const double NoH = glm::dot(N, H);
    const double iso = brdf::D_Beckmann(NoH, m);
    const double aniso = brdf::D_BeckmannAnisotropic(NoH, brdf::ToP2_FromHalfVector(N, T, H), m, m);
    if (iso < 1e-280) continue;
    EXPECT_LT(relativeError(aniso, iso), kRelTol) << "m " << m << " N.H " << NoH;
  }
}

TEST(BeckmannAnisotropic, MatchesTheClosedFormInAnyFrame) {
  // (7.72) with (N.H)^2 - 1 over (N.H)^2 = -tan^2(alpha) and (T.P) = cos(azimuth of H).
  // The frame is tilted so that N, T are not axes; in it H has polar angle alpha, azimuth beta.
  const Vec3 N = glm::normalize(Vec3(0.3, -0.2, 1.0));
  const Vec3 T = glm::normalize(glm::cross(Vec3(0.0, 1.0, 0.0), N));
  const Vec3 B = glm::cross(N, T);
  const double mx = 0.15, my = 0.45;
  for (double alpha : {0.1, 0.3, 0.6}) {
    for (double beta : {0.0, 0.4, 1.2, 2.5, 4.0}) {
      const Vec3 H =
          std::sin(alpha) * (std::cos(beta) * T + std::sin(beta) * B) + std::cos(alpha) * N;
      const double t2 = std::tan(alpha) * std::tan(alpha);
      const double c = std::cos(alpha);
      const double slope2 =
          std::cos(beta) * std::cos(beta) / (mx * mx) + std::sin(beta) * std::sin(beta) / (my * my);
      const double expected = std::exp(-t2 * slope2) / (4.0 * mx * my * c * c * c * c);
      const double ToP2 = brdf::ToP2_FromHalfVector(N, T, H);
      EXPECT_NEAR(ToP2, std::cos(beta) * std::cos(beta), 1e-14);
      EXPECT_LT(relativeError(brdf::D_BeckmannAnisotropic(glm::dot(N, H), ToP2, mx, my), expected),
                kRelTol)
          << "alpha " << alpha << " beta " << beta;
    }
  }
  // Tangent space (7.88-7.89): (T.P)^2 = Hx^2 / (Hx^2 + Hy^2).
  const Vec3 Ht = glm::normalize(Vec3(0.3, 0.4, 2.0));
  EXPECT_NEAR(brdf::ToP2_FromHalfVector(Vec3(0, 0, 1), Vec3(1, 0, 0), Ht),
              Ht.x * Ht.x / (Ht.x * Ht.x + Ht.y * Ht.y), 1e-15);
}

TEST(BeckmannAnisotropic, HalfVectorAlongTheNormalIsThePeak) {
  // P of (7.73) is undefined there; the value must still be 1/(4 mx my), not a NaN.
  const Vec3 N = glm::normalize(Vec3(1.0, 2.0, 3.0));
  const Vec3 T = glm::normalize(glm::cross(N, Vec3(0.0, 0.0, 1.0)));
  const double ToP2 = brdf::ToP2_FromHalfVector(N, T, N);
  ASSERT_TRUE(std::isfinite(ToP2));
  EXPECT_LT(relativeError(brdf::D_BeckmannAnisotropic(1.0, ToP2, 0.2, 0.5), 1.0 / (4.0 * 0.1)),
            1e-15);
}

// --------------------------------------------------------------------- Geometric attenuation

// The tangent-space form (7.87): G = 2 Hz min(Vz, Lz) / (L.H), saturated.
double gTangentSpace(const Vec3& L, const Vec3& V) {
  const Vec3 H = glm::normalize(L + V);
  return std::clamp(2.0 * H.z * std::min(V.z, L.z) / glm::dot(L, H), 0.0, 1.0);
}

TEST(GeometricAttenuation, NoneAtNormalIncidence) {
  EXPECT_EQ(brdf::G_CookTorrance(1.0, 1.0, 1.0, 1.0), 1.0);
}

TEST(GeometricAttenuation, MatchesTheTangentSpaceForm) {
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> azimuth(0.0, 2.0 * kPi);
  std::uniform_real_distribution<double> polar(0.0, 1.55);
  int shadowed = 0;
  for (int i = 0; i < 1000; ++i) {
    const Vec3 L = spherical(azimuth(rng), polar(rng));
    const Vec3 V = spherical(azimuth(rng), polar(rng));
    const Vec3 H = glm::normalize(L + V);
    const double G = brdf::G_CookTorrance(L.z, V.z, H.z, glm::dot(L, H));
    EXPECT_NEAR(G, gTangentSpace(L, V), 1e-14);  // both in [0, 1]
    if (G < 1.0) ++shadowed;
  }
  EXPECT_GT(shadowed, 100);  // the comparison covered the min(), not only G = 1
}

// ---------------------------------------------------------------------------- Cook-Torrance

TEST(CookTorrance, PerLightMatchesAnIndependentEvaluation) {
  const Vec3 N = glm::normalize(Vec3(0.2, -0.1, 1.0));
  const Vec3 L = glm::normalize(Vec3(1.0, 0.3, 0.05));  // N.L = 0.21: shadowing, G = 0.75
  const Vec3 V = glm::normalize(Vec3(-0.5, -0.2, 0.9));
  const Vec3 diffuse(0.6, 0.4, 0.2);
  const Vec3 gloss(0.9, 0.8, 1.0);
  const Vec3 S(0.04, 0.08, 0.5);
  const double m = 0.3, k = 0.4;
  const Vec3 eta = brdf::eta_FromSpecular(S);

  // (7.54) then (7.81) first form: C (N.L) [k D T + (1 - k) gloss rho_s], per unit C.
  const Vec3 H = glm::normalize(L + V);
  const double NoL = glm::dot(N, L), NoV = glm::dot(N, V), NoH = glm::dot(N, H);
  const double LoH = glm::dot(L, H);
  const double D = beckmannFromAngle(std::acos(NoH), m);
  const double G = std::min({1.0, 2.0 * NoH * NoV / LoH, 2.0 * NoH * NoL / LoH});
  ASSERT_LT(G, 1.0);  // the chosen vectors exercise the shadowing term
  for (bool normalized : {false, true}) {
    const Vec3 got = brdf::CookTorrance_PerLight(N, L, V, diffuse, gloss, eta, m, k, normalized);
    for (int c = 0; c < 3; ++c) {
      const double etaC = (1.0 + std::sqrt(S[c])) / (1.0 - std::sqrt(S[c]));  // (7.70)
      const double F = fresnelFromAngles(std::acos(LoH), etaC);
      const double rhoS = F * D * G / (kPi * NoV * NoL);
      const double rhoD = normalized ? diffuse[c] / kPi : diffuse[c];
      const double expected = NoL * (k * rhoD + (1.0 - k) * gloss[c] * rhoS);
      EXPECT_LT(relativeError(got[c], expected), kRelTol) << c << " normalized " << normalized;
    }
  }
}

TEST(CookTorrance, LightOrViewerBelowTheSurfaceContributesNothing) {
  const Vec3 N(0.0, 0.0, 1.0);
  const Vec3 up = glm::normalize(Vec3(0.3, 0.0, 1.0));
  const Vec3 below = glm::normalize(Vec3(-0.3, 0.0, -0.1));
  const Vec3 one(1.0);
  EXPECT_EQ(brdf::CookTorrance_PerLight(N, below, up, one, one, Vec3(1.5), 0.3, 0.5, false),
            Vec3(0.0));
  EXPECT_EQ(brdf::CookTorrance_PerLight(N, up, below, one, one, Vec3(1.5), 0.3, 0.5, false),
            Vec3(0.0));
  EXPECT_EQ(brdf::Fs_CookTorrance(0.5, 0.0, 0.9, 0.8, 1.0, one), Vec3(0.0));
}

TEST(CookTorrance, AnisotropicWithEqualSlopesIsIsotropic) {
  const Vec3 N(0.0, 0.0, 1.0);
  const Vec3 T(1.0, 0.0, 0.0);
  const Vec3 L = glm::normalize(Vec3(0.5, 0.2, 0.8));
  const Vec3 V = glm::normalize(Vec3(-0.4, 0.1, 0.9));
  const Vec3 iso =
      brdf::CookTorrance_PerLight(N, L, V, Vec3(0.5), Vec3(1.0), Vec3(1.5), 0.3, 0.2, false);
  const Vec3 aniso = brdf::CookTorranceAnisotropic_PerLight(N, T, L, V, Vec3(0.5), Vec3(1.0),
                                                            Vec3(1.5), 0.3, 0.3, 0.2, false);
  for (int c = 0; c < 3; ++c) { EXPECT_LT(relativeError(aniso[c], iso[c]), kRelTol); }
}

// rho_s(V, L) of (7.54) from the shared specular term, which is rho_s (N.L).
double specularBrdf(const Vec3& N, const Vec3& L, const Vec3& V, double eta, double m) {
  const Vec3 H = glm::normalize(L + V);
  const double NoL = glm::dot(N, L);
  const double NoH = glm::dot(N, H), LoH = glm::dot(L, H);
  const Vec3 Fs = brdf::Fs_CookTorrance(NoL, glm::dot(N, V), NoH, LoH, brdf::D_Beckmann(NoH, m),
                                        Vec3(brdf::F_Dielectric(LoH, eta)));
  return Fs.x / NoL;
}

TEST(CookTorrance, SpecularBrdfIsReciprocal) {
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> azimuth(0.0, 2.0 * kPi);
  std::uniform_real_distribution<double> polar(0.0, 1.5);
  const Vec3 N(0.0, 0.0, 1.0);
  for (int i = 0; i < 1000; ++i) {
    const Vec3 L = spherical(azimuth(rng), polar(rng));
    const Vec3 V = spherical(azimuth(rng), polar(rng));
    const double m = (i % 2 == 0) ? 0.25 : 0.6;
    const double forward = specularBrdf(N, L, V, 1.5, m);
    const double backward = specularBrdf(N, V, L, 1.5, m);
    if (forward < 1e-280) continue;
    EXPECT_LT(relativeError(backward, forward), kRelTol) << i;
  }
}

// Integral over the hemisphere of f(L) dw, dw = sin(phi) dtheta dphi (7.44), by the
// midpoint rule on an n x n grid; f must be even in L.y (V in the xz-plane), so theta runs
// over [0, pi] and the result is doubled.
template <typename F>
double hemisphereIntegral(int n, F f) {
  const double dPhi = 0.5 * kPi / n, dTheta = kPi / n;
  double sum = 0.0;
  for (int i = 0; i < n; ++i) {
    const double phi = (i + 0.5) * dPhi;
    double ring = 0.0;
    for (int j = 0; j < n; ++j) ring += f(spherical((j + 0.5) * dTheta, phi));
    sum += ring * std::sin(phi);
  }
  return 2.0 * sum * dPhi * dTheta;
}

// Grid of the energy tests. The midpoint rule converges as h^2: measured when the test was
// written, the albedos at n = 400 are within 4e-5 of those at n = 1600, and the Beckmann
// normalization for the sharpest lobe (m = 0.1) within 1.0e-4 of pi/4 (6e-6 at n = 1600).
// The tolerance is twice the worst of these errors.
constexpr int kGrid = 400;
constexpr double kQuadratureTol = 2e-4;

TEST(CookTorrance, QuadratureRecoversTheBeckmannNormalization) {
  // Integral of D_book (N.H) dw over the hemisphere of H is pi/4, since D_book = (pi/4) D_norm
  // and the normalized Beckmann integrates to 1. Also checks the grid's accuracy.
  EXPECT_NEAR(hemisphereIntegral(kGrid, [](const Vec3& L) { return L.z; }), kPi, 1e-5);
  for (double m : {0.1, 0.25, 0.6, 1.0}) {
    const double integral =
        hemisphereIntegral(kGrid, [m](const Vec3& H) { return brdf::D_Beckmann(H.z, m) * H.z; });
    EXPECT_NEAR(integral, kPi / 4.0, kQuadratureTol) << m;
  }
}

TEST(CookTorrance, SpecularLobeDoesNotCreateEnergy) {
  // Directional albedo of the specular lobe, integral of rho_s (N.L) dw, with F = 1: Fresnel
  // can only lower it, so this bounds every eta.
  const Vec3 one(1.0);
  for (double m : {0.1, 0.25, 0.6, 1.0}) {
    for (double thetaV : {0.0, 30.0, 60.0, 80.0}) {
      const Vec3 V = spherical(0.0, degrees(thetaV));
      const double albedo = hemisphereIntegral(kGrid, [&](const Vec3& L) {
        const Vec3 H = glm::normalize(L + V);
        const double NoH = H.z, LoH = glm::dot(L, H);
        return brdf::Fs_CookTorrance(L.z, V.z, NoH, LoH, brdf::D_Beckmann(NoH, m), one).x;
      });
      EXPECT_LE(albedo, 1.0 + kQuadratureTol) << "m " << m << " thetaV " << thetaV;
      // The bound is tight: V-groove masking is exactly normalized (the projected microfacet
      // area equals N.V), so a smooth surface away from grazing reflects all of it (1.00000
      // at m = 0.1 and 30 degrees). Rougher or more grazing loses some to shadowing (0.45 at
      // m = 1 seen from above).
      if (m == 0.1 && thetaV <= 30.0) {
        EXPECT_NEAR(albedo, 1.0, kQuadratureTol) << "thetaV " << thetaV;
      }
      EXPECT_GT(albedo, 0.4) << "m " << m << " thetaV " << thetaV;
    }
  }
}

// ------------------------------------------------------------------------------------ Lights

TEST(Light, AttenuationFollowsTheInverseQuadratic) {
  // (7.3): the ratio of intensities at two distances is the inverse ratio of the denominators.
  const double atTwo = brdf::Attenuation_Distance(2.0, Vec3(1.0, 0.5, 0.25));   // 1 + 1 + 1 = 3
  const double atFour = brdf::Attenuation_Distance(4.0, Vec3(1.0, 0.5, 0.25));  // 1 + 2 + 4 = 7
  EXPECT_NEAR(atTwo / atFour, 7.0 / 3.0, 1e-15);
  EXPECT_NEAR(brdf::Attenuation_Distance(1.0, Vec3(0.0, 0.0, 1.0)) /
                  brdf::Attenuation_Distance(3.0, Vec3(0.0, 0.0, 1.0)),
              9.0, 1e-14);
  EXPECT_EQ(brdf::Attenuation_Distance(123.0, Vec3(1.0, 0.0, 0.0)), 1.0);
}

TEST(Light, SpotFalloffIsAPowerOfTheAxisCosine) {
  // Spot at the origin shining down -z; a surface point off the axis by alpha sees the light
  // along L = -(point direction), so -R.L = cos(alpha) (7.4).
  const Vec3 R(0.0, 0.0, -1.0);
  for (double p : {1.0, 8.0, 50.0}) {
    for (double alpha : {0.0, 10.0, 45.0, 80.0}) {
      const Vec3 point = 3.0 * spherical(0.7, kPi - degrees(alpha));
      const Vec3 L = glm::normalize(-point);
      EXPECT_NEAR(brdf::Attenuation_Spot(R, L, p), std::pow(std::cos(degrees(alpha)), p), 1e-14)
          << "p " << p << " alpha " << alpha;
    }
    // No cutoff cone, but nothing at or past 90 degrees from the axis (7.4).
    EXPECT_EQ(brdf::Attenuation_Spot(R, Vec3(1.0, 0.0, 0.0), p), 0.0);
    EXPECT_EQ(brdf::Attenuation_Spot(R, glm::normalize(Vec3(1.0, 0.0, -0.5)), p), 0.0);
  }
  EXPECT_EQ(brdf::Attenuation_Spot(R, glm::normalize(Vec3(0.5, 0.0, 1.0)), 0.0), 1.0);
  EXPECT_EQ(brdf::Attenuation_Spot(R, glm::normalize(Vec3(0.5, 0.0, -1.0)), 0.0), 0.0);
}

// ------------------------------------------------------------------- Reflection, refraction

TEST(Reflect, GivesTheMirrorDirection) {
  const Vec3 N(0.0, 0.0, 1.0);
  const Vec3 R = brdf::Reflect_Mirror(N, Vec3(0.6, 0.0, 0.8));
  EXPECT_NEAR(glm::distance(R, Vec3(-0.6, 0.0, 0.8)), 0.0, 1e-15);
  // Any N: equal angles (N.R = N.L), unit length, and R + L along N (same plane).
  std::mt19937_64 rng(13);
  std::uniform_real_distribution<double> azimuth(0.0, 2.0 * kPi);
  std::uniform_real_distribution<double> polar(0.0, kPi);
  for (int i = 0; i < 200; ++i) {
    const Vec3 n = spherical(azimuth(rng), polar(rng));
    const Vec3 L = spherical(azimuth(rng), polar(rng));
    const Vec3 r = brdf::Reflect_Mirror(n, L);
    EXPECT_NEAR(glm::dot(n, r), glm::dot(n, L), 1e-15);
    EXPECT_NEAR(glm::length(r), 1.0, 1e-15);
    EXPECT_NEAR(glm::length(glm::cross(r + L, n)), 0.0, 1e-15);
  }
}

// sin of the angle between unit u and unit N.
double sinToNormal(const Vec3& N, const Vec3& u) { return glm::length(glm::cross(N, u)); }

TEST(Refract, ObeysSnellAndStaysUnit) {
  std::mt19937_64 rng(17);
  std::uniform_real_distribution<double> azimuth(0.0, 2.0 * kPi);
  std::uniform_real_distribution<double> polar(0.0, kPi / 2.0);
  const Vec3 N = glm::normalize(Vec3(-0.2, 0.4, 1.0));
  const Vec3 T1 = glm::normalize(glm::cross(N, Vec3(1.0, 0.0, 0.0)));
  const Vec3 T2 = glm::cross(N, T1);
  const double pairs[][2] = {{1.0, 1.5}, {1.5, 1.0}, {1.0, 1.33}, {2.4, 1.33}};
  int refracted = 0;
  for (int i = 0; i < 2000; ++i) {
    const double etaL = pairs[i % 4][0], etaT = pairs[i % 4][1];
    const Vec3 local = spherical(azimuth(rng), polar(rng));
    const Vec3 L = local.x * T1 + local.y * T2 + local.z * N;
    const brdf::Refraction r = brdf::Refract_Snell(N, L, etaL, etaT);
    const bool beyondCritical = etaL * sinToNormal(N, L) > etaT;
    ASSERT_EQ(r.totalInternalReflection, beyondCritical) << i;
    if (beyondCritical) continue;
    ++refracted;
    const Vec3& T = r.direction;
    EXPECT_NEAR(glm::length(T), 1.0, 1e-14);
    // Snell (6.91); 1e-13 since sin from a cross product loses digits near the normal.
    EXPECT_NEAR(etaL * sinToNormal(N, L), etaT * sinToNormal(N, T), 1e-13);
    EXPECT_LT(glm::dot(N, T), 0.0);                          // into the other medium
    EXPECT_NEAR(glm::dot(T, glm::cross(N, L)), 0.0, 1e-14);  // in the plane of N and L
    EXPECT_LE(glm::dot(T - glm::dot(N, T) * N, L - glm::dot(N, L) * N), 1e-15);  // goes on
  }
  // About 71%: the two pairs leaving the denser medium pass below 42 and 34 degrees only.
  EXPECT_GT(refracted, 1300);
}

TEST(Refract, WaterToAirCriticalAngle) {
  // sin(theta_c) = eta_T / eta_L = 1/1.33 (Ex 6.8). 1e-6 rad either side changes the radicand
  // of (6.96) by about 1.7e-6, far above rounding.
  const Vec3 N(0.0, 0.0, 1.0);
  const double critical = std::asin(1.0 / 1.33);
  const Vec3 below = spherical(0.3, critical - 1e-6);
  const Vec3 above = spherical(0.3, critical + 1e-6);

  const brdf::Refraction out = brdf::Refract_Snell(N, below, 1.33, 1.0);
  EXPECT_FALSE(out.totalInternalReflection);
  EXPECT_NEAR(glm::length(out.direction), 1.0, 1e-14);
  EXPECT_NEAR(1.33 * sinToNormal(N, below), sinToNormal(N, out.direction), 1e-13);
  EXPECT_GT(out.direction.z, -3e-3);  // leaves almost along the surface (cos ~ sqrt(3.5e-6))

  const brdf::Refraction back = brdf::Refract_Snell(N, above, 1.33, 1.0);
  EXPECT_TRUE(back.totalInternalReflection);
  EXPECT_NEAR(glm::distance(back.direction, 2.0 * glm::dot(N, above) * N - above), 0.0, 1e-15);

  const brdf::Refraction straight = brdf::Refract_Snell(N, N, 1.33, 1.0);
  EXPECT_FALSE(straight.totalInternalReflection);
  EXPECT_NEAR(glm::distance(straight.direction, -N), 0.0, 1e-15);
}

// The tangent frame of normal and bump mapping (7.37-7.40): T' = Gram-Schmidt(T) (7.38),
// B' = sign (N x T') (7.40) and N are orthonormal, and the tangent-space axes map onto them.
TEST(TangentFrame, IsOrthonormalWithTheGivenHandedness) {
  std::mt19937_64 rng(40);
  std::normal_distribution<double> g;
  const auto unit = [&] { return glm::normalize(Vec3(g(rng), g(rng), g(rng))); };
  for (int c = 0; c < 1000; ++c) {
    const Vec3 N = unit();
    const Vec3 tangent = unit() * (0.5 + std::abs(g(rng)));  // any length, not orthogonal
    if (glm::length(glm::cross(N, glm::normalize(tangent))) < 1e-3) continue;
    const double sign = c % 2 ? 1.0 : -1.0;
    const Vec3 T = brdf::TangentSpace_ToWorld(Vec3(1, 0, 0), tangent, sign, N, 1e-9);
    const Vec3 B = brdf::TangentSpace_ToWorld(Vec3(0, 1, 0), tangent, sign, N, 1e-9);
    const Vec3 Z = brdf::TangentSpace_ToWorld(Vec3(0, 0, 1), tangent, sign, N, 1e-9);
    // Double rounding of a few products and a square root: 1e-14.
    EXPECT_NEAR(glm::length(T), 1.0, 1e-14);
    EXPECT_NEAR(glm::length(B), 1.0, 1e-14);
    EXPECT_NEAR(glm::dot(T, N), 0.0, 1e-14);
    EXPECT_NEAR(glm::dot(B, N), 0.0, 1e-14);
    EXPECT_NEAR(glm::dot(T, B), 0.0, 1e-14);
    EXPECT_NEAR(glm::distance(Z, N), 0.0, 1e-14);
    // T' lies in the plane of N and the given tangent, on its side; B' = sign (N x T').
    EXPECT_GT(glm::dot(T, tangent), 0.0);
    EXPECT_NEAR(glm::distance(B, sign * glm::cross(N, T)), 0.0, 1e-14);
    // The frame's orientation: det[T B N] = sign.
    EXPECT_NEAR(glm::dot(glm::cross(T, B), N), sign, 1e-14);
  }
}

// A normal map's flat texel (0.5, 0.5, 1) (7.16) and a flat height map (7.30) are <0, 0, 1>;
// green up the image is -B (docs/textures.md).
TEST(NormalMaps, FlatTexelsAndTheGreenConvention) {
  EXPECT_EQ(brdf::NormalMap_Decode(Vec3(0.5, 0.5, 1.0), 1.0), Vec3(0, 0, 1));
  EXPECT_EQ(brdf::BumpMap_Normal(0.3, 0.3, 0.3, 0.3, 5.0), Vec3(0, 0, 1));
  const Vec3 up = brdf::NormalMap_Decode(Vec3(0.5, 1.0, 0.5), 1.0);  // green 1: +Y of the image
  EXPECT_NEAR(glm::distance(up, Vec3(0, -1, 0)), 0.0, 1e-15);
  // Heights rising toward +s tilt the normal toward -s (7.29, 7.30): S_z = a (H(s+) - H(s-)).
  const Vec3 n = brdf::BumpMap_Normal(0.6, 0.4, 0.5, 0.5, 2.0);
  EXPECT_NEAR(n.x, -0.4 / std::sqrt(1.16), 1e-15);
  EXPECT_NEAR(n.z, 1.0 / std::sqrt(1.16), 1e-15);
}

}  // namespace
}  // namespace crossray
