// The `gltf:` object's metallic_roughness_brdf key: which BRDF the model's metallic-roughness
// materials are shaded with (docs/scene-format.md, "glTF models").
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "scene/gltf_loader.hpp"
#include "scene/gltf_test_support.hpp"
#include "scene/scene_loader.hpp"
#include "scene/shading_inputs.hpp"

namespace crossray {
namespace {

using namespace gltf_test;

const std::string kModel = std::string(CROSSRAY_SOURCE_DIR) + "/scenes/models/normal_tiles.gltf";

SceneDesc withKey(const std::string& extra) {
  const fs::path dir = freshDir("gltf-brdf-option");
  writeFile(dir / "scene.yaml", "objects:\n  - gltf: " + kModel + "\n" + extra);
  return loadScene((dir / "scene.yaml").string());
}

TEST(GltfBrdfOption, TheGltfBrdfIsTheDefault) {
  const SceneDesc s = withKey("");
  ASSERT_FALSE(s.materials.empty());
  for (const MaterialDesc& m : s.materials) {
    EXPECT_EQ(m.model, BrdfModel::MetallicRoughness);
    EXPECT_EQ(m.metallicRoughnessBrdf, MetallicRoughnessBrdf::Gltf);
    EXPECT_EQ(shadingFactors(m).model, brdf::kModelGltfMetallicRoughness);
  }
}

TEST(GltfBrdfOption, BookChoosesTheCookTorranceMappingForEveryMaterialOfTheModel) {
  const SceneDesc s = withKey("    metallic_roughness_brdf: book\n");
  ASSERT_FALSE(s.materials.empty());
  for (const MaterialDesc& m : s.materials) {
    EXPECT_EQ(m.metallicRoughnessBrdf, MetallicRoughnessBrdf::Book);
    EXPECT_EQ(shadingFactors(m).model, brdf::kModelMetallicRoughness);
  }
  EXPECT_EQ(withKey("    metallic_roughness_brdf: gltf\n").materials[0].metallicRoughnessBrdf,
            MetallicRoughnessBrdf::Gltf);
}

// A file loaded on its own (loadScene, loadGltfScene) gets the glTF BRDF too, its built-in
// default material included; GltfOptions asks for the book mapping.
TEST(GltfBrdfOption, AFileOnItsOwnDefaultsToTheGltfBrdf) {
  for (const MaterialDesc& m : loadScene(kModel).materials)
    EXPECT_EQ(m.metallicRoughnessBrdf, MetallicRoughnessBrdf::Gltf) << m.name;
  GltfOptions book;
  book.metallicRoughnessBrdf = MetallicRoughnessBrdf::Book;
  const SceneDesc s = loadGltfScene(kModel, book);
  ASSERT_FALSE(s.materials.empty());
  for (const MaterialDesc& m : s.materials)
    EXPECT_EQ(m.metallicRoughnessBrdf, MetallicRoughnessBrdf::Book) << m.name;

  // One triangle without a material: glTF's default material, shaded as the file's own are.
  const fs::path dir = freshDir("gltf-brdf-default-material");
  Buffer b;
  b.add(std::vector<float>{0, 0, 0, 1, 0, 0, 0, 1, 0});
  writeFile(dir / "bare.gltf", R"({"asset": {"version": "2.0"}, "buffers": [)" + b.embedded() +
                                   R"(],
    "bufferViews": [{"buffer": 0, "byteLength": 36}],
    "accessors": [{"bufferView": 0, "componentType": 5126, "type": "VEC3", "count": 3,
                   "min": [0, 0, 0], "max": [1, 1, 0]}],
    "meshes": [{"primitives": [{"attributes": {"POSITION": 0}}]}],
    "nodes": [{"mesh": 0}], "scenes": [{"nodes": [0]}]})");
  const SceneDesc bare = loadGltfScene((dir / "bare.gltf").string());
  ASSERT_EQ(bare.materials.size(), 1u);
  EXPECT_EQ(bare.materials[0].name, "default");
  EXPECT_EQ(bare.materials[0].metallicRoughnessBrdf, MetallicRoughnessBrdf::Gltf);
  EXPECT_EQ(loadGltfScene((dir / "bare.gltf").string(), book).materials[0].metallicRoughnessBrdf,
            MetallicRoughnessBrdf::Book);
}

TEST(GltfBrdfOption, AnUnknownValueNamesItsPlace) {
  const std::string e = errorOf([] { withKey("    metallic_roughness_brdf: viewer\n"); });
  EXPECT_TRUE(contains(e, "scene.yaml:3:30")) << e;
  EXPECT_TRUE(contains(e, "gltf")) << e;
}

}  // namespace
}  // namespace crossray
