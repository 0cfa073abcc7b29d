#include "image/display.hpp"

#include <cmath>
#include <cstdlib>

#include "image/display_module.hpp"
#include "input/image_reader.hpp"
#include "math/errors.hpp"
#include "math/modules.hpp"

namespace crossray {
namespace {

std::uint8_t quantize(float v) {
  if (!(v > 0.0f)) return 0;  // also NaN
  if (!(v < 1.0f)) return 255;
  return static_cast<std::uint8_t>(std::floor(v * 255.0f + 0.5f));
}

}  // namespace

const DisplayModule& displayModule() {
  static const DisplayModule& module =
      moduleTable<DisplayModule>(kDisplayModuleFile, kDisplayModuleEntry);
  return module;
}

const OiioWriterModule& oiioWriterModule() {
  static const OiioWriterModule& module =
      moduleTable<OiioWriterModule>(kOiioModuleFile, kOiioWriterModuleEntry);
  return module;
}

std::string ocioConfigSource() {
  const char* env = std::getenv("OCIO");
  if (env != nullptr && *env != '\0') return std::string("$OCIO=") + env;
  return "built-in ocio/config.ocio";
}

std::vector<std::string> ocioDisplays() { return displayModule().displays(); }

std::vector<std::string> ocioViews(const std::string& display) {
  return displayModule().views(display);
}

DisplayView resolveDisplayView(const std::string& display, const std::string& view) {
  return displayModule().resolve(display, view);
}

std::string displayColorSpace(const DisplayView& displayView) {
  return displayModule().colorSpace(displayView);
}

std::vector<std::uint8_t> toDisplay8(const Image& image, const DisplayView& displayView,
                                     bool withAlpha, float exposure) {
  if (!image.hasBeauty()) {
    throw InputError("a display image needs the beauty channels R, G, B, A");
  }
  if (!std::isfinite(exposure)) {
    throw InputError("exposure must be a finite number of stops, got " + std::to_string(exposure));
  }
  const float scale = std::exp2(exposure);
  const std::size_t pixels =
      static_cast<std::size_t>(image.width()) * static_cast<std::size_t>(image.height());
  std::vector<float> rgba(4 * pixels);
  for (int y = 0; y < image.height(); ++y) {
    for (int x = 0; x < image.width(); ++x) {
      Vec4f c = image.beauty(x, y);
      // Unassociate only where alpha is fractional: A = 0 keeps its (emissive) colour, and
      // A = 1 needs no division.
      if (withAlpha && c.a > 0.0f && c.a < 1.0f) c = Vec4f(Vec3f(c) / c.a, c.a);
      if (exposure != 0.0f) c = Vec4f(Vec3f(c) * scale, c.a);
      const std::size_t i = 4 * (static_cast<std::size_t>(y) * image.width() + x);
      for (int k = 0; k < 4; ++k) rgba[i + static_cast<std::size_t>(k)] = c[k];
    }
  }
  displayModule().transform(displayView, rgba.data(), image.width(), image.height());
  const std::size_t channels = withAlpha ? 4 : 3;
  std::vector<std::uint8_t> out(channels * pixels);
  for (std::size_t p = 0; p < pixels; ++p) {
    for (std::size_t k = 0; k < channels; ++k) out[channels * p + k] = quantize(rgba[4 * p + k]);
  }
  return out;
}

}  // namespace crossray
