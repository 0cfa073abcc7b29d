#pragma once
// The scene the mesh benchmarks share (bench_render, bench_raster): a unit sphere seen from
// z = 3.2 through a 50-degree lens, lit by one directional light with shadows on, one default
// material, depth 0. The caller adds the sphere as the object it measures (a tessellated mesh,
// or the analytic shape the raster path tessellates).
#include "math/types.hpp"
#include "scene/scene.hpp"

namespace crossray::bench {

// Tessellation level of the million-triangle sphere: 16 * 250^2 = 1e6 triangles.
inline constexpr int kSphereLevel = 250;

inline SceneDesc sunlitSphereScene(int width, int height) {
  SceneDesc scene;
  scene.camera.eye = Vec3(0.0, 0.0, 3.2);
  scene.camera.horizontalFov = 50.0 * kPi / 180.0;
  scene.film.width = width;
  scene.film.height = height;
  scene.settings.maxDepth = 0;
  scene.settings.shadows = true;
  LightDesc sun;
  sun.type = LightType::Directional;
  sun.direction = unitLightDirection(Vec3(-0.4, -0.6, -0.7));
  scene.lights.push_back(sun);
  scene.materials.push_back(MaterialDesc{});
  return scene;
}

}  // namespace crossray::bench
