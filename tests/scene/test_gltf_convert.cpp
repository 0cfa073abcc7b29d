// glTF to scene parts: geometry, node transforms, cameras, lights and materials, on small
// files written by the tests with known answers.
#include <gtest/gtest.h>

#include <cmath>
#include <sstream>
#include <string>
#include <vector>

#include "scene/gltf_loader.hpp"
#include "scene/gltf_test_support.hpp"
#include "scene/scene_loader.hpp"
#include "scene/shading_inputs.hpp"

namespace crossray {
namespace {

using namespace gltf_test;
using Tri = std::array<std::uint32_t, 3>;

// Transforms, quaternions and the camera's trigonometry round a few O(1) values: results
// are within a few ulps, and 1e-12 still catches any wrong formula or order.
constexpr double kTol = 1e-12;

void expectNear(const Vec3& actual, const Vec3& expected, double tol = kTol) {
  EXPECT_NEAR(actual.x, expected.x, tol);
  EXPECT_NEAR(actual.y, expected.y, tol);
  EXPECT_NEAR(actual.z, expected.z, tol);
}

// A material as shading sees it where none of its maps is bound (every texel 1).
brdf::MaterialPoint unmapped(const MaterialDesc& m) {
  brdf::MaterialTexels ones;
  ones.diffuse = ones.gloss = ones.emission = ones.roughness = Vec3(1.0);
  ones.occlusion = 1.0;
  return brdf::Material_Apply(shadingFactors(m), ones);
}

std::string num(double v) {
  std::ostringstream out;
  out.precision(17);
  out << v;
  return out.str();
}

// Buffer views and accessors over one embedded buffer, then the rest of the JSON.
struct Model {
  Buffer buffer;
  std::vector<std::string> views, accessors;

  template <class T>
  int view(const std::vector<T>& values, const std::string& extra = "") {
    const std::size_t offset = buffer.add(values);
    views.push_back(R"({"buffer": 0, "byteOffset": )" + std::to_string(offset) +
                    R"(, "byteLength": )" + std::to_string(values.size() * sizeof(T)) + extra +
                    "}");
    return int(views.size()) - 1;
  }
  int accessor(int view, int componentType, const std::string& type, std::size_t count,
               const std::string& extra = "") {
    accessors.push_back(R"({"bufferView": )" + std::to_string(view) + R"(, "componentType": )" +
                        std::to_string(componentType) + R"(, "type": ")" + type +
                        R"(", "count": )" + std::to_string(count) + extra + "}");
    return int(accessors.size()) - 1;
  }
  template <class T>
  int data(const std::vector<T>& values, int componentType, const std::string& type,
           std::size_t count, const std::string& extra = "") {
    return accessor(view(values), componentType, type, count, extra);
  }
  std::string json(const std::string& rest) const {
    auto list = [](const std::vector<std::string>& items) {
      std::string out;
      for (const std::string& item : items) out += (out.empty() ? "" : ", ") + item;
      return "[" + out + "]";
    };
    std::string out = R"({"asset": {"version": "2.0"}, "buffers": [)" + buffer.embedded() + "]";
    if (!views.empty()) out += R"(, "bufferViews": )" + list(views);
    if (!accessors.empty()) out += R"(, "accessors": )" + list(accessors);
    return out + (rest.empty() ? "" : ", " + rest) + "}";
  }
  // Writes the model into a fresh folder and loads it.
  GltfAsset load(const std::string& name, const std::string& rest,
                 const GltfOptions& options = {}) const {
    const fs::path path = freshDir(name) / "model.gltf";
    writeFile(path, json(rest));
    return loadGltf(path.string(), options);
  }
};

constexpr int kFloat = 5126, kU8 = 5121, kU16 = 5123, kU32 = 5125;

std::string oneMesh(const std::string& primitives) {
  return R"("scenes": [{"nodes": [0]}], "nodes": [{"mesh": 0}], "meshes": [{"primitives": [)" +
         primitives + "]}]";
}

bool said(const GltfAsset& a, const std::string& part) {
  for (const std::string& w : a.warnings) {
    if (contains(w, part)) return true;
  }
  return false;
}

// ---- geometry ----

TEST(GltfGeometry, ReadsEveryIndexTypeAndNonIndexedPrimitives) {
  Model m;
  const int p = m.data(std::vector<float>{0, 0, 0, 1, 0, 0, 0, 1, 0}, kFloat, "VEC3", 3);
  const int u8 = m.data(std::vector<std::uint8_t>{2, 0, 1}, kU8, "SCALAR", 3);
  const int u16 = m.data(std::vector<std::uint16_t>{1, 2, 0}, kU16, "SCALAR", 3);
  const int u32 = m.data(std::vector<std::uint32_t>{0, 1, 2}, kU32, "SCALAR", 3);
  const std::string attr = R"({"attributes": {"POSITION": )" + std::to_string(p) + "}";
  const GltfAsset a =
      m.load("index-types", oneMesh(attr + R"(, "indices": )" + std::to_string(u8) + "}, " + attr +
                                    R"(, "indices": )" + std::to_string(u16) + "}, " + attr +
                                    R"(, "indices": )" + std::to_string(u32) + "}, " + attr + "}"));
  ASSERT_EQ(a.objects.size(), 4u);
  EXPECT_EQ(a.objects[0].mesh->triangles, (std::vector<Tri>{{2, 0, 1}}));
  EXPECT_EQ(a.objects[1].mesh->triangles, (std::vector<Tri>{{1, 2, 0}}));
  EXPECT_EQ(a.objects[2].mesh->triangles, (std::vector<Tri>{{0, 1, 2}}));
  EXPECT_EQ(a.objects[3].mesh->triangles, (std::vector<Tri>{{0, 1, 2}}));  // no indices: 0, 1, 2
  EXPECT_EQ(a.objects[0].name, "node 0 primitive 0");
  EXPECT_EQ(a.objects[0].mesh->positions[1], Vec3(1, 0, 0));
  EXPECT_TRUE(a.objects[0].mesh->normals.empty());  // the renderers use face normals (6.52)
}

