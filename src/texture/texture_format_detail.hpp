#pragma once
// Internal to texture/texture_format*.cpp: bounds-checked byte access and the per-format
// header checks (texture_format.hpp says what each checks and why).
#include <algorithm>
#include <cstdint>
#include <cstring>
#include <span>
#include <string>
#include <string_view>

#include "math/errors.hpp"
#include "texture/texture_format.hpp"

namespace crossray::format_detail {

using Span = std::span<const std::uint8_t>;

inline constexpr std::string_view kAccepted = "PNG, JPEG, OpenEXR, Radiance HDR, TIFF, BMP, TGA";

[[noreturn]] inline void fail(const std::string& label, const std::string& why) {
  throw InputError(label + ": " + why);
}

inline bool startsWith(Span bytes, std::string_view prefix, std::size_t at = 0) {
  return at <= bytes.size() && bytes.size() - at >= prefix.size() &&
         std::memcmp(bytes.data() + at, prefix.data(), prefix.size()) == 0;
}

// Whether [offset, offset + count) lies inside `bytes` (64-bit sums: no wrap-around).
inline bool inside(Span bytes, std::uint64_t offset, std::uint64_t count) {
  return offset <= bytes.size() && count <= bytes.size() - offset;
}

inline std::uint16_t le16(Span b, std::uint64_t at) {
  return static_cast<std::uint16_t>(b[at] | (b[at + 1] << 8));
}
inline std::uint32_t le32(Span b, std::uint64_t at) {
  return std::uint32_t{b[at]} | (std::uint32_t{b[at + 1]} << 8) |
         (std::uint32_t{b[at + 2]} << 16) | (std::uint32_t{b[at + 3]} << 24);
}
inline std::uint16_t be16(Span b, std::uint64_t at) {
  return static_cast<std::uint16_t>((b[at] << 8) | b[at + 1]);
}
inline std::uint32_t be32(Span b, std::uint64_t at) {
  return (std::uint32_t{b[at]} << 24) | (std::uint32_t{b[at + 1]} << 16) |
         (std::uint32_t{b[at + 2]} << 8) | std::uint32_t{b[at + 3]};
}

inline std::string hexBytes(Span bytes, std::size_t count) {
  static const char* const kDigits = "0123456789abcdef";
  std::string out;
  for (std::size_t i = 0; i < std::min(count, bytes.size()); ++i) {
    if (i > 0) out += ' ';
    out += kDigits[bytes[i] >> 4];
    out += kDigits[bytes[i] & 15];
  }
  return out;
}

// texture_format_tiff.cpp
CheckedImageBytes checkTiff(Span b, const std::string& label, const TextureLimits& limits);
// texture_format_bmp_tga.cpp
CheckedImageBytes checkBmp(Span b, const std::string& label);
bool looksLikeTga(Span b);
CheckedImageBytes checkTga(Span b, const std::string& label);

}  // namespace crossray::format_detail
