// The glTF exporter (docs/export.md, "glTF 2.0"): what it writes for known scenes, the GLB
// container's layout, and what crossray's own glTF importer reads back from it.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <nlohmann/json.hpp>
#include <string>

#include "export/export.hpp"
#include "math/errors.hpp"
#include "scene/gltf_loader.hpp"
#include "scene/scene_loader.hpp"

namespace crossray {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

fs::path freshDir(const std::string& name) {
  const fs::path dir = fs::path(CROSSRAY_BINARY_DIR) / "test-output" / "gltf_export" / name;
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

void writeFile(const fs::path& path, const std::string& bytes) {
  std::ofstream out(path, std::ios::binary);
  out.write(bytes.data(), std::streamsize(bytes.size()));
}

SceneDesc sceneFrom(const std::string& name, const std::string& yaml) {
  const fs::path dir = freshDir(name);
  writeFile(dir / "scene.yaml", yaml);
  return loadScene((dir / "scene.yaml").string());
}

// A sphere of radius 2 moved to x = 1, one spot with a cone, one point light with glTF's own
// inverse-square falloff, one directional light; colours above 1 to exercise the intensity.
const char* kSphereScene = R"(
camera: {eye: [0, 1, 6], look_at: [0, 0, 0], horizontal_fov: 60}
film: {width: 640, height: 480}
lights:
  - {type: spot, name: cone, position: [0, 5, 0], direction: [0, -1, 0.2],
     inner_cone_angle: 10, outer_cone_angle: 30, color: [3, 1.5, 0.25], attenuation: [0, 0, 1]}
  - {type: point, name: bulb, position: [2, 3, 4], color: 0.7, attenuation: [0, 0, 1]}
  - {type: directional, name: sun, direction: [-1, -2, -0.5], color: [0.5, 0.25, 1]}
materials:
  ball: {diffuse: [0.8, 0.2, 0.1], specular: 0.5, shininess: 62}
objects:
  - {name: ball, shape: sphere, radius: 2, material: ball, transform: [{translate: [1, 0, 0]}]}
)";

json mainJson(const ExportResult& result) { return json::parse(result.files.at(0).bytes); }

TEST(GltfExport, SphereMeshHasTheTessellationsVerticesAndExactBounds) {
  const SceneDesc scene = sceneFrom("sphere", kSphereScene);
  ExportOptions options;
  options.tessellationLevel = 4;
  const ExportResult result = exportScene(scene, ExportFormat::Gltf, "ball.gltf", options);
  ASSERT_EQ(result.files.size(), 2u);
  EXPECT_EQ(result.files[1].name, "ball.bin");
  const json doc = mainJson(result);
  ASSERT_EQ(doc["meshes"].size(), 1u);
  const json& primitive = doc["meshes"][0]["primitives"][0];
  const json& position = doc["accessors"][primitive["attributes"]["POSITION"].get<int>()];
  // Level 4: 4 x 4 = 16 segments around, 2 x 4 = 8 from pole to pole, a (16 + 1) x (8 + 1)
  // grid of vertices (the seam and the poles repeated, as Sphere::tessellate makes them).
  EXPECT_EQ(position["count"], 17 * 9);
  // Two triangles per grid cell, but for the 16 of each pole row that collapse to a point.
  EXPECT_EQ(doc["accessors"][primitive["indices"].get<int>()]["count"], 3 * (2 * 16 * 8 - 2 * 16));
  // The grid passes through (+-2, 0, 0), (0, +-2, 0) and the poles exactly: the bounds are the
  // sphere's own, in object space (the node's matrix moves it).
  EXPECT_EQ(position["min"], json::array({-2.0, -2.0, -2.0}));
  EXPECT_EQ(position["max"], json::array({2.0, 2.0, 2.0}));
  EXPECT_TRUE(primitive["attributes"].contains("NORMAL"));
  EXPECT_TRUE(primitive["attributes"].contains("TEXCOORD_0"));
  const json& node = doc["nodes"][doc["scenes"][0]["nodes"][0].get<int>()];
  EXPECT_EQ(node["name"], "ball");
  EXPECT_EQ(node["matrix"][12], 1.0);
  // Every buffer view starts 4-byte aligned and lies in the buffer.
  for (const json& view : doc["bufferViews"]) {
    EXPECT_EQ(view["byteOffset"].get<std::size_t>() % 4, 0u);
    EXPECT_LE(view["byteOffset"].get<std::size_t>() + view["byteLength"].get<std::size_t>(),
              result.files[1].bytes.size());
  }
  EXPECT_EQ(doc["buffers"][0]["byteLength"], result.files[1].bytes.size());
  EXPECT_EQ(doc["buffers"][0]["uri"], "ball.bin");
}

TEST(GltfExport, CameraAndLightsAreWrittenAsTheSpecificationAsks) {
  const SceneDesc scene = sceneFrom("camera", kSphereScene);
  const ExportResult result = exportScene(scene, ExportFormat::Gltf, "ball.gltf", {});
  const json doc = mainJson(result);
  const json& perspective = doc["cameras"][0]["perspective"];
  // A horizontal 60 degrees on a 4:3 film is 2 atan(tan(30 degrees) 3/4) vertically (5.28).
  EXPECT_DOUBLE_EQ(perspective["yfov"].get<double>(),
                   2.0 * std::atan(std::tan(30.0 * kPi / 180.0) * 0.75));
  EXPECT_DOUBLE_EQ(perspective["aspectRatio"].get<double>(), 640.0 / 480.0);
  EXPECT_EQ(perspective["znear"], scene.camera.nearPlane);
  EXPECT_EQ(perspective["zfar"], scene.camera.farPlane);
  const json& lights = doc["extensions"]["KHR_lights_punctual"]["lights"];
  ASSERT_EQ(lights.size(), 3u);
  EXPECT_EQ(lights[0]["type"], "spot");
  EXPECT_DOUBLE_EQ(lights[0]["spot"]["innerConeAngle"].get<double>(), 10.0 * kPi / 180.0);
  EXPECT_DOUBLE_EQ(lights[0]["spot"]["outerConeAngle"].get<double>(), 30.0 * kPi / 180.0);
  // The largest component 3 goes into the intensity as the next power of two, 4.
  EXPECT_EQ(lights[0]["intensity"], 4.0);
  EXPECT_EQ(lights[0]["color"], json::array({0.75, 0.375, 0.0625}));
  EXPECT_EQ(lights[1]["intensity"], 1.0);
  EXPECT_EQ(doc["extensionsUsed"], json::array({"KHR_lights_punctual"}));
  // Only the Blinn-Phong material is approximated: the lights and camera are exact.
  ASSERT_EQ(result.approximations.size(), 1u);
  EXPECT_NE(result.approximations[0].find("Blinn-Phong"), std::string::npos);
  // (2 / (62 + 2))^(1/4): Beckmann's m for the exponent 62, as the square root crossray's
  // metallic-roughness mapping squares.
  const json& pbr = doc["materials"][0]["pbrMetallicRoughness"];
  EXPECT_DOUBLE_EQ(pbr["roughnessFactor"].get<double>(), std::pow(2.0 / 64.0, 0.25));
  EXPECT_EQ(pbr["metallicFactor"], 0.0);
  EXPECT_EQ(pbr["baseColorFactor"], json::array({0.8, 0.2, 0.1, 1.0}));
}

TEST(GltfExport, StrictRefusesTheFirstApproximation) {
  const SceneDesc scene = sceneFrom("strict", kSphereScene);
  ExportOptions options;
  options.strict = true;
  try {
    exportScene(scene, ExportFormat::Gltf, "ball.gltf", options);
    FAIL() << "no InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("material 'ball': Blinn-Phong"), std::string::npos);
  }
}

TEST(GltfExport, ApproximatedLightsAreNoted) {
  const SceneDesc scene = sceneFrom("approximated", R"(
camera: {eye: [0, 0, 5], look_at: [0, 0, 0]}
lights:
  - {type: point, name: lamp, position: [0, 0, 4], attenuation: [1, 0, 0.25]}
  - {type: spot, name: book, position: [0, 3, 0], direction: [0, -1, 0], spot_exponent: 12}
objects:
  - {shape: sphere}
)");
  const ExportResult result = exportScene(scene, ExportFormat::Gltf, "a.gltf", {});
  const json lights = mainJson(result)["extensions"]["KHR_lights_punctual"]["lights"];
  // Matched at the look-at point, d = 4: 1 / (1 + 0.25 * 16) = 1/5 = C / 16, C = 3.2.
  EXPECT_DOUBLE_EQ(lights[0]["intensity"].get<double>() * lights[0]["color"][0].get<double>(), 3.2);
  // cos^12 falls to 0.9 at acos(0.9^(1/12)) and to 0.01 at acos(0.01^(1/12)).
  EXPECT_DOUBLE_EQ(lights[1]["spot"]["innerConeAngle"].get<double>(),
                   std::acos(std::pow(0.9, 1.0 / 12.0)));
  EXPECT_DOUBLE_EQ(lights[1]["spot"]["outerConeAngle"].get<double>(),
                   std::acos(std::pow(0.01, 1.0 / 12.0)));
  // The attenuation twice (the spot's default is kc = 1), the exponent, the default material.
  ASSERT_EQ(result.approximations.size(), 4u);
  // Objects (and their materials) are written first, then the camera and the lights.
  EXPECT_NE(
      result.approximations[1].find("light 1 (point 'lamp'): attenuation (1, 0, 0.25) written as "
                                    "inverse-square, equal at distance 4"),
      std::string::npos);
}

TEST(GltfExport, InstancesShareOneMesh) {
  const SceneDesc scene = sceneFrom("instances", R"(
definitions:
  ball: {shape: sphere, radius: 0.5}
objects:
  - {instance: ball, transform: [{translate: [-1, 0, 0]}]}
  - {instance: ball, transform: [{translate: [1, 0, 0]}]}
  - {instance: ball, transform: [{rotate: {axis: [0, 0, 1], angle: 30}}, {scale: [1, 2, 1]}]}
)");
  const json doc = mainJson(exportScene(scene, ExportFormat::Gltf, "i.gltf", {}));
  // The third is sheared (a scale after a rotation): no TRS matrix can place it, so its
  // vertices are written in world space, under a node without a matrix.
  ASSERT_EQ(doc["meshes"].size(), 2u);
  EXPECT_EQ(doc["nodes"][0]["mesh"], 0);
  EXPECT_EQ(doc["nodes"][1]["mesh"], 0);
  EXPECT_EQ(doc["nodes"][2]["mesh"], 1);
  EXPECT_FALSE(doc["nodes"][2].contains("matrix"));
}

std::uint32_t u32(const std::string& s, std::size_t at) {
  std::uint32_t v = 0;
  for (int k = 3; k >= 0; --k) v = v << 8 | std::uint8_t(s[at + std::size_t(k)]);
  return v;
}

TEST(GltfExport, GlbHasTheHeaderAndTwoPaddedChunks) {
  const SceneDesc scene = sceneFrom("glb", kSphereScene);
  const ExportResult result = exportScene(scene, ExportFormat::Glb, "ball.glb", {});
  ASSERT_EQ(result.files.size(), 1u);
  const std::string& glb = result.files[0].bytes;
  ASSERT_GE(glb.size(), 28u);
  EXPECT_EQ(glb.substr(0, 4), "glTF");
  EXPECT_EQ(u32(glb, 4), 2u);
  EXPECT_EQ(u32(glb, 8), glb.size());
  const std::uint32_t jsonLength = u32(glb, 12);
  EXPECT_EQ(glb.substr(16, 4), "JSON");
  EXPECT_EQ(jsonLength % 4, 0u);
  const std::string text = glb.substr(20, jsonLength);
  EXPECT_NE(text.back(), '\0');  // padded with spaces, which JSON ignores
  const json doc = json::parse(text);
  const std::size_t bin = 20 + jsonLength;
  const std::uint32_t binLength = u32(glb, bin);
  EXPECT_EQ(glb.substr(bin + 4, 4), std::string("BIN\0", 4));
  EXPECT_EQ(binLength % 4, 0u);
  EXPECT_EQ(bin + 8 + binLength, glb.size());
  EXPECT_EQ(doc["buffers"][0]["byteLength"], binLength);
  EXPECT_FALSE(doc["buffers"][0].contains("uri"));
  for (const json& view : doc["bufferViews"]) EXPECT_EQ(view["byteOffset"].get<int>() % 4, 0);
}

// The importer's camera and lights from an export are the scene's: the same eye, view
// direction, up, field of view and planes, and the same light colours, positions, directions
// and cones (directions to the last bit or two: the importer normalizes them again).
void expectRoundTrip(const SceneDesc& scene, ExportFormat format, const std::string& name) {
  const fs::path dir = freshDir("roundtrip_" + name);
  const ExportResult result = exportScene(scene, format, name, {});
  for (const ExportedFile& f : result.files) writeFile(dir / f.name, f.bytes);
  const SceneDesc back = loadGltfScene((dir / name).string());
  const CameraDesc &a = scene.camera, &b = back.camera;
  EXPECT_EQ(b.eye, a.eye);
  const Vec3 da = glm::normalize(a.lookAt - a.eye), db = glm::normalize(b.lookAt - b.eye);
  EXPECT_LT(glm::length(da - db), 1e-15);
  EXPECT_LT(
      glm::length(glm::normalize(glm::cross(da, a.up)) - glm::normalize(glm::cross(db, b.up))),
      1e-15);
  ASSERT_TRUE(b.verticalFov.has_value());
  EXPECT_DOUBLE_EQ(*b.verticalFov, 2.0 * std::atan(std::tan(30.0 * kPi / 180.0) * 0.75));
  EXPECT_DOUBLE_EQ(b.horizontalFov, a.horizontalFov);
  EXPECT_EQ(b.nearPlane, a.nearPlane);
  EXPECT_EQ(b.farPlane, a.farPlane);
  EXPECT_EQ(back.film.width, 640);
  EXPECT_EQ(back.film.height, 480);
  ASSERT_EQ(back.lights.size(), scene.lights.size());
  for (std::size_t i = 0; i < scene.lights.size(); ++i) {
    const LightDesc &l = scene.lights[i], &m = back.lights[i];
    SCOPED_TRACE(l.name);
    EXPECT_EQ(m.name, l.name);
    EXPECT_EQ(m.type, l.type);
    EXPECT_EQ(m.color, l.color);
    if (l.type != LightType::Directional) {
      EXPECT_EQ(m.position, l.position);
      EXPECT_EQ(m.attenuation, l.attenuation);
    }
    if (l.type != LightType::Point) { EXPECT_LT(glm::length(m.direction - l.direction), 1e-15); }
    if (l.type == LightType::Spot) {
      EXPECT_EQ(m.spotFalloff, SpotFalloff::Cone);
      EXPECT_EQ(m.innerConeAngle, l.innerConeAngle);
      EXPECT_EQ(m.outerConeAngle, l.outerConeAngle);
    }
  }
  ASSERT_EQ(back.objects.size(), 1u);
  EXPECT_EQ(back.objects[0].name, "ball");
  EXPECT_EQ(back.objects[0].objectToWorld.matrix(), scene.objects[0].objectToWorld.matrix());
}

TEST(GltfExport, ReimportGivesBackTheCameraAndLights) {
  const SceneDesc scene = sceneFrom("reimport", kSphereScene);
  expectRoundTrip(scene, ExportFormat::Gltf, "ball.gltf");
  expectRoundTrip(scene, ExportFormat::Glb, "ball.glb");
}

TEST(GltfExport, OrthographicCameraKeepsItsHalfSizes) {
  const SceneDesc scene = sceneFrom("ortho", R"(
camera: {projection: orthographic, eye: [0, 0, 5], look_at: [0, 0, 0], ortho_width: 6}
film: {width: 400, height: 200}
objects:
  - {shape: sphere}
)");
  const json doc = mainJson(exportScene(scene, ExportFormat::Gltf, "o.gltf", {}));
  const json& ortho = doc["cameras"][0]["orthographic"];
  EXPECT_EQ(ortho["xmag"], scene.camera.orthoHalfWidth);
  EXPECT_EQ(ortho["ymag"], scene.camera.orthoHalfWidth / 2.0);
}

// A PNG map is copied beside a .gltf and embedded in a .glb, its uv scale written as
// KHR_texture_transform; an emission above 1 keeps its value through the emissive strength.
TEST(GltfExport, MapsAreCopiedOrEmbeddedAndEmissionKeepsItsValue) {
  const std::string checker = std::string(CROSSRAY_SOURCE_DIR) + "/scenes/textures/checker.png";
  const SceneDesc scene = sceneFrom("maps", R"(
materials:
  lamp: {diffuse: 0.5, emission: [4, 2, 0.5],
         diffuse_map: {file: )" + checker + R"(, uv_scale: 12}}
objects:
  - {name: ball, shape: sphere, material: lamp}
)");
  const ExportResult gltf = exportScene(scene, ExportFormat::Gltf, "m.gltf", {});
  ASSERT_EQ(gltf.files.size(), 3u);
  EXPECT_EQ(gltf.files[2].name, "m_image0.png");
  std::ifstream in(checker, std::ios::binary);
  const std::string png((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_EQ(gltf.files[2].bytes, png);
  const json doc = mainJson(gltf);
  EXPECT_EQ(doc["images"][0]["uri"], "m_image0.png");
  const json& material = doc["materials"][0];
  EXPECT_EQ(material["emissiveFactor"], json::array({1.0, 0.5, 0.125}));
  EXPECT_EQ(material["extensions"]["KHR_materials_emissive_strength"]["emissiveStrength"], 4.0);
  EXPECT_EQ(material["pbrMetallicRoughness"]["baseColorTexture"]["extensions"]
                    ["KHR_texture_transform"]["scale"],
            json::array({12.0, 12.0}));
  EXPECT_EQ(doc["extensionsUsed"],
            json::array({"KHR_materials_emissive_strength", "KHR_texture_transform"}));

  const ExportResult glb = exportScene(scene, ExportFormat::Glb, "m.glb", {});
  ASSERT_EQ(glb.files.size(), 1u);
  const fs::path dir = freshDir("maps_glb");
  writeFile(dir / "m.glb", glb.files[0].bytes);
  const SceneDesc back = loadGltfScene((dir / "m.glb").string());
  ASSERT_EQ(back.materials.size(), 1u);
  EXPECT_EQ(back.materials[0].emission, Color(4.0, 2.0, 0.5));
  ASSERT_TRUE(back.materials[0].diffuseMap.has_value());
  ASSERT_TRUE(back.materials[0].diffuseMap->source.bytes);
  EXPECT_EQ(std::string(back.materials[0].diffuseMap->source.bytes->begin(),
                        back.materials[0].diffuseMap->source.bytes->end()),
            png);
  EXPECT_EQ(back.materials[0].diffuseMap->scale, Vec2(12.0));
}

// The approximate material mappings of docs/export.md's table.
TEST(GltfExport, CookTorranceMirrorAndGlassMapToMetallicRoughness) {
  const SceneDesc scene = sceneFrom("materials", R"(
materials:
  copper: {model: cook_torrance, diffuse: [0.4, 0.15, 0.08], specular: [0.95, 0.64, 0.54],
           roughness: 0.25}
  plastic: {model: cook_torrance, diffuse: [0.6, 0.1, 0.1], specular: 0.04, roughness: [0.1, 0.3]}
  mirror: {diffuse: 0.02, mirror: [0.9, 0.9, 0.92]}
  glass: {diffuse: 0, transmission: 1, ior: 1.33}
objects:
  - {shape: sphere, material: copper}
  - {shape: sphere, material: plastic}
  - {shape: sphere, material: mirror}
  - {shape: sphere, material: glass}
)");
  const json doc = mainJson(exportScene(scene, ExportFormat::Gltf, "m.gltf", {}));
  const json& m = doc["materials"];
  ASSERT_EQ(m.size(), 4u);
  // A metal (S brighter than D): its colour is S; roughness = sqrt(m).
  EXPECT_EQ(m[0]["pbrMetallicRoughness"]["baseColorFactor"], json::array({0.95, 0.64, 0.54, 1.0}));
  EXPECT_EQ(m[0]["pbrMetallicRoughness"]["metallicFactor"], 1.0);
  EXPECT_DOUBLE_EQ(m[0]["pbrMetallicRoughness"]["roughnessFactor"].get<double>(), 0.5);
  // A dielectric, anisotropic: the mean m = 0.2.
  EXPECT_EQ(m[1]["pbrMetallicRoughness"]["metallicFactor"], 0.0);
  EXPECT_DOUBLE_EQ(m[1]["pbrMetallicRoughness"]["roughnessFactor"].get<double>(), std::sqrt(0.2));
  // The mirror outweighs the diffuse colour: a smooth metal of the mirror's colour.
  EXPECT_EQ(m[2]["pbrMetallicRoughness"]["baseColorFactor"], json::array({0.9, 0.9, 0.92, 1.0}));
  EXPECT_EQ(m[2]["pbrMetallicRoughness"]["metallicFactor"], 1.0);
  EXPECT_EQ(m[2]["pbrMetallicRoughness"]["roughnessFactor"], 0.0);
  EXPECT_EQ(m[3]["extensions"]["KHR_materials_transmission"]["transmissionFactor"], 1.0);
  EXPECT_EQ(m[3]["extensions"]["KHR_materials_ior"]["ior"], 1.33);
  EXPECT_EQ(doc["extensionsUsed"],
            json::array({"KHR_materials_ior", "KHR_materials_transmission"}));
}

}  // namespace
}  // namespace crossray
