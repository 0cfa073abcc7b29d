#pragma once
// The run-time modules the command opens on demand (math/modules.hpp).
#include "raster_module/raster_module.hpp"

namespace crossray::cli {

// The raster pipeline and check, loaded on the first call. Throws RenderError naming the
// module's paths when it is missing or was built from other sources.
const RasterModule& rasterModule();

}  // namespace crossray::cli
