#pragma once
// Base64 (RFC 4648 section 4: the standard alphabet, '=' padding): decoding the data URIs of
// glTF files, encoding the images an HTML page embeds.
#include <cstdint>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace crossray {

// The decoded size of valid base64 text, or -1 if the text is not valid base64 (strict: a
// length that is a multiple of 4, '=' padding only at the end, no whitespace).
std::int64_t base64DecodedSize(std::string_view text);

// Decodes strict base64 (as base64DecodedSize) into `out`; false, and `out` untouched, for
// text that is not valid base64.
bool decodeBase64(std::string_view text, std::vector<std::uint8_t>& out);

// `bytes` as base64 text, padded with '='.
std::string encodeBase64(std::span<const std::uint8_t> bytes);

}  // namespace crossray
