#include "image/display.hpp"

#include <OpenColorIO/OpenColorIO.h>

#include <cmath>
#include <cstdlib>
#include <sstream>

#include "image/shipped_ocio_config.hpp"
#include "math/errors.hpp"

namespace crossray {
namespace OCIO = OCIO_NAMESPACE;
namespace {

std::string joined(const std::vector<std::string>& names) {
  std::string text;
  for (const std::string& n : names) text += (text.empty() ? "" : ", ") + n;
  return text;
}

OCIO::ConstConfigRcPtr loadConfig() {
  const char* env = std::getenv("OCIO");
  if (env != nullptr && *env != '\0') {
    try {
      OCIO::ConstConfigRcPtr config = OCIO::Config::CreateFromFile(env);
      config->validate();
      return config;
    } catch (const OCIO::Exception& e) {
      throw InputError(std::string("$OCIO=") + env + ": cannot load the OCIO config: " + e.what());
    }
  }
  try {
    std::istringstream stream{std::string(kShippedOcioConfig)};
    OCIO::ConstConfigRcPtr config = OCIO::Config::CreateFromStream(stream);
    config->validate();
    return config;
  } catch (const OCIO::Exception& e) {
    throw RenderError(std::string("the built-in OCIO config is invalid: ") + e.what());
  }
}

std::vector<std::string> displaysOf(const OCIO::ConstConfigRcPtr& config) {
  std::vector<std::string> names;
  for (int i = 0; i < config->getNumDisplays(); ++i) names.emplace_back(config->getDisplay(i));
  return names;
}

std::vector<std::string> viewsOf(const OCIO::ConstConfigRcPtr& config, const std::string& display) {
  std::vector<std::string> names;
  for (int i = 0; i < config->getNumViews(display.c_str()); ++i) {
    names.emplace_back(config->getView(display.c_str(), i));
  }
  return names;
}

bool contains(const std::vector<std::string>& names, const std::string& name) {
  for (const std::string& n : names) {
    if (n == name) return true;
  }
  return false;
}

DisplayView resolve(const OCIO::ConstConfigRcPtr& config, const std::string& display,
                    const std::string& view) {
  DisplayView result{display.empty() ? config->getDefaultDisplay() : display, view};
  const std::vector<std::string> displays = displaysOf(config);
  if (!contains(displays, result.display)) {
    throw InputError("unknown display '" + result.display + "' in " + ocioConfigSource() +
                     " (valid: " + joined(displays) + ")");
  }
  if (result.view.empty()) result.view = config->getDefaultView(result.display.c_str());
  const std::vector<std::string> views = viewsOf(config, result.display);
  if (!contains(views, result.view)) {
    throw InputError("unknown view '" + result.view + "' for display '" + result.display + "' in " +
                     ocioConfigSource() + " (valid: " + joined(views) + ")");
  }
  return result;
}

// The renderers' colour space: "lin_rec709" when the config has it (the shipped one does),
// otherwise whatever the config calls scene-linear.
const char* sceneLinearSpace(const OCIO::ConstConfigRcPtr& config) {
  if (config->getColorSpace("lin_rec709") != nullptr) return "lin_rec709";
  if (config->hasRole(OCIO::ROLE_SCENE_LINEAR)) return OCIO::ROLE_SCENE_LINEAR;
  throw InputError(ocioConfigSource() +
                   ": the OCIO config has neither a 'lin_rec709' colour space nor a "
                   "scene_linear role");
}

std::uint8_t quantize(float v) {
  if (!(v > 0.0f)) return 0;  // also NaN
  if (!(v < 1.0f)) return 255;
  return static_cast<std::uint8_t>(std::floor(v * 255.0f + 0.5f));
}

}  // namespace

std::string ocioConfigSource() {
  const char* env = std::getenv("OCIO");
  if (env != nullptr && *env != '\0') return std::string("$OCIO=") + env;
  return "built-in ocio/config.ocio";
}

std::vector<std::string> ocioDisplays() { return displaysOf(loadConfig()); }

std::vector<std::string> ocioViews(const std::string& display) {
  const OCIO::ConstConfigRcPtr config = loadConfig();
  return viewsOf(config, resolve(config, display, "").display);
}

DisplayView resolveDisplayView(const std::string& display, const std::string& view) {
  return resolve(loadConfig(), display, view);
}

std::string displayColorSpace(const DisplayView& displayView) {
  const OCIO::ConstConfigRcPtr config = loadConfig();
  const DisplayView dv = resolve(config, displayView.display, displayView.view);
  return config->getDisplayViewColorSpaceName(dv.display.c_str(), dv.view.c_str());
}

std::vector<std::uint8_t> toDisplay8(const Image& image, const DisplayView& displayView,
                                     bool withAlpha) {
  if (!image.hasBeauty()) {
    throw InputError("a display image needs the beauty channels R, G, B, A");
  }
  const OCIO::ConstConfigRcPtr config = loadConfig();
  const DisplayView dv = resolve(config, displayView.display, displayView.view);
  const std::size_t pixels =
      static_cast<std::size_t>(image.width()) * static_cast<std::size_t>(image.height());
  std::vector<float> rgba(4 * pixels);
  for (int y = 0; y < image.height(); ++y) {
    for (int x = 0; x < image.width(); ++x) {
      Vec4f c = image.beauty(x, y);
      // Unassociate only where alpha is fractional: A = 0 keeps its (emissive) colour, and
      // A = 1 needs no division.
      if (withAlpha && c.a > 0.0f && c.a < 1.0f) c = Vec4f(Vec3f(c) / c.a, c.a);
      const std::size_t i = 4 * (static_cast<std::size_t>(y) * image.width() + x);
      for (int k = 0; k < 4; ++k) rgba[i + static_cast<std::size_t>(k)] = c[k];
    }
  }
  try {
    OCIO::ConstProcessorRcPtr processor = config->getProcessor(
        sceneLinearSpace(config), dv.display.c_str(), dv.view.c_str(), OCIO::TRANSFORM_DIR_FORWARD);
    OCIO::PackedImageDesc desc(rgba.data(), image.width(), image.height(), 4);
    processor->getDefaultCPUProcessor()->apply(desc);  // OCIO passes alpha through
  } catch (const OCIO::Exception& e) {
    throw InputError(ocioConfigSource() + ": display '" + dv.display + "' view '" + dv.view +
                     "': " + e.what());
  }
  const std::size_t channels = withAlpha ? 4 : 3;
  std::vector<std::uint8_t> out(channels * pixels);
  for (std::size_t p = 0; p < pixels; ++p) {
    for (std::size_t k = 0; k < channels; ++k) out[channels * p + k] = quantize(rgba[4 * p + k]);
  }
  return out;
}

}  // namespace crossray
