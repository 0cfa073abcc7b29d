#include <gtest/gtest.h>

#include <fstream>
#include <string>

#include "image/sha256.hpp"
#include "math/errors.hpp"
#include "output_dir.hpp"

namespace crossray {
namespace {

// FIPS 180-2 appendix B and the NIST example values for the empty message.
TEST(Sha256, EmptyMessage) {
  EXPECT_EQ(sha256Hex(""), "e3b0c44298fc1c149afbf4c8996fb92427ae41e4649b934ca495991b7852b855");
}

TEST(Sha256, OneBlockMessageAbc) {
  EXPECT_EQ(sha256Hex("abc"), "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
}

TEST(Sha256, TwoBlockMessage) {
  // 56 bytes: the padding no longer fits the first block.
  EXPECT_EQ(sha256Hex("abcdbcdecdefdefgefghfghighijhijkijkljklmklmnlmnomnopnopq"),
            "248d6a61d20638b8e5c026930c3e6039a33ce45964ff2167f6ecedd419db06c1");
}

TEST(Sha256, MillionTimesA) {
  EXPECT_EQ(sha256Hex(std::string(1000000, 'a')),
            "cdc76e5c9914fb9281a1c7e284d73e67f1809a48a497200e046d39ccc7112cd0");
}

TEST(Sha256, PiecewiseUpdatesMatchOneShot) {
  // Split points around the 55/56/64-byte padding boundaries and across blocks.
  std::string message;
  for (int i = 0; i < 300; ++i) message.push_back(static_cast<char>('A' + (i * 7) % 53));
  const std::string whole = sha256Hex(message);
  for (std::size_t split : {0u, 1u, 55u, 56u, 63u, 64u, 65u, 127u, 128u, 299u, 300u}) {
    Sha256 hash;
    hash.update(std::string_view(message).substr(0, split));
    hash.update(std::string_view(message).substr(split));
    EXPECT_EQ(Sha256::toHex(hash.finish()), whole) << "split at " << split;
  }
}

TEST(Sha256, FinishResetsForTheNextMessage) {
  Sha256 hash;
  hash.update("something else");
  hash.finish();
  hash.update("abc");
  EXPECT_EQ(Sha256::toHex(hash.finish()),
            "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
}

TEST(Sha256, FileHashEqualsHashOfItsBytes) {
  const auto dir = test::freshOutputDir("Sha256File");
  const std::string path = (dir / "million-a.txt").string();
  std::ofstream(path, std::ios::binary) << std::string(1000000, 'a');
  EXPECT_EQ(sha256File(path), "cdc76e5c9914fb9281a1c7e284d73e67f1809a48a497200e046d39ccc7112cd0");
}

TEST(Sha256, MissingFileIsAnInputErrorNamingIt) {
  const auto dir = test::freshOutputDir("Sha256Missing");
  const std::string path = (dir / "no-such-file").string();
  try {
    sha256File(path);
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
  }
  EXPECT_THROW(sha256File(dir.string()), InputError);  // a folder
}

}  // namespace
}  // namespace crossray
