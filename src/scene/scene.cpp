#include "scene/scene.hpp"

#include <algorithm>
#include <cmath>

namespace crossray {

void resizeFilm(SceneDesc& scene, int width, int height) {
  scene.film.width = width;
  scene.film.height = height;
  if (scene.camera.verticalFov) {
    // tan(beta / 2) = a tan(alpha / 2) with a = height / width (5.27-5.28).
    const double a = double(height) / double(width);
    scene.camera.horizontalFov = 2.0 * std::atan(std::tan(0.5 * *scene.camera.verticalFov) / a);
  }
}

std::vector<std::string> sceneInputFiles(const SceneDesc& scene) {
  std::vector<std::string> files = scene.inputFiles;
  const auto add = [&files](const std::optional<TextureBinding>& map) {
    if (map && !map->source.bytes && !map->source.path.empty()) files.push_back(map->source.path);
  };
  for (const MaterialDesc& m : scene.materials) {
    for (const auto* map : m.mapSlots()) add(*map);
  }
  if (scene.environment) {
    for (const TextureSource& face : scene.environment->cubeFaces) {
      if (!face.bytes && !face.path.empty()) files.push_back(face.path);
    }
    const auto& equirect = scene.environment->equirect;
    if (equirect && !equirect->bytes && !equirect->path.empty()) files.push_back(equirect->path);
  }
  std::sort(files.begin(), files.end());
  files.erase(std::unique(files.begin(), files.end()), files.end());
  return files;
}

std::string SourceLocation::str() const {
  if (line <= 0) return file;
  return file + ":" + std::to_string(line) + ":" + std::to_string(column);
}

}  // namespace crossray
