#pragma once
// Internal to crossray_scene: the glTF loader's file access. Everything a glTF file names is
// resolved here, before tinygltf runs: URIs are percent-decoded and must stay inside the
// asset's folder, the GLB container is checked chunk by chunk, the JSON is parsed (with
// nlohmann) and its declared sizes are held against the byte budget, so that tinygltf never
// attempts an allocation or a file read the budget has not allowed.
#include <array>
#include <cstdint>
#include <filesystem>
#include <memory>
#include <set>
#include <string>
#include <string_view>
#include <vector>

#include "scene/gltf_loader.hpp"
#include "scene/gltf_tinygltf.hpp"

namespace crossray::gltf_detail {

// Bytes read or decoded in one load, against GltfOptions::maxTotalBytes.
class ByteBudget {
 public:
  explicit ByteBudget(std::uintmax_t limit) : limit_(limit) {}
  // Throws InputError "<what> would bring the bytes read to N, more than the budget ...".
  void spend(std::uintmax_t bytes, const std::string& what);
  std::uintmax_t used() const { return used_; }
  std::uintmax_t limit() const { return limit_; }

 private:
  std::uintmax_t limit_;
  std::uintmax_t used_ = 0;
};

// Where an image's encoded bytes are; resolved before tinygltf runs. Buffer-view images
// have neither a path nor bytes here (the converter copies them from the validated view).
struct ImageRef {
  std::string path;  // a file inside the asset's folder (uri images)
  std::shared_ptr<const std::vector<std::uint8_t>> bytes;  // data URI images
  std::string mimeType;                                    // of a data URI
  std::string missing;  // why the image has no bytes crossray will read, or empty
};

// A glTF file made ready for tinygltf.
struct PreparedAsset {
  std::string shown;          // the path as given, for messages
  std::filesystem::path dir;  // the asset's folder, canonical
  bool binary = false;
  // What tinygltf parses: the JSON (re-serialized, buffer URIs rewritten so that tinygltf's
  // own decoding yields the path resolved here, data-URI images replaced by a placeholder),
  // or a GLB rebuilt from that JSON and the BIN chunk.
  std::string json;
  std::vector<unsigned char> glb;
  std::vector<ImageRef> images;            // one per entry of "images"
  std::uintmax_t externalBufferBytes = 0;  // what the file callbacks may read in all
  std::vector<std::string> warnings;

  // What tinygltf 2.7 cannot take as the file has it, changed in the JSON it parses and put
  // back into its model by restoreModel:
  std::vector<std::uint64_t> bufferBytes;  // each buffer's declared byteLength
  // Per buffer: why it has no data (no uri outside a GLB, a URI that is not read), or empty.
  // tinygltf is given a one-byte placeholder for it.
  std::vector<std::string> bufferMissing;
  // Primitives whose indices accessor has no buffer view (tinygltf refuses those): mesh,
  // primitive, accessor.
  std::vector<std::array<int, 3>> detachedIndices;
  // Accessors with a type glTF 2.0 does not define (tinygltf refuses those): kept unusable.
  std::vector<int> unknownTypeAccessors;
  // Filled by validateModel: primitives (mesh, primitive) whose data lies in a buffer
  // crossray does not read; the converter skips them.
  std::set<std::pair<int, int>> primitivesWithoutData;
};

// Puts into tinygltf's model what prepareAsset had to hide from it (see PreparedAsset).
void restoreModel(const PreparedAsset& prep, tinygltf::Model& model);

PreparedAsset prepareAsset(const std::string& path, const GltfOptions& options, ByteBudget& budget);

// The percent-decoded relative path of a file URI. Throws InputError "<what>: uri '<uri>' ..."
// for an empty or absolute URI, a scheme, a query or fragment, a bad percent escape, a NUL or
// backslash, or a '..' segment.
std::string decodeRelativeUri(const std::string& uri, const std::string& what);

// dir / relative, canonical, which must be a regular file inside dir (symbolic links are
// followed, and must not lead out). Throws InputError naming `what` and the URI.
std::filesystem::path resolveInside(const std::filesystem::path& dir, const std::string& relative,
                                    const std::string& uri, const std::string& what);

// The file callbacks tinygltf uses: they read only regular files inside `dir`, each at most
// maxFileBytes, all together at most `allowance` bytes; anything else is refused (and the
// reason kept in `refusal` for the error message).
struct FileGuard {
  std::filesystem::path dir;
  std::uintmax_t maxFileBytes = 0;
  std::uintmax_t allowance = 0;
  std::uintmax_t read = 0;
  std::string refusal;
  std::vector<std::string> readFiles;  // each file read, resolved
};
tinygltf::FsCallbacks guardedFileCallbacks(FileGuard& guard);

}  // namespace crossray::gltf_detail
