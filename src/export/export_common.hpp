#pragma once
// What every exporter needs the same way (docs/export.md): the text of numbers, the labels
// that name scene elements in approximation notes, and crossray's light terms restated for
// targets that lack them: the book's Lambert term without 1/pi (7.6), the attenuation
// (kc, kl, kq) of (7.3) and the spot exponent of (7.4).
#include <cstddef>
#include <string>
#include <string_view>
#include <vector>

#include "export/export.hpp"
#include "geometry/mesh.hpp"

namespace crossray {

// `value`, or InputError for NaN or an infinity, which no target's format holds: every number
// an exporter writes passes here (a derived value can overflow, e.g. a squared distance).
double finiteNumber(double value);

// The shortest decimal that reads back as the same double (std::to_chars): deterministic, and
// it loses nothing. -0 is written "0". Not finite: InputError (finiteNumber).
std::string exactNumber(double value);

// Six significant digits, for notes people read.
std::string noteNumber(double value);
// "(x, y, z)" of noteNumber.
std::string noteTriple(const Vec3& v);

double maxComponent(const Vec3& v);

// `name` with its control characters as spaces: one line, for a line comment.
std::string oneLine(const std::string& name);

// The names of scene elements in notes and in the files' comments: "object 3 (torus 'ring')"
// (1 + its index, as crossray's id AOV; its shape, or "mesh"), "light 1 (spot 'key')",
// "material 'clay'". Control characters of a name are shown as spaces, so a label is one line.
std::string objectLabel(const SceneDesc& scene, std::size_t index);
std::string lightLabel(const SceneDesc& scene, std::size_t index);
std::string materialLabel(const MaterialDesc& material);

// For each material of the scene, whether an object uses it (only those are written).
std::vector<bool> usedMaterials(const SceneDesc& scene);

// Whether shading gives the material the glTF BRDF (docs/gltf.md, "Materials"), whose diffuse
// term is Lambert over pi whatever `lambert`.
bool usesGltfBrdf(const MaterialDesc& material);

// What a light's intensity is multiplied by for a target whose diffuse BSDF is R/pi: pi under
// `lambert: book` (the book's D (N.L), 7.6, is (D/pi) (N.L) pi), 1 under `lambert: normalized`
// and when every material an object uses has the glTF BRDF (its diffuse is R/pi already).
double lambertLightScale(const SceneDesc& scene);

// The note every target makes of a metallic-roughness material, naming which of crossray's
// two BRDFs shades it: "material 'x': glTF metallic-roughness (the glTF BRDF) written as
// `how`"; a glTF-BRDF material under lights that lambertLightScale scales by pi (for the
// other materials' book Lambert term) is added as pi times brighter in the target.
void noteMetallicRoughness(const SceneDesc& scene, const MaterialDesc& material,
                           const std::string& how, ExportApproximations& approximations);

// The factor s that writes a point or spot light's C0 / (kc + kl d + kq d^2) (7.3) as a
// target's inverse-square I / d^2 with I = s C0: exactly 1 / kq when kc = kl = 0; otherwise the
// two agree at d = the light's distance to camera.look_at (1 where that is 0), which is noted
// for `label`, saying that `lights` (the target's, e.g. "glTF lights") have no constant or
// linear term.
double inverseSquareScale(const SceneDesc& scene, const LightDesc& light, const std::string& label,
                          std::string_view lights, ExportApproximations& approximations);

// The angle from a spot's axis at which the book's cos^p falloff (7.4) has fallen to `level`
// (0 < level < 1, p > 0): acos(level^(1/p)). Each target approximates cos^p by its own cone
// falloff, whose angles this gives.
double spotExponentAngle(double exponent, double level);

// The tessellations of one export, held to the memory budget (math/memory_budget.hpp) as the
// raster path holds its uploads: an export at a high level of many objects fails with a clear
// input error (exit 2) instead of running out of memory.
class ExportTessellations {
 public:
  // The object's shape at `level` (rasterTessellation: the raster path's mesh, the plane cut to
  // the camera's view); its memory is added to the export's and checked, naming `label`.
  TriangleMesh tessellate(const SceneDesc& scene, const ObjectDesc& object, int level,
                          const std::string& label);

 private:
  double bytes_ = 0.0;
};

}  // namespace crossray
