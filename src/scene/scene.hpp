#pragma once
// The scene description: what a scene file (or a glTF file, later) says, resolved into plain
// values. Both pipelines render from this; nothing here knows about Embree or OpenGL.
// Units and conventions: right-handed world (§5.3), radians internally (files use degrees),
// linear Rec.709 RGB colours (§7.1).
#include <algorithm>
#include <array>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "geometry/mesh.hpp"
#include "geometry/shape.hpp"
#include "geometry/shapes/torus.hpp"
#include "math/transform.hpp"
#include "math/types.hpp"
#include "texture/texture_desc.hpp"

namespace crossray {

// The largest colour component a scene may give a light, an emission, the ambient term or the
// background (README, "Limits"). Every shading product of two such values (a light times a
// Cook-Torrance distribution peak, an ambient term times a diffuse colour) stays far inside
// float's 3.4e38, so no pixel can overflow to infinity from a finite scene.
inline constexpr double kMaxRadiance = 1e15;

using Color = Vec3;  // linear RGB

// Where a value came from, for error messages ("scenes/a.yaml:12:7").
struct SourceLocation {
  std::string file;
  int line = 0;    // 1-based; 0 = unknown
  int column = 0;  // 1-based
  std::string str() const;
};

enum class Projection { Perspective, Orthographic };

struct CameraDesc {
  Projection projection = Projection::Perspective;
  Vec3 eye{0.0, 0.0, 5.0};
  Vec3 lookAt{0.0};
  Vec3 up{0.0, 1.0, 0.0};
  // Perspective: the book's primary parameter is the horizontal field of view (5.27).
  // A file may give either; the loader converts a vertical one with the film's aspect.
  double horizontalFov = 60.0 * kPi / 180.0;  // radians
  // Set when the file gave the vertical field of view (radians): it is then the one kept
  // fixed when the film's aspect changes (resizeFilm).
  std::optional<double> verticalFov;
  // Orthographic: half the width of the view rectangle (x = +-halfWidth, y = +-a halfWidth).
  double orthoHalfWidth = 1.0;
  double nearPlane = 0.01;
  double farPlane = 1000.0;
  // The tracer's: the transmissive objects the eye is inside (indices into
  // SceneDesc::objects), outermost first; empty, in air (docs/ray-tracer.md, "Nested media").
  std::vector<std::uint32_t> medium;
};

enum class PixelFilter { Box };  // stratified samples over the pixel square, equal weights

struct FilmDesc {
  int width = 640;
  int height = 480;
  int samplesPerPixel = 1;  // a perfect square gives an n x n stratified grid
  PixelFilter filter = PixelFilter::Box;
  std::uint64_t seed = 0;
};

enum class LightType { Directional, Point, Spot };

// Light directions are UNIT vectors wherever a LightDesc is read: whatever makes a light (the
// scene loader, the glTF converter, a test) stores its direction through unitLightDirection,
// and shading takes it as it is.
inline Vec3 unitLightDirection(const Vec3& direction) { return glm::normalize(direction); }

// A spot light's falloff about its axis: the book's cos^p (7.4, the default), or
// KHR_lights_punctual's smooth cone from the inner to the outer angle, cut at the outer one
// (shading/lights.glsl, Attenuation_Cone).
enum class SpotFalloff { Exponent, Cone };

struct LightDesc {
  LightType type = LightType::Point;
  std::string name;
  Color color{1.0};    // C0 of (7.3)-(7.5)
  Vec3 position{0.0};  // point, spot
  // Unit (unitLightDirection). Directional: the direction the light travels; spot: axis R (7.4).
  Vec3 direction{0.0, 0.0, -1.0};
  Vec3 attenuation{1.0, 0.0, 0.0};  // (kc, kl, kq) of (7.3), point and spot
  double spotExponent = 1.0;        // p (7.4), falloff Exponent
  SpotFalloff spotFalloff = SpotFalloff::Exponent;
  // Falloff Cone: angles from the axis in radians, 0 <= inner < outer <= pi/2.
  double innerConeAngle = 0.0;
  double outerConeAngle = kPi / 4.0;
  SourceLocation where;  // of its entry in the scene file
};

// MetallicRoughness is glTF 2.0's model; by default shading converts it per point (after its
// maps are sampled) to Cook-Torrance parameters by the one documented mapping in
// shading/materials.glsl (MetallicRoughness_ToCookTorrance, docs/gltf.md), or shades it with the
// glTF BRDF (MetallicRoughnessBrdf). Phong (7.7) takes Blinn-Phong's parameters.
enum class BrdfModel { BlinnPhong, Phong, CookTorrance, MetallicRoughness };

// Which BRDF a MetallicRoughness material is shaded with (docs/gltf.md, "Materials"). The glTF
// loader chooses Gltf unless asked for Book (GltfOptions::metallicRoughnessBrdf).
enum class MetallicRoughnessBrdf {
  Book,  // mapped to the book's Cook-Torrance (MetallicRoughness_ToCookTorrance)
  Gltf,  // the glTF specification's own BRDF (its Appendix B: GGX, Smith, Schlick)
};

// glTF's alphaMode (docs/gltf.md, "Alpha"). A point's alpha is `alpha` times the diffuse map's
// texel alpha there (level 0, bilinear; 1 without a map). Mask: points below the cutoff are not
// there. Blend: the surface is over-composited on what lies straight behind it, alpha x its
// shading + (1 - alpha) x the radiance through it; it casts shadows, and gives the AOVs, where
// alpha >= 0.5 (kBlendSolidAlpha), the shadow maps' binary rule.
enum class AlphaMode { Opaque, Mask, Blend };
constexpr double kBlendSolidAlpha = 0.5;

struct MaterialDesc {
  std::string name;
  BrdfModel model = BrdfModel::BlinnPhong;
  Color emission{0.0};  // E (7.22)
  Color diffuse{0.8};   // D
  // Blinn-Phong and Phong: the specular colour S (7.7, 7.8). Cook-Torrance: the
  // normal-incidence reflectance from which eta is derived per channel (7.70).
  Color specular{0.0};
  double shininess = 32.0;       // Blinn-Phong and Phong exponent m (7.7, 7.8)
  double roughnessX = 0.3;       // Beckmann RMS slope m, or m_x when anisotropic (7.71, 7.72)
  double roughnessY = 0.3;       // m_y; equal to roughnessX for the isotropic distribution
  double diffuseFraction = 0.5;  // k (7.53, 7.81), Cook-Torrance only
  Color mirror{0.0};             // weight of the mirror ray (6.90) in Whitted transport
  Color transmission{0.0};       // weight of the refracted ray (6.96)
  double ior = 1.5;              // index of refraction of the interior; air outside = 1.0
  // glTF metallic-roughness factors (model MetallicRoughness); `diffuse` is the base colour.
  double metallic = 1.0;
  double roughness = 1.0;  // glTF's perceptual roughness, in [0, 1]
  MetallicRoughnessBrdf metallicRoughnessBrdf = MetallicRoughnessBrdf::Book;

