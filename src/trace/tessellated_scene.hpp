#pragma once
// The scene the rasterizer draws, as a scene the ray tracer can trace: every analytic shape
// replaced by its Shape::tessellate mesh (analytic vertex normals, interpolated per hit by
// accel/scene_geometry.cpp, 6.61). `crossray check` stage 1 traces this scene against the
// rasterizer so that only rasterization rules and float rounding can differ.
#include <functional>

#include "scene/scene.hpp"

namespace crossray {

// The tessellation level of one analytic object; the raster path's tessellationLevelFor
// with its override bound, so both pipelines cut every shape the same way.
using TessellationLevelFn = std::function<int(const SceneDesc&, const ObjectDesc&)>;

// A copy of `scene` in which every object with a shape holds instead shape->tessellate(level)
// as its mesh, with the same transform, material, name and index (so the same object id:
// 1 + index). Instances of one shape at one level share one mesh, as the rasterizer's do.
// Meshes are kept as they are. Throws InputError naming the object for a level below 1.
SceneDesc tessellateAnalyticShapes(const SceneDesc& scene, const TessellationLevelFn& levelFor);

}  // namespace crossray
