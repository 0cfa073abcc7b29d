// tessellateAnalyticShapes: the scene the rasterizer draws, as the tracer's meshes.
#include <gtest/gtest.h>

#include "math/errors.hpp"
#include "scene/scene_loader.hpp"
#include "trace/render.hpp"
#include "trace/tessellated_scene.hpp"

namespace crossray {
namespace {

const char* const kScene = R"(
film: {width: 32, height: 24}
definitions:
  ball: {shape: sphere, radius: 0.5}
objects:
  - {name: a, instance: ball, transform: [{translate: [-1, 0, 0]}]}
  - {name: b, instance: ball, transform: [{translate: [1, 0, 0]}]}
  - {name: fine, shape: sphere, radius: 0.3, tessellation: 8}
  - {name: tri, shape: mesh, positions: [[0, 0, -3], [1, 0, -3], [0, 1, -3]], indices: [0, 1, 2]}
)";

int levelFor(const SceneDesc& s, const ObjectDesc& o) {
  return o.tessellationLevel.value_or(s.settings.tessellationLevel);
}

TEST(TessellatedScene, ReplacesShapesByTheirMeshesKeepingEverythingElse) {
  const SceneDesc scene = loadSceneFromString(kScene, "tess.yaml");
  ASSERT_EQ(scene.objects.size(), 4u);
  const SceneDesc meshes = tessellateAnalyticShapes(scene, levelFor);
  ASSERT_EQ(meshes.objects.size(), scene.objects.size());  // same indices, so the same ids
  for (std::size_t i = 0; i < scene.objects.size(); ++i) {
    const ObjectDesc &before = scene.objects[i], &after = meshes.objects[i];
    EXPECT_EQ(after.shape, nullptr) << before.name;
    ASSERT_NE(after.mesh, nullptr) << before.name;
    EXPECT_EQ(after.name, before.name);
    EXPECT_EQ(after.material, before.material);
    EXPECT_EQ(after.objectToWorld.matrix(), before.objectToWorld.matrix());
  }
  // The scene default (16) for the instances, the object's own level for "fine": the same
  // triangles, vertex normals and uvs the rasterizer uploads.
  const TriangleMesh expected = scene.objects[0].shape->tessellate(16);
  EXPECT_EQ(meshes.objects[0].mesh->triangleCount(), expected.triangleCount());
  EXPECT_EQ(meshes.objects[0].mesh->positions, expected.positions);
  EXPECT_EQ(meshes.objects[0].mesh->normals, expected.normals);
  EXPECT_EQ(meshes.objects[2].mesh->triangleCount(),
            scene.objects[2].shape->tessellate(8).triangleCount());
  // Instances of one shape at one level share one mesh; the mesh object keeps its own.
  EXPECT_EQ(meshes.objects[0].mesh, meshes.objects[1].mesh);
  EXPECT_EQ(meshes.objects[3].mesh, scene.objects[3].mesh);
  // The original is untouched.
  EXPECT_NE(scene.objects[0].shape, nullptr);
}

TEST(TessellatedScene, TracedIdsAreTheObjectIndices) {
  const SceneDesc meshes =
      tessellateAnalyticShapes(loadSceneFromString(kScene, "tess.yaml"), levelFor);
  TraceOptions oneThread;
  oneThread.threads = 1;
  const TraceResult r = traceScene(meshes, oneThread);
  bool seen[5] = {};
  for (std::uint32_t id : r.frame.objectId) {
    ASSERT_LT(id, 5u);
    seen[id] = true;
  }
  // Background and all four objects in the 60-degree view of the default camera at z = 5.
  for (int id = 0; id < 5; ++id) EXPECT_TRUE(seen[id]) << id;
}

TEST(TessellatedScene, RejectsALevelBelowOne) {
  const SceneDesc scene = loadSceneFromString(kScene, "tess.yaml");
  try {
    tessellateAnalyticShapes(scene, [](const SceneDesc&, const ObjectDesc&) { return 0; });
    FAIL() << "no InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("object 'a'"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("level 0"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace crossray
