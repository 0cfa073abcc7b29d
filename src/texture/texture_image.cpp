#include "texture/texture_image.hpp"

#include <OpenImageIO/filesystem.h>
#include <OpenImageIO/imageio.h>

#include <algorithm>
#include <array>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <memory>
#include <mutex>
#include <new>
#include <span>

#include "math/errors.hpp"
#include "math/input_files.hpp"
#include "texture/texture_format.hpp"

namespace crossray {
namespace fs = std::filesystem;
namespace {

// Process-wide OIIO settings, the same values image/image_io.cpp sets.
void configureOiio() {
  static std::once_flag once;
  std::call_once(once, [] {
    // Only the reader picked from the bytes may see them (we also create readers by name).
    OIIO::attribute("try_all_readers", 0);
    OIIO::attribute("limits:imagesize_MB", 1024);
  });
}

std::string labelOf(const TextureSource& source) {
  if (!source.label.empty()) return source.label;
  if (!source.path.empty()) return source.path;
  return source.bytes ? "embedded image" : "texture";
}

std::vector<std::uint8_t> readFile(const std::string& path, const std::string& label,
                                   const TextureLimits& limits) {
  requireRegularFile(path, label);
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(label + ": cannot open: " + std::strerror(errno));
  in.seekg(0, std::ios::end);
  const std::streamoff size = in.tellg();
  in.seekg(0, std::ios::beg);
  if (size < 0) throw InputError(label + ": cannot tell the file's size");
  if (static_cast<std::uint64_t>(size) > limits.maxBytes) {
    throw InputError(label + ": file of " + std::to_string(size) + " bytes is over the limit of " +
                     std::to_string(limits.maxBytes) + " bytes");
  }
  std::vector<std::uint8_t> bytes(static_cast<std::size_t>(size));
  in.read(reinterpret_cast<char*>(bytes.data()), size);
  if (in.gcount() != size) throw InputError(label + ": read error");
  return bytes;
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

enum class Sample { UInt8, UInt16, OtherInteger, Float };

Sample sampleKind(const OIIO::ImageSpec& spec, int channels) {
  // A file whose channels differ in type is read as float (OIIO's widest type).
  OIIO::TypeDesc type = spec.format;
  for (int c = 0; c < channels && c < static_cast<int>(spec.channelformats.size()); ++c) {
    if (spec.channelformats[static_cast<std::size_t>(c)] != type) return Sample::Float;
  }
  if (type == OIIO::TypeDesc::UINT8) return Sample::UInt8;
  if (type == OIIO::TypeDesc::UINT16) return Sample::UInt16;
  if (type.basetype == OIIO::TypeDesc::HALF || type.basetype == OIIO::TypeDesc::FLOAT ||
      type.basetype == OIIO::TypeDesc::DOUBLE) {
    return Sample::Float;
  }
  return Sample::OtherInteger;
}

// The largest per-channel size in bytes of the file's own sample types.
std::uint64_t nativeValueBytes(const OIIO::ImageSpec& spec) {
  std::uint64_t size = spec.format.size();
  for (const OIIO::TypeDesc& t : spec.channelformats) {
    size = std::max<std::uint64_t>(size, t.size());
  }
  return std::max<std::uint64_t>(size, 1);
}

DecodedTexture decodeBytes(std::span<const std::uint8_t> input, const std::string& label,
                           TextureEncoding encoding, const TextureLimits& limits) {
  const CheckedImageBytes checked = checkImageBytes(input, label, limits);
  const std::span<const std::uint8_t> bytes =
      checked.rewritten.empty() ? input : std::span<const std::uint8_t>(checked.rewritten);
  const std::string format(textureFormatName(checked.format));

  std::unique_ptr<OIIO::ImageInput> in =
      OIIO::ImageInput::create(std::string(oiioPluginName(checked.format)));
  if (!in) throw InputError(label + ": " + OIIO::geterror());
  auto failure = [&](const std::string& what) {
    std::string why = in->geterror();
    if (why.empty()) why = OIIO::geterror();
    if (why.empty()) why = "no reason given";
    return InputError(label + ": " + what + ": " + why);
  };
  OIIO::Filesystem::IOMemReader memory(bytes.data(), bytes.size());
  OIIO::Filesystem::IOProxy* proxy = &memory;
  OIIO::ImageSpec config;
  config.attribute("oiio:UnassociatedAlpha", 1);  // colour as stored, never premultiplied
  config.attribute("oiio:ioproxy", OIIO::TypeDesc::PTR, &proxy);
  OIIO::ImageSpec spec;
  if (!in->open(label, spec, config) || in->has_error()) {
    throw failure(format + " header unreadable");
  }
  if (spec.deep) throw InputError(label + ": deep images are not supported");
  if (spec.depth > 1) throw InputError(label + ": volume images are not supported");
  const auto dim = [](int v) { return static_cast<std::uint64_t>(std::max(v, 0)); };
  checkDeclaredSize(label, "image", dim(spec.width), dim(spec.height),
                    std::max<std::uint64_t>(dim(spec.nchannels), 4), sizeof(float), limits);
  checkDeclaredSize(label, "image", dim(spec.width), dim(spec.height), dim(spec.nchannels),
                    nativeValueBytes(spec), limits);
  if (spec.tile_width > 0) {
    // Readers allocate whole tiles: a crafted 3604866 x 256 tile of a 64 x 64 image costs
    // seconds and gigabytes before the read fails.
    const std::uint64_t tileRows =
        dim(spec.tile_height) * std::max<std::uint64_t>(dim(spec.tile_depth), 1);
    checkDeclaredSize(label, "tile", dim(spec.tile_width), tileRows, dim(spec.nchannels),
                      std::max<std::uint64_t>(nativeValueBytes(spec), sizeof(float)), limits);
  }
  if (checked.width != 0 &&
      (checked.width != dim(spec.width) || checked.height != dim(spec.height))) {
    throw InputError(label + ": " + format + " header declares " + std::to_string(checked.width) +
                     " x " + std::to_string(checked.height) + " but decodes as " +
                     std::to_string(spec.width) + " x " + std::to_string(spec.height));
  }

  const int channels = std::min(spec.nchannels, 4);
  const Sample kind = sampleKind(spec, channels);
  const std::size_t width = dim(spec.width);
  const std::size_t height = dim(spec.height);
  const std::size_t texels = width * height;
  const std::size_t values = texels * static_cast<std::size_t>(channels);
  std::vector<std::uint8_t> raw8;
  std::vector<std::uint16_t> raw16;
  std::vector<float> rawFloat;
  void* target = nullptr;
  OIIO::TypeDesc readType = OIIO::TypeDesc::FLOAT;
  if (kind == Sample::UInt8) {
    raw8.resize(values);
    target = raw8.data();
    readType = OIIO::TypeDesc::UINT8;
  } else if (kind == Sample::UInt16) {
    raw16.resize(values);
    target = raw16.data();
    readType = OIIO::TypeDesc::UINT16;
  } else {
    rawFloat.resize(values);
    target = rawFloat.data();
  }
  if (!in->read_image(0, 0, 0, channels, readType, target) || in->has_error()) {
    throw failure(format + " pixels unreadable");
  }
  if (!in->close() || in->has_error()) throw failure(format + " close failed");

  DecodedTexture out;
  out.width = spec.width;
  out.height = spec.height;
  out.channels = spec.nchannels;
  out.rgba.resize(texels * 4);
  const bool srgb = encoding == TextureEncoding::SRGB && kind != Sample::Float;
  // Colour channels: grey, or r g b; the alpha (channel 1 of 2, channel 3 of 4) stays linear.
  const int colourChannels = channels == 2 ? 1 : std::min(channels, 3);
  auto value = [&](std::size_t k, int c) -> float {
    const bool colour = c < colourChannels;
    switch (kind) {
      case Sample::UInt8:
        return srgb && colour ? srgb8()[raw8[k]] : static_cast<float>(raw8[k] / 255.0);
      case Sample::UInt16:
        return srgb && colour ? srgb16()[raw16[k]] : static_cast<float>(raw16[k] / 65535.0);
      case Sample::OtherInteger:
        return srgb && colour ? static_cast<float>(srgbToLinear(rawFloat[k])) : rawFloat[k];
      case Sample::Float:
        return rawFloat[k];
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
    if (nan) ++out.nanTexels;
    else if (inf) ++out.infTexels;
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
  configureOiio();
  try {
    if (source.bytes) {
      if (source.bytes->size() > limits.maxBytes) {
        throw InputError(label + ": " + std::to_string(source.bytes->size()) +
                         " embedded bytes are over the limit of " +
                         std::to_string(limits.maxBytes));
      }
      return decodeBytes(*source.bytes, label, encoding, limits);
    }
    if (source.path.empty()) {
      throw InputError(label + ": texture source has neither a path nor bytes");
    }
    const std::vector<std::uint8_t> bytes = readFile(source.path, label, limits);
    return decodeBytes(bytes, label, encoding, limits);
  } catch (const InputError&) {
    throw;
  } catch (const std::bad_alloc&) {
    OIIO::geterror();  // leave no stale message for the next read
    throw InputError(label + ": out of memory while decoding");
  } catch (const std::exception& e) {
    OIIO::geterror();
    // OpenEXR and others throw for absurd headers (std::length_error, Iex exceptions).
    throw InputError(label + ": " + e.what());
  } catch (...) {
    OIIO::geterror();
    throw InputError(label + ": unknown error while decoding");
  }
}

}  // namespace crossray
