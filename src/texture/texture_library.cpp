#include "texture/texture_library.hpp"

#include <utility>

#include "math/errors.hpp"

namespace crossray {
namespace {

std::string prefixed(const std::string& where, const std::string& message) {
  return where.empty() ? message : where + ": " + message;
}

std::string encodingKey(TextureEncoding encoding) {
  return encoding == TextureEncoding::SRGB ? "srgb" : "linear";
}

MipChain checkerboard() {
  constexpr int kSize = 8;
  std::vector<float> rgba(kSize * kSize * 4);
  for (int j = 0; j < kSize; ++j) {
    for (int i = 0; i < kSize; ++i) {
      const bool magenta = (i + j) % 2 == 0;
      float* t = &rgba[static_cast<std::size_t>((j * kSize + i) * 4)];
      t[0] = magenta ? 1.0f : 0.0f;
      t[1] = 0.0f;
      t[2] = magenta ? 1.0f : 0.0f;
      t[3] = 1.0f;
    }
  }
  return MipChain::build(kSize, kSize, std::move(rgba));
}

}  // namespace

TextureLibrary::TextureLibrary(bool strict, TextureLimits limits)
    : strict_(strict), limits_(limits) {}

std::shared_ptr<const MipChain> TextureLibrary::fallbackTexture() {
  static const std::shared_ptr<const MipChain> fallback =
      std::make_shared<const MipChain>(checkerboard());
  return fallback;
}

std::shared_ptr<const CubeMap> TextureLibrary::fallbackEnvironment() {
  static const std::shared_ptr<const CubeMap> fallback = [] {
    std::array<MipChain, 6> faces;
    for (MipChain& face : faces) face = *fallbackTexture();
    return std::make_shared<const CubeMap>(std::move(faces));
  }();
  return fallback;
}

void TextureLibrary::reject(const std::string& where, const std::string& error) {
  if (strict_) throw InputError(prefixed(where, error));
  warnings_.push_back(prefixed(where, error + "; using the fallback"));
}

std::shared_ptr<const MipChain> TextureLibrary::load(const TextureSource& source,
                                                     TextureEncoding encoding) {
  // Throws InputError (message "<label>: ...") for anything unusable.
  DecodedTexture decoded = decodeTexture(source, encoding, limits_);
  if (decoded.nanTexels > 0 || decoded.infTexels > 0) {
    const std::string label = !source.label.empty()  ? source.label
                              : !source.path.empty() ? source.path
                                                     : std::string("embedded image");
    throw InputError(label + ": " + std::to_string(decoded.nanTexels) + " NaN and " +
                     std::to_string(decoded.infTexels) + " infinite texels, the first at (" +
                     std::to_string(decoded.firstNonFiniteX) + ", " +
                     std::to_string(decoded.firstNonFiniteY) + ")");
  }
  return std::make_shared<const MipChain>(
      MipChain::build(decoded.width, decoded.height, std::move(decoded.rgba)));
}

std::shared_ptr<const MipChain> TextureLibrary::get(const TextureBinding& binding) {
  const std::lock_guard<std::mutex> lock(mutex_);
  // (Appended piece by piece: GCC 12 warns falsely (-Wrestrict) on "literal" + std::string.)
  std::string key = binding.source.key();
  key += '\n';
  key += encodingKey(binding.encoding);
  if (const auto found = textures_.find(key); found != textures_.end()) return found->second;
  std::shared_ptr<const MipChain> texture;
  try {
    texture = load(binding.source, binding.encoding);
  } catch (const InputError& e) {
    std::string message = "texture ";
    message += e.what();
    reject(binding.where, message);
    texture = fallbackTexture();
  }
  textures_.emplace(key, texture);
  return texture;
}

std::shared_ptr<const CubeMap> TextureLibrary::environment(
    const std::vector<TextureSource>& faces, const std::optional<TextureSource>& equirect,
    const std::string& where) {
  if (equirect && !faces.empty()) {
    throw InputError(
        prefixed(where, "environment has both cube faces and an equirectangular image"));
  }
  if (!equirect && faces.size() != 6) {
    throw InputError(prefixed(where,
                              "environment needs 6 cube faces (+x -x +y -y +z -z) or an "
                              "equirectangular image, got " +
                                  std::to_string(faces.size()) + " faces"));
  }
  const std::lock_guard<std::mutex> lock(mutex_);
  std::string key = equirect ? "equirect" : "cube";
  for (const TextureSource& face : equirect ? std::vector<TextureSource>{*equirect} : faces) {
    key += '\n';
    key += face.key();
  }
  if (const auto found = environments_.find(key); found != environments_.end()) {
    return found->second;
  }

  std::shared_ptr<const CubeMap> cube;
  std::string failure;
  try {
    if (equirect) {
      const std::shared_ptr<const MipChain> image = load(*equirect, TextureEncoding::SRGB);
      cube = std::make_shared<const CubeMap>(CubeMap::fromEquirect(*image));
    } else {
      std::array<MipChain, 6> chains;
      for (std::size_t f = 0; f < 6; ++f) chains[f] = *load(faces[f], TextureEncoding::SRGB);
      cube = std::make_shared<const CubeMap>(std::move(chains));
    }
  } catch (const InputError& e) {
    // Decoding errors start with the image's label; a cube map's size rule names the face.
    const std::string message = e.what();
    failure = message.rfind("cube map ", 0) == 0 ? "environment " : "texture ";
    failure += message;
  }
  if (!failure.empty()) {
    reject(where, failure);
    cube = fallbackEnvironment();
  }
  environments_.emplace(key, cube);
  return cube;
}

}  // namespace crossray
