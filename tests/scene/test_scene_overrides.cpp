// -D key.path=value overrides of scene values (docs/scene-format.md, "Overrides"): the parser,
// their application to the scene file's tree, and errors that name the override.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "math/errors.hpp"
#include "scene/scene_loader.hpp"

namespace crossray {
namespace {

const char* kScene = R"(camera: {eye: [0, 1, 5], horizontal_fov: 50}
film: {width: 64, height: 48}
materials:
  red: {diffuse: [0.8, 0.1, 0.1]}
objects:
  - {shape: sphere, name: ball, material: red}
  - {shape: sphere, radius: 2}
)";

SceneDesc load(const std::vector<std::string>& defines, const std::string& text = kScene) {
  std::vector<SceneOverride> overrides;
  for (const std::string& d : defines) overrides.push_back(parseSceneOverride(d));
  return loadSceneFromString(text, "scene.yaml", overrides);
}

std::string errorOf(const std::vector<std::string>& defines, const std::string& text = kScene) {
  try {
    load(defines, text);
  } catch (const InputError& e) { return e.what(); }
  return "<no error>";
}

TEST(SceneOverrides, ParsesPathsAndValues) {
  const SceneOverride o = parseSceneOverride("objects[1].radius=0.5");
  EXPECT_EQ(o.text, "objects[1].radius=0.5");
  EXPECT_EQ(o.path, (std::vector<std::string>{"objects", "1", "radius"}));
  EXPECT_EQ(o.value, "0.5");
  EXPECT_EQ(parseSceneOverride("objects.1.radius=0.5").path, o.path);
  // Only the first '=' separates: the value may hold more.
  EXPECT_EQ(parseSceneOverride("a.b=x=y").value, "x=y");
  EXPECT_EQ(parseSceneOverride("render.background=").value, "");
}

TEST(SceneOverrides, MalformedOverridesNameThemselves) {
  const auto message = [](const std::string& text) {
    try {
      parseSceneOverride(text);
    } catch (const InputError& e) { return std::string(e.what()); }
    return std::string("<no error>");
  };
  EXPECT_EQ(message("film.width"),
            "-D film.width (command line): an override is key.path=value, a value of the scene "
            "file (film.width=320)");
  EXPECT_EQ(message("=3"), "-D =3 (command line): the path before '=' is empty");
  EXPECT_EQ(message("film..width=3"),
            "-D film..width=3 (command line): the path 'film..width' has an empty step");
  EXPECT_EQ(message("objects[x]=3"),
            "-D objects[x]=3 (command line): '[x]' in the path 'objects[x]' must be a list index "
            "(0, 1, ...)");
  EXPECT_EQ(message("objects[1=3"),
            "-D objects[1=3 (command line): the path 'objects[1' has a '[' without ']'");
}

TEST(SceneOverrides, ReplaceValuesByKeyIndexAndName) {
  const SceneDesc s =
      load({"film.width=320", "camera.eye=[1, 2, 3]", "objects.1.radius=0.25",
            "materials.red.diffuse=0.5", "objects.ball.transform=[translate: [0, 4, 0]]"});
  EXPECT_EQ(s.film.width, 320);
  EXPECT_EQ(s.film.height, 48);
  EXPECT_EQ(s.camera.eye, Vec3(1.0, 2.0, 3.0));
  EXPECT_EQ(s.camera.horizontalFov, 50.0 * kPi / 180.0);  // untouched keys stay
  ASSERT_EQ(s.objects.size(), 2u);
  EXPECT_EQ(s.materials[s.objects[0].material].diffuse, Color(0.5));
  // The ball (radius 1) moved up by 4: its centre is the transform's translation.
  EXPECT_EQ(s.objects[0].objectToWorld.point(Vec3(0.0)), Vec3(0.0, 4.0, 0.0));
  // Sphere 1's radius: its bounds are [-0.25, 0.25] in object space.
  EXPECT_EQ(s.objects[1].shape->bounds().upper.x, 0.25);
}

TEST(SceneOverrides, AddMissingKeysAndTheLastOneWins) {
  const SceneDesc s = load({"render.shadows=false", "film.spp=4", "film.spp=9"});
  EXPECT_FALSE(s.settings.shadows);
  EXPECT_EQ(s.film.samplesPerPixel, 9);
  // A scene with nothing at all takes overrides too.
  EXPECT_EQ(load({"film.width=10"}, "").film.width, 10);
}

TEST(SceneOverrides, ErrorsNameTheOverride) {
  EXPECT_EQ(errorOf({"camera.horizontal_fov=abc"}),
            "-D camera.horizontal_fov=abc (command line): 'horizontal_fov' must be a number, got "
            "'abc'");
  EXPECT_EQ(errorOf({"film.widht=3"}),
            "-D film.widht=3 (command line): unknown key 'widht' in film; did you mean 'width'?");
  EXPECT_EQ(errorOf({"objects.5.radius=2"}),
            "-D objects.5.radius=2 (command line): 'objects' has 2 items, so there is no item 5 "
            "(indices 0 to 1)");
  EXPECT_EQ(errorOf({"objects.bal.radius=2"}),
            "-D objects.bal.radius=2 (command line): no item of 'objects' is named 'bal'; did "
            "you mean 'ball'?");
  EXPECT_EQ(errorOf({"film.width.x=2"}),
            "-D film.width.x=2 (command line): 'film.width' is '64', which has no key or item "
            "'x'");
  EXPECT_EQ(errorOf({"camera.eye=[1, 2"})
                .rfind("-D camera.eye=[1, 2 (command line): YAML syntax error in the value: ", 0),
            0u);
  // An error in the file itself still names the file's line and column.
  EXPECT_EQ(errorOf({"film.width=3"}, "film: {height: -1}\n"),
            "scene.yaml:1:16: 'height' must be an integer in [1, 32768], got -1");
}

TEST(SceneOverrides, GltfFilesTakeNone) {
  try {
    loadScene("model.glb", {parseSceneOverride("film.width=3")});
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()),
              "-D film.width=3 (command line): model.glb is a glTF file; overrides change the "
              "keys of YAML scene files (place the model in one, objects: [{gltf: model.glb}])");
  }
}

}  // namespace
}  // namespace crossray
