#pragma once
// One function per target format, each in its own file (povray_export.cpp, ...); exportScene
// (export.hpp) chooses among them. Each returns its files, main file first, and records what
// it approximates in `approximations`.
#include <string>
#include <vector>

#include "export/export.hpp"

namespace crossray {

// POV-Ray 3.7 scene description language (.pov).
std::vector<ExportedFile> exportPovRay(const SceneDesc& scene, const std::string& mainName,
                                       const ExportOptions& options,
                                       ExportApproximations& approximations);
// Mitsuba 3 XML (.xml), meshes as PLY files beside it.
std::vector<ExportedFile> exportMitsuba(const SceneDesc& scene, const std::string& mainName,
                                        const ExportOptions& options,
                                        ExportApproximations& approximations);
// pbrt-v4 (.pbrt).
std::vector<ExportedFile> exportPbrt(const SceneDesc& scene, const std::string& mainName,
                                     const ExportOptions& options,
                                     ExportApproximations& approximations);
// glTF 2.0 with KHR_lights_punctual: .gltf with a .bin beside it, or one .glb (`binary`).
std::vector<ExportedFile> exportGltf(const SceneDesc& scene, const std::string& mainName,
                                     bool binary, const ExportOptions& options,
                                     ExportApproximations& approximations);

}  // namespace crossray
