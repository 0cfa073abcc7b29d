#pragma once
// The texture cache both renderers draw from: each image is decoded once per encoding and
// turned into a MIP chain (or a cube map) that the ray tracer samples and the raster path
// uploads, so both see the same texels.
//
// A texture that cannot be used (unreadable, refused, over the limits, or holding NaN or
// infinite texels) is an InputError under `strict`. Otherwise it is replaced by the visible
// fallback, an 8 x 8 checkerboard of magenta (1, 0, 1, 1) and black (0, 0, 0, 1) texels
// (texel (i, j) magenta when i + j is even), and a warning is recorded:
//   "<where>: texture <label>: <reason>; using the fallback"
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "texture/texture.hpp"
#include "texture/texture_desc.hpp"
#include "texture/texture_image.hpp"

namespace crossray {

class TextureLibrary {
 public:
  explicit TextureLibrary(bool strict = false, TextureLimits limits = {});

  // The texture of a binding: the same (source key, encoding) gives the same pointer, loaded
  // once; a failed one gives fallbackTexture() (and one warning). Thread-safe.
  std::shared_ptr<const MipChain> get(const TextureBinding& binding);

  // An environment map, from six cube faces (+x -x +y -y +z -z, square and all one size) or
  // from one equirectangular image (CubeMap::fromEquirect, faces of width / 4). Images are
  // read as colour (TextureEncoding::SRGB: 8- and 16-bit files are sRGB-decoded, float files
  // are used as stored). Cached like get(); a failed one gives fallbackEnvironment().
  // Throws InputError, even when not strict, unless exactly one of the two forms is given
  // (six faces, or an equirectangular image). Thread-safe.
  std::shared_ptr<const CubeMap> environment(const std::vector<TextureSource>& faces,
                                             const std::optional<TextureSource>& equirect,
                                             const std::string& where);

  // Every warning so far, in order. Read it once loading is done (not synchronized).
  const std::vector<std::string>& warnings() const { return warnings_; }

  // The checkerboard (see the top of this file), and a cube map with it on every face.
  static std::shared_ptr<const MipChain> fallbackTexture();
  static std::shared_ptr<const CubeMap> fallbackEnvironment();

 private:
  std::shared_ptr<const MipChain> load(const TextureSource& source, TextureEncoding encoding);
  // Under strict rethrows `error` prefixed by `where`; otherwise records the warning.
  void reject(const std::string& where, const std::string& error);

  bool strict_;
  TextureLimits limits_;
  std::mutex mutex_;
  std::map<std::string, std::shared_ptr<const MipChain>> textures_;
  std::map<std::string, std::shared_ptr<const CubeMap>> environments_;
  std::vector<std::string> warnings_;
};

}  // namespace crossray
