// crossray check as a script runs it: the JSON, the table, the kept images and diff's exit
// codes (the criteria themselves are tested on the library, tests/check).
#include <gtest/gtest.h>

#include "cli/cli_test_support.hpp"

#include <sys/wait.h>

#include <algorithm>
#include <cctype>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "image/image_io.hpp"

#include <nlohmann/json.hpp>

namespace crossray {
namespace {

namespace fs = std::filesystem;

using cli_test::CommandResult;
using cli_test::slurp;

fs::path outputDir(const std::string& name) { return cli_test::freshOutputDir("check-cli", name); }

// Runs `crossray check ARGS` in the scratch folder.
CommandResult crossray(const std::string& args, const fs::path& scratch) {
  return cli_test::runCrossray("check " + args, scratch, scratch);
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

// Small images keep the test fast; stage 1's statistics are per pixel, so the size does not
// change what they mean (the shipped scenes at 160x120 give the same verdicts).
const std::string kSmall = " --width 96 --height 72";

std::vector<std::string> keys(const nlohmann::ordered_json& object) {
  std::vector<std::string> names;
  for (const auto& item : object.items()) names.push_back(item.key());
  return names;
}

// The JSON scripts read: its keys in order, and the stage 1 verdicts.
TEST(CheckCli, StageOneJsonOnShippedScenes) {
  const fs::path dir = outputDir("StageOnePasses");
  const CommandResult r = crossray(
      scene("three_spheres.yaml") + " " + scene("spot_lights.yaml") + kSmall + " --stage 1 --json",
      dir);
  ASSERT_EQ(r.exitCode, 0) << r.out << r.err;
  const auto json = nlohmann::ordered_json::parse(r.out);
  EXPECT_EQ(keys(json), (std::vector<std::string>{"status", "exitCode", "scenes"}));
  EXPECT_EQ(json["status"], "pass");
  ASSERT_EQ(json["scenes"].size(), 2u);
  for (const auto& scene : json["scenes"]) {
    // --stage 1 only: no stage2.
    EXPECT_EQ(keys(scene), (std::vector<std::string>{"scene", "width", "height", "shadows",
                                                     "stage1", "exitCode"}));
    EXPECT_EQ(scene["width"], 96);
    const auto& stage1 = scene["stage1"];
    EXPECT_EQ(keys(stage1), (std::vector<std::string>{"pass",
                                                      "level",
                                                      "triangles",
                                                      "imageMean",
                                                      "meanAbsError",
                                                      "meanRelative",
                                                      "meanAbsErrorAllPixels",
                                                      "meanRelativeAllPixels",
                                                      "silhouettePixelsOver",
                                                      "meanRelativeLimit",
                                                      "pixels",
                                                      "silhouettePixels",
                                                      "interiorPixels",
                                                      "withinPixels",
                                                      "withinPercent",
                                                      "pixelTolerance",
                                                      "withinPercentLimit",
                                                      "interiorMaxAbsError",
                                                      "maxX",
                                                      "maxY",
                                                      "textured",
                                                      "textureDetailAllowance",
                                                      "shadowEdgePixels",
                                                      "maxShadowEdgeRadius",
                                                      "nonFinite"}));
    EXPECT_EQ(scene["shadows"], true);  // the default
    EXPECT_EQ(stage1["pass"], true);
    EXPECT_EQ(stage1["meanRelativeLimit"].get<double>(), 1e-4);
    EXPECT_EQ(stage1["pixels"], 96 * 72);
    // Measured: below 1e-6 of the mean (the float rounding of the raster path); the
    // criterion is 1e-4.
    EXPECT_LT(stage1["meanRelative"].get<double>(), 1e-4);
    EXPECT_GE(stage1["withinPercent"].get<double>(), 99.5);
  }
}

// checker_plane.yaml's only curved object is the textured ball: the untextured series is
// skipped, the textured one judges it at 4 x 4 samples per pixel and keeps its box-filtered frames
// (at the check's size) under their own names.
TEST(CheckCli, TexturedSeriesJsonAndFrames) {
  const fs::path dir = outputDir("TexturedSeries");
  const CommandResult r = crossray(scene("checker_plane.yaml") +
                                       " --width 96 --height 72 --stage 2 --levels 4,8,16 "
                                       "--json -o kept",
                                   dir);
  ASSERT_EQ(r.exitCode, 0) << r.out << r.err;
  const auto json = nlohmann::ordered_json::parse(r.out);
  const auto& stage2 = json["scenes"][0]["stage2"];
  EXPECT_EQ(stage2["verdict"], "skipped");
  const auto& textured = stage2["textured"];
  EXPECT_EQ(textured["verdict"], "pass");
  EXPECT_EQ(textured["supersampling"], 4);
  EXPECT_GT(textured["filterDifference"].get<double>(), 0.0);
  EXPECT_EQ(textured["floor"].get<double>(),
            std::max(1e-4 * textured["imageMean"].get<double>(),
                     12.0 * textured["filterDifference"].get<double>()));
  EXPECT_EQ(textured["judgedObjects"], 1);
  ASSERT_EQ(textured["objects"].size(), 1u);
  EXPECT_EQ(textured["objects"][0]["name"], "ball");
  EXPECT_EQ(textured["objects"][0]["judgedSteps"], 2);
  const Image kept =
      readImage((dir / "kept" / "checker_plane-stage2-textured-level16-raster.exr").string());
  EXPECT_EQ(kept.width(), 96);
  EXPECT_EQ(kept.height(), 72);
  EXPECT_TRUE(fs::is_regular_file(dir / "kept" / "checker_plane-stage2-textured-level4-heat.png"));
}

TEST(CheckCli, StageTwoJson) {
  const fs::path dir = outputDir("StageTwo");
  const CommandResult r = crossray(
      scene("three_spheres.yaml") + " --width 48 --height 36 --stage 2 --levels 4,8,16 --json",
      dir);
  ASSERT_EQ(r.exitCode, 0) << r.out << r.err;
  const auto json = nlohmann::ordered_json::parse(r.out);
  const auto& stage2 = json["scenes"][0]["stage2"];
  EXPECT_EQ(keys(stage2),
            (std::vector<std::string>{"pass", "verdict", "skipped", "imageMean", "minRatio",
                                      "minFall", "floor", "floorRelative", "nonFinite", "levels",
                                      "minJudgedSteps", "minObjectPixels", "judgedAnObject",
                                      "judgedObjects", "notJudgedObjects", "objects", "textured"}));
  EXPECT_EQ(stage2["verdict"], "pass");
  // No textured curved shape here: the textured series is skipped, with the same fields and its
  // samples per pixel.
  EXPECT_EQ(stage2["textured"]["verdict"], "skipped");
  EXPECT_TRUE(stage2["textured"]["pass"].get<bool>());
  EXPECT_EQ(stage2["textured"]["supersampling"], 4);
  EXPECT_EQ(stage2["judgedObjects"], 3);
  EXPECT_EQ(stage2["notJudgedObjects"], 0);
  ASSERT_EQ(stage2["levels"].size(), 3u);
  EXPECT_EQ(keys(stage2["levels"][0]),
            (std::vector<std::string>{"level", "triangles", "pixels", "meanAbsError", "maxAbsError",
                                      "ratio", "judged", "pass"}));
  EXPECT_TRUE(stage2["levels"][0]["ratio"].is_null());  // no previous level
  EXPECT_EQ(stage2["levels"][1]["level"], 8);
  // The ratio reads back as the very quotient of the two errors it is printed from.
  EXPECT_EQ(stage2["levels"][1]["ratio"].get<double>(),
            stage2["levels"][0]["meanAbsError"].get<double>() /
                stage2["levels"][1]["meanAbsError"].get<double>());
  // Each of the three spheres on its own: both steps judged.
  EXPECT_EQ(stage2["minJudgedSteps"], 2);
  EXPECT_TRUE(stage2["judgedAnObject"].get<bool>());
  ASSERT_EQ(stage2["objects"].size(), 3u);
  const auto& ball = stage2["objects"][0];
  EXPECT_EQ(keys(ball),
            (std::vector<std::string>{"id", "name", "fewestPixels", "judgeable", "judgedSteps",
                                      "pass", "verdict", "reason", "levels"}));
  EXPECT_EQ(ball["verdict"], "pass");
  EXPECT_EQ(ball["reason"], "");
  EXPECT_EQ(ball["id"], 2);
  EXPECT_EQ(ball["name"], "clay ball");
  EXPECT_EQ(ball["judgedSteps"], 2);
  EXPECT_TRUE(ball["pass"].get<bool>());
  ASSERT_EQ(ball["levels"].size(), 3u);
  EXPECT_EQ(keys(ball["levels"][1]),
            (std::vector<std::string>{"level", "pixels", "meanAbsError", "maxAbsError", "ratio",
                                      "judged", "pass"}));
}

// At 40 x 30 two spheres cover fewer than 64 compared pixels: stage 2 is not judged, which is
// diff's warning (exit 1), not a pass; the JSON and the table say which objects and why.
TEST(CheckCli, StageTwoNotJudgedIsAWarning) {
  const fs::path dir = outputDir("StageTwoNotJudged");
  const std::string args =
      scene("three_spheres.yaml") + " --width 40 --height 30 --stage 2 --levels 4,8,16";
  const CommandResult r = crossray(args + " --json", dir);
  ASSERT_EQ(r.exitCode, 1) << r.out << r.err;
  const auto json = nlohmann::ordered_json::parse(r.out);
  EXPECT_EQ(json["status"], "not judged");
  EXPECT_EQ(json["exitCode"], 1);
  const auto& stage2 = json["scenes"][0]["stage2"];
  EXPECT_FALSE(stage2["pass"].get<bool>());
  EXPECT_EQ(stage2["verdict"], "not judged");
  EXPECT_EQ(stage2["judgedObjects"], 1);
  EXPECT_EQ(stage2["notJudgedObjects"], 2);
  ASSERT_EQ(stage2["objects"].size(), 3u);
  EXPECT_EQ(stage2["objects"][0]["verdict"], "not judged");
  EXPECT_EQ(stage2["objects"][0]["fewestPixels"], 61);
  EXPECT_EQ(stage2["objects"][0]["reason"],
            "61 compared pixels at level 4, fewer than 64 (a larger image helps)");
  EXPECT_EQ(stage2["objects"][1]["verdict"], "pass");
  EXPECT_EQ(stage2["objects"][2]["verdict"], "not judged");
  const CommandResult table = crossray(args, dir);
  EXPECT_EQ(table.exitCode, 1);
  EXPECT_NE(table.out.find("clay ball                   61       2 3.47 4.23  <- not judged: 61 "
                           "compared pixels at level 4, fewer than 64 (a larger image helps)"),
            std::string::npos)
      << table.out;
  EXPECT_NE(
      table.out.find("    1 of 3 objects judged\n  stage 2 (analytic agreement, textured): "
                     "skipped, no textured curved analytic shape\n  NOT JUDGED\nNOT JUDGED\n"),
      std::string::npos)
      << table.out;
}

// Stage 2 judges kStage2MinJudgedSteps steps per object: two levels cannot.
TEST(CheckCli, StageTwoNeedsThreeLevels) {
  const fs::path dir = outputDir("StageTwoLevels");
  const CommandResult r = crossray(scene("three_spheres.yaml") + " --stage 2 --levels 4,8", dir);
  EXPECT_EQ(r.exitCode, 1) << r.err;
  EXPECT_NE(r.err.find("--levels needs at least 3 levels (stage 2 judges 2 steps per curved "
                       "object), got '4,8'"),
            std::string::npos)
      << r.err;
}

TEST(CheckCli, TableAndKeptImages) {
  const fs::path dir = outputDir("Table");
  const CommandResult r = crossray(
      scene("three_spheres.yaml") + " --width 48 --height 36 --levels 4,8,16 -o kept", dir);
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

// The kept EXRs take --compression as trace's and raster's do (zip without it); a bad value is
// a usage error before anything is rendered or the folder made.
TEST(CheckCli, KeptImagesTakeTheCompression) {
  const fs::path dir = outputDir("Compression");
  const std::string base = scene("three_spheres.yaml") + " --stage 1 --width 24 --height 18 ";
  const CommandResult r = crossray(base + "--compression piz -o kept", dir);
  ASSERT_EQ(r.exitCode, 0) << r.out << r.err;
  for (const char* f : {"three_spheres-stage1-trace.exr", "three_spheres-stage1-raster.exr"}) {
    const Image kept = readImage((dir / "kept" / f).string());
    EXPECT_EQ(std::get<std::string>(kept.findAttribute("compression")->value), "piz") << f;
  }
  ASSERT_EQ(crossray(base + "-o default", dir).exitCode, 0);
  const Image zip = readImage((dir / "default" / "three_spheres-stage1-trace.exr").string());
  EXPECT_EQ(std::get<std::string>(zip.findAttribute("compression")->value), "zip");

  const CommandResult bad = crossray(base + "--compression lzw -o refused", dir);
  EXPECT_EQ(bad.exitCode, 1);
  EXPECT_NE(bad.err.find("check: --compression must be none, zip, piz or dwaa, got 'lzw'"),
            std::string::npos)
      << bad.err;
  EXPECT_FALSE(fs::exists(dir / "refused"));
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
}

}  // namespace
}  // namespace crossray
