#pragma once
// Internal to input/image_format*.cpp: the per-format header checks (image_format.hpp says
// what each checks and why).
#include <string>

#include "input/bytes.hpp"
#include "input/image_format.hpp"
#include "math/errors.hpp"

namespace crossray::format_detail {

using byte_reader::be16;
using byte_reader::be32;
using byte_reader::hexBytes;
using byte_reader::inside;
using byte_reader::le16;
using byte_reader::le32;
using byte_reader::Span;
using byte_reader::startsWith;

[[noreturn]] inline void fail(const std::string& label, const std::string& why) {
  throw InputError(label + ": " + why);
}

// image_format_tiff.cpp
CheckedImageBytes checkTiff(Span b, const std::string& label, const ImageLimits& limits);
// image_format_bmp_tga.cpp
CheckedImageBytes checkBmp(Span b, const std::string& label);
bool looksLikeTga(Span b);
CheckedImageBytes checkTga(Span b, const std::string& label);

}  // namespace crossray::format_detail
