#include "scene/gltf_files.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstring>
#include <fstream>
#include <limits>
#include <optional>
#include <set>
#include <system_error>

#include <nlohmann/json.hpp>

#include "input/base64.hpp"
#include "input/file_read.hpp"
#include "math/errors.hpp"

namespace crossray::gltf_detail {

namespace {

namespace fs = std::filesystem;
using json = nlohmann::json;

constexpr std::uint32_t kGlbMagic = 0x46546C67;   // "glTF"
constexpr std::uint32_t kChunkJson = 0x4E4F534A;  // "JSON"
constexpr std::uint32_t kChunkBin = 0x004E4942;   // "BIN\0"
// Deeper JSON is refused before any parser sees it: tinygltf turns extras and extensions
// into its own values recursively. glTF itself nests about ten levels.
constexpr int kMaxJsonDepth = 64;
// What replaces a data-URI image's uri in the JSON tinygltf parses: the bytes are decoded
// here, tinygltf keeps the string and never reads it (TINYGLTF_NO_EXTERNAL_IMAGE).
constexpr const char* kEmbeddedImageUri = "crossray-embedded-image";

std::string quoted(const std::string& uri) {
  constexpr std::size_t kShown = 80;  // data URIs can be megabytes long
  return "'" + (uri.size() > kShown ? uri.substr(0, kShown) + "..." : uri) + "'";
}

std::string plural(std::size_t n, const char* kind) {
  const std::string k = kind;
  const bool es = k.size() >= 2 && (k.compare(k.size() - 2, 2, "sh") == 0 || k.back() == 's');
  return std::to_string(n) + " " + k + (n == 1 ? "" : es ? "es" : "s");
}

std::uint32_t readU32(const unsigned char* p) {
  return std::uint32_t(p[0]) | std::uint32_t(p[1]) << 8 | std::uint32_t(p[2]) << 16 |
         std::uint32_t(p[3]) << 24;
}

void writeU32(std::vector<unsigned char>& out, std::uint32_t v) {
  for (int i = 0; i < 4; ++i) out.push_back(static_cast<unsigned char>((v >> (8 * i)) & 0xFF));
}

int hexValue(char c) {
  if (c >= '0' && c <= '9') return c - '0';
  if (c >= 'a' && c <= 'f') return c - 'a' + 10;
  if (c >= 'A' && c <= 'F') return c - 'A' + 10;
  return -1;
}

// A URI scheme is ALPHA *( ALPHA / DIGIT / "+" / "-" / "." ) ":" (RFC 3986, 3.1).
std::size_t schemeLength(const std::string& uri) {
  if (uri.empty() || !std::isalpha(static_cast<unsigned char>(uri[0]))) return 0;
  for (std::size_t i = 1; i < uri.size(); ++i) {
    const char c = uri[i];
    if (c == ':') return i;
    if (!std::isalnum(static_cast<unsigned char>(c)) && c != '+' && c != '-' && c != '.') return 0;
  }
  return 0;
}

// Every byte but the unreserved ones as %XX: tinygltf's own URI decoding (which also turns
// '+' into a space) then yields exactly `path`.
std::string percentEncode(const std::string& path) {
  static const char* kHex = "0123456789ABCDEF";
  std::string out;
  for (const char ch : path) {
    const auto c = static_cast<unsigned char>(ch);
    if (std::isalnum(c) || c == '-' || c == '.' || c == '_' || c == '~' || c == '/') {
      out += ch;
    } else {
      out += '%';
      out += kHex[c >> 4];
      out += kHex[c & 15];
    }
  }
  return out;
}

bool isInside(const fs::path& dir, const fs::path& p) {
  auto d = dir.begin(), q = p.begin();
  for (; d != dir.end(); ++d, ++q) {
    if (q == p.end() || *d != *q) return false;
  }
  return true;
}

// JSON nesting depth, counted outside strings.
void checkDepth(std::string_view text, const std::string& shown) {
  int depth = 0;
  bool inString = false;
  for (std::size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    if (inString) {
      if (c == '\\')
        ++i;
      else if (c == '"')
        inString = false;
    } else if (c == '"') {
      inString = true;
    } else if (c == '[' || c == '{') {
      if (++depth > kMaxJsonDepth) {
        throw InputError(shown + ": the JSON nests deeper than " + std::to_string(kMaxJsonDepth) +
                         " levels");
      }
    } else if (c == ']' || c == '}') {
      --depth;
    }
  }
}

struct GlbChunks {
  std::string_view json;
  const unsigned char* bin = nullptr;
  std::size_t binSize = 0;
  bool hasBin = false;
};

GlbChunks splitGlb(const std::string& file, const std::string& shown,
                   std::vector<std::string>& warnings) {
  const auto* bytes = reinterpret_cast<const unsigned char*>(file.data());
  const std::size_t size = file.size();
  const std::string glb = shown + ": GLB: ";
  if (size < 12) {
    throw InputError(glb + "the file is " + std::to_string(size) +
                     " bytes, too short for the 12-byte header");
  }
  if (readU32(bytes) != kGlbMagic) throw InputError(glb + "no 'glTF' magic at the start");
  if (const std::uint32_t version = readU32(bytes + 4); version != 2) {
    throw InputError(glb + "container version " + std::to_string(version) +
                     "; only version 2 is supported");
  }
  const std::uint32_t length = readU32(bytes + 8);
  if (length > size) {
    throw InputError(glb + "the header says " + std::to_string(length) + " bytes, the file has " +
                     std::to_string(size));
  }
  if (length < 12)
    throw InputError(glb + "the header's length " + std::to_string(length) + " is less than 12");
  if (length < size) {
    warnings.push_back(glb + std::to_string(size - length) +
                       " bytes after the GLB's length ignored");
  }
  GlbChunks chunks;
  bool hasJson = false;
  std::size_t offset = 12;
  const std::size_t end = length;
  for (int k = 0; offset < end; ++k) {
    const std::string chunk = glb + "chunk " + std::to_string(k) + ": ";
    if (end - offset < 8) throw InputError(chunk + "the chunk header is cut off");
    const std::uint32_t chunkLength = readU32(bytes + offset);
    const std::uint32_t type = readU32(bytes + offset + 4);
    offset += 8;
    if (chunkLength > end - offset) {
      throw InputError(chunk + "length " + std::to_string(chunkLength) + " runs " +
                       std::to_string(chunkLength - (end - offset)) + " bytes past the end");
    }
    if (chunkLength % 4 != 0) {
      throw InputError(chunk + "length " + std::to_string(chunkLength) + " is not a multiple of 4");
    }
    if (chunkLength == 0) throw InputError(chunk + "the chunk is empty");
    if (k == 0 && type != kChunkJson) throw InputError(chunk + "the first chunk must be JSON");
    if (type == kChunkJson) {
      if (hasJson) throw InputError(chunk + "a second JSON chunk");
      hasJson = true;
      chunks.json = std::string_view(file.data() + offset, chunkLength);
    } else if (type == kChunkBin) {
      if (k != 1) throw InputError(chunk + "the BIN chunk must be the second chunk");
      chunks.hasBin = true;
      chunks.bin = bytes + offset;
      chunks.binSize = chunkLength;
    } else {
      warnings.push_back(chunk + "unknown chunk type ignored");
    }
    offset += chunkLength;
  }
  if (!hasJson) throw InputError(glb + "no JSON chunk");
  return chunks;
}

// A data URI "data:<mime>[;...];base64,<payload>": its media type and payload. Empty
// when the URI has no ',' or is not base64 (the only form glTF asks for).
struct DataUri {
  std::string mimeType;
  std::string_view payload;
};

std::optional<DataUri> parseDataUri(const std::string& uri) {
  // RFC 2397: data:[<mediatype>][;<attribute>=<value>]*;base64,<data>
  const std::size_t comma = uri.find(',');
  if (comma == std::string::npos) return std::nullopt;
  std::vector<std::string> parts;
  std::size_t start = 5;  // after "data:"
  while (true) {
    const std::size_t semicolon = std::min(uri.find(';', start), comma);
    parts.push_back(uri.substr(start, semicolon - start));
    if (semicolon == comma) break;
    start = semicolon + 1;
  }
  if (parts.size() < 2 || parts.back() != "base64") return std::nullopt;
  for (std::size_t i = 1; i + 1 < parts.size(); ++i) {
    if (parts[i].find('=') == std::string::npos || parts[i].front() == '=') return std::nullopt;
  }
  DataUri d;
  d.mimeType = parts.front();
  d.payload = std::string_view(uri).substr(comma + 1);
  return d;
}

// What the bytes of an image look like, for a warning when they do not match what the file
// says (decoding is the texture library's; this only looks at the first and last bytes).
std::string imageFormat(const unsigned char* head, std::size_t headSize, const unsigned char* tail,
                        std::size_t tailSize) {
  static const unsigned char kPng[8] = {0x89, 'P', 'N', 'G', 0x0D, 0x0A, 0x1A, 0x0A};
  static const unsigned char kIend[8] = {'I', 'E', 'N', 'D', 0xAE, 0x42, 0x60, 0x82};
  if (headSize >= 8 && std::memcmp(head, kPng, 8) == 0) {
    return tailSize >= 8 && std::memcmp(tail + tailSize - 8, kIend, 8) == 0 ? "image/png"
                                                                            : "truncated PNG";
  }
  if (headSize >= 3 && head[0] == 0xFF && head[1] == 0xD8 && head[2] == 0xFF) {
    return tailSize >= 2 && tail[tailSize - 2] == 0xFF && tail[tailSize - 1] == 0xD9
               ? "image/jpeg"
               : "truncated JPEG";
  }
  return "";
}

const json* member(const json& object, const char* key) {
  const auto it = object.find(key);
  return it == object.end() ? nullptr : &*it;
}

// A non-negative integer member, or `fallback` when absent; anything else is an error.
std::uint64_t sizeMember(const json& object, const char* key, std::uint64_t fallback,
                         const std::string& what) {
  const json* v = member(object, key);
  if (!v) return fallback;
  if (!v->is_number_unsigned()) {
    throw InputError(what + ": " + key + " must be a non-negative integer, got " + v->dump());
  }
  return v->get<std::uint64_t>();
}

const json& arrayOfObjects(const json& root, const char* key, const std::string& shown) {
  static const json kEmpty = json::array();
  const json* v = member(root, key);
  if (!v) return kEmpty;
  if (!v->is_array()) throw InputError(shown + ": '" + key + "' must be an array");
  for (std::size_t i = 0; i < v->size(); ++i) {
    if (!(*v)[i].is_object()) {
      throw InputError(shown + ": " + key + "[" + std::to_string(i) + "] must be an object");
    }
  }
  return *v;
}

// Supported extensions and the objects they may extend, by the JSON pointer of the object.
bool expectedLocation(const std::string& extension, const std::string& owner) {
  const auto isIndexed = [&](const char* collection) {
    const std::string prefix = std::string("/") + collection + "/";
    return owner.compare(0, prefix.size(), prefix) == 0 &&
           owner.find_first_not_of("0123456789", prefix.size()) == std::string::npos &&
           owner.size() > prefix.size();
  };
  if (extension == "KHR_lights_punctual") return owner.empty() || isIndexed("nodes");
  if (extension == "KHR_materials_emissive_strength") return isIndexed("materials");
  if (extension == "KHR_texture_transform") {
    const std::size_t slash = owner.rfind('/');
    const std::string last = slash == std::string::npos ? owner : owner.substr(slash + 1);
    return owner.compare(0, 11, "/materials/") == 0 && last.size() > 7 &&
           last.compare(last.size() - 7, 7, "Texture") == 0;
  }
  return true;
}

class Preparer {
 public:
  Preparer(const std::string& path, const GltfOptions& options, ByteBudget& budget)
      : options_(options), budget_(budget) {
    out_.shown = path;
    std::error_code ec;
    out_.dir = fs::weakly_canonical(fs::absolute(fs::path(path)).parent_path(), ec);
    if (ec) throw InputError(path + ": cannot resolve the file's folder: " + ec.message());
  }

