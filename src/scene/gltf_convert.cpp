#include "scene/gltf_convert.hpp"

#include <cmath>
#include <limits>
#include <map>
#include <new>
#include <sstream>

#include "geometry/tangents.hpp"
#include "geometry/vertex_normals.hpp"
#include "math/errors.hpp"
#include "math/suggestions.hpp"
#include "scene/gltf_accessor.hpp"
#include "scene/gltf_files.hpp"
#include "scene/gltf_validate.hpp"

namespace crossray::gltf_detail {

namespace {

using tinygltf::Model;

// The meshes built may take this many times the byte budget: doubles where files store
// floats, 12-byte triangles where a strip stores one byte per index.
constexpr std::uintmax_t kMeshBytesPerBudgetByte = 4;

// The default camera and the orthographic and infinite perspective far planes (docs/gltf.md).
constexpr double kDefaultFilmAspect = 640.0 / 480.0;  // FilmDesc's default size, width / height
constexpr double kInfiniteFarPerNear = 1e5;
constexpr double kOrthoNearPerFar = 1e-6;

std::string number(double v) {
  std::ostringstream out;
  out.precision(17);
  out << v;
  return out.str();
}

// glTF's column-major matrix (element (row r, column c) at 4c + r, as GL stores it) into GLM's.
Mat4 fromColumnMajor(const std::vector<double>& m) {
  Mat4 out;
  for (int c = 0; c < 4; ++c) {
    for (int r = 0; r < 4; ++r) out[c][r] = m[std::size_t(4 * c + r)];
  }
  return out;
}

// A node's local transform: its matrix, or T * R * S (glTF 2.0, 3.5.2). glTF stores the
// rotation as (x, y, z, w); the book's quaternion is <w, x, y, z> (4.32).
Mat4 localMatrix(const tinygltf::Node& node) {
  if (!node.matrix.empty()) return fromColumnMajor(node.matrix);
  Mat4 t(1.0), r(1.0), s(1.0);
  if (!node.translation.empty())
    t[3] = Vec4(node.translation[0], node.translation[1], node.translation[2], 1.0);
  if (!node.rotation.empty()) {
    const auto& q = node.rotation;
    Quaternion rotation{q[3], q[0], q[1], q[2]};
    const double length = std::sqrt(rotation.norm2());  // validated non-zero
    rotation = {rotation.w / length, rotation.x / length, rotation.y / length, rotation.z / length};
    r = Mat4(rotation.toMatrix());  // (4.60)
  }
  for (std::size_t k = 0; k < node.scale.size(); ++k) s[int(k)][int(k)] = node.scale[k];
  return t * r * s;
}

bool finite(const Mat4& m) {
  for (int c = 0; c < 4; ++c) {
    for (int r = 0; r < 4; ++r) {
      if (!std::isfinite(m[c][r])) return false;
    }
  }
  return true;
}

TextureWrap wrapMode(int gl) {
  if (gl == 33071) return TextureWrap::ClampToEdge;
  if (gl == 33648) return TextureWrap::MirroredRepeat;
  return TextureWrap::Repeat;  // 10497, validated
}

const char* modeName(int mode) {
  switch (mode) {
    case TINYGLTF_MODE_POINTS: return "POINTS";
    case TINYGLTF_MODE_LINE: return "LINES";
    case TINYGLTF_MODE_LINE_LOOP: return "LINE_LOOP";
    case TINYGLTF_MODE_LINE_STRIP: return "LINE_STRIP";
    default: return "triangles";
  }
}

struct Primitive {
  std::shared_ptr<const TriangleMesh> mesh;  // null: skipped
  std::uint32_t material = 0;
};

class Converter {
 public:
  Converter(const Model& m, const PreparedAsset& prep, const GltfOptions& options,
            ConvertedGltf& out)
      : m_(m), prep_(prep), options_(options), out_(out), shown_(prep.shown) {}

  void run() {
    materials();
    meshes();
    placeScene();
    if (!m_.animations.empty()) {
      warn("", std::to_string(m_.animations.size()) +
                   " animation(s) ignored: the scene is shown as its nodes place it");
    }
    if (!m_.skins.empty()) {
      warn("", std::to_string(m_.skins.size()) +
                   " skin(s) ignored: skinned meshes are shown in their bind pose");
    }
    if (morphed_ > 0) {
      warn("", "morph targets of " + std::to_string(morphed_) +
                   " primitive(s) ignored: the base shape is used");
    }
  }

