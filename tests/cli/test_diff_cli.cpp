// crossray diff as a script runs it: idiff's exit codes, messages with locations, JSON that
// parses and agrees with the table, the difference and heat-map files.
#include <gtest/gtest.h>

#include "cli/cli_test_support.hpp"
#include "test_data.hpp"

#include <sys/wait.h>

#include <array>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "image/image.hpp"
#include "image/image_io.hpp"

#include <nlohmann/json.hpp>

namespace crossray {
namespace {

namespace fs = std::filesystem;

using cli_test::CommandResult;
using cli_test::slurp;

fs::path outputDir(const std::string& name) { return cli_test::freshOutputDir("diff-cli", name); }

// Runs `crossray diff ARGS` in the scratch folder.
CommandResult crossray(const std::string& args, const fs::path& scratch) {
  return cli_test::runCrossray("diff " + args, scratch, scratch);
}

// A 4x3 RGBA gradient (values multiples of 1/8: exact in float and in the EXR).
Image gradient() {
  Image image(4, 3);
  for (int y = 0; y < 3; ++y) {
    for (int x = 0; x < 4; ++x) image.setBeauty(x, y, Vec4f(float(x) / 8, float(y) / 8, 0.5f, 1));
  }
  return image;
}

// OpenEXR's test images, quoted for the shell.
std::string testImage(const std::string& name) {
  std::string quoted(1, '\'');  // appended, not operator+: GCC 12's -Wrestrict misfires on it
  quoted += test_data::path("exr-test-images/TestImages/" + name).string();
  quoted += '\'';
  return quoted;
}

TEST(DiffCli, IdenticalImagesPass) {
  const fs::path dir = outputDir("Identical");
  writeImage((dir / "a.exr").string(), gradient());
  const CommandResult r = crossray("a.exr a.exr", dir);
  EXPECT_EQ(r.exitCode, 0) << r.out << r.err;
  EXPECT_NE(r.out.find("PASS"), std::string::npos);
}

TEST(DiffCli, IdenticalOpenExrTestImagesPass) {
  CROSSRAY_NEED_TEST_DATA("exr-test-images/TestImages");
  const fs::path dir = outputDir("IdenticalTestImages");
  EXPECT_EQ(
      crossray(testImage("SquaresSwirls.exr") + " " + testImage("SquaresSwirls.exr") + " --quiet",
               dir)
          .exitCode,
      0);
}

TEST(DiffCli, FailWarnAndHardFailThresholds) {
  const fs::path dir = outputDir("Thresholds");
  writeImage((dir / "a.exr").string(), gradient());
  Image b = gradient();
  b.setBeauty(2, 1, Vec4f(0.25f, 0.125f, 0.5f + 0.0625f, 1));  // B off by 1/16 at (2, 1)
  writeImage((dir / "b.exr").string(), b);
  CommandResult r = crossray("a.exr b.exr --fail 0.1 --warn 0.1", dir);  // under both
  EXPECT_EQ(r.exitCode, 0) << r.out;
  r = crossray("a.exr b.exr --fail 0.1 --warn 0.01", dir);  // between warn and fail
  EXPECT_EQ(r.exitCode, 1) << r.out;
  EXPECT_NE(r.out.find("WARNING"), std::string::npos);
  r = crossray("a.exr b.exr --fail 0.01", dir);
  EXPECT_EQ(r.exitCode, 2) << r.out;
  EXPECT_NE(r.out.find("(2, 1)"), std::string::npos) << r.out;  // where the maximum is
  EXPECT_NE(r.out.find("FAILURE"), std::string::npos);
  // A one-pixel change tolerated by --failpercent is still a failure over --hardfail.
  EXPECT_EQ(crossray("a.exr b.exr --failpercent 50 --warn 1", dir).exitCode, 0);
  EXPECT_EQ(crossray("a.exr b.exr --failpercent 50 --warn 1 --hardfail 0.05", dir).exitCode, 2);
  EXPECT_EQ(crossray("a.exr b.exr --allowfailures 1 --warn 1", dir).exitCode, 0);
  // Only the G channel: unchanged.
  EXPECT_EQ(crossray("a.exr b.exr --channels R,G", dir).exitCode, 0);
  EXPECT_EQ(crossray("a.exr b.exr --fail nope", dir).exitCode, 1);  // usage error
}

TEST(DiffCli, NanAndInfFailWithTheirLocation) {
  const fs::path dir = outputDir("NanInf");
  writeImage((dir / "a.exr").string(), gradient());
  Image b = gradient();
  b.setBeauty(3, 2, Vec4f(std::numeric_limits<float>::quiet_NaN(), 0, 0.5f, 1));
  b.setBeauty(1, 2, Vec4f(0.125f, 0.25f, std::numeric_limits<float>::infinity(), 1));
  writeImage((dir / "b.exr").string(), b);
  CommandResult r = crossray("a.exr b.exr --fail 1e30 --hardfail inf --failpercent 100", dir);
  EXPECT_EQ(r.exitCode, 2);
  EXPECT_NE(r.err.find("2 NaN/Inf values in image B, the first at (1, 2) channel B"),
            std::string::npos)
      << r.err;
}

TEST(DiffCli, NanAndInfInOpenExrTestImagesFail) {
  CROSSRAY_NEED_TEST_DATA("exr-test-images/TestImages");
  const fs::path dir = outputDir("NanInfTestImages");
  const CommandResult r =
      crossray(testImage("BrightRings.exr") + " " + testImage("BrightRingsNanInf.exr"), dir);
  EXPECT_EQ(r.exitCode, 2);
  EXPECT_NE(r.err.find("NaN/Inf values in image B, the first at ("), std::string::npos) << r.err;
}

TEST(DiffCli, SizeAndChannelMismatchesAreThree) {
  const fs::path dir = outputDir("Mismatch");
  writeImage((dir / "a.exr").string(), gradient());
  writeImage((dir / "big.exr").string(), Image(5, 3));
  Image withNormals = gradient();
  withNormals.addAov(Aov::Normal);
  writeImage((dir / "n.exr").string(), withNormals);
  EXPECT_EQ(crossray("a.exr big.exr", dir).exitCode, 3);
  const CommandResult r = crossray("n.exr a.exr", dir);
  EXPECT_EQ(r.exitCode, 3);
  EXPECT_NE(r.err.find("'N.X'"), std::string::npos) << r.err;
  EXPECT_EQ(crossray("n.exr n.exr --channels N", dir).exitCode, 0);
  EXPECT_EQ(crossray("a.exr a.exr --channels Q", dir).exitCode, 3);
}

TEST(DiffCli, UnreadableFilesAreFour) {
  const fs::path dir = outputDir("Unreadable");
  writeImage((dir / "a.exr").string(), gradient());
  std::ofstream(dir / "text.exr") << "not an image\n";
  EXPECT_EQ(crossray("a.exr text.exr", dir).exitCode, 4);
  EXPECT_EQ(crossray("a.exr missing.exr", dir).exitCode, 4);
}

// 2 x 1 pixels, 8-bit RGB, written byte by byte: (r, g, b) then (r2, g2, b2).
using Rgb2 = std::array<unsigned char, 6>;

void writeBytes(const fs::path& path, const std::vector<unsigned char>& bytes) {
  std::ofstream(path, std::ios::binary)
      .write(reinterpret_cast<const char*>(bytes.data()), std::streamsize(bytes.size()));
}

void append16(std::vector<unsigned char>& out, unsigned v) {
  out.push_back(static_cast<unsigned char>(v & 0xff));
  out.push_back(static_cast<unsigned char>(v >> 8));
}

void append32(std::vector<unsigned char>& out, unsigned v) {
  append16(out, v & 0xffff);
  append16(out, v >> 16);
}

// BMP with a BITMAPINFOHEADER, bottom-up rows of BGR padded to 4 bytes.
std::vector<unsigned char> bmp(const Rgb2& p) {
  std::vector<unsigned char> out = {'B', 'M'};
  append32(out, 14 + 40 + 8);
  append32(out, 0);
  append32(out, 14 + 40);
  for (unsigned v : {40u, 2u, 1u}) append32(out, v);  // header size, width, height
  append16(out, 1);                                   // planes
  append16(out, 24);                                  // bits per pixel
  for (unsigned v : {0u, 8u, 2835u, 2835u, 0u, 0u}) append32(out, v);
  for (int i : {2, 1, 0, 5, 4, 3}) out.push_back(p[std::size_t(i)]);
  out.insert(out.end(), {0, 0});
  return out;
}

// Uncompressed true-colour TGA, top-left origin, BGR.
std::vector<unsigned char> tga(const Rgb2& p) {
  std::vector<unsigned char> out = {0, 0, 2, 0, 0, 0, 0, 0};
  for (unsigned v : {0u, 0u, 2u, 1u}) append16(out, v);  // origin, width, height
  out.insert(out.end(), {24, 0x20});
  for (int i : {2, 1, 0, 5, 4, 3}) out.push_back(p[std::size_t(i)]);
  return out;
}

// Little-endian baseline RGB TIFF: one uncompressed strip.
std::vector<unsigned char> tiff(const Rgb2& p) {
  std::vector<unsigned char> out = {'I', 'I', 42, 0};
  append32(out, 8);
  const unsigned entries = 10;
  const unsigned bitsAt = 8 + 2 + 12 * entries + 4;
  const unsigned pixelsAt = bitsAt + 6;
  append16(out, entries);
  auto entry = [&](unsigned tag, unsigned type, unsigned count, unsigned value) {
    append16(out, tag);
    append16(out, type);
    append32(out, count);
    if (type == 3 && count == 1) {
      append16(out, value);
      append16(out, 0);
    } else {
      append32(out, value);
    }
  };
  entry(256, 3, 1, 2);         // ImageWidth
  entry(257, 3, 1, 1);         // ImageLength
  entry(258, 3, 3, bitsAt);    // BitsPerSample: 8, 8, 8
  entry(259, 3, 1, 1);         // Compression: none
  entry(262, 3, 1, 2);         // PhotometricInterpretation: RGB
  entry(273, 4, 1, pixelsAt);  // StripOffsets
  entry(277, 3, 1, 3);         // SamplesPerPixel
  entry(278, 3, 1, 1);         // RowsPerStrip
  entry(279, 4, 1, 6);         // StripByteCounts
  entry(284, 3, 1, 1);         // PlanarConfiguration: chunky
  append32(out, 0);            // no next IFD
  for (int k = 0; k < 3; ++k) append16(out, 8);
  out.insert(out.end(), p.begin(), p.end());
  return out;
}

// diff reads every format textures accept, through the same checks.
TEST(DiffCli, ComparesTiffBmpAndTga) {
  const fs::path dir = outputDir("Formats");
  const Rgb2 pixels = {255, 0, 0, 0, 128, 255};
  writeBytes(dir / "a.tif", tiff(pixels));
  writeBytes(dir / "a.bmp", bmp(pixels));
  writeBytes(dir / "a.tga", tga(pixels));
  for (const char* pair : {"a.tif a.bmp", "a.bmp a.tga", "a.tga a.tif"}) {
    const CommandResult r = crossray(pair, dir);
    EXPECT_EQ(r.exitCode, 0) << pair << "\n" << r.out << r.err;
    EXPECT_NE(r.out.find("PASS"), std::string::npos) << pair;
  }
  Rgb2 other = pixels;
  other[4] = 0;  // the second pixel's green: 128 / 255 -> 0
  writeBytes(dir / "b.tga", tga(other));
  const CommandResult differs = crossray("a.tif b.tga --fail 0.1", dir);
  EXPECT_EQ(differs.exitCode, 2) << differs.out << differs.err;
  std::vector<unsigned char> cut = bmp(pixels);
  cut.resize(cut.size() - 4);
  writeBytes(dir / "cut.bmp", cut);
  const CommandResult damaged = crossray("a.bmp cut.bmp", dir);
  EXPECT_EQ(damaged.exitCode, 4);
  EXPECT_NE(damaged.err.find("cut.bmp: BMP "), std::string::npos) << damaged.err;
}

TEST(DiffCli, DamagedOpenExrFileIsFour) {
  const std::string damaged =
      "corrupt-images/openexr-damaged/Damaged/"
      "asan_heap-oob_4cb169_255_cc7ac9cde4b8634b31cb41c8fe89b92d_exr";
  CROSSRAY_NEED_TEST_DATA(damaged);
  const fs::path dir = outputDir("Damaged");
  writeImage((dir / "a.exr").string(), gradient());
  const CommandResult r = crossray("a.exr '" + test_data::path(damaged).string() + "'", dir);
  EXPECT_EQ(r.exitCode, 4) << r.err;
  EXPECT_NE(r.err.find("file error"), std::string::npos) << r.err;
}

TEST(DiffCli, JsonParsesAndMatchesTheTable) {
  const fs::path dir = outputDir("Json");
  writeImage((dir / "a.exr").string(), gradient());
  Image b = gradient();
  b.setBeauty(2, 1, Vec4f(0.25f, 0.125f, 0.75f, 1));
  writeImage((dir / "b \"q\".exr").string(), b);  // a name JSON must escape
  const CommandResult j = crossray("a.exr 'b \"q\".exr' --json --fail 0.01", dir);
  EXPECT_EQ(j.exitCode, 2);
  const auto json = nlohmann::json::parse(j.out);
  EXPECT_EQ(json["imageB"], "b \"q\".exr");
  EXPECT_EQ(json["status"], "failure");
  EXPECT_EQ(json["failPixels"], 1);
  EXPECT_EQ(json["channels"][2]["channel"], "B");
  EXPECT_EQ(json["overall"]["maxAbsError"].get<double>(), 0.25);
  EXPECT_EQ(json["overall"]["maxX"], 2);
  EXPECT_TRUE(json["overall"]["psnr"].is_number());
  // The table prints each channel's numbers with 6 digits; the JSON's agree with them.
  const CommandResult t = crossray("a.exr 'b \"q\".exr' --fail 0.01", dir);
  for (int c = 0; c < 4; ++c) {
    const auto& channel = json["channels"][std::size_t(c)];
    std::istringstream lines(t.out);
    std::string line;
    bool found = false;
    while (std::getline(lines, line)) {
      std::istringstream words(line);
      std::string name, mae, rms, maxAbs;
      words >> name >> mae >> rms >> maxAbs;
      if (name != channel["channel"]) continue;
      found = true;
      EXPECT_NEAR(std::stod(mae), channel["meanAbsError"].get<double>(), 1e-6);
      EXPECT_NEAR(std::stod(rms), channel["rmsError"].get<double>(), 1e-6);
      EXPECT_NEAR(std::stod(maxAbs), channel["maxAbsError"].get<double>(), 1e-6);
    }
    EXPECT_TRUE(found) << c << "\n" << t.out;
  }
}

TEST(DiffCli, DifferenceExrAndHeatMapPng) {
  const fs::path dir = outputDir("Outputs");
  writeImage((dir / "a.exr").string(), gradient());
  Image b = gradient();
  b.setBeauty(2, 1, Vec4f(0.25f, 0.125f, 0.75f, 1));
  writeImage((dir / "b.exr").string(), b);
  EXPECT_EQ(crossray("a.exr b.exr --fail 1 --warn 1 -o diff.exr", dir).exitCode, 0);
  const Image d = readImage((dir / "diff.exr").string());
  ASSERT_NE(d.findChannel("B"), nullptr);
  for (int y = 0; y < 3; ++y) {
    for (int x = 0; x < 4; ++x) {
      const Vec4f v = d.beauty(x, y);
      EXPECT_EQ(v, (x == 2 && y == 1) ? Vec4f(0, 0, 0.25f, 0) : Vec4f(0)) << x << "," << y;
    }
  }
  EXPECT_EQ(crossray("a.exr b.exr --fail 1 --warn 1 -o heat.png", dir).exitCode, 0);
  const Image heat = readImage((dir / "heat.png").string());
  EXPECT_GE(heat.width(), 4);
  EXPECT_GT(heat.height(), 3);  // the legend below
  // An opaque PNG reads back as R, G, B (no beauty alpha); 8-bit values are exact at 0 and 1.
  const auto rgb = [&](int x, int y) {
    const std::size_t i = std::size_t(y) * std::size_t(heat.width()) + std::size_t(x);
    return Vec3f(heat.findChannel("R")->values.at(i), heat.findChannel("G")->values.at(i),
                 heat.findChannel("B")->values.at(i));
  };
  ASSERT_NE(heat.findChannel("B"), nullptr);
  EXPECT_EQ(rgb(2, 1), Vec3f(1, 0, 0));  // the maximum difference is red
  EXPECT_EQ(rgb(0, 0), Vec3f(0, 0, 0));  // no difference is black
}

}  // namespace
}  // namespace crossray