  PreparedAsset run() {
    const std::string& shown = out_.shown;
    std::string file = readFileLimited(shown, options_.maxFileBytes, "glTF file");
    budget_.spend(file.size(), shown + ": the file's " + std::to_string(file.size()) + " bytes");
    out_.binary = file.size() >= 4 &&
                  readU32(reinterpret_cast<const unsigned char*>(file.data())) == kGlbMagic;
    if (!out_.binary && isGlbName(shown)) {
      // A .glb must be one; a .gltf may still be a GLB (the magic decides).
      splitGlb(file, shown, out_.warnings);  // throws the reason
    }
    GlbChunks chunks;
    std::string_view text = file;
    if (out_.binary) {
      chunks = splitGlb(file, shown, out_.warnings);
      text = chunks.json;
    }
    if (text.size() >= 3 && text.substr(0, 3) == "\xEF\xBB\xBF") {
      throw InputError(shown + ": the JSON starts with a byte order mark, which glTF forbids");
    }
    checkDepth(text, shown);
    json root;
    try {
      root = json::parse(text.begin(), text.end());
    } catch (const json::exception& e) { throw InputError(shown + ": invalid JSON: " + e.what()); }
    if (!root.is_object()) throw InputError(shown + ": the JSON is not an object");
    values(root);
    collections(root);
    extensions(root);
    structure(root);
    buffers(root, chunks);
    images(root);
    // Replacing invalid UTF-8 cannot happen (the parser refused it); the handler only makes
    // dump() unable to throw.
    out_.json = root.dump(-1, ' ', false, json::error_handler_t::replace);
    if (out_.binary) rebuildGlb(chunks);
    return std::move(out_);
  }

