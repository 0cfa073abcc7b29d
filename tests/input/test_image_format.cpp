#include <gtest/gtest.h>

#include <cstdint>
#include <cstring>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "input/image_format.hpp"
#include "math/errors.hpp"

namespace crossray {
namespace {

std::span<const std::uint8_t> asBytes(std::string_view text) {
  return {reinterpret_cast<const std::uint8_t*>(text.data()), text.size()};
}

std::string checkError(std::string_view bytes, ImageMetadata metadata = ImageMetadata::Strip) {
  try {
    checkImageBytes(asBytes(bytes), "f", {}, metadata);
  } catch (const InputError& e) { return e.what(); }
  return "(accepted)";
}

// A PNG of one 8-bit grey pixel: signature, IHDR, IDAT, IEND (CRCs are libpng's business).
std::string tinyPng(std::string_view extraChunk = {}) {
  std::string png("\x89PNG\r\n\x1a\n", 8);
  png += std::string("\0\0\0\x0dIHDR\0\0\0\x01\0\0\0\x01\x08\0\0\0\0", 21) + "CRC!";
  png += extraChunk;
  png += std::string("\0\0\0\x01IDAT\0", 9) + "CRC!";
  png += std::string("\0\0\0\0IEND", 8) + "CRC!";
  return png;
}

TEST(ImageFormat, TheOneListOfReadableFormats) {
  EXPECT_EQ(kReadableImageFormats, "PNG, JPEG, OpenEXR, Radiance HDR, TIFF, BMP, TGA");
  EXPECT_EQ(imageFormatName(ImageFileFormat::Targa), "TGA");
  EXPECT_EQ(oiioPluginName(ImageFileFormat::Targa), "targa");
  EXPECT_EQ(oiioPluginName(ImageFileFormat::OpenExr), "openexr");
}

TEST(ImageFormat, IdentifiedByMagicNumberAndOthersRefusedByName) {
  const CheckedImageBytes png = checkImageBytes(asBytes(tinyPng()), "f", {});
  EXPECT_EQ(png.format, ImageFileFormat::Png);
  EXPECT_EQ(png.width, 1u);
  EXPECT_EQ(png.channels, 1u);
  EXPECT_EQ(checkError("GIF89a\x01\0\x01\0"),
            "f: GIF is not a supported image format (accepted: PNG, JPEG, OpenEXR, Radiance "
            "HDR, TIFF, BMP, TGA)");
  EXPECT_EQ(checkError(std::string_view("8BPS\0\x01", 6)).rfind("f: Photoshop PSD is not", 0), 0u);
  EXPECT_EQ(checkError("#?RADIANCE\n\n-Y 0 +X 4\n"), "f: Radiance HDR declares a size of 4 x 0");
  EXPECT_EQ(checkError(""), "f: is empty");
}

TEST(ImageFormat, MetadataIsRemovedOrKeptAsAsked) {
  const std::string png = tinyPng(std::string("\0\0\0\x04tEXtabcdCRC!", 16));
  const CheckedImageBytes stripped = checkImageBytes(asBytes(png), "f", {});
  EXPECT_EQ(stripped.rewritten.size(), png.size() - 16);
  const CheckedImageBytes kept = checkImageBytes(asBytes(png), "f", {}, ImageMetadata::Keep);
  EXPECT_TRUE(kept.rewritten.empty());  // the input's bytes are decoded as they are
  EXPECT_EQ(kept.width, 1u);
}

// A baseline JPEG header up to its first scan: SOI, an APP segment, SOF0 of 8 x 8 grey, SOS.
std::string jpegWith(std::string_view app) {
  std::string jpeg("\xff\xd8", 2);
  jpeg += app;
  jpeg += std::string("\xff\xc0\0\x0b\x08\0\x08\0\x08\x01\x01\x11\0", 13);
  jpeg += std::string("\xff\xda\0\x08\x01\x01\0\0\x3f\0", 10);
  jpeg += std::string("\x12\x34\xff\xd9", 4);
  return jpeg;
}

TEST(ImageFormat, KeptJpegMetadataIsValidated) {
  // An IPTC block declaring 0x0100 bytes in a 26-byte Photoshop segment.
  std::string photoshop(
      "Photoshop 3.0\0"
      "8BIM\x04\x04\0\0\0\0\x01\x00",
      26);
  std::string app13("\xff\xed\0\x1c", 4);
  app13 += photoshop;
  EXPECT_EQ(checkError(jpegWith(app13), ImageMetadata::Keep),
            "f: JPEG IPTC block declares 256 bytes but its segment holds 0");
  EXPECT_EQ(checkError(jpegWith(app13)), "(accepted)");  // removed, so harmless
  // ICC chunk 2 of 2 without chunk 1.
  const std::string app2 = std::string("\xff\xe2\0\x10ICC_PROFILE\0\x02\x02", 18);
  EXPECT_EQ(checkError(jpegWith(app2), ImageMetadata::Keep),
            "f: JPEG ICC profile is missing chunks");
  EXPECT_EQ(checkError(jpegWith(app2)), "(accepted)");
}

// A minimal ICC profile: 128-byte header, one tag of the given type and size.
std::vector<std::uint8_t> iccProfile(const char* type, std::uint32_t tagSize,
                                     std::uint32_t tagOffset = 144) {
  std::vector<std::uint8_t> p(144 + 40, 0);
  auto put32 = [&](std::size_t at, std::uint32_t v) {
    for (int i = 0; i < 4; ++i) p[at + i] = static_cast<std::uint8_t>(v >> (24 - 8 * i));
  };
  put32(0, static_cast<std::uint32_t>(p.size()));
  std::memcpy(p.data() + 36, "acsp", 4);
  put32(128, 1);
  std::memcpy(p.data() + 132, "cprt", 4);
  put32(136, tagOffset);
  put32(140, tagSize);
  std::memcpy(p.data() + 144, type, 4);
  return p;
}

TEST(IccProfile, ValidatorCatchesWhatOverrunsOiio) {
  EXPECT_EQ(iccProfileProblem(iccProfile("text", 40)), "");
  EXPECT_EQ(iccProfileProblem(iccProfile("text", 3)), "text tag 'cprt' is too short");
  // corrupt-icc-4552.jpg: a text tag of 3 bytes, which OIIO reads as 3 - 8 bytes.
  EXPECT_NE(iccProfileProblem(iccProfile("text", 3)), "");
  EXPECT_NE(iccProfileProblem(iccProfile("desc", 11)), "");
  EXPECT_NE(iccProfileProblem(iccProfile("text", 41)), "");  // one byte past the end
  // corrupt-icc-4551.jpg: an offset near 2^32, which wraps around in 32-bit arithmetic.
  EXPECT_NE(iccProfileProblem(iccProfile("text", 2060, 4294967100u)), "");
  std::vector<std::uint8_t> badMagic = iccProfile("text", 40);
  badMagic[36] = 'x';
  EXPECT_NE(iccProfileProblem(badMagic), "");
  EXPECT_NE(iccProfileProblem(std::vector<std::uint8_t>(100, 0)), "");
}

}  // namespace
}  // namespace crossray
