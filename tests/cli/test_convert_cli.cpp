// crossray convert: an EXR render's display image, identical to the render command's own PNG,
// and --exposure on trace and raster.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>
#include <variant>

#include "cli/cli_test_support.hpp"
#include "image/image.hpp"
#include "image/image_io.hpp"

namespace crossray {
namespace {

namespace fs = std::filesystem;

using cli_test::CommandResult;

fs::path outputDir(const std::string& name) { return cli_test::freshOutputDir("convert", name); }

// 'PATH', for a command line (built by appending: GCC 12 warns falsely on "'" + string&&).
std::string quoted(const fs::path& path) {
  std::string text = "'";
  text += path.string();
  text += "'";
  return text;
}

CommandResult crossray(const std::string& args, const fs::path& scratch) {
  return cli_test::runCrossray(args, scratch, CROSSRAY_SOURCE_DIR);
}

// A small render (3 spheres, 40 x 30, 1 spp: well under a second) to `outputs` ("-o a -o b").
void render(const std::string& command, const std::string& outputs, const std::string& extra,
            const fs::path& dir) {
  const CommandResult r = crossray(command + " scenes/three_spheres.yaml --width 40 --height 30 " +
                                       "--spp 1 --quiet " + outputs + " " + extra,
                                   dir);
  ASSERT_EQ(r.exitCode, 0) << r.err;
}

// Every channel of both files, value for value (the PNG's pixel data, whatever its metadata).
void expectSamePixels(const fs::path& a, const fs::path& b) {
  const Image x = readImage(a.string());
  const Image y = readImage(b.string());
  ASSERT_EQ(x.width(), y.width());
  ASSERT_EQ(x.height(), y.height());
  ASSERT_EQ(x.channels().size(), y.channels().size());
  for (std::size_t c = 0; c < x.channels().size(); ++c) {
    EXPECT_EQ(x.channels()[c].name, y.channels()[c].name);
    EXPECT_EQ(x.channels()[c].values, y.channels()[c].values) << x.channels()[c].name;
  }
}

std::string text(const Image& image, const char* name) {
  const Attribute* a = image.findAttribute(name);
  if (a == nullptr) return "<missing>";
  if (const auto* s = std::get_if<std::string>(&a->value)) return *s;
  if (const auto* i = std::get_if<int>(&a->value)) return std::to_string(*i);
  return std::to_string(std::get<float>(a->value));
}

TEST(Convert, GivesTheRenderCommandsPngPixels) {
  const fs::path dir = outputDir("SamePixels");
  const std::string a = quoted(dir / "a.exr");
  render("trace", "-o " + a + " -o '" + (dir / "a.png").string() + "'", "", dir);
  CommandResult r = crossray("convert " + a + " -o '" + (dir / "b.png").string() + "'", dir);
  ASSERT_EQ(r.exitCode, 0) << r.err;
  expectSamePixels(dir / "a.png", dir / "b.png");
  const Image b = readImage((dir / "b.png").string());
  EXPECT_EQ(text(b, "crossray:convertedFrom"), (dir / "a.exr").string());
  EXPECT_EQ(text(b, "crossray:pipeline"), "trace");  // the render's provenance, carried over
  EXPECT_EQ(text(b, "crossray:view"), "Standard");
  EXPECT_NE(text(b, "worldToNDC"), "<missing>");

  // The same with the tone-mapping view, an exposure and alpha, from a raster render too.
  const std::string options = "--view 'Khronos PBR Neutral' --exposure 1.5 --png-alpha";
  render("trace", "-o " + a + " -o '" + (dir / "c.png").string() + "'", options, dir);
  r = crossray("convert " + a + " -o '" + (dir / "d.png").string() + "' " + options, dir);
  ASSERT_EQ(r.exitCode, 0) << r.err;
  expectSamePixels(dir / "c.png", dir / "d.png");
  const Image d = readImage((dir / "d.png").string());
  EXPECT_EQ(d.channels().size(), 4u);
  EXPECT_EQ(text(d, "crossray:exposure"), "1.5");
  EXPECT_EQ(text(d, "crossray:view"), "Khronos PBR Neutral");
}

TEST(Convert, ExposureScalesDisplayImagesOnly) {
  const fs::path dir = outputDir("Exposure");
  render("raster",
         "-o '" + (dir / "plain.exr").string() + "' -o '" + (dir / "plain.png").string() + "'", "",
         dir);
  render("raster",
         "-o '" + (dir / "lit.exr").string() + "' -o '" + (dir / "lit.png").string() + "'",
         "--exposure 2", dir);
  // The EXR stays scene-linear: the same pixels with or without --exposure.
  expectSamePixels(dir / "plain.exr", dir / "lit.exr");
  // +2 EV is the EXR times 4 through the display: convert of a x4 EXR gives the same PNG.
  Image quadrupled = readImage((dir / "plain.exr").string());
  for (const char* name : {"R", "G", "B"}) {
    for (float& v : quadrupled.findChannel(name)->values) v *= 4.0f;
  }
  writeImage((dir / "x4.exr").string(), quadrupled);
  const CommandResult r = crossray(
      "convert '" + (dir / "x4.exr").string() + "' -o '" + (dir / "x4.png").string() + "'", dir);
  ASSERT_EQ(r.exitCode, 0) << r.err;
  expectSamePixels(dir / "lit.png", dir / "x4.png");
  EXPECT_EQ(text(readImage((dir / "lit.png").string()), "crossray:exposure"), "2");
  EXPECT_EQ(text(readImage((dir / "plain.png").string()), "crossray:exposure"), "0");
  EXPECT_EQ(crossray("trace scenes/three_spheres.yaml -o x.png --exposure bright", dir).exitCode,
            1);
  EXPECT_EQ(crossray("trace scenes/three_spheres.yaml -o x.png --exposure 100", dir).exitCode, 1);
}

TEST(Convert, BadInputIsRefusedWithoutWritingAnything) {
  const fs::path dir = outputDir("BadInput");
  const fs::path out = dir / "out.png";
  const auto refuse = [&](const std::string& input, const std::string& message) {
    const CommandResult r = crossray("convert '" + input + "' -o '" + out.string() + "'", dir);
    EXPECT_EQ(r.exitCode, 2) << input << ": " << r.err;
    EXPECT_NE(r.err.find(message), std::string::npos) << r.err;
    EXPECT_FALSE(fs::exists(out)) << input;
  };
  refuse((dir / "missing.exr").string(), "missing.exr");
  std::ofstream((dir / "text.exr").string()) << "not an image\n";
  refuse((dir / "text.exr").string(), "text.exr");
  Image depthOnly = Image::withoutChannels(4, 2);
  depthOnly.addChannel("Z", 1.0f);
  writeImage((dir / "depth.exr").string(), depthOnly);
  refuse((dir / "depth.exr").string(), "no R channel (channels: Z)");
  Image grey(4, 2);
  writeImage((dir / "grey.png").string(), grey);
  refuse((dir / "grey.png").string(), "not an OpenEXR file");
  // The output naming the input: refused before anything is read or written.
  const std::string png = (dir / "grey.png").string();
  const std::uintmax_t size = fs::file_size(png);
  const CommandResult same = crossray("convert '" + png + "' -o '" + png + "'", dir);
  EXPECT_EQ(same.exitCode, 2);
  EXPECT_NE(same.err.find("refusing to overwrite"), std::string::npos) << same.err;
  EXPECT_EQ(fs::file_size(png), size);
}

TEST(Convert, UsageAndHelp) {
  const fs::path dir = outputDir("Usage");
  CommandResult r = crossray("convert --help", dir);
  EXPECT_EQ(r.exitCode, 0);
  for (const char* flag : {"--output", "--display", "--view", "--exposure", "--png-alpha"}) {
    EXPECT_NE(r.out.find(flag), std::string::npos) << flag;
  }
  EXPECT_NE(crossray("--help", dir).out.find("convert"), std::string::npos);
  EXPECT_EQ(crossray("convert", dir).exitCode, 1);
  EXPECT_EQ(crossray("convert a.exr", dir).exitCode, 1);  // no -o
  r = crossray("convert a.exr -o '" + (dir / "b.exr").string() + "'", dir);
  EXPECT_EQ(r.exitCode, 1);
  EXPECT_NE(r.err.find("display images"), std::string::npos) << r.err;
  r = crossray("convert a.exr -o '" + (dir / "b.png").string() + "' --exposre 1", dir);
  EXPECT_EQ(r.exitCode, 1);
  EXPECT_NE(r.err.find("--exposure"), std::string::npos) << r.err;  // the suggestion
}

}  // namespace
}  // namespace crossray