 private:
  void warn(const std::string& message) { out_.warnings.push_back(out_.shown + ": " + message); }

  static bool isGlbName(const std::string& path) {
    std::string ext = fs::path(path).extension().string();
    std::transform(ext.begin(), ext.end(), ext.begin(),
                   [](unsigned char c) { return char(std::tolower(c)); });
    return ext == ".glb";
  }

  // Over every value outside extras: tinygltf reads indices as int, so a larger integer
  // would wrap to some other, maybe valid, index: every integer must fit in 32 bits (which
  // also bounds byte lengths and counts to 2 GiB). Integers written as floats ("1.0", valid
  // JSON for a glTF integer) become integers, which tinygltf requires. Empty arrays, which
  // glTF never allows, are reported; the extensions each object uses are collected.
  void values(json& root) {
    std::vector<std::pair<json*, std::string>> stack{{&root, ""}};
    while (!stack.empty()) {
      auto [value, pointer] = stack.back();
      stack.pop_back();
      if (value->is_object()) {
        for (auto it = value->begin(); it != value->end(); ++it) {
          if (it.key() == "extras") continue;
          if (it.key() == "extensions" && it.value().is_object()) {
            for (auto e = it.value().begin(); e != it.value().end(); ++e)
              used_.emplace_back(pointer, e.key());
          }
          stack.emplace_back(&it.value(), pointer + "/" + it.key());
        }
      } else if (value->is_array()) {
        if (value->empty()) warn(pointer + " is an empty array (glTF asks for at least one entry)");
        for (std::size_t i = 0; i < value->size(); ++i) {
          stack.emplace_back(&(*value)[i], pointer + "/" + std::to_string(i));
        }
      } else if (value->is_number_unsigned()) {
        if (value->get<std::uint64_t>() > std::uint64_t(std::numeric_limits<std::int32_t>::max())) {
          throw InputError(out_.shown + ": " + pointer + ": integer " + value->dump() +
                           " is too large (at most 2^31 - 1)");
        }
      } else if (value->is_number_integer()) {
        if (value->get<std::int64_t>() < std::numeric_limits<std::int32_t>::min()) {
          throw InputError(out_.shown + ": " + pointer + ": integer " + value->dump() +
                           " is too small");
        }
      } else if (value->is_number_float()) {
        const double v = value->get<double>();
        if (v == std::floor(v) && std::abs(v) <= double(std::numeric_limits<std::int32_t>::max())) {
          if (v >= 0.0)
            *value = static_cast<std::uint64_t>(v);
          else
            *value = static_cast<std::int64_t>(v);
        }
      }
    }
  }

