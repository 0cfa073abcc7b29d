#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <limits>
#include <string>
#include <vector>

#include "image/display.hpp"
#include "image/image.hpp"
#include "image/image_io.hpp"
#include "math/errors.hpp"
#include "output_dir.hpp"

namespace crossray {
namespace {

// The 8-bit code a read-back display channel holds (readImage gives code / 255).
int code(const Image& image, const char* channel, int x) {
  const float value = image.findChannel(channel)->values[static_cast<std::size_t>(x)];
  return static_cast<int>(std::lround(value * 255.0f));
}

// IEC 61966-2-1: the sRGB encoding of a linear value in [0, 1].
double srgbEncode(double linear) {
  return linear <= 0.0031308 ? 12.92 * linear : 1.055 * std::pow(linear, 1.0 / 2.4) - 0.055;
}

// One row of grey pixels with the given linear values, opaque.
Image greyRow(const std::vector<float>& values) {
  Image image(static_cast<int>(values.size()), 1);
  for (std::size_t i = 0; i < values.size(); ++i) {
    image.setBeauty(static_cast<int>(i), 0, Vec4f(values[i], values[i], values[i], 1.0f));
  }
  return image;
}

TEST(Display, ShippedConfigDefaultsToSrgbStandard) {
  unsetenv("OCIO");
  const DisplayView dv = resolveDisplayView("", "");
  EXPECT_EQ(dv.display, "sRGB");
  EXPECT_EQ(dv.view, "Standard");
  EXPECT_EQ(ocioDisplays(), std::vector<std::string>{"sRGB"});
  EXPECT_EQ(ocioViews("sRGB"),
            (std::vector<std::string>{"Standard", "Khronos PBR Neutral", "Raw"}));
  EXPECT_EQ(displayColorSpace(dv), "sRGB");
}

TEST(Display, PngThroughTheSrgbViewGivesTheSrgbCodes) {
  unsetenv("OCIO");
  const auto dir = test::freshOutputDir("DisplayPng");
  const std::string path = (dir / "grey.png").string();
  const float nan = std::numeric_limits<float>::quiet_NaN();
  writeImage(path, greyRow({0.5f, 0.0f, 1.0f, 2.0f, 1000.0f, -0.25f, nan}));
  const Image back = readImage(path);
  ASSERT_EQ(back.channels().size(), 3u);  // opaque unless displayAlpha is set
  // 0.5 encodes to 1.055 * 0.5^(1/2.4) - 0.055 = 0.735357, times 255 = 187.516: 0.016 above
  // the rounding boundary, far more than OCIO's float error (< 1e-5, i.e. 0.003 codes),
  // so the code is 188 with round-to-nearest and would be 187 only with truncation.
  EXPECT_EQ(code(back, "R", 0), 188);
  EXPECT_EQ(code(back, "G", 0), 188);
  EXPECT_EQ(code(back, "B", 0), 188);
  EXPECT_EQ(code(back, "R", 1), 0);
  EXPECT_EQ(code(back, "R", 2), 255);
  EXPECT_EQ(code(back, "R", 3), 255);  // above 1 clips
  EXPECT_EQ(code(back, "R", 4), 255);
  EXPECT_EQ(code(back, "R", 5), 0);  // negative clips to 0
  EXPECT_EQ(code(back, "R", 6), 0);  // NaN maps to 0
}

TEST(Display, EveryCodeMatchesTheSrgbFormula) {
  // 4097 linear values across [0, 1]: each code is round(255 * srgb(v)). Values where
  // 255 * srgb(v) lies within 0.01 of a rounding boundary are skipped (77 of them): OCIO
  // computes in float, with an error we measured below 1e-5 = 0.0026 codes.
  unsetenv("OCIO");
  std::vector<float> values;
  for (int i = 0; i <= 4096; ++i) values.push_back(static_cast<float>(i) / 4096.0f);
  const std::vector<std::uint8_t> codes = toDisplay8(greyRow(values), {"sRGB", "Standard"}, false);
  int checked = 0;
  for (std::size_t i = 0; i < values.size(); ++i) {
    const double exact = 255.0 * srgbEncode(values[i]);
    if (std::abs(exact - std::floor(exact) - 0.5) < 0.01) continue;
    ASSERT_EQ(codes[3 * i], static_cast<int>(std::lround(exact))) << "linear " << values[i];
    ++checked;
  }
  EXPECT_EQ(checked, 4020);
}

TEST(Display, RawViewQuantizesTheLinearValues) {
  unsetenv("OCIO");
  // 0.5 * 255 = 127.5 exactly: halves round up.
  const std::vector<std::uint8_t> codes =
      toDisplay8(greyRow({0.5f, 0.25f, 1.0f}), {"sRGB", "Raw"}, true);
  EXPECT_EQ(codes[0], 128);
  EXPECT_EQ(codes[4], 64);  // 63.75
  EXPECT_EQ(codes[8], 255);
  EXPECT_EQ(codes[3], 255);  // alpha
}

TEST(Display, PngAlphaIsKeptAndColourUnpremultiplied) {
  unsetenv("OCIO");
  const auto dir = test::freshOutputDir("DisplayAlpha");
  Image image(3, 1);
  image.setBeauty(0, 0, Vec4f(0.25f, 0.25f, 0.25f, 0.5f));  // premultiplied 0.5 grey
  image.setBeauty(1, 0, Vec4f(0.0f, 0.0f, 0.0f, 0.0f));     // background
  image.setBeauty(2, 0, Vec4f(0.5f, 0.0f, 1.0f, 1.0f));
  const std::string path = (dir / "alpha.png").string();
  WriteOptions options;
  options.displayAlpha = true;
  writeImage(path, image, options);
  const Image back = readImage(path);
  EXPECT_EQ(code(back, "R", 0), 188);  // 0.25 / 0.5 = 0.5 linear
  EXPECT_EQ(code(back, "A", 0), 128);  // 127.5 rounds up
  EXPECT_EQ(code(back, "R", 1), 0);
  EXPECT_EQ(code(back, "A", 1), 0);
  EXPECT_EQ(code(back, "R", 2), 188);
  EXPECT_EQ(code(back, "G", 2), 0);
  EXPECT_EQ(code(back, "B", 2), 255);
  const Attribute* cs = back.findAttribute("oiio:ColorSpace");
  ASSERT_NE(cs, nullptr);
  EXPECT_EQ(std::get<std::string>(cs->value), "sRGB");
}

TEST(Display, JpegIsTheImageOverBlack) {
  unsetenv("OCIO");
  const auto dir = test::freshOutputDir("DisplayJpeg");
  // A flat 16 x 16 image: only the DC coefficients are non-zero, so JPEG's loss is the
  // YCbCr round trip, within 2 codes.
  Image image(16, 16);
  for (int y = 0; y < 16; ++y) {
    for (int x = 0; x < 16; ++x) image.setBeauty(x, y, Vec4f(0.25f, 0.25f, 0.25f, 0.5f));
  }
  const std::string path = (dir / "flat.jpg").string();
  writeImage(path, image);
  const Image back = readImage(path);
  ASSERT_EQ(back.channels().size(), 3u);
  // Over black the pixel is the premultiplied 0.25: srgb(0.25) * 255 = 137.0.
  EXPECT_NEAR(code(back, "R", 0), 137, 2);
  EXPECT_NEAR(code(back, "G", 100), 137, 2);
}

TEST(Display, UnknownDisplayOrViewListsTheValidOnes) {
  unsetenv("OCIO");
  const auto dir = test::freshOutputDir("DisplayUnknown");
  auto message = [&](const std::string& display, const std::string& view) -> std::string {
    WriteOptions options;
    options.display = display;
    options.view = view;
    try {
      writeImage((dir / "x.png").string(), Image(1, 1), options);
    } catch (const InputError& e) { return e.what(); }
    return "(accepted)";
  };
  const std::string badDisplay = message("P3", "");
  EXPECT_NE(badDisplay.find("unknown display 'P3'"), std::string::npos) << badDisplay;
  EXPECT_NE(badDisplay.find("(valid: sRGB)"), std::string::npos) << badDisplay;
  const std::string badView = message("sRGB", "Filmic");
  EXPECT_NE(badView.find("unknown view 'Filmic'"), std::string::npos) << badView;
  EXPECT_NE(badView.find("(valid: Standard, Khronos PBR Neutral, Raw)"), std::string::npos)
      << badView;
  EXPECT_TRUE(std::filesystem::is_empty(dir));
}

TEST(Display, ExposureIsAMultiplyBeforeTheTransform) {
  unsetenv("OCIO");
  Image image(4, 1);
  Image doubled(4, 1);
  const float values[] = {0.05f, 0.18f, 0.6f, 3.0f};
  for (int x = 0; x < 4; ++x) {
    image.setBeauty(x, 0, Vec4f(values[x], 0.5f * values[x], 0.25f * values[x], 1.0f));
    doubled.setBeauty(x, 0, Vec4f(2.0f * values[x], values[x], 0.5f * values[x], 1.0f));
  }
  for (const DisplayView& dv : {DisplayView{"sRGB", "Standard"}, DisplayView{"sRGB", "Raw"}}) {
    // 2^1 is exact: +1 EV gives the very codes of the doubled image.
    EXPECT_EQ(toDisplay8(image, dv, false, 1.0f), toDisplay8(doubled, dv, false)) << dv.view;
    EXPECT_EQ(toDisplay8(doubled, dv, false, -1.0f), toDisplay8(image, dv, false)) << dv.view;
    EXPECT_NE(toDisplay8(image, dv, false, 1.0f), toDisplay8(image, dv, false)) << dv.view;
  }
  // Raw shows the scaled linear values: 0.18 * 2^1.5 = 0.50912, code 130 (129.83).
  EXPECT_EQ(toDisplay8(image, {"sRGB", "Raw"}, false, 1.5f)[3], 130);
  EXPECT_THROW(toDisplay8(image, {"sRGB", "Standard"}, false, std::nanf("")), InputError);
}

TEST(Display, OcioEnvironmentVariableSelectsTheConfig) {
  const std::string shipped = std::string(CROSSRAY_SOURCE_DIR) + "/ocio/config.ocio";
  setenv("OCIO", shipped.c_str(), 1);
  EXPECT_EQ(ocioConfigSource(), "$OCIO=" + shipped);
  const std::vector<std::uint8_t> codes = toDisplay8(greyRow({0.5f}), {"", ""}, true);
  EXPECT_EQ(codes[0], 188);  // the file on disk is the config compiled in
  setenv("OCIO", "/nonexistent/config.ocio", 1);
  EXPECT_THROW(resolveDisplayView("", ""), InputError);
  unsetenv("OCIO");
}

}  // namespace
}  // namespace crossray
