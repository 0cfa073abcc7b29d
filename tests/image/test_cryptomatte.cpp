// The id manifest and Cryptomatte (image/cryptomatte.hpp): MurmurHash3_x86_32 against its
// published vectors, the specification's float conversion and examples, the channels from a
// frame, and their round trip through an OpenEXR file.
#include "image/cryptomatte.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "image/image.hpp"
#include "image/image_io.hpp"
#include "math/errors.hpp"
#include "output_dir.hpp"

namespace crossray {
namespace {

std::uint32_t bitsOf(float f) {
  std::uint32_t bits;
  std::memcpy(&bits, &f, sizeof bits);
  return bits;
}

TEST(Cryptomatte, MurmurHash3MatchesThePublishedVectors) {
  // The vectors commonly published for ports of SMHasher's MurmurHash3_x86_32: the empty key,
  // keys of every tail length (0 to 3 bytes past a 4-byte block), zero bytes, and seeds.
  EXPECT_EQ(murmurHash3_32(""), 0u);
  EXPECT_EQ(murmurHash3_32("", 1), 0x514e28b7u);
  EXPECT_EQ(murmurHash3_32("", 0xffffffffu), 0x81f16f39u);
  EXPECT_EQ(murmurHash3_32("Hello, world!", 0x9747b28cu), 0x24884cbau);
  EXPECT_EQ(murmurHash3_32("The quick brown fox jumps over the lazy dog", 0x9747b28cu),
            0x2fa826cdu);
  EXPECT_EQ(murmurHash3_32("The quick brown fox jumps over the lazy dog"), 0x2e4ff723u);
  EXPECT_EQ(murmurHash3_32(std::string_view("\0\0\0\0", 4)), 0x2362f9deu);
  EXPECT_EQ(murmurHash3_32("aaaa", 0x9747b28cu), 0x5a97808au);
  EXPECT_EQ(murmurHash3_32("aaa", 0x9747b28cu), 0x283e0130u);
  EXPECT_EQ(murmurHash3_32("aa", 0x9747b28cu), 0x5d211726u);
  EXPECT_EQ(murmurHash3_32("a", 0x9747b28cu), 0x7fa09ea6u);
}

TEST(Cryptomatte, TheSpecificationsManifestExamplesHashAsItShows) {
  // Cryptomatte Specification 1.1.0, "Metadata": the manifests {"bunny":"13851a76",
  // "default":"42c9679f"} and {"bunny_porcelain_mat":"b24b26d4"}.
  EXPECT_EQ(cryptomatteHex(cryptomatteFloat(murmurHash3_32("bunny"))), "13851a76");
  EXPECT_EQ(cryptomatteHex(cryptomatteFloat(murmurHash3_32("default"))), "42c9679f");
  EXPECT_EQ(cryptomatteHex(cryptomatteFloat(murmurHash3_32("bunny_porcelain_mat"))), "b24b26d4");
}

TEST(Cryptomatte, TheMetadataKeyIsTheFirstSevenHexDigitsOfTheLayersHash) {
  // The specification leaves the key free (its examples' keys are not hashes of their names)
  // and suggests a hash of the layer name, as Blender writes it: the same in every image.
  EXPECT_EQ(murmurHash3_32("CryptoObject") >> 4, 0x3ae39a5u);
  EXPECT_EQ(cryptomatteKey("CryptoObject"), "3ae39a5");
}

TEST(Cryptomatte, TheFloatConversionClampsTheExponentToNormalFiniteValues) {
  // uint32_to_float32: sign and mantissa copied, the exponent clamped to [1, 254].
  EXPECT_EQ(bitsOf(cryptomatteFloat(0x00000000u)), 0x00800000u);  // 0 -> the least normal
  EXPECT_EQ(bitsOf(cryptomatteFloat(0x00000001u)), 0x00800001u);  // a denormal -> normal
  EXPECT_EQ(bitsOf(cryptomatteFloat(0x7f800000u)), 0x7f000000u);  // +inf -> finite
  EXPECT_EQ(bitsOf(cryptomatteFloat(0xffffffffu)), 0xff7fffffu);  // a NaN -> -FLT_MAX
  EXPECT_EQ(bitsOf(cryptomatteFloat(0x80000000u)), 0x80800000u);  // -0 -> -least normal
  EXPECT_EQ(bitsOf(cryptomatteFloat(0x3f800000u)), 0x3f800000u);  // in range: unchanged
  EXPECT_TRUE(std::isnormal(cryptomatteFloat(0u)));
  EXPECT_TRUE(std::isnormal(cryptomatteFloat(0x7fffffffu)));
}

TEST(Cryptomatte, OnlyTheCryptoObjectLayersAreItsChannels) {
  EXPECT_TRUE(isCryptomatteChannel("CryptoObject00.R"));
  EXPECT_TRUE(isCryptomatteChannel("CryptoObject02.A"));
  EXPECT_FALSE(isCryptomatteChannel("CryptoObject.R"));
  EXPECT_FALSE(isCryptomatteChannel("CryptoObject00.X"));
  EXPECT_FALSE(isCryptomatteChannel("id"));
  EXPECT_FALSE(isCryptomatteChannel("R"));
}

TEST(Cryptomatte, TheIdManifestListsEveryIdInIncreasingOrder) {
  const std::vector<std::string> names = {
      "o1", "a \"quoted\" name", "o3", "o4", "o5", "o6", "o7", "o8", "o9", "o10", "o11"};
  // 10 and 11 after 9: in id order, not the keys' text order; JSON's escapes.
  EXPECT_EQ(idManifest(names),
            R"j({"1":"o1","2":"a \"quoted\" name","3":"o3","4":"o4","5":"o5","6":"o6","7":"o7",)j"
            R"j("8":"o8","9":"o9","10":"o10","11":"o11"})j");
  EXPECT_EQ(idManifest({}), "{}");
}

TEST(Cryptomatte, TheHeaderNamesTheLayerHashConversionAndManifest) {
  const std::vector<Attribute> header = cryptomatteAttributes({"bunny", "default", "bunny"});
  ASSERT_EQ(header.size(), 4u);
  const auto text = [&](std::size_t i) { return std::get<std::string>(header[i].value); };
  EXPECT_EQ(header[0].name, "cryptomatte/3ae39a5/name");
  EXPECT_EQ(text(0), "CryptoObject");
  EXPECT_EQ(header[1].name, "cryptomatte/3ae39a5/hash");
  EXPECT_EQ(text(1), "MurmurHash3_32");
  EXPECT_EQ(header[2].name, "cryptomatte/3ae39a5/conversion");
  EXPECT_EQ(text(2), "uint32_to_float32");
  EXPECT_EQ(header[3].name, "cryptomatte/3ae39a5/manifest");
  EXPECT_EQ(text(3), R"({"bunny":"13851a76","default":"42c9679f"})");  // one entry per name
}

// A 3 x 2 frame: ranked coverage in two pixels, nothing in the others.
Frame rankedFrame() {
  Frame frame(3, 2);
  frame.coverage.assign(6 * kCoverageRanks, IdCoverage{});
  IdCoverage* p0 = &frame.coverage[0];
  p0[0] = {2, 0.5f};
  p0[1] = {1, 0.25f};
  IdCoverage* p4 = &frame.coverage[4 * kCoverageRanks];
  for (int k = 0; k < kCoverageRanks; ++k) p4[k] = {std::uint32_t(k + 1), 0.125f};
  return frame;
}

float channel(const Image& image, const std::string& name, int x, int y) {
  const ImageChannel* c = image.findChannel(name);
  EXPECT_NE(c, nullptr) << name;
  return c ? c->values[std::size_t(y * image.width() + x)] : NAN;
}

const std::vector<std::string> kNames = {"one", "two", "three", "four", "five", "six"};

float idOf(const std::string& name) { return cryptomatteFloat(murmurHash3_32(name)); }

TEST(Cryptomatte, ChannelsHoldTheRanksAsIdCoveragePairs) {
  Image image = toImage(rankedFrame(), {});
  addCryptomatteChannels(image, rankedFrame(), kNames);
  ASSERT_EQ(image.channels().size(), 4u + 12u);
  EXPECT_EQ(image.channels()[4].name, "CryptoObject00.R");
  EXPECT_EQ(image.channels()[15].name, "CryptoObject02.A");
  EXPECT_EQ(bitsOf(channel(image, "CryptoObject00.R", 0, 0)), bitsOf(idOf("two")));
  EXPECT_EQ(channel(image, "CryptoObject00.G", 0, 0), 0.5f);
  EXPECT_EQ(bitsOf(channel(image, "CryptoObject00.B", 0, 0)), bitsOf(idOf("one")));
  EXPECT_EQ(channel(image, "CryptoObject00.A", 0, 0), 0.25f);
  EXPECT_EQ(channel(image, "CryptoObject01.R", 0, 0), 0.0f);  // unused ranks: 0, 0
  EXPECT_EQ(channel(image, "CryptoObject01.G", 0, 0), 0.0f);
  // Pixel 4 is (1, 1): rank k in layer k / 2.
  EXPECT_EQ(bitsOf(channel(image, "CryptoObject02.B", 1, 1)), bitsOf(idOf("six")));
  EXPECT_EQ(channel(image, "CryptoObject02.A", 1, 1), 0.125f);
  EXPECT_EQ(bitsOf(channel(image, "CryptoObject01.R", 1, 1)), bitsOf(idOf("three")));
  EXPECT_EQ(channel(image, "CryptoObject00.R", 2, 0), 0.0f);
}

TEST(Cryptomatte, AFrameWithoutCoverageRanksItsIdLayerWithCoverageOne) {
  Frame frame(2, 1);  // the raster path's frames: one id per pixel
  frame.objectId = {3, 0};
  Image image = toImage(frame, {});
  addCryptomatteChannels(image, frame, kNames);
  EXPECT_EQ(bitsOf(channel(image, "CryptoObject00.R", 0, 0)), bitsOf(idOf("three")));
  EXPECT_EQ(channel(image, "CryptoObject00.G", 0, 0), 1.0f);
  EXPECT_EQ(channel(image, "CryptoObject00.B", 0, 0), 0.0f);
  EXPECT_EQ(channel(image, "CryptoObject00.R", 1, 0), 0.0f);
  EXPECT_EQ(channel(image, "CryptoObject00.G", 1, 0), 0.0f);
}

TEST(Cryptomatte, AnIdWithoutANameIsAnInputError) {
  Frame frame(1, 1);
  frame.objectId = {7};
  Image image = toImage(frame, {});
  EXPECT_THROW(addCryptomatteChannels(image, frame, kNames), InputError);
}

TEST(Cryptomatte, ChannelsAndHeaderRoundTripThroughOpenExrAsFloatEvenInHalfFiles) {
  const Frame frame = rankedFrame();
  Image image = toImage(frame, {Aov::ObjectId});
  addCryptomatteChannels(image, frame, kNames);
  WriteOptions options;
  options.exrAttributes = cryptomatteAttributes(kNames);
  options.exrAttributes.push_back({"crossray:idManifest", idManifest(kNames)});
  for (ExrPrecision precision : {ExrPrecision::Float, ExrPrecision::Half}) {
    options.precision = precision;
    const std::string path = (test::freshOutputDir("cryptomatte") / "round_trip.exr").string();
    writeImage(path, image, options);
    const Image back = readImage(path);
    for (const ImageChannel& c : image.channels()) {
      if (!isCryptomatteChannel(c.name)) continue;
      const ImageChannel* read = back.findChannel(c.name);
      ASSERT_NE(read, nullptr) << c.name;
      // Bit for bit: a rounded id would name no object.
      EXPECT_EQ(0, std::memcmp(read->values.data(), c.values.data(), c.values.size() * 4))
          << c.name;
      const auto at = std::size_t(&*read - back.channels().data());
      EXPECT_EQ(back.storedTypes[at], "float") << c.name;
    }
    for (const Attribute& a : options.exrAttributes) {
      const Attribute* read = back.findAttribute(a.name);
      ASSERT_NE(read, nullptr) << a.name;
      EXPECT_EQ(std::get<std::string>(read->value), std::get<std::string>(a.value)) << a.name;
    }
  }
}

}  // namespace
}  // namespace crossray
