#include <gtest/gtest.h>

#include <cstdint>
#include <string>
#include <vector>

#include "input/base64.hpp"

namespace crossray {
namespace {

std::vector<std::uint8_t> bytesOf(const std::string& text) { return {text.begin(), text.end()}; }

// RFC 4648 section 10.
TEST(Base64, Rfc4648TestVectorsBothWays) {
  const std::pair<const char*, const char*> vectors[] = {{"", ""},
                                                         {"f", "Zg=="},
                                                         {"fo", "Zm8="},
                                                         {"foo", "Zm9v"},
                                                         {"foob", "Zm9vYg=="},
                                                         {"fooba", "Zm9vYmE="},
                                                         {"foobar", "Zm9vYmFy"}};
  for (const auto& [plain, encoded] : vectors) {
    EXPECT_EQ(encodeBase64(bytesOf(plain)), encoded) << plain;
    EXPECT_EQ(base64DecodedSize(encoded), std::int64_t(std::string(plain).size())) << encoded;
    std::vector<std::uint8_t> decoded = {42};
    ASSERT_TRUE(decodeBase64(encoded, decoded)) << encoded;
    EXPECT_EQ(decoded, bytesOf(plain)) << encoded;
  }
  EXPECT_EQ(encodeBase64(std::vector<std::uint8_t>{0xfb, 0xff}), "+/8=");
}

TEST(Base64, StrictAboutLengthPaddingAndAlphabet) {
  for (const char* bad : {"Zg=", "Z===", "Zg==Zg==", "Zm 9v", "Zm9v\n", "Zm-_", "=Zm9"}) {
    EXPECT_EQ(base64DecodedSize(bad), -1) << bad;
    std::vector<std::uint8_t> out = {7};
    EXPECT_FALSE(decodeBase64(bad, out)) << bad;
    EXPECT_EQ(out, std::vector<std::uint8_t>{7}) << bad;  // untouched
  }
}

}  // namespace
}  // namespace crossray
