// glTF 2.0 export (docs/export.md, "glTF 2.0"): every object as a triangle mesh (analytic shapes
// tessellated), the camera, KHR_lights_punctual lights and metallic-roughness materials, with
// the vertex data in one buffer: a .bin beside the .gltf, or the BIN chunk of a .glb. The JSON
// is written from an ordered_json, so the same scene always gives the same bytes. Both worlds
// are right-handed with cameras looking down -z (glTF 2.0, 3.4; docs/conventions.md): points,
// directions and matrices are written as they are.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <map>
#include <nlohmann/json.hpp>
#include <set>
#include <tuple>

#include "export/export_common.hpp"
#include "export/export_formats.hpp"
#include "input/file_read.hpp"
#include "math/errors.hpp"

namespace crossray {

namespace {

using Json = nlohmann::ordered_json;

// glTF's component types and buffer-view targets (glTF 2.0, 3.6.2, 5.11).
constexpr int kFloat = 5126;
constexpr int kUnsignedInt = 5125;
constexpr int kArrayBuffer = 34962;
constexpr int kElementArrayBuffer = 34963;
// A texture file copied into an export may be this large (the texture library's own limit is
// larger still; a bigger map is dropped with a note rather than bloating the buffer).
constexpr std::uintmax_t kMaxImageBytes = 256ull << 20;
// The spot exponent's cone (docs/export.md): the inner angle where cos^p falls to 0.9, the
// outer one where it falls to 0.01.
constexpr double kSpotInnerLevel = 0.9;
constexpr double kSpotOuterLevel = 0.01;
// A matrix is written as a node matrix when its 3x3 part is a rotation times a scale: columns
// orthogonal to this relative tolerance (the validator decomposes node matrices into TRS).
constexpr double kTrsTolerance = 1e-9;

// The smallest power of two s >= m (m > 0): c / s and (c / s) * s are exact, so a colour
// written as factor x strength reads back as the very same number.
double powerOfTwoAtLeast(double m) {
  int exponent = 0;
  const double mantissa = std::frexp(m, &exponent);  // m = mantissa 2^exponent, in [0.5, 1)
  return mantissa == 0.5 ? std::ldexp(1.0, exponent - 1) : std::ldexp(1.0, exponent);
}

Json vec(const Vec3& v) { return Json::array({v.x, v.y, v.z}); }

// glTF's column-major matrix (element (row r, column c) at 4c + r).
Json columnMajor(const Mat4& m) {
  Json out = Json::array();
  for (int c = 0; c < 4; ++c) {
    for (int r = 0; r < 4; ++r) out.push_back(m[c][r]);
  }
  return out;
}

// A rotation times a scale (then a translation): what a glTF node matrix may be.
bool isTrs(const Mat4& m) {
  const Vec3 c0(m[0]), c1(m[1]), c2(m[2]);
  const auto orthogonal = [](const Vec3& a, const Vec3& b) {
    return std::abs(glm::dot(a, b)) <= kTrsTolerance * glm::length(a) * glm::length(b);
  };
  return orthogonal(c0, c1) && orthogonal(c0, c2) && orthogonal(c1, c2);
}

// A frame whose -z is `forward` and whose +y is as close to `up` as it can be, at `origin`.
Mat4 lookFrame(const Vec3& origin, const Vec3& forward, const Vec3& up) {
  const Vec3 z = -glm::normalize(forward);
  Vec3 x = glm::cross(up, z);
  if (!(glm::length(x) > 1e-12)) {
    x = glm::cross(std::abs(z.y) < 0.9 ? Vec3(0.0, 1.0, 0.0) : Vec3(1.0, 0.0, 0.0), z);
  }
  x = glm::normalize(x);
  const Vec3 y = glm::cross(z, x);
  Mat4 m(1.0);
  m[0] = Vec4(x, 0.0);
  m[1] = Vec4(y, 0.0);
  m[2] = Vec4(z, 0.0);
  m[3] = Vec4(origin, 1.0);
  return m;
}

// A unit vector as float, normalized first when float rounding or its source left it off unit
// length (the validator requires unit NORMAL and TANGENT vectors); a zero vector becomes +z.
Vec3 unitForFloat(const Vec3& v) {
  const double length = glm::length(v);
  if (!(length > 0.0)) return Vec3(0.0, 0.0, 1.0);
  return std::abs(length - 1.0) > 1e-6 ? v / length : v;
}

// Every number of the document through finiteNumber: JSON has no NaN or infinity (nlohmann
// would write null), so a value that overflowed is an error, not a broken file.
void requireFinite(const Json& value) {
  if (value.is_number_float()) finiteNumber(value.get<double>());
  if (value.is_structured()) {
    for (const Json& item : value) requireFinite(item);
  }
}

class GltfWriter {
 public:
  GltfWriter(const SceneDesc& scene, const std::string& mainName, bool binary,
             const ExportOptions& options, ExportApproximations& approximations)
      : scene_(scene), binary_(binary), options_(options), notes_(approximations) {
    const std::size_t dot = mainName.rfind('.');
    stem_ = dot == std::string::npos || dot == 0 ? mainName : mainName.substr(0, dot);
    mainName_ = mainName;
  }

