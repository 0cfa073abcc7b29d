// libFuzzer target: a glTF 2.0 file, .gltf (JSON) when it starts with '{' or JSON
// whitespace, else .glb, as the only file of its folder. InputError is the expected
// rejection; any other exception escapes to libFuzzer.
#include <cstddef>
#include <cstdint>

#include "fuzz_support.hpp"
#include "math/errors.hpp"
#include "scene/gltf_loader.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const bool json = size > 0 && (data[0] == '{' || data[0] == ' ' || data[0] == '\t' ||
                                 data[0] == '\n' || data[0] == '\r');
  const std::string path =
      crossray::fuzz::writeInputFile(json ? "input.gltf" : "input.glb", data, size);
  try {
    crossray::loadGltf(path);
  } catch (const crossray::InputError&) {}
  return 0;
}