 private:
  [[noreturn]] void fail(const std::string& object, const std::string& message) const {
    throw InputError(shown_ + ": " + (object.empty() ? "" : object + ": ") + message);
  }
  void warn(const std::string& object, const std::string& message) {
    out_.asset.warnings.push_back(shown_ + ": " + (object.empty() ? "" : object + ": ") + message);
  }

  // ---- materials ----

  TextureSource imageSource(int image) {
    const ImageRef& ref = prep_.images[std::size_t(image)];
    const tinygltf::Image& img = m_.images[std::size_t(image)];
    TextureSource s;
    if (!ref.path.empty()) {
      s.path = ref.path;
      s.label = ref.path;
      s.mimeType = img.mimeType;
      return s;
    }
    s.label = shown_ + ": image " + std::to_string(image) +
              (img.name.empty() ? "" : " (" + img.name + ")");
    if (ref.bytes) {
      s.bytes = ref.bytes;
      s.mimeType = ref.mimeType.empty() ? img.mimeType : ref.mimeType;
      return s;
    }
    // A buffer view: its bytes, copied once per image (validated to lie in the buffer).
    auto& cached = viewImages_[image];
    if (!cached) {
      const tinygltf::BufferView& view = m_.bufferViews[std::size_t(img.bufferView)];
      const unsigned char* data = viewData(m_, img.bufferView, 0);
      cached = std::make_shared<const std::vector<std::uint8_t>>(data, data + view.byteLength);
    }
    s.bytes = cached;
    s.mimeType = img.mimeType;
    return s;
  }

  std::optional<TextureBinding> binding(int texture, int texCoord,
                                        const tinygltf::ExtensionMap& extensions,
                                        TextureEncoding encoding, const std::string& where) {
    if (texture < 0) return std::nullopt;
    TextureBinding b;
    b.encoding = encoding;
    b.where = shown_ + ": " + where;
    if (const auto it = extensions.find("KHR_texture_transform"); it != extensions.end()) {
      // glTF's order, kept by TextureBinding: st = T(offset) R(rotation) S(scale) uv.
      const tinygltf::Value& t = it->second;
      if (t.Has("offset"))
        b.offset = Vec2(t.Get("offset").Get(0).GetNumberAsDouble(),
                        t.Get("offset").Get(1).GetNumberAsDouble());
      if (t.Has("rotation")) b.rotation = t.Get("rotation").GetNumberAsDouble();
      if (t.Has("scale"))
        b.scale = Vec2(t.Get("scale").Get(0).GetNumberAsDouble(),
                       t.Get("scale").Get(1).GetNumberAsDouble());
      if (t.Has("texCoord")) {
        const int override = t.Get("texCoord").GetNumberAsInt();
        if (override != texCoord) {
          warn(where, "KHR_texture_transform texCoord " + std::to_string(override) +
                          " replaces texCoord " + std::to_string(texCoord));
        }
        texCoord = override;
      }
    }
    if (texCoord != 0) {
      warn(where, "uses TEXCOORD_" + std::to_string(texCoord) +
                      "; only TEXCOORD_0 is read, the map is dropped");
      return std::nullopt;
    }
    const tinygltf::Texture& tex = m_.textures[std::size_t(texture)];
    if (tex.source < 0) {
      warn(where, "texture " + std::to_string(texture) +
                      " has no source image (only an extension's); the map is dropped");
      return std::nullopt;
    }
    if (const std::string& missing = prep_.images[std::size_t(tex.source)].missing;
        !missing.empty()) {
      warn(where, "image " + std::to_string(tex.source) + " has no data (" + missing +
                      "); the map is dropped");
      return std::nullopt;
    }
    if (tex.sampler >= 0) {
      const tinygltf::Sampler& s = m_.samplers[std::size_t(tex.sampler)];
      b.wrapS = wrapMode(s.wrapS);
      b.wrapT = wrapMode(s.wrapT);
    }
    b.source = imageSource(tex.source);
    return b;
  }