  std::vector<ExportedFile> run() {
    sceneNotes();
    Json sceneNodes = Json::array();
    for (std::size_t i = 0; i < scene_.objects.size(); ++i)
      sceneNodes.push_back(objectNode(scene_.objects[i], i));
    sceneNodes.push_back(cameraNode());
    for (std::size_t i = 0; i < scene_.lights.size(); ++i)
      sceneNodes.push_back(lightNode(scene_.lights[i], i));
    return files(sceneNodes);
  }

 private:
  // ---- the buffer ----

  int addView(const void* data, std::size_t size, int target) {
    while (bin_.size() % 4 != 0) bin_.push_back('\0');  // every accessor 4-byte aligned
    Json view{{"buffer", 0}, {"byteOffset", bin_.size()}, {"byteLength", size}};
    if (target != 0) view["target"] = target;
    bin_.append(static_cast<const char*>(data), size);
    bufferViews_.push_back(std::move(view));
    return int(bufferViews_.size() - 1);
  }

  int addAccessor(const std::vector<float>& values, int components, const char* type, bool bounds) {
    const std::size_t count = values.size() / std::size_t(components);
    Json accessor{
        {"bufferView", addView(values.data(), values.size() * sizeof(float), kArrayBuffer)},
        {"componentType", kFloat},
        {"count", count},
        {"type", type}};
    if (bounds) {
      // Of the float values written, as the specification requires for POSITION (5.1.1).
      Json lo = Json::array(), hi = Json::array();
      for (int k = 0; k < components; ++k) {
        float a = values[std::size_t(k)], b = a;
        for (std::size_t i = 1; i < count; ++i) {
          const float v = values[i * std::size_t(components) + std::size_t(k)];
          a = std::min(a, v);
          b = std::max(b, v);
        }
        lo.push_back(double(a));
        hi.push_back(double(b));
      }
      accessor["min"] = std::move(lo);
      accessor["max"] = std::move(hi);
    }
    accessors_.push_back(std::move(accessor));
    return int(accessors_.size() - 1);
  }

