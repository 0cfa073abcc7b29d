#include "scene/gltf_validate.hpp"

#include <cmath>
#include <set>
#include <sstream>

#include "math/errors.hpp"
#include "math/types.hpp"
#include "scene/gltf_accessor.hpp"

namespace crossray::gltf_detail {

namespace {

using tinygltf::Accessor;
using tinygltf::Model;

std::string number(double v) {
  std::ostringstream out;
  out.precision(17);
  out << v;
  return out.str();
}

std::string plural(std::size_t n, const char* kind) {
  const std::string k = kind;
  const bool es = k.size() >= 2 && (k.compare(k.size() - 2, 2, "sh") == 0 || k.back() == 's');
  return std::to_string(n) + " " + k + (n == 1 ? "" : es ? "es" : "s");
}

const char* componentName(int componentType) {
  switch (componentType) {
    case TINYGLTF_COMPONENT_TYPE_BYTE: return "BYTE";
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE: return "UNSIGNED_BYTE";
    case TINYGLTF_COMPONENT_TYPE_SHORT: return "SHORT";
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT: return "UNSIGNED_SHORT";
    case TINYGLTF_COMPONENT_TYPE_INT: return "INT";
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT: return "UNSIGNED_INT";
    case TINYGLTF_COMPONENT_TYPE_FLOAT: return "FLOAT";
    case TINYGLTF_COMPONENT_TYPE_DOUBLE: return "DOUBLE";
    default: return "unknown";
  }
}

const char* typeName(int type) {
  switch (type) {
    case TINYGLTF_TYPE_SCALAR: return "SCALAR";
    case TINYGLTF_TYPE_VEC2: return "VEC2";
    case TINYGLTF_TYPE_VEC3: return "VEC3";
    case TINYGLTF_TYPE_VEC4: return "VEC4";
    case TINYGLTF_TYPE_MAT2: return "MAT2";
    case TINYGLTF_TYPE_MAT3: return "MAT3";
    case TINYGLTF_TYPE_MAT4: return "MAT4";
    default: return "unknown";
  }
}

std::string describe(const Accessor& a) {
  return std::string(typeName(a.type)) + " " + componentName(a.componentType) +
         (a.normalized ? " normalized" : "");
}

// An attribute name "PREFIX_n" with n a decimal number: n, else -1.
int semanticIndex(const std::string& name, const std::string& prefix) {
  if (name.size() <= prefix.size() + 1 || name.compare(0, prefix.size(), prefix) != 0 ||
      name[prefix.size()] != '_') {
    return -1;
  }
  int n = 0;
  for (std::size_t i = prefix.size() + 1; i < name.size(); ++i) {
    if (name[i] < '0' || name[i] > '9' || n > 100000) return -1;
    n = n * 10 + (name[i] - '0');
  }
  return n;
}

bool inUnit(double v) { return v >= 0.0 && v <= 1.0; }

class Validator {
 public:
  Validator(const Model& m, PreparedAsset& prep, const GltfOptions& options,
            std::vector<std::string>& warnings)
      : m_(m), prep_(prep), shown_(prep.shown), options_(options), warnings_(warnings) {}

  void run() {
    viewMissing_.assign(m_.bufferViews.size(), "");
    accessorMissing_.assign(m_.accessors.size(), "");
    asset();
    extensions();
    bufferViews();
    for (std::size_t i = 0; i < m_.accessors.size(); ++i) accessor(i);
    images();
    samplers();
    textures();
    materials();
    meshes();
    cameras();
    lights();
    skins();
    nodes();
    scenes();
    animations();
  }

 private:
  [[noreturn]] void fail(const std::string& object, const std::string& message) const {
    throw InputError(shown_ + ": " + (object.empty() ? "" : object + ": ") + message);
  }
  void warn(const std::string& object, const std::string& message) {
    warnings_.push_back(shown_ + ": " + (object.empty() ? "" : object + ": ") + message);
  }

  // index -1 means "not given" where the property is optional.
  void reference(int index, std::size_t count, const std::string& owner, const std::string& field,
                 const char* kind, bool optional = true) const {
    if (optional && index == -1) return;
    if (index < 0 || std::size_t(index) >= count) {
      fail(owner, field + " " + std::to_string(index) + " does not exist (the file has " +
                      plural(count, kind) + ")");
    }
  }

  void asset() {
    auto major = [](const std::string& v) {
      const std::size_t dot = v.find('.');
      if (dot == std::string::npos || dot == 0 || dot + 1 == v.size()) return -1;
      for (std::size_t i = 0; i < v.size(); ++i) {
        if (i != dot && (v[i] < '0' || v[i] > '9')) return -1;
      }
      return std::stoi(v.substr(0, std::min<std::size_t>(dot, 6)));
    };
    const std::string& version = m_.asset.version;
    if (major(version) != 2) fail("asset", "version '" + version + "' is not glTF 2.x");
    const std::string& minimum = m_.asset.minVersion;
    if (!minimum.empty() && minimum != "2.0") {
      fail("asset", "minVersion '" + minimum + "': the file needs more than glTF 2.0");
    }
  }

