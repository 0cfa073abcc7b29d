#pragma once
// What display images go through: OpenColorIO's display transforms and OpenImageIO's PNG and
// JPEG writers, which live in the run-time module crossray_oiio_module.so (math/modules.hpp)
// with the input layer's OIIO readers (input/image_reader.hpp). The image layer opens it on
// the first display image, so EXR output never loads OIIO or OCIO.
#include <cstdint>
#include <string>
#include <vector>

#include "image/display.hpp"
#include "image/image.hpp"

namespace crossray {

// A display image for the file writer: interleaved 8-bit R G B (A) pixels, row 0 on top.
struct DisplayPixels {
  int width = 0;
  int height = 0;
  int channels = 3;                   // 3, or 4 with unassociated alpha
  std::vector<Attribute> attributes;  // header attributes, OIIO's names (oiio:ColorSpace, ...)
  std::vector<std::uint8_t> values;
};

// The module's table for the image layer (the functions of display.hpp that need OCIO, as
// documented there, and the encoder).
struct DisplayModule {
  // The layout of this table and of the types it passes; raised on every change to either.
  static constexpr int kAbiVersion = 1;
  int abiVersion = kAbiVersion;
  std::vector<std::string> (*displays)() = nullptr;
  std::vector<std::string> (*views)(const std::string& display) = nullptr;
  DisplayView (*resolve)(const std::string& display, const std::string& view) = nullptr;
  std::string (*colorSpace)(const DisplayView& displayView) = nullptr;
  // Applies the display/view transform (from the scene-linear space) to `pixels` RGBA floats
  // in place; alpha passes through.
  void (*transform)(const DisplayView& displayView, float* rgba, int width, int height) = nullptr;
  // The bytes of the file OIIO writes for `pixels` in the format of `path`'s extension
  // (the file itself is not touched). Throws RenderError "<path>: cannot write the image: ...".
  std::vector<unsigned char> (*encode)(const std::string& path,
                                       const DisplayPixels& pixels) = nullptr;
};

inline constexpr const char* kDisplayModuleEntry = "crossray_display_module";

// The module's table, loaded on the first call. Throws RenderError naming the module's paths
// when it is missing or was built from other sources.
const DisplayModule& displayModule();

}  // namespace crossray