  // The accessors of one mesh: POSITION, NORMAL, TEXCOORD_0, TANGENT and the indices.
  Json primitiveAttributes(const TriangleMesh& mesh, int& indices) {
    std::vector<float> v;
    v.reserve(mesh.positions.size() * 3);
    for (const Vec3& p : mesh.positions) v.insert(v.end(), {float(p.x), float(p.y), float(p.z)});
    Json attributes{{"POSITION", addAccessor(v, 3, "VEC3", true)}};
    if (!mesh.normals.empty()) {
      v.clear();
      for (const Vec3& n : mesh.normals) {
        const Vec3 u = unitForFloat(n);
        v.insert(v.end(), {float(u.x), float(u.y), float(u.z)});
      }
      attributes["NORMAL"] = addAccessor(v, 3, "VEC3", false);
    }
    if (!mesh.uvs.empty()) {
      v.clear();
      for (const Vec2& t : mesh.uvs) v.insert(v.end(), {float(t.x), float(t.y)});
      attributes["TEXCOORD_0"] = addAccessor(v, 2, "VEC2", false);
    }
    // glTF asks for TANGENT only with NORMAL. Its w is the opposite of crossray's sign: glTF's
    // bitangent points up the image, crossray's along increasing t (docs/gltf.md).
    if (!mesh.normals.empty() && !mesh.tangents.empty() &&
        mesh.tangentSigns.size() == mesh.tangents.size()) {
      v.clear();
      for (std::size_t i = 0; i < mesh.tangents.size(); ++i) {
        const Vec3 u = unitForFloat(mesh.tangents[i]);
        v.insert(v.end(),
                 {float(u.x), float(u.y), float(u.z), mesh.tangentSigns[i] < 0.0 ? 1.0f : -1.0f});
      }
      attributes["TANGENT"] = addAccessor(v, 4, "VEC4", false);
    }
    std::vector<std::uint32_t> index;
    index.reserve(mesh.triangles.size() * 3);
    for (const auto& t : mesh.triangles) index.insert(index.end(), t.begin(), t.end());
    accessors_.push_back(
        Json{{"bufferView",
              addView(index.data(), index.size() * sizeof(std::uint32_t), kElementArrayBuffer)},
             {"componentType", kUnsignedInt},
             {"count", index.size()},
             {"type", "SCALAR"}});
    indices = int(accessors_.size() - 1);
    return attributes;
  }

  // ---- objects ----

  struct Geometry {
    Json attributes;
    int indices = -1;  // -1: no triangles, nothing to draw
  };

  // The mesh an object is drawn with: its own, or its shape's tessellation. A bounded shape's
  // tessellation is the same for every object using the shape at that level (instances); an
  // unbounded one (the plane) is cut to the camera's view, so it is its object's own.
  TriangleMesh objectMesh(const ObjectDesc& object, const std::string& who, int level) {
    if (object.mesh) return *object.mesh;
    if (!object.shape->isBounded()) {
      notes_.note(who + ": the unbounded plane is written as its part under the camera's view " +
                  "(the raster pipeline's mesh)");
    }
    return tessellations_.tessellate(scene_, object, level, who);
  }

  int objectNode(const ObjectDesc& object, std::size_t index) {
    const std::string who = objectLabel(scene_, index);
    const int level = exportTessellationLevel(scene_, object, options_);
    const Mat4& m = object.objectToWorld.matrix();
    const bool trs = isTrs(m);
    // Geometry is shared by objects with the same mesh or bounded shape (and level) and a
    // matrix glTF can write; a sheared object's vertices are moved into the world instead.
    std::tuple<const void*, int, int> key{nullptr, -1, ownGeometries_++};
    if (trs && object.mesh) key = {object.mesh.get(), 0, 0};
    if (trs && object.shape && object.shape->isBounded()) key = {object.shape.get(), level, 0};
    auto found = geometries_.find(key);
    if (found == geometries_.end()) {
      TriangleMesh mesh = objectMesh(object, who, level);
      if (!trs) {
        for (Vec3& p : mesh.positions) p = object.objectToWorld.point(p);
        for (Vec3& n : mesh.normals) n = glm::normalize(object.objectToWorld.normal(n));
        for (Vec3& t : mesh.tangents) t = object.objectToWorld.vector(t);
      }
      Geometry g;
      if (!mesh.triangles.empty()) g.attributes = primitiveAttributes(mesh, g.indices);
      found = geometries_.emplace(key, std::move(g)).first;
    }
    Json node;
    if (!object.name.empty()) node["name"] = object.name;
    if (found->second.indices < 0) {
      // glTF accessors hold at least one element: the object is written as an empty node.
      notes_.note(who + ": it has no triangles, so its node has no mesh");
      nodes_.push_back(std::move(node));
      return int(nodes_.size() - 1);
    }
    // One glTF mesh per (geometry, material): a primitive names its material.
    const std::uint32_t materialIndex = materialFor(object.material);
    const auto meshKey = std::make_pair(found->second.indices, materialIndex);
    auto mesh = meshes_.find(meshKey);
    if (mesh == meshes_.end()) {
      Json primitive{{"attributes", found->second.attributes},
                     {"indices", found->second.indices},
                     {"material", materialIndex}};
      Json entry;
      const std::string name = object.definition.empty() ? object.name : object.definition;
      if (!name.empty()) entry["name"] = name;
      entry["primitives"] = Json::array({std::move(primitive)});
      meshJson_.push_back(std::move(entry));
      mesh = meshes_.emplace(meshKey, int(meshJson_.size() - 1)).first;
    }
    node["mesh"] = mesh->second;
    if (trs && m != Mat4(1.0)) node["matrix"] = columnMajor(m);
    nodes_.push_back(std::move(node));
    return int(nodes_.size() - 1);
  }

