// What the exporters share (export/export_common.hpp), and how each target writes names no
// file format may take raw: quotes, backslashes, newlines and non-ASCII letters.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <nlohmann/json.hpp>
#include <string>
#include <utility>

#include "export/export.hpp"
#include "export/export_common.hpp"
#include "export/pbrt_syntax.hpp"
#include "math/errors.hpp"
#include "scene/scene_loader.hpp"

namespace crossray {
namespace {

bool contains(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

ExportResult exportYaml(const std::string& yaml, ExportFormat format, const std::string& name) {
  return exportScene(loadSceneFromString(yaml, "test.yaml"), format, name, ExportOptions{});
}

TEST(ExportCommon, ExactNumberIsTheShortestRoundTrip) {
  EXPECT_EQ(exactNumber(0.1), "0.1");
  EXPECT_EQ(exactNumber(-0.0), "0");
  EXPECT_EQ(exactNumber(1.0 / 3.0), "0.3333333333333333");
  EXPECT_EQ(std::stod(exactNumber(kPi)), kPi);
  EXPECT_THROW(exactNumber(std::numeric_limits<double>::quiet_NaN()), InputError);
  EXPECT_THROW(exactNumber(std::numeric_limits<double>::infinity()), InputError);
  EXPECT_EQ(noteNumber(0.218217890235992), "0.218218");
  EXPECT_EQ(noteTriple(Vec3(1.0, 0.0, 0.25)), "(1, 0, 0.25)");
}

const char* kNamedScene = R"(
camera: {eye: [0, 0, 6], look_at: [0, 0, 0], up: [0, 1, 0]}
lights:
  - {type: point, name: "k\"ey\\", position: [0, 4, 4], color: 1, attenuation: [1, 0, 0.5]}
materials:
  "gl\u00e4s \"x\"\nWorldEnd": {diffuse: [0.5, 0.5, 0.5]}
objects:
  - {shape: torus, name: "ring\nAttributeEnd \"", major_radius: 1, minor_radius: 0.25,
     material: "gl\u00e4s \"x\"\nWorldEnd", tessellation: 2}
)";

TEST(ExportCommon, LabelsAreOneLineWithIdShapeAndName) {
  const SceneDesc scene = loadSceneFromString(kNamedScene, "test.yaml");
  EXPECT_EQ(objectLabel(scene, 0), "object 1 (torus 'ring AttributeEnd \"')");
  EXPECT_EQ(lightLabel(scene, 0), "light 1 (point 'k\"ey\\')");
  EXPECT_EQ(materialLabel(scene.materials[0]), "material 'gl\u00e4s \"x\" WorldEnd'");
}

TEST(ExportCommon, AttenuationIsExactForInverseSquareElseMatchedAtLookAt) {
  SceneDesc scene = loadSceneFromString(kNamedScene, "test.yaml");
  ExportApproximations notes(false);
  LightDesc light = scene.lights[0];
  light.attenuation = Vec3(0.0, 0.0, 0.5);
  EXPECT_EQ(inverseSquareScale(scene, light, "l", "glTF lights", notes), 2.0);
  EXPECT_TRUE(notes.notes().empty());
  // d = |look_at - position| = |(0, -4, -4)| = 4 sqrt(2): d^2 / (1 + 0.5 d^2) = 32 / 17.
  light.attenuation = Vec3(1.0, 0.0, 0.5);
  EXPECT_DOUBLE_EQ(inverseSquareScale(scene, light, "l", "glTF lights", notes), 32.0 / 17.0);
  ASSERT_EQ(notes.notes().size(), 1u);
  EXPECT_EQ(notes.notes()[0],
            "l: attenuation (1, 0, 0.5) written as inverse-square, equal at distance 5.65685 "
            "(the light to camera.look_at; glTF lights have no constant or linear term)");
  // cos^2 falls to 1/2 at 45 degrees (7.4).
  EXPECT_DOUBLE_EQ(spotExponentAngle(2.0, 0.5), kPi / 4.0);
}

TEST(ExportCommon, AnOverflowingLightIsAnErrorNotANaN) {
  // d^2 overflows: the matched intensity would be inf / inf.
  const std::string yaml = R"(
camera: {eye: [0, 0, 6], look_at: [0, 0, 0], up: [0, 1, 0]}
lights: [{type: point, position: [1e200, 0, 0], color: 1, attenuation: [1, 0, 1]}]
objects: [{shape: sphere}]
)";
  for (const ExportFormat format :
       {ExportFormat::Mitsuba, ExportFormat::Pbrt, ExportFormat::Gltf}) {
    EXPECT_THROW(exportYaml(yaml, format, "out"), InputError) << exportFormatName(format);
  }
}

TEST(ExportCommon, PbrtStringsAreEscapedAndCommentsOneLine) {
  const std::string text = exportYaml(kNamedScene, ExportFormat::Pbrt, "a.pbrt").files[0].bytes;
  EXPECT_TRUE(contains(text, "\n# object 1 (torus 'ring AttributeEnd \"')\n")) << text;
  EXPECT_TRUE(contains(text, "NamedMaterial \"gl\u00e4s \\\"x\\\"\\nWorldEnd\"\n")) << text;
  const pbrt_syntax::Parsed parsed = pbrt_syntax::parse(text);
  EXPECT_TRUE(parsed.errors.empty()) << parsed.errors.front();
}

TEST(ExportCommon, MitsubaAttributesAndCommentsHoldAnyName) {
  const ExportResult result = exportYaml(kNamedScene, ExportFormat::Mitsuba, "a&\"b\".xml");
  const std::string& xml = result.files[0].bytes;
  // The torus's PLY file, named after the main file, in an attribute; names in comments.
  EXPECT_TRUE(contains(xml, "value=\"a&amp;&quot;b&quot;_meshes/1_torus.ply\"")) << xml;
  EXPECT_EQ(result.files[1].name, "a&\"b\"_meshes/1_torus.ply");
  EXPECT_TRUE(contains(xml, "<!-- object 1 (torus 'ring AttributeEnd \"') -->")) << xml;
  EXPECT_TRUE(contains(xml, "<!-- material gl__s \"x\"_WorldEnd -->")) << xml;
}

TEST(ExportCommon, PovRayCommentsAreOneLine) {
  const std::string text = exportYaml(kNamedScene, ExportFormat::PovRay, "a.pov").files[0].bytes;
  EXPECT_TRUE(contains(text, "\n// object 1 'ring AttributeEnd \"'\ntorus {")) << text;
  EXPECT_TRUE(contains(text, "\n// light 1 'k\"ey\\'\nlight_source {")) << text;
}

TEST(ExportCommon, GltfNamesAreJsonStrings) {
  const std::string text = exportYaml(kNamedScene, ExportFormat::Gltf, "a.gltf").files[0].bytes;
  const nlohmann::json doc = nlohmann::json::parse(text);
  EXPECT_EQ(doc["nodes"][0]["name"], "ring\nAttributeEnd \"");
  EXPECT_EQ(doc["materials"][0]["name"], "gl\u00e4s \"x\"\nWorldEnd");
}

// A glTF model's metallic-roughness materials: every target names the BRDF crossray shades them
// with; the glTF BRDF's diffuse is R/pi already, so lights carry no pi for a scene of such
// materials only, and a material that is then pi times too bright says so.
std::string gltfScene(const std::string& brdf, bool withSphere) {
  std::string yaml = R"(
camera: {eye: [0, 3, 3], look_at: [0, 0, 0], up: [0, 1, 0]}
lights:
  - {type: point, name: key, position: [1, 2, 1], color: 3, attenuation: [0, 0, 1]}
objects:
  - gltf: )" + std::string(CROSSRAY_SOURCE_DIR) +
                     "/scenes/models/normal_tiles.gltf\n";
  if (!brdf.empty()) yaml += "    metallic_roughness_brdf: " + brdf + "\n";
  if (withSphere) yaml += "  - {shape: sphere, radius: 0.5}\n";
  return yaml;
}

