// Placeholder until the glTF exporter lands on this branch: never merged to main as is.
#include "export/export_formats.hpp"
#include "math/errors.hpp"

namespace crossray {

std::vector<ExportedFile> exportGltf(const SceneDesc&, const std::string&, bool,
                                     const ExportOptions&, ExportApproximations&) {
  throw InputError("export: gltf is not built yet");
}

}  // namespace crossray
