#include "texture/texture_image.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <span>

#include "input/file_read.hpp"
#include "input/image_decode.hpp"
#include "math/errors.hpp"

namespace crossray {
namespace {

std::string labelOf(const TextureSource& source) {
  if (!source.label.empty()) return source.label;
  if (!source.path.empty()) return source.path;
  return source.bytes ? "embedded image" : "texture";
}

const std::array<float, 256>& srgb8() {
  static const std::array<float, 256> table = [] {
    std::array<float, 256> t{};
    for (int v = 0; v < 256; ++v) {
      t[static_cast<std::size_t>(v)] = static_cast<float>(srgbToLinear(v / 255.0));
    }
    return t;
  }();
  return table;
}

const std::vector<float>& srgb16() {
  static const std::vector<float> table = [] {
    std::vector<float> t(65536);
    for (int v = 0; v < 65536; ++v) {
      t[static_cast<std::size_t>(v)] = static_cast<float>(srgbToLinear(v / 65535.0));
    }
    return t;
  }();
  return table;
}

DecodedTexture decodeBytes(std::span<const std::uint8_t> input, const std::string& label,
                           TextureEncoding encoding, const TextureLimits& limits) {
  const CheckedImageBytes checked = checkImageBytes(input, label, limits);
  ImageDecoder decoder(input, checked, label, limits);
  const ImageHeader& header = decoder.header();
  const int channels = std::min(header.channels, 4);
  const StoredSamples kind = decoder.storedSamples(channels);
  const std::size_t width = static_cast<std::size_t>(header.width);
  const std::size_t height = static_cast<std::size_t>(header.height);
  const std::size_t texels = width * height;
  const std::size_t values = texels * static_cast<std::size_t>(channels);
  std::vector<std::uint8_t> raw8;
  std::vector<std::uint16_t> raw16;
  std::vector<float> rawFloat;
  if (kind == StoredSamples::UInt8) {
    raw8.resize(values);
    decoder.read(channels, SampleType::UInt8, raw8.data());
  } else if (kind == StoredSamples::UInt16) {
    raw16.resize(values);
    decoder.read(channels, SampleType::UInt16, raw16.data());
  } else {
    rawFloat.resize(values);
    decoder.read(channels, SampleType::Float, rawFloat.data());
  }

  DecodedTexture out;
  out.width = header.width;
  out.height = header.height;
  out.channels = header.channels;
  out.rgba.resize(texels * 4);
  const bool srgb = encoding == TextureEncoding::SRGB && kind != StoredSamples::Float;
  // Colour channels: grey, or r g b; the alpha (channel 1 of 2, channel 3 of 4) stays linear.
  const int colourChannels = channels == 2 ? 1 : std::min(channels, 3);
  auto value = [&](std::size_t k, int c) -> float {
    const bool colour = c < colourChannels;
    switch (kind) {
      case StoredSamples::UInt8:
        return srgb && colour ? srgb8()[raw8[k]] : static_cast<float>(raw8[k] / 255.0);
      case StoredSamples::UInt16:
        return srgb && colour ? srgb16()[raw16[k]] : static_cast<float>(raw16[k] / 65535.0);
      case StoredSamples::OtherInteger:
        return srgb && colour ? static_cast<float>(srgbToLinear(rawFloat[k])) : rawFloat[k];
      case StoredSamples::Float: return rawFloat[k];
    }
    return 0.0f;
  };
  for (std::size_t p = 0; p < texels; ++p) {
    const std::size_t k = p * static_cast<std::size_t>(channels);
    float rgba[4] = {0.0f, 0.0f, 0.0f, 1.0f};
    switch (channels) {
      case 1:
        rgba[0] = rgba[1] = rgba[2] = value(k, 0);
        rgba[3] = 1.0f;
        break;
      case 2:
        rgba[0] = rgba[1] = rgba[2] = value(k, 0);
        rgba[3] = value(k + 1, 1);
        break;
      default:  // 3 or 4; with 3, alpha stays 1
        for (int c = 0; c < channels; ++c) rgba[c] = value(k + static_cast<std::size_t>(c), c);
        break;
    }
    bool nan = false;
    bool inf = false;
    for (int c = 0; c < 4; ++c) {
      out.rgba[p * 4 + static_cast<std::size_t>(c)] = rgba[c];
      nan = nan || std::isnan(rgba[c]);
      inf = inf || std::isinf(rgba[c]);
    }
    if (nan)
      ++out.nanTexels;
    else if (inf)
      ++out.infTexels;
    if ((nan || inf) && out.firstNonFiniteX < 0) {
      out.firstNonFiniteX = static_cast<int>(p % width);
      out.firstNonFiniteY = static_cast<int>(p / width);
    }
  }
  return out;
}

}  // namespace

double srgbToLinear(double c) {
  // IEC 61966-2-1:1999, the inverse of the encoding's piecewise curve.
  return c <= 0.04045 ? c / 12.92 : std::pow((c + 0.055) / 1.055, 2.4);
}

DecodedTexture decodeTexture(const TextureSource& source, TextureEncoding encoding,
                             const TextureLimits& limits) {
  const std::string label = labelOf(source);
  DecodedTexture decoded;
  guardDecoding(label, [&] {
    if (source.bytes) {
      if (source.bytes->size() > limits.maxBytes) {
        throw InputError(label + ": " + std::to_string(source.bytes->size()) +
                         " embedded bytes are over the limit of " +
                         std::to_string(limits.maxBytes));
      }
      decoded = decodeBytes(*source.bytes, label, encoding, limits);
      return;
    }
    if (source.path.empty()) {
      throw InputError(label + ": texture source has neither a path nor bytes");
    }
    const std::vector<std::uint8_t> bytes = readFileBytes(source.path, label, limits.maxBytes);
    decoded = decodeBytes(bytes, label, encoding, limits);
  });
  return decoded;
}

}  // namespace crossray
