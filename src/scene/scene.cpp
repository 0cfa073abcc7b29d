#include "scene/scene.hpp"

#include <cmath>

namespace crossray {

void resizeFilm(SceneDesc& scene, int width, int height) {
  scene.film.width = width;
  scene.film.height = height;
  if (scene.camera.verticalFov) {
    // tan(beta / 2) = a tan(alpha / 2) with a = height / width (C5, 5.28).
    const double a = double(height) / double(width);
    scene.camera.horizontalFov = 2.0 * std::atan(std::tan(0.5 * *scene.camera.verticalFov) / a);
  }
}

std::string SourceLocation::str() const {
  if (line <= 0) return file;
  return file + ":" + std::to_string(line) + ":" + std::to_string(column);
}

}  // namespace crossray
