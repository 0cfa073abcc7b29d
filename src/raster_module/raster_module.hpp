#pragma once
// The raster pipeline and crossray check as a run-time module (math/modules.hpp): the module
// crossray_raster_module.so links crossray_raster (OpenGL on OSMesa, which loads LLVM) and
// crossray_check, and hands the command this table. Only `crossray raster` and `crossray
// check` open it. The types cross the boundary as they are: the module is built from the same
// sources by the same build, which kAbiVersion checks.
#include "check/check_scene.hpp"
#include "raster/raster_render.hpp"
#include "scene/scene.hpp"

namespace crossray {

struct RasterModule {
  // The layout of this table and of the types it passes; raised on every change to either.
  static constexpr int kAbiVersion = 1;
  int abiVersion = kAbiVersion;
  RasterResult (*rasterScene)(const SceneDesc& scene, const RasterOptions& options) = nullptr;
  CheckResult (*checkScene)(const SceneDesc& scene, const CheckOptions& options) = nullptr;
};

// The module's file and the one symbol it exports: `const RasterModule* <entry>()`.
inline constexpr const char* kRasterModuleFile = "crossray_raster_module.so";
inline constexpr const char* kRasterModuleEntry = "crossray_raster_module";

}  // namespace crossray