// Every triangle's normal (P1 - P0) x (P2 - P0) (6.52) points to +z: counter-clockwise from +z.
void expectFacingPlusZ(const TriangleMesh& mesh) {
  for (const Tri& t : mesh.triangles) {
    const Vec3 n = glm::cross(mesh.positions[t[1]] - mesh.positions[t[0]],
                              mesh.positions[t[2]] - mesh.positions[t[0]]);
    EXPECT_GT(n.z, 0.0) << t[0] << " " << t[1] << " " << t[2];
  }
}

TEST(GltfGeometry, StripsAndFansBecomeCounterClockwiseTriangles) {
  Model m;
  // A strip zig-zagging along +x (top, bottom, top, ...) and a fan around the origin, both
  // counter-clockwise seen from +z as glTF (and GL) define them.
  const int strip =
      m.data(std::vector<float>{0, 1, 0, 0, 0, 0, 1, 1, 0, 1, 0, 0, 2, 1, 0}, kFloat, "VEC3", 5);
  const int fan =
      m.data(std::vector<float>{0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0, -1, 1, 0}, kFloat, "VEC3", 5);
  const GltfAsset a =
      m.load("strip-fan", oneMesh(R"({"attributes": {"POSITION": )" + std::to_string(strip) +
                                  R"(}, "mode": 5}, {"attributes": {"POSITION": )" +
                                  std::to_string(fan) + R"(}, "mode": 6})"));
  ASSERT_EQ(a.objects.size(), 2u);
  // glTF 2.0, 3.7.2.1: strip triangle i is (i, i+1, i+2) for even i, (i, i+2, i+1) for odd i.
  EXPECT_EQ(a.objects[0].mesh->triangles, (std::vector<Tri>{{0, 1, 2}, {1, 3, 2}, {2, 3, 4}}));
  // Fan triangle i is (i+1, i+2, 0), the same triangle as (0, i+1, i+2).
  EXPECT_EQ(a.objects[1].mesh->triangles, (std::vector<Tri>{{0, 1, 2}, {0, 2, 3}, {0, 3, 4}}));
  expectFacingPlusZ(*a.objects[0].mesh);
  expectFacingPlusZ(*a.objects[1].mesh);
}

TEST(GltfGeometry, ReadsNormalizedTexcoordsUnflipped) {
  Model m;
  const int p = m.data(std::vector<float>{0, 0, 0, 1, 0, 0, 0, 1, 0}, kFloat, "VEC3", 3);
  const int u16 = m.data(std::vector<std::uint16_t>{0, 32768, 65535, 0, 13107, 65535}, kU16, "VEC2",
                         3, R"(, "normalized": true)");
  const int u8 = m.data(std::vector<std::uint8_t>{0, 51, 255, 0, 128, 255}, kU8, "VEC2", 3,
                        R"(, "normalized": true)");
  const int f = m.data(std::vector<float>{0.25f, 0.75f, 1, 0, 0, 1}, kFloat, "VEC2", 3);
  auto prim = [&](int uv) {
    return R"({"attributes": {"POSITION": )" + std::to_string(p) + R"(, "TEXCOORD_0": )" +
           std::to_string(uv) + "}}";
  };
  const GltfAsset a = m.load("texcoords", oneMesh(prim(u16) + ", " + prim(u8) + ", " + prim(f)));
  ASSERT_EQ(a.objects.size(), 3u);
  // c / (2^n - 1) (glTF 2.0, 3.11): computed the same way, so equal to the last bit.
  const auto& uv16 = a.objects[0].mesh->uvs;
  EXPECT_EQ(uv16[0], Vec2(0.0, 32768.0 / 65535.0));
  EXPECT_EQ(uv16[1], Vec2(1.0, 0.0));
  EXPECT_EQ(uv16[2], Vec2(13107.0 / 65535.0, 1.0));
  const auto& uv8 = a.objects[1].mesh->uvs;
  EXPECT_EQ(uv8[0], Vec2(0.0, 51.0 / 255.0));
  EXPECT_EQ(uv8[2], Vec2(128.0 / 255.0, 1.0));
  // Floats are used as (s, t) as written: no 1 - v (texture/texture_desc.hpp).
  EXPECT_EQ(a.objects[2].mesh->uvs[0], Vec2(0.25, 0.75));
}

