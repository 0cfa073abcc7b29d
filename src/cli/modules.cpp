#include "cli/modules.hpp"

#include "math/modules.hpp"

namespace crossray::cli {

const RasterModule& rasterModule() {
  return moduleTable<RasterModule>(kRasterModuleFile, kRasterModuleEntry);
}

}  // namespace crossray::cli
