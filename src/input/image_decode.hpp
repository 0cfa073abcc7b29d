#pragma once
// The one way crossray decodes an image it did not write, OpenEXR files through OpenEXR
// (exr_decode.hpp), the other formats through OpenImageIO (which stays out of this layer: its
// readers are in a run-time module, image_reader.hpp): from bytes
// checkImageBytes has accepted, through the reader of the format those bytes are (never another
// one), with every size OIIO reports held against the same ImageLimits before a pixel is decoded.
// Textures (texture/texture_image.hpp) and readImage (image/image_io.hpp) both decode this way.
#include <array>
#include <cstdint>
#include <functional>
#include <memory>
#include <span>
#include <string>
#include <utility>
#include <variant>
#include <vector>

#include "input/image_format.hpp"

namespace crossray {

class ImageReader;  // image_reader.hpp

// What the file's header says, as OIIO reads it (subimage 0, MIP level 0).
struct ImageHeader {
  int width = 0;  // of the data window
  int height = 0;
  int channels = 0;
  int x = 0;  // the data window's corner, absolute
  int y = 0;
  int fullX = 0;  // the display window
  int fullY = 0;
  int fullWidth = 0;
  int fullHeight = 0;
  std::vector<std::string> channelNames;  // OIIO's order; a name may be empty
  // The header's other attributes: strings, ints and floats as they are, any other type as
  // text.
  std::vector<std::pair<std::string, std::variant<std::string, int, float>>> attributes;
  // OpenEXR files only (empty for other formats): each channel's stored type, "half", "float"
  // or "uint", in channelNames' order, and the M44f attributes exactly under the header's own
  // names (attributes holds them as text, under OIIO's), their 16 numbers row by row.
  std::vector<std::string> channelTypes;
  std::vector<std::pair<std::string, std::array<float, 16>>> matrices;
};

// How the values of a file's channels are stored: UInt8, UInt16, another integer type, or
// floating point (half, float, double) or a mix of types.
enum class StoredSamples { UInt8, UInt16, OtherInteger, Float };

// The type read() converts the values to (integers as value / max when read as Float).
enum class SampleType { UInt8, UInt16, Float };

class ImageDecoder {
 public:
  // Opens the image in `input` (or in checked.rewritten when that is set) with the reader of
  // checked.format. Throws InputError "<label>: ..." when OIIO cannot read the header, for a
  // deep or volume image, when the size OIIO reports (as RGBA float, and in the file's own
  // types; a tile likewise) exceeds `limits`, or when it differs from the size checkImageBytes
  // found, and RenderError when the module of OIIO readers cannot be loaded. The bytes must
  // outlive the decoder.
  ImageDecoder(std::span<const std::uint8_t> input, const CheckedImageBytes& checked,
               const std::string& label, const ImageLimits& limits);
  ~ImageDecoder();
  ImageDecoder(const ImageDecoder&) = delete;
  ImageDecoder& operator=(const ImageDecoder&) = delete;

  const ImageHeader& header() const { return header_; }
  // How channels [0, channels) are stored (Float when their types differ).
  StoredSamples storedSamples(int channels) const;
  // Decodes channels [0, channels) of every pixel, interleaved in row order, into `out`
  // (width * height * channels values of `type`), and closes the file. Throws InputError
  // "<label>: <format> pixels unreadable: <OIIO's reason>".
  void read(int channels, SampleType type, void* out);

 private:
  std::unique_ptr<ImageReader> reader_;
  ImageHeader header_;
};

// Runs `decode`, turning what OIIO and the libraries under it throw (std::bad_alloc,
// std::length_error for absurd headers, OpenEXR's exceptions, anything else) into an
// InputError "<label>: ..."; an InputError passes unchanged, and so does a RenderError (the
// decoder module cannot be loaded).
void guardDecoding(const std::string& label, const std::function<void()>& decode);

}  // namespace crossray