  // Maps (all optional). Colour maps multiply their factor componentwise (7.2).
  std::optional<TextureBinding> diffuseMap;   // T (7.10), multiplies D; glTF baseColorTexture
  std::optional<TextureBinding> glossMap;     // G (7.11), multiplies S
  std::optional<TextureBinding> emissionMap;  // M (7.22), multiplies E
  // Cook-Torrance: the map's first channel multiplies m (m_x and m_y). MetallicRoughness:
  // glTF's metallicRoughnessTexture (G = roughness, B = metallic, multiplying the factors).
  std::optional<TextureBinding> roughnessMap;
  std::optional<TextureBinding> occlusionMap;  // glTF: R multiplies the ambient term D T A
  double occlusionStrength = 1.0;              // glTF occlusionTexture.strength: 1 + s (R - 1)
  // Tangent-space normal map, stored with (7.16); §7.8.4. normalScale scales its x and y (glTF).
  std::optional<TextureBinding> normalMap;
  double normalScale = 1.0;
  // Height map for bump mapping: normals from heights by (7.29)-(7.30), a = bumpScale.
  std::optional<TextureBinding> heightMap;
  double bumpScale = 1.0;

  AlphaMode alphaMode = AlphaMode::Opaque;
  double alpha = 1.0;        // glTF baseColorFactor's alpha: times the diffuse map's alpha
  double alphaCutoff = 0.5;  // Mask: points whose alpha (factor x map) is below it are not there
  // Mask and Blend read the point's alpha; Blend uses alphaCutoff for nothing.
  bool doubleSided = true;  // false: back faces are culled (glTF doubleSided = false)
  SourceLocation where;     // of its name in the scene file; empty for the built-in default