  // ---- camera ----

  int cameraNode() {
    const CameraDesc& c = scene_.camera;
    const double aspect = double(scene_.film.width) / double(scene_.film.height);  // w / h
    Json camera;
    if (c.projection == Projection::Perspective) {
      // (5.27-5.28): tan(beta / 2) = tan(alpha / 2) / aspect.
      const double yfov =
          c.verticalFov.value_or(2.0 * std::atan(std::tan(0.5 * c.horizontalFov) / aspect));
      camera = Json{{"type", "perspective"},
                    {"perspective",
                     {{"aspectRatio", aspect},
                      {"yfov", yfov},
                      {"zfar", c.farPlane},
                      {"znear", c.nearPlane}}}};
    } else {
      // xmag and ymag are half the view's width and height.
      camera = Json{{"type", "orthographic"},
                    {"orthographic",
                     {{"xmag", c.orthoHalfWidth},
                      {"ymag", c.orthoHalfWidth / aspect},
                      {"zfar", c.farPlane},
                      {"znear", c.nearPlane}}}};
    }
    if (!c.medium.empty()) {
      notes_.note("camera: the medium the eye is inside is dropped (glTF has none)");
    }
    cameras_.push_back(std::move(camera));
    nodes_.push_back(Json{{"name", "camera"},
                          {"camera", cameras_.size() - 1},
                          {"matrix", columnMajor(lookFrame(c.eye, c.lookAt - c.eye, c.up))}});
    return int(nodes_.size() - 1);
  }

  // ---- lights ----

  int lightNode(const LightDesc& l, std::size_t index) {
    const std::string who = lightLabel(scene_, index);
    Color c0 = l.color;
    Json light;
    Mat4 place(1.0);
    if (l.type == LightType::Directional) {
      light["type"] = "directional";
      place = lookFrame(Vec3(0.0), l.direction, Vec3(0.0, 1.0, 0.0));
    } else {
      c0 *= inverseSquareScale(scene_, l, who, "glTF lights", notes_);
      if (l.type == LightType::Point) {
        light["type"] = "point";
        place[3] = Vec4(l.position, 1.0);
      } else {
        light["type"] = "spot";
        place = lookFrame(l.position, l.direction, Vec3(0.0, 1.0, 0.0));
        double inner = l.innerConeAngle, outer = l.outerConeAngle;
        if (l.spotFalloff == SpotFalloff::Exponent) {
          // cos^p (7.4) by the cone from where it falls to 0.9 to where it falls to 0.01.
          const double p = l.spotExponent;
          inner = p > 0.0 ? spotExponentAngle(p, kSpotInnerLevel) : 0.0;
          outer = p > 0.0 ? spotExponentAngle(p, kSpotOuterLevel) : kPi / 2.0;
          notes_.note(who + ": the spot exponent " + noteNumber(p) + " (7.4) written as a cone " +
                      noteNumber(inner * 180.0 / kPi) + " to " + noteNumber(outer * 180.0 / kPi) +
                      " degrees (glTF spots have no exponent)");
        }
        light["spot"] = Json{{"innerConeAngle", inner}, {"outerConeAngle", outer}};
      }
    }
    // glTF's colour lies in [0, 1]; the rest is the intensity, a power of two so that the
    // importer's colour x intensity gives C0 back exactly. Photometric units are not applied:
    // crossray's importer reads the intensity as a plain factor (docs/gltf.md).
    const double m = maxComponent(c0);
    const double intensity = m > 1.0 ? powerOfTwoAtLeast(m) : 1.0;
    light["color"] = vec(c0 / intensity);
    light["intensity"] = intensity;
    if (!l.name.empty()) light["name"] = l.name;
    lights_.push_back(std::move(light));
    Json node;
    if (!l.name.empty()) node["name"] = l.name;
    if (place != Mat4(1.0)) node["matrix"] = columnMajor(place);
    node["extensions"] = Json{{"KHR_lights_punctual", {{"light", lights_.size() - 1}}}};
    nodes_.push_back(std::move(node));
    return int(nodes_.size() - 1);
  }

