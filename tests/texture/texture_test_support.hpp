#pragma once
// Fixture helpers for the texture tests: a fresh folder per test under the build tree
// (build/test-output/texture/<name>), images written there with OIIO, files read back.
#include <gtest/gtest.h>

#include <OpenImageIO/imageio.h>

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <utility>
#include <vector>

#include "texture/texture.hpp"

namespace crossray::test {

inline std::filesystem::path freshTextureDir(const std::string& name) {
  const std::filesystem::path dir =
      std::filesystem::path(CROSSRAY_BINARY_DIR) / "test-output" / "texture" / name;
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

// Writes `pixels` (width * height * channels values of `type`, rows top first) with OIIO;
// the format follows the extension. Fails the calling test if OIIO reports an error.
using Attributes = std::vector<std::pair<std::string, std::string>>;

inline void writeTestImage(const std::filesystem::path& path, int width, int height, int channels,
                           OIIO::TypeDesc type, const void* pixels,
                           const Attributes& attributes = {}) {
  OIIO::ImageSpec spec(width, height, channels, type);
  for (const auto& [name, value] : attributes) spec.attribute(name, value);
  if (channels == 2 || channels == 4) {
    spec.alpha_channel = channels - 1;
    spec.attribute("oiio:UnassociatedAlpha", 1);  // the pixels are not premultiplied
  }
  std::unique_ptr<OIIO::ImageOutput> out = OIIO::ImageOutput::create(path.string());
  ASSERT_TRUE(out) << OIIO::geterror();
  ASSERT_TRUE(out->open(path.string(), spec)) << out->geterror();
  ASSERT_TRUE(out->write_image(type, pixels)) << out->geterror();
  ASSERT_TRUE(out->close()) << out->geterror();
}

inline std::vector<std::uint8_t> readBytes(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

inline void writeBytes(const std::filesystem::path& path, const std::vector<std::uint8_t>& bytes) {
  std::ofstream out(path, std::ios::binary);
  out.write(reinterpret_cast<const char*>(bytes.data()),
            static_cast<std::streamsize>(bytes.size()));
}

// A function of the texel (i, j) that is the same everywhere.
inline auto constant(double v) {
  return [v](int, int) { return v; };
}

// A w x h RGBA texture whose texel (i, j) is (r(i, j), g(i, j), 0, 1).
template <typename F, typename G>
MipChain makeTexture(int w, int h, F r, G g) {
  std::vector<float> rgba(static_cast<std::size_t>(w * h * 4));
  for (int j = 0; j < h; ++j) {
    for (int i = 0; i < w; ++i) {
      float* t = &rgba[static_cast<std::size_t>((j * w + i) * 4)];
      t[0] = static_cast<float>(r(i, j));
      t[1] = static_cast<float>(g(i, j));
      t[2] = 0.0f;
      t[3] = 1.0f;
    }
  }
  return MipChain::build(w, h, std::move(rgba));
}

}  // namespace crossray::test
