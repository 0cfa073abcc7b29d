#include <gtest/gtest.h>

#include <OpenImageIO/imageio.h>

#include <algorithm>
#include <cctype>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include "image/exr_file.hpp"
#include "image/image.hpp"
#include "image/image_io.hpp"
#include "math/errors.hpp"
#include "output_dir.hpp"
#include "version.hpp"

namespace crossray {
namespace {

// A render with every AOV, filled with fixed-seed values that use the whole float
// significand (so a float round trip that lost bits would show).
Image makeRender(int width, int height) {
  Image image(width, height);
  for (Aov aov : {Aov::Depth, Aov::Normal, Aov::Albedo, Aov::ObjectId}) image.addAov(aov);
  std::mt19937_64 rng(20240611);
  std::uniform_real_distribution<float> value(-4.0f, 4.0f);
  for (ImageChannel& c : const_cast<std::vector<ImageChannel>&>(image.channels())) {
    for (float& v : c.values) v = value(rng);
  }
  std::uniform_int_distribution<std::uint32_t> id(0, kMaxObjectId);
  for (int y = 0; y < height; ++y) {
    for (int x = 0; x < width; ++x) {
      image.setDepth(x, y, std::abs(image.depth(x, y)) * 1000.0f);
      image.setObjectId(x, y, id(rng));
    }
  }
  image.setDepth(0, 0, std::numeric_limits<float>::infinity());  // a miss
  // Ids half would round: 2049 is the first integer half cannot hold, 2^24 - 1 the last
  // one float can.
  image.setObjectId(1, 0, 2049);
  image.setObjectId(2, 0, kMaxObjectId);
  image.setObjectId(3, 0, 0);
  return image;
}

WriteOptions withPrecision(ExrPrecision precision) {
  WriteOptions options;
  options.precision = precision;
  return options;
}

bool sameBits(float a, float b) { return std::memcmp(&a, &b, sizeof a) == 0; }

const std::vector<std::string> kReadOrder = {
    "R", "G", "B", "A", "Z", "id", "N.X", "N.Y", "N.Z", "albedo.R", "albedo.G", "albedo.B"};

std::vector<std::string> names(const Image& image) {
  std::vector<std::string> result;
  for (const ImageChannel& c : image.channels()) result.push_back(c.name);
  return result;
}

TEST(ExrIo, FloatRoundTripIsBitExact) {
  const auto dir = test::freshOutputDir("ExrFloat");
  const Image image = makeRender(17, 9);
  const std::string path = (dir / "render.exr").string();
  writeImage(path, image);
  const Image back = readImage(path);
  ASSERT_EQ(back.width(), 17);
  ASSERT_EQ(back.height(), 9);
  ASSERT_EQ(back.channels().size(), image.channels().size());
  for (const ImageChannel& c : image.channels()) {
    const ImageChannel* r = back.findChannel(c.name);
    ASSERT_NE(r, nullptr) << c.name;
    for (std::size_t i = 0; i < c.values.size(); ++i) {
      ASSERT_TRUE(sameBits(c.values[i], r->values[i]))
          << c.name << "[" << i << "]: " << c.values[i] << " came back as " << r->values[i];
    }
  }
  EXPECT_EQ(back.objectId(2, 0), kMaxObjectId);
}

TEST(ExrIo, HalfRoundTripIsWithinHalfPrecisionAndKeepsZAndIdExact) {
  const auto dir = test::freshOutputDir("ExrHalf");
  const Image image = makeRender(17, 9);
  const std::string path = (dir / "render.exr").string();
  writeImage(path, image, withPrecision(ExrPrecision::Half));
  const Image back = readImage(path);
  for (const ImageChannel& c : image.channels()) {
    const ImageChannel* r = back.findChannel(c.name);
    ASSERT_NE(r, nullptr) << c.name;
    const bool exact = c.name == "Z" || c.name == "id";
    for (std::size_t i = 0; i < c.values.size(); ++i) {
      const float v = c.values[i];
      if (exact) {
        ASSERT_TRUE(sameBits(v, r->values[i])) << c.name << "[" << i << "]";
      } else {
        // Half keeps 11 significant bits and rounds to nearest: relative error at most
        // 2^-11 for normal halves (|v| >= 2^-14), absolute 2^-25 below that.
        const float bound = std::max(std::abs(v) * 0x1p-11f, 0x1p-25f);
        ASSERT_LE(std::abs(r->values[i] - v), bound) << c.name << "[" << i << "] = " << v;
      }
    }
  }
  EXPECT_EQ(back.objectId(1, 0), 2049u);
  EXPECT_EQ(back.objectId(2, 0), kMaxObjectId);
  EXPECT_TRUE(std::isinf(back.depth(0, 0)));
  // Half is really used for the colour channels: some value must have moved.
  const ImageChannel* red = back.findChannel("R");
  bool rounded = false;
  for (std::size_t i = 0; i < red->values.size(); ++i) {
    rounded = rounded || red->values[i] != image.findChannel("R")->values[i];
  }
  EXPECT_TRUE(rounded);
}

TEST(ExrIo, ChannelNamesReadBackInOiioOrder) {
  const auto dir = test::freshOutputDir("ExrNames");
  for (ExrPrecision precision : {ExrPrecision::Float, ExrPrecision::Half}) {
    const std::string path = (dir / "names.exr").string();
    writeImage(path, makeRender(4, 4), withPrecision(precision));
    // OpenEXR stores channels sorted by name; OIIO presents R G B A Z first, then the
    // remaining base-layer channel, then the layers alphabetically.
    EXPECT_EQ(names(readImage(path)), kReadOrder);
  }
  const std::string beautyOnly = (dir / "beauty.exr").string();
  writeImage(beautyOnly, Image(2, 2));
  EXPECT_EQ(names(readImage(beautyOnly)), (std::vector<std::string>{"R", "G", "B", "A"}));
}

TEST(ExrIo, MetadataIsWrittenWithItsTypes) {
  const auto dir = test::freshOutputDir("ExrMetadata");
  const std::string path = (dir / "meta.exr").string();
  WriteOptions options;
  options.metadata = {{"version", std::string("0.1.0")},
                      {"gitCommit", std::string("0123abcd")},
                      {"commandLine", std::string("crossray render scenes/a.yaml -o a.exr")},
                      {"sceneFile", std::string("scenes/a.yaml")},
                      {"sceneSha256", std::string(64, 'f')},
                      {"resolution", std::string("17x9")},
                      {"samples", 16},
                      {"seed", 7},
                      {"pipeline", std::string("trace")},
                      {"renderTime", 1.25f}};
  writeImage(path, makeRender(17, 9), options);
  const Image back = readImage(path);

  auto expectString = [&](const std::string& name, const std::string& value) {
    const Attribute* a = back.findAttribute(name);
    ASSERT_NE(a, nullptr) << name;
    ASSERT_TRUE(std::holds_alternative<std::string>(a->value)) << name;
    EXPECT_EQ(std::get<std::string>(a->value), value) << name;
  };
  expectString("crossray:version", "0.1.0");
  expectString("crossray:gitCommit", "0123abcd");
  expectString("crossray:commandLine", "crossray render scenes/a.yaml -o a.exr");
  expectString("crossray:sceneFile", "scenes/a.yaml");
  expectString("crossray:sceneSha256", std::string(64, 'f'));
  expectString("crossray:resolution", "17x9");
  expectString("crossray:pipeline", "trace");
  expectString("crossray:colorSpace", "lin_rec709");
  expectString("compression", "zip");

  const Attribute* samples = back.findAttribute("crossray:samples");
  ASSERT_NE(samples, nullptr);
  ASSERT_TRUE(std::holds_alternative<int>(samples->value));
  EXPECT_EQ(std::get<int>(samples->value), 16);
  const Attribute* seed = back.findAttribute("crossray:seed");
  ASSERT_NE(seed, nullptr);
  EXPECT_EQ(std::get<int>(seed->value), 7);
  const Attribute* time = back.findAttribute("crossray:renderTime");
  ASSERT_NE(time, nullptr);
  ASSERT_TRUE(std::holds_alternative<float>(time->value));
  EXPECT_EQ(std::get<float>(time->value), 1.25f);

  const Attribute* software = back.findAttribute("Software");
  ASSERT_NE(software, nullptr);
  EXPECT_EQ(std::get<std::string>(software->value), std::string("crossray ") + kVersion);
  const Attribute* date = back.findAttribute("DateTime");
  ASSERT_NE(date, nullptr);
  // "YYYY:MM:DD HH:MM:SS": digits everywhere but at the separators. (No std::regex: GCC 12
  // warns falsely inside it under the sanitizer build.)
  const std::string when = std::get<std::string>(date->value);
  ASSERT_EQ(when.size(), 19u) << when;
  for (std::size_t i = 0; i < when.size(); ++i) {
    const char expected = (i == 4 || i == 7 || i == 13 || i == 16) ? ':' : (i == 10 ? ' ' : '0');
    if (expected == '0')
      EXPECT_TRUE(std::isdigit(static_cast<unsigned char>(when[i]))) << when;
    else
      EXPECT_EQ(when[i], expected) << when;
  }
  // float[8] comes back as its text form: Rec.709 primaries and the D65 white point.
  expectString("chromaticities", "0.64, 0.33, 0.3, 0.6, 0.15, 0.06, 0.3127, 0.329");
}

// OpenEXR compresses line blocks on worker threads and writes them in order: the bytes are the
// same for any thread count (ZIP blocks are 16 lines, PIZ and DWAA blocks 32: 200 lines are 13
// and 7; uncompressed files have a block a line).
TEST(ExrIo, TheBytesDoNotDependOnTheWritingThreads) {
  const Image image = makeRender(64, 200);
  const std::vector<Attribute> attributes = {{"Software", std::string("test")}};
  for (const ExrCompression compression :
       {ExrCompression::None, ExrCompression::Zip, ExrCompression::Piz, ExrCompression::Dwaa}) {
    const std::vector<std::string> half = compression == ExrCompression::Piz
                                              ? std::vector<std::string>{"R", "G", "B", "A"}
                                              : std::vector<std::string>{};
    const std::vector<unsigned char> alone = encodeExr(image, compression, half, attributes, {}, 1);
    EXPECT_GT(alone.size(), 64u * 200u);  // compressed random floats: most of their bytes
    for (const int threads : {2, 3, 0}) {
      EXPECT_EQ(encodeExr(image, compression, half, attributes, {}, threads), alone)
          << "threads " << threads << ", compression " << int(compression);
    }
  }
}

TEST(ExrIo, HalfFilesUsePizCompression) {
  const auto dir = test::freshOutputDir("ExrPiz");
  const std::string path = (dir / "half.exr").string();
  writeImage(path, makeRender(8, 8), withPrecision(ExrPrecision::Half));
  const Image back = readImage(path);
  const Attribute* compression = back.findAttribute("compression");
  ASSERT_NE(compression, nullptr);
  EXPECT_EQ(std::get<std::string>(compression->value), "piz");
}

const char* compressionName(ExrCompression c) {
  switch (c) {
    case ExrCompression::None: return "none";
    case ExrCompression::Zip: return "zip";
    case ExrCompression::Piz: return "piz";
    case ExrCompression::Dwaa: return "dwaa";
  }
  return "?";
}

// The header names the compression asked for, whatever the precision; the lossless ones give
// back every bit of every channel.
TEST(ExrIo, CompressionIsTheOneAskedForAndTheLosslessOnesKeepEveryBit) {
  const auto dir = test::freshOutputDir("ExrCompression");
  const Image image = makeRender(40, 70);
  for (const ExrCompression c : {ExrCompression::None, ExrCompression::Zip, ExrCompression::Piz}) {
    WriteOptions options;
    options.compression = c;
    const std::string path = (dir / (std::string(compressionName(c)) + ".exr")).string();
    writeImage(path, image, options);
    const Image back = readImage(path);
    const Attribute* compression = back.findAttribute("compression");
    ASSERT_NE(compression, nullptr);
    EXPECT_EQ(std::get<std::string>(compression->value), compressionName(c));
    for (const std::string& name : kReadOrder) {
      const std::vector<float>& a = image.findChannel(name)->values;
      const std::vector<float>& b = back.findChannel(name)->values;
      ASSERT_EQ(a.size(), b.size()) << name;
      for (std::size_t i = 0; i < a.size(); ++i) {
        ASSERT_TRUE(sameBits(a[i], b[i])) << compressionName(c) << " " << name << " " << i;
      }
    }
  }
  // A half file with a compression asked for: piz is only the default.
  WriteOptions half = withPrecision(ExrPrecision::Half);
  half.compression = ExrCompression::Zip;
  writeImage((dir / "half-zip.exr").string(), image, half);
  EXPECT_EQ(std::get<std::string>(
                readImage((dir / "half-zip.exr").string()).findAttribute("compression")->value),
            "zip");
}

// DWAA quantizes the channels OpenEXR classifies by name as colour or luminance (R G B Y in
// any layer: the beauty, albedo and, by its name, the normal's N.Y)
// after a DCT in a perceptual space: on a smooth render-like image each value stays within 2 %
// (relative, with 2e-3 absolute near black) of the float written. Every other channel (A, Z, id,
// N.X, N.Z) is compressed losslessly and comes back bit for bit.
TEST(ExrIo, DwaaIsLossyOnColourChannelsOnly) {
  const auto dir = test::freshOutputDir("ExrDwaa");
  Image image = makeRender(64, 64);
  for (int y = 0; y < 64; ++y) {
    for (int x = 0; x < 64; ++x) {
      const float u = float(x) / 63.0f, v = float(y) / 63.0f;
      image.setBeauty(x, y, Vec4f(2.0f * u, v * v, 0.5f + 0.25f * std::sin(6.0f * u * v), 1.0f));
      image.setAlbedo(x, y, Vec3f(0.8f * v, 0.5f, 0.2f + 0.6f * u));
      image.setNormal(x, y, Vec3f(0.6f * u, 0.3f + 0.6f * v, 0.5f));
    }
  }
  WriteOptions options;
  options.compression = ExrCompression::Dwaa;
  const std::string path = (dir / "dwaa.exr").string();
  writeImage(path, image, options);
  const Image back = readImage(path);
  EXPECT_EQ(std::get<std::string>(back.findAttribute("compression")->value), "dwaa");
  float worst = 0.0f;
  for (const char* name : {"R", "G", "B", "albedo.R", "albedo.G", "albedo.B", "N.Y"}) {
    const std::vector<float>& a = image.findChannel(name)->values;
    const std::vector<float>& b = back.findChannel(name)->values;
    for (std::size_t i = 0; i < a.size(); ++i) {
      const float error = std::abs(a[i] - b[i]) / std::max(std::abs(a[i]), 0.1f);
      worst = std::max(worst, error);
      ASSERT_LE(std::abs(a[i] - b[i]), std::max(2e-2f * std::abs(a[i]), 2e-3f))
          << name << " " << i << ": " << a[i] << " became " << b[i];
    }
  }
  EXPECT_GT(worst, 0.005f);  // lossy indeed: 1.5 % here
  for (const char* name : {"A", "Z", "id", "N.X", "N.Z"}) {
    const std::vector<float>& a = image.findChannel(name)->values;
    const std::vector<float>& b = back.findChannel(name)->values;
    for (std::size_t i = 0; i < a.size(); ++i) {
      ASSERT_TRUE(sameBits(a[i], b[i])) << name << " " << i;
    }
  }
}

// Matrix attributes are OpenEXR's M44f under their own names (as OIIO reads them: a matrix of
// 16 floats in Imath's [row][column] order), and text in PNG files.
TEST(ExrIo, MatrixAttributesAreM44fInExrAndTextInPng) {
  const auto dir = test::freshOutputDir("ExrMatrices");
  WriteOptions options;
  MatrixAttribute m{"worldToCamera", {}};
  for (std::size_t i = 0; i < 16; ++i) m.value[i] = float(i) + 0.5f;
  m.value[15] = 1.0f / 3.0f;
  options.matrices = {m};
  const std::string path = (dir / "m.exr").string();
  writeImage(path, makeRender(4, 4), options);
  auto in = OIIO::ImageInput::open(path);
  ASSERT_TRUE(in);
  const OIIO::ParamValue* p = in->spec().find_attribute("worldToCamera");
  ASSERT_NE(p, nullptr);
  EXPECT_EQ(p->type(), OIIO::TypeMatrix44);
  const float* values = static_cast<const float*>(p->data());
  for (std::size_t i = 0; i < 16; ++i) EXPECT_EQ(values[i], m.value[i]) << i;
  in->close();

  const std::string png = (dir / "m.png").string();
  writeImage(png, makeRender(4, 4), options);
  in = OIIO::ImageInput::open(png);
  ASSERT_TRUE(in);
  p = in->spec().find_attribute("worldToCamera");
  ASSERT_NE(p, nullptr);
  EXPECT_EQ(p->type(), OIIO::TypeString) << p->type().c_str();
  EXPECT_EQ(std::string(p->get_string()),
            "0.5, 1.5, 2.5, 3.5, 4.5, 5.5, 6.5, 7.5, 8.5, 9.5, 10.5, 11.5, 12.5, 13.5, 14.5, "
            "0.33333334");
  in->close();

  options.matrices = {m, m};
  EXPECT_THROW(writeImage((dir / "twice.exr").string(), makeRender(4, 4), options), InputError);
  options.matrices = {{"world to camera", m.value}};
  EXPECT_THROW(writeImage((dir / "bad.exr").string(), makeRender(4, 4), options), InputError);
  EXPECT_FALSE(std::filesystem::exists(dir / "twice.exr"));
}

TEST(ExrIo, ReadingKeepsEachChannelsStoredTypeAndTheExactMatrices) {
  const auto dir = test::freshOutputDir("ExrStoredTypes");
  WriteOptions options;
  options.precision = ExrPrecision::Half;
  // 1/3 and 0.1 have no short %g text that reads back as the same float.
  MatrixAttribute m{"worldToNDC", {}};
  for (std::size_t i = 0; i < 16; ++i) m.value[i] = float(i) / 3.0f + 0.1f;
  options.matrices = {m};
  const std::string path = (dir / "half.exr").string();
  writeImage(path, makeRender(4, 4), options);
  const Image image = readImage(path);
  ASSERT_EQ(image.storedTypes.size(), image.channels().size());
  for (std::size_t c = 0; c < image.channels().size(); ++c) {
    const std::string& name = image.channels()[c].name;
    EXPECT_EQ(image.storedTypes[c], name == "Z" || name == "id" ? "float" : "half") << name;
  }
  ASSERT_EQ(image.matrices.size(), 1u);
  EXPECT_EQ(image.matrices[0].name, "worldToNDC");
  EXPECT_EQ(image.matrices[0].value, m.value);

  // Other formats have neither.
  const std::string png = (dir / "display.png").string();
  writeImage(png, makeRender(4, 4), options);
  EXPECT_TRUE(readImage(png).storedTypes.empty());
  EXPECT_TRUE(readImage(png).matrices.empty());
}

TEST(ExrIo, CropKeepsItsPlaceInTheFullFrame) {
  const auto dir = test::freshOutputDir("ExrCrop");
  Image crop = makeRender(8, 4);
  crop.setFrame(10, 20, 64, 48);
  const std::string path = (dir / "crop.exr").string();
  writeImage(path, crop);
  const Image back = readImage(path);
  EXPECT_EQ(back.width(), 8);
  EXPECT_EQ(back.height(), 4);
  EXPECT_EQ(back.originX(), 10);
  EXPECT_EQ(back.originY(), 20);
  EXPECT_EQ(back.fullWidth(), 64);
  EXPECT_EQ(back.fullHeight(), 48);
  EXPECT_EQ(back.beauty(7, 3), crop.beauty(7, 3));
  // A whole-frame image reads back as its own frame.
  writeImage(path, makeRender(8, 4));
  const Image whole = readImage(path);
  EXPECT_EQ(whole.originX(), 0);
  EXPECT_EQ(whole.fullWidth(), 8);
  EXPECT_EQ(whole.fullHeight(), 4);
}

TEST(ExrIo, RejectsBadMetadataNamesBeforeWriting) {
  const auto dir = test::freshOutputDir("ExrBadMetadata");
  const std::string path = (dir / "bad.exr").string();
  WriteOptions options;
  options.metadata = {{"scene file", std::string("x")}};
  EXPECT_THROW(writeImage(path, Image(2, 2), options), InputError);
  options.metadata = {{"seed", 1}, {"seed", 2}};
  EXPECT_THROW(writeImage(path, Image(2, 2), options), InputError);
  options.metadata = {{"colorSpace", std::string("ACEScg")}};  // the writer's own
  EXPECT_THROW(writeImage(path, Image(2, 2), options), InputError);
  EXPECT_TRUE(std::filesystem::is_empty(dir));
}

TEST(OutputPath, AcceptsKnownExtensionsInAnExistingFolder) {
  const auto dir = test::freshOutputDir("OutputPathOk");
  for (const char* name : {"a.exr", "b.EXR", "c.png", "d.jpg", "e.JPEG"}) {
    EXPECT_NO_THROW(validateOutputPath((dir / name).string())) << name;
  }
}

TEST(OutputPath, RejectsUnknownExtensionsMissingFoldersAndFolders) {
  const auto dir = test::freshOutputDir("OutputPathBad");
  auto message = [](const std::string& path) -> std::string {
    try {
      validateOutputPath(path);
    } catch (const InputError& e) { return e.what(); }
    return "(accepted)";
  };
  EXPECT_NE(message((dir / "a.tif").string()).find("unknown extension '.tif'"), std::string::npos);
  EXPECT_NE(message((dir / "noextension").string()).find("no extension"), std::string::npos);
  EXPECT_NE(message((dir / "missing" / "a.exr").string()).find("does not exist"),
            std::string::npos);
  std::filesystem::create_directory(dir / "folder.exr");
  EXPECT_NE(message((dir / "folder.exr").string()).find("is a folder"), std::string::npos);
  EXPECT_THROW(validateOutputPath(""), InputError);
  // writeImage checks the same way, before anything is written.
  EXPECT_THROW(writeImage((dir / "a.tif").string(), Image(1, 1)), InputError);
}

}  // namespace
}  // namespace crossray
