#include "trace/tessellated_scene.hpp"

#include "geometry/tangents.hpp"

#include <map>
#include <string>
#include <utility>

#include "math/errors.hpp"

namespace crossray {

SceneDesc tessellateAnalyticShapes(const SceneDesc& scene, const TessellationLevelFn& levelFor) {
  SceneDesc result = scene;
  std::map<std::pair<const Shape*, int>, std::shared_ptr<const TriangleMesh>> meshes;
  for (ObjectDesc& object : result.objects) {
    if (!object.shape) continue;
    const int level = levelFor(scene, object);
    if (level < 1) {
      throw InputError("object '" + object.name + "' (" + object.where.str() +
                       "): tessellation level " + std::to_string(level) + " is below 1");
    }
    auto [it, inserted] = meshes.try_emplace({object.shape.get(), level});
    if (inserted) {
      TriangleMesh mesh = object.shape->tessellate(level);
      addVertexTangents(mesh);  // as the raster path does for the same tessellation
      it->second = std::make_shared<const TriangleMesh>(std::move(mesh));
    }
    object.mesh = it->second;
    object.shape.reset();
  }
  return result;
}

}  // namespace crossray
