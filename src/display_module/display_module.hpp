#pragma once
// The run-time module crossray_display_module.so: every use of OpenColorIO and libpng, behind
// the table the image layer opens it through (image/display_module.hpp). module.cpp exports
// the table.
#include <OpenColorIO/OpenColorIO.h>

#include <string>
#include <vector>

#include "image/display_module.hpp"

namespace crossray {

// ocio_display.cpp: DisplayModule's OCIO functions.
std::vector<std::string> ocioModuleDisplays();
std::vector<std::string> ocioModuleViews(const std::string& display);
DisplayView ocioModuleResolve(const std::string& display, const std::string& view);
std::string ocioModuleColorSpace(const DisplayView& displayView);
void ocioModuleTransform(const DisplayView& displayView, float* rgba, int width, int height);

// ocio_luts.cpp: the shipped config's FileTransforms as the transforms of the LUT files compiled
// in beside it (ocio/luts/, embedded by src/CMakeLists.txt as kShippedPbrNeutralLut), since OCIO
// 2.1 reads a FileTransform's file from disk only. Returns `transform` with every FileTransform
// replaced (a GroupTransform is copied); throws RenderError for a file that is not compiled in
// or does not parse.
OCIO_NAMESPACE::ConstTransformRcPtr withShippedLuts(
    const OCIO_NAMESPACE::ConstTransformRcPtr& transform);

// png_writer.cpp: DisplayModule::encodePng.
std::vector<unsigned char> encodePng(const std::string& path, const DisplayPixels& pixels);

}  // namespace crossray
