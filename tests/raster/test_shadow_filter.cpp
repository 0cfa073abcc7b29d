// The raster path's shadow filter in closed form (raster/shadow_filter.hpp): across a straight
// occluder edge along a texel axis, percentage-closer filtering over a 3 x 3 grid of bilinear
// comparisons makes the visibility a linear ramp 3 texels wide centred on a texel boundary.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>

#include "raster/raster_render.hpp"
#include "raster/shadow_filter.hpp"
#include "scene/camera.hpp"
#include "scene/scene_loader.hpp"

namespace crossray {
namespace {

// A white floor (z = 0 plane of the rectangle turned to y = 0, x and z in [-2, 2]) under a
// light straight down, and 1 above it a black half-plane over z < 0.3: the floor's shadow
// edge runs along x at z = 0.3. The camera looks at it from below the occluder.
SceneDesc edgeScene() {
  return loadSceneFromString(R"(
camera:
  eye: [0, 0.5, 2.5]
  look_at: [0, 0, 0]
  up: [0, 1, 0]
  horizontal_fov: 60
film:
  width: 160
  height: 120
ambient: 0
lights:
  - type: directional
    direction: [0, -1, 0]
materials:
  white:
    diffuse: 1
    specular: 0
  black:
    diffuse: 0
    specular: 0
objects:
  - shape: rectangle
    width: 4
    height: 4
    material: white
    transform:
      - rotate: {axis: [1, 0, 0], angle: -90}
  - shape: rectangle
    width: 4
    height: 2.3
    material: black
    transform:
      - rotate: {axis: [1, 0, 0], angle: -90}
      - translate: [0, 1, -0.85]
)",
                             "shadow_edge.yaml");
}

TEST(ShadowFilter, VisibilityAcrossAPlaneShadowEdgeIsTheKernelsLinearRamp) {
  static_assert(kShadowPcfKernel == 3);
  const SceneDesc scene = edgeScene();
  RasterOptions options;
  options.shadowMapSize = 32;  // a texel spans several pixels
  const RasterResult on = rasterScene(scene, options);
  SceneDesc unshadowed = scene;
  unshadowed.settings.shadows = false;
  const RasterResult off = rasterScene(unshadowed, options);
  // The map's box: centred on the bounds' centre (0, 0.5, 0), half-side r = half the bounds'
  // diagonal |(4, 1, 4)| / 2; its s axis is world +z (glm::lookAt down -y with up +x), so a
  // floor point's map coordinate in texels is u = (z + r) / texel.
  const double r = 0.5 * std::sqrt(33.0);
  ASSERT_EQ(on.shadowTexelWidth.size(), 1u);
  const double texel = on.shadowTexelWidth[0];
  EXPECT_NEAR(texel, 2.0 * r / 32.0, 1e-12);
  // The occluder covers the map texels whose centres lie at z < 0.3 (GL's rasterization
  // rule); b is the first texel left lit. One bilinear comparison at u rises from 0 to 1
  // between texel centres b - 1/2 and b + 1/2; the mean of the three taps one texel apart is
  // clamp((u - b + 3/2) / 3, 0, 1).
  const double edge = (0.3 + r) / texel;
  const double b = std::ceil(edge - 0.5);
  const Camera camera(scene.camera, scene.film.width, scene.film.height);
  int ramp = 0, shadowed = 0, lit = 0;
  for (int y = 0; y < on.frame.height(); ++y) {
    for (int x = 0; x < on.frame.width(); ++x) {
      const std::size_t i = on.frame.index(x, y);
      if (on.frame.objectId[i] != 1u) continue;
      const Ray ray = camera.generateRay(x + 0.5, y + 0.5);
      const Vec3 p = ray.origin - (ray.origin.y / ray.direction.y) * ray.direction;
      // Away from the occluder's sides and its far edge (z = -2, the floor's too).
      if (std::abs(p.x) > 1.5 || std::abs(p.z - 0.3) > 1.0) continue;
      const double u = (p.z + r) / texel;
      const double expected = std::clamp((u - b + 1.5) / 3.0, 0.0, 1.0);
      ASSERT_GT(off.frame.rgba[i].r, 0.1f) << x << ", " << y;
      const double visibility = double(on.frame.rgba[i].r) / double(off.frame.rgba[i].r);
      EXPECT_NEAR(visibility, expected, 1e-6) << x << ", " << y << ": u " << u;
      if (expected == 0.0)
        ++shadowed;
      else if (expected == 1.0)
        ++lit;
      else
        ++ramp;
    }
  }
  EXPECT_GT(ramp, 500);
  EXPECT_GT(shadowed, 500);
  EXPECT_GT(lit, 500);
}

}  // namespace
}  // namespace crossray