  void extensions() {
    std::set<std::string> used(m_.extensionsUsed.begin(), m_.extensionsUsed.end());
    for (const std::string& name : m_.extensionsRequired) {
      if (!isSupportedExtension(name)) {
        fail("", "requires the extension " + name + ", which crossray does not support");
      }
      if (!used.count(name))
        warn("", "extension " + name + " is required but not in extensionsUsed");
    }
    for (const std::string& name : used) {
      if (!isSupportedExtension(name)) warn("", "extension " + name + " is not supported; ignored");
    }
  }

  void bufferViews() {
    for (std::size_t i = 0; i < m_.bufferViews.size(); ++i) {
      const tinygltf::BufferView& v = m_.bufferViews[i];
      const std::string owner = "bufferView " + std::to_string(i);
      reference(v.buffer, m_.buffers.size(), owner, "buffer", "buffer", false);
      const std::size_t b = std::size_t(v.buffer);
      // A buffer crossray does not read holds the views its byteLength allows, without data.
      const bool missing = b < prep_.bufferMissing.size() && !prep_.bufferMissing[b].empty();
      if (missing) viewMissing_[i] = "buffer " + std::to_string(b) + " " + prep_.bufferMissing[b];
      const std::size_t size =
          missing ? std::size_t(prep_.bufferBytes[b]) : m_.buffers[b].data.size();
      if (v.byteLength < 1) fail(owner, "byteLength must be at least 1");
      if (v.byteOffset > size || v.byteLength > size - v.byteOffset) {
        fail(owner, "bytes [" + std::to_string(v.byteOffset) + ", " +
                        std::to_string(v.byteOffset + v.byteLength) + ") are not inside buffer " +
                        std::to_string(v.buffer) + " (" + std::to_string(size) + " bytes)");
      }
      if (v.byteStride != 0 && (v.byteStride < 4 || v.byteStride > 252 || v.byteStride % 4 != 0)) {
        fail(owner,
             "byteStride " + std::to_string(v.byteStride) + " must be a multiple of 4 in [4, 252]");
      }
      if (v.byteStride != 0 && v.target == TINYGLTF_TARGET_ELEMENT_ARRAY_BUFFER) {
        fail(owner, "byteStride on a buffer view of indices (target ELEMENT_ARRAY_BUFFER)");
      }
      if (v.byteStride > v.byteLength) {
        fail(owner, "byteStride " + std::to_string(v.byteStride) + " is more than byteLength " +
                        std::to_string(v.byteLength));
      }
    }
  }

  // bytes [offset, offset + length) inside buffer view `view`.
  void inView(int view, std::uint64_t offset, std::uint64_t length, const std::string& owner,
              const std::string& what) const {
    const std::uint64_t size = m_.bufferViews[std::size_t(view)].byteLength;
    if (offset > size || length > size - offset) {
      fail(owner, what + " needs bytes [" + std::to_string(offset) + ", " +
                      std::to_string(offset + length) + ") of bufferView " + std::to_string(view) +
                      ", which has " + std::to_string(size));
    }
  }

  void aligned(std::uint64_t offset, std::size_t bytes, const std::string& owner,
               const std::string& what) const {
    if (offset % bytes != 0) {
      fail(owner, what + " " + std::to_string(offset) +
                      " is not a multiple of the component size " + std::to_string(bytes));
    }
  }

  void accessor(std::size_t i) {
    const Accessor& a = m_.accessors[i];
    const std::string owner = "accessor " + std::to_string(i);
    if (a.type == -1) {  // a type glTF does not define (prepareAsset has said so)
      accessorMissing_[i] = "its type is not a glTF 2.0 type";
      return;
    }
    const std::size_t bytes = componentBytes(a.componentType);
    if (bytes == 0) {
      fail(owner, "componentType " + std::to_string(a.componentType) + " (" +
                      componentName(a.componentType) + ") is not allowed in glTF 2.0");
    }
    if (elementShape(a.type).components() == 0)
      fail(owner, "unknown type " + std::to_string(a.type));
    if (a.normalized && (a.componentType == TINYGLTF_COMPONENT_TYPE_FLOAT ||
                         a.componentType == TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT)) {
      fail(owner, std::string("normalized applies only to 8- and 16-bit integers, not ") +
                      componentName(a.componentType));
    }
    if (a.count < 1) fail(owner, "count must be at least 1");
    const std::size_t element = elementBytes(a);
    // Reading an accessor makes as many elements as it counts, whatever its buffer holds
    // (sparse or zero-filled accessors need almost none).
    if (a.count > options_.maxTotalBytes / element) {
      fail(owner, "count " + std::to_string(a.count) + " x " + std::to_string(element) +
                      " bytes is more than the byte budget of " +
                      std::to_string(options_.maxTotalBytes));
    }
    reference(a.bufferView, m_.bufferViews.size(), owner, "bufferView", "buffer view");
    if (a.bufferView >= 0) {
      const tinygltf::BufferView& view = m_.bufferViews[std::size_t(a.bufferView)];
      if (view.byteStride != 0 && view.byteStride < element) {
        fail(owner, "bufferView " + std::to_string(a.bufferView) + "'s byteStride " +
                        std::to_string(view.byteStride) + " is less than the element size " +
                        std::to_string(element));
      }
      aligned(a.byteOffset, bytes, owner, "byteOffset");
      aligned(view.byteOffset + a.byteOffset, bytes, owner, "byteOffset + the view's byteOffset");
      const std::uint64_t stride = strideBytes(a, view);
      inView(a.bufferView, a.byteOffset, stride * (a.count - 1) + lastElementBytes(a), owner,
             "count " + std::to_string(a.count) + " of " + std::to_string(element) +
                 "-byte elements at stride " + std::to_string(stride) + " from byteOffset " +
                 std::to_string(a.byteOffset));
      accessorMissing_[i] = viewMissing_[std::size_t(a.bufferView)];
    }
    if (a.sparse.isSparse) sparse(a, owner, i);
    if (!accessorMissing_[i].empty()) return;  // no data to look at
    bounds(a, owner);
    if (a.componentType == TINYGLTF_COMPONENT_TYPE_FLOAT) nonFinite(i, owner);
  }

