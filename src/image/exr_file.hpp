#pragma once
// crossray's EXR files, written through OpenEXR itself (image_io.hpp decides what goes in):
// one scanline part holding the image's channels under their names, the data window at the
// image's frame inside a display window of the full frame, increasing-y line order, Rec.709
// chromaticities, type "scanlineimage", and the given string, int, float and matrix
// attributes: the header OpenImageIO wrote for the same image ("DateTime" is stored as
// OpenEXR's capDate, as OIIO stores it and reads it back).
#include <string>
#include <vector>

#include "image/image.hpp"

namespace crossray {

// OpenEXR's compression methods crossray writes. None, Zip and Piz are lossless; Dwaa is
// lossy (a DCT of 32-line blocks, OpenEXR's default level 45) on the channels OpenEXR
// classifies by name as colour or luminance, R G B Y and any layer's .R .G .B .Y (so albedo,
// and the normal's N.Y too), and lossless on every other channel (A, Z, id, N.X, N.Z).
enum class ExrCompression { None, Zip, Piz, Dwaa };

// The file's bytes. The channels named in `halfChannels` are stored as 16-bit half, the
// others as 32-bit float. `threads` compress the line blocks (0: one per core; 1: the calling
// thread alone); OpenEXR writes the blocks in order, so the bytes do not depend on it.
// Throws InputError for an image without channels, and lets what OpenEXR throws (a
// std::exception) through.
std::vector<unsigned char> encodeExr(const Image& image, ExrCompression compression,
                                     const std::vector<std::string>& halfChannels,
                                     const std::vector<Attribute>& attributes,
                                     const std::vector<MatrixAttribute>& matrices, int threads = 1);

}  // namespace crossray