  // The top-level collections are arrays of objects (tinygltf skips what is not).
  void collections(const json& root) {
    for (const char* key :
         {"accessors", "animations", "buffers", "bufferViews", "cameras", "images", "materials",
          "meshes", "nodes", "samplers", "scenes", "skins", "textures"}) {
      arrayOfObjects(root, key, out_.shown);
    }
    for (const char* key : {"extensionsUsed", "extensionsRequired"}) {
      const json* list = member(root, key);
      if (!list) continue;
      if (!list->is_array()) throw InputError(out_.shown + ": '" + key + "' must be an array");
      for (const json& name : *list) {
        if (!name.is_string()) throw InputError(out_.shown + ": '" + key + "' must hold strings");
      }
    }
  }

  void extensions(const json& root) {
    std::set<std::string> declared, reported;
    if (const json* list = member(root, "extensionsUsed")) {
      for (const json& name : *list) declared.insert(name.get<std::string>());
    }
    for (const auto& [owner, name] : used_) {
      const std::string where = owner + "/extensions/" + name;
      if (!declared.count(name) && reported.insert(name).second) {
        warn(where + ": extension " + name + " is not declared in extensionsUsed");
      }
      if (!expectedLocation(name, owner))
        warn(where + ": extension " + name + " does not belong here; ignored");
    }
  }

  // Things tinygltf 2.7 gets wrong in valid files, or drops silently in invalid ones.
  void structure(json& root) {
    const std::string& shown = out_.shown;
    for (std::size_t i = 0; i < root.value("nodes", json::array()).size(); ++i) {
      const json& node = root["nodes"][i];
      if (node.contains("matrix") &&
          (node.contains("translation") || node.contains("rotation") || node.contains("scale"))) {
        throw InputError(shown + ": node " + std::to_string(i) +
                         ": has both matrix and translation/rotation/scale");
      }
    }
    for (std::size_t i = 0; i < root.value("cameras", json::array()).size(); ++i) {
      const json& camera = root["cameras"][i];
      if (camera.contains("perspective") && camera.contains("orthographic")) {
        warn("camera " + std::to_string(i) +
             ": has both perspective and orthographic; its type decides");
      }
    }
    // tinygltf requires a skin's inverseBindMatrices and a channel target's node, both
    // optional in glTF; -1 is its "not given".
    if (root.contains("skins")) {
      for (std::size_t i = 0; i < root["skins"].size(); ++i) {
        json& skin = root["skins"][i];
        if (!skin.contains("joints"))
          throw InputError(shown + ": skin " + std::to_string(i) + ": has no joints");
        if (!skin.contains("inverseBindMatrices")) skin["inverseBindMatrices"] = -1;
      }
    }
    if (root.contains("animations")) {
      for (json& animation : root["animations"]) {
        if (!animation.contains("channels") || !animation["channels"].is_array()) continue;
        for (json& channel : animation["channels"]) {
          if (channel.is_object() && channel.contains("target") && channel["target"].is_object() &&
              !channel["target"].contains("node")) {
            channel["target"]["node"] = -1;
          }
        }
      }
    }
    // tinygltf refuses accessor types it does not know and indices without a buffer view
    // (all zeros, or sparse): both are valid glTF.
    static const std::set<std::string> kTypes = {"SCALAR", "VEC2", "VEC3", "VEC4",
                                                 "MAT2",   "MAT3", "MAT4"};
    std::vector<char> viewless;
    if (root.contains("accessors")) {
      for (std::size_t i = 0; i < root["accessors"].size(); ++i) {
        json& accessor = root["accessors"][i];
        viewless.push_back(!accessor.contains("bufferView"));
        if (viewless.back() && accessor.contains("byteOffset")) {
          warn("accessor " + std::to_string(i) + ": byteOffset without a bufferView; ignored");
        }
        const json* type = member(accessor, "type");
        if (type && type->is_string() && !kTypes.count(type->get<std::string>())) {
          warn("accessor " + std::to_string(i) + ": type " + type->dump() +
               " is not a glTF 2.0 type; "
               "the accessor cannot be used");
          out_.unknownTypeAccessors.push_back(int(i));
          accessor["type"] = "SCALAR";
        }
      }
    }
    // tinygltf checks these itself, in its own words; the same checks here name the object.
    const std::size_t viewCount = root.value("bufferViews", json::array()).size();
    for (std::size_t i = 0; i < viewCount; ++i) {
      const json& view = root["bufferViews"][i];
      const std::string what = shown + ": bufferView " + std::to_string(i);
      for (const char* key : {"byteOffset", "byteLength", "byteStride"})
        sizeMember(view, key, 0, what);
    }
    for (std::size_t i = 0; i < viewless.size(); ++i) {
      const json* view = member(root["accessors"][i], "bufferView");
      if (view && (!view->is_number_unsigned() || view->get<std::size_t>() >= viewCount)) {
        throw InputError(shown + ": accessor " + std::to_string(i) + ": bufferView " +
                         view->dump() + " does not exist (the file has " +
                         plural(viewCount, "buffer view") + ")");
      }
    }
    if (root.contains("meshes")) {
      for (std::size_t m = 0; m < root["meshes"].size(); ++m) {
        json& mesh = root["meshes"][m];
        if (!mesh.contains("primitives") || !mesh["primitives"].is_array()) continue;
        for (std::size_t p = 0; p < mesh["primitives"].size(); ++p) {
          json& primitive = mesh["primitives"][p];
          const json* indices = primitive.is_object() ? member(primitive, "indices") : nullptr;
          if (indices && (!indices->is_number_integer() || indices->get<std::int64_t>() < -1 ||
                          indices->get<std::int64_t>() >= std::int64_t(viewless.size()))) {
            throw InputError(shown + ": mesh " + std::to_string(m) + " primitive " +
                             std::to_string(p) + ": indices " + indices->dump() +
                             " does not exist (the file has " +
                             plural(viewless.size(), "accessor") + ")");
          }
          if (indices && indices->is_number_unsigned() &&
              indices->get<std::size_t>() < viewless.size() &&
              viewless[indices->get<std::size_t>()]) {
            out_.detachedIndices.push_back({int(m), int(p), indices->get<int>()});
            primitive.erase("indices");
          }
        }
      }
    }
  }

