#include "input/base64.hpp"

#include <cctype>

namespace crossray {

std::int64_t base64DecodedSize(std::string_view text) {
  if (text.size() % 4 != 0) return -1;
  std::size_t padding = 0;
  for (std::size_t i = 0; i < text.size(); ++i) {
    const auto c = static_cast<unsigned char>(text[i]);
    if (c == '=') {
      if (i + 2 < text.size()) return -1;  // '=' only in the last two places
      ++padding;
    } else if (padding > 0 || !(std::isalnum(c) || c == '+' || c == '/')) {
      return -1;
    }
  }
  return std::int64_t(text.size() / 4 * 3 - padding);
}

bool decodeBase64(std::string_view text, std::vector<std::uint8_t>& out) {
  const std::int64_t size = base64DecodedSize(text);
  if (size < 0) return false;
  auto value = [](char ch) -> std::uint32_t {
    if (ch >= 'A' && ch <= 'Z') return std::uint32_t(ch - 'A');
    if (ch >= 'a' && ch <= 'z') return std::uint32_t(ch - 'a' + 26);
    if (ch >= '0' && ch <= '9') return std::uint32_t(ch - '0' + 52);
    if (ch == '+') return 62;
    if (ch == '/') return 63;
    return 0;  // '='
  };
  out.clear();
  out.reserve(std::size_t(size));
  for (std::size_t i = 0; i < text.size(); i += 4) {
    const std::uint32_t bits = value(text[i]) << 18 | value(text[i + 1]) << 12 |
                               value(text[i + 2]) << 6 | value(text[i + 3]);
    for (int k = 0; k < 3 && out.size() < std::size_t(size); ++k) {
      out.push_back(static_cast<std::uint8_t>((bits >> (16 - 8 * k)) & 0xFF));
    }
  }
  return true;
}

std::string encodeBase64(std::span<const std::uint8_t> bytes) {
  static constexpr char kAlphabet[] =
      "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  out.reserve((bytes.size() + 2) / 3 * 4);
  for (std::size_t i = 0; i < bytes.size(); i += 3) {
    const std::uint32_t b0 = bytes[i];
    const std::uint32_t b1 = i + 1 < bytes.size() ? bytes[i + 1] : 0u;
    const std::uint32_t b2 = i + 2 < bytes.size() ? bytes[i + 2] : 0u;
    const std::uint32_t triple = (b0 << 16) | (b1 << 8) | b2;
    out += kAlphabet[(triple >> 18) & 63];
    out += kAlphabet[(triple >> 12) & 63];
    out += i + 1 < bytes.size() ? kAlphabet[(triple >> 6) & 63] : '=';
    out += i + 2 < bytes.size() ? kAlphabet[triple & 63] : '=';
  }
  return out;
}

}  // namespace crossray
