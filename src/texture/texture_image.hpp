#pragma once
// Decoding a texture's image file or embedded bytes into RGBA float texels, through the input
// layer's one safe OpenImageIO read (input/image_decode.hpp): the format is chosen from the
// bytes, the header is checked against TextureLimits before a single pixel is decoded, and
// every failure (OIIO's error state, its exceptions, std::bad_alloc) becomes an InputError.
#include <cstddef>
#include <cstdint>
#include <vector>

#include "input/image_format.hpp"
#include "texture/texture_desc.hpp"

namespace crossray {

// A texture's limits are those of any image crossray reads (input/image_format.hpp).
using TextureLimits = ImageLimits;

struct DecodedTexture {
  int width = 0;
  int height = 0;
  int channels = 0;  // as stored in the file
  // width * height * 4 floats, row 0 = the file's first row. 1 channel -> (v, v, v, 1),
  // 2 -> (v, v, v, a), 3 -> (r, g, b, 1), 4 or more -> the first four.
  std::vector<float> rgba;
  std::size_t nanTexels = 0;  // texels with a NaN in any channel
  std::size_t infTexels = 0;  // texels with an infinity in any channel (and no NaN)
  // The first texel (in row order) with a NaN or infinity; -1 when there is none.
  int firstNonFiniteX = -1;
  int firstNonFiniteY = -1;
};

// Decodes subimage 0, MIP level 0 of `source` (its file, or its bytes when set). Accepted
// formats, recognized from the first bytes: PNG, JPEG, OpenEXR, Radiance HDR, TIFF, BMP, TGA
// (input/image_format.hpp lists what each must satisfy). With TextureEncoding::SRGB the
// colour channels of integer files (8 and 16 bits) are converted with the IEC 61966-2-1
// curve; float files (OpenEXR, HDR, float TIFF) are linear already and left as they are, and
// alpha is never converted. Linear leaves every value as stored (integers as value / max).
// NaN and infinite texels are counted, not changed. Throws InputError whose message starts
// with the source's label (its path when the label is empty).
DecodedTexture decodeTexture(const TextureSource& source, TextureEncoding encoding,
                             const TextureLimits& limits = {});

// The IEC 61966-2-1 decoding curve: c / 12.92 for c <= 0.04045, else ((c + 0.055) / 1.055)^2.4.
double srgbToLinear(double c);

}  // namespace crossray
