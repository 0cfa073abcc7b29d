#pragma once
// Bounds-checked reading of untrusted bytes: every multi-byte field of a file header is read
// through these, after `inside` has said that it lies in the bytes actually present.
#include <algorithm>
#include <cstdint>
#include <cstring>
#include <span>
#include <string>
#include <string_view>

namespace crossray::byte_reader {

using Span = std::span<const std::uint8_t>;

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
  return std::uint32_t{b[at]} | (std::uint32_t{b[at + 1]} << 8) | (std::uint32_t{b[at + 2]} << 16) |
         (std::uint32_t{b[at + 3]} << 24);
}
inline std::uint16_t be16(Span b, std::uint64_t at) {
  return static_cast<std::uint16_t>((b[at] << 8) | b[at + 1]);
}
inline std::uint32_t be32(Span b, std::uint64_t at) {
  return (std::uint32_t{b[at]} << 24) | (std::uint32_t{b[at + 1]} << 16) |
         (std::uint32_t{b[at + 2]} << 8) | std::uint32_t{b[at + 3]};
}

// The first `count` bytes as "89 50 4e 47" (for messages about unrecognized data).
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

}  // namespace crossray::byte_reader
