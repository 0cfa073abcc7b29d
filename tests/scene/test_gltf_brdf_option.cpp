// The `gltf:` object's metallic_roughness_brdf key: which BRDF the model's metallic-roughness
// materials are shaded with (docs/scene-format.md, "glTF models").
#include <gtest/gtest.h>

#include <string>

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

TEST(GltfBrdfOption, TheBookMappingIsTheDefault) {
  const SceneDesc s = withKey("");
  ASSERT_FALSE(s.materials.empty());
  for (const MaterialDesc& m : s.materials) {
    EXPECT_EQ(m.model, BrdfModel::MetallicRoughness);
    EXPECT_EQ(m.metallicRoughnessBrdf, MetallicRoughnessBrdf::Book);
    EXPECT_EQ(shadingFactors(m).model, brdf::kModelMetallicRoughness);
  }
}

TEST(GltfBrdfOption, GltfChoosesTheSpecificationsBrdfForEveryMaterialOfTheModel) {
  const SceneDesc s = withKey("    metallic_roughness_brdf: gltf\n");
  ASSERT_FALSE(s.materials.empty());
  for (const MaterialDesc& m : s.materials) {
    EXPECT_EQ(m.metallicRoughnessBrdf, MetallicRoughnessBrdf::Gltf);
    EXPECT_EQ(shadingFactors(m).model, brdf::kModelGltfMetallicRoughness);
  }
  EXPECT_EQ(withKey("    metallic_roughness_brdf: book\n").materials[0].metallicRoughnessBrdf,
            MetallicRoughnessBrdf::Book);
}

TEST(GltfBrdfOption, AnUnknownValueNamesItsPlace) {
  const std::string e = errorOf([] { withKey("    metallic_roughness_brdf: viewer\n"); });
  EXPECT_TRUE(contains(e, "scene.yaml:3:30")) << e;
  EXPECT_TRUE(contains(e, "gltf")) << e;
}

}  // namespace
}  // namespace crossray
