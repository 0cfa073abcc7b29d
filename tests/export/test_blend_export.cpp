// alphaMode blend in each exporter (docs/export.md): glTF writes BLEND back, POV-Ray's transmit
// is 1 - alpha, Mitsuba's mask BSDF has opacity alpha, pbrt notes that it writes it opaque.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "export/export.hpp"
#include "scene/scene_loader.hpp"

namespace crossray {
namespace {

const char* const kBlendScene = R"(
render: {max_depth: 0}
materials:
  veil: {diffuse: [0.8, 0.4, 0.2], specular: 0, alpha_mode: blend, alpha: 0.25}
objects:
  - {shape: mesh, positions: [0, 0, 0, 1, 0, 0, 0, 1, 0], indices: [0, 1, 2], material: veil}
)";

ExportResult exportBlend(ExportFormat format, const std::string& name) {
  return exportScene(loadSceneFromString(kBlendScene, "blend.yaml"), format, name, {});
}

bool contains(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

bool noted(const ExportResult& r, const std::string& part) {
  for (const std::string& n : r.approximations)
    if (contains(n, part)) return true;
  return false;
}

TEST(BlendExport, GltfWritesAlphaModeBlendAndTheFactorsAlpha) {
  const ExportResult r = exportBlend(ExportFormat::Gltf, "blend.gltf");
  const nlohmann::json doc = nlohmann::json::parse(r.files.at(0).bytes);
  const nlohmann::json& m = doc.at("materials").at(0);
  EXPECT_EQ(m.at("alphaMode"), "BLEND");
  EXPECT_FALSE(m.contains("alphaCutoff"));
  EXPECT_EQ(m.at("pbrMetallicRoughness").at("baseColorFactor").at(3), 0.25);
}

TEST(BlendExport, PovRayTransmitIsOneMinusAlpha) {
  const ExportResult r = exportBlend(ExportFormat::PovRay, "blend.pov");
  const std::string& text = r.files.at(0).bytes;
  EXPECT_TRUE(contains(text, "pigment { rgbt <0.8, 0.4, 0.2, 0.75> }")) << text;
  EXPECT_TRUE(noted(r, "material 'veil': alphaMode blend written as transmit 0.75"));
}

TEST(BlendExport, MitsubaWrapsTheBsdfInAMaskOfOpacityAlpha) {
  const ExportResult r = exportBlend(ExportFormat::Mitsuba, "blend.xml");
  const std::string& xml = r.files.at(0).bytes;
  EXPECT_TRUE(contains(xml,
                       "<bsdf type=\"mask\" id=\"material_0\">\n"
                       "    <float name=\"opacity\" value=\"0.25\"/>\n"
                       "    <bsdf type=\"twosided\">\n"
                       "      <bsdf type=\"diffuse\">\n"))
      << xml;
  EXPECT_TRUE(noted(r, "material 'veil': alphaMode blend written as Mitsuba's mask BSDF"));
}

TEST(BlendExport, PbrtNotesTheBlendIsDropped) {
  const ExportResult r = exportBlend(ExportFormat::Pbrt, "blend.pbrt");
  EXPECT_TRUE(noted(r, "material 'veil': alphaMode blend dropped (written opaque"));
}

}  // namespace
}  // namespace crossray