  // The last element needs no padding after its last column (glTF 2.0, 3.6.2.4).
  static std::size_t lastElementBytes(const Accessor& a) {
    const ElementShape s = elementShape(a.type);
    return (s.columns - 1) * columnStride(a) + s.rows * componentBytes(a.componentType);
  }

  // Floats that are not finite: an error where meshes use them, else worth a warning.
  void nonFinite(std::size_t i, const std::string& owner) {
    const std::size_t n = elementShape(m_.accessors[i].type).components();
    bool found = false;
    forEachElement(m_, int(i), [&](std::size_t, const double* v) {
      for (std::size_t k = 0; k < n; ++k) found = found || !std::isfinite(v[k]);
    });
    if (found) warn(owner, "holds values that are not finite (NaN or infinity)");
  }

  void sparse(const Accessor& a, const std::string& owner, std::size_t i) {
    const auto& s = a.sparse;
    const std::string where = owner + " sparse";
    if (s.count < 1 || std::size_t(s.count) > a.count) {
      fail(where,
           "count " + std::to_string(s.count) + " must be in [1, " + std::to_string(a.count) + "]");
    }
    reference(s.indices.bufferView, m_.bufferViews.size(), where, "indices.bufferView",
              "buffer view", false);
    reference(s.values.bufferView, m_.bufferViews.size(), where, "values.bufferView", "buffer view",
              false);
    const std::size_t indexBytes = componentBytes(s.indices.componentType);
    if (s.indices.componentType != TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE &&
        s.indices.componentType != TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT &&
        s.indices.componentType != TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT) {
      fail(where, std::string("indices.componentType must be UNSIGNED_BYTE, UNSIGNED_SHORT or "
                              "UNSIGNED_INT, got ") +
                      componentName(s.indices.componentType));
    }
    if (s.indices.byteOffset < 0 || s.values.byteOffset < 0) fail(where, "byteOffset is negative");
    aligned(std::uint64_t(s.indices.byteOffset), indexBytes, where, "indices.byteOffset");
    aligned(std::uint64_t(s.values.byteOffset), componentBytes(a.componentType), where,
            "values.byteOffset");
    inView(s.indices.bufferView, std::uint64_t(s.indices.byteOffset),
           std::uint64_t(s.count) * indexBytes, where, "indices");
    inView(s.values.bufferView, std::uint64_t(s.values.byteOffset),
           std::uint64_t(s.count - 1) * elementBytes(a) + lastElementBytes(a), where, "values");
    for (int view : {s.indices.bufferView, s.values.bufferView}) {
      if (!viewMissing_[std::size_t(view)].empty())
        accessorMissing_[i] = viewMissing_[std::size_t(view)];
    }
    if (!accessorMissing_[i].empty()) return;
    std::int64_t previous = -1;
    forEachSparseIndex(m_, a, [&](std::size_t k, std::uint32_t target) {
      if (target >= a.count) {
        fail(where, "index " + std::to_string(target) + " (entry " + std::to_string(k) +
                        ") is not below the accessor's count " + std::to_string(a.count));
      }
      if (std::int64_t(target) <= previous) {
        fail(where, "indices must increase; entry " + std::to_string(k) + " is " +
                        std::to_string(target) + " after " + std::to_string(previous));
      }
      previous = target;
    });
  }

  // Declared min and max must bound the data (a mismatch is reported, the data is used).
  // An accessor without a buffer view is zeros "for the application to fill" (glTF 2.0,
  // 3.6.2.1): its bounds describe that data, not the zeros.
  void bounds(const Accessor& a, const std::string& owner) {
    if ((a.minValues.empty() && a.maxValues.empty()) || a.bufferView < 0) return;
    const std::size_t n = elementShape(a.type).components();
    if ((!a.minValues.empty() && a.minValues.size() != n) ||
        (!a.maxValues.empty() && a.maxValues.size() != n)) {
      fail(owner, "min and max must have " + std::to_string(n) + " entries");
    }
    std::vector<double> lo(n, kInfinity), hi(n, -kInfinity);
    forEachElement(m_, int(&a - m_.accessors.data()), [&](std::size_t, const double* v) {
      for (std::size_t k = 0; k < n; ++k) {
        lo[k] = std::min(lo[k], v[k]);
        hi[k] = std::max(hi[k], v[k]);
      }
    });
    // Files store min and max as decimal text of float32 (or integer) values: a relative
    // 1e-6 is well above that rounding and far below any real mismatch.
    auto differs = [](double declared, double actual) {
      return std::abs(declared - actual) > 1e-6 * std::max(1.0, std::abs(actual));
    };
    for (std::size_t k = 0; k < n; ++k) {
      const bool badMin = !a.minValues.empty() && differs(a.minValues[k], lo[k]);
      const bool badMax = !a.maxValues.empty() && differs(a.maxValues[k], hi[k]);
      if (badMin || badMax) {
        warn(owner, "declared " + std::string(badMin ? "min" : "max") + " of component " +
                        std::to_string(k) + " is " +
                        number(badMin ? a.minValues[k] : a.maxValues[k]) + ", the data's is " +
                        number(badMin ? lo[k] : hi[k]) + "; the data is used");
        return;
      }
    }
  }