  // ---- materials ----

  std::uint32_t materialFor(std::uint32_t index) {
    const auto found = materials_.find(index);
    if (found != materials_.end()) return found->second;
    materialJson_.push_back(material(scene_.materials[index]));
    return materials_[index] = std::uint32_t(materialJson_.size() - 1);
  }

  Json material(const MaterialDesc& d) {
    const std::string who = materialLabel(d);
    Color base = d.diffuse;
    double metallic = 0.0, roughness = 1.0;
    switch (d.model) {
      case BrdfModel::MetallicRoughness:
        metallic = d.metallic;
        roughness = d.roughness;
        // Exact for the glTF BRDF; glTF viewers shade a book-mapped material with it too.
        if (!usesGltfBrdf(d)) {
          noteMetallicRoughness(scene_, d,
                                "glTF's own material, which glTF viewers shade with the glTF BRDF",
                                notes_);
        }
        break;
      case BrdfModel::BlinnPhong:
      case BrdfModel::Phong:
        // Beckmann's m for the exponent n is sqrt(2 / (n + 2)) (Walter et al. 2007), and
        // crossray's metallic-roughness mapping takes m = roughness^2 (docs/gltf.md).
        roughness = std::pow(2.0 / (d.shininess + 2.0), 0.25);
        notes_.note(who + ": " + (d.model == BrdfModel::Phong ? "Phong" : "Blinn-Phong") +
                    " written as metallic-roughness (metallic 0, roughness " +
                    noteNumber(roughness) + " from shininess " + noteNumber(d.shininess) +
                    ", the specular colour " + noteTriple(d.specular) +
                    " replaced by glTF's 0.04)");
        break;
      case BrdfModel::CookTorrance: {
        // A metal's colour is its reflectance S; a dielectric's is D, with glTF's 0.04.
        const bool metal = (d.specular.x + d.specular.y + d.specular.z) >
                           (d.diffuse.x + d.diffuse.y + d.diffuse.z);
        metallic = metal ? 1.0 : 0.0;
        if (metal) base = d.specular;
        roughness = std::sqrt(0.5 * (d.roughnessX + d.roughnessY));  // m = roughness^2
        notes_.note(
            who + ": Cook-Torrance written as metallic-roughness (metallic " +
            noteNumber(metallic) + ", roughness " + noteNumber(roughness) +
            " from Beckmann m = " + noteNumber(0.5 * (d.roughnessX + d.roughnessY)) +
            (d.roughnessX != d.roughnessY ? " (the mean of the anisotropic m_x, m_y)" : "") +
            ", diffuse fraction " + noteNumber(d.diffuseFraction) + " dropped)");
        break;
      }
    }
    Json pbr;
    Json ext;
    if (maxComponent(d.mirror) > 0.0) {
      if (maxComponent(d.mirror) >= maxComponent(base)) {
        base = d.mirror;
        metallic = 1.0;
        roughness = 0.0;
      }
      notes_.note(who + ": the mirror weight " + noteTriple(d.mirror) +
                  " written as a smooth metal (metallic 1, roughness 0, base colour the mirror's)" +
                  " where it outweighs the base colour, else dropped");
    }
    if (maxComponent(d.transmission) > 0.0) {
      ext["KHR_materials_transmission"] =
          Json{{"transmissionFactor", std::min(1.0, maxComponent(d.transmission))}};
      ext["KHR_materials_ior"] = Json{{"ior", d.ior}};
      roughness = 0.0;
      metallic = 0.0;
      notes_.note(who + ": the transmission " + noteTriple(d.transmission) +
                  " written as KHR_materials_transmission (its largest component) with " +
                  "KHR_materials_ior, roughness 0 (crossray's importer ignores both)");
    }
    const auto clamp01 = [](double v) { return std::clamp(v, 0.0, 1.0); };
    pbr["baseColorFactor"] =
        Json::array({clamp01(base.x), clamp01(base.y), clamp01(base.z), clamp01(d.alpha)});
    if (maxComponent(base) > 1.0) notes_.note(who + ": the base colour is clamped to 1");
    if (d.diffuseMap) {
      Json info = textureInfo(*d.diffuseMap, who, "diffuse map", true);
      if (!info.is_null()) pbr["baseColorTexture"] = std::move(info);
    }
    pbr["metallicFactor"] = clamp01(metallic);
    pbr["roughnessFactor"] = clamp01(roughness);
    if (d.roughnessMap) {
      if (d.model == BrdfModel::MetallicRoughness) {
        Json info = textureInfo(*d.roughnessMap, who, "roughness map", false);
        if (!info.is_null()) pbr["metallicRoughnessTexture"] = std::move(info);
      } else {
        notes_.note(who + ": the roughness map is dropped (glTF's metallicRoughnessTexture " +
                    "means another thing)");
      }
    }
    Json m;
    m["name"] = d.name;
    m["pbrMetallicRoughness"] = std::move(pbr);
    if (d.normalMap) {
      Json info = textureInfo(*d.normalMap, who, "normal map", false);
      if (!info.is_null() && d.normalScale != 1.0) info["scale"] = d.normalScale;
      if (!info.is_null()) m["normalTexture"] = std::move(info);
    }
    if (d.occlusionMap) {
      Json info = textureInfo(*d.occlusionMap, who, "occlusion map", false);
      if (!info.is_null() && d.occlusionStrength != 1.0) info["strength"] = d.occlusionStrength;
      if (!info.is_null()) m["occlusionTexture"] = std::move(info);
    }
    if (d.emissionMap) {
      Json info = textureInfo(*d.emissionMap, who, "emission map", true);
      if (!info.is_null()) m["emissiveTexture"] = std::move(info);
    }
    const double e = maxComponent(d.emission);
    if (e > 0.0) {
      // Factors lie in [0, 1]; KHR_materials_emissive_strength carries the rest, a power of
      // two so that the importer's product is E exactly.
      const double strength = e > 1.0 ? powerOfTwoAtLeast(e) : 1.0;
      m["emissiveFactor"] = vec(d.emission / strength);
      if (strength != 1.0)
        ext["KHR_materials_emissive_strength"] = Json{{"emissiveStrength", strength}};
    }
    if (d.glossMap) notes_.note(who + ": the gloss map is dropped (glTF has no specular colour)");
    if (d.heightMap) notes_.note(who + ": the height map is dropped (glTF has no bump mapping)");
    if (d.alphaMode == AlphaMode::Mask) {
      m["alphaMode"] = "MASK";
      m["alphaCutoff"] = d.alphaCutoff;
    } else if (d.alphaMode == AlphaMode::Blend) {
      m["alphaMode"] = "BLEND";  // alpha is baseColorFactor's, as for MASK
    }
    if (d.doubleSided) m["doubleSided"] = true;
    if (!ext.empty()) {
      for (const auto& item : ext.items()) used_.insert(item.key());
      m["extensions"] = std::move(ext);
    }
    return m;
  }