TEST(GltfGeometry, SparseAccessorsOverrideElements) {
  Model m;
  const int base = m.view(std::vector<float>{0, 0, 0, 1, 0, 0, 0, 1, 0, 1, 1, 0});
  const int indices = m.view(std::vector<std::uint16_t>{1, 3});
  const int values = m.view(std::vector<float>{5, 5, 5, 7, 7, 7});
  const std::string sparse =
      R"(, "sparse": {"count": 2, "indices": {"bufferView": )" + std::to_string(indices) +
      R"(, "componentType": 5123}, "values": {"bufferView": )" + std::to_string(values) + "}}";
  const int withBase = m.accessor(base, kFloat, "VEC3", 4, sparse);
  // Without a buffer view the base is zeros (glTF 2.0, 3.6.2.3).
  m.accessors.push_back(R"({"componentType": 5126, "type": "VEC3", "count": 4)" + sparse + "}");
  const int zeros = int(m.accessors.size()) - 1;
  const int tri = m.data(std::vector<std::uint8_t>{0, 1, 2, 1, 3, 2}, kU8, "SCALAR", 6);
  auto mesh = [&](int p) {
    return R"({"attributes": {"POSITION": )" + std::to_string(p) + R"(}, "indices": )" +
           std::to_string(tri) + "}";
  };
  const GltfAsset a = m.load("sparse", oneMesh(mesh(withBase) + ", " + mesh(zeros)));
  ASSERT_EQ(a.objects.size(), 2u);
  EXPECT_EQ(a.objects[0].mesh->positions,
            (std::vector<Vec3>{{0, 0, 0}, {5, 5, 5}, {0, 1, 0}, {7, 7, 7}}));
  EXPECT_EQ(a.objects[1].mesh->positions,
            (std::vector<Vec3>{{0, 0, 0}, {5, 5, 5}, {0, 0, 0}, {7, 7, 7}}));
}

TEST(GltfGeometry, InterleavedAttributesAndTangents) {
  Model m;
  // Position and normal interleaved at a 24-byte stride.
  const int inter = m.view(std::vector<float>{0, 0, 0, 0, 0, 1, 1, 0, 0, 0, 0, 1, 0, 1, 0, 0, 0, 1},
                           R"(, "byteStride": 24)");
  const int p = m.accessor(inter, kFloat, "VEC3", 3);
  m.accessors.push_back(
      R"({"bufferView": )" + std::to_string(inter) +
      R"(, "byteOffset": 12, "componentType": 5126, "type": "VEC3", "count": 3})");
  const int n = int(m.accessors.size()) - 1;
  const int t = m.data(std::vector<float>{1, 0, 0, 1, 1, 0, 0, -1, 0, 1, 0, 1}, kFloat, "VEC4", 3);
  const std::string base =
      R"({"attributes": {"POSITION": )" + std::to_string(p) + R"(, "NORMAL": )" + std::to_string(n);
  const GltfAsset a = m.load(
      "interleaved", oneMesh(base + R"(, "TANGENT": )" + std::to_string(t) + "}}, " + base + "}}"));
  ASSERT_EQ(a.objects.size(), 2u);
  const TriangleMesh& withTangents = *a.objects[0].mesh;
  EXPECT_EQ(withTangents.positions, (std::vector<Vec3>{{0, 0, 0}, {1, 0, 0}, {0, 1, 0}}));
  EXPECT_EQ(withTangents.normals, (std::vector<Vec3>{{0, 0, 1}, {0, 0, 1}, {0, 0, 1}}));
  EXPECT_EQ(withTangents.tangents, (std::vector<Vec3>{{1, 0, 0}, {1, 0, 0}, {0, 1, 0}}));
  EXPECT_EQ(withTangents.tangentSigns,
            (std::vector<double>{-1, 1, -1}));  // -w (7.40, docs/gltf.md)
  // Without TANGENT a smooth mesh gets the shared vertex tangents and Listing 7.1's signs:
  // without uvs the triangle's own (w1, w2) frame, e1 = +x, e2 = +y, right-handed about +z.
  const TriangleMesh& generated = *a.objects[1].mesh;
  ASSERT_EQ(generated.tangents.size(), 3u);
  EXPECT_EQ(generated.tangentSigns, (std::vector<double>{1, 1, 1}));
}

TEST(GltfGeometry, WithoutNormalsFlatUnlessTheSceneAsksForSmooth) {
  // Two faces of a roof meeting at right angles at the ridge x = 0, z = 1, without NORMAL.
  Model m;
  const int p =
      m.data(std::vector<float>{-1, -1, 0, 0, -1, 1, 0, 1, 1, -1, 1, 0, 1, -1, 0, 1, 1, 0}, kFloat,
             "VEC3", 6);
  const int tri =
      m.data(std::vector<std::uint8_t>{0, 1, 2, 0, 2, 3, 1, 4, 5, 1, 5, 2}, kU8, "SCALAR", 12);
  const std::string roof = oneMesh(R"({"attributes": {"POSITION": )" + std::to_string(p) +
                                   R"(}, "indices": )" + std::to_string(tri) + "}");
  // glTF 2.0: flat normals when NORMAL is absent.
  EXPECT_TRUE(m.load("flat_roof", roof).objects[0].mesh->normals.empty());
  // smooth: each triangle is a face (7.24). (0, -1, 1) is on one left triangle and two right
  // ones: ((-1, 0, 1) + 2 (1, 0, 1)) / sqrt 2, normalized, is (1, 0, 3) / sqrt 10.
  GltfOptions smooth;
  smooth.normals.mode = VertexNormalMode::Smooth;
  const GltfAsset a = m.load("smooth_roof", roof, smooth);
  const TriangleMesh& mesh = *a.objects[0].mesh;
  ASSERT_EQ(mesh.normals.size(), 6u);
  expectNear(mesh.normals[1], Vec3(1, 0, 3) / std::sqrt(10.0));
  expectNear(mesh.normals[2], Vec3(-1, 0, 3) / std::sqrt(10.0));
  EXPECT_EQ(mesh.tangents.size(), 6u);  // a smooth mesh's shared vertex tangents
  // The scene file's key on a gltf object.
  const fs::path model = freshDir("smooth_roof_scene") / "model.gltf";
  writeFile(model, m.json(roof));
  const SceneDesc scene = loadSceneFromString(
      "objects:\n  - {gltf: " + model.string() + ", vertex_normals: smooth}\n", "roof.yaml");
  ASSERT_EQ(scene.objects.size(), 1u);
  EXPECT_EQ(scene.objects[0].mesh->normals, mesh.normals);
}

