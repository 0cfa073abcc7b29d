// crossray raster as a user runs it: exit codes, messages, the EXR's layers and metadata.
#include <gtest/gtest.h>

#include "cli/cli_test_support.hpp"

#include <sys/wait.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "image/image.hpp"
#include "image/image_io.hpp"
#include "image/sha256.hpp"
#include "scene/scene_loader.hpp"

namespace crossray {
namespace {

namespace fs = std::filesystem;

using cli_test::CommandResult;
using cli_test::slurp;

fs::path outputDir(const std::string& name) { return cli_test::freshOutputDir("raster-cli", name); }

// Runs `crossray ARGS` in the source folder (scene paths are relative to it).
CommandResult crossray(const std::string& args, const fs::path& scratch) {
  return cli_test::runCrossray(args, scratch, CROSSRAY_SOURCE_DIR);
}

std::string stringAttribute(const Image& image, const std::string& name) {
  const Attribute* a = image.findAttribute(name);
  if (!a) return "<missing " + name + ">";
  if (const auto* s = std::get_if<std::string>(&a->value)) return *s;
  return "<not a string>";
}

TEST(RasterCli, Help) {
  const fs::path dir = outputDir("Help");
  CommandResult r = crossray("--help", dir);
  EXPECT_EQ(r.exitCode, 0);
  EXPECT_NE(r.out.find("raster    render a scene's direct lighting"), std::string::npos) << r.out;
  EXPECT_EQ(r.out.find("not in this version yet)\n  diff"), std::string::npos);
  r = crossray("raster --help", dir);
  EXPECT_EQ(r.exitCode, 0);
  for (const char* option :
       {"--tessellation", "--shadow-map-size", "--shadows", "--threads", "--spp"}) {
    EXPECT_NE(r.out.find(option), std::string::npos) << option;
  }
}

TEST(RasterCli, EverySceneRendersWithAovsAndMetadata) {
  const fs::path dir = outputDir("EveryScene");
  int scenes = 0;
  for (const auto& entry : fs::directory_iterator(fs::path(CROSSRAY_SOURCE_DIR) / "scenes")) {
    if (entry.path().extension() != ".yaml") continue;
    ++scenes;
    const std::string name = entry.path().stem().string();
    const fs::path exr = dir / (name + ".exr");
    const CommandResult r = crossray("raster scenes/" + name + ".yaml -o '" + exr.string() +
                                         "' --width 48 --height 30 --shadow-map-size 256 --quiet",
                                     dir);
    ASSERT_EQ(r.exitCode, 0) << name << ": " << r.err;
    EXPECT_EQ(r.err, "") << name;  // no warnings: in particular no NaN pixels
    const Image image = readImage(exr.string());
    EXPECT_EQ(image.width(), 48);
    EXPECT_EQ(image.height(), 30);
    for (const char* channel :
         {"R", "G", "B", "A", "Z", "N.X", "N.Y", "N.Z", "albedo.R", "albedo.G", "albedo.B", "id"}) {
      EXPECT_NE(image.findChannel(channel), nullptr) << name << " lacks " << channel;
    }
    for (const char* channel : {"R", "G", "B", "A"}) {
      for (float v : image.findChannel(channel)->values) ASSERT_TRUE(std::isfinite(v)) << name;
    }
    EXPECT_EQ(stringAttribute(image, "crossray:pipeline"), "raster") << name;
    EXPECT_EQ(stringAttribute(image, "crossray:resolution"), "48x30") << name;
    EXPECT_EQ(stringAttribute(image, "crossray:sceneFile"), "scenes/" + name + ".yaml");
    EXPECT_EQ(stringAttribute(image, "crossray:sceneSha256"),
              sha256File((fs::path(CROSSRAY_SOURCE_DIR) / "scenes" / (name + ".yaml")).string()));
    const int level = loadScene(entry.path().string()).settings.tessellationLevel;
    EXPECT_EQ(stringAttribute(image, "crossray:tessellation"),
              "default " + std::to_string(level) + ", per-object levels from the scene")
        << name;
    EXPECT_NE(image.findAttribute("crossray:shadowMapSize"), nullptr);
    EXPECT_NE(image.findAttribute("crossray:renderTime"), nullptr);
    EXPECT_EQ(stringAttribute(image, "crossray:shadows"), "on") << name;
  }
  EXPECT_GE(scenes, 9);
}

TEST(RasterCli, TessellationOverrideIsRecorded) {
  const fs::path dir = outputDir("Tessellation");
  const fs::path exr = dir / "t.exr";
  const CommandResult r =
      crossray("raster scenes/three_spheres.yaml -o '" + exr.string() +
                   "' --width 32 --height 24 --tessellation 5 --shadows off --quiet",
               dir);
  ASSERT_EQ(r.exitCode, 0) << r.err;
  const Image image = readImage(exr.string());
  EXPECT_EQ(stringAttribute(image, "crossray:tessellation"), "override 5");
  EXPECT_EQ(stringAttribute(image, "crossray:shadows"), "off");
}

TEST(RasterCli, SizeAboveTheDriverLimitIsExit2) {
  const fs::path dir = outputDir("TooBig");
  const fs::path exr = dir / "big.exr";
  const CommandResult r = crossray(
      "raster scenes/three_spheres.yaml -o '" + exr.string() + "' --width 20000 --height 4", dir);
  EXPECT_EQ(r.exitCode, 2) << r.err;
  EXPECT_NE(r.err.find("exceeds the OpenGL driver's limit"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(exr));
}

TEST(RasterCli, BadOptionsAreUsageErrors) {
  const fs::path dir = outputDir("Usage");
  const std::string out = " -o '" + (dir / "x.exr").string() + "'";
  EXPECT_EQ(crossray("raster scenes/three_spheres.yaml" + out + " --shadows maybe", dir).exitCode,
            1);
  EXPECT_EQ(crossray("raster scenes/three_spheres.yaml" + out + " --tessellation 0", dir).exitCode,
            1);
  EXPECT_EQ(crossray("raster scenes/three_spheres.yaml", dir).exitCode, 1);  // no -o
  EXPECT_EQ(crossray("raster scenes/missing.yaml" + out, dir).exitCode, 2);
}

// The raster path warns of an unlit scene and a black image as trace does (tests/cli
// test_trace_cli.cpp has the cases), one line each, with --quiet too; the render succeeds.
TEST(RasterCli, WarnsOfAnUnlitSceneAndABlackImage) {
  const fs::path dir = outputDir("Warnings");
  const fs::path scene = dir / "dark.yaml";
  std::ofstream(scene) << "camera:\n  eye: [0, 0, 5]\n  look_at: [0, 0, 0]\n"
                          "film:\n  width: 8\n  height: 6\nobjects:\n  - shape: sphere\n";
  const CommandResult r = crossray(
      "raster '" + scene.string() + "' --quiet -o '" + (dir / "dark.exr").string() + "'", dir);
  ASSERT_EQ(r.exitCode, 0) << r.err;
  const std::string prefix = "crossray raster: warning: " + scene.string() + ": ";
  EXPECT_EQ(r.err, prefix +
                       "nothing lights the scene (no light, no emissive object, no environment): "
                       "only the ambient term and the background will show\n" +
                       prefix +
                       "the rendered image is entirely black (R, G and B are 0 in every pixel)\n");
}

}  // namespace
}  // namespace crossray
