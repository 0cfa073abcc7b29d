#pragma once
// Which image formats a texture may be, decided from the bytes (never the name), and the
// checks made on those bytes before OpenImageIO sees them (docs/textures.md, "Decoding").
// texture_format.cpp: identification, PNG, JPEG, OpenEXR, HDR; texture_format_tiff.cpp: TIFF
// and its ICC / IPTC blocks; texture_format_bmp_tga.cpp: BMP and TGA.
//
// OIIO 2.4.7 (Debian 12) crashes, aborts or corrupts its heap on crafted files from its own
// test suite, in code that runs inside ImageInput::open or read_image, before a caller can
// look at anything. So each accepted format's header is parsed here first and every field
// those readers trust is bounded by the bytes actually present:
//   PNG      IHDR size and type; every ancillary chunk is removed (iCCP crashes OIIO's ICC
//            decoder, issue 4552); unknown critical chunks are refused
//   JPEG     the frame header's size (a progressive JPEG decodes in open()); APPn segments
//            other than JFIF (APP0) and Adobe (APP14) and comments are removed (ICC in
//            APP2, issues 4551/4552; IPTC in APP13 is read past its segment)
//   TIFF     the first IFD: a supported photometric / compression / sample layout, every
//            strip or tile inside the file, the ICC profile and IPTC block well formed
//   BMP      header version, bit depth / compression pairs, the palette and pixel array
//            inside the file, every palette index and every RLE run inside the image
//   TGA      image type, pixel and palette depths, palette and pixel data (RLE packets
//            decoded) inside the file, palette indices in range, the 2.0 footer's
//            extension area and postage stamp inside the file
//   OpenEXR  every part's data window, channel list and tile size, read from the header
//            (OpenEXR allocates for them inside open(): a crafted size costs seconds)
//   HDR      the resolution line
// Removing metadata changes no texel: crossray takes a texture's encoding from the scene
// (TextureEncoding), never from a file's ICC profile, gamma or EXIF tags.
#include <cstdint>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "texture/texture_image.hpp"

namespace crossray {

enum class TextureFileFormat { Png, Jpeg, OpenExr, Hdr, Tiff, Bmp, Targa };

// "PNG", "JPEG", "OpenEXR", "Radiance HDR", "TIFF", "BMP", "TGA".
std::string_view textureFormatName(TextureFileFormat format);
// OIIO's plugin name: "png", "jpeg", "openexr", "hdr", "tiff", "bmp", "targa".
std::string_view oiioPluginName(TextureFileFormat format);

// The bytes to give OIIO and what the header declares (0 where the format's header is left
// to OIIO).
struct CheckedImageBytes {
  TextureFileFormat format = TextureFileFormat::Png;
  std::uint64_t width = 0;
  std::uint64_t height = 0;
  std::uint64_t channels = 0;
  // Set when metadata was removed (PNG, JPEG): the bytes to decode instead of the input.
  std::vector<std::uint8_t> rewritten;
};

// Identifies the format and checks its header, including the declared sizes against
// `limits` (checkDeclaredSize). Throws InputError, message "<label>: ...", for bytes that are
// not one of the accepted formats (naming the format when it is a known other one: GIF,
// WebP, PSD, DDS, ...), or whose header fails a check above.
CheckedImageBytes checkImageBytes(std::span<const std::uint8_t> bytes, const std::string& label,
                                  const TextureLimits& limits);

// Throws InputError ("<label>: <what> declares ...") unless width and height are in
// [1, limits.maxDimension], channels in [1, 1024], and width * height * channels *
// bytesPerValue is at most limits.maxBytes.
void checkDeclaredSize(const std::string& label, const char* what, std::uint64_t width,
                       std::uint64_t height, std::uint64_t channels, std::uint64_t bytesPerValue,
                       const TextureLimits& limits);

// Empty when an ICC profile (as TIFF stores it) is safe for OIIO 2.4.7's decoder to parse,
// otherwise the reason. (image/file_format.hpp has the same rules for JPEG reading.)
std::string iccProfileDefect(std::span<const std::uint8_t> profile);

}  // namespace crossray
