// The crossray command as a user runs it: exit codes, messages, files written or left alone.
#include <gtest/gtest.h>

#include "cli/cli_test_support.hpp"

#include <sys/wait.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <tuple>
#include <utility>

#include "image/image.hpp"
#include "image/image_io.hpp"
#include "image/sha256.hpp"

namespace crossray {
namespace {

namespace fs = std::filesystem;

using cli_test::CommandResult;
using cli_test::slurp;

fs::path outputDir(const std::string& name) { return cli_test::freshOutputDir("cli", name); }

// Runs `crossray ARGS` in the source folder (scene paths are relative to it).
CommandResult crossray(const std::string& args, const fs::path& scratch) {
  return cli_test::runCrossray(args, scratch, CROSSRAY_SOURCE_DIR);
}

TEST(Cli, HelpAndVersion) {
  const fs::path dir = outputDir("Help");
  CommandResult r = crossray("--help", dir);
  EXPECT_EQ(r.exitCode, 0);
  EXPECT_NE(r.out.find("trace"), std::string::npos);
  r = crossray("trace --help", dir);
  EXPECT_EQ(r.exitCode, 0);
  for (const char* flag : {"--width", "--height", "--spp", "--seed", "--threads", "--max-depth",
                           "--crop", "--aov", "--quiet", "--half", "--display", "--view"}) {
    EXPECT_NE(r.out.find(flag), std::string::npos) << flag;
  }
  r = crossray("--version", dir);
  EXPECT_EQ(r.exitCode, 0);
  EXPECT_EQ(r.out.rfind("crossray ", 0), 0u);
}

TEST(Cli, UsageErrorsExitWithOne) {
  const fs::path dir = outputDir("Usage");
  EXPECT_EQ(crossray("", dir).exitCode, 1);
  EXPECT_EQ(crossray("frobnicate", dir).exitCode, 1);
  EXPECT_EQ(crossray("trace", dir).exitCode, 1);
  EXPECT_EQ(crossray("trace scenes/showcase.yaml", dir).exitCode, 1);  // no -o
  const CommandResult r = crossray("trace scenes/showcase.yaml -o x.exr --spp zero", dir);
  EXPECT_EQ(r.exitCode, 1);
  EXPECT_NE(r.err.find("--spp"), std::string::npos);
  EXPECT_EQ(crossray("trace scenes/showcase.yaml -o x.exr --crop 1,2,3", dir).exitCode, 1);
  EXPECT_EQ(crossray("trace scenes/showcase.yaml -o x.exr --aov colour", dir).exitCode, 1);
}

bool allFinite(const Image& image, const char* channel) {
  const ImageChannel* c = image.findChannel(channel);
  if (!c) return false;
  for (float v : c->values) {
    if (!std::isfinite(v)) return false;
  }
  return true;
}

std::string stringAttribute(const Image& image, const std::string& name) {
  const Attribute* a = image.findAttribute(name);
  if (!a) return "<missing " + name + ">";
  if (const auto* s = std::get_if<std::string>(&a->value)) return *s;
  return "<not a string>";
}

// Every scene in scenes/ renders (small, one sample) without NaN, with every AOV layer and
// the metadata a reference image needs.
TEST(Cli, EverySceneRendersWithAovsAndMetadata) {
  const fs::path dir = outputDir("EveryScene");
  int scenes = 0;
  for (const auto& entry : fs::directory_iterator(fs::path(CROSSRAY_SOURCE_DIR) / "scenes")) {
    if (entry.path().extension() != ".yaml") continue;
    ++scenes;
    const std::string name = entry.path().stem().string();
    const fs::path exr = dir / (name + ".exr");
    const CommandResult r = crossray("trace scenes/" + name + ".yaml -o '" + exr.string() +
                                         "' --width 48 --height 30 --spp 1 --quiet",
                                     dir);
    ASSERT_EQ(r.exitCode, 0) << name << ": " << r.err;
    EXPECT_EQ(r.err, "") << name;  // no warnings: in particular no NaN samples
    const Image image = readImage(exr.string());
    EXPECT_EQ(image.width(), 48);
    EXPECT_EQ(image.height(), 30);
    for (const char* channel :
         {"R", "G", "B", "A", "Z", "N.X", "N.Y", "N.Z", "albedo.R", "albedo.G", "albedo.B", "id"}) {
      EXPECT_NE(image.findChannel(channel), nullptr) << name << " lacks " << channel;
    }
    for (const char* channel : {"R", "G", "B", "A"}) {
      EXPECT_TRUE(allFinite(image, channel)) << name << " channel " << channel;
    }
    EXPECT_EQ(stringAttribute(image, "crossray:pipeline"), "trace") << name;
    EXPECT_EQ(stringAttribute(image, "crossray:sceneSha256"),
              sha256File((fs::path(CROSSRAY_SOURCE_DIR) / "scenes" / (name + ".yaml")).string()))
        << name;
    EXPECT_EQ(stringAttribute(image, "crossray:resolution"), "48x30") << name;
    EXPECT_EQ(stringAttribute(image, "crossray:sceneFile"), "scenes/" + name + ".yaml");
    EXPECT_NE(image.findAttribute("crossray:gitCommit"), nullptr);
    EXPECT_NE(image.findAttribute("crossray:commandLine"), nullptr);
    EXPECT_NE(image.findAttribute("crossray:renderTime"), nullptr);
  }
  EXPECT_GE(scenes, 9);  // the showcase and at least eight more
}

bool sameChannels(const Image& a, const Image& b) {
  if (a.channels().size() != b.channels().size()) return false;
  for (std::size_t i = 0; i < a.channels().size(); ++i) {
    if (a.channels()[i].name != b.channels()[i].name ||
        a.channels()[i].values != b.channels()[i].values) {
      return false;
    }
  }
  return true;
}

TEST(Cli, ThreadCountAndTileSizeDoNotChangeTheImage) {
  const fs::path dir = outputDir("Determinism");
  const std::string common =
      "trace scenes/three_spheres.yaml --width 80 --height 60 --spp 4 --quiet";
  ASSERT_EQ(crossray(common + " --threads 1 -o '" + (dir / "one.exr").string() + "'", dir).exitCode,
            0);
  ASSERT_EQ(
      crossray(common + " --threads 2 --tile-size 5 -o '" + (dir / "two.exr").string() + "'", dir)
          .exitCode,
      0);
  EXPECT_TRUE(
      sameChannels(readImage((dir / "one.exr").string()), readImage((dir / "two.exr").string())));
}

TEST(Cli, CropIsTheSameRegionOfTheFullRenderInItsDataWindow) {
  const fs::path dir = outputDir("Crop");
  const std::string common =
      "trace scenes/three_spheres.yaml --width 80 --height 60 --spp 4 --quiet";
  ASSERT_EQ(crossray(common + " -o '" + (dir / "full.exr").string() + "'", dir).exitCode, 0);
  ASSERT_EQ(crossray(common + " --crop 10,20,50,45 -o '" + (dir / "crop.exr").string() + "'", dir)
                .exitCode,
            0);
  const Image full = readImage((dir / "full.exr").string());
  const Image crop = readImage((dir / "crop.exr").string());
  ASSERT_EQ(crop.width(), 40);
  ASSERT_EQ(crop.height(), 25);
  EXPECT_EQ(crop.originX(), 10);
  EXPECT_EQ(crop.originY(), 20);
  EXPECT_EQ(crop.fullWidth(), 80);
  for (int y = 0; y < 25; ++y) {
    for (int x = 0; x < 40; ++x) {
      ASSERT_EQ(crop.beauty(x, y), full.beauty(x + 10, y + 20)) << x << "," << y;
    }
  }
}

// Broken scene files: a file:line:column message, exit code 2, and no file written (an
// existing one is left exactly as it was).
TEST(Cli, BadScenesExitWithTwoAndLeaveTheOutputAlone) {
  const fs::path dir = outputDir("BadScenes");
  const struct {
    const char* name;
    const char* text;
    const char* location;  // expected "line:column" after the file name
  } cases[] = {
      {"syntax", "camera: {eye: [0, 0, 5]\n", ":2:1"},
      {"unknown_key", "camera:\n  eyes: [0, 0, 5]\n", ":2:3"},
      {"negative_radius", "objects:\n  - shape: sphere\n    radius: -1\n", ":3:13"},
      {"missing_material", "objects:\n  - shape: sphere\n    material: glas\n", ":3:15"},
      {"nan_transform",
       "objects:\n  - shape: sphere\n    transform:\n      - translate: [0, .nan, 0]\n", ":4:"},
      {"eye_is_look_at", "camera:\n  eye: [1, 2, 3]\n  look_at: [1, 2, 3]\n", ":2:"},
      {"missing_mesh", "objects:\n  - shape: mesh\n    file: nowhere.obj\n", ":3:11"},
  };
  for (const auto& c : cases) {
    const fs::path scene = dir / (std::string(c.name) + ".yaml");
    std::ofstream(scene) << c.text;
    const fs::path fresh = dir / (std::string(c.name) + ".exr");
    CommandResult r =
        crossray("trace '" + scene.string() + "' -o '" + fresh.string() + "' --quiet", dir);
    EXPECT_EQ(r.exitCode, 2) << c.name << ": " << r.err;
    EXPECT_NE(r.err.find(scene.string() + c.location), std::string::npos)
        << c.name << ": " << r.err;
    EXPECT_FALSE(fs::exists(fresh)) << c.name;

    const fs::path existing = dir / (std::string(c.name) + "-existing.exr");
    std::ofstream(existing) << "previous image";
    r = crossray("trace '" + scene.string() + "' -o '" + existing.string() + "' --quiet", dir);
    EXPECT_EQ(r.exitCode, 2) << c.name;
    EXPECT_EQ(slurp(existing), "previous image") << c.name;
  }
  // Nothing but the scenes, the outputs we created and the captured streams is left behind.
  for (const auto& entry : fs::directory_iterator(dir)) {
    const std::string file = entry.path().filename().string();
    EXPECT_TRUE(entry.path().extension() == ".yaml" ||
                file.find("-existing") != std::string::npos || file == "stdout.txt" ||
                file == "stderr.txt")
        << "left behind: " << file;
  }
}

TEST(Cli, BadOutputPathIsRefusedBeforeRendering) {
  const fs::path dir = outputDir("BadOutput");
  CommandResult r =
      crossray("trace scenes/showcase.yaml -o '" + (dir / "image.txt").string() + "'", dir);
  EXPECT_EQ(r.exitCode, 2);
  EXPECT_NE(r.err.find("image.txt"), std::string::npos);
  r = crossray(
      "trace scenes/showcase.yaml -o '" + (dir / "no" / "such" / "folder.exr").string() + "'", dir);
  EXPECT_EQ(r.exitCode, 2);
  EXPECT_EQ(r.err.find("render"), std::string::npos) << "rendered before refusing: " << r.err;
}

TEST(Cli, PngIsWrittenThroughTheDisplayTransform) {
  const fs::path dir = outputDir("Png");
  const fs::path png = dir / "small.png";
  const CommandResult r = crossray(
      "trace scenes/three_spheres.yaml --width 32 --height 24 --quiet -o '" + png.string() + "'",
      dir);
  ASSERT_EQ(r.exitCode, 0) << r.err;
  const Image image = readImage(png.string());
  EXPECT_EQ(image.width(), 32);
  EXPECT_EQ(stringAttribute(image, "oiio:ColorSpace"), "sRGB");
}

// A PNG carries the provenance of the EXR of the same render: every crossray:* attribute
// (numbers as text), and the same values where the two runs agree.
TEST(Cli, PngCarriesTheExrsProvenance) {
  const fs::path dir = outputDir("PngProvenance");
  const std::string args = "trace scenes/three_spheres.yaml --width 16 --height 12 --quiet -o '";
  ASSERT_EQ(crossray(args + (dir / "a.exr").string() + "'", dir).exitCode, 0);
  ASSERT_EQ(crossray(args + (dir / "a.png").string() + "'", dir).exitCode, 0);
  const Image exr = readImage((dir / "a.exr").string());
  const Image png = readImage((dir / "a.png").string());
  int fields = 0;
  for (const Attribute& a : exr.attributes) {
    if (a.name.rfind("crossray:", 0) != 0 || a.name == "crossray:colorSpace") continue;
    ++fields;
    const Attribute* p = png.findAttribute(a.name);
    ASSERT_NE(p, nullptr) << a.name;
    ASSERT_TRUE(std::holds_alternative<std::string>(p->value)) << a.name;
    if (a.name == "crossray:commandLine" || a.name == "crossray:renderTime") continue;
    if (const auto* i = std::get_if<int>(&a.value)) {
      EXPECT_EQ(std::get<std::string>(p->value), std::to_string(*i)) << a.name;
    } else if (const auto* s = std::get_if<std::string>(&a.value)) {
      EXPECT_EQ(std::get<std::string>(p->value), *s) << a.name;
    }
  }
  EXPECT_GE(fields, 15);
  EXPECT_EQ(stringAttribute(png, "crossray:samples"), "4");  // spp 4
}

// Renders that are almost certainly mistakes get one warning line each on stderr, with --quiet
// too (as every warning), naming the scene file; the render still succeeds (exit 0).
TEST(Cli, WarnsOfAnUnlitSceneAndABlackImage) {
  const fs::path dir = outputDir("Warnings");
  const std::string prefix = "crossray trace: warning: ";
  const auto render = [&](const std::string& name, const std::string& yaml) {
    const fs::path scene = dir / (name + ".yaml");
    std::ofstream(scene) << "camera:\n  eye: [0, 0, 5]\n  look_at: " << yaml
                         << "objects:\n  - shape: sphere\n    radius: 1\n    material: m\n";
    const CommandResult r = crossray(
        "trace '" + scene.string() + "' --quiet -o '" + (dir / (name + ".exr")).string() + "'",
        dir);
    EXPECT_EQ(r.exitCode, 0) << name << ": " << r.err;
    return std::make_pair(scene.string(), r.err);
  };
  const std::string film = "film:\n  width: 8\n  height: 6\n  spp: 1\n";
  const std::string light = "lights:\n  - type: point\n    position: [0, 0, 5]\n";
  const std::string grey = "materials:\n  m:\n    diffuse: 0.8\n";
  const std::string unlit =
      "nothing lights the scene (no light, no emissive object, no environment): only the "
      "ambient term and the background will show\n";
  const std::string black =
      "the rendered image is entirely black (R, G and B are 0 in every pixel)\n";

  // No light but an ambient term: the sphere shows (0.2 x 0.8), the image is not black.
  auto [scene, err] = render("ambient", "[0, 0, 0]\n" + film + "ambient: 0.2\n" + grey);
  EXPECT_EQ(err, prefix + scene + ": " + unlit);
  // Nothing at all: both.
  std::tie(scene, err) = render("dark", "[0, 0, 0]\n" + film + grey);
  EXPECT_EQ(err, prefix + scene + ": " + unlit + prefix + scene + ": " + black);
  // A light of colour 0 lights nothing.
  std::tie(scene, err) =
      render("zero_light", "[0, 0, 0]\n" + film + light + "    color: 0\n" + grey);
  EXPECT_EQ(err, prefix + scene + ": " + unlit + prefix + scene + ": " + black);
  // Lit, but looking away from the only object at a black background: black only.
  std::tie(scene, err) = render("away", "[0, 0, 10]\n" + film + light + grey);
  EXPECT_EQ(err, prefix + scene + ": " + black);
  // Lit, or lit by its own emission: no warning.
  std::tie(scene, err) = render("lit", "[0, 0, 0]\n" + film + light + grey);
  EXPECT_EQ(err, "");
  std::tie(scene, err) =
      render("emissive", "[0, 0, 0]\n" + film + "materials:\n  m:\n    emission: 0.5\n");
  EXPECT_EQ(err, "");
}

// --progress plain writes one line per percent done (here 50 tiles: 2 % each, 50 lines), in
// order, ending at 100 %; --quiet and --progress none write none; a bad style is a usage error.
TEST(Cli, PlainProgressIsOneLinePerPercent) {
  const fs::path dir = outputDir("Progress");
  const std::string base =
      "trace scenes/three_spheres.yaml --width 10 --height 5 --spp 1 "
      "--tile-size 1 -o '" +
      (dir / "p.exr").string() + "' --progress ";
  const CommandResult r = crossray(base + "plain", dir);
  ASSERT_EQ(r.exitCode, 0) << r.err;
  std::istringstream lines(r.err);
  std::string line;
  int count = 0;
  while (std::getline(lines, line) && line.rfind("crossray trace: ", 0) == 0 &&
         line.find(" tiles), ") != std::string::npos) {
    ++count;
    char expected[64];
    std::snprintf(expected, sizeof expected, "crossray trace: %3d%% (%d of 50 tiles), ", 2 * count,
                  count);
    EXPECT_EQ(line.rfind(expected, 0), 0u) << line;
    EXPECT_NE(line.find(" s elapsed, ETA "), std::string::npos) << line;
  }
  EXPECT_EQ(count, 50) << r.err;
  EXPECT_EQ(crossray(base + "plain --quiet", dir).err, "");
  const CommandResult none = crossray(base + "none", dir);
  EXPECT_EQ(none.err.find("tiles), "), std::string::npos) << none.err;
  const CommandResult bad = crossray(base + "dots", dir);
  EXPECT_EQ(bad.exitCode, 1);
  EXPECT_NE(bad.err.find("--progress must be bar, plain or none, got 'dots'"), std::string::npos)
      << bad.err;
}

}  // namespace
}  // namespace crossray