  void materials() {
    for (std::size_t i = 0; i < m_.materials.size(); ++i) {
      const tinygltf::Material& mat = m_.materials[i];
      const std::string owner = "material " + std::to_string(i);
      const auto& pbr = mat.pbrMetallicRoughness;
      MaterialDesc d;
      d.name = mat.name.empty() ? owner : mat.name;
      d.where = SourceLocation{shown_, 0, 0};
      d.model = BrdfModel::MetallicRoughness;
      d.metallicRoughnessBrdf = options_.metallicRoughnessBrdf;
      d.diffuse = Color(pbr.baseColorFactor[0], pbr.baseColorFactor[1], pbr.baseColorFactor[2]);
      d.metallic = pbr.metallicFactor;
      d.roughness = pbr.roughnessFactor;
      double strength = 1.0;
      if (const auto it = mat.extensions.find("KHR_materials_emissive_strength");
          it != mat.extensions.end()) {
        if (it->second.Has("emissiveStrength"))
          strength = it->second.Get("emissiveStrength").GetNumberAsDouble();
      }
      d.emission =
          strength * Color(mat.emissiveFactor[0], mat.emissiveFactor[1], mat.emissiveFactor[2]);
      for (int k = 0; k < 3; ++k) {
        if (!(d.emission[k] >= 0.0 && d.emission[k] <= kMaxRadiance)) {
          fail(owner, "emissiveStrength x emissiveFactor = " + std::to_string(d.emission[k]) +
                          " is outside [0, 1e15], the radiance crossray renders");
        }
      }
      d.diffuseMap = binding(pbr.baseColorTexture.index, pbr.baseColorTexture.texCoord,
                             pbr.baseColorTexture.extensions, TextureEncoding::SRGB,
                             owner + " baseColorTexture");
      d.roughnessMap =
          binding(pbr.metallicRoughnessTexture.index, pbr.metallicRoughnessTexture.texCoord,
                  pbr.metallicRoughnessTexture.extensions, TextureEncoding::Linear,
                  owner + " metallicRoughnessTexture");
      d.normalMap =
          binding(mat.normalTexture.index, mat.normalTexture.texCoord, mat.normalTexture.extensions,
                  TextureEncoding::Linear, owner + " normalTexture");
      d.normalScale = mat.normalTexture.scale;
      d.occlusionMap = binding(mat.occlusionTexture.index, mat.occlusionTexture.texCoord,
                               mat.occlusionTexture.extensions, TextureEncoding::Linear,
                               owner + " occlusionTexture");
      if (d.occlusionMap) d.occlusionStrength = mat.occlusionTexture.strength;
      d.emissionMap = binding(mat.emissiveTexture.index, mat.emissiveTexture.texCoord,
                              mat.emissiveTexture.extensions, TextureEncoding::SRGB,
                              owner + " emissiveTexture");
      if (mat.alphaMode == "MASK") {
        d.alphaMode = AlphaMode::Mask;
        d.alphaCutoff = mat.alphaCutoff;
      } else if (mat.alphaMode == "BLEND") {
        d.alphaMode = AlphaMode::Blend;
      }
      d.alpha = pbr.baseColorFactor[3];
      d.doubleSided = mat.doubleSided;
      out_.asset.materials.push_back(std::move(d));
    }
  }

  std::uint32_t defaultMaterial() {
    if (!defaultMaterial_) {
      // glTF 2.0's default material (3.9.6): base colour 1, metallic 1, roughness 1.
      MaterialDesc d;
      d.name = "default";
      d.where = SourceLocation{shown_, 0, 0};
      d.model = BrdfModel::MetallicRoughness;
      d.metallicRoughnessBrdf = options_.metallicRoughnessBrdf;
      d.diffuse = Color(1.0);
      d.metallic = 1.0;
      d.roughness = 1.0;
      d.doubleSided = false;
      defaultMaterial_ = std::uint32_t(out_.asset.materials.size());
      out_.asset.materials.push_back(std::move(d));
    }
    return *defaultMaterial_;
  }

  // ---- meshes ----

  void spendMeshBytes(std::uintmax_t bytes, const std::string& owner) {
    const std::uintmax_t limit = options_.maxTotalBytes * kMeshBytesPerBudgetByte;
    if (bytes > limit - meshBytes_) {
      fail(owner, "the meshes built would take more than " + std::to_string(limit) + " bytes (" +
                      std::to_string(kMeshBytesPerBudgetByte) + " x the byte budget)");
    }
    meshBytes_ += bytes;
  }

  std::vector<std::uint32_t> indices(const tinygltf::Primitive& p, std::size_t vertices) const {
    std::vector<std::uint32_t> out;
    if (p.indices < 0) {
      out.resize(vertices);
      for (std::size_t i = 0; i < vertices; ++i) out[i] = std::uint32_t(i);
      return out;
    }
    out.resize(m_.accessors[std::size_t(p.indices)].count);
    // Validated: every index is below the vertex count.
    forEachElement(m_, p.indices,
                   [&](std::size_t i, const double* v) { out[i] = std::uint32_t(v[0]); });
    return out;
  }

