// Placeholder until the pbrt exporter lands on this branch: never merged to main as is.
#include "export/export_formats.hpp"
#include "math/errors.hpp"

namespace crossray {

std::vector<ExportedFile> exportPbrt(const SceneDesc&, const std::string&, const ExportOptions&,
                                    ExportApproximations&) {
  throw InputError("export: pbrt is not built yet");
}

}  // namespace crossray
