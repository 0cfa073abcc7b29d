#include "oiio_module/oiio_module.hpp"

#define CROSSRAY_MODULE_ENTRY extern "C" __attribute__((visibility("default")))

CROSSRAY_MODULE_ENTRY const crossray::OiioReaderModule* crossray_oiio_reader_module() {
  static const crossray::OiioReaderModule module = [] {
    crossray::OiioReaderModule m;
    m.open = crossray::openOiioImage;
    m.clearError = crossray::clearOiioError;
    return m;
  }();
  return &module;
}

CROSSRAY_MODULE_ENTRY const crossray::DisplayModule* crossray_display_module() {
  static const crossray::DisplayModule module = [] {
    crossray::DisplayModule m;
    m.displays = crossray::ocioModuleDisplays;
    m.views = crossray::ocioModuleViews;
    m.resolve = crossray::ocioModuleResolve;
    m.colorSpace = crossray::ocioModuleColorSpace;
    m.transform = crossray::ocioModuleTransform;
    m.encode = crossray::encodeDisplayFile;
    return m;
  }();
  return &module;
}