  void images() {
    for (std::size_t i = 0; i < m_.images.size(); ++i) {
      const tinygltf::Image& image = m_.images[i];
      const std::string owner = "image " + std::to_string(i);
      reference(image.bufferView, m_.bufferViews.size(), owner, "bufferView", "buffer view");
      if (image.bufferView >= 0) {
        if (image.mimeType.empty()) fail(owner, "an image in a buffer view needs a mimeType");
        if (m_.bufferViews[std::size_t(image.bufferView)].byteStride != 0) {
          fail(owner, "bufferView " + std::to_string(image.bufferView) + " has a byteStride");
        }
        const std::string& missing = viewMissing_[std::size_t(image.bufferView)];
        if (!missing.empty() && i < prep_.images.size()) prep_.images[i].missing = missing;
      }
    }
  }

  void samplers() {
    auto wrap = [](int w) { return w == 10497 || w == 33071 || w == 33648; };
    auto mag = [](int f) { return f == -1 || f == 9728 || f == 9729; };
    auto min = [](int f) { return f == -1 || f == 9728 || f == 9729 || (f >= 9984 && f <= 9987); };
    for (std::size_t i = 0; i < m_.samplers.size(); ++i) {
      const tinygltf::Sampler& s = m_.samplers[i];
      const std::string owner = "sampler " + std::to_string(i);
      if (!wrap(s.wrapS))
        fail(owner, "wrapS " + std::to_string(s.wrapS) + " is not 10497, 33071 or 33648");
      if (!wrap(s.wrapT))
        fail(owner, "wrapT " + std::to_string(s.wrapT) + " is not 10497, 33071 or 33648");
      if (!mag(s.magFilter))
        fail(owner, "magFilter " + std::to_string(s.magFilter) + " is not 9728 or 9729");
      if (!min(s.minFilter))
        fail(owner, "minFilter " + std::to_string(s.minFilter) + " is not a GL filter");
    }
  }

  void textures() {
    for (std::size_t i = 0; i < m_.textures.size(); ++i) {
      const tinygltf::Texture& t = m_.textures[i];
      const std::string owner = "texture " + std::to_string(i);
      reference(t.source, m_.images.size(), owner, "source", "image");
      reference(t.sampler, m_.samplers.size(), owner, "sampler", "sampler");
    }
  }

  void vec2(const tinygltf::Value& v, const std::string& owner, const char* key) const {
    if (!v.IsArray() || v.ArrayLen() != 2 || !v.Get(0).IsNumber() || !v.Get(1).IsNumber()) {
      fail(owner, std::string("KHR_texture_transform ") + key + " must be two numbers");
    }
  }

  void textureInfo(int index, int texCoord, const tinygltf::ExtensionMap& extensions,
                   const std::string& owner) const {
    reference(index, m_.textures.size(), owner, "index", "texture");
    if (texCoord < 0) fail(owner, "texCoord " + std::to_string(texCoord) + " is negative");
    const auto it = extensions.find("KHR_texture_transform");
    if (it == extensions.end()) return;
    const tinygltf::Value& t = it->second;
    if (!t.IsObject()) fail(owner, "KHR_texture_transform must be an object");
    if (t.Has("offset")) vec2(t.Get("offset"), owner, "offset");
    if (t.Has("scale")) vec2(t.Get("scale"), owner, "scale");
    if (t.Has("rotation") && !t.Get("rotation").IsNumber()) {
      fail(owner, "KHR_texture_transform rotation must be a number");
    }
    if (t.Has("texCoord") &&
        !(t.Get("texCoord").IsInt() && t.Get("texCoord").GetNumberAsInt() >= 0)) {
      fail(owner, "KHR_texture_transform texCoord must be a non-negative integer");
    }
  }

  void factor(double v, const std::string& owner, const std::string& name) const {
    if (!inUnit(v)) fail(owner, name + " " + number(v) + " is outside [0, 1]");
  }

