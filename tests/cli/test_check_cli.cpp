// crossray check as a script runs it: the JSON, the table, the kept images and diff's exit
// codes (the criteria themselves are tested on the library, tests/check).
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
}

}  // namespace
}  // namespace crossray