  // A buffer crossray will not read gets a one-byte placeholder; the validator refuses any
  // accessor or image that needs it.
  void missingBuffer(json& buffer, std::size_t i, const std::string& reason) {
    warn("buffer " + std::to_string(i) + ": " + reason +
         "; anything that needs its data is refused");
    out_.bufferMissing[i] = reason;
    buffer["byteLength"] = 1;
    buffer["uri"] = "data:application/octet-stream;base64,AA==";
  }

  void buffers(json& root, const GlbChunks& chunks) {
    const std::string& shown = out_.shown;
    const json& list = arrayOfObjects(root, "buffers", shown);
    out_.bufferMissing.assign(list.size(), "");
    for (std::size_t i = 0; i < list.size(); ++i) {
      json& buffer = root["buffers"][i];
      const std::string what = shown + ": buffer " + std::to_string(i);
      const std::uint64_t byteLength = sizeMember(buffer, "byteLength", 0, what);
      if (byteLength == 0) throw InputError(what + ": byteLength must be given and at least 1");
      out_.bufferBytes.push_back(byteLength);
      const json* uri = member(buffer, "uri");
      if (!uri) {
        if (!out_.binary || i != 0) {
          missingBuffer(buffer, i, "has no uri (only a GLB's buffer 0 may use the BIN chunk)");
          continue;
        }
        if (!chunks.hasBin) throw InputError(what + ": no uri, and the GLB has no BIN chunk");
        if (byteLength > chunks.binSize) {
          throw InputError(what + ": byteLength " + std::to_string(byteLength) +
                           " is more than the BIN chunk's " + std::to_string(chunks.binSize) +
                           " bytes");
        }
        if (chunks.binSize - byteLength > 3) {
          warn("buffer 0: the BIN chunk has " + std::to_string(chunks.binSize - byteLength) +
               " bytes more than byteLength (at most 3 of padding are expected)");
        }
        budget_.spend(byteLength, what + ": byteLength " + std::to_string(byteLength));
        continue;
      }
      if (!uri->is_string()) throw InputError(what + ": uri must be a string");
      const std::string text = uri->get<std::string>();
      if (text.rfind("data:", 0) == 0) {
        const std::optional<DataUri> d = parseDataUri(text);
        if (!d) {
          missingBuffer(buffer, i, "data URI " + quoted(text) + " is not base64");
          continue;
        }
        // tinygltf decodes buffer data URIs itself, and knows only these two media types.
        if (d->mimeType != "application/octet-stream" && d->mimeType != "application/gltf-buffer") {
          throw InputError(
              what + ": data URI " + quoted(text) +
              " must be "
              "data:application/octet-stream;base64 or data:application/gltf-buffer;base64");
        }
        const std::int64_t decoded = base64DecodedSize(d->payload);
        if (decoded < 0)
          throw InputError(what + ": data URI " + quoted(text) + " is not valid base64");
        if (std::uint64_t(decoded) != byteLength) {
          throw InputError(what + ": data URI decodes to " + std::to_string(decoded) +
                           " bytes, byteLength says " + std::to_string(byteLength));
        }
        budget_.spend(byteLength, what + ": byteLength " + std::to_string(byteLength));
        if (text.compare(5, d->mimeType.size() + 8, d->mimeType + ";base64,") != 0) {
          buffer["uri"] =
              "data:" + d->mimeType + ";base64," + std::string(d->payload);  // drops parameters
        }
        continue;
      }
      if (const std::size_t scheme = schemeLength(text); scheme > 0) {
        missingBuffer(
            buffer, i,
            "uri " + quoted(text) + " is not read (only relative file names and data URIs are)");
        continue;
      }
      const std::string relative = decodeRelativeUri(text, what);
      const fs::path file = resolveInside(out_.dir, relative, text, what);
      std::error_code ec;
      const std::uintmax_t size = fs::file_size(file, ec);
      if (ec) throw InputError(what + ": uri " + quoted(text) + ": " + ec.message());
      if (size > options_.maxFileBytes) {
        throw InputError(what + ": uri " + quoted(text) + " is " + std::to_string(size) +
                         " bytes, more than the limit of " + std::to_string(options_.maxFileBytes));
      }
      if (size != byteLength) {
        throw InputError(what + ": uri " + quoted(text) + " is " + std::to_string(size) +
                         " bytes, byteLength says " + std::to_string(byteLength));
      }
      budget_.spend(byteLength, what + ": byteLength " + std::to_string(byteLength));
      out_.externalBufferBytes += size;
      buffer["uri"] = percentEncode(relative);
    }
  }

