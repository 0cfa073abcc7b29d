// loadGltf and loadGltfScene: a glTF asset as scene parts, or as a whole scene with the
// defaults docs/gltf.md gives for what the file leaves out.
#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <filesystem>

#include "math/errors.hpp"
#include "scene/camera.hpp"
#include "scene/gltf_convert.hpp"
#include "scene/gltf_loader.hpp"
#include "scene/scene_loader.hpp"

namespace crossray {

namespace {

constexpr double kDefaultVerticalFov = 45.0 * kPi / 180.0;
constexpr double kDefaultAmbient = 0.1;
const Vec3 kDefaultViewFrom(0.0, 0.5, 1.0);  // from the centre toward the default eye
constexpr double kViewNearPerRadius = 1e-4;  // a given view's nearest near plane

// A camera in front of the bounding sphere (centre c, radius r) and above it, looking at its
// centre along -kDefaultViewFrom (26.6 degrees down from -z: a model lying flat in the
// xz-plane, common in glTF's y-up world, is not seen edge-on), at the distance
// d = r / sin(beta / 2) where the sphere just fills the vertical field of view beta; near and
// far leave room on both sides of the sphere [d - r, d + r].
CameraDesc framingCamera(const Bounds3& bounds) {
  const Vec3 centre = bounds.empty() ? Vec3(0.0) : 0.5 * (bounds.lower + bounds.upper);
  double radius = bounds.empty() ? 0.0 : 0.5 * glm::length(bounds.upper - bounds.lower);
  if (!(radius > 0.0) || !std::isfinite(radius)) radius = 1.0;  // nothing, or a single point
  const double distance = radius / std::sin(0.5 * kDefaultVerticalFov);
  CameraDesc c;
  c.projection = Projection::Perspective;
  c.eye = centre + distance * glm::normalize(kDefaultViewFrom);
  c.lookAt = centre;
  c.up = Vec3(0.0, 1.0, 0.0);
  c.verticalFov = kDefaultVerticalFov;
  c.nearPlane = 0.5 * (distance - radius);
  c.farPlane = 2.0 * (distance + radius);
  return c;
}

// Light travelling along the default camera's view direction -z, tilted towards +x and -y:
// it comes from above left of the viewer.
LightDesc defaultLight(const std::string& path) {
  LightDesc l;
  l.type = LightType::Directional;
  l.name = "default light";
  l.color = Color(1.0);
  l.direction = unitLightDirection(Vec3(0.5, -0.5, -1.0));
  l.where = SourceLocation{path, 0, 0};
  return l;
}

// The view asked for instead of the file's cameras, with near and far around the bounding
// sphere as the default camera's; inside the sphere, near is a small part of its radius.
CameraDesc viewCamera(const GltfView& view, const Bounds3& bounds) {
  const Vec3 centre = bounds.empty() ? Vec3(0.0) : 0.5 * (bounds.lower + bounds.upper);
  double radius = bounds.empty() ? 0.0 : 0.5 * glm::length(bounds.upper - bounds.lower);
  if (!(radius > 0.0) || !std::isfinite(radius)) radius = 1.0;
  const double distance = glm::length(view.eye - centre);
  CameraDesc c;
  c.projection = Projection::Perspective;
  c.eye = view.eye;
  c.lookAt = view.lookAt;
  c.up = view.up;
  c.verticalFov = view.verticalFov;
  c.nearPlane = std::max(0.5 * (distance - radius), kViewNearPerRadius * radius);
  c.farPlane = 2.0 * (distance + radius);
  return c;
}

}  // namespace

bool isGltfPath(const std::string& path) {
  std::string ext = std::filesystem::path(path).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return char(std::tolower(c)); });
  return ext == ".gltf" || ext == ".glb";
}

GltfAsset loadGltf(const std::string& path, const GltfOptions& options) {
  return gltf_detail::loadAndConvert(path, options).asset;
}

SceneDesc loadGltfScene(const std::string& path, const GltfOptions& options) {
  gltf_detail::ConvertedGltf loaded = gltf_detail::loadAndConvert(path, options);
  GltfAsset& a = loaded.asset;
  SceneDesc scene;
  scene.sourceFile = path;
  scene.materials = std::move(a.materials);
  scene.objects = std::move(a.objects);
  scene.lights = std::move(a.lights);
  scene.warnings = std::move(a.warnings);
  scene.inputFiles = std::move(a.inputFiles);
  if (scene.lights.empty()) {
    scene.lights.push_back(defaultLight(path));
    scene.ambient = Color(kDefaultAmbient);
    const Vec3 d = scene.lights.back().direction;
    char text[160];
    std::snprintf(text, sizeof text,
                  "one directional light travelling along (%.3g, %.3g, %.3g) and ambient %.3g", d.x,
                  d.y, d.z, kDefaultAmbient);
    scene.defaultLighting = text;
  }
  int height = scene.film.height;
  if (a.camera) {
    scene.camera = *a.camera;
    if (loaded.filmAspect) {
      const double h = std::round(double(scene.film.width) / *loaded.filmAspect);
      height = int(std::clamp(h, 1.0, double(kMaxImageSide)));
    }
  } else {
    scene.camera = framingCamera(loaded.bounds);
  }
  if (options.view) scene.camera = viewCamera(*options.view, loaded.bounds);
  resizeFilm(scene, scene.film.width, height);  // the horizontal field of view for this film
  try {
    Camera(scene.camera, scene.film.width, scene.film.height);
  } catch (const InputError& e) { throw InputError(path + ": " + e.what()); }
  return scene;
}

}  // namespace crossray
