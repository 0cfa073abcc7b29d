// The POV-Ray exporter's text: specific lines for specific scenes (docs/export.md, "POV-Ray
// 3.7"). The peer tests (tests/peers/povray_*.py) render what it writes.
#include <gtest/gtest.h>

#include <string>

#include "export/export.hpp"
#include "math/errors.hpp"
#include "scene/scene_loader.hpp"

namespace crossray {
namespace {

std::string exportText(const std::string& yaml, ExportOptions options = {}) {
  const SceneDesc scene = loadSceneFromString(yaml, "test.yaml");
  const ExportResult result = exportScene(scene, ExportFormat::PovRay, "test.pov", options);
  EXPECT_EQ(result.files.size(), 1u);
  return result.files.at(0).bytes;
}

bool contains(const std::string& text, const std::string& line) {
  return text.find(line) != std::string::npos;
}

TEST(PovRayExport, TranslatedSphereIsMirroredInZ) {
  const std::string text = exportText(
      "objects: [{name: ball, shape: sphere, radius: 2, transform: [translate: [1, 2, 3]]}]");
  EXPECT_TRUE(contains(text, "// object 1 'ball'\nsphere { <0, 0, 0>, 2\n")) << text;
  // F M with F = diag(1, 1, -1): the z column and the z translation negated.
  EXPECT_TRUE(contains(text, "  matrix <1, 0, 0, 0, 1, 0, 0, 0, -1, 1, 2, -3>\n}\n")) << text;
}

TEST(PovRayExport, CameraAngleIsTheHorizontalFieldOfView) {
  const std::string text = exportText(
      "camera: {eye: [1, 2, 5], look_at: [0, 1, 0], horizontal_fov: 50}\n"
      "film: {width: 200, height: 100}\n");
  EXPECT_TRUE(contains(text,
                       "  perspective\n  location <1, 2, -5>\n  right x * 2\n  up y\n"
                       "  sky <0, 1, 0>\n  angle 50\n  look_at <0, 1, 0>\n"))
      << text;
}

TEST(PovRayExport, OrthographicCameraCarriesTheViewRectangle) {
  const std::string text = exportText(
      "camera: {projection: orthographic, ortho_width: 4}\nfilm: {width: 100, height: 50}\n");
  EXPECT_TRUE(contains(text, "  orthographic\n  location <0, 0, -5>\n  right x * 4\n  up y * 2\n"))
      << text;
}

TEST(PovRayExport, BlinnPhongRoughnessIsOneOverTheExponent) {
  const std::string text = exportText(
      "materials: {m: {diffuse: [0.5, 0.25, 1], specular: 0.5, shininess: 4}}\n"
      "objects: [{shape: sphere, material: m}]\nambient: 0.125\n");
  EXPECT_TRUE(contains(text, "  ambient_light rgb <0.125, 0.125, 0.125>\n")) << text;
  EXPECT_TRUE(contains(text, "    pigment { rgb <0.5, 0.25, 1> }\n")) << text;
  EXPECT_TRUE(contains(text,
                       "      ambient 1 diffuse 1 brilliance 1\n"
                       "      specular 0.5 roughness 0.25\n"))
      << text;
}

TEST(PovRayExport, EmissionOfABlackDiffuseIsThePigment) {
  ExportOptions strict;
  strict.strict = true;
  const std::string text = exportText(
      "materials: {lamp: {diffuse: 0, emission: [2, 1.5, 1]}}\n"
      "objects: [{shape: sphere, material: lamp}]\n",
      strict);
  EXPECT_TRUE(contains(text,
                       "    pigment { rgb <2, 1.5, 1> }\n    finish {\n"
                       "      ambient 0 diffuse 0 brilliance 1 emission rgb <1, 1, 1>\n"))
      << text;
}

TEST(PovRayExport, BoxCylinderConeTorusPrimitives) {
  const std::string text = exportText(
      "objects:\n"
      "  - {shape: box, size: [1, 2, 3]}\n"
      "  - {shape: cylinder, radius: 0.5, height: 2, capped: false}\n"
      "  - {shape: cone, radius: 0.5, height: 2}\n"
      "  - {shape: torus, major_radius: 1, minor_radius: 0.25}\n");
  EXPECT_TRUE(contains(text, "box { <0, 0, 0>, <1, 2, 3>\n")) << text;
  EXPECT_TRUE(contains(text, "cylinder { <0, 0, 0>, <0, 0, 2>, 0.5 open\n")) << text;
  EXPECT_TRUE(contains(text, "cone { <0, 0, 0>, 0.5, <0, 0, 2>, 0\n")) << text;
  // POV-Ray's torus is around y: y and z swapped, then mirrored in z.
  EXPECT_TRUE(contains(text, "torus { 1, 0.25\n")) << text;
  EXPECT_TRUE(contains(text, "  matrix <1, 0, 0, 0, 0, -1, 0, 1, 0, 0, 0, 0>\n")) << text;
}

TEST(PovRayExport, AttenuationWithOneTermIsExactFading) {
  ExportOptions strict;
  strict.strict = true;
  // 1 / (2 + 0.5 d^2) = 2 D^2 / (D^2 + d^2) / (2 kc) with D^2 = kc / kq = 4.
  const std::string text = exportText(
      "lights: [{type: point, position: [0, 0, 1], color: 1, attenuation: [2, 0, 0.5]}]\n", strict);
  EXPECT_TRUE(contains(text,
                       "  <0, 0, -1>, rgb <0.25, 0.25, 0.25>\n"
                       "  fade_distance 2 fade_power 2\n"))
      << text;
}

TEST(PovRayExport, BookSpotIsTightnessWithoutCone) {
  const std::string text = exportText(
      "lights: [{type: spot, position: [0, 1, 0], direction: [0, -1, 0], spot_exponent: 12}]\n");
  EXPECT_TRUE(contains(text,
                       "  spotlight point_at <0, 0, 0>\n"
                       "  radius 90 falloff 90 tightness 12\n"))
      << text;
}

TEST(PovRayExport, DirectionalLightIsParallelFromOutsideTheBounds) {
  // Bounds [-1, 1]^3: the centre 0, half the diagonal sqrt(3), the light 2 sqrt(3) + 1 away.
  const std::string text = exportText(
      "lights: [{type: directional, direction: [0, -1, 0], color: 0.5}]\n"
      "objects: [{shape: sphere}, {shape: box}]\n");
  EXPECT_TRUE(contains(text,
                       "  <0, 4.464101615137754, 0>, rgb <0.5, 0.5, 0.5>\n"
                       "  parallel point_at <0, 0, 0>\n"))
      << text;
}

TEST(PovRayExport, GlassIsFresnelReflectionAndInterior) {
  const std::string text = exportText(
      "materials: {g: {diffuse: 0, specular: 0.5, shininess: 100, transmission: 1, ior: 1.33},\n"
      "            p: {model: phong, specular: 0.25, shininess: 10}}\n"
      "objects: [{shape: sphere, material: g}, {shape: box, material: p}]\n");
  EXPECT_TRUE(contains(text, "    pigment { rgbt <0, 0, 0, 1> }\n")) << text;
  EXPECT_TRUE(contains(text,
                       "      specular 0.5 roughness 0.01\n"
                       "      reflection { 0, 1 fresnel on }\n      conserve_energy\n"
                       "    }\n  }\n  interior { ior 1.33 }\n"))
      << text;
  EXPECT_TRUE(contains(text, "      phong 0.25 phong_size 10\n")) << text;
}

TEST(PovRayExport, StrictRefusesCookTorrance) {
  ExportOptions strict;
  strict.strict = true;
  const std::string yaml =
      "materials: {metal: {model: cook_torrance, roughness: 0.2}}\n"
      "objects: [{shape: sphere, material: metal}]\n";
  EXPECT_THROW(exportText(yaml, strict), InputError);
  const SceneDesc scene = loadSceneFromString(yaml, "test.yaml");
  const ExportResult result = exportScene(scene, ExportFormat::PovRay, "test.pov", {});
  ASSERT_EQ(result.approximations.size(), 1u);
  EXPECT_EQ(result.approximations[0],
            "material 'metal': Cook-Torrance written as Blinn's specular with exponent 48 "
            "(POV-Ray has no microfacet model)");
}

TEST(PovRayExport, IdVariantWritesUnlitIdAndDistance) {
  ExportOptions ids;
  ids.variant = ExportVariant::Ids;
  const std::string text = exportText(
      "objects: [{shape: sphere}, {shape: sphere, transform: [translate: [3, 0, 0]]}]", ids);
  EXPECT_TRUE(contains(text, "#declare CrossrayDepthRange = 8;\n")) << text;
  EXPECT_TRUE(
      contains(text, "      color_map { [0 rgb <2 / 255, 0, 0>] [1 rgb <2 / 255, 1, 0>] }\n"))
      << text;
  EXPECT_TRUE(contains(text, "    finish { ambient 1 diffuse 0 }\n")) << text;
  EXPECT_FALSE(contains(text, "light_source")) << text;
}

}  // namespace
}  // namespace crossray