  // The image formats a file may use: PNG and JPEG, and those of the extensions it uses.
  bool allowedMime(const json& root, const std::string& mime) const {
    if (mime == "image/png" || mime == "image/jpeg") return true;
    const json* used = member(root, "extensionsUsed");
    const auto uses = [&](const char* name) {
      return used && std::find(used->begin(), used->end(), name) != used->end();
    };
    return (mime == "image/webp" && uses("EXT_texture_webp")) ||
           (mime == "image/ktx2" && uses("KHR_texture_basisu")) ||
           (mime == "image/avif" && uses("EXT_texture_avif"));
  }

  void checkImageBytes(const std::string& owner, const std::string& declared,
                       const unsigned char* head, std::size_t headSize, const unsigned char* tail,
                       std::size_t tailSize) {
    const std::string format = imageFormat(head, headSize, tail, tailSize);
    if (format.rfind("truncated", 0) == 0) {
      warn(owner + ": the image looks like a " + format.substr(10) +
           " but does not end like one (cut off?)");
    } else if (!format.empty() && !declared.empty() && format != declared) {
      warn(owner + ": declared " + declared + " but the bytes are " + format);
    }
  }

  void images(json& root) {
    const std::string& shown = out_.shown;
    const json& list = arrayOfObjects(root, "images", shown);
    for (std::size_t i = 0; i < list.size(); ++i) {
      json& image = root["images"][i];
      const std::string owner = "image " + std::to_string(i);
      const std::string what = shown + ": " + owner;
      std::string declared;
      if (const json* mime = member(image, "mimeType"); mime && mime->is_string()) {
        declared = mime->get<std::string>();
        if (!allowedMime(root, declared))
          warn(owner + ": mimeType " + declared + " is not an image format glTF allows here");
      }
      ImageRef ref;
      if (const json* uri = member(image, "uri")) {
        if (!uri->is_string()) throw InputError(what + ": uri must be a string");
        const std::string text = uri->get<std::string>();
        if (text.rfind("data:", 0) == 0) {
          image["uri"] = kEmbeddedImageUri;
          const std::optional<DataUri> d = parseDataUri(text);
          const std::int64_t decoded = d ? base64DecodedSize(d->payload) : -1;
          if (decoded <= 0) {
            ref.missing = "data URI " + quoted(text) + " is not non-empty base64";
            warn(owner + ": " + ref.missing + "; textures using it are dropped");
          } else {
            budget_.spend(std::uintmax_t(decoded),
                          what + ": the data URI's " + std::to_string(decoded) + " bytes");
            auto bytes = std::make_shared<std::vector<std::uint8_t>>();
            decodeBase64(d->payload, *bytes);
            if (!allowedMime(root, d->mimeType)) {
              warn(owner + ": data URI media type " + d->mimeType +
                   " is not an image format glTF allows here");
            }
            checkImageBytes(owner, d->mimeType, bytes->data(), bytes->size(), bytes->data(),
                            bytes->size());
            ref.bytes = std::move(bytes);
            ref.mimeType = d->mimeType;
          }
        } else if (schemeLength(text) > 0) {
          ref.missing =
              "uri " + quoted(text) + " is not read (only relative file names and data URIs are)";
          warn(owner + ": " + ref.missing + "; textures using it are dropped");
        } else {
          ref.path = resolveInside(out_.dir, decodeRelativeUri(text, what), text, what).string();
          checkImageFile(owner, declared, ref.path);
        }
      } else if (const json* view = member(image, "bufferView")) {
        checkImageBufferView(root, *view, what);
      }
      out_.images.push_back(std::move(ref));
    }
  }

