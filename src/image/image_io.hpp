#pragma once
// Writing what the pipelines render and reading images back. The output format follows the
// file name's extension:
//   .exr               every channel of the image, scene-linear, lossless; the image's frame
//                      (Image::setFrame) becomes the data window inside the display window;
//                      written through OpenEXR (exr_file.hpp)
//   .png .jpg .jpeg    the beauty through an OCIO display/view, 8 bits (display.hpp), written
//                      by libpng (PNG) or OpenImageIO (JPEG) in run-time modules
//                      (display_module.hpp)
// Writes are atomic: the file is written beside the target under a temporary name and
// renamed over it only once complete, so a failed write leaves an existing file untouched.
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "image/exr_file.hpp"
#include "image/image.hpp"

namespace crossray {

enum class ExrPrecision {
  Float,  // 32-bit float everywhere, "zip" compression (zlib over 16 scanlines, lossless)
  // 16-bit half for beauty, normal and albedo, "piz" compression (lossless wavelet + Huffman,
  // the better ratio on the noisy halves renders produce). Z, id and the Cryptomatte layers
  // stay 32-bit float: half has an 11-bit significand, which holds integers exactly only up to
  // 2048 (ids must be exact, and a Cryptomatte id is all 32 bits of its float) and would
  // quantize depth to 1/16 unit at t = 100.
  Half,
};

struct WriteOptions {
  ExrPrecision precision = ExrPrecision::Float;
  // Written as header attributes named "crossray:<name>" (names: letters, digits, '_';
  // colorSpace, display, view and exposure are the writer's own).
  // The CLI records: version, gitCommit, commandLine, sceneFile, sceneSha256, resolution,
  // samples, seed, the camera's projection and field of view, zMiss, pipeline, renderTime
  // (seconds, float) and more (cli/render_output.hpp, docs/ray-tracer.md).
  std::vector<Attribute> metadata;
  // Written under their own names: EXR files as M44f attributes (exr_file.hpp), display files
  // as text, the 16 numbers row by row separated by ", " (the CLI: OpenEXR's standard
  // worldToCamera and worldToNDC).
  std::vector<MatrixAttribute> matrices;
  // EXR only, written under their own names: the attributes of channels only an EXR holds
  // (the CLI: Cryptomatte's cryptomatte/<key>/*, image/cryptomatte.hpp).
  std::vector<Attribute> exrAttributes;
  // EXR only: the compression; unset = the precision's (zip for float, piz for half).
  std::optional<ExrCompression> compression;
  // Display images only; empty = the OCIO config's default display / view.
  std::string display;
  std::string view;
  // Display images only: the exposure in stops (EV), the colour times 2^exposure before the
  // display transform (toDisplay8), recorded as crossray:exposure. EXR stays scene-linear.
  float exposure = 0.0f;
  // PNG only: keep the alpha channel (colour un-premultiplied). Off by default: a display
  // image shows the render as rendered, background included; the EXR keeps the coverage.
  bool displayAlpha = false;
  // EXR only: the threads OpenEXR compresses line blocks with (0: one per core, 1: the
  // calling thread). The file's bytes are the same for any count.
  int threads = 0;
};

// For the CLI to call before rendering: throws InputError unless the extension is one of
// .exr .png .jpg .jpeg (any case), the path is not a folder, and its folder exists and is
// writable.
void validateOutputPath(const std::string& path);

// Whether PATH names a display image (.png, .jpg, .jpeg, any case): what writeImage writes
// through the display transform rather than as scene-linear OpenEXR.
bool isDisplayImagePath(const std::string& path);

// Writes `image` to `path` (see the top of this file). Besides options.metadata every file
// gets Software = "crossray <version>" and DateTime (local time, "YYYY:MM:DD HH:MM:SS"); EXR
// files also get chromaticities (Rec.709 primaries, D65) and crossray:colorSpace =
// "lin_rec709" (as OIIO 2.4 wrote them, keeping oiio:ColorSpace out of EXR headers), display
// files oiio:ColorSpace = the view's OCIO colour space, crossray:display, crossray:view and
// crossray:exposure (PNG
// files hold every attribute, numbers included, as a text chunk, DateTime as tIME). Throws
// InputError for a bad path, extension, display/view or metadata name, RenderError (with the
// path and OpenEXR's, libpng's or OIIO's message) if writing fails or the module for display
// files cannot be loaded.
void writeImage(const std::string& path, const Image& image, const WriteOptions& options = {});

// Writes `bytes` to `path` the way writeImage writes images: into a temporary file in the
// same folder, flushed, then renamed over the target, so a failure never leaves a
// half-written file. Throws RenderError naming the path.
void writeFileAtomically(const std::string& path, const std::vector<unsigned char>& bytes);

// Largest image readImage accepts: width * height * max(channels, 4) values, 2^28 (1 GiB as
// float: 8192 x 8192 RGBA, or 4096 x 4096 with 16 channels; reading peaks at twice that while
// the pixels are split into channels), at most 1024 channels, each side at most
// kMaxImageDimension; a tiled file's tile must fit the same budget. Checked on the size the
// header declares, before any pixel is decoded, so a "bomb" header costs nothing.
inline constexpr std::uint64_t kMaxReadValues = std::uint64_t{1} << 28;

// Reads subimage 0 / MIP level 0 of a file in any format crossray reads (input/image_format.hpp:
// OpenEXR, PNG, JPEG, Radiance HDR, TIFF, BMP, TGA, chosen by its first bytes, not its name,
// and pre-checked there) as float, through the input layer's one OIIO read
// (input/image_decode.hpp): every channel under the name OIIO reports, in OIIO's order (R G B
// A Z first, then the rest layer by layer), and the header attributes. Integer files read as
// value / max, colour as stored (PNG alpha stays unassociated). Pixels are the data window's,
// placed by the image's frame (origin relative to the display window's corner). Throws
// InputError naming the file and the reason for anything unreadable, deep, or over the budget
// (`maxValues`, kMaxReadValues unless a caller such as the fuzz target asks for less).
Image readImage(const std::string& path, std::uint64_t maxValues = kMaxReadValues);

}  // namespace crossray
