#include "cli/modules.hpp"

#include <string>

#include "math/errors.hpp"
#include "math/modules.hpp"

namespace crossray::cli {

const RasterModule& rasterModule() {
  using Entry = const RasterModule* (*)();
  const auto entry = reinterpret_cast<Entry>(moduleEntry(kRasterModuleFile, kRasterModuleEntry));
  const RasterModule* module = entry();
  if (module == nullptr || module->abiVersion != RasterModule::kAbiVersion) {
    throw RenderError(std::string("the module ") + kRasterModuleFile +
                      " was built from other sources than this crossray (reinstall crossray)");
  }
  return *module;
}

}  // namespace crossray::cli
