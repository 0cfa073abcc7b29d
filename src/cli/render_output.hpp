#pragma once
// What the trace and raster commands share: the --aov list, the frame-to-Image copy and the
// metadata every crossray image records.
#include <string>
#include <vector>

#include "image/image.hpp"
#include "image/image_io.hpp"
#include "raster/raster_render.hpp"
#include "scene/scene.hpp"
#include "trace/framebuffer.hpp"

namespace crossray::cli {

// --aov takes a comma-separated list of depth, normal, albedo, id, or all / none. Errors are
// UsageError prefixed with `command`.
std::vector<Aov> parseAovs(const std::string& command, const std::string& text);

Image toImage(const FrameBuffer& frame, const std::vector<Aov>& aovs);
Image toImage(const RasterFrame& frame, const std::vector<Aov>& aovs);

// "crossray <command> <arguments...>".
std::string commandLine(const std::string& command, int argc, char** argv);

// version, gitCommit, commandLine, sceneFile, sceneSha256, resolution, samples, seed,
// pipeline = command.
std::vector<Attribute> commonMetadata(const std::string& command, int argc, char** argv,
                                      const std::string& scenePath, const FilmDesc& film);

}  // namespace crossray::cli
