// `crossray export --to pbrt` on every shipped scene: each export is well-formed pbrt-v4 syntax
// by the checker written from pbrt-v4's documented format (export/pbrt_syntax.hpp; no pbrt-v4
// binary is packaged for Debian 12), and a refused export writes nothing.
#include <gtest/gtest.h>

#include <algorithm>
#include <vector>

#include "cli/cli_test_support.hpp"
#include "export/pbrt_syntax.hpp"

namespace crossray::cli_test {
namespace {

std::vector<fs::path> shippedScenes() {
  std::vector<fs::path> scenes;
  for (const auto& entry : fs::directory_iterator(fs::path(CROSSRAY_SOURCE_DIR) / "scenes")) {
    if (entry.path().extension() == ".yaml") scenes.push_back(entry.path());
  }
  std::sort(scenes.begin(), scenes.end());
  return scenes;
}

TEST(PbrtExportCli, EveryShippedSceneExportsToWellFormedPbrt) {
  const fs::path dir = freshOutputDir("PbrtExportCli", "EveryScene");
  const std::vector<fs::path> scenes = shippedScenes();
  ASSERT_GE(scenes.size(), 13u);  // scenes/ holds 13 scenes today; a lost glob would pass empty
  for (const fs::path& scene : scenes) {
    const fs::path out = dir / (scene.stem().string() + ".pbrt");
    const CommandResult r = runCrossray(
        "export '" + scene.string() + "' --to pbrt -o '" + out.string() + "'", dir, dir);
    ASSERT_EQ(r.exitCode, 0) << scene << "\n" << r.err;
    EXPECT_NE(r.out.find("crossray export: wrote " + out.string() + " (pbrt, "), std::string::npos)
        << r.out;
    const pbrt_syntax::Parsed parsed = pbrt_syntax::parse(slurp(out));
    EXPECT_TRUE(parsed.errors.empty()) << scene << ": " << parsed.errors.front();
    const bool hasShape = std::any_of(parsed.statements.begin(), parsed.statements.end(),
                                      [](const auto& s) { return s.directive == "Shape"; });
    EXPECT_TRUE(hasShape) << scene;
  }
}

TEST(PbrtExportCli, StrictRefusalWritesNothing) {
  const fs::path dir = freshOutputDir("PbrtExportCli", "Strict");
  const fs::path scene = fs::path(CROSSRAY_SOURCE_DIR) / "scenes" / "shapes_gallery.yaml";
  const fs::path out = dir / "gallery.pbrt";
  const CommandResult r = runCrossray(
      "export '" + scene.string() + "' --to pbrt --strict -o '" + out.string() + "'", dir, dir);
  EXPECT_EQ(r.exitCode, 2) << r.err;
  EXPECT_NE(r.err.find("--strict refuses approximations"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(out));
  // Nothing else either (no temporary left behind): only the captured streams.
  for (const auto& entry : fs::directory_iterator(dir)) {
    const std::string name = entry.path().filename().string();
    EXPECT_TRUE(name == "stdout.txt" || name == "stderr.txt") << name;
  }
}

TEST(PbrtExportCli, ApproximationsArePrintedAsWarnings) {
  const fs::path dir = freshOutputDir("PbrtExportCli", "Warnings");
  const fs::path scene = fs::path(CROSSRAY_SOURCE_DIR) / "scenes" / "shapes_gallery.yaml";
  const CommandResult r = runCrossray("export '" + scene.string() + "' -o gallery.pbrt", dir, dir);
  ASSERT_EQ(r.exitCode, 0) << r.err;
  EXPECT_NE(r.err.find("crossray export: warning: approximated: object 8 (torus 'torus'): torus "
                       "tessellated at level"),
            std::string::npos)
      << r.err;
  EXPECT_TRUE(fs::exists(dir / "gallery.pbrt"));
}

}  // namespace
}  // namespace crossray::cli_test
