// Scriptable renders from the command line: -D overrides of scene values, the glTF camera
// (--camera, --eye ...), and the warning for a glTF file that lights nothing.
#include <gtest/gtest.h>

#include <ImfHeader.h>
#include <ImfInputFile.h>
#include <ImfMatrixAttribute.h>

#include <string>
#include <vector>

#include "cli/cli_test_support.hpp"
#include "image/image.hpp"
#include "image/image_io.hpp"
#include "scene/gltf_test_support.hpp"

namespace crossray {
namespace {

namespace fs = std::filesystem;

using cli_test::CommandResult;

CommandResult crossray(const std::string& args, const fs::path& dir) {
  return cli_test::runCrossray(args, dir, dir);
}

bool contains(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

const char* kScene = R"(camera: {eye: [0, 0, 5]}
film: {width: 16, height: 12}
lights: [{type: directional, direction: [0, 0, -1]}]
objects: [{shape: sphere, name: ball}]
)";

TEST(OverridesCli, OverridesSetTheFilmAndAreRecorded) {
  const fs::path dir = cli_test::freshOutputDir("overrides-cli", "film");
  gltf_test::writeFile(dir / "scene.yaml", kScene);
  // Both spellings: -D key=value and -Dkey=value.
  const CommandResult r = crossray(
      "trace scene.yaml -o a.exr --quiet -D film.width=8 '-Dfilm.height=4' "
      "-D 'objects.ball.radius=0.5'",
      dir);
  ASSERT_EQ(r.exitCode, 0) << r.err;
  const Image image = readImage((dir / "a.exr").string());
  EXPECT_EQ(image.width(), 8);
  EXPECT_EQ(image.height(), 4);
  const Attribute* recorded = image.findAttribute("crossray:overrides");
  ASSERT_NE(recorded, nullptr);
  EXPECT_EQ(std::get<std::string>(recorded->value),
            "film.width=8\nfilm.height=4\nobjects.ball.radius=0.5");
}

TEST(OverridesCli, BadOverridesExit2NamingThem) {
  const fs::path dir = cli_test::freshOutputDir("overrides-cli", "bad");
  gltf_test::writeFile(dir / "scene.yaml", kScene);
  for (const char* command :
       {"trace scene.yaml -o out.exr --quiet", "raster scene.yaml -o out.exr",
        "export scene.yaml --to pov -o out.pov", "farm frame scene.yaml -o out.exr --tiles 2"}) {
    const CommandResult r = crossray(std::string(command) + " -D camera.horizontal_fov=abc", dir);
    EXPECT_EQ(r.exitCode, 2) << command << ": " << r.err;
    EXPECT_TRUE(contains(r.err,
                         "-D camera.horizontal_fov=abc (command line): 'horizontal_fov' "
                         "must be a number, got 'abc'"))
        << command << ": " << r.err;
  }
  EXPECT_FALSE(fs::exists(dir / "out.pov"));
  EXPECT_FALSE(fs::exists(dir / "out.exr"));
  CommandResult r = crossray("check scene.yaml -D film.widht=3", dir);
  EXPECT_EQ(r.exitCode, 4) << r.err;  // check's code for a scene it cannot load
  EXPECT_TRUE(contains(r.err,
                       "-D film.widht=3 (command line): unknown key 'widht' in film; did "
                       "you mean 'width'?"))
      << r.err;
  r = crossray("trace scene.yaml -o out.exr -D objects.3.radius=1", dir);
  EXPECT_EQ(r.exitCode, 2);
  EXPECT_TRUE(contains(r.err, "'objects' has 1 item, so there is no item 3 (indices 0 to 0)"))
      << r.err;
}

// Two cameras placed by nodes 1 and 2 (node 2 the lower-index camera 0, so auto takes node 1's
// camera 1), each looking down -z from its translation, and no lights.
fs::path twoCameras(const fs::path& dir) {
  gltf_test::Buffer b;
  b.add(std::vector<float>{-1, -1, 0, 1, -1, 0, 0, 1, 0});
  const fs::path path = dir / "cameras.gltf";
  gltf_test::writeFile(path, R"({"asset": {"version": "2.0"}, "buffers": [)" + b.embedded() + R"(],
    "bufferViews": [{"buffer": 0, "byteLength": 36}],
    "accessors": [{"bufferView": 0, "componentType": 5126, "type": "VEC3", "count": 3, "min": [-1, -1, 0], "max": [1, 1, 0]}],
    "meshes": [{"primitives": [{"attributes": {"POSITION": 0}}]}],
    "cameras": [{"name": "front", "type": "perspective", "perspective": {"yfov": 0.8, "znear": 0.1, "zfar": 100}},
                {"name": "side", "type": "perspective", "perspective": {"yfov": 0.8, "znear": 0.1, "zfar": 100}}],
    "nodes": [{"mesh": 0}, {"name": "side node", "camera": 1, "translation": [-2, 0, 6]},
              {"camera": 0, "translation": [1, 0.5, 5]}],
    "scenes": [{"nodes": [0, 1, 2]}], "scene": 0})");
  return path;
}

// The eye of the image's camera: with no rotation, worldToCamera (row vectors, camera z
// negated) is the identity with the translation row (-x, -y, +z).
Imath::V3f eyeOf(const fs::path& exr) {
  Imf::InputFile file(exr.string().c_str());
  const auto* a = file.header().findTypedAttribute<Imf::M44fAttribute>("worldToCamera");
  if (!a) return {};
  const Imath::M44f& m = a->value();
  return {-m[3][0], -m[3][1], m[3][2]};
}

TEST(OverridesCli, GltfCameraByNameIndexAndAuto) {
  const fs::path dir = cli_test::freshOutputDir("overrides-cli", "camera");
  twoCameras(dir);
  const std::string size = " --width 8 --height 6 --quiet";
  struct Case {
    const char* option;
    Imath::V3f eye;
  };
  for (const Case& c :
       {Case{"", {-2, 0, 6}}, Case{" --camera auto", {-2, 0, 6}}, Case{" --camera 0", {1, 0.5f, 5}},
        Case{" --camera front", {1, 0.5f, 5}}, Case{" --camera side", {-2, 0, 6}},
        Case{" --camera 'side node'", {-2, 0, 6}}}) {
    const CommandResult r =
        crossray(std::string("trace cameras.gltf -o a.exr") + c.option + size, dir);
    ASSERT_EQ(r.exitCode, 0) << c.option << ": " << r.err;
    // The floats of an exact translation: equal.
    EXPECT_EQ(eyeOf(dir / "a.exr"), c.eye) << c.option;
  }
  CommandResult r = crossray("trace cameras.gltf -o b.exr --camera frnt" + size, dir);
  EXPECT_EQ(r.exitCode, 2);
  EXPECT_TRUE(contains(r.err,
                       "cameras.gltf: there is no camera or camera node named 'frnt'; did "
                       "you mean 'front'?; the file's cameras are 0 'front', 1 'side'"))
      << r.err;
  r = crossray("trace cameras.gltf -o b.exr --camera 2" + size, dir);
  EXPECT_EQ(r.exitCode, 2);
  EXPECT_TRUE(
      contains(r.err, "camera 2 does not exist; the file's cameras are 0 'front', 1 'side'"))
      << r.err;
  EXPECT_FALSE(fs::exists(dir / "b.exr"));
}

TEST(OverridesCli, GltfExplicitViewKeepsTheFilm) {
  const fs::path dir = cli_test::freshOutputDir("overrides-cli", "view");
  twoCameras(dir);
  // The file's aspect ratio is absent, so the film is the default 640 x 480; --width 8 keeps
  // that aspect: 8 x 6.
  CommandResult r = crossray(
      "trace cameras.gltf -o a.exr --width 8 --quiet --eye 3,0,4 --look-at 3,0,0 --fov 30", dir);
  ASSERT_EQ(r.exitCode, 0) << r.err;
  EXPECT_EQ(eyeOf(dir / "a.exr"), Imath::V3f(3, 0, 4));
  const Image image = readImage((dir / "a.exr").string());
  EXPECT_EQ(image.width(), 8);
  EXPECT_EQ(image.height(), 6);
  const Attribute* fov = image.findAttribute("crossray:verticalFov");
  ASSERT_NE(fov, nullptr);
  EXPECT_NEAR(std::get<float>(fov->value), 30.0f, 1e-4f);  // degrees through radians and back
  r = crossray("trace cameras.gltf -o b.exr --eye 3,0,4", dir);
  EXPECT_EQ(r.exitCode, 1);
  EXPECT_TRUE(contains(r.err, "trace: --eye and --look-at go together")) << r.err;
  r = crossray("trace cameras.gltf -o b.exr --eye 3,0 --look-at 0,0,0", dir);
  EXPECT_EQ(r.exitCode, 1);
  EXPECT_TRUE(contains(r.err, "trace: --eye must be three numbers X,Y,Z, got '3,0'")) << r.err;
  gltf_test::writeFile(dir / "scene.yaml", kScene);
  r = crossray("trace scene.yaml -o b.exr --camera 0", dir);
  EXPECT_EQ(r.exitCode, 1);
  EXPECT_TRUE(contains(r.err, "trace: --camera applies only to .gltf and .glb files")) << r.err;
  r = crossray("trace cameras.gltf -o b.exr -D film.width=3", dir);
  EXPECT_EQ(r.exitCode, 2);
  EXPECT_TRUE(contains(r.err,
                       "cameras.gltf is a glTF file; overrides change the keys of YAML "
                       "scene files"))
      << r.err;
}

TEST(OverridesCli, GltfWithoutLightsWarnsOnceWithWhatIsAdded) {
  const fs::path dir = cli_test::freshOutputDir("overrides-cli", "unlit");
  twoCameras(dir);
  const CommandResult r = crossray("trace cameras.gltf -o a.exr --width 8 --quiet", dir);
  ASSERT_EQ(r.exitCode, 0) << r.err;
  const std::string warning =
      "crossray trace: warning: cameras.gltf: the file has no lights and no environment; "
      "crossray lights it with one directional light travelling along (0.408, -0.408, -0.816) "
      "and ambient 0.1\n";
  EXPECT_TRUE(contains(r.err, warning)) << r.err;
  EXPECT_EQ(r.err.find("no lights"), r.err.rfind("no lights")) << r.err;  // once
}

}  // namespace
}  // namespace crossray