TEST(GltfGeometry, SkipsPointsLinesAndMorphTargetsWithWarnings) {
  Model m;
  const int p = m.data(std::vector<float>{0, 0, 0, 1, 0, 0, 0, 1, 0}, kFloat, "VEC3", 3);
  const std::string attr = R"({"attributes": {"POSITION": )" + std::to_string(p) + "}";
  const GltfAsset a =
      m.load("modes", oneMesh(attr + R"(, "mode": 0}, )" + attr + R"(, "mode": 1}, )" + attr +
                              R"(, "targets": [{"POSITION": )" + std::to_string(p) + "}]}"));
  ASSERT_EQ(a.objects.size(), 1u);  // only the triangles
  EXPECT_EQ(a.objects[0].name, "node 0 primitive 2");
  EXPECT_TRUE(said(a, "mesh 0 primitive 0: mode POINTS is not rendered; skipped"));
  EXPECT_TRUE(said(a, "mesh 0 primitive 1: mode LINES is not rendered; skipped"));
  EXPECT_TRUE(said(a, "morph targets of 1 primitive(s) ignored"));
}

// ---- nodes ----

// One triangle mesh and the given nodes and scenes.
GltfAsset withNodes(const std::string& name, const std::string& nodes,
                    const std::string& extra = "", const GltfOptions& options = {}) {
  Model m;
  const int p = m.data(std::vector<float>{0, 0, 0, 1, 0, 0, 0, 1, 0}, kFloat, "VEC3", 3);
  return m.load(name,
                R"("meshes": [{"primitives": [{"attributes": {"POSITION": )" + std::to_string(p) +
                    R"(}}]}], "nodes": )" + nodes + extra,
                options);
}

const std::string kQuarterTurnY =
    "[0, " + num(std::sqrt(0.5)) + ", 0, " + num(std::sqrt(0.5)) + "]";  // (x, y, z, w)

TEST(GltfNodes, QuaternionsAreXyzw) {
  const GltfAsset a =
      withNodes("quaternion", R"([{"mesh": 0, "rotation": )" + kQuarterTurnY + "}]");
  ASSERT_EQ(a.objects.size(), 1u);
  // 90 degrees about +y, counter-clockwise looking down the axis (right-hand rule): +x goes to -z.
  expectNear(a.objects[0].objectToWorld.point(Vec3(1, 0, 0)), Vec3(0, 0, -1));
  expectNear(a.objects[0].objectToWorld.point(Vec3(0, 0, 1)), Vec3(1, 0, 0));
}

TEST(GltfNodes, TrsIsTranslateRotateScaleAndParentsApplyLast) {
  const GltfAsset a = withNodes(
      "trs",
      R"([{"mesh": 0, "translation": [1, 2, 3], "rotation": )" + kQuarterTurnY +
          R"(, "scale": [2, 2, 2]}, {"translation": [10, 0, 0], "children": [2]}, {"mesh": 0, "scale": [2, 2, 2]},
                    {"mesh": 0, "matrix": [1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 5, 6, 7, 1]}])",
      R"(, "scenes": [{"nodes": [0, 1, 3]}])");
  ASSERT_EQ(a.objects.size(), 3u);
  // T R S: (1,0,0) scaled to (2,0,0), turned to (0,0,-2), moved to (1,2,1).
  expectNear(a.objects[0].objectToWorld.point(Vec3(1, 0, 0)), Vec3(1, 2, 1));
  // parent * child: the child's scale first, then the parent's translation.
  expectNear(a.objects[1].objectToWorld.point(Vec3(1, 0, 0)), Vec3(12, 0, 0));
  // A column-major matrix: its translation is in entries 12, 13, 14.
  expectNear(a.objects[2].objectToWorld.point(Vec3(0, 0, 0)), Vec3(5, 6, 7));
  // Instances of one mesh share its TriangleMesh.
  EXPECT_EQ(a.objects[0].mesh.get(), a.objects[1].mesh.get());
  EXPECT_EQ(a.objects[0].mesh.get(), a.objects[2].mesh.get());
}

