#pragma once
// Which reader gets a file, decided from its first bytes rather than its name, and the
// header checks made before OpenImageIO sees the file. OIIO 2.4.7 (Debian 12) crashes with
// SIGSEGV, abort() or an uncaught exception on crafted BMP, DDS, DPX, Cineon, GIF, ICO,
// PSD, SGI, Targa and TIFF files from its own test suite, so crossray reads only the formats
// it writes or compares (OpenEXR, PNG, JPEG) plus Radiance HDR, and in JPEGs it rejects what
// crashes that version itself: ICC profiles whose tags point outside the profile (OIIO
// issues 4551, 4552) and declared sizes too large to decode (a progressive JPEG decodes the
// whole image inside ImageInput::open, before the caller can look at the size).
#include <cstdint>
#include <span>
#include <string>
#include <string_view>

namespace crossray {

enum class ImageFileFormat { OpenExr, Png, Jpeg, Hdr, Unknown };

// OIIO's plugin name for a format ("openexr", "png", "jpeg", "hdr"); empty for Unknown.
std::string_view oiioFormatName(ImageFileFormat format);

// From the first bytes of a file (at least 16 are needed to tell every format).
ImageFileFormat sniffImageFormat(std::span<const std::uint8_t> head);

// Width, height and channel count as a file header declares them, before any decoding.
struct DeclaredSize {
  std::uint64_t width = 0;
  std::uint64_t height = 0;
  std::uint64_t channels = 0;
};

// Reads the header of a PNG or JPEG file and returns its declared size; for JPEG it also
// validates the embedded ICC profile. Throws InputError (message starts with the path) for
// a header that cannot be parsed or an ICC profile OIIO 2.4.7 would overrun. OpenEXR and
// HDR headers are left to OIIO, whose header readers survive the damaged-file corpora.
DeclaredSize precheckHeader(const std::string& path, ImageFileFormat format);

// Empty if OIIO's ICC decoder can parse the profile without reading outside it, otherwise
// the reason. Exposed for tests.
std::string iccProfileProblem(std::span<const std::uint8_t> profile);

}  // namespace crossray
