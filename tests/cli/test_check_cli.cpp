// crossray check as a script runs it: stage 1 passes where the pipelines agree and catches a
// pipeline broken on purpose (CROSSRAY_CHECK_FAULT, test-only); stage 2 shows the
// tessellation error falling at the second-order rate; diff's exit codes.
#include <gtest/gtest.h>

#include "cli/cli_test_support.hpp"
#include "cli/json_test_support.hpp"

#include <sys/wait.h>

#include <cctype>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>

#include "image/image_io.hpp"

namespace crossray {
namespace {

namespace fs = std::filesystem;

using cli_test::CommandResult;
using cli_test::slurp;

fs::path outputDir(const std::string& name) { return cli_test::freshOutputDir("check-cli", name); }

// Runs `crossray check ARGS` in the scratch folder; `environment` is prefixed to the command
// (e.g. "CROSSRAY_CHECK_FAULT=attenuation").
CommandResult crossray(const std::string& args, const fs::path& scratch,
                       const std::string& environment = "") {
  return cli_test::runCrossray("check " + args, scratch, scratch, environment);
}

// Built by appending: GCC 12's -Wrestrict misfires on a chain of + starting from a literal.
std::string scene(const std::string& name) {
  std::string quoted = "'";
  quoted += CROSSRAY_SOURCE_DIR;
  quoted += "/scenes/";
  quoted += name;
  quoted += "'";
  return quoted;
}

using cli_test::Json;

double number(const Json& json, const std::string& key) {
  const auto it = json.values.find(key);
  EXPECT_NE(it, json.values.end()) << key;
  return it == json.values.end() ? -1.0 : std::stod(it->second);
}

// Small images keep the test fast; stage 1's statistics are per pixel, so the size does not
// change what they mean (the shipped scenes at 160x120 give the same verdicts).
const std::string kSmall = " --width 96 --height 72";

TEST(CheckCli, StageOnePassesOnShippedScenes) {
  const fs::path dir = outputDir("StageOnePasses");
  const CommandResult r =
      crossray(scene("three_spheres.yaml") + " " + scene("spot_lights.yaml") + kSmall + " --stage 1 --json", dir);
  ASSERT_EQ(r.exitCode, 0) << r.out << r.err;
  const Json json(r.out);
  ASSERT_TRUE(json.ok()) << r.out;
  EXPECT_EQ(json.values.at("status"), "pass");
  for (const char* s : {"scenes.0", "scenes.1"}) {
    const std::string k = std::string(s) + ".stage1.";
    EXPECT_EQ(json.values.at(k + "pass"), "true");
    // Measured: below 1e-6 of the mean (the float rounding of the raster path); the
    // criterion is 1e-4.
    EXPECT_LT(number(json, k + "meanRelative"), 1e-4);
    EXPECT_GE(number(json, k + "withinPercent"), 99.5);
    EXPECT_GT(number(json, k + "interiorPixels"), 0.9 * 96 * 72 * 0.5);
    EXPECT_EQ(json.values.count(std::string(s) + ".stage2.pass"), 0u);  // --stage 1 only
  }
}

// A camera off by one pixel in one pipeline moves every edge and gradient: stage 1 fails.
TEST(CheckCli, StageOneCatchesACameraShiftedByOnePixel) {
  const fs::path dir = outputDir("ShiftedCamera");
  const CommandResult r = crossray(scene("three_spheres.yaml") + kSmall + " --stage 1 --json", dir,
                                   "CROSSRAY_CHECK_FAULT=shift-camera");
  ASSERT_EQ(r.exitCode, 2) << r.out << r.err;
  const Json json(r.out);
  ASSERT_TRUE(json.ok()) << r.out;
  EXPECT_EQ(json.values.at("status"), "failure");
  EXPECT_EQ(json.values.at("scenes.0.stage1.pass"), "false");
  // Measured 52% of the pixels within 1e-3 and a mean error of 1.3% of the image mean.
  EXPECT_LT(number(json, "scenes.0.stage1.withinPercent"), 90.0);
  EXPECT_GT(number(json, "scenes.0.stage1.meanRelative"), 1e-3);
}

// The tracer's point light 1% weaker (kc x 1.01, 7.3): a shading error of about 0.5% of the
// image's mean (the directional fill and the ambient term are untouched), far above 1e-4.
TEST(CheckCli, StageOneCatchesAWrongLightAttenuation) {
  const fs::path dir = outputDir("WrongAttenuation");
  const CommandResult r = crossray(scene("three_spheres.yaml") + kSmall + " --stage 1 --json", dir,
                                   "CROSSRAY_CHECK_FAULT=attenuation");
  ASSERT_EQ(r.exitCode, 2) << r.out << r.err;
  const Json json(r.out);
  ASSERT_TRUE(json.ok()) << r.out;
  EXPECT_EQ(json.values.at("scenes.0.stage1.pass"), "false");
  const double relative = number(json, "scenes.0.stage1.meanRelative");
  EXPECT_GT(relative, 1e-3);
  EXPECT_LT(relative, 1e-2);  // a 1% light error cannot exceed 1% of the image
}

// Inscribed polygons with exact vertex normals are a second-order approximation: the shading
// error on the spheres falls about 4x per doubling of the level (measured 3.9 to 4.1).
TEST(CheckCli, StageTwoErrorFallsAtTheSecondOrderRate) {
  const fs::path dir = outputDir("StageTwo");
  const CommandResult r =
      crossray(scene("three_spheres.yaml") + kSmall + " --stage 2 --levels 4,8,16,32 --json", dir);
  ASSERT_EQ(r.exitCode, 0) << r.out << r.err;
  const Json json(r.out);
  ASSERT_TRUE(json.ok()) << r.out;
  const std::string k = "scenes.0.stage2.levels.";
  EXPECT_EQ(json.values.at("scenes.0.stage2.pass"), "true");
  EXPECT_EQ(json.values.at(k + "3.level"), "32");
  double previousTriangles = 0.0;
  for (int i = 0; i < 4; ++i) {
    const std::string row = k + std::to_string(i) + ".";
    const double triangles = number(json, row + "triangles");
    EXPECT_GT(triangles, 3.5 * previousTriangles);  // 4x the triangles per doubling
    previousTriangles = triangles;
    if (i == 0) continue;
    const double ratio = number(json, row + "ratio");
    // 4 for a second-order error; the band leaves room for the changing set of compared
    // pixels and the specular highlight's nonlinearity, and excludes first order (2).
    EXPECT_GT(ratio, 3.0) << row;
    EXPECT_LT(ratio, 5.5) << row;
    EXPECT_NEAR(number(json, row + "meanAbsError") * ratio, number(json, k + std::to_string(i - 1) + ".meanAbsError"),
                1e-6 * number(json, k + std::to_string(i - 1) + ".meanAbsError"));
  }
}

TEST(CheckCli, TableAndKeptImages) {
  const fs::path dir = outputDir("Table");
  const CommandResult r = crossray(scene("three_spheres.yaml") + " --width 48 --height 36 --levels 4,8 -o kept", dir);
  ASSERT_EQ(r.exitCode, 0) << r.out << r.err;
  EXPECT_NE(r.out.find("stage 1 (pipeline agreement"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("level  triangles"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("\nPASS\n"), std::string::npos) << r.out;
  for (const char* f : {"three_spheres-stage1-trace.exr", "three_spheres-stage1-raster.exr",
                        "three_spheres-stage1-heat.png", "three_spheres-stage2-level8-raster.exr",
                        "three_spheres-stage2-level8-heat.png"}) {
    EXPECT_TRUE(fs::is_regular_file(dir / "kept" / f)) << f;
  }
  const Image kept = readImage((dir / "kept" / "three_spheres-stage1-raster.exr").string());
  EXPECT_EQ(kept.width(), 48);
  EXPECT_EQ(kept.height(), 36);
}

TEST(CheckCli, ExitCodes) {
  const fs::path dir = outputDir("ExitCodes");
  const CommandResult missing = crossray("no_such_scene.yaml --stage 1", dir);
  EXPECT_EQ(missing.exitCode, 4) << missing.err;
  EXPECT_NE(missing.err.find("no_such_scene.yaml"), std::string::npos) << missing.err;
  std::ofstream(dir / "bad.yaml") << "objects:\n  - shape: spheer\n";
  const CommandResult bad = crossray("bad.yaml --stage 1", dir);
  EXPECT_EQ(bad.exitCode, 4) << bad.err;
  EXPECT_NE(bad.err.find("spheer"), std::string::npos) << bad.err;
  EXPECT_EQ(crossray(scene("three_spheres.yaml") + " --stage 3", dir).exitCode, 1);
  EXPECT_EQ(crossray(scene("three_spheres.yaml") + " --levels 8,4", dir).exitCode, 1);
  EXPECT_EQ(crossray("", dir).exitCode, 1);
  EXPECT_EQ(crossray(scene("three_spheres.yaml") + " --stage 1", dir, "CROSSRAY_CHECK_FAULT=bogus").exitCode, 1);
}

}  // namespace
}  // namespace crossray