TEST(GltfNodes, ChoosesTheScene) {
  const std::string nodes = R"([{"mesh": 0, "name": "first"}, {"mesh": 0, "name": "second"}])";
  const std::string scenes = R"(, "scenes": [{"nodes": [0]}, {"nodes": [1]}])";
  EXPECT_EQ(withNodes("scene-default", nodes, scenes + R"(, "scene": 1)").objects.at(0).name,
            "second");
  EXPECT_EQ(withNodes("scene-none", nodes, scenes).objects.at(0).name, "first");  // scene 0
  GltfOptions first;
  first.scene = 0;
  EXPECT_EQ(withNodes("scene-option", nodes, scenes + R"(, "scene": 1)", first).objects.at(0).name,
            "first");
  GltfOptions missing;
  missing.scene = 5;
  EXPECT_TRUE(contains(errorOf([&] { withNodes("scene-missing", nodes, scenes, missing); }),
                       "scene 5 does not exist (the file has 2 scene(s))"));
  // Without scenes every root node is placed.
  const GltfAsset all = withNodes("scene-roots", nodes);
  EXPECT_EQ(all.objects.size(), 2u);
  EXPECT_TRUE(said(all, "the file has no scenes; every root node is placed"));
}

// ---- cameras ----

TEST(GltfCameras, PerspectiveFromANodeLookingDownItsMinusZ) {
  const std::string cameras =
      R"(, "cameras": [{"type": "perspective", "perspective": {"yfov": 0.8, "aspectRatio": 1.5,
      "znear": 0.1, "zfar": 100}}, {"type": "perspective", "perspective": {"yfov": 0.5, "znear": 0.1}}])";
  const std::string nodes =
      R"([{"mesh": 0}, {"camera": 0, "translation": [1, 2, 3], "rotation": )" + kQuarterTurnY +
      R"(}, {"camera": 1}])";
  const GltfAsset a =
      withNodes("perspective", nodes, cameras + R"(, "scenes": [{"nodes": [2, 0, 1]}])");
  ASSERT_TRUE(a.camera);
  const CameraDesc& c = *a.camera;  // node 1's: the lowest node index with a camera
  EXPECT_EQ(c.projection, Projection::Perspective);
  ASSERT_TRUE(c.verticalFov);
  EXPECT_EQ(*c.verticalFov, 0.8);
  // (5.28): tan(alpha / 2) = tan(beta / 2) * width / height, with width / height = aspectRatio.
  EXPECT_NEAR(c.horizontalFov, 2.0 * std::atan(std::tan(0.4) * 1.5), kTol);
  expectNear(c.eye, Vec3(1, 2, 3));
  // -z turned a quarter about +y is -x.
  expectNear(glm::normalize(c.lookAt - c.eye), Vec3(-1, 0, 0));
  expectNear(c.up, Vec3(0, 1, 0));
  EXPECT_EQ(c.nearPlane, 0.1);
  EXPECT_EQ(c.farPlane, 100.0);
  EXPECT_TRUE(said(a, "2 nodes have cameras"));

  // The whole scene: the film takes the camera's aspect (640 / 1.5 = 426.7 -> 427 rows).
  const SceneDesc s = loadGltfScene(
      (fs::path(CROSSRAY_BINARY_DIR) / "test-output/gltf/perspective/model.gltf").string());
  EXPECT_EQ(s.film.width, 640);
  EXPECT_EQ(s.film.height, 427);
  EXPECT_NEAR(s.camera.horizontalFov, 2.0 * std::atan(std::tan(0.4) * 640.0 / 427.0), kTol);
}

TEST(GltfCameras, InfiniteFarPlaneAndOrthographic) {
  const GltfAsset infinite = withNodes(
      "infinite", R"([{"mesh": 0}, {"camera": 0, "translation": [0, 0, 5]}])",
      R"(, "cameras": [{"type": "perspective", "perspective": {"yfov": 0.5, "znear": 0.1}}], "scenes": [{"nodes": [0, 1]}])");
  ASSERT_TRUE(infinite.camera);
  // The larger of 1e5 near = 1e4 and 1.01 x the farthest bounds corner (about 5.1 away).
  EXPECT_EQ(infinite.camera->farPlane, 1e4);
  // Without aspectRatio the horizontal field of view is for the default 640 x 480 film.
  EXPECT_NEAR(infinite.camera->horizontalFov, 2.0 * std::atan(std::tan(0.25) * 640.0 / 480.0),
              kTol);

  const GltfAsset ortho = withNodes(
      "ortho", R"([{"mesh": 0}, {"camera": 0, "translation": [0, 0, 5]}])",
      R"(, "cameras": [{"type": "orthographic", "orthographic": {"xmag": 2, "ymag": 1, "znear": 0, "zfar": 50}}],
          "scenes": [{"nodes": [0, 1]}])");
  ASSERT_TRUE(ortho.camera);
  EXPECT_EQ(ortho.camera->projection, Projection::Orthographic);
  EXPECT_EQ(ortho.camera->orthoHalfWidth, 2.0);  // xmag is already half the width
  EXPECT_EQ(ortho.camera->farPlane, 50.0);
  EXPECT_EQ(ortho.camera->nearPlane, 50.0 * 1e-6);  // glTF allows znear 0, the camera does not
  const SceneDesc s =
      loadGltfScene((fs::path(CROSSRAY_BINARY_DIR) / "test-output/gltf/ortho/model.gltf").string());
  EXPECT_EQ(s.film.height, 320);  // 640 * ymag / xmag: half height a * xmag = ymag
}

// ---- lights ----

