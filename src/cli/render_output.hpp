#pragma once
// What the trace and raster commands share: the --aov list and the metadata every crossray
// image records.
#include <optional>
#include <string>
#include <vector>

#include "cli/args.hpp"
#include "frame/frame.hpp"
#include "image/image.hpp"
#include "image/image_io.hpp"
#include "scene/scene.hpp"

namespace crossray::cli {

// What --aov asks for: the AOV layers, and whether the Cryptomatte layers too.
struct AovRequest {
  std::vector<Aov> layers;
  bool cryptomatte = false;
};

// --aov takes a comma-separated list of depth, normal, albedo, id, cryptomatte and all (the
// four layers, not cryptomatte: all,cryptomatte adds it), or none. Errors are UsageError
// prefixed with `command`.
AovRequest parseAovs(const std::string& command, const std::string& text);

// Throws UsageError prefixed with `command` for Cryptomatte layers written with dwaa, which
// would round their ids (OpenEXR compresses R, G and B channels lossily).
void checkCryptomatteCompression(const std::string& command, const AovRequest& aovs,
                                 const std::optional<ExrCompression>& compression);

// The name of each object of the scene by id (names[i] for id i + 1): the scene file's name, or
// for an object without one its label in export notes (export/export_common.hpp: "object 3
// (torus)", with its id: no two unnamed objects share one).
std::vector<std::string> objectNames(const SceneDesc& scene);

// What makes the ids of `image` (rendered from `frame`) usable without the scene file: with
// the id layer in aovs.layers (`image` need not hold it: a display image drops it), the
// metadata idManifest (crossray:idManifest, image/cryptomatte.hpp's
// idManifest of every object), in PNG files too as every crossray:* field; with
// aovs.cryptomatte, the CryptoObject layers added to `image` and their header
// (cryptomatte/<key>/*) in write.exrAttributes, EXR files only.
void addObjectIds(Image& image, WriteOptions& write, const AovRequest& aovs, const SceneDesc& scene,
                  const Frame& frame);

// The -o files of one render (trace and raster write each from the same frame), every one
// checked as validateOutputPath does before anything is rendered. Throws UsageError without
// any, or when two name the same file (the same path once normalised, or the same device and
// inode).
std::vector<std::string> outputPaths(const std::string& command,
                                     const std::vector<std::string>& given);

// "a.exr, a.png": the outputs in a summary line.
std::string joinedPaths(const std::vector<std::string>& paths);

// "crossray <command> <arguments...>".
std::string commandLine(const std::string& command, int argc, char** argv);

// Throws InputError when one of `outputs` is one of the files the render of `scene` reads (by
// device and inode): a render never overwrites its own input.
void refuseOverwritingInputs(const std::vector<std::string>& outputs, const SceneDesc& scene);

// Every file the render of `scene` reads (sceneInputFiles), one line each,
// "<SHA-256 of the file>  <its path relative to the scene file's folder>", in sorted order.
// Throws InputError naming a file that cannot be read.
std::string inputListing(const SceneDesc& scene);

// The --compression option of every command that writes EXRs, and its value: none|zip|piz|dwaa
// (unset: the writer's default for the precision). Errors are UsageError prefixed with
// `command`.
OptionSpec compressionOption();
std::optional<ExrCompression> parseCompression(const std::string& command,
                                               const std::optional<std::string>& text);

// The --exposure option of every command that writes display images, and its value in stops
// (EV; unset: 0): a finite number in [-64, 64]. Errors are UsageError prefixed with `command`.
OptionSpec exposureOption();
float parseExposure(const std::string& command, const std::optional<std::string>& text);

// --z-miss inf|VALUE: the Z of a pixel where nothing was hit, +infinity unless given a finite
// number (a float). Errors are UsageError prefixed with `command`.
float parseDepthMiss(const std::string& command, const std::optional<std::string>& text);

// OpenEXR's standard worldToCamera and worldToNDC of the scene's camera over the full frame,
// in OpenEXR's (RenderMan's) conventions (ImfStandardAttributes.h): camera space left-handed,
// +x right, +y up, +z the viewing direction (crossray's camera space with z negated); NDC
// (0, 0) the display window's top-left corner and (1, 1) its bottom-right, found by
// multiplying the point as a row vector, p' = p M, and dividing by w (Imath's multVecMatrix);
// NDC z is the GL depth range's [0, 1] from near to far.
std::vector<MatrixAttribute> cameraMatrices(const SceneDesc& scene);

// Warnings for renders that are almost certainly mistakes, one line naming the scene file; not
// errors. unlitSceneWarning: nothing lights the scene (no light with a colour above 0, no object
// with an emissive material, no environment of intensity above 0), so only the ambient term and
// the background can show; or the loader added lights to a file without any
// (SceneDesc::defaultLighting), saying which. blackImageWarning: R, G and B are 0 in every pixel of
// the frame.
std::optional<std::string> unlitSceneWarning(const SceneDesc& scene);
std::optional<std::string> blackImageWarning(const SceneDesc& scene, const Frame& frame);

// version, gitCommit, commandLine, sceneFile, sceneSha256 (the scene file alone), inputs
// (inputListing), inputsSha256 (the SHA-256 of that listing: one digest over every input),
// resolution, samples (the pipeline's samples per pixel: the tracer's film spp, the raster
// path's MSAA request), seed (an int when it fits in 31 bits, else its decimal text),
// projection (perspective or orthographic) with horizontalFov and verticalFov (degrees,
// perspective) or orthoWidth and orthoHeight (the view rectangle in world units,
// orthographic), zMiss (the Z of a miss, `depthMiss`), libm (math/libm_variant.hpp),
// pipeline = command.
std::vector<Attribute> commonMetadata(const std::string& command, int argc, char** argv,
                                      const SceneDesc& scene, int samples, float depthMiss);

}  // namespace crossray::cli
