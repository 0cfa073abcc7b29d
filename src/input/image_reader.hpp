#pragma once
// What ImageDecoder (image_decode.hpp) decodes through: one open image. OpenEXR's reader is
// in this layer (exr_decode.hpp); OpenImageIO's readers, for the other formats, live in the
// run-time module crossray_oiio_module.so (math/modules.hpp), which the decoder
// opens on the first file that needs OIIO, so a program that reads no such file never loads
// OIIO and the codecs under it.
#include <cstdint>
#include <memory>
#include <span>
#include <string>

#include "input/image_decode.hpp"
#include "input/image_format.hpp"

namespace crossray {

class ImageReader {
 public:
  virtual ~ImageReader() = default;
  virtual StoredSamples storedSamples(int channels) const = 0;
  virtual void read(int channels, SampleType type, void* out) = 0;
};

// The module's table for the input layer.
struct OiioReaderModule {
  // The layout of this table and of the types it passes; raised on every change to either.
  static constexpr int kAbiVersion = 1;
  int abiVersion = kAbiVersion;
  // Opens `bytes` with the OIIO reader of checked.format and fills `header`, with every check
  // ImageDecoder's constructor documents.
  std::unique_ptr<ImageReader> (*open)(std::span<const std::uint8_t> bytes,
                                       const CheckedImageBytes& checked, const std::string& label,
                                       const ImageLimits& limits, ImageHeader& header) = nullptr;
  // Drops OIIO's pending error message (after a decode threw), so no stale one reaches the
  // next read.
  void (*clearError)() = nullptr;
};

inline constexpr const char* kOiioModuleFile = "crossray_oiio_module.so";
inline constexpr const char* kOiioReaderModuleEntry = "crossray_oiio_reader_module";

}  // namespace crossray
