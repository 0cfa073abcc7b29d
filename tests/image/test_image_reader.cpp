#include <gtest/gtest.h>

#include <OpenImageIO/imageio.h>

#include <array>
#include <chrono>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <string>
#include <vector>

#include "image/image.hpp"
#include "image/image_io.hpp"
#include "math/errors.hpp"
#include "output_dir.hpp"
#include "test_data.hpp"

namespace crossray {
namespace fs = std::filesystem;
namespace {

using test_data::path;

std::string readError(const std::string& path) {
  try {
    readImage(path);
  } catch (const InputError& e) { return e.what(); }
  return "(read)";
}

struct CorpusResult {
  int files = 0;
  int read = 0;
  int rejected = 0;
  std::map<std::string, std::string> messages;  // file name -> InputError message
};

// Every file either reads or throws InputError whose message starts with its path; any
// other exception fails the test, and a crash would end the test binary.
CorpusResult runCorpus(const fs::path& folder) {
  CorpusResult result;
  for (const auto& entry : fs::recursive_directory_iterator(folder)) {
    if (!entry.is_regular_file()) continue;
    const std::string path = entry.path().string();
    ++result.files;
    try {
      const Image image = readImage(path);
      EXPECT_GT(image.channels().size(), 0u) << path;
      ++result.read;
    } catch (const InputError& e) {
      EXPECT_EQ(std::string(e.what()).rfind(path + ": ", 0), 0u) << e.what();
      result.messages[entry.path().filename().string()] = e.what();
      ++result.rejected;
    } catch (const std::exception& e) {
      ADD_FAILURE() << path << ": not an InputError: " << e.what();
    }
  }
  return result;
}

bool mentions(const std::map<std::string, std::string>& messages, const std::string& file,
              const std::string& text) {
  const auto it = messages.find(file);
  return it != messages.end() && it->second.find(text) != std::string::npos;
}

TEST(ImageReader, OiioCorruptCorpusReadsOrIsRejected) {
  CROSSRAY_NEED_TEST_DATA("corrupt-images/oiio");
  const fs::path folder = path("corrupt-images/oiio");
  const CorpusResult r = runCorpus(folder);
  EXPECT_EQ(r.files, 100);  // every file: the images, two generator scripts, the license
  EXPECT_EQ(r.read + r.rejected, r.files);
  // The formats crossray does not read are refused by name before any reader sees them; the
  // TIFF that crashes OIIO 2.4.7 is refused by the TIFF checks textures use too.
  EXPECT_TRUE(mentions(r.messages, "crash-8a15.psd", "Photoshop PSD is not a supported image"));
  EXPECT_TRUE(mentions(r.messages, "broken01.sgi", "SGI is not a supported image format"));
  EXPECT_TRUE(mentions(r.messages, "crash-cmyk-e12b.tif", "crash-cmyk-e12b.tif: TIFF "));
  // JPEG: what would crash OIIO 2.4.7 inside ImageInput::open.
  EXPECT_TRUE(mentions(r.messages, "corrupt-icc-4551.jpg", "corrupt ICC profile"));
  EXPECT_TRUE(mentions(r.messages, "corrupt-icc-4552.jpg", "corrupt ICC profile"));
  EXPECT_TRUE(mentions(r.messages, "bomb-progressive-65500x65500.jpg",
                       "JPEG header of 65500 x 65500 x 4 needs"));
  EXPECT_TRUE(mentions(r.messages, "corrupt-iptc-8011.jpg", "IPTC block declares 335 bytes"));
  // Size bombs are refused from the declared size.
  EXPECT_TRUE(mentions(r.messages, "bomb.png", "46340 x 46340"));
  // refused from its declared size by the byte checks every read goes through (input)
  EXPECT_TRUE(mentions(r.messages, "bomb-40000.hdr", "40000 x 40000 x 4 needs 25600000000 bytes"));
  EXPECT_TRUE(mentions(r.messages, "bomb.exr", "bomb.exr: "));
  // Mildly corrupt files OIIO can decode still read.
  EXPECT_EQ(r.messages.count("corrupt-exif.jpg"), 0u);
  EXPECT_EQ(r.messages.count("bad.exr"), 0u);
}

TEST(ImageReader, DamagedOpenExrCorpusReadsOrIsRejected) {
  CROSSRAY_NEED_TEST_DATA("corrupt-images/openexr-damaged");
  const fs::path folder = path("corrupt-images/openexr-damaged");
  const CorpusResult r = runCorpus(folder);
  EXPECT_EQ(r.files, 187);
  EXPECT_EQ(r.read + r.rejected, r.files);
  // The files have no .exr extension: they reach the OpenEXR reader by their magic number.
  int deep = 0;
  for (const auto& [file, message] : r.messages) {
    deep += message.find("deep images are not supported") != std::string::npos;
  }
  EXPECT_GT(deep, 0);
}

TEST(ImageReader, ReadsForeignExrFilesWithTheirChannels) {
  CROSSRAY_NEED_TEST_DATA("exr-test-images/TestImages");
  const fs::path file = path("exr-test-images/TestImages/GrayRampsHorizontal.exr");
  const Image image = readImage(file.string());
  EXPECT_EQ(image.width(), 800);
  EXPECT_EQ(image.height(), 800);
  ASSERT_EQ(image.channels().size(), 1u);
  EXPECT_EQ(image.channels()[0].name, "Y");
  EXPECT_FALSE(image.hasBeauty());
  const Image rings = readImage(path("exr-test-images/TestImages/BrightRingsNanInf.exr").string());
  bool sawNan = false;
  bool sawInf = false;
  for (float v : rings.findChannel("R")->values) {
    sawNan = sawNan || std::isnan(v);
    sawInf = sawInf || std::isinf(v);
  }
  EXPECT_TRUE(sawNan && sawInf);  // values as stored, nothing filtered
}

TEST(ImageReader, MissingAndNonImageFilesAreInputErrorsNamingTheFile) {
  const auto dir = test::freshOutputDir("ReaderBadFiles");
  const std::string missing = (dir / "missing.exr").string();
  EXPECT_EQ(readError(missing).rfind(missing + " not found", 0), 0u) << readError(missing);
  const std::string text = (dir / "notes.exr").string();
  std::ofstream(text) << "not an image at all";
  EXPECT_NE(readError(text).find(text + ": is a text file, not an image (accepted: PNG, JPEG, "
                                        "OpenEXR, Radiance HDR, TIFF, BMP, TGA)"),
            std::string::npos)
      << readError(text);
  const std::string empty = (dir / "empty.png").string();
  std::ofstream(empty).flush();
  EXPECT_NE(readError(empty).find(empty + ": "), std::string::npos);
  EXPECT_NE(readError(dir.string()).find("is a folder"), std::string::npos);
  // A truncated EXR: the header survives, the pixels do not.
  const std::string whole = (dir / "whole.exr").string();
  writeImage(whole, Image(64, 64));
  const std::string cut = (dir / "cut.exr").string();
  fs::copy_file(whole, cut);
  fs::resize_file(cut, fs::file_size(whole) / 2);
  EXPECT_EQ(readError(cut).rfind(cut + ": ", 0), 0u) << readError(cut);
}

// A tiled EXR whose chunk table lacks its tiles (a fuzzer's find, 47 KB declaring a large data
// window): refused from the header, before the pixels it declares are allocated.
TEST(ImageReader, IncompleteExrIsRefusedBeforeItsPixelsAreAllocated) {
  const std::string path = std::string(CROSSRAY_SOURCE_DIR) +
                           "/tests/fuzz/regressions/fuzz_image_reader/incomplete_tiles.exr";
  EXPECT_EQ(readError(path), path + ": OpenEXR file is incomplete: some of its tiles are missing");
}

TEST(ImageReader, BudgetIsCheckedOnTheDeclaredSize) {
  const auto dir = test::freshOutputDir("ReaderBudget");
  // A PNG header declaring 65536 x 8192 RGBA (2^31 values) and no pixel data at all: refused
  // from the header alone (the data would be needed for anything else).
  const std::string path = (dir / "huge.png").string();
  const unsigned char png[] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n', 0,   0, 0,    13,
                               'I',  'H', 'D', 'R', 0,    1,    0,    0,    0,   0, 0x20, 0,
                               8,    6,   0,   0,   0,    'C',  'R',  'C',  '!', 0, 0,    0,
                               0,    'I', 'E', 'N', 'D',  'C',  'R',  'C',  '!'};
  std::ofstream(path, std::ios::binary).write(reinterpret_cast<const char*>(png), sizeof png);
  EXPECT_NE(readError(path).find("PNG header of 65536 x 8192 x 4 needs 8589934592 bytes, over "
                                 "the limit of 1073741824"),
            std::string::npos)
      << readError(path);
}

// The formats textures accept read here too, with the same checks (input/image_format.hpp):
// `diff` compares any of them.
TEST(ImageReader, ReadsTiffBmpAndTga) {
  const auto dir = test::freshOutputDir("ReaderFormats");
  const std::uint8_t rgb[] = {10, 20, 30, 200, 100, 50, 0, 255, 128, 7, 8, 9};  // 2 x 2
  for (const char* name : {"a.tif", "a.bmp", "a.tga"}) {
    const std::string file = (dir / name).string();
    const std::unique_ptr<OIIO::ImageOutput> out = OIIO::ImageOutput::create(file);
    ASSERT_TRUE(out) << OIIO::geterror();
    ASSERT_TRUE(out->open(file, OIIO::ImageSpec(2, 2, 3, OIIO::TypeUInt8))) << out->geterror();
    ASSERT_TRUE(out->write_image(OIIO::TypeUInt8, rgb)) << out->geterror();
    ASSERT_TRUE(out->close()) << out->geterror();
    const Image image = readImage(file);
    ASSERT_EQ(image.width(), 2) << name;
    ASSERT_EQ(image.height(), 2) << name;
    const std::vector<std::string> rgbNames = {"R", "G", "B"};
    for (int c = 0; c < 3; ++c) {
      const ImageChannel* channel = image.findChannel(rgbNames[static_cast<std::size_t>(c)]);
      ASSERT_NE(channel, nullptr) << name;
      for (int p = 0; p < 4; ++p) {
        EXPECT_FLOAT_EQ(channel->values[static_cast<std::size_t>(p)], rgb[3 * p + c] / 255.0f)
            << name << " pixel " << p << " channel " << c;
      }
    }
  }
  // A BMP whose pixel array lies past the end of the file: refused by the BMP checks.
  const std::string cut = (dir / "cut.bmp").string();
  fs::copy_file(dir / "a.bmp", cut);
  fs::resize_file(cut, 60);
  EXPECT_EQ(readError(cut).rfind(cut + ": BMP ", 0), 0u) << readError(cut);
}

}  // namespace
}  // namespace crossray