  // Triangles in glTF's order (glTF 2.0, 3.7.2.1), counter-clockwise as in the file (7.23):
  // strip triangle i is (v_i, v_i+1, v_i+2) for even i and (v_i, v_i+2, v_i+1) for odd i;
  // fan triangle i is (v_i+1, v_i+2, v_0), kept as its rotation (v_0, v_i+1, v_i+2).
  void triangulate(int mode, const std::vector<std::uint32_t>& v, TriangleMesh& mesh,
                   const std::string& owner) {
    const std::size_t n = v.size();
    if (mode == TINYGLTF_MODE_TRIANGLES) {
      if (n % 3 != 0)
        warn(owner, std::to_string(n) + " indices are not a multiple of 3; the last " +
                        std::to_string(n % 3) + " are ignored");
      for (std::size_t i = 0; i + 2 < n; i += 3)
        mesh.triangles.push_back({v[i], v[i + 1], v[i + 2]});
    } else if (mode == TINYGLTF_MODE_TRIANGLE_STRIP) {
      for (std::size_t i = 0; i + 2 < n; ++i) {
        if (i % 2 == 0)
          mesh.triangles.push_back({v[i], v[i + 1], v[i + 2]});
        else
          mesh.triangles.push_back({v[i], v[i + 2], v[i + 1]});
      }
    } else {  // TRIANGLE_FAN
      for (std::size_t i = 0; i + 2 < n; ++i) mesh.triangles.push_back({v[0], v[i + 1], v[i + 2]});
    }
    if (mesh.triangles.empty()) warn(owner, "has no triangles");
  }

  Primitive primitive(const tinygltf::Primitive& p, const std::string& owner) {
    Primitive out;
    out.material = p.material >= 0 ? std::uint32_t(p.material) : defaultMaterial();
    if (p.mode != TINYGLTF_MODE_TRIANGLES && p.mode != TINYGLTF_MODE_TRIANGLE_STRIP &&
        p.mode != TINYGLTF_MODE_TRIANGLE_FAN) {
      warn(owner, std::string("mode ") + modeName(p.mode) + " is not rendered; skipped");
      return out;
    }
    const auto attribute = [&](const char* name) {
      const auto it = p.attributes.find(name);
      return it == p.attributes.end() ? -1 : it->second;
    };
    const int position = attribute("POSITION"), normal = attribute("NORMAL");
    const int tangent = attribute("TANGENT"), uv = attribute("TEXCOORD_0");
    if (position < 0) {
      warn(owner, "has no POSITION; skipped");
      return out;
    }
    if (!p.targets.empty()) ++morphed_;
    const std::size_t vertices = m_.accessors[std::size_t(position)].count;
    const std::size_t indexCount =
        p.indices >= 0 ? m_.accessors[std::size_t(p.indices)].count : vertices;
    const bool tangents = tangent >= 0 && normal >= 0;
    if (tangent >= 0 && normal < 0) {
      warn(owner,
           "has TANGENT but no NORMAL; glTF then asks for flat normals, and the tangents are "
           "ignored");
    }
    // Normals averaged on request come with the vertex tangents and signs of a smooth mesh.
    const bool averaged = normal < 0 && options_.normals.mode == VertexNormalMode::Smooth;
    spendMeshBytes(vertices * (sizeof(Vec3) * (1 + (normal >= 0) + tangents + 2 * averaged) +
                               sizeof(Vec2) * (uv >= 0) + sizeof(double) * (tangents + averaged)) +
                       indexCount * (sizeof(std::uint32_t) + sizeof(std::array<std::uint32_t, 3>)),
                   owner);
    auto mesh = std::make_shared<TriangleMesh>();
    mesh->positions.resize(vertices);
    forEachElement(m_, position, [&](std::size_t i, const double* v) {
      mesh->positions[i] = Vec3(v[0], v[1], v[2]);
    });
    if (normal >= 0) {
      mesh->normals.resize(vertices);
      forEachElement(m_, normal, [&](std::size_t i, const double* v) {
        mesh->normals[i] = Vec3(v[0], v[1], v[2]);
      });
    }
    if (tangents) {
      mesh->tangents.resize(vertices);
      mesh->tangentSigns.resize(vertices);
      bool signsOff = false;
      forEachElement(m_, tangent, [&](std::size_t i, const double* v) {
        mesh->tangents[i] = Vec3(v[0], v[1], v[2]);
        // glTF's B = w (N x T) points up the image (its normal maps' +Y); crossray's frame
        // has B = sign (N x T) along increasing t, down the image (7.40, docs/gltf.md).
        mesh->tangentSigns[i] = v[3] < 0.0 ? 1.0 : -1.0;
        signsOff = signsOff || std::abs(v[3]) != 1.0;
      });
      if (signsOff) warn(owner, "TANGENT has w other than +1 or -1; its sign is used");
    }
    if (uv >= 0) {
      // glTF's uv is used as (s, t) unchanged (texture/texture_desc.hpp, 7.17).
      mesh->uvs.resize(vertices);
      forEachElement(m_, uv,
                     [&](std::size_t i, const double* v) { mesh->uvs[i] = Vec2(v[0], v[1]); });
    }
    triangulate(p.mode, indices(p, vertices), *mesh, owner);
    addVertexNormals(*mesh, {}, options_.normals);  // without NORMAL: flat unless asked
    if (!tangents) addVertexTangents(*mesh);        // smooth meshes: the rule both pipelines share
    out.mesh = std::move(mesh);
    return out;
  }

