// libFuzzer target: an image file as `crossray diff` reads it (readImage: OpenEXR, PNG, JPEG,
// Radiance HDR, chosen by the bytes). InputError is the expected rejection; any other
// exception escapes to libFuzzer.
#include <cstddef>
#include <cstdint>

#include "fuzz_support.hpp"
#include "image/image_io.hpp"
#include "math/errors.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string path = crossray::fuzz::writeInputFile("input", data, size);
  try {
    crossray::readImage(path);
  } catch (const crossray::InputError&) {}
  return 0;
}
