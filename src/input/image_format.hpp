#pragma once
// The one list of image formats crossray reads (textures, `diff`, report entries), decided
// from the bytes (never the name), and the checks made on those bytes before OpenImageIO
// sees them (docs/textures.md, "Decoding"). image_format.cpp: identification, PNG, JPEG,
// OpenEXR, HDR and ICC profiles; image_format_tiff.cpp: TIFF and its ICC / IPTC blocks;
// image_format_bmp_tga.cpp: BMP and TGA.
//
// OIIO 2.4.7 (Debian 12) crashes, aborts or corrupts its heap on crafted files from its own
// test suite, in code that runs inside ImageInput::open or read_image, before a caller can
// look at anything. So each accepted format's header is parsed here first and every field
// those readers trust is bounded by the bytes actually present:
//   PNG      IHDR size and type; unknown critical chunks are refused; with
//            ImageMetadata::Strip every ancillary chunk is removed (iCCP crashes OIIO's ICC
//            decoder, issue 4552)
//   JPEG     the frame header's size (a progressive JPEG decodes in open()); with Strip,
//            APPn segments other than JFIF (APP0) and Adobe (APP14) and comments are removed;
//            with Keep, the ICC profile in APP2 (issues 4551/4552) and the IPTC block in APP13
//            (read past its segment) are validated instead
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
// Other formats OIIO reads (GIF, PSD, DDS, SGI, ...) are refused by name.
#include <cstdint>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace crossray {

enum class ImageFileFormat { Png, Jpeg, OpenExr, Hdr, Tiff, Bmp, Targa };

// Every format crossray reads, for messages and docs.
inline constexpr std::string_view kReadableImageFormats =
    "PNG, JPEG, OpenEXR, Radiance HDR, TIFF, BMP, TGA";

// "PNG", "JPEG", "OpenEXR", "Radiance HDR", "TIFF", "BMP", "TGA".
std::string_view imageFormatName(ImageFileFormat format);
// OIIO's plugin name: "png", "jpeg", "openexr", "hdr", "tiff", "bmp", "targa".
std::string_view oiioPluginName(ImageFileFormat format);

struct ImageLimits {
  // Bounds the file's size, the decoded RGBA float values (width * height * 16 bytes), the
  // buffer OIIO decodes into at the file's own sample type and channel count, and one tile.
  std::uint64_t maxBytes = std::uint64_t{1} << 30;
  int maxDimension = 16384;  // per side
};

// What happens to metadata OIIO would parse (ICC profiles, EXIF, IPTC, text chunks).
enum class ImageMetadata {
  // Removed from the bytes to decode: textures take their encoding from the scene, never
  // from a file's ICC profile, gamma or EXIF tags, so removing it changes no texel.
  Strip,
  // Kept (the caller reports the file's attributes), and validated where OIIO 2.4.7 trusts it.
  Keep,
};

// The bytes to give OIIO and what the header declares (0 where the format's header is left
// to OIIO).
struct CheckedImageBytes {
  ImageFileFormat format = ImageFileFormat::Png;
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
                                  const ImageLimits& limits,
                                  ImageMetadata metadata = ImageMetadata::Strip);

// Throws InputError ("<label>: <what> declares ...") unless width and height are in
// [1, limits.maxDimension], channels in [1, 1024], and width * height * channels *
// bytesPerValue is at most limits.maxBytes.
void checkDeclaredSize(const std::string& label, const char* what, std::uint64_t width,
                       std::uint64_t height, std::uint64_t channels, std::uint64_t bytesPerValue,
                       const ImageLimits& limits);

// Empty when an ICC profile (ICC.1:2010 section 7, as JPEG and TIFF embed it) is safe for
// OIIO 2.4.7's decoder to parse, otherwise the reason.
std::string iccProfileProblem(std::span<const std::uint8_t> profile);

}  // namespace crossray
