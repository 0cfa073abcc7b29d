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

// OSMesa's leak under LeakSanitizer (src/raster/osmesa_context.cpp says why it is not ours):
// LSan asks the executable alone for these hooks, so the copy inside the raster module, whose
// symbols are hidden, never reaches it; the command that opens the module declares them too.
extern "C" const char* __lsan_default_suppressions();
extern "C" const char* __lsan_default_suppressions() { return "leak:libOSMesa.so\n"; }
extern "C" const char* __lsan_default_options();
extern "C" const char* __lsan_default_options() { return "print_suppressions=0"; }
