// libFuzzer target: texture image bytes, as a glTF buffer view or data URI hands them over:
// the header checks (checkImageBytes), then, for bytes they accept, the decode through
// OpenImageIO (decodeTexture, which repeats the checks), with the renderer's default
// limits. InputError is the expected rejection; any other exception escapes to libFuzzer.
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <span>
#include <vector>

#include "input/image_format.hpp"
#include "math/errors.hpp"
#include "texture/texture_desc.hpp"
#include "texture/texture_image.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const crossray::TextureLimits limits;
  try {
    crossray::checkImageBytes(std::span<const std::uint8_t>(data, size), "fuzz", limits);
  } catch (const crossray::InputError&) { return 0; }
  crossray::TextureSource source;
  source.bytes = std::make_shared<const std::vector<std::uint8_t>>(data, data + size);
  source.label = "fuzz";
  try {
    const crossray::DecodedTexture decoded =
        crossray::decodeTexture(source, crossray::TextureEncoding::SRGB, limits);
    // What the samplers index by: a decoded texture that breaks it is a finding too.
    if (decoded.width < 1 || decoded.height < 1 ||
        decoded.rgba.size() != std::size_t(decoded.width) * std::size_t(decoded.height) * 4) {
      std::fprintf(stderr, "fuzz_texture: decoded %d x %d with %zu floats\n", decoded.width,
                   decoded.height, decoded.rgba.size());
      std::abort();
    }
  } catch (const crossray::InputError&) {}
  return 0;
}
