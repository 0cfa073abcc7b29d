#include <OpenColorIO/OpenColorIO.h>

#include <algorithm>
#include <cstdlib>
#include <sstream>

#include "display_module/display_module.hpp"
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

bool hasFileTransform(const OCIO::ConstTransformRcPtr& transform) {
  if (OCIO::DynamicPtrCast<const OCIO::FileTransform>(transform)) return true;
  if (const auto group = OCIO::DynamicPtrCast<const OCIO::GroupTransform>(transform)) {
    for (int i = 0; i < group->getNumTransforms(); ++i) {
      if (hasFileTransform(group->getTransform(i))) return true;
    }
  }
  return false;
}

// The config a display/view's processor comes from. For the built-in config and a view whose
// colour space reads a LUT file, the built-in config with its LUT files compiled in
// (withShippedLuts), so nothing is read from disk; it is built once per process, on the first
// such view only, since parsing the LUT costs more than the rest of a small render.
OCIO::ConstConfigRcPtr processorConfig(const OCIO::ConstConfigRcPtr& config,
                                       const DisplayView& dv) {
  const char* env = std::getenv("OCIO");
  if (env != nullptr && *env != '\0') return config;
  const OCIO::ConstColorSpaceRcPtr space = config->getColorSpace(
      config->getDisplayViewColorSpaceName(dv.display.c_str(), dv.view.c_str()));
  const auto directions = {OCIO::COLORSPACE_DIR_TO_REFERENCE, OCIO::COLORSPACE_DIR_FROM_REFERENCE};
  if (space == nullptr || std::none_of(directions.begin(), directions.end(), [&](auto d) {
        return space->getTransform(d) && hasFileTransform(space->getTransform(d));
      })) {
    return config;
  }
  static const OCIO::ConstConfigRcPtr withLuts = [&] {
    try {
      OCIO::ConfigRcPtr copy = config->createEditableCopy();
      for (int i = 0; i < copy->getNumColorSpaces(); ++i) {
        OCIO::ColorSpaceRcPtr cs =
            copy->getColorSpace(copy->getColorSpaceNameByIndex(i))->createEditableCopy();
        for (const auto d : directions) {
          if (const OCIO::ConstTransformRcPtr t = cs->getTransform(d)) {
            cs->setTransform(withShippedLuts(t), d);
          }
        }
        copy->addColorSpace(cs);  // replaces the one of the same name
      }
      copy->validate();
      return OCIO::ConstConfigRcPtr(copy);
    } catch (const OCIO::Exception& e) {
      throw RenderError(std::string("the built-in OCIO config is invalid: ") + e.what());
    }
  }();
  return withLuts;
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

}  // namespace

std::vector<std::string> ocioModuleDisplays() { return displaysOf(loadConfig()); }

std::vector<std::string> ocioModuleViews(const std::string& display) {
  const OCIO::ConstConfigRcPtr config = loadConfig();
  return viewsOf(config, resolve(config, display, "").display);
}

DisplayView ocioModuleResolve(const std::string& display, const std::string& view) {
  return resolve(loadConfig(), display, view);
}

std::string ocioModuleColorSpace(const DisplayView& displayView) {
  const OCIO::ConstConfigRcPtr config = loadConfig();
  const DisplayView dv = resolve(config, displayView.display, displayView.view);
  return config->getDisplayViewColorSpaceName(dv.display.c_str(), dv.view.c_str());
}

void ocioModuleTransform(const DisplayView& displayView, float* rgba, int width, int height) {
  const OCIO::ConstConfigRcPtr config = loadConfig();
  const DisplayView dv = resolve(config, displayView.display, displayView.view);
  try {
    OCIO::ConstProcessorRcPtr processor =
        processorConfig(config, dv)
            ->getProcessor(sceneLinearSpace(config), dv.display.c_str(), dv.view.c_str(),
                           OCIO::TRANSFORM_DIR_FORWARD);
    OCIO::PackedImageDesc desc(rgba, width, height, 4);
    processor->getDefaultCPUProcessor()->apply(desc);  // OCIO passes alpha through
  } catch (const OCIO::Exception& e) {
    throw InputError(ocioConfigSource() + ": display '" + dv.display + "' view '" + dv.view +
                     "': " + e.what());
  }
}

}  // namespace crossray