  void meshes() {
    primitives_.resize(m_.meshes.size());
    for (std::size_t i = 0; i < m_.meshes.size(); ++i) {
      for (std::size_t k = 0; k < m_.meshes[i].primitives.size(); ++k) {
        if (prep_.primitivesWithoutData.count({int(i), int(k)})) {
          primitives_[i].push_back({});  // warned by the validator
          continue;
        }
        primitives_[i].push_back(
            primitive(m_.meshes[i].primitives[k],
                      "mesh " + std::to_string(i) + " primitive " + std::to_string(k)));
      }
    }
  }

  // ---- nodes ----

  std::vector<int> roots() {
    int scene = options_.scene;
    if (scene < 0) scene = m_.defaultScene >= 0 ? m_.defaultScene : 0;
    if (!m_.scenes.empty()) {
      if (std::size_t(scene) >= m_.scenes.size()) {
        fail("", "scene " + std::to_string(scene) + " does not exist (the file has " +
                     std::to_string(m_.scenes.size()) + " scene(s))");
      }
      return m_.scenes[std::size_t(scene)].nodes;
    }
    if (options_.scene > 0)
      fail("", "scene " + std::to_string(options_.scene) + " does not exist (the file has none)");
    std::vector<char> child(m_.nodes.size(), 0);
    for (const tinygltf::Node& n : m_.nodes) {
      for (int c : n.children) child[std::size_t(c)] = 1;
    }
    std::vector<int> out;
    for (std::size_t i = 0; i < m_.nodes.size(); ++i) {
      if (!child[i]) out.push_back(int(i));
    }
    if (!out.empty()) warn("", "the file has no scenes; every root node is placed");
    return out;
  }

  void placeScene() {
    struct Pending {
      int node;
      Mat4 parent;
    };
    std::vector<Pending> stack;
    const std::vector<int> r = roots();
    for (auto it = r.rbegin(); it != r.rend(); ++it) stack.push_back({*it, Mat4(1.0)});
    std::map<int, Mat4> cameraNodes;  // the scene's nodes with a camera, by index
    while (!stack.empty()) {
      const Pending p = stack.back();
      stack.pop_back();
      const tinygltf::Node& node = m_.nodes[std::size_t(p.node)];
      const std::string owner = "node " + std::to_string(p.node);
      const Mat4 world = p.parent * localMatrix(node);  // parent . child (column vectors)
      if (!finite(world)) fail(owner, "its world transform overflows");
      if (node.mesh >= 0) placeMesh(node, world, owner);
      if (node.camera >= 0) cameraNodes.emplace(p.node, world);
      if (const int light = nodeLight(node); light >= 0) placeLight(light, world, owner);
      for (auto it = node.children.rbegin(); it != node.children.rend(); ++it)
        stack.push_back({*it, world});
    }
    const int cameraNode = chooseCameraNode(cameraNodes);
    if (cameraNode >= 0) {
      placeCamera(m_.nodes[std::size_t(cameraNode)].camera, cameraNodes.at(cameraNode), cameraNode);
    }
    std::size_t cameras = 0;
    for (const tinygltf::Node& n : m_.nodes) cameras += n.camera >= 0;
    if (cameras > 1 && isAutoCamera()) {
      warn("", std::to_string(cameras) +
                   " nodes have cameras; the scene's camera node with the lowest "
                   "index is used (node " +
                   std::to_string(cameraNode) + ")");
    }
  }