  void materials() {
    for (std::size_t i = 0; i < m_.materials.size(); ++i) {
      const tinygltf::Material& mat = m_.materials[i];
      const std::string owner = "material " + std::to_string(i);
      const tinygltf::PbrMetallicRoughness& pbr = mat.pbrMetallicRoughness;
      if (pbr.baseColorFactor.size() != 4) fail(owner, "baseColorFactor must have 4 entries");
      for (double v : pbr.baseColorFactor) factor(v, owner, "a baseColorFactor entry");
      factor(pbr.metallicFactor, owner, "metallicFactor");
      factor(pbr.roughnessFactor, owner, "roughnessFactor");
      if (mat.emissiveFactor.size() != 3) fail(owner, "emissiveFactor must have 3 entries");
      for (double v : mat.emissiveFactor) factor(v, owner, "an emissiveFactor entry");
      if (mat.alphaMode != "OPAQUE" && mat.alphaMode != "MASK" && mat.alphaMode != "BLEND") {
        fail(owner, "alphaMode '" + mat.alphaMode + "' is not OPAQUE, MASK or BLEND");
      }
      if (!(mat.alphaCutoff >= 0.0))
        fail(owner, "alphaCutoff " + number(mat.alphaCutoff) + " is negative");
      factor(mat.occlusionTexture.strength, owner, "occlusionTexture strength");
      textureInfo(pbr.baseColorTexture.index, pbr.baseColorTexture.texCoord,
                  pbr.baseColorTexture.extensions, owner + " baseColorTexture");
      textureInfo(pbr.metallicRoughnessTexture.index, pbr.metallicRoughnessTexture.texCoord,
                  pbr.metallicRoughnessTexture.extensions, owner + " metallicRoughnessTexture");
      textureInfo(mat.normalTexture.index, mat.normalTexture.texCoord, mat.normalTexture.extensions,
                  owner + " normalTexture");
      textureInfo(mat.occlusionTexture.index, mat.occlusionTexture.texCoord,
                  mat.occlusionTexture.extensions, owner + " occlusionTexture");
      textureInfo(mat.emissiveTexture.index, mat.emissiveTexture.texCoord,
                  mat.emissiveTexture.extensions, owner + " emissiveTexture");
      if (const auto it = mat.extensions.find("KHR_materials_emissive_strength");
          it != mat.extensions.end()) {
        const tinygltf::Value& e = it->second;
        if (!e.IsObject()) fail(owner, "KHR_materials_emissive_strength must be an object");
        if (e.Has("emissiveStrength")) {
          const tinygltf::Value& s = e.Get("emissiveStrength");
          if (!s.IsNumber() || !(s.GetNumberAsDouble() >= 0.0)) {
            fail(owner,
                 "KHR_materials_emissive_strength emissiveStrength must be a non-negative number");
          }
        }
      }
    }
  }

  void attributeFormat(const std::string& owner, const std::string& name, const Accessor& a) {
    const int ct = a.componentType;
    const bool isFloat = ct == TINYGLTF_COMPONENT_TYPE_FLOAT;
    const bool normalizedSmall = a.normalized && (ct == TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE ||
                                                  ct == TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT);
    bool ok = true;
    std::string expected;
    if (name == "POSITION" || name == "NORMAL") {
      ok = a.type == TINYGLTF_TYPE_VEC3 && isFloat;
      expected = "VEC3 FLOAT";
    } else if (name == "TANGENT") {
      ok = a.type == TINYGLTF_TYPE_VEC4 && isFloat;
      expected = "VEC4 FLOAT";
    } else if (semanticIndex(name, "TEXCOORD") >= 0) {
      ok = a.type == TINYGLTF_TYPE_VEC2 && (isFloat || normalizedSmall);
      expected = "VEC2 FLOAT or normalized UNSIGNED_BYTE/UNSIGNED_SHORT";
    } else if (semanticIndex(name, "COLOR") >= 0) {
      ok = (a.type == TINYGLTF_TYPE_VEC3 || a.type == TINYGLTF_TYPE_VEC4) &&
           (isFloat || normalizedSmall);
      expected = "VEC3/VEC4 FLOAT or normalized UNSIGNED_BYTE/UNSIGNED_SHORT";
    } else if (semanticIndex(name, "JOINTS") >= 0) {
      ok = a.type == TINYGLTF_TYPE_VEC4 && !a.normalized &&
           (ct == TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE ||
            ct == TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT);
      expected = "VEC4 UNSIGNED_BYTE/UNSIGNED_SHORT";
    } else if (semanticIndex(name, "WEIGHTS") >= 0) {
      ok = a.type == TINYGLTF_TYPE_VEC4 && (isFloat || normalizedSmall);
      expected = "VEC4 FLOAT or normalized UNSIGNED_BYTE/UNSIGNED_SHORT";
    } else if (name.empty() || name[0] != '_') {
      warn(owner, "attribute " + name + " is not a glTF attribute; ignored");
      return;
    } else {
      // Application-specific: any type but 32-bit integers, which vertex data may not use.
      if (ct == TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT) {
        warn(owner,
             "attribute " + name + " is UNSIGNED_INT, which vertex attributes may not be; ignored");
      }
      return;
    }
    if (!ok) fail(owner, "attribute " + name + " must be " + expected + ", got " + describe(a));
  }

  // Every float the mesh attributes hold is finite (positions become geometry; NaN normals
  // or uvs would reach shading).
  void finite(int index, const std::string& owner, const std::string& name) const {
    const Accessor& a = m_.accessors[std::size_t(index)];
    if (a.componentType != TINYGLTF_COMPONENT_TYPE_FLOAT) return;
    const std::size_t n = elementShape(a.type).components();
    forEachElement(m_, index, [&](std::size_t i, const double* v) {
      for (std::size_t k = 0; k < n; ++k) {
        if (!std::isfinite(v[k])) {
          fail(owner, name + " (accessor " + std::to_string(index) + ") element " +
                          std::to_string(i) + " is not finite");
        }
      }
    });
  }

