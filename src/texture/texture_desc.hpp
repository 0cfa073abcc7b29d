#pragma once
// What a scene says about a texture: where its image comes from, how its texels are encoded
// and how coordinates outside [0,1] wrap. Plain values; loading is texture/texture_library.hpp.
//
// Texture space (§7.5): s, t in [0,1] span the image, texel (i, j) is centred at
// ((i + 1/2)/w, (j + 1/2)/h) (7.17), and t = 0 is the FIRST row of the file (its top row, as
// glTF's uv origin is the image's top-left corner). Both pipelines use this one rule: the ray
// tracer indexes rows in file order and the raster path uploads rows in file order, which GL
// puts at t = 0. A glTF uv is therefore used as (s, t) unchanged.
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "math/types.hpp"

namespace crossray {

// The wrap modes glTF allows, with GL's meaning (GL_REPEAT, GL_CLAMP_TO_EDGE,
// GL_MIRRORED_REPEAT).
enum class TextureWrap { Repeat, ClampToEdge, MirroredRepeat };

// How stored values become linear values (§7.1). Colour maps (diffuse/base colour, gloss,
// emission) are sRGB-encoded when they come from 8-bit files; data maps (normal, height,
// roughness, metallic, occlusion) are always read as they are stored.
enum class TextureEncoding { Linear, SRGB };

// An encoded image: a file, or bytes embedded in an asset (a glTF data URI or GLB buffer view).
struct TextureSource {
  std::string path;  // resolved file path; empty when `bytes` is set
  std::shared_ptr<const std::vector<std::uint8_t>> bytes;
  std::string mimeType;  // of embedded bytes ("image/png", "image/jpeg"), may be empty
  std::string label;     // for messages: the path, or "model.glb: image 3 (name)"
  // The cache key: two sources with the same key are the same image.
  std::string key() const { return bytes ? label : path; }
};

struct TextureBinding {
  TextureSource source;
  TextureEncoding encoding = TextureEncoding::Linear;
  TextureWrap wrapS = TextureWrap::Repeat;
  TextureWrap wrapT = TextureWrap::Repeat;
  // KHR_texture_transform (and the scene format's uv_transform), in glTF's order:
  // st = Translation(offset) * Rotation(rotation) * Scale(scale) * uv.
  Vec2 offset{0.0};
  double rotation = 0.0;  // radians
  Vec2 scale{1.0};
  std::string where;  // "file:line:column" or "model.gltf: material 2 normalTexture", for messages
};

}  // namespace crossray