  // ---- textures ----

  static std::string mimeOf(const std::vector<std::uint8_t>& bytes) {
    static const std::uint8_t png[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
    if (bytes.size() >= 8 && std::memcmp(bytes.data(), png, 8) == 0) return "image/png";
    if (bytes.size() >= 3 && bytes[0] == 0xff && bytes[1] == 0xd8 && bytes[2] == 0xff)
      return "image/jpeg";
    return "";
  }

  // The image's index, or -1 (with a note) for an image glTF cannot hold.
  int image(const TextureSource& source, const std::string& who, const std::string& slot) {
    const std::string key = source.key();
    const std::string dropped =
        who + ": the " + slot + " " + source.label + " is dropped (glTF images are PNG or JPEG)";
    if (const auto it = images_.find(key); it != images_.end()) {
      if (it->second < 0) notes_.note(dropped);
      return it->second;
    }
    std::vector<std::uint8_t> bytes =
        source.bytes ? *source.bytes : readFileBytes(source.path, source.label, kMaxImageBytes);
    const std::string mime = mimeOf(bytes);
    if (mime.empty()) {
      notes_.note(dropped);
      images_[key] = -1;
      return -1;
    }
    Json img;
    if (binary_) {
      img["bufferView"] = addView(bytes.data(), bytes.size(), 0);
      img["mimeType"] = mime;
    } else {
      const std::string name = stem_ + "_image" + std::to_string(imageJson_.size()) +
                               (mime == "image/png" ? ".png" : ".jpg");
      img["uri"] = name;
      sideFiles_.push_back({name, std::string(bytes.begin(), bytes.end())});
    }
    imageJson_.push_back(std::move(img));
    return images_[key] = int(imageJson_.size() - 1);
  }

  static int wrap(TextureWrap w) {
    switch (w) {
      case TextureWrap::ClampToEdge: return 33071;
      case TextureWrap::MirroredRepeat: return 33648;
      default: return 10497;
    }
  }

  Json textureInfo(const TextureBinding& b, const std::string& who, const std::string& slot,
                   bool srgb) {
    if ((b.encoding == TextureEncoding::SRGB) != srgb) {
      notes_.note(who + ": the " + slot + " is read as " + (srgb ? "sRGB" : "linear") +
                  " in glTF, not as the scene's encoding");
    }
    const int source = image(b.source, who, slot);
    if (source < 0) return Json();
    const auto samplerKey = std::make_pair(wrap(b.wrapS), wrap(b.wrapT));
    auto sampler = samplers_.find(samplerKey);
    if (sampler == samplers_.end()) {
      samplerJson_.push_back(Json{{"wrapS", samplerKey.first}, {"wrapT", samplerKey.second}});
      sampler = samplers_.emplace(samplerKey, int(samplerJson_.size() - 1)).first;
    }
    const auto textureKey = std::make_pair(source, sampler->second);
    auto texture = textures_.find(textureKey);
    if (texture == textures_.end()) {
      textureJson_.push_back(Json{{"sampler", sampler->second}, {"source", source}});
      texture = textures_.emplace(textureKey, int(textureJson_.size() - 1)).first;
    }
    Json info{{"index", texture->second}};
    if (b.offset != Vec2(0.0) || b.rotation != 0.0 || b.scale != Vec2(1.0)) {
      used_.insert("KHR_texture_transform");
      info["extensions"] = Json{{"KHR_texture_transform",
                                 {{"offset", {b.offset.x, b.offset.y}},
                                  {"rotation", b.rotation},
                                  {"scale", {b.scale.x, b.scale.y}}}}};
    }
    return info;
  }

  // ---- what glTF has no place for ----

  void sceneNotes() {
    if (maxComponent(scene_.ambient) > 0.0)
      notes_.note("the ambient term " + noteTriple(scene_.ambient) + " is dropped (glTF has none)");
    if (maxComponent(scene_.settings.background) > 0.0) {
      notes_.note("the background " + noteTriple(scene_.settings.background) +
                  " is dropped (glTF has none)");
    }
    if (scene_.environment) notes_.note("the environment is dropped (glTF has none)");
  }

  // ---- the files ----

  std::vector<ExportedFile> files(const Json& sceneNodes) {
    Json doc;
    doc["asset"] = Json{{"generator", "crossray export"}, {"version", "2.0"}};
    if (!lights_.empty()) used_.insert("KHR_lights_punctual");
    if (!used_.empty())
      doc["extensionsUsed"] = Json(std::vector<std::string>(used_.begin(), used_.end()));
    if (!lights_.empty()) doc["extensions"] = Json{{"KHR_lights_punctual", {{"lights", lights_}}}};
    doc["scene"] = 0;
    doc["scenes"] = Json::array({Json{{"nodes", sceneNodes}}});
    doc["nodes"] = nodes_;
    doc["cameras"] = cameras_;
    if (!meshJson_.empty()) doc["meshes"] = meshJson_;
    if (!materialJson_.empty()) doc["materials"] = materialJson_;
    if (!textureJson_.empty()) {
      doc["textures"] = textureJson_;
      doc["images"] = imageJson_;
      doc["samplers"] = samplerJson_;
    }
    while (bin_.size() % 4 != 0) bin_.push_back('\0');
    if (!bin_.empty()) {
      Json buffer{{"byteLength", bin_.size()}};
      if (!binary_) buffer["uri"] = stem_ + ".bin";
      doc["buffers"] = Json::array({std::move(buffer)});
      doc["bufferViews"] = bufferViews_;
      doc["accessors"] = accessors_;
    }
    requireFinite(doc);
    // glTF's JSON is UTF-8: a name that is not gets U+FFFD for its bad bytes.
    std::vector<ExportedFile> out;
    if (!binary_) {
      out.push_back({mainName_, doc.dump(1, ' ', false, Json::error_handler_t::replace) + "\n"});
      if (!bin_.empty()) out.push_back({stem_ + ".bin", bin_});
      for (ExportedFile& f : sideFiles_) out.push_back(std::move(f));
      return out;
    }
    out.push_back({mainName_, glb(doc.dump(-1, ' ', false, Json::error_handler_t::replace))});
    return out;
  }

  // The binary container (glTF 2.0, 4.4): a 12-byte header, the JSON chunk padded with spaces
  // and the BIN chunk padded with zeros, each to 4 bytes.
  std::string glb(std::string json) const {
    while (json.size() % 4 != 0) json.push_back(' ');
    const auto u32 = [](std::string& s, std::uint32_t v) {
      for (int k = 0; k < 4; ++k) s.push_back(char((v >> (8 * k)) & 0xffu));  // little-endian
    };
    const std::size_t total = 12 + 8 + json.size() + (bin_.empty() ? 0 : 8 + bin_.size());
    if (total > 0xffffffffull)
      throw InputError("export: the scene is too large for a .glb (4 GiB)");
    std::string out;
    out.reserve(total);
    out += "glTF";
    u32(out, 2);
    u32(out, std::uint32_t(total));
    u32(out, std::uint32_t(json.size()));
    out += "JSON";
    out += json;
    if (!bin_.empty()) {
      u32(out, std::uint32_t(bin_.size()));
      out.append("BIN\0", 4);
      out += bin_;
    }
    return out;
  }

  const SceneDesc& scene_;
  bool binary_;
  const ExportOptions& options_;
  ExportApproximations& notes_;
  std::string stem_, mainName_;
  std::string bin_;
  Json bufferViews_ = Json::array(), accessors_ = Json::array(), nodes_ = Json::array();
  Json meshJson_ = Json::array(), materialJson_ = Json::array(), cameras_ = Json::array();
  Json lights_ = Json::array(), imageJson_ = Json::array(), textureJson_ = Json::array();
  Json samplerJson_ = Json::array();
  std::map<std::tuple<const void*, int, int>, Geometry> geometries_;
  int ownGeometries_ = 0;  // objects whose geometry is their own: the keys' last member
  std::map<std::pair<int, std::uint32_t>, int> meshes_;
  std::map<std::uint32_t, std::uint32_t> materials_;
  std::map<std::string, int> images_;
  std::map<std::pair<int, int>, int> samplers_;
  std::map<std::pair<int, int>, int> textures_;
  std::vector<ExportedFile> sideFiles_;
  std::set<std::string> used_;
  ExportTessellations tessellations_;
};

}  // namespace

std::vector<ExportedFile> exportGltf(const SceneDesc& scene, const std::string& mainName,
                                     bool binary, const ExportOptions& options,
                                     ExportApproximations& approximations) {
  return GltfWriter(scene, mainName, binary, options, approximations).run();
}

}  // namespace crossray