  void primitive(const tinygltf::Primitive& p, const std::string& owner, int mesh, int k) {
    reference(p.material, m_.materials.size(), owner, "material", "material");
    // Geometry in a buffer crossray does not read (valid glTF: "provided by other means").
    for (const auto& [name, accessor] : p.attributes) {
      reference(accessor, m_.accessors.size(), owner, "attribute " + name + ": accessor",
                "accessor", false);
    }
    reference(p.indices, m_.accessors.size(), owner, "indices", "accessor");
    std::vector<std::pair<std::string, int>> used(p.attributes.begin(), p.attributes.end());
    if (p.indices >= 0) used.emplace_back("indices", p.indices);
    for (const auto& [name, accessor] : used) {
      const std::string& missing = accessorMissing_[std::size_t(accessor)];
      if (!missing.empty() && m_.accessors[std::size_t(accessor)].type != -1) {
        warn(owner, name + " (accessor " + std::to_string(accessor) + ") has no data: " + missing +
                        "; the primitive is skipped");
        prep_.primitivesWithoutData.insert({mesh, k});
        return;
      }
    }
    if (p.mode < TINYGLTF_MODE_POINTS || p.mode > TINYGLTF_MODE_TRIANGLE_FAN) {
      fail(owner, "mode " + std::to_string(p.mode) + " is not in [0, 6]");
    }
    std::size_t vertices = 0;
    std::string first;
    std::set<std::string> names;
    for (const auto& [name, index] : p.attributes) {
      reference(index, m_.accessors.size(), owner, "attribute " + name + ": accessor", "accessor",
                false);
      const Accessor& a = m_.accessors[std::size_t(index)];
      attributeFormat(owner, name, a);
      if (name == "POSITION" && (a.minValues.empty() || a.maxValues.empty())) {
        warn(owner, "POSITION (accessor " + std::to_string(index) +
                        ") has no min and max, which glTF requires");
      }
      if (first.empty()) {
        first = name;
        vertices = a.count;
      } else if (a.count != vertices) {
        fail(owner, "attribute " + name + " has " + std::to_string(a.count) + " elements, " +
                        first + " has " + std::to_string(vertices));
      }
      if (a.bufferView >= 0) {
        const std::uint64_t offset =
            m_.bufferViews[std::size_t(a.bufferView)].byteOffset + a.byteOffset;
        const std::size_t stride = strideBytes(a, m_.bufferViews[std::size_t(a.bufferView)]);
        if (offset % 4 != 0 || stride % 4 != 0) {
          warn(owner, "attribute " + name + " is not 4-byte aligned as glTF requires; read anyway");
        }
      }
      finite(index, owner, name);
      names.insert(name);
    }
    std::size_t joints = 0, weights = 0;
    for (const std::string& name : names) {
      joints += semanticIndex(name, "JOINTS") >= 0;
      weights += semanticIndex(name, "WEIGHTS") >= 0;
      if (semanticIndex(name, "COLOR") >= 0)
        warn(owner, "attribute " + name + " (vertex colours) is not rendered");
    }
    if (joints != weights) {
      warn(owner, "has " + std::to_string(joints) + " JOINTS and " + std::to_string(weights) +
                      " WEIGHTS attributes");
    }
    for (const std::string& name : names) {
      for (const char* prefix : {"TEXCOORD", "COLOR", "JOINTS", "WEIGHTS"}) {
        const int n = semanticIndex(name, prefix);
        if (n > 0 && !names.count(std::string(prefix) + "_" + std::to_string(n - 1))) {
          warn(owner, "attribute " + name + " has no " + prefix + "_" + std::to_string(n - 1));
        }
      }
    }
    if (p.indices >= 0) {
      reference(p.indices, m_.accessors.size(), owner, "indices", "accessor", false);
      const Accessor& a = m_.accessors[std::size_t(p.indices)];
      const int ct = a.componentType;
      if (a.type != TINYGLTF_TYPE_SCALAR || a.normalized ||
          (ct != TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE &&
           ct != TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT &&
           ct != TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT)) {
        fail(owner, "indices (accessor " + std::to_string(p.indices) +
                        ") must be SCALAR UNSIGNED_BYTE, UNSIGNED_SHORT or UNSIGNED_INT, got " +
                        describe(a));
      }
      if (a.bufferView >= 0 && m_.bufferViews[std::size_t(a.bufferView)].byteStride != 0) {
        fail(owner, "indices (accessor " + std::to_string(p.indices) +
                        ") lie in a buffer view with a byteStride");
      }
      const double restart = ct == TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE    ? 255.0
                             : ct == TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT ? 65535.0
                                                                            : 4294967295.0;
      if (p.attributes.count("POSITION")) {
        forEachElement(m_, p.indices, [&](std::size_t i, const double* v) {
          if (v[0] >= double(vertices) || v[0] == restart) {
            fail(owner, "index " + std::to_string(i) + " (accessor " + std::to_string(p.indices) +
                            ") is " + number(v[0]) +
                            (v[0] == restart ? ", the primitive restart value" : "") +
                            "; the primitive has " + std::to_string(vertices) + " vertices");
          }
        });
      }
    }
    for (std::size_t t = 0; t < p.targets.size(); ++t) {
      for (const auto& [name, index] : p.targets[t]) {
        reference(index, m_.accessors.size(), owner,
                  "morph target " + std::to_string(t) + " " + name, "accessor", false);
      }
    }
  }