TEST(GltfLights, PunctualLightsFromTheirNodes) {
  const std::string lights =
      R"(, "extensionsUsed": ["KHR_lights_punctual"], "extensions": {"KHR_lights_punctual":
      {"lights": [{"type": "directional", "color": [1, 0.5, 0.25], "intensity": 2},
                  {"type": "point", "intensity": 3, "range": 10, "name": "bulb"},
                  {"type": "spot", "spot": {"innerConeAngle": 0.2, "outerConeAngle": 0.6}}]}})";
  const std::string nodes = R"([{"mesh": 0}, {"rotation": )" + kQuarterTurnY +
                            R"(, "extensions": {"KHR_lights_punctual": {"light": 0}}},
          {"translation": [1, 2, 3], "extensions": {"KHR_lights_punctual": {"light": 1}}},
          {"translation": [0, 4, 0], "extensions": {"KHR_lights_punctual": {"light": 2}}}])";
  const GltfAsset a =
      withNodes("lights", nodes, lights + R"(, "scenes": [{"nodes": [0, 1, 2, 3]}])");
  ASSERT_EQ(a.lights.size(), 3u);
  const LightDesc& sun = a.lights[0];
  EXPECT_EQ(sun.type, LightType::Directional);
  expectNear(sun.direction, Vec3(-1, 0, 0));  // the node's -z, turned about +y
  EXPECT_EQ(sun.color, Color(2, 1, 0.5));     // color x intensity = C0 (7.3)
  const LightDesc& bulb = a.lights[1];
  EXPECT_EQ(bulb.type, LightType::Point);
  EXPECT_EQ(bulb.name, "bulb");
  EXPECT_EQ(bulb.position, Vec3(1, 2, 3));
  EXPECT_EQ(bulb.color, Color(3.0));
  // Inverse-square falloff: (7.3) with kc = kl = 0, kq = 1.
  EXPECT_EQ(bulb.attenuation, Vec3(0.0, 0.0, 1.0));
  EXPECT_TRUE(said(a, "light 1: range 10 is ignored"));
  const LightDesc& spot = a.lights[2];
  EXPECT_EQ(spot.type, LightType::Spot);
  expectNear(spot.direction, Vec3(0, 0, -1));
  // KHR_lights_punctual's cone with the file's angles (radians), not the book's exponent.
  EXPECT_EQ(spot.spotFalloff, SpotFalloff::Cone);
  EXPECT_EQ(spot.innerConeAngle, 0.2);
  EXPECT_EQ(spot.outerConeAngle, 0.6);
}

TEST(GltfLights, SpotWithoutAnglesTakesTheSpecificationsDefaults) {
  const std::string lights =
      R"(, "extensionsUsed": ["KHR_lights_punctual"], "extensions": {"KHR_lights_punctual":
      {"lights": [{"type": "spot", "spot": {}}, {"type": "spot", "spot": {"outerConeAngle": 1}}]}})";
  const std::string nodes = R"([{"mesh": 0}, {"extensions": {"KHR_lights_punctual": {"light": 0}}},
          {"extensions": {"KHR_lights_punctual": {"light": 1}}}])";
  const GltfAsset a =
      withNodes("spot_defaults", nodes, lights + R"(, "scenes": [{"nodes": [0, 1, 2]}])");
  ASSERT_EQ(a.lights.size(), 2u);
  // innerConeAngle 0 and outerConeAngle pi/4 (tinygltf writes pi/4 to 10 digits).
  EXPECT_EQ(a.lights[0].spotFalloff, SpotFalloff::Cone);
  EXPECT_EQ(a.lights[0].innerConeAngle, 0.0);
  EXPECT_NEAR(a.lights[0].outerConeAngle, kPi / 4.0, 1e-10);
  EXPECT_EQ(a.lights[1].innerConeAngle, 0.0);
  EXPECT_EQ(a.lights[1].outerConeAngle, 1.0);
}

