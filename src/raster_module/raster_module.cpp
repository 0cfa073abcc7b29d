#include "raster_module/raster_module.hpp"

namespace {

crossray::RasterResult rasterScene(const crossray::SceneDesc& scene,
                                   const crossray::RasterOptions& options) {
  return crossray::rasterScene(scene, options);
}

}  // namespace

extern "C" __attribute__((visibility("default"))) const crossray::RasterModule*
crossray_raster_module() {
  static const crossray::RasterModule module = [] {
    crossray::RasterModule m;
    m.rasterScene = rasterScene;  // the overload that loads the scene's textures
    m.checkScene = crossray::checkScene;
    return m;
  }();
  return &module;
}