  bool isAutoCamera() const { return options_.camera.empty() || options_.camera == "auto"; }

  // "0 'front', 1 'side'": the file's cameras, for messages.
  std::string cameraList() const {
    if (m_.cameras.empty()) return "the file has no cameras";
    std::string out = "the file's cameras are";
    for (std::size_t i = 0; i < m_.cameras.size(); ++i) {
      out += (i ? ", " : " ") + std::to_string(i);
      if (!m_.cameras[i].name.empty()) out += " '" + m_.cameras[i].name + "'";
    }
    return out;
  }

  // The node whose camera is used (-1: none): GltfOptions::camera among the scene's nodes with
  // a camera (by index).
  int chooseCameraNode(const std::map<int, Mat4>& placed) const {
    if (isAutoCamera()) return placed.empty() ? -1 : placed.begin()->first;
    const std::string& wanted = options_.camera;
    int camera = -1, node = -1;
    if (wanted.find_first_not_of("0123456789") == std::string::npos) {
      if (wanted.size() > 9 || std::stoul(wanted) >= m_.cameras.size())
        fail("", "camera " + wanted + " does not exist; " + cameraList());
      camera = int(std::stoul(wanted));
    } else {
      std::vector<std::string> names;
      for (std::size_t i = 0; i < m_.cameras.size(); ++i) {
        names.push_back(m_.cameras[i].name);
        if (m_.cameras[i].name == wanted && camera < 0) camera = int(i);
      }
      for (std::size_t i = 0; i < m_.nodes.size() && camera < 0; ++i) {
        if (m_.nodes[i].camera < 0) continue;
        names.push_back(m_.nodes[i].name);
        if (m_.nodes[i].name == wanted) node = int(i);
      }
      if (camera < 0 && node < 0) {
        fail("", "there is no camera or camera node named '" + wanted + "'" +
                     didYouMean(wanted, names) + "; " + cameraList());
      }
    }
    for (const auto& [index, world] : placed) {
      if (index == node || (node < 0 && m_.nodes[std::size_t(index)].camera == camera))
        return index;
    }
    fail("", (node >= 0 ? "node " + std::to_string(node) + " '" + wanted + "'"
                        : "camera " + std::to_string(camera) +
                              (m_.cameras[std::size_t(camera)].name.empty()
                                   ? ""
                                   : " '" + m_.cameras[std::size_t(camera)].name + "'")) +
                 " is not placed by any node of the scene; " + cameraList());
  }

  void placeMesh(const tinygltf::Node& node, const Mat4& world, const std::string& owner) {
    Transform toWorld;
    try {
      toWorld = Transform(world);
    } catch (const InputError& e) {
      // Zero scale hides a node (animations use it); there is nothing to render.
      warn(owner, std::string("its mesh is skipped: ") + e.what());
      return;
    }
    const auto& prims = primitives_[std::size_t(node.mesh)];
    const std::string base = node.name.empty() ? owner : node.name;
    for (std::size_t k = 0; k < prims.size(); ++k) {
      if (!prims[k].mesh) continue;
      if (out_.asset.objects.size() >= kMaxGltfObjects) {
        fail(owner, "the scene places more than " + std::to_string(kMaxGltfObjects) + " objects");
      }
      ObjectDesc o;
      o.name = prims.size() > 1 ? base + " primitive " + std::to_string(k) : base;
      o.mesh = prims[k].mesh;
      o.objectToWorld = toWorld;
      o.material = prims[k].material;
      o.where = SourceLocation{shown_, 0, 0};
      out_.bounds.extend(o.mesh->bounds().transformed(toWorld));
      out_.asset.objects.push_back(std::move(o));
    }
  }

  // The node's origin, its -z and its +y in world space (glTF 2.0, 3.10: a camera or light
  // looks down its node's -z with +y up).
  struct Frame {
    Vec3 origin, forward, up;
  };
  static Frame frame(const Mat4& world) {
    return {Vec3(world[3]), Mat3(world) * Vec3(0.0, 0.0, -1.0), Mat3(world) * Vec3(0.0, 1.0, 0.0)};
  }

