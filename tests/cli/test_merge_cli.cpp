// crossray merge's command line: help, usage errors, and the files it refuses (exit 2, nothing
// written, an existing output untouched). The merge itself against full renders is the "farm"
// label's test (tests/merge/merge_farm_test.cpp); its logic the image layer's
// (tests/image/test_tile_merge.cpp).
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "cli/cli_test_support.hpp"

namespace crossray {
namespace {

namespace fs = std::filesystem;

using cli_test::CommandResult;

class MergeCliTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = cli_test::freshOutputDir(
        "cli-merge", ::testing::UnitTest::GetInstance()->current_test_info()->name());
  }
  CommandResult crossray(const std::string& args) {
    return cli_test::runCrossray(args, dir_, dir_);
  }
  // The two halves of an 8 x 4 render of one sphere, top.exr and bottom.exr.
  void renderHalves() {
    std::ofstream(dir_ / "scene.yaml")
        << "camera:\n  eye: [0, 0, 5]\n  look_at: [0, 0, 0]\nfilm:\n  width: 8\n  height: 4\n"
           "lights:\n  - type: point\n    position: [0, 0, 5]\n"
           "objects:\n  - shape: sphere\n    radius: 1\n";
    for (const char* half : {"top 0,0,8,2", "bottom 0,2,8,4"}) {
      const std::string spec = half;
      const std::string name = spec.substr(0, spec.find(' '));
      const CommandResult r = crossray("trace scene.yaml --quiet --crop " +
                                       spec.substr(spec.find(' ') + 1) + " -o " + name + ".exr");
      ASSERT_EQ(r.exitCode, 0) << r.err;
    }
  }
  fs::path dir_;
};

TEST_F(MergeCliTest, HelpDescribesTheCommand) {
  const CommandResult r = crossray("merge --help");
  EXPECT_EQ(r.exitCode, 0);
  EXPECT_NE(r.out.find("crossray merge TILE.exr... -o FULL.exr"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("crossray:commandLine"), std::string::npos) << r.out;
  const CommandResult top = crossray("--help");
  EXPECT_NE(top.out.find("  merge     assemble the EXR tiles"), std::string::npos) << top.out;
}

TEST_F(MergeCliTest, MergesTheHalvesOfARender) {
  renderHalves();
  const CommandResult r = crossray("merge top.exr bottom.exr -o full.exr");
  EXPECT_EQ(r.exitCode, 0) << r.err;
  EXPECT_EQ(r.err, "crossray merge: 2 tiles -> full.exr: 8x4, 12 channels\n");
  EXPECT_TRUE(fs::is_regular_file(dir_ / "full.exr"));
}

TEST_F(MergeCliTest, UsageErrors) {
  EXPECT_EQ(crossray("merge -o full.exr").exitCode, 1);
  EXPECT_EQ(crossray("merge top.exr").exitCode, 1);
  const CommandResult png = crossray("merge top.exr -o full.png");
  EXPECT_EQ(png.exitCode, 1);
  EXPECT_NE(png.err.find("merge: -o full.png: the merged frame is an .exr file"), std::string::npos)
      << png.err;
}

TEST_F(MergeCliTest, NeverWritesOverATile) {
  renderHalves();
  const std::string before = cli_test::slurp(dir_ / "top.exr");
  for (const char* output : {"top.exr", "./top.exr"}) {
    const CommandResult r = crossray(std::string("merge top.exr bottom.exr -o ") + output);
    EXPECT_EQ(r.exitCode, 2);
    EXPECT_NE(r.err.find(" is the tile top.exr: refusing to overwrite an input"), std::string::npos)
        << r.err;
  }
  EXPECT_EQ(cli_test::slurp(dir_ / "top.exr"), before);
}

TEST_F(MergeCliTest, RefusesUnreadableAndForeignFilesWritingNothing) {
  renderHalves();
  const std::string bytes = cli_test::slurp(dir_ / "bottom.exr");
  std::ofstream(dir_ / "truncated.exr", std::ios::binary) << bytes.substr(0, bytes.size() / 2);
  // An existing output stays as it was when the merge is refused.
  std::ofstream(dir_ / "full.exr") << "previous";
  struct Case {
    std::string tile, expected;
  };
  const Case cases[] = {
      {"truncated.exr", "truncated.exr: "},
      {"absent.exr", "absent.exr not found"},
      {"scene.yaml", "scene.yaml: "},
  };
  for (const Case& c : cases) {
    const CommandResult r = crossray("merge top.exr " + c.tile + " -o full.exr");
    EXPECT_EQ(r.exitCode, 2) << c.tile << ": " << r.err;
    EXPECT_NE(r.err.find("crossray merge: error: " + c.expected), std::string::npos) << r.err;
    EXPECT_EQ(cli_test::slurp(dir_ / "full.exr"), "previous") << c.tile;
  }
  // A display image of the render: readable, but not a crossray EXR tile.
  ASSERT_EQ(crossray("trace scene.yaml --quiet -o bottom.png").exitCode, 0);
  const CommandResult png = crossray("merge bottom.png -o full.exr");
  EXPECT_EQ(png.exitCode, 2) << png.err;
  EXPECT_NE(png.err.find("bottom.png: not an OpenEXR file"), std::string::npos) << png.err;
  EXPECT_EQ(cli_test::slurp(dir_ / "full.exr"), "previous");
}

TEST_F(MergeCliTest, NamesTheMissingTilesRectangle) {
  renderHalves();
  const CommandResult r = crossray("merge top.exr -o full.exr");
  EXPECT_EQ(r.exitCode, 2);
  EXPECT_NE(r.err.find("16 pixels of the 8x4 frame are in no tile (1 tile given); missing, as "
                       "x0,y0,x1,y1:\n  0,2,8,4\n"),
            std::string::npos)
      << r.err;
  EXPECT_FALSE(fs::exists(dir_ / "full.exr"));
}

}  // namespace
}  // namespace crossray
