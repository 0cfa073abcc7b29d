// Decoding texture files: formats, channel expansion, the sRGB curve, row order, embedded
// bytes, and the refusals that happen before any pixel is decoded.
//
// Integer files decode as value / max in double, rounded once to float, so those values are
// compared with EXPECT_FLOAT_EQ (4 float ulps). Float files are compared exactly.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "input/image_format.hpp"
#include "math/errors.hpp"
#include "test_data.hpp"
#include "texture/texture_image.hpp"
#include "texture_test_support.hpp"

namespace crossray {
namespace {

namespace fs = std::filesystem;
using test::freshTextureDir;
using test::readBytes;
using test::writeBytes;
using test::writeTestImage;

TextureSource fileSource(const fs::path& path) {
  TextureSource s;
  s.path = path.string();
  s.label = path.filename().string();
  return s;
}

// The message of the InputError `f` throws ("" if it throws nothing).
template <typename F>
std::string inputError(F f) {
  try {
    f();
  } catch (const InputError& e) { return e.what(); }
  return "";
}

// The InputError message of decoding `path` as sRGB.
std::string decodeError(const fs::path& path, const TextureLimits& limits = {}) {
  return inputError([&] { decodeTexture(fileSource(path), TextureEncoding::SRGB, limits); });
}

bool contains(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

float texel(const DecodedTexture& d, int x, int y, int c) {
  return d.rgba[static_cast<std::size_t>((y * d.width + x) * 4 + c)];
}

TEST(SrgbCurve, Iec61966Values) {
  EXPECT_EQ(srgbToLinear(0.0), 0.0);
  EXPECT_DOUBLE_EQ(srgbToLinear(1.0), 1.0);
  // 10/255 = 0.0392 lies on the linear segment (<= 0.04045): c / 12.92.
  EXPECT_DOUBLE_EQ(srgbToLinear(10.0 / 255.0), 10.0 / 255.0 / 12.92);
  // 128/255 on the power segment: ((c + 0.055) / 1.055)^2.4 = 0.21586050011...
  EXPECT_NEAR(srgbToLinear(128.0 / 255.0), 0.2158605001139, 1e-13);
}

TEST(DecodeTexture, Png8BitSrgbAndLinear) {
  const fs::path dir = freshTextureDir("png8");
  const std::uint8_t pixels[] = {128, 10, 255, 0, 64, 200};  // 2 x 1 RGB
  writeTestImage(dir / "a.png", 2, 1, 3, OIIO::TypeUInt8, pixels);
  const DecodedTexture srgb = decodeTexture(fileSource(dir / "a.png"), TextureEncoding::SRGB);
  ASSERT_EQ(srgb.width, 2);
  ASSERT_EQ(srgb.height, 1);
  EXPECT_EQ(srgb.channels, 3);
  EXPECT_FLOAT_EQ(texel(srgb, 0, 0, 0), 0.2158605f);  // IEC 61966-2-1 of 128/255
  EXPECT_FLOAT_EQ(texel(srgb, 0, 0, 1), static_cast<float>(10.0 / 255.0 / 12.92));
  EXPECT_FLOAT_EQ(texel(srgb, 0, 0, 2), 1.0f);
  EXPECT_EQ(texel(srgb, 0, 0, 3), 1.0f);
  EXPECT_EQ(texel(srgb, 1, 0, 0), 0.0f);
  const DecodedTexture linear = decodeTexture(fileSource(dir / "a.png"), TextureEncoding::Linear);
  EXPECT_FLOAT_EQ(texel(linear, 0, 0, 0), 128.0f / 255.0f);
  EXPECT_FLOAT_EQ(texel(linear, 1, 0, 2), 200.0f / 255.0f);
  EXPECT_EQ(linear.nanTexels + linear.infTexels, 0u);
  EXPECT_EQ(linear.firstNonFiniteX, -1);
}

TEST(DecodeTexture, RowZeroIsTheFilesFirstRow) {
  const fs::path dir = freshTextureDir("rows");
  const std::uint8_t pixels[] = {255, 0, 0, 0, 255, 0};  // 1 x 2: red on top, green below
  writeTestImage(dir / "rows.png", 1, 2, 3, OIIO::TypeUInt8, pixels);
  const DecodedTexture d = decodeTexture(fileSource(dir / "rows.png"), TextureEncoding::Linear);
  EXPECT_EQ(texel(d, 0, 0, 0), 1.0f);
  EXPECT_EQ(texel(d, 0, 0, 1), 0.0f);
  EXPECT_EQ(texel(d, 0, 1, 1), 1.0f);
}

TEST(DecodeTexture, Png16Bit) {
  const fs::path dir = freshTextureDir("png16");
  const std::uint16_t pixels[] = {32768, 65535, 0};
  writeTestImage(dir / "a.png", 1, 1, 3, OIIO::TypeUInt16, pixels);
  const DecodedTexture linear = decodeTexture(fileSource(dir / "a.png"), TextureEncoding::Linear);
  EXPECT_FLOAT_EQ(texel(linear, 0, 0, 0), static_cast<float>(32768.0 / 65535.0));
  EXPECT_EQ(texel(linear, 0, 0, 1), 1.0f);
  const DecodedTexture srgb = decodeTexture(fileSource(dir / "a.png"), TextureEncoding::SRGB);
  const double c = 32768.0 / 65535.0;
  EXPECT_FLOAT_EQ(texel(srgb, 0, 0, 0), static_cast<float>(std::pow((c + 0.055) / 1.055, 2.4)));
  EXPECT_EQ(texel(srgb, 0, 0, 2), 0.0f);
}

TEST(DecodeTexture, ChannelCountsExpandToRgba) {
  const fs::path dir = freshTextureDir("channels");
  const std::uint8_t grey[] = {200};
  const std::uint8_t greyAlpha[] = {200, 51};
  const std::uint8_t rgb[] = {10, 20, 30};
  const std::uint8_t rgba[] = {10, 20, 30, 128};
  writeTestImage(dir / "1.png", 1, 1, 1, OIIO::TypeUInt8, grey);
  writeTestImage(dir / "2.png", 1, 1, 2, OIIO::TypeUInt8, greyAlpha);
  writeTestImage(dir / "3.png", 1, 1, 3, OIIO::TypeUInt8, rgb);
  writeTestImage(dir / "4.png", 1, 1, 4, OIIO::TypeUInt8, rgba);
  const float v = 200.0f / 255.0f;
  const DecodedTexture d1 = decodeTexture(fileSource(dir / "1.png"), TextureEncoding::Linear);
  EXPECT_EQ(d1.channels, 1);
  EXPECT_FLOAT_EQ(texel(d1, 0, 0, 0), v);
  EXPECT_FLOAT_EQ(texel(d1, 0, 0, 1), v);
  EXPECT_FLOAT_EQ(texel(d1, 0, 0, 2), v);
  EXPECT_EQ(texel(d1, 0, 0, 3), 1.0f);
  const DecodedTexture d2 = decodeTexture(fileSource(dir / "2.png"), TextureEncoding::Linear);
  EXPECT_EQ(d2.channels, 2);
  EXPECT_FLOAT_EQ(texel(d2, 0, 0, 2), v);
  EXPECT_FLOAT_EQ(texel(d2, 0, 0, 3), 0.2f);  // 51 / 255
  const DecodedTexture d3 = decodeTexture(fileSource(dir / "3.png"), TextureEncoding::Linear);
  EXPECT_FLOAT_EQ(texel(d3, 0, 0, 2), 30.0f / 255.0f);
  EXPECT_EQ(texel(d3, 0, 0, 3), 1.0f);
  // sRGB converts colour, never alpha (here 128 / 255, not 0.2158605).
  const DecodedTexture d4 = decodeTexture(fileSource(dir / "4.png"), TextureEncoding::SRGB);
  EXPECT_EQ(d4.channels, 4);
  EXPECT_FLOAT_EQ(texel(d4, 0, 0, 0), static_cast<float>(10.0 / 255.0 / 12.92));
  EXPECT_FLOAT_EQ(texel(d4, 0, 0, 3), 128.0f / 255.0f);
  const DecodedTexture d2s = decodeTexture(fileSource(dir / "2.png"), TextureEncoding::SRGB);
  EXPECT_FLOAT_EQ(texel(d2s, 0, 0, 0), static_cast<float>(srgbToLinear(200.0 / 255.0)));
  EXPECT_FLOAT_EQ(texel(d2s, 0, 0, 3), 0.2f);
}

TEST(DecodeTexture, FloatExrIsLinearAndUnchanged) {
  const fs::path dir = freshTextureDir("exr");
  const float rgb[] = {3.5f, -2.0f, 0.1f, 1e-8f, 65504.0f, 0.0f};
  writeTestImage(dir / "a.exr", 2, 1, 3, OIIO::TypeFloat, rgb);
  const float rgba[] = {0.25f, 0.5f, 0.75f, 0.3f};
  writeTestImage(dir / "b.exr", 1, 1, 4, OIIO::TypeFloat, rgba);
  for (const TextureEncoding e : {TextureEncoding::Linear, TextureEncoding::SRGB}) {
    const DecodedTexture a = decodeTexture(fileSource(dir / "a.exr"), e);
    EXPECT_EQ(texel(a, 0, 0, 0), 3.5f);
    EXPECT_EQ(texel(a, 0, 0, 1), -2.0f);
    EXPECT_EQ(texel(a, 0, 0, 2), 0.1f);
    EXPECT_EQ(texel(a, 1, 0, 0), 1e-8f);
    EXPECT_EQ(texel(a, 1, 0, 1), 65504.0f);
    EXPECT_EQ(texel(a, 1, 0, 3), 1.0f);
    const DecodedTexture b = decodeTexture(fileSource(dir / "b.exr"), e);
    EXPECT_EQ(texel(b, 0, 0, 2), 0.75f);
    EXPECT_EQ(texel(b, 0, 0, 3), 0.3f);
  }
}

TEST(DecodeTexture, TiffTgaBmp) {
  const fs::path dir = freshTextureDir("others");
  const std::uint8_t rgb[] = {10, 20, 30, 200, 100, 50, 0, 255, 128, 7, 8, 9};  // 2 x 2
  const std::uint8_t rgba[] = {10, 20, 30, 40, 200, 100, 50, 60, 0, 255, 128, 255, 7, 8, 9, 0};
  writeTestImage(dir / "a.tif", 2, 2, 3, OIIO::TypeUInt8, rgb);
  writeTestImage(dir / "a.bmp", 2, 2, 3, OIIO::TypeUInt8, rgb);
  writeTestImage(dir / "a.tga", 2, 2, 4, OIIO::TypeUInt8, rgba);
  writeTestImage(dir / "rle.tga", 2, 2, 3, OIIO::TypeUInt8, rgb, {{"compression", "rle"}});
  for (const char* name : {"a.tif", "a.bmp", "rle.tga"}) {
    const DecodedTexture d = decodeTexture(fileSource(dir / name), TextureEncoding::Linear);
    ASSERT_EQ(d.width, 2) << name;
    ASSERT_EQ(d.height, 2) << name;
    for (int k = 0; k < 12; ++k) {
      EXPECT_FLOAT_EQ(texel(d, k / 3 % 2, k / 6, k % 3), rgb[k] / 255.0f) << name << " " << k;
    }
  }
  const DecodedTexture tga = decodeTexture(fileSource(dir / "a.tga"), TextureEncoding::Linear);
  for (int k = 0; k < 16; ++k) {
    EXPECT_FLOAT_EQ(tga.rgba[static_cast<std::size_t>(k)], rgba[k] / 255.0f) << k;
  }

  const std::uint16_t wide[] = {1000, 40000, 65535};
  writeTestImage(dir / "16.tif", 1, 1, 3, OIIO::TypeUInt16, wide);
  const DecodedTexture d16 = decodeTexture(fileSource(dir / "16.tif"), TextureEncoding::Linear);
  EXPECT_FLOAT_EQ(texel(d16, 0, 0, 1), static_cast<float>(40000.0 / 65535.0));
  const float floats[] = {2.5f, 0.5f, 0.04f};
  writeTestImage(dir / "float.tif", 1, 1, 3, OIIO::TypeFloat, floats);
  const DecodedTexture df = decodeTexture(fileSource(dir / "float.tif"), TextureEncoding::SRGB);
  EXPECT_EQ(texel(df, 0, 0, 0), 2.5f);  // float: no sRGB curve
  EXPECT_EQ(texel(df, 0, 0, 2), 0.04f);
}

TEST(DecodeTexture, JpegAndHdr) {
  const fs::path dir = freshTextureDir("jpeg_hdr");
  std::vector<std::uint8_t> grey(16 * 16 * 3, 128);
  // EXIF and a description: metadata the checker removes before OIIO decodes.
  writeTestImage(
      dir / "a.jpg", 16, 16, 3, OIIO::TypeUInt8, grey.data(),
      {{"compression", "jpeg:100"}, {"ImageDescription", "crossray test"}, {"Make", "crossray"}});
  const DecodedTexture j = decodeTexture(fileSource(dir / "a.jpg"), TextureEncoding::Linear);
  ASSERT_EQ(j.width, 16);
  // Quality 100 on a flat image: within 2 levels of 128 (JPEG's colour transform rounding).
  EXPECT_NEAR(texel(j, 5, 7, 0), 128.0 / 255.0, 2.0 / 255.0);
  EXPECT_NEAR(texel(j, 5, 7, 2), 128.0 / 255.0, 2.0 / 255.0);

  const std::vector<std::uint8_t> jpegBytes = readBytes(dir / "a.jpg");
  const CheckedImageBytes checked = checkImageBytes(jpegBytes, "a.jpg", {});
  EXPECT_EQ(checked.format, ImageFileFormat::Jpeg);
  EXPECT_EQ(checked.width, 16u);
  EXPECT_EQ(checked.channels, 3u);
  ASSERT_FALSE(checked.rewritten.empty());
  const std::string original(jpegBytes.begin(), jpegBytes.end());
  const std::string rewritten(checked.rewritten.begin(), checked.rewritten.end());
  EXPECT_TRUE(contains(original, "crossray"));
  EXPECT_FALSE(contains(rewritten, "crossray"));  // the EXIF segment is gone
  EXPECT_FALSE(contains(rewritten, std::string("Exif\0\0", 6)));

  // RGBE keeps 8 mantissa bits per channel with a shared exponent: 1.5, 0.75 and 3.0 are
  // exact (192, 96 and 48 times 2^-6 .. 2^-7); allow one mantissa step (1/128 of 3.0).
  const float hdr[] = {1.5f, 0.75f, 3.0f};
  writeTestImage(dir / "a.hdr", 1, 1, 3, OIIO::TypeFloat, hdr);
  const DecodedTexture h = decodeTexture(fileSource(dir / "a.hdr"), TextureEncoding::SRGB);
  EXPECT_NEAR(texel(h, 0, 0, 0), 1.5, 3.0 / 128);
  EXPECT_NEAR(texel(h, 0, 0, 1), 0.75, 3.0 / 128);
  EXPECT_NEAR(texel(h, 0, 0, 2), 3.0, 3.0 / 128);
}

TEST(DecodeTexture, EmbeddedBytes) {
  const fs::path dir = freshTextureDir("embedded");
  const std::uint8_t pixels[] = {128, 10, 255};
  writeTestImage(dir / "a.png", 1, 1, 3, OIIO::TypeUInt8, pixels,
                 {{"ImageDescription", "metadata"}});
  TextureSource embedded;
  embedded.bytes = std::make_shared<const std::vector<std::uint8_t>>(readBytes(dir / "a.png"));
  embedded.mimeType = "image/png";
  embedded.label = "model.glb: image 0 (albedo)";
  const DecodedTexture d = decodeTexture(embedded, TextureEncoding::SRGB);
  EXPECT_FLOAT_EQ(texel(d, 0, 0, 0), 0.2158605f);
  EXPECT_FLOAT_EQ(texel(d, 0, 0, 2), 1.0f);

  TextureSource garbage = embedded;
  garbage.bytes =
      std::make_shared<const std::vector<std::uint8_t>>(std::vector<std::uint8_t>{1, 2, 3, 4, 5});
  const std::string message = inputError([&] { decodeTexture(garbage, TextureEncoding::SRGB); });
  EXPECT_EQ(message.rfind("model.glb: image 0 (albedo): ", 0), 0u) << message;
  EXPECT_TRUE(contains(message, "first bytes 01 02 03 04 05")) << message;
}

// A PNG signature, an IHDR claiming width x height RGB, and IEND (CRCs are not checked
// before the size is).
std::vector<std::uint8_t> pngHeaderOnly(std::uint32_t width, std::uint32_t height) {
  std::vector<std::uint8_t> b = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n',
                                 0,    0,   0,   13,  'I',  'H',  'D',  'R'};
  for (const std::uint32_t v : {width, height}) {
    for (int shift = 24; shift >= 0; shift -= 8) b.push_back(static_cast<std::uint8_t>(v >> shift));
  }
  const std::uint8_t rest[] = {
      8, 2, 0, 0, 0,   0,   0,   0,   0,  // IHDR: depth, type, methods, CRC
      0, 0, 0, 0, 'I', 'E', 'N', 'D', 0, 0, 0, 0};
  b.insert(b.end(), std::begin(rest), std::end(rest));
  return b;
}

TEST(DecodeTexture, HugeDeclaredSizesAreRefusedBeforeDecoding) {
  const fs::path dir = freshTextureDir("bombs");
  writeBytes(dir / "bomb.png", pngHeaderOnly(100000, 100000));
  const std::string png = decodeError(dir / "bomb.png");
  // The message comes from the header check, before OIIO or any allocation.
  EXPECT_EQ(png, "bomb.png: PNG header declares 100000 x 100000, over the limit of 16384 per side");

  // BMP: 14-byte file header + 40-byte info header, 24 bits, no pixel data.
  std::vector<std::uint8_t> bmp(55, 0);
  bmp[0] = 'B';
  bmp[1] = 'M';
  bmp[10] = 54;  // pixel data offset: the one byte after the headers
  bmp[14] = 40;
  for (int k = 0; k < 4; ++k) {
    bmp[static_cast<std::size_t>(18 + k)] = static_cast<std::uint8_t>(100000u >> (8 * k));
    bmp[static_cast<std::size_t>(22 + k)] = static_cast<std::uint8_t>(100000u >> (8 * k));
  }
  bmp[26] = 1;
  bmp[28] = 24;
  writeBytes(dir / "bomb.bmp", bmp);
  const std::string b = decodeError(dir / "bomb.bmp");
  EXPECT_EQ(b, "bomb.bmp: BMP pixel data of 100000 x 100000 runs past the end of the file");
}

TEST(DecodeTexture, UnsupportedFormatsAreNamed) {
  const fs::path dir = freshTextureDir("unsupported");
  writeBytes(dir / "a.png", {'G', 'I', 'F', '8', '9', 'a', 1, 0, 1, 0, 0, 0, 0});
  const std::string gif = decodeError(dir / "a.png");
  EXPECT_EQ(gif.rfind("a.png: GIF is not a supported image format (accepted: PNG, JPEG, OpenEXR, "
                      "Radiance HDR, TIFF, BMP, TGA)",
                      0),
            0u)
      << gif;
  writeBytes(dir / "notes.jpg", {'h', 'e', 'l', 'l', 'o', '\n'});
  const std::string text = decodeError(dir / "notes.jpg");
  EXPECT_TRUE(contains(text, "notes.jpg: is a text file, not an image")) << text;
  writeBytes(dir / "empty.png", {});
  EXPECT_EQ(decodeError(dir / "empty.png"), "empty.png: is empty");
  const std::string missing = decodeError(dir / "none.png");
  EXPECT_EQ(missing.rfind("none.png not found", 0), 0u) << missing;
  const std::string folder = decodeError(dir);
  EXPECT_TRUE(contains(folder, "is a folder")) << folder;
}

TEST(DecodeTexture, LimitsAreRespected) {
  const fs::path dir = freshTextureDir("limits");
  std::vector<std::uint8_t> flat(64 * 64 * 3, 90);
  writeTestImage(dir / "a.png", 64, 64, 3, OIIO::TypeUInt8, flat.data());
  ASSERT_LT(fs::file_size(dir / "a.png"), 4096u);  // a flat image compresses well
  TextureLimits small;
  small.maxBytes = 4096;
  // 64 x 64 RGBA float = 65536 bytes.
  EXPECT_EQ(decodeError(dir / "a.png", small),
            "a.png: PNG header of 64 x 64 x 4 needs 65536 bytes, over the limit of 4096");
  TextureLimits tiny;
  tiny.maxBytes = 50;
  EXPECT_TRUE(contains(decodeError(dir / "a.png", tiny), "bytes, more than the limit of 50"));
  TextureLimits narrow;
  narrow.maxDimension = 32;
  EXPECT_TRUE(contains(decodeError(dir / "a.png", narrow), "over the limit of 32 per side"));
  EXPECT_EQ(decodeTexture(fileSource(dir / "a.png"), TextureEncoding::SRGB).width, 64);
}

TEST(CheckImageBytes, JpegIccProfilesAreRemoved) {
  // corrupt-icc-4551.jpg's profile has a tag offset near 2^32 that OIIO 2.4.7's ICC decoder
  // follows out of bounds (a SIGSEGV in ImageInput::open).
  const std::string corrupt = "corrupt-images/oiio/testsuite/jpeg-corrupt/src/corrupt-icc-4551.jpg";
  CROSSRAY_NEED_TEST_DATA(corrupt);
  const fs::path file = test_data::path(corrupt);
  const std::vector<std::uint8_t> bytes = readBytes(file);
  EXPECT_NE(iccProfileProblem({}), "");
  const CheckedImageBytes checked = checkImageBytes(bytes, "corrupt-icc-4551.jpg", {});
  EXPECT_EQ(checked.width, 1500u);
  EXPECT_EQ(checked.height, 1000u);
  const std::string original(bytes.begin(), bytes.end());
  const std::string rewritten(checked.rewritten.begin(), checked.rewritten.end());
  EXPECT_TRUE(contains(original, "ICC_PROFILE"));
  EXPECT_FALSE(contains(rewritten, "ICC_PROFILE"));
}

TEST(CheckImageBytes, PngKeepsOnlyTheChunksThatMakeTexels) {
  const fs::path dir = freshTextureDir("png_chunks");
  const std::uint8_t pixels[] = {1, 2, 3, 4};
  writeTestImage(dir / "a.png", 1, 1, 4, OIIO::TypeUInt8, pixels,
                 {{"ImageDescription", "crossray text"}});
  const std::vector<std::uint8_t> bytes = readBytes(dir / "a.png");
  const CheckedImageBytes checked = checkImageBytes(bytes, "a.png", {});
  EXPECT_EQ(checked.channels, 4u);
  const std::string original(bytes.begin(), bytes.end());
  const std::string rewritten(checked.rewritten.begin(), checked.rewritten.end());
  EXPECT_TRUE(contains(original, "crossray text"));
  EXPECT_FALSE(contains(rewritten, "crossray text"));
  EXPECT_TRUE(contains(rewritten, "IHDR"));
  EXPECT_TRUE(contains(rewritten, "IDAT"));
  EXPECT_TRUE(contains(rewritten, "IEND"));
}

}  // namespace
}  // namespace crossray
