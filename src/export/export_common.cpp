#include "export/export_common.hpp"

#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>
#include <sstream>

#include "math/errors.hpp"
#include "math/memory_budget.hpp"
#include "scene/raster_tessellation.hpp"

namespace crossray {

namespace {

std::string labelled(std::string_view what, std::size_t index, std::string_view kind,
                     const std::string& name) {
  std::string label(what);
  label.append(" ").append(std::to_string(index + 1)).append(" (").append(kind);
  if (!name.empty()) label.append(" '").append(oneLine(name)).append("'");
  return label.append(")");
}

std::string_view lightTypeName(LightType type) {
  switch (type) {
    case LightType::Directional: return "directional";
    case LightType::Point: return "point";
    case LightType::Spot: return "spot";
  }
  return "light";
}

}  // namespace

std::string oneLine(const std::string& name) {
  std::string text = name;
  for (char& c : text) {
    if (static_cast<unsigned char>(c) < 0x20 || c == 0x7f) c = ' ';
  }
  return text;
}

double finiteNumber(double value) {
  if (!std::isfinite(value)) {
    throw InputError("export: the scene gives a number that is not finite (" + noteNumber(value) +
                     "), which no target can hold: are its values too large?");
  }
  return value;
}

std::string exactNumber(double value) {
  if (finiteNumber(value) == 0.0) return "0";  // no "-0"
  std::array<char, 32> buffer{};
  const auto result = std::to_chars(buffer.data(), buffer.data() + buffer.size(), value);
  return std::string(buffer.data(), result.ptr);
}

std::string noteNumber(double value) {
  std::ostringstream out;
  out << value;
  return out.str();
}

std::string noteTriple(const Vec3& v) {
  std::string text = "(";
  text.append(noteNumber(v.x)).append(", ").append(noteNumber(v.y)).append(", ");
  return text.append(noteNumber(v.z)).append(")");
}

double maxComponent(const Vec3& v) { return std::max({v.x, v.y, v.z}); }

std::string objectLabel(const SceneDesc& scene, std::size_t index) {
  const ObjectDesc& object = scene.objects[index];
  const std::string kind = object.mesh ? "mesh" : std::string(object.shape->typeName());
  return labelled("object", index, kind, object.name);
}

std::string lightLabel(const SceneDesc& scene, std::size_t index) {
  const LightDesc& light = scene.lights[index];
  return labelled("light", index, lightTypeName(light.type), light.name);
}

std::string materialLabel(const MaterialDesc& material) {
  return std::string("material '").append(oneLine(material.name)).append("'");
}

std::vector<bool> usedMaterials(const SceneDesc& scene) {
  std::vector<bool> used(scene.materials.size(), false);
  for (const ObjectDesc& object : scene.objects) used[object.material] = true;
  return used;
}

bool usesGltfBrdf(const MaterialDesc& material) {
  return material.model == BrdfModel::MetallicRoughness &&
         material.metallicRoughnessBrdf == MetallicRoughnessBrdf::Gltf;
}

double lambertLightScale(const SceneDesc& scene) {
  if (scene.settings.lambert != LambertNormalization::Book) return 1.0;
  const std::vector<bool> used = usedMaterials(scene);
  bool anyUsed = false;
  for (std::size_t i = 0; i < used.size(); ++i) {
    if (!used[i]) continue;
    if (!usesGltfBrdf(scene.materials[i])) return kPi;
    anyUsed = true;
  }
  return anyUsed ? 1.0 : kPi;
}

void noteMetallicRoughness(const SceneDesc& scene, const MaterialDesc& material,
                           const std::string& how, ExportApproximations& approximations) {
  const bool gltf = usesGltfBrdf(material);
  std::string note = materialLabel(material) + ": glTF metallic-roughness (" +
                     (gltf ? "the glTF BRDF" : "the book's Cook-Torrance mapping") +
                     ") written as " + how;
  if (gltf && lambertLightScale(scene) != 1.0) {
    note +=
        "; the lights carry pi for the other materials' book Lambert term, so its diffuse "
        "is pi times brighter than crossray's";
  }
  approximations.note(note);
}

double inverseSquareScale(const SceneDesc& scene, const LightDesc& light, const std::string& label,
                          std::string_view lights, ExportApproximations& approximations) {
  const Vec3& k = light.attenuation;
  if (k.x == 0.0 && k.y == 0.0) return 1.0 / k.z;  // C0 / (kq d^2) = (C0 / kq) / d^2
  double d = glm::length(scene.camera.lookAt - light.position);
  if (!(d > 0.0)) d = 1.0;
  approximations.note(label + ": attenuation " + noteTriple(k) +
                      " written as inverse-square, equal at distance " + noteNumber(d) +
                      " (the light to camera.look_at; " + std::string(lights) +
                      " have no constant or linear term)");
  return finiteNumber(d * d / (k.x + k.y * d + k.z * d * d));
}

TriangleMesh ExportTessellations::tessellate(const SceneDesc& scene, const ObjectDesc& object,
                                             int level, const std::string& label) {
  TriangleMesh mesh = rasterTessellation(scene, object, level);
  // Each mesh in double precision (positions, normals, tangents, uvs: 88 bytes a vertex, 12 a
  // triangle) and its copy in the file: as text up to some 128 bytes a vertex and 40 a triangle.
  bytes_ += 216.0 * double(mesh.positions.size()) + 52.0 * double(mesh.triangles.size());
  checkMemoryBudget(bytes_, "the export's tessellated meshes up to " + label);
  return mesh;
}

double spotExponentAngle(double exponent, double level) {
  return std::acos(std::pow(level, 1.0 / exponent));
}

}  // namespace crossray