  void checkImageFile(const std::string& owner, const std::string& declared,
                      const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    unsigned char head[8] = {}, tail[8] = {};
    in.read(reinterpret_cast<char*>(head), sizeof head);
    const std::size_t headSize = std::size_t(in.gcount());
    in.clear();
    in.seekg(0, std::ios::end);
    const std::streamoff size = in.tellg();
    const std::streamoff tailSize = std::min<std::streamoff>(size, std::streamoff(sizeof tail));
    in.seekg(size - tailSize);
    in.read(reinterpret_cast<char*>(tail), tailSize);
    if (!in) {
      warn(owner + ": cannot read " + path);
      return;
    }
    checkImageBytes(owner, declared, head, headSize, tail, std::size_t(tailSize));
  }

  // tinygltf hands an image's buffer view to the image callback as &buffer[byteOffset]
  // before anything checks the view: it must lie inside its buffer now.
  void checkImageBufferView(const json& root, const json& view, const std::string& what) {
    const json& views = arrayOfObjects(root, "bufferViews", out_.shown);
    if (!view.is_number_unsigned() || view.get<std::uint64_t>() >= views.size()) {
      throw InputError(what + ": bufferView " + view.dump() + " does not exist (the file has " +
                       plural(views.size(), "buffer view") + ")");
    }
    const std::size_t v = view.get<std::size_t>();
    const json& bv = views[v];
    const std::string viewWhat = out_.shown + ": bufferView " + std::to_string(v);
    const json* buffer = member(bv, "buffer");
    if (!buffer || !buffer->is_number_unsigned() ||
        buffer->get<std::uint64_t>() >= out_.bufferBytes.size()) {
      throw InputError(viewWhat + ": buffer " + (buffer ? buffer->dump() : std::string("(none)")) +
                       " does not exist");
    }
    const std::size_t b = buffer->get<std::size_t>();
    if (!out_.bufferMissing[b].empty())
      return;  // the placeholder is one byte; the validator refuses
    const std::uint64_t offset = sizeMember(bv, "byteOffset", 0, viewWhat);
    const std::uint64_t length = sizeMember(bv, "byteLength", 0, viewWhat);
    const std::uint64_t available = out_.bufferBytes[b];
    if (length == 0 || offset >= available || length > available - offset) {
      throw InputError(viewWhat + ": bytes [" + std::to_string(offset) + ", " +
                       std::to_string(offset + length) + ") are not inside buffer " +
                       buffer->dump() + " (" + std::to_string(available) + " bytes)");
    }
  }

  void rebuildGlb(const GlbChunks& chunks) {
    std::string text = out_.json;
    while (text.size() % 4 != 0) text += ' ';
    const std::uint64_t total = 12 + 8 + text.size() + (chunks.hasBin ? 8 + chunks.binSize : 0);
    if (total > std::numeric_limits<std::uint32_t>::max()) {
      throw InputError(out_.shown + ": GLB larger than 4 GiB");
    }
    std::vector<unsigned char>& glb = out_.glb;
    glb.reserve(std::size_t(total));
    writeU32(glb, kGlbMagic);
    writeU32(glb, 2);
    writeU32(glb, std::uint32_t(total));
    writeU32(glb, std::uint32_t(text.size()));
    writeU32(glb, kChunkJson);
    glb.insert(glb.end(), text.begin(), text.end());
    if (chunks.hasBin) {
      writeU32(glb, std::uint32_t(chunks.binSize));
      writeU32(glb, kChunkBin);
      glb.insert(glb.end(), chunks.bin, chunks.bin + chunks.binSize);
    }
  }