TEST(GltfLights, SpotConesOutsideTheSpecificationsRangeAreRefused) {
  const auto spot = [](const std::string& angles) {
    const std::string lights =
        R"(, "extensionsUsed": ["KHR_lights_punctual"], "extensions": {"KHR_lights_punctual":
        {"lights": [{"type": "spot", "spot": )" +
        angles + "}]}}";
    return errorOf([&] {
      withNodes("spot_range",
                R"([{"mesh": 0}, {"extensions": {"KHR_lights_punctual": {"light": 0}}}])",
                lights + R"(, "scenes": [{"nodes": [0, 1]}])");
    });
  };
  EXPECT_TRUE(contains(spot(R"({"innerConeAngle": 0.75, "outerConeAngle": 0.25})"),
                       "KHR_lights_punctual light 0: spot angles need 0 <= innerConeAngle < "
                       "outerConeAngle <= pi/2, got 0.75 and 0.25"));
  EXPECT_TRUE(contains(spot(R"({"outerConeAngle": 2})"), "got 0 and 2"));
}

// ---- materials ----

TEST(GltfMaterials, FactorsModesAndMaps) {
  Model m;
  const int p = m.data(std::vector<float>{0, 0, 0, 1, 0, 0, 0, 1, 0}, kFloat, "VEC3", 3);
  const int logo = m.view(std::vector<std::uint8_t>{0x89, 'P', 'N', 'G', 1, 2, 3, 4});
  const std::string png = base64({0x89, 'P', 'N', 'G', 9, 9});
  const std::string rest =
      oneMesh(R"({"attributes": {"POSITION": )" + std::to_string(p) + R"(}, "material": 0},
      {"attributes": {"POSITION": )" +
              std::to_string(p) + R"(}, "material": 1},
      {"attributes": {"POSITION": )" +
              std::to_string(p) + "}}") +
      R"(,
    "extensionsUsed": ["KHR_texture_transform", "KHR_materials_emissive_strength"],
    "materials": [{"name": "painted",
        "pbrMetallicRoughness": {"baseColorFactor": [0.5, 0.25, 0.125, 1], "metallicFactor": 0.3, "roughnessFactor": 0.6,
            "baseColorTexture": {"index": 0, "extensions": {"KHR_texture_transform":
                {"offset": [0.1, 0.2], "rotation": 0.3, "scale": [2, 3]}}},
            "metallicRoughnessTexture": {"index": 1}},
        "normalTexture": {"index": 1, "scale": 0.7},
        "occlusionTexture": {"index": 2, "strength": 0.25},
        "emissiveTexture": {"index": 0, "texCoord": 1}, "emissiveFactor": [1, 0.5, 0],
        "extensions": {"KHR_materials_emissive_strength": {"emissiveStrength": 2}},
        "alphaMode": "MASK", "alphaCutoff": 0.3, "doubleSided": true},
      {"alphaMode": "BLEND"}],
    "samplers": [{"wrapS": 33071, "wrapT": 33648}],
    "textures": [{"source": 0, "sampler": 0}, {"source": 1}, {"source": 2}],
    "images": [{"uri": "data:image/png;base64,)" +
      png + R"(", "name": "logo"},
               {"bufferView": )" +
      std::to_string(logo) + R"(, "mimeType": "image/png"},
               {"uri": "tex%20file.png"}])";
  const fs::path dir = freshDir("materials");
  writeFile(dir / "tex file.png", "not decoded here");
  writeFile(dir / "model.gltf", m.json(rest));
  const std::string path = (dir / "model.gltf").string();
  const GltfAsset a = loadGltf(path);
  ASSERT_EQ(a.materials.size(), 3u);  // the file's two and the default
  const MaterialDesc& d = a.materials[0];
  EXPECT_EQ(d.name, "painted");
  EXPECT_EQ(d.model, BrdfModel::MetallicRoughness);
  EXPECT_EQ(d.diffuse, Color(0.5, 0.25, 0.125));
  EXPECT_EQ(d.metallic, 0.3);
  EXPECT_EQ(d.roughness, 0.6);
  EXPECT_EQ(d.emission, Color(2, 1, 0));  // emissiveFactor x emissiveStrength
  EXPECT_EQ(d.alphaMode, AlphaMode::Mask);
  EXPECT_EQ(d.alphaCutoff, 0.3);
  EXPECT_TRUE(d.doubleSided);
  // The factors reach shading as they are: the glTF BRDF by default, with metallic and
  // alpha = r^2 (docs/gltf.md, "Materials")...
  EXPECT_EQ(d.metallicRoughnessBrdf, MetallicRoughnessBrdf::Gltf);
  const brdf::MaterialPoint gltf = unmapped(d);
  EXPECT_EQ(gltf.model, brdf::kModelGltfMetallicRoughness);
  EXPECT_NEAR(gltf.metallic, 0.3, kTol);
  EXPECT_NEAR(gltf.alpha, 0.36, kTol);
  // ... or the book mapping, which gives m = max(r^2, 0.01), S = mix(0.04, D, metallic),
  // k = 0.5 (1 - metallic). One or two roundings each.
  MaterialDesc book = d;
  book.metallicRoughnessBrdf = MetallicRoughnessBrdf::Book;
  const brdf::MaterialPoint shaded = unmapped(book);
  EXPECT_EQ(shaded.model, brdf::kModelCookTorrance);
  EXPECT_NEAR(shaded.mx, 0.36, kTol);
  EXPECT_EQ(shaded.my, shaded.mx);
  expectNear(shaded.specular, Color(0.04) + 0.3 * (Color(0.5, 0.25, 0.125) - Color(0.04)));
  EXPECT_NEAR(shaded.k, 0.35, kTol);

  ASSERT_TRUE(d.diffuseMap);
  EXPECT_EQ(d.diffuseMap->encoding, TextureEncoding::SRGB);
  EXPECT_EQ(d.diffuseMap->wrapS, TextureWrap::ClampToEdge);
  EXPECT_EQ(d.diffuseMap->wrapT, TextureWrap::MirroredRepeat);
  EXPECT_EQ(d.diffuseMap->offset, Vec2(0.1, 0.2));
  EXPECT_EQ(d.diffuseMap->rotation, 0.3);
  EXPECT_EQ(d.diffuseMap->scale, Vec2(2, 3));
  EXPECT_EQ(d.diffuseMap->where, path + ": material 0 baseColorTexture");
  const TextureSource& embedded = d.diffuseMap->source;
  ASSERT_TRUE(embedded.bytes);
  EXPECT_EQ(*embedded.bytes, (std::vector<std::uint8_t>{0x89, 'P', 'N', 'G', 9, 9}));
  EXPECT_EQ(embedded.mimeType, "image/png");
  EXPECT_EQ(embedded.label, path + ": image 0 (logo)");
  EXPECT_TRUE(embedded.path.empty());

  ASSERT_TRUE(d.roughnessMap);
  EXPECT_EQ(d.roughnessMap->encoding, TextureEncoding::Linear);
  EXPECT_EQ(d.roughnessMap->wrapS, TextureWrap::Repeat);  // no sampler: REPEAT
  ASSERT_TRUE(d.roughnessMap->source.bytes);
  EXPECT_EQ(*d.roughnessMap->source.bytes,
            (std::vector<std::uint8_t>{0x89, 'P', 'N', 'G', 1, 2, 3, 4}));
  EXPECT_EQ(d.roughnessMap->source.label, path + ": image 1");
  ASSERT_TRUE(d.normalMap);
  EXPECT_EQ(d.normalMap->source.bytes.get(),
            d.roughnessMap->source.bytes.get());  // one copy per image
  EXPECT_EQ(d.normalScale, 0.7);
  ASSERT_TRUE(d.occlusionMap);
  EXPECT_EQ(d.occlusionMap->source.path,
            fs::weakly_canonical(dir / "tex file.png").string());  // %20 decoded
  EXPECT_EQ(d.occlusionStrength, 0.25);  // 1 + strength (R - 1) on the ambient term
  EXPECT_EQ(shadingFactors(d).occlusionStrength, 0.25);
  EXPECT_EQ(a.materials[1].occlusionStrength, 1.0);  // no occlusionTexture
  EXPECT_FALSE(d.emissionMap);                       // TEXCOORD_1 is not read
  EXPECT_TRUE(said(
      a,
      "material 0 emissiveTexture: uses TEXCOORD_1; only TEXCOORD_0 is read, the map is dropped"));

  const MaterialDesc& blend = a.materials[1];
  EXPECT_EQ(blend.alphaMode, AlphaMode::Blend);    // kept: both pipelines blend it
  EXPECT_EQ(blend.alpha, 1.0);                     // baseColorFactor's default alpha
  EXPECT_FALSE(blend.doubleSided);                 // glTF's default
  EXPECT_FALSE(said(a, "material 1: alphaMode"));  // no warning any more

  // glTF's default material (3.9.6) for the primitive without one.
  const MaterialDesc& fallback = a.materials[2];
  EXPECT_EQ(a.objects[2].material, 2u);
  EXPECT_EQ(fallback.name, "default");
  EXPECT_EQ(fallback.diffuse, Color(1.0));
  EXPECT_EQ(fallback.metallic, 1.0);
  EXPECT_EQ(fallback.roughness, 1.0);
  EXPECT_EQ(fallback.metallicRoughnessBrdf, MetallicRoughnessBrdf::Gltf);
  EXPECT_EQ(unmapped(fallback).metallic, 1.0);
  EXPECT_EQ(unmapped(fallback).alpha, 1.0);
  MaterialDesc bookFallback = fallback;
  bookFallback.metallicRoughnessBrdf = MetallicRoughnessBrdf::Book;
  EXPECT_EQ(unmapped(bookFallback).mx, 1.0);
  EXPECT_EQ(unmapped(bookFallback).k, 0.0);
}

// ---- whole scenes ----

TEST(GltfScene, DefaultCameraFramesTheBoundingSphere) {
  Model m;
  const int p = m.data(std::vector<float>{-1, -1, -1, 1, -1, -1, 1, 1, 1}, kFloat, "VEC3", 3);
  const fs::path path = freshDir("default-camera") / "model.glb";
  writeFile(path,
            glb(m.json(oneMesh(R"({"attributes": {"POSITION": )" + std::to_string(p) + "}}")), {}));
  const SceneDesc s = loadGltfScene(path.string());
  // The box [-1, 1]^3: centre 0, radius sqrt 3; at d = r / sin(22.5 deg) the sphere fills the
  // 45-degree vertical field of view.
  const double r = std::sqrt(3.0), d = r / std::sin(22.5 * kPi / 180.0);
  EXPECT_EQ(s.camera.projection, Projection::Perspective);
  expectNear(s.camera.eye, d * glm::normalize(Vec3(0, 0.5, 1)));  // in front, 26.6 degrees up
  expectNear(s.camera.lookAt, Vec3(0, 0, 0));
  EXPECT_EQ(s.camera.up, Vec3(0, 1, 0));
  ASSERT_TRUE(s.camera.verticalFov);
  EXPECT_NEAR(*s.camera.verticalFov, kPi / 4.0, kTol);
  EXPECT_NEAR(s.camera.horizontalFov, 2.0 * std::atan(std::tan(kPi / 8.0) * 640.0 / 480.0), kTol);
  EXPECT_NEAR(s.camera.nearPlane, 0.5 * (d - r), kTol);
  EXPECT_NEAR(s.camera.farPlane, 2.0 * (d + r), kTol);
  // One directional light from above left of the viewer, and an ambient term.
  ASSERT_EQ(s.lights.size(), 1u);
  EXPECT_EQ(s.lights[0].type, LightType::Directional);
  expectNear(s.lights[0].direction, glm::normalize(Vec3(0.5, -0.5, -1.0)));
  EXPECT_EQ(s.ambient, Color(0.1));
  EXPECT_EQ(s.objects.size(), 1u);
  EXPECT_EQ(s.sourceFile, path.string());
}

}  // namespace
}  // namespace crossray