  void placeLight(int index, const Mat4& world, const std::string& owner) {
    const tinygltf::Light& l = m_.lights[std::size_t(index)];
    if (l.type != "directional" && l.type != "point" && l.type != "spot") return;  // warned
    const Frame f = frame(world);
    LightDesc d;
    d.name = l.name.empty() ? "light " + std::to_string(index) : l.name;
    d.where = SourceLocation{shown_, 0, 0};
    const Color color = l.color.empty() ? Color(1.0) : Color(l.color[0], l.color[1], l.color[2]);
    // C0 (7.3-7.5): candela (point, spot) and lux (directional) taken as the radiometric scale
    // of the colour, as the glTF Sample Viewer takes them (docs/gltf.md, "Lights").
    d.color = color * l.intensity;
    for (int k = 0; k < 3; ++k) {
      if (!(d.color[k] >= 0.0 && d.color[k] <= kMaxRadiance)) {
        fail(owner, "light " + std::to_string(index) +
                        ": intensity x colour = " + std::to_string(d.color[k]) +
                        " is outside [0, 1e15], the radiance crossray renders");
      }
    }
    if (l.type != "point") {
      const double length = glm::length(f.forward);
      if (!(length > 0.0) || !std::isfinite(length)) {
        warn(owner, "light " + std::to_string(index) +
                        " is skipped: its node's transform has no -z direction");
        return;
      }
      d.direction = unitLightDirection(f.forward / length);
    }
    if (l.type == "directional") {
      d.type = LightType::Directional;
    } else {
      d.type = l.type == "point" ? LightType::Point : LightType::Spot;
      d.position = f.origin;
      // glTF's inverse-square falloff: 1 / d^2 is (7.3) with kc = kl = 0, kq = 1.
      d.attenuation = Vec3(0.0, 0.0, 1.0);
      if (l.range > 0.0) {
        warn(owner, "light " + std::to_string(index) + ": range " + number(l.range) +
                        " is ignored (no cutoff)");
      }
    }
    if (d.type == LightType::Spot) {
      // KHR_lights_punctual's cone falloff, with the file's angles (radians; validated).
      d.spotFalloff = SpotFalloff::Cone;
      d.innerConeAngle = l.spot.innerConeAngle;
      d.outerConeAngle = l.spot.outerConeAngle;
    }
    out_.asset.lights.push_back(std::move(d));
  }

  void placeCamera(int index, const Mat4& world, int node) {
    const tinygltf::Camera& c = m_.cameras[std::size_t(index)];
    const std::string owner = "node " + std::to_string(node) + " camera " + std::to_string(index);
    if (c.type == "perspective" && !(c.perspective.yfov < kPi)) {
      warn(owner, "is skipped: yfov " + number(c.perspective.yfov) + " is not less than pi");
      return;
    }
    const Frame f = frame(world);
    const double forward = glm::length(f.forward), up = glm::length(f.up);
    if (!(forward > 0.0 && up > 0.0) ||
        !(glm::length(glm::cross(f.forward, f.up)) > 1e-9 * forward * up)) {
      warn(owner, "is skipped: its node's transform has no proper -z and +y directions");
      return;
    }
    CameraDesc d;
    d.eye = f.origin;
    // A unit step, or one that still moves eyes far from the origin.
    d.lookAt = f.origin + (f.forward / forward) * std::max(1.0, glm::length(f.origin));
    d.up = f.up / up;
    if (c.type == "perspective") {
      const auto& p = c.perspective;
      d.projection = Projection::Perspective;
      // (5.27-5.28): tan(beta / 2) = a tan(alpha / 2), a = height / width.
      const double aspect =
          p.aspectRatio > 0.0 ? p.aspectRatio : kDefaultFilmAspect;  // width / height
      d.verticalFov = p.yfov;
      d.horizontalFov = 2.0 * std::atan(std::tan(0.5 * p.yfov) * aspect);
      if (p.aspectRatio > 0.0) out_.filmAspect = p.aspectRatio;
      d.nearPlane = p.znear;
      d.farPlane = p.zfar > 0.0 ? p.zfar : 0.0;  // 0: infinite, set once the bounds are known
    } else {
      const auto& o = c.orthographic;
      d.projection = Projection::Orthographic;
      d.orthoHalfWidth = std::abs(o.xmag);  // glTF's xmag is half the view's width
      out_.filmAspect = std::abs(o.xmag) / std::abs(o.ymag);
      d.farPlane = o.zfar;
      d.nearPlane = o.znear > 0.0 ? o.znear : kOrthoNearPerFar * o.zfar;
    }
    out_.asset.camera = d;
  }