  void meshes() {
    for (std::size_t i = 0; i < m_.meshes.size(); ++i) {
      const tinygltf::Mesh& mesh = m_.meshes[i];
      if (mesh.primitives.empty()) warn("mesh " + std::to_string(i), "has no primitives");
      std::size_t targets = mesh.primitives.empty() ? 0 : mesh.primitives[0].targets.size();
      for (std::size_t k = 0; k < mesh.primitives.size(); ++k) {
        const std::string owner = "mesh " + std::to_string(i) + " primitive " + std::to_string(k);
        primitive(mesh.primitives[k], owner, int(i), int(k));
        if (mesh.primitives[k].targets.size() != targets) {
          warn(owner, "has a different number of morph targets than primitive 0");
        }
      }
      if (!mesh.weights.empty() && mesh.weights.size() != targets) {
        warn("mesh " + std::to_string(i), "has " + std::to_string(mesh.weights.size()) +
                                              " weights for " + std::to_string(targets) +
                                              " morph targets");
      }
    }
  }

  void cameras() {
    for (std::size_t i = 0; i < m_.cameras.size(); ++i) {
      const tinygltf::Camera& c = m_.cameras[i];
      const std::string owner = "camera " + std::to_string(i);
      if (c.type == "perspective") {
        const auto& p = c.perspective;
        if (!(p.yfov > 0.0)) fail(owner, "yfov " + number(p.yfov) + " must be positive");
        if (!(p.yfov < kPi))
          warn(owner, "yfov " + number(p.yfov) + " is not less than pi; the camera cannot be used");
        if (!(p.znear > 0.0)) fail(owner, "znear " + number(p.znear) + " must be positive");
        if (p.zfar != 0.0 && !(p.zfar > p.znear)) {
          fail(owner, "zfar " + number(p.zfar) + " must be greater than znear " + number(p.znear));
        }
        if (p.aspectRatio < 0.0)
          fail(owner, "aspectRatio " + number(p.aspectRatio) + " must be positive");
      } else if (c.type == "orthographic") {
        const auto& o = c.orthographic;
        if (o.xmag == 0.0 || o.ymag == 0.0) fail(owner, "xmag and ymag must not be zero");
        if (o.xmag < 0.0 || o.ymag < 0.0)
          warn(owner, "negative xmag or ymag; its magnitude is used");
        if (!(o.znear >= 0.0)) fail(owner, "znear " + number(o.znear) + " must not be negative");
        if (!(o.zfar > o.znear)) {
          fail(owner, "zfar " + number(o.zfar) + " must be greater than znear " + number(o.znear));
        }
      } else {
        fail(owner, "type '" + c.type + "' is not perspective or orthographic");
      }
    }
  }

  void lights() {
    if (const auto it = m_.extensions.find("KHR_lights_punctual"); it != m_.extensions.end()) {
      if (!it->second.IsObject() || !it->second.Has("lights"))
        warn("KHR_lights_punctual", "has no 'lights'");
    }
    for (std::size_t i = 0; i < m_.lights.size(); ++i) {
      const tinygltf::Light& l = m_.lights[i];
      const std::string owner = "KHR_lights_punctual light " + std::to_string(i);
      if (l.type != "directional" && l.type != "point" && l.type != "spot") {
        warn(owner,
             "type '" + l.type + "' is not directional, point or spot; the light is ignored");
        continue;
      }
      if (!l.color.empty() && l.color.size() != 3) fail(owner, "color must have 3 entries");
      for (double v : l.color) factor(v, owner, "a color entry");
      if (!(l.intensity >= 0.0)) fail(owner, "intensity " + number(l.intensity) + " is negative");
      if (l.range < 0.0) fail(owner, "range " + number(l.range) + " is negative");
      if (l.type == "spot") {
        const double inner = l.spot.innerConeAngle, outer = l.spot.outerConeAngle;
        if (!(inner >= 0.0 && inner < outer && outer <= 0.5 * kPi)) {
          fail(owner, "spot angles need 0 <= innerConeAngle < outerConeAngle <= pi/2, got " +
                          number(inner) + " and " + number(outer));
        }
      }
    }
  }

  void skins() {
    for (std::size_t i = 0; i < m_.skins.size(); ++i) {
      const tinygltf::Skin& s = m_.skins[i];
      const std::string owner = "skin " + std::to_string(i);
      reference(s.inverseBindMatrices, m_.accessors.size(), owner, "inverseBindMatrices",
                "accessor");
      reference(s.skeleton, m_.nodes.size(), owner, "skeleton", "node");
      if (s.joints.empty()) fail(owner, "has no joints");
      for (int j : s.joints) reference(j, m_.nodes.size(), owner, "joint", "node", false);
    }
  }

