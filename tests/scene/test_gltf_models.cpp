// Real glTF files: tinygltf's test models, Khronos' BoxTextured in its three forms (from
// Debian's assimp-testmodels), and glTF files in scenes (loadScene, the `gltf:` object key).
#include <gtest/gtest.h>

#include <string>

#include "scene/gltf_loader.hpp"
#include "scene/gltf_test_support.hpp"
#include "scene/scene_loader.hpp"
#include "test_data.hpp"

namespace crossray {
namespace {

using namespace gltf_test;

const fs::path kAssimp = "/usr/share/assimp/models/glTF2";

// Values read from float32 data and put through one 4x4 product: 1e-6 is float precision.
constexpr double kFloatTol = 1e-6;

// tinygltf's test models; each test that reads them starts with CROSSRAY_NEED_TEST_DATA.
std::string tinygltf(const std::string& relative) {
  const fs::path p = test_data::path("tinygltf-models/" + relative);
  EXPECT_TRUE(fs::exists(p)) << "missing " << p << " in the tinygltf models";
  return p.string();
}

std::string boxTextured(const std::string& form, const std::string& file) {
  const fs::path p = kAssimp / ("BoxTextured-glTF" + form) / file;
  EXPECT_TRUE(fs::exists(p)) << "missing " << p
                             << ": tools/install-deps installs the Debian package "
                             << "assimp-testmodels, which puts the Khronos sample models there";
  return p.string();
}

TEST(GltfModels, TinygltfCube) {
  CROSSRAY_NEED_TEST_DATA("tinygltf-models");
  const GltfAsset a = loadGltf(tinygltf("models/Cube/Cube.gltf"));
  ASSERT_EQ(a.objects.size(), 1u);
  const TriangleMesh& m = *a.objects[0].mesh;
  EXPECT_EQ(m.positions.size(), 36u);
  EXPECT_EQ(m.triangles.size(), 12u);
  EXPECT_EQ(m.normals.size(), 36u);
  EXPECT_EQ(m.uvs.size(), 36u);
  EXPECT_EQ(m.tangents.size(), 36u);  // the file's TANGENT
  EXPECT_EQ(m.tangentSigns.size(), 36u);
  ASSERT_EQ(a.materials.size(), 1u);
  const MaterialDesc& d = a.materials[0];
  EXPECT_EQ(d.name, "Cube");
  ASSERT_TRUE(d.diffuseMap);
  EXPECT_EQ(fs::path(d.diffuseMap->source.path).filename(), "Cube_BaseColor.png");
  EXPECT_TRUE(fs::exists(d.diffuseMap->source.path));
  ASSERT_TRUE(d.roughnessMap);
  EXPECT_EQ(fs::path(d.roughnessMap->source.path).filename(), "Cube_MetallicRoughness.png");
  EXPECT_FALSE(a.camera);
  EXPECT_TRUE(a.warnings.empty());
}

TEST(GltfModels, TinygltfTextureTransformAndUrisWithSpaces) {
  CROSSRAY_NEED_TEST_DATA("tinygltf-models");
  const GltfAsset t = loadGltf(tinygltf("models/Cube-texture-ext/Cube-textransform.gltf"));
  ASSERT_EQ(t.materials.size(), 2u);
  ASSERT_TRUE(t.materials[0].emissionMap);
  EXPECT_EQ(t.materials[0].emissionMap->offset, Vec2(0, 1));
  EXPECT_EQ(t.materials[0].emissionMap->scale, Vec2(1, -1));
  ASSERT_TRUE(t.materials[1].roughnessMap);
  EXPECT_EQ(t.materials[1].roughnessMap->rotation, 1.57079632679);
  EXPECT_EQ(t.materials[1].roughnessMap->scale, Vec2(0.5, 0.5));
  EXPECT_EQ(t.materials[1].diffuseMap->rotation, 0.0);

  for (const char* file : {"CubeImageUriSpaces.gltf", "CubeImageUriMultipleSpaces.gltf"}) {
    const GltfAsset a = loadGltf(tinygltf(std::string("models/CubeImageUriSpaces/") + file));
    ASSERT_TRUE(a.materials.at(0).diffuseMap) << file;
    EXPECT_TRUE(fs::is_regular_file(a.materials[0].diffuseMap->source.path)) << file;
  }
}

TEST(GltfModels, TinygltfBoundsCheckingFilesAreRefused) {
  CROSSRAY_NEED_TEST_DATA("tinygltf-models");
  for (const char* file : {"invalid-buffer-index.gltf", "invalid-buffer-view-index.gltf",
                           "invalid-primitive-indices.gltf", "integer-out-of-bounds.gltf"}) {
    const std::string path = tinygltf(std::string("models/BoundsChecking/") + file);
    const std::string message = errorOf([&] { loadGltf(path); });
    EXPECT_EQ(message.rfind(path + ": ", 0), 0u) << message;
  }
  EXPECT_TRUE(contains(
      errorOf([&] { loadGltf(tinygltf("models/BoundsChecking/invalid-buffer-index.gltf")); }),
      "bufferView 1: buffer 1 does not exist"));
  EXPECT_TRUE(
      contains(errorOf([&] { loadGltf(tinygltf("tests/issue-416.gltf")); }), "bad percent escape"));
}

TEST(GltfModels, TinygltfRegressionFilesAreValid) {
  CROSSRAY_NEED_TEST_DATA("tinygltf-models");
  // tinygltf's regression/ folder holds the repaired files of fixed bugs: valid glTF.
  const GltfAsset glb = loadGltf(tinygltf("models/regression/zero-sized-bin-chunk-issue-440.glb"));
  ASSERT_EQ(glb.objects.size(), 1u);
  EXPECT_EQ(glb.objects[0].mesh->positions.size(), 3u);
  EXPECT_EQ(glb.objects[0].mesh->triangles.size(), 1u);
  const GltfAsset skinned = loadGltf(tinygltf("models/regression/unassigned-skeleton.gltf"));
  ASSERT_EQ(skinned.objects.size(), 1u);
  EXPECT_EQ(skinned.objects[0].mesh->positions.size(), 10u);
  EXPECT_EQ(skinned.objects[0].mesh->triangles.size(), 8u);
  bool skinWarning = false;
  for (const std::string& w : skinned.warnings)
    skinWarning = skinWarning || contains(w, "1 skin(s) ignored");
  EXPECT_TRUE(skinWarning);
}

TEST(GltfModels, BoxTexturedIsTheSameInAllThreeForms) {
  const GltfAsset separate = loadGltf(boxTextured("", "BoxTextured.gltf"));
  const GltfAsset binary = loadGltf(boxTextured("-Binary", "BoxTextured.glb"));
  const GltfAsset embedded = loadGltf(boxTextured("-Embedded", "BoxTextured.gltf"));
  for (const GltfAsset* a : {&separate, &binary, &embedded}) {
    ASSERT_EQ(a->objects.size(), 1u);
    const TriangleMesh& m = *a->objects[0].mesh;
    EXPECT_EQ(m.positions.size(), 24u);
    EXPECT_EQ(m.triangles.size(), 12u);
    EXPECT_EQ(m.normals.size(), 24u);
    EXPECT_EQ(m.uvs.size(), 24u);
    ASSERT_EQ(a->materials.size(), 1u);
    const MaterialDesc& d = a->materials[0];
    EXPECT_EQ(d.metallic, 0.0);
    ASSERT_TRUE(d.diffuseMap);
    EXPECT_EQ(d.diffuseMap->encoding, TextureEncoding::SRGB);
    // The separate form's sampler says 33648 and 33071, the other two 10497.
    EXPECT_EQ(d.diffuseMap->wrapS,
              a == &separate ? TextureWrap::MirroredRepeat : TextureWrap::Repeat);
    EXPECT_EQ(d.diffuseMap->wrapT, a == &separate ? TextureWrap::ClampToEdge : TextureWrap::Repeat);
    // Its root node's matrix turns +y to -z (column-major: column 1 is (0, 0, -1)).
    const Vec3 up = a->objects[0].objectToWorld.vector(Vec3(0, 1, 0));
    EXPECT_NEAR(up.x, 0.0, kFloatTol);
    EXPECT_NEAR(up.y, 0.0, kFloatTol);
    EXPECT_NEAR(up.z, -1.0, kFloatTol);
    const TriangleMesh& s = *separate.objects[0].mesh;
    EXPECT_EQ(m.positions, s.positions);
    EXPECT_EQ(m.normals, s.normals);
    EXPECT_EQ(m.uvs, s.uvs);
    EXPECT_EQ(m.triangles, s.triangles);
  }
  EXPECT_EQ(fs::path(separate.materials[0].diffuseMap->source.path).filename(),
            "CesiumLogoFlat.png");
  for (const GltfAsset* a : {&binary, &embedded}) {
    const TextureSource& src = a->materials[0].diffuseMap->source;
    ASSERT_TRUE(src.bytes);
    EXPECT_EQ(src.mimeType, "image/png");
    EXPECT_EQ(src.bytes->size(), fs::file_size(boxTextured("", "CesiumLogoFlat.png")));
  }
}

TEST(GltfScenes, LoadSceneReadsGlbFiles) {
  const fs::path dir = freshDir("load-scene");
  fs::copy_file(boxTextured("-Binary", "BoxTextured.glb"), dir / "BOX.GLB");  // any case
  const SceneDesc s = loadScene((dir / "BOX.GLB").string());
  ASSERT_EQ(s.objects.size(), 1u);
  EXPECT_EQ(s.materials.size(), 1u);
  EXPECT_EQ(s.lights.size(), 1u);  // the default light
  EXPECT_EQ(s.objects[0].mesh->triangles.size(), 12u);
}

TEST(GltfScenes, YamlObjectsPlaceGltfModels) {
  const fs::path dir = freshDir("yaml-gltf");
  fs::copy_file(boxTextured("-Binary", "BoxTextured.glb"), dir / "box.glb");
  writeFile(dir / "scene.yaml", R"(materials:
  red: {diffuse: [1, 0, 0]}
objects:
  - shape: sphere
    material: red
  - gltf: box.glb
    name: box
    transform:
      - translate: [10, 0, 0]
)");
  const SceneDesc s = loadScene((dir / "scene.yaml").string());
  ASSERT_EQ(s.objects.size(), 2u);
  ASSERT_EQ(s.materials.size(), 2u);
  EXPECT_EQ(s.materials[0].name, "red");
  const ObjectDesc& box = s.objects[1];
  EXPECT_EQ(box.name, "box/node 1");
  EXPECT_EQ(box.material, 1u);
  EXPECT_EQ(s.materials[1].model, BrdfModel::MetallicRoughness);
  // The scene's translation after the model's own root rotation (+y to -z).
  const Vec3 p = box.objectToWorld.point(Vec3(0, 1, 0));
  EXPECT_NEAR(p.x, 10.0, kFloatTol);
  EXPECT_NEAR(p.y, 0.0, kFloatTol);
  EXPECT_NEAR(p.z, -1.0, kFloatTol);
  EXPECT_EQ(box.where.file, (dir / "scene.yaml").string());
  EXPECT_EQ(box.where.line, 6);

  writeFile(dir / "bad.yaml", "objects:\n  - gltf: box.glb\n    material: red\n");
  EXPECT_TRUE(contains(errorOf([&] { loadScene((dir / "bad.yaml").string()); }),
                       "'material' does not apply to a gltf object"));
  writeFile(dir / "missing.yaml", "objects:\n  - gltf: nothere.glb\n");
  const std::string missing = errorOf([&] { loadScene((dir / "missing.yaml").string()); });
  EXPECT_TRUE(contains(missing, "missing.yaml:2:11: 'gltf' cannot be loaded: ")) << missing;
  EXPECT_TRUE(contains(missing, "nothere.glb")) << missing;
}

}  // namespace
}  // namespace crossray
