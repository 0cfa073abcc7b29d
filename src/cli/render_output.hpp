#pragma once
// What the trace and raster commands share: the --aov list and the metadata every crossray
// image records.
#include <string>
#include <vector>

#include "image/image.hpp"
#include "image/image_io.hpp"
#include "scene/scene.hpp"

namespace crossray::cli {

// --aov takes a comma-separated list of depth, normal, albedo, id, or all / none. Errors are
// UsageError prefixed with `command`.
std::vector<Aov> parseAovs(const std::string& command, const std::string& text);

// "crossray <command> <arguments...>".
std::string commandLine(const std::string& command, int argc, char** argv);

// Throws InputError when `output` is one of the files the render of `scene` reads (by device
// and inode): a render never overwrites its own input.
void refuseOverwritingInputs(const std::string& output, const SceneDesc& scene);

// Every file the render of `scene` reads (sceneInputFiles), one line each,
// "<SHA-256 of the file>  <its path relative to the scene file's folder>", in sorted order.
// Throws InputError naming a file that cannot be read.
std::string inputListing(const SceneDesc& scene);

// version, gitCommit, commandLine, sceneFile, sceneSha256 (the scene file alone), inputs
// (inputListing), inputsSha256 (the SHA-256 of that listing: one digest over every input),
// resolution, samples (the pipeline's samples per pixel: the tracer's film spp, the raster
// path's MSAA request), seed, libm (math/libm_variant.hpp), pipeline = command.
std::vector<Attribute> commonMetadata(const std::string& command, int argc, char** argv,
                                      const SceneDesc& scene, int samples);

}  // namespace crossray::cli
