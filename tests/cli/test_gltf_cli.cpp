// glTF files on the command line: the loader's warnings on stderr, --gltf-scene, --gltf-brdf.
#include <gtest/gtest.h>

#include "cli/cli_test_support.hpp"

#include <string>
#include <vector>

#include "image/image.hpp"
#include "image/image_io.hpp"
#include "scene/gltf_test_support.hpp"

namespace crossray {
namespace {

namespace fs = std::filesystem;

using cli_test::CommandResult;

// Two scenes of one triangle; in scene 1 the triangle's node has scale 0 (hidden), which the
// loader reports.
fs::path twoScenes(const fs::path& dir) {
  gltf_test::Buffer b;
  b.add(std::vector<float>{0, 0, 0, 1, 0, 0, 0, 1, 0});
  const fs::path path = dir / "two-scenes.gltf";
  gltf_test::writeFile(path, R"({"asset": {"version": "2.0"}, "buffers": [)" + b.embedded() + R"(],
    "bufferViews": [{"buffer": 0, "byteLength": 36}],
    "accessors": [{"bufferView": 0, "componentType": 5126, "type": "VEC3", "count": 3, "min": [0, 0, 0], "max": [1, 1, 0]}],
    "meshes": [{"primitives": [{"attributes": {"POSITION": 0}}]}],
    "nodes": [{"mesh": 0}, {"mesh": 0, "scale": [0, 0, 0]}],
    "scenes": [{"nodes": [0]}, {"nodes": [1]}], "scene": 0})");
  return path;
}

CommandResult crossray(const std::string& args, const fs::path& dir) {
  return cli_test::runCrossray(args, dir, dir);
}

TEST(GltfCli, PrintsLoaderWarningsAndChoosesScenes) {
  const fs::path dir = cli_test::freshOutputDir("gltf-cli", "scenes");
  const std::string model = twoScenes(dir).string();
  const std::string size = " --width 8 --height 6 --quiet";
  CommandResult r = crossray("trace " + model + " -o first.exr" + size, dir);
  EXPECT_EQ(r.exitCode, 0) << r.err;
  // The only warning: the file has no lights, and what crossray adds instead (docs/gltf.md).
  EXPECT_EQ(r.err, "crossray trace: warning: " + model +
                       ": the file has no lights and no environment; crossray lights it with one "
                       "directional light travelling along (0.408, -0.408, -0.816) and ambient "
                       "0.1\n");
  EXPECT_TRUE(fs::exists(dir / "first.exr"));
  for (const char* command : {"trace", "raster"}) {
    r = crossray(std::string(command) + " " + model + " -o second.exr --gltf-scene 1" + size, dir);
    EXPECT_EQ(r.exitCode, 0) << r.err;
    EXPECT_NE(r.err.find(std::string("crossray ") + command + ": warning: " + model +
                         ": node 1: its mesh is skipped: transform is singular"),
              std::string::npos)
        << r.err;
  }
  r = crossray("trace " + model + " -o third.exr --gltf-scene 7" + size, dir);
  EXPECT_EQ(r.exitCode, 2);
  EXPECT_NE(r.err.find("scene 7 does not exist (the file has 2 scene(s))"), std::string::npos)
      << r.err;
  gltf_test::writeFile(dir / "scene.yaml", "objects: []\n");
  r = crossray("trace scene.yaml -o fourth.exr --gltf-scene 0" + size, dir);
  EXPECT_EQ(r.exitCode, 1);
  EXPECT_NE(r.err.find("--gltf-scene applies only to .gltf and .glb files"), std::string::npos)
      << r.err;
  EXPECT_FALSE(fs::exists(dir / "third.exr"));
}

// The beauty's red channel of an EXR file.
std::vector<float> red(const fs::path& path) {
  const Image image = readImage(path.string());
  for (const ImageChannel& c : image.channels()) {
    if (c.name == "R") return c.values;
  }
  return {};
}

// --gltf-brdf: the glTF BRDF by default, the book's mapping on request, in both pipelines.
TEST(GltfCli, GltfBrdfChoosesTheBrdfOfTheFilesMaterials) {
  const fs::path dir = cli_test::freshOutputDir("gltf-cli", "brdf");
  const std::string model = std::string(CROSSRAY_SOURCE_DIR) + "/scenes/models/normal_tiles.gltf";
  const std::string size = " --width 16 --height 12 --spp 1 --quiet";
  for (const std::string command : {"trace", "raster"}) {
    for (const std::string brdf : {"", "gltf", "book"}) {
      const std::string option = brdf.empty() ? "" : " --gltf-brdf " + brdf;
      const CommandResult r =
          crossray(command + " " + model + " -o " + command + "-" +
                       (brdf.empty() ? "default" : brdf) + ".exr" + option + size,
                   dir);
      EXPECT_EQ(r.exitCode, 0) << r.err;
    }
    const std::vector<float> byDefault = red(dir / (command + "-default.exr"));
    ASSERT_EQ(byDefault.size(), 16u * 12u);
    EXPECT_EQ(byDefault, red(dir / (command + "-gltf.exr"))) << command;
    EXPECT_NE(byDefault, red(dir / (command + "-book.exr"))) << command;
  }
  CommandResult r = crossray("trace " + model + " -o bad.exr --gltf-brdf viewer" + size, dir);
  EXPECT_EQ(r.exitCode, 1);
  EXPECT_NE(r.err.find("--gltf-brdf must be gltf or book, got 'viewer'"), std::string::npos)
      << r.err;
  gltf_test::writeFile(dir / "scene.yaml", "objects: []\n");
  r = crossray("trace scene.yaml -o yaml.exr --gltf-brdf book" + size, dir);
  EXPECT_EQ(r.exitCode, 1);
  EXPECT_NE(r.err.find("--gltf-brdf applies only to .gltf and .glb files"), std::string::npos)
      << r.err;
  EXPECT_NE(r.err.find("metallic_roughness_brdf"), std::string::npos) << r.err;
  for (const char* command : {"trace", "raster", "check", "export"}) {
    r = crossray(std::string(command) + " --help", dir);
    EXPECT_NE(r.out.find("--gltf-brdf gltf|book"), std::string::npos) << command << r.out;
  }
}

}  // namespace
}  // namespace crossray
