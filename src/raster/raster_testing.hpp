#pragma once
// The raster path's test seam: rasterScene with a part of the pipeline swapped, so the public
// RasterOptions carry only what a user chooses.
#include <string>

#include "raster/raster_render.hpp"

namespace crossray::raster_testing {

// rasterScene with `mainFragment` as the main fragment shader's own code (placed after the
// shared shading source and raster_shaders::kFragmentCommon): to check that a broken shader
// is reported.
RasterResult rasterSceneWithMainFragment(const SceneDesc& scene, const SceneTextures& textures,
                                         const RasterOptions& options,
                                         const std::string& mainFragment);

}  // namespace crossray::raster_testing
