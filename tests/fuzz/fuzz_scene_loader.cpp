// libFuzzer target: scene-file text (docs/scene-format.md). InputError is the expected
// rejection; any other exception escapes, and libFuzzer reports it (std::terminate).
// Relative includes and mesh files resolve against the working folder (run-fuzzers runs
// each target in an empty one).
#include <cstddef>
#include <cstdint>
#include <string>

#include "math/errors.hpp"
#include "scene/scene_loader.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    crossray::loadSceneFromString(text, "fuzz.yaml");
  } catch (const crossray::InputError&) {}
  return 0;
}