 public:
  // After placing: an infinite perspective far plane becomes the larger of 1e5 near and
  // 1.01 times the distance from the eye to the farthest corner of the scene's bounds.
  void finishCamera() {
    if (!out_.asset.camera || out_.asset.camera->farPlane > 0.0) return;
    CameraDesc& d = *out_.asset.camera;
    double farthest = 0.0;
    if (!out_.bounds.empty()) {
      for (int i = 0; i < 8; ++i)
        farthest = std::max(farthest, glm::length(out_.bounds.corner(i) - d.eye));
    }
    d.farPlane = std::max(kInfiniteFarPerNear * d.nearPlane, 1.01 * farthest);
  }

 private:
  const Model& m_;
  const PreparedAsset& prep_;
  const GltfOptions& options_;
  ConvertedGltf& out_;
  std::string shown_;
  std::vector<std::vector<Primitive>> primitives_;
  std::map<int, std::shared_ptr<const std::vector<std::uint8_t>>> viewImages_;
  std::optional<std::uint32_t> defaultMaterial_;
  std::uintmax_t meshBytes_ = 0;
  std::size_t morphed_ = 0;
};

// tinygltf calls this for images in buffer views (data-URI and file images never reach it).
// It keeps nothing: the converter copies the bytes once the view is validated.
bool keepNoPixels(tinygltf::Image*, const int, std::string*, std::string*, int, int,
                  const unsigned char*, int, void*) {
  return true;
}

std::string trimmed(std::string s) {
  while (!s.empty() && (s.back() == '\n' || s.back() == ' ')) s.pop_back();
  for (char& c : s) {
    if (c == '\n') c = ';';
  }
  return s;
}

// Parses the prepared asset; appends to `readFiles` the buffer files tinygltf read.
Model parse(const PreparedAsset& prep, const GltfOptions& options,
            std::vector<std::string>& warnings, std::vector<std::string>& readFiles) {
  const std::size_t size = prep.binary ? prep.glb.size() : prep.json.size();
  if (size > std::numeric_limits<unsigned int>::max())
    throw InputError(prep.shown + ": larger than 4 GiB");
  FileGuard guard;
  guard.dir = prep.dir;
  guard.maxFileBytes = options.maxFileBytes;
  guard.allowance = prep.externalBufferBytes;
  tinygltf::TinyGLTF loader;
  loader.SetFsCallbacks(guardedFileCallbacks(guard));
  loader.SetImageLoader(&keepNoPixels, nullptr);
  Model model;
  std::string err, warn;
  const bool ok = prep.binary ? loader.LoadBinaryFromMemory(&model, &err, &warn, prep.glb.data(),
                                                            unsigned(size), prep.dir.string())
                              : loader.LoadASCIIFromString(&model, &err, &warn, prep.json.data(),
                                                           unsigned(size), prep.dir.string());
  if (!ok || !err.empty()) {
    std::string reason = trimmed(err);
    if (!guard.refusal.empty())
      reason = "refused to read " + guard.refusal + (reason.empty() ? "" : " (" + reason + ")");
    throw InputError(prep.shown + ": " +
                     (reason.empty() ? "tinygltf refused the file without saying why" : reason));
  }
  if (!warn.empty()) warnings.push_back(prep.shown + ": tinygltf: " + trimmed(warn));
  readFiles.insert(readFiles.end(), guard.readFiles.begin(), guard.readFiles.end());
  return model;
}

}  // namespace

ConvertedGltf loadAndConvert(const std::string& path, const GltfOptions& options) {
  try {
    ByteBudget budget(options.maxTotalBytes);
    PreparedAsset prep = prepareAsset(path, options, budget);
    ConvertedGltf out;
    out.asset.warnings = prep.warnings;
    out.asset.inputFiles.push_back(path);
    Model model = parse(prep, options, out.asset.warnings, out.asset.inputFiles);
    restoreModel(prep, model);
    validateModel(model, prep, options, out.asset.warnings);
    Converter converter(model, prep, options, out);
    converter.run();
    converter.finishCamera();
    return out;
  } catch (const InputError&) { throw; } catch (const std::bad_alloc&) {
    throw InputError(path + ": out of memory while loading the glTF file");
  } catch (const std::exception& e) { throw InputError(path + ": " + e.what()); }
}

}  // namespace crossray::gltf_detail
