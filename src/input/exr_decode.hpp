#pragma once
// The OpenEXR reader behind ImageDecoder (image_decode.hpp) for OpenEXR files, through OpenEXR
// itself: crossray's own renders and references are EXR, so reading them (diff, check, the
// regression suite) needs no OIIO. It presents a file as OIIO 2.4 did: part 0; channels
// layer by layer, R G B A Z first within one (image/image_io.hpp); the header attributes under
// OIIO's names (capDate as DateTime, compression as its name, chromaticities and 2-vectors as
// text, oiio:ColorSpace "Linear", oiio:subimages the part count).
#include <cstdint>
#include <memory>
#include <span>
#include <string>

#include "input/image_reader.hpp"

namespace crossray {

// Opens `bytes` (checked by checkImageBytes as OpenEXR) and fills `header`, with the checks
// ImageDecoder's constructor documents; subsampled channels are refused too. Throws
// InputError "<label>: ...".
std::unique_ptr<ImageReader> openExrImage(std::span<const std::uint8_t> bytes,
                                          const CheckedImageBytes& checked,
                                          const std::string& label, const ImageLimits& limits,
                                          ImageHeader& header);

}  // namespace crossray