  void nodes() {
    const std::size_t n = m_.nodes.size();
    std::vector<int> parent(n, -1);
    for (std::size_t i = 0; i < n; ++i) {
      const tinygltf::Node& node = m_.nodes[i];
      const std::string owner = "node " + std::to_string(i);
      reference(node.mesh, m_.meshes.size(), owner, "mesh", "mesh");
      reference(node.camera, m_.cameras.size(), owner, "camera", "camera");
      reference(node.skin, m_.skins.size(), owner, "skin", "skin");
      if (node.extensions.count("KHR_lights_punctual")) {
        const tinygltf::Value& e = node.extensions.at("KHR_lights_punctual");
        if (!e.IsObject() || !e.Get("light").IsInt()) {
          fail(owner, "KHR_lights_punctual must be an object with an integer 'light'");
        }
        reference(e.Get("light").GetNumberAsInt(), m_.lights.size(), owner,
                  "KHR_lights_punctual light", "light", false);
      }
      if (!node.matrix.empty()) {
        if (node.matrix.size() != 16) fail(owner, "matrix must have 16 entries");
        // Column-major: the bottom row is entries 3, 7, 11, 15.
        if (node.matrix[3] != 0.0 || node.matrix[7] != 0.0 || node.matrix[11] != 0.0 ||
            node.matrix[15] != 1.0) {
          fail(owner, "matrix is not affine (its bottom row must be 0 0 0 1)");
        }
      }
      if (!node.translation.empty() && node.translation.size() != 3)
        fail(owner, "translation must have 3 entries");
      if (!node.scale.empty() && node.scale.size() != 3) fail(owner, "scale must have 3 entries");
      if (!node.rotation.empty()) {
        if (node.rotation.size() != 4) fail(owner, "rotation must have 4 entries");
        const double length =
            std::sqrt(node.rotation[0] * node.rotation[0] + node.rotation[1] * node.rotation[1] +
                      node.rotation[2] * node.rotation[2] + node.rotation[3] * node.rotation[3]);
        if (!(length > 0.0)) fail(owner, "rotation is the zero quaternion");
        // glTF asks for unit quaternions; the validator allows float rounding (about 1e-6).
        if (std::abs(length - 1.0) > 1e-5) {
          warn(owner, "rotation has length " + number(length) + ", not 1; it is normalized");
        }
      }
      for (int child : node.children) {
        reference(child, n, owner, "child", "node", false);
        const std::size_t c = std::size_t(child);
        if (c == i) fail(owner, "is its own child");
        if (parent[c] == int(i)) fail(owner, "lists child " + std::to_string(c) + " twice");
        if (parent[c] >= 0) {
          fail("node " + std::to_string(c), "has two parents, node " + std::to_string(parent[c]) +
                                                " and node " + std::to_string(i));
        }
        parent[c] = int(i);
      }
    }
    // With at most one parent each, the nodes that no root reaches are exactly those on or
    // below a cycle.
    std::vector<char> reached(n, 0);
    std::vector<std::size_t> stack;
    for (std::size_t i = 0; i < n; ++i) {
      if (parent[i] < 0) stack.push_back(i);
    }
    while (!stack.empty()) {
      const std::size_t i = stack.back();
      stack.pop_back();
      reached[i] = 1;
      for (int child : m_.nodes[i].children) stack.push_back(std::size_t(child));
    }
    for (std::size_t i = 0; i < n; ++i) {
      if (!reached[i]) fail("node " + std::to_string(i), "is in a cycle of children");
    }
    parent_ = std::move(parent);
  }

  void scenes() {
    for (std::size_t s = 0; s < m_.scenes.size(); ++s) {
      const std::string owner = "scene " + std::to_string(s);
      std::set<int> seen;
      for (int node : m_.scenes[s].nodes) {
        reference(node, m_.nodes.size(), owner, "node", "node", false);
        if (!seen.insert(node).second) fail(owner, "lists node " + std::to_string(node) + " twice");
        if (parent_[std::size_t(node)] >= 0) {
          fail(owner, "node " + std::to_string(node) + " is a child of node " +
                          std::to_string(parent_[std::size_t(node)]) + " and cannot be a root");
        }
      }
    }
    reference(m_.defaultScene, m_.scenes.size(), "", "scene", "scene");
  }

  void animations() {
    for (std::size_t i = 0; i < m_.animations.size(); ++i) {
      const tinygltf::Animation& a = m_.animations[i];
      const std::string owner = "animation " + std::to_string(i);
      for (const tinygltf::AnimationSampler& s : a.samplers) {
        reference(s.input, m_.accessors.size(), owner + " sampler", "input", "accessor", false);
        reference(s.output, m_.accessors.size(), owner + " sampler", "output", "accessor", false);
      }
      for (const tinygltf::AnimationChannel& c : a.channels) {
        reference(c.sampler, a.samplers.size(), owner + " channel", "sampler", "sampler", false);
        reference(c.target_node, m_.nodes.size(), owner + " channel", "target node", "node");
      }
    }
  }

  const Model& m_;
  PreparedAsset& prep_;
  const std::string& shown_;
  const GltfOptions& options_;
  std::vector<std::string>& warnings_;
  std::vector<int> parent_;
  // Why a buffer view's or accessor's data is not there (a buffer crossray does not read,
  // an unknown type), or empty.
  std::vector<std::string> viewMissing_, accessorMissing_;
};

}  // namespace

bool isSupportedExtension(const std::string& name) {
  return name == "KHR_lights_punctual" || name == "KHR_texture_transform" ||
         name == "KHR_materials_emissive_strength";
}

void validateModel(const Model& model, PreparedAsset& prep, const GltfOptions& options,
                   std::vector<std::string>& warnings) {
  Validator(model, prep, options, warnings).run();
}

int nodeLight(const tinygltf::Node& node) {
  const auto it = node.extensions.find("KHR_lights_punctual");
  return it == node.extensions.end() ? -1 : it->second.Get("light").GetNumberAsInt();
}

}  // namespace crossray::gltf_detail