  const GltfOptions& options_;
  ByteBudget& budget_;
  PreparedAsset out_;
  std::vector<std::pair<std::string, std::string>> used_;  // (owner pointer, extension)
};
// The checks both the resolution here and the file callbacks apply.
std::string refuseFile(const fs::path& dir, const std::string& path, std::uintmax_t maxFileBytes,
                       fs::path* resolved) {
  std::error_code ec;
  const fs::path canonical = fs::weakly_canonical(fs::path(path), ec);
  if (ec) return "cannot resolve " + path + ": " + ec.message();
  if (!isInside(dir, canonical)) return path + " is outside the asset's folder " + dir.string();
  const fs::file_status status = fs::status(canonical, ec);
  if (ec || !fs::exists(status)) return path + " does not exist";
  if (!fs::is_regular_file(status)) return path + " is not a regular file";
  const std::uintmax_t size = fs::file_size(canonical, ec);
  if (ec) return "cannot read the size of " + path + ": " + ec.message();
  if (size > maxFileBytes) {
    return path + " is " + std::to_string(size) + " bytes, more than the limit of " +
           std::to_string(maxFileBytes);
  }
  if (resolved) *resolved = canonical;
  return "";
}

bool guardFileExists(const std::string& path, void* user) {
  auto* guard = static_cast<FileGuard*>(user);
  const std::string refusal = refuseFile(guard->dir, path, guard->maxFileBytes, nullptr);
  if (!refusal.empty() && guard->refusal.empty()) guard->refusal = refusal;
  return refusal.empty();
}

std::string guardExpandFilePath(const std::string& path, void*) { return path; }

bool guardReadWholeFile(std::vector<unsigned char>* out, std::string* err, const std::string& path,
                        void* user) {
  auto* guard = static_cast<FileGuard*>(user);
  fs::path resolved;
  std::string refusal = refuseFile(guard->dir, path, guard->maxFileBytes, &resolved);
  if (refusal.empty()) {
    std::error_code ec;
    const std::uintmax_t size = fs::file_size(resolved, ec);
    if (ec || size > guard->allowance - guard->read) {
      refusal = path + " is more than the bytes left for buffers";
    } else {
      try {
        *out = readFileBytes(resolved.string(), path, size);
        guard->read += out->size();
        guard->readFiles.push_back(resolved.string());
        return true;
      } catch (const InputError& e) { refusal = e.what(); }
    }
  }
  if (guard->refusal.empty()) guard->refusal = refusal;
  if (err) *err += refusal;
  out->clear();
  return false;
}

bool guardWriteWholeFile(std::string* err, const std::string&, const std::vector<unsigned char>&,
                         void*) {
  if (err) *err += "crossray never writes glTF files";
  return false;
}

}  // namespace

void ByteBudget::spend(std::uintmax_t bytes, const std::string& what) {
  if (bytes > limit_ - used_) {
    const std::uintmax_t total =
        used_ + std::min(bytes, std::numeric_limits<std::uintmax_t>::max() - used_);
    throw InputError(what + " would bring the bytes read to " + std::to_string(total) +
                     ", more than the budget of " + std::to_string(limit_) + " bytes");
  }
  used_ += bytes;
}

std::string decodeRelativeUri(const std::string& uri, const std::string& what) {
  const std::string bad = what + ": uri " + quoted(uri);
  if (uri.empty()) throw InputError(what + ": uri is empty");
  if (uri.find('\\') != std::string::npos) throw InputError(bad + " contains a backslash");
  if (const std::size_t n = schemeLength(uri); n > 0) {
    throw InputError(bad + " has the scheme '" + uri.substr(0, n) +
                     ":'; only relative file names and data URIs are allowed");
  }
  if (uri.find_first_of("?#") != std::string::npos) {
    throw InputError(bad + " has a query or fragment ('?' or '#')");
  }
  std::string decoded;
  for (std::size_t i = 0; i < uri.size(); ++i) {
    if (uri[i] != '%') {
      decoded += uri[i];
      continue;
    }
    const int hi = i + 2 < uri.size() ? hexValue(uri[i + 1]) : -1;
    const int lo = i + 2 < uri.size() ? hexValue(uri[i + 2]) : -1;
    if (hi < 0 || lo < 0) {
      throw InputError(bad + " has a bad percent escape at character " + std::to_string(i + 1));
    }
    decoded += static_cast<char>(hi * 16 + lo);
    i += 2;
  }
  if (decoded.find('\0') != std::string::npos) throw InputError(bad + " decodes to a NUL byte");
  if (decoded.find('\\') != std::string::npos) throw InputError(bad + " decodes to a backslash");
  if (decoded.front() == '/') throw InputError(bad + " is an absolute path");
  std::size_t start = 0;
  while (start <= decoded.size()) {
    const std::size_t end = std::min(decoded.find('/', start), decoded.size());
    if (decoded.compare(start, end - start, "..") == 0) {
      throw InputError(bad + " has a '..' segment (files must be inside the asset's folder)");
    }
    start = end + 1;
  }
  return decoded;
}

fs::path resolveInside(const fs::path& dir, const std::string& relative, const std::string& uri,
                       const std::string& what) {
  fs::path resolved;
  const std::string refusal = refuseFile(dir, (dir / fs::path(relative)).string(),
                                         std::numeric_limits<std::uintmax_t>::max(), &resolved);
  if (!refusal.empty()) throw InputError(what + ": uri " + quoted(uri) + ": " + refusal);
  return resolved;
}

PreparedAsset prepareAsset(const std::string& path, const GltfOptions& options,
                           ByteBudget& budget) {
  return Preparer(path, options, budget).run();
}

void restoreModel(const PreparedAsset& prep, tinygltf::Model& model) {
  for (std::size_t i = 0; i < prep.bufferMissing.size() && i < model.buffers.size(); ++i) {
    if (!prep.bufferMissing[i].empty()) model.buffers[i].data.clear();
  }
  // tinygltf keeps every mesh, primitive and accessor in file order (it fails otherwise).
  for (const auto& [mesh, primitive, accessor] : prep.detachedIndices) {
    if (std::size_t(mesh) < model.meshes.size() &&
        std::size_t(primitive) < model.meshes[std::size_t(mesh)].primitives.size()) {
      model.meshes[std::size_t(mesh)].primitives[std::size_t(primitive)].indices = accessor;
    }
  }
  for (int accessor : prep.unknownTypeAccessors) {
    if (std::size_t(accessor) < model.accessors.size())
      model.accessors[std::size_t(accessor)].type = -1;
  }
}

tinygltf::FsCallbacks guardedFileCallbacks(FileGuard& guard) {
  tinygltf::FsCallbacks callbacks{};
  callbacks.FileExists = &guardFileExists;
  callbacks.ExpandFilePath = &guardExpandFilePath;
  callbacks.ReadWholeFile = &guardReadWholeFile;
  callbacks.WriteWholeFile = &guardWriteWholeFile;
  callbacks.user_data = &guard;
  return callbacks;
}

}  // namespace crossray::gltf_detail