std::string notesOf(const std::string& yaml, ExportFormat format, const std::string& name) {
  std::string all;
  for (const std::string& note : exportYaml(yaml, format, name).approximations) all += note + "\n";
  return all;
}

TEST(ExportCommon, MetallicRoughnessNotesNameTheBrdfAndTheLightScale) {
  const std::string only = gltfScene("", false);
  EXPECT_EQ(lambertLightScale(loadSceneFromString(only, "test.yaml")), 1.0);
  EXPECT_EQ(lambertLightScale(loadSceneFromString(gltfScene("", true), "test.yaml")), kPi);
  EXPECT_EQ(lambertLightScale(loadSceneFromString(gltfScene("book", false), "test.yaml")), kPi);
  const std::pair<ExportFormat, const char*> targets[] = {
      {ExportFormat::Mitsuba, "Mitsuba's principled BSDF"},
      {ExportFormat::Pbrt, "pbrt's coateddiffuse with alpha roughness^2 (metallic 0)"},
      {ExportFormat::PovRay, "Blinn's specular with exponent"}};
  for (const auto& [format, how] : targets) {
    const std::string name = format == ExportFormat::Mitsuba ? "a.xml"
                             : format == ExportFormat::Pbrt  ? "a.pbrt"
                                                             : "a.pov";
    std::string notes = notesOf(only, format, name);
    EXPECT_TRUE(
        contains(notes, "glTF metallic-roughness (the glTF BRDF) written as " + std::string(how)))
        << notes;
    EXPECT_FALSE(contains(notes, "pi times brighter")) << notes;
    notes = notesOf(gltfScene("", true), format, name);
    EXPECT_TRUE(contains(notes,
                         "the lights carry pi for the other materials' book Lambert term, "
                         "so its diffuse is pi times brighter than crossray's"))
        << notes;
    notes = notesOf(gltfScene("book", false), format, name);
    EXPECT_TRUE(contains(notes,
                         "glTF metallic-roughness (the book's Cook-Torrance mapping) "
                         "written as " +
                             std::string(how)))
        << notes;
  }
  // glTF's own material is exact for the glTF BRDF; the book mapping is what viewers lack.
  EXPECT_FALSE(contains(notesOf(only, ExportFormat::Gltf, "a.gltf"), "metallic-roughness"));
  EXPECT_TRUE(contains(notesOf(gltfScene("book", false), ExportFormat::Gltf, "a.gltf"),
                       "glTF metallic-roughness (the book's Cook-Torrance mapping) written as "
                       "glTF's own"));
}

}  // namespace
}  // namespace crossray
