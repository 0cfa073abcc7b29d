// The raster session: set up once, any number of identical frames, rasterScene's frame.
#include <gtest/gtest.h>

#include <string>

#include "raster/raster_render.hpp"
#include "raster/raster_session.hpp"
#include "raster/raster_shaders.hpp"
#include "scene/scene_loader.hpp"
#include "scene/scene_textures.hpp"
#include "texture/texture_library.hpp"

namespace crossray {
namespace {

// A sphere over a floor, shadowed by a directional and a point light.
const std::string kScene = R"(
camera:
  eye: [0, 2, 5]
  look_at: [0, 0, 0]
  horizontal_fov: 40
film:
  width: 48
  height: 32
render:
  shadows: true
lights:
  - type: directional
    direction: [-0.3, -1, -0.2]
    color: 0.6
  - type: point
    position: [2, 3, 1]
    color: 0.8
materials:
  matte:
    diffuse: [0.6, 0.5, 0.4]
objects:
  - shape: sphere
    material: matte
    tessellation: 16
  - shape: box
    material: matte
    transform:
      - scale: [3, 0.1, 3]
      - translate: [0, -1.1, 0]
)";

void expectSameFrame(const Frame& a, const Frame& b) {
  ASSERT_EQ(a.width(), b.width());
  ASSERT_EQ(a.height(), b.height());
  EXPECT_TRUE(a.rgba == b.rgba);
  EXPECT_TRUE(a.depth == b.depth);
  EXPECT_TRUE(a.normal == b.normal);
  EXPECT_TRUE(a.albedo == b.albedo);
  EXPECT_TRUE(a.objectId == b.objectId);
}

TEST(RasterSession, FramesRepeatAndMatchRasterScene) {
  const SceneDesc scene = loadSceneFromString(kScene, "session.yaml");
  TextureLibrary library(false);
  const SceneTextures textures(scene, library);
  const RasterOptions options;
  RasterSession session(scene, textures, options, raster_shaders::kMainFragment);
  // One depth pass for the directional light, six cube faces for the point light.
  EXPECT_EQ(session.shadowPasses(), 7u);
  session.drawShadowMaps();
  EXPECT_EQ(session.drawMain(), 1);
  const Frame first = session.readBack();
  session.drawShadowMaps();
  session.drawMain();
  session.finish();
  const Frame second = session.readBack();
  expectSameFrame(first, second);
  const RasterResult single = rasterScene(scene, textures, options);
  expectSameFrame(first, single.frame);
  EXPECT_EQ(session.triangles(), single.triangles);
  // Both objects are drawn.
  bool sphere = false, floor = false;
  for (std::uint32_t id : first.objectId) {
    sphere = sphere || id == 1;
    floor = floor || id == 2;
  }
  EXPECT_TRUE(sphere);
  EXPECT_TRUE(floor);
}

TEST(RasterSession, NoShadowPassesWithShadowsOff) {
  SceneDesc scene = loadSceneFromString(kScene, "session.yaml");
  scene.settings.shadows = false;
  TextureLibrary library(false);
  const SceneTextures textures(scene, library);
  RasterSession session(scene, textures, RasterOptions{}, raster_shaders::kMainFragment);
  EXPECT_EQ(session.shadowPasses(), 0u);
}

}  // namespace
}  // namespace crossray
