#include "cli/modules.hpp"

#include "math/modules.hpp"

namespace crossray::cli {

const RasterModule& rasterModule() {
  return moduleTable<RasterModule>(kRasterModuleFile, kRasterModuleEntry);
}

}  // namespace crossray::cli

// OSMesa's leak under LeakSanitizer (src/raster/osmesa_context.cpp says why it is not ours):
// LSan asks the executable alone for these hooks, so the copy inside the raster module, whose
// symbols are hidden, never reaches it; the command that opens the module declares them too.
extern "C" const char* __lsan_default_suppressions();
extern "C" const char* __lsan_default_suppressions() { return "leak:libOSMesa.so\n"; }
extern "C" const char* __lsan_default_options();
extern "C" const char* __lsan_default_options() { return "print_suppressions=0"; }
