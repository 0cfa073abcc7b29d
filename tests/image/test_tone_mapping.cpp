// The shipped config's Khronos PBR Neutral view against the tone mapper's closed form, and the
// exposure every display image goes through.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "image/display.hpp"
#include "image/display_module.hpp"
#include "image/image.hpp"

namespace crossray {
namespace {

const DisplayView kNeutral{"sRGB", "Khronos PBR Neutral"};

// Khronos PBR Neutral (Khronos 3D Formats Working Group, "PBR Neutral Tone Mapping", 2024), in
// double: linear Rec.709 in, linear [0, 1] out.
std::array<double, 3> pbrNeutral(std::array<double, 3> c) {
  const double startCompression = 0.8 - 0.04;
  const double desaturation = 0.15;
  const double x = std::min({c[0], c[1], c[2]});
  const double offset = x < 0.08 ? x - 6.25 * x * x : 0.04;
  for (double& v : c) v -= offset;
  const double peak = std::max({c[0], c[1], c[2]});
  if (peak < startCompression) return c;
  const double d = 1.0 - startCompression;
  const double newPeak = 1.0 - d * d / (peak + d - startCompression);
  const double g = 1.0 - 1.0 / (desaturation * (peak - newPeak) + 1.0);
  for (double& v : c) v = v * newPeak / peak * (1.0 - g) + newPeak * g;
  return c;
}

double srgbEncode(double v) {
  v = std::clamp(v, 0.0, 1.0);
  return v <= 0.0031308 ? 12.92 * v : 1.055 * std::pow(v, 1.0 / 2.4) - 0.055;
}

// The view's float output (before quantization) for each colour, alpha 1.
std::vector<std::array<float, 3>> throughView(const DisplayView& dv,
                                              const std::vector<std::array<float, 3>>& colours) {
  std::vector<float> rgba;
  for (const auto& c : colours) rgba.insert(rgba.end(), {c[0], c[1], c[2], 1.0f});
  displayModule().transform(dv, rgba.data(), static_cast<int>(colours.size()), 1);
  std::vector<std::array<float, 3>> out;
  for (std::size_t i = 0; i < colours.size(); ++i) {
    out.push_back({rgba[4 * i], rgba[4 * i + 1], rgba[4 * i + 2]});
  }
  return out;
}

// The largest |view - closed form| over the colours, in display code values (1/255).
double worstError(const std::vector<std::array<float, 3>>& colours) {
  const auto out = throughView(kNeutral, colours);
  double worst = 0.0;
  for (std::size_t i = 0; i < colours.size(); ++i) {
    const auto exact = pbrNeutral({colours[i][0], colours[i][1], colours[i][2]});
    for (int k = 0; k < 3; ++k) {
      worst = std::max(worst, 255.0 * std::abs(out[i][k] - srgbEncode(exact[k])));
    }
  }
  return worst;
}

// Deterministic colours, each channel 2^u with u uniform in [lo, hi] (a 64-bit LCG).
std::vector<std::array<float, 3>> logColours(int count, double lo, double hi) {
  std::uint64_t state = 0x9e3779b97f4a7c15ull;
  auto next = [&] {
    state = state * 6364136223846793005ull + 1442695040888963407ull;
    return lo + (hi - lo) * double(state >> 11) / double(std::uint64_t{1} << 53);
  };
  std::vector<std::array<float, 3>> colours;
  for (int i = 0; i < count; ++i) {
    colours.push_back(
        {float(std::exp2(next())), float(std::exp2(next())), float(std::exp2(next()))});
  }
  return colours;
}

TEST(ToneMapping, ViewIsInTheShippedConfig) {
  unsetenv("OCIO");
  EXPECT_EQ(ocioViews("sRGB"),
            (std::vector<std::string>{"Standard", "Khronos PBR Neutral", "Raw"}));
  EXPECT_EQ(displayColorSpace(resolveDisplayView("sRGB", "Khronos PBR Neutral")),
            "sRGB Khronos PBR Neutral");
}

TEST(ToneMapping, MidGreyAndTheLinearPartMatchTheClosedForm) {
  unsetenv("OCIO");
  // 0.18 is below the start of the compression: PBR Neutral subtracts its 0.04 offset, giving
  // 0.14, sRGB-encoded 0.410034 (104.56 codes); the LUT is within 0.05 codes of it.
  const auto grey = throughView(kNeutral, {{0.18f, 0.18f, 0.18f}});
  EXPECT_NEAR(grey[0][0], srgbEncode(0.14), 0.05 / 255.0);
  EXPECT_EQ(grey[0][1], grey[0][0]);
  EXPECT_EQ(grey[0][2], grey[0][0]);
  // Along the grey axis the tetrahedral interpolation runs along the cube's diagonal, so only
  // the curve between two nodes (4.6 per stop) counts: it is worst just above the compression
  // start (0.8), where the roll-off bends most (measured 1.16 codes at 0.84 over 20000 greys
  // from 2^-12 to 2^4), and well under 0.5 codes elsewhere.
  std::vector<std::array<float, 3>> greys, darkGreys;
  for (int i = 0; i <= 160; ++i) {
    const float v = float(std::exp2(-12.0 + i / 10.0));  // 2^-12 .. 2^4
    (v < 0.6f ? darkGreys : greys).push_back({v, v, v});
  }
  EXPECT_LT(worstError(greys), 1.2);
  EXPECT_LT(worstError(darkGreys), 0.5);
  // Below the start point with every channel above 0.08 the mapper is the plain offset
  // c - 0.04 (exact in the formula); the LUT follows it to 0.12 codes (measured 0.115 over
  // 50000 colours), asserted 0.15.
  EXPECT_LT(worstError(logColours(400, std::log2(0.08), std::log2(0.79))), 0.15);
}

TEST(ToneMapping, ColoursMatchTheClosedFormWithinTheLutError) {
  unsetenv("OCIO");
  // The 65^3 LUT's worst case is a dark channel beside one just above the compression start:
  // the desaturation lifts the dark channel quadratically within one LUT cell, and the sRGB
  // encoding's steep foot magnifies the interpolation's error there. Over 200000 colours from
  // 2^-10 to 2^8 per channel it was 2.03 codes at most (median 0.03, 99th percentile 0.62);
  // these 3000 are asserted under 2.1.
  EXPECT_LT(worstError(logColours(3000, -10.0, 8.0)), 2.1);
}

TEST(ToneMapping, ExtremesClip) {
  unsetenv("OCIO");
  const auto out = throughView(kNeutral, {{0.0f, 0.0f, 0.0f},
                                          {-1.0f, -0.001f, 0.0f},
                                          {1000.0f, 1000.0f, 1000.0f},
                                          {1e6f, 0.0f, 0.0f}});
  for (int k = 0; k < 3; ++k) {
    EXPECT_EQ(out[0][k], 0.0f);  // the LUT's first node is the formula's exact 0
    EXPECT_EQ(out[1][k], 0.0f);  // negative values count as 0
    // Beyond the shaper's 255.98 a value clips there: white to within 0.3 codes (the mapper
    // gives 1 - 0.0576 / 256 there, encoded 0.99990).
    EXPECT_GT(out[2][k], 1.0f - 0.3f / 255.0f);
  }
  // A saturated red far too bright desaturates towards white, as the formula's limit.
  EXPECT_GT(out[3][1], 0.95f);
}

TEST(ToneMapping, BuiltInConfigEqualsTheFileOnDisk) {
  // The compiled-in LUT is read into the same Lut3DTransform OCIO's .cube reader makes of
  // ocio/luts/: identical floats, not merely close ones.
  const auto colours = logColours(500, -10.0, 8.0);
  unsetenv("OCIO");
  const auto builtIn = throughView(kNeutral, colours);
  const std::string shipped = std::string(CROSSRAY_SOURCE_DIR) + "/ocio/config.ocio";
  setenv("OCIO", shipped.c_str(), 1);
  const auto fromFile = throughView(kNeutral, colours);
  unsetenv("OCIO");
  for (std::size_t i = 0; i < colours.size(); ++i) {
    for (int k = 0; k < 3; ++k) ASSERT_EQ(builtIn[i][k], fromFile[i][k]) << i << " " << k;
  }
}

TEST(ToneMapping, OciocheckPassesTheShippedConfig) {
  // OCIO's own validator builds every colour space's transform from the file on disk, so it
  // also finds a LUT that search_path does not reach (it exits 1 then).
  if (std::system("command -v ociocheck >/dev/null 2>&1") != 0) {
    const char* ci = std::getenv("CI");
    const char* why = "ociocheck not installed (tools/install-deps installs opencolorio-tools)";
    if (ci != nullptr && std::string(ci) == "true") FAIL() << why;
    GTEST_SKIP() << why;
  }
  const std::filesystem::path log =
      std::filesystem::path(CROSSRAY_BINARY_DIR) / "test-output" / "ociocheck.txt";
  std::filesystem::create_directories(log.parent_path());
  const std::string command = "ociocheck --iconfig '" + std::string(CROSSRAY_SOURCE_DIR) +
                              "/ocio/config.ocio' >'" + log.string() + "' 2>&1";
  const int status = std::system(command.c_str());
  std::ostringstream text;
  text << std::ifstream(log).rdbuf();
  EXPECT_EQ(status, 0) << text.str();
  EXPECT_NE(text.str().find("(sRGB, Khronos PBR Neutral)"), std::string::npos) << text.str();
  EXPECT_EQ(text.str().find("ERROR"), std::string::npos) << text.str();
}

}  // namespace
}  // namespace crossray