  // Every map slot, for code that treats them alike.
  std::array<const std::optional<TextureBinding>*, 7> mapSlots() const {
    return {&diffuseMap,   &glossMap,  &emissionMap, &roughnessMap,
            &occlusionMap, &normalMap, &heightMap};
  }
  bool hasMaps() const {
    const auto slots = mapSlots();
    return std::any_of(slots.begin(), slots.end(),
                       [](const auto* map) { return map->has_value(); });
  }
};

// One placed object. Exactly one of shape / mesh is set. Instances of a named definition
// share the same shape or mesh pointer with different transforms.
struct ObjectDesc {
  std::string name;
  ShapePtr shape;
  std::shared_ptr<const TriangleMesh> mesh;
  Transform objectToWorld;
  std::uint32_t material = 0;            // index into SceneDesc::materials
  std::optional<int> tessellationLevel;  // raster path; default from RenderSettings
  SourceLocation where;
  // The scene file's definition this object instances (`instance: name`), empty for an
  // object with its own geometry. Instances of one definition share shape / mesh.
  std::string definition;
};

enum class LambertNormalization {
  Book,        // D (N.L): the book's standard shading equation (7.6, 7.28)
  Normalized,  // D/pi (N.L): the energy-conserving variant, explicitly chosen
};

// What a shadow ray does at a transmissive surface (material transmission > 0).
enum class TransmissiveShadows {
  Opaque,    // it stops there, as at any surface: the book's shadow rule
  Filtered,  // it passes straight on (unrefracted), times the transmission and the Fresnel
             // transmittance 1 - F at each crossing (POV-Ray's filtered shadows)
};

struct RenderSettings {
  int maxDepth = 5;  // recursion depth of reflection/refraction; 0 = direct lighting only
  // A reflected or refracted ray whose weight (the product of the mirror, transmission and
  // Fresnel factors on its way to the pixel) is below this in every channel is not traced
  // (POV-Ray's adc_bailout): it bounds the Whitted tree at any depth. 0 traces every branch.
  double rayWeightCutoff = 0x1.0p-24;
  bool shadows = true;
  TransmissiveShadows transmissiveShadows = TransmissiveShadows::Opaque;
  // Secondary-ray origins are offset along the geometric normal by
  // rayEpsilon * max(1, |P|_inf): the offset scales with the hit's magnitude.
  double rayEpsilon = 1e-7;
  LambertNormalization lambert = LambertNormalization::Book;
  // How every torus finds its first root: the book's closed forms unless a scene asks for the
  // bracketed method (docs/conventions.md, "The torus's first root").
  TorusRoots torusRoots = TorusRoots::ClosedForm;
  Color background{0.0};       // seen where no object is hit, unless an environment is given
  int tessellationLevel = 16;  // raster path default (level semantics: Shape::tessellate)
};

// An environment seen in every direction no object covers: the background of primary rays and
// what mirrors and glass reflect. Either a cube map (six faces in GL order +x -x +y -y +z -z,
// looked up by Table 7.1, §7.5.3) or one equirectangular image (converted to a cube map on load,
// docs/textures.md). `intensity` multiplies it.
struct EnvironmentDesc {
  std::vector<TextureSource> cubeFaces;  // six, or empty
  std::optional<TextureSource> equirect;
  Transform worldToEnvironment;  // rotates the environment
  double intensity = 1.0;
  std::string where;
};

struct SceneDesc {
  std::string sourceFile;
  CameraDesc camera;
  FilmDesc film;
  RenderSettings settings;
  Color ambient{0.0};  // A (7.6)
  std::vector<LightDesc> lights;
  std::vector<MaterialDesc> materials;
  std::vector<ObjectDesc> objects;
  std::optional<EnvironmentDesc> environment;
  std::vector<std::string> warnings;  // what the loaders accepted but will not render as given
  // The lights a loader added because the file has none and no environment (a glTF file,
  // docs/gltf.md "Defaults"), in words; empty when the file lights itself.
  std::string defaultLighting;
  // The files the loaders read, as they opened them: scene files (the top one and its
  // includes), mesh files, glTF files and their buffers. Texture files are in the materials
  // and the environment; sceneInputFiles gathers both.
  std::vector<std::string> inputFiles;
};

// Every file a render of `scene` reads (inputFiles and every texture file), sorted, each once.
// Embedded images (data URIs, GLB buffer views) are inside a listed glTF file.
std::vector<std::string> sceneInputFiles(const SceneDesc& scene);

// Changes the film size, keeping the field of view the file gave (horizontal, or vertical
// with the horizontal one recomputed for the new aspect, 5.28).
void resizeFilm(SceneDesc& scene, int width, int height);

}  // namespace crossray
