// The texture cache: one load per (source, encoding), the visible fallback with a warning,
// strict mode, NaN texels, environment maps, and every corrupt image of the shared corpora.
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <iostream>
#include <map>
#include <thread>

#include "math/errors.hpp"
#include "test_data.hpp"
#include "texture/texture_library.hpp"
#include "texture_test_support.hpp"

namespace crossray {
namespace {

namespace fs = std::filesystem;
using test::freshTextureDir;
using test::writeTestImage;

using test_data::path;

TextureBinding binding(const fs::path& path, TextureEncoding encoding = TextureEncoding::SRGB) {
  TextureBinding b;
  b.source.path = path.string();
  b.source.label = path.filename().string();
  b.encoding = encoding;
  b.where = "scene.yaml:3:7";
  return b;
}

TEST(TextureLibrary, SameBindingLoadsOnce) {
  const fs::path dir = freshTextureDir("library_once");
  const std::uint8_t pixels[] = {128, 128, 128};
  writeTestImage(dir / "a.png", 1, 1, 3, OIIO::TypeUInt8, pixels);
  TextureLibrary library;
  const auto first = library.get(binding(dir / "a.png"));
  TextureBinding again = binding(dir / "a.png");
  again.wrapS = TextureWrap::ClampToEdge;  // sampling state is not part of the image
  again.where = "elsewhere";
  EXPECT_EQ(library.get(again), first);
  const auto linear = library.get(binding(dir / "a.png", TextureEncoding::Linear));
  EXPECT_NE(linear, first);
  EXPECT_FLOAT_EQ(first->texels(0)[0], 0.2158605f);
  EXPECT_FLOAT_EQ(linear->texels(0)[0], 128.0f / 255.0f);
  EXPECT_TRUE(library.warnings().empty());
}

TEST(TextureLibrary, ConcurrentGetsShareOneLoad) {
  const fs::path dir = freshTextureDir("library_threads");
  const std::vector<std::uint8_t> pixels(32 * 32 * 3, 77);
  writeTestImage(dir / "a.png", 32, 32, 3, OIIO::TypeUInt8, pixels.data());
  TextureLibrary library;
  std::vector<std::shared_ptr<const MipChain>> got(8);
  std::vector<std::thread> threads;
  for (std::size_t k = 0; k < got.size(); ++k) {
    threads.emplace_back([&, k] { got[k] = library.get(binding(dir / "a.png")); });
  }
  for (std::thread& t : threads) t.join();
  for (const auto& p : got) EXPECT_EQ(p, got[0]);
  EXPECT_NE(got[0], TextureLibrary::fallbackTexture());
}

TEST(TextureLibrary, FallbackIsAMagentaCheckerboard) {
  const auto f = TextureLibrary::fallbackTexture();
  ASSERT_EQ(f->width(0), 8);
  ASSERT_EQ(f->height(0), 8);
  const auto w = TextureWrap::Repeat;
  EXPECT_EQ(f->texel(0, 0, 0, w, w), Vec4(1, 0, 1, 1));
  EXPECT_EQ(f->texel(0, 1, 0, w, w), Vec4(0, 0, 0, 1));
  EXPECT_EQ(f->texel(0, 0, 1, w, w), Vec4(0, 0, 0, 1));
  EXPECT_EQ(f->texel(0, 7, 7, w, w), Vec4(1, 0, 1, 1));
  EXPECT_EQ(f->texel(1, 0, 0, w, w), Vec4(0.5, 0, 0.5, 1));  // each 2 x 2 holds two of each
  EXPECT_EQ(TextureLibrary::fallbackEnvironment()->face(4).texel(0, 0, 0, w, w), Vec4(1, 0, 1, 1));
}

TEST(TextureLibrary, BadTextureWarnsAndFallsBack) {
  const fs::path dir = freshTextureDir("library_bad");
  TextureLibrary library;
  const auto t = library.get(binding(dir / "missing.png"));
  EXPECT_EQ(t, TextureLibrary::fallbackTexture());
  ASSERT_EQ(library.warnings().size(), 1u);
  const std::string& w = library.warnings()[0];
  EXPECT_EQ(w.rfind("scene.yaml:3:7: texture missing.png not found", 0), 0u) << w;
  EXPECT_EQ(w.substr(w.size() - 20), "; using the fallback") << w;
  // Asked again: the same fallback, no second warning.
  EXPECT_EQ(library.get(binding(dir / "missing.png")), t);
  EXPECT_EQ(library.warnings().size(), 1u);

  TextureLibrary strict(true);
  try {
    strict.get(binding(dir / "missing.png"));
    FAIL() << "strict library accepted a missing texture";
  } catch (const InputError& e) {
    const std::string message = e.what();
    EXPECT_EQ(message.rfind("scene.yaml:3:7: texture missing.png not found", 0), 0u) << message;
  }
  EXPECT_TRUE(strict.warnings().empty());
}

TEST(TextureLibrary, NonFiniteTexelsAreReported) {
  CROSSRAY_NEED_TEST_DATA("exr-test-images/TestImages");
  const fs::path file = path("exr-test-images/TestImages/BrightRingsNanInf.exr");
  const DecodedTexture decoded = decodeTexture(binding(file).source, TextureEncoding::Linear);
  ASSERT_GT(decoded.nanTexels, 0u);
  TextureLibrary library;
  EXPECT_EQ(library.get(binding(file, TextureEncoding::Linear)), TextureLibrary::fallbackTexture());
  ASSERT_EQ(library.warnings().size(), 1u);
  const std::string expected =
      "scene.yaml:3:7: texture BrightRingsNanInf.exr: " + std::to_string(decoded.nanTexels) +
      " NaN and " + std::to_string(decoded.infTexels) + " infinite texels, the first at (" +
      std::to_string(decoded.firstNonFiniteX) + ", " + std::to_string(decoded.firstNonFiniteY) +
      "); using the fallback";
  EXPECT_EQ(library.warnings()[0], expected);
  TextureLibrary strict(true);
  EXPECT_THROW(strict.get(binding(file, TextureEncoding::Linear)), InputError);
}

TEST(TextureLibrary, EnvironmentFromFacesAndEquirect) {
  const fs::path dir = freshTextureDir("library_env");
  std::vector<TextureSource> faces;
  for (int f = 0; f < 6; ++f) {
    const std::uint8_t v = static_cast<std::uint8_t>(40 * f);
    const std::vector<std::uint8_t> pixels(4 * 4, v);
    const fs::path path = dir / ("face" + std::to_string(f) + ".png");
    writeTestImage(path, 4, 4, 1, OIIO::TypeUInt8, pixels.data());
    faces.push_back(binding(path).source);
  }
  TextureLibrary library;
  const auto cube = library.environment(faces, std::nullopt, "scene.yaml:9:3");
  ASSERT_NE(cube, TextureLibrary::fallbackEnvironment());
  EXPECT_EQ(cube->size(), 4);
  // Faces in GL order, sRGB-decoded: face 5 holds 200 / 255.
  EXPECT_FLOAT_EQ(static_cast<float>(cube->sample(Vec3(0, 0, -1), 0.0).r),
                  static_cast<float>(srgbToLinear(200.0 / 255.0)));
  EXPECT_EQ(cube->sample(Vec3(1, 0, 0), 0.0).r, 0.0);
  EXPECT_EQ(library.environment(faces, std::nullopt, "again"), cube);

  // One face of another size: a warning naming it, and the fallback.
  const std::vector<std::uint8_t> big(8 * 8, 0);
  writeTestImage(dir / "big.png", 8, 8, 1, OIIO::TypeUInt8, big.data());
  std::vector<TextureSource> mixed = faces;
  mixed[2] = binding(dir / "big.png").source;
  EXPECT_EQ(library.environment(mixed, std::nullopt, "scene.yaml:9:3"),
            TextureLibrary::fallbackEnvironment());
  ASSERT_EQ(library.warnings().size(), 1u);
  const std::string expected =
      "scene.yaml:9:3: environment cube map +y face is 8 x 8 but the +x face is 4 x 4";
  EXPECT_EQ(library.warnings()[0].rfind(expected, 0), 0u) << library.warnings()[0];

  const std::vector<std::uint8_t> wide(16 * 8 * 3, 255);
  writeTestImage(dir / "sky.png", 16, 8, 3, OIIO::TypeUInt8, wide.data());
  const auto sky = library.environment({}, binding(dir / "sky.png").source, "scene.yaml:12:3");
  EXPECT_EQ(sky->size(), 4);
  EXPECT_FLOAT_EQ(static_cast<float>(sky->sample(Vec3(0.3, 0.9, 0.1), 1.0).g), 1.0f);

  EXPECT_THROW(library.environment({}, std::nullopt, "x"), InputError);
  EXPECT_THROW(library.environment(faces, binding(dir / "sky.png").source, "x"), InputError);
  EXPECT_THROW(library.environment({faces[0]}, std::nullopt, "x"), InputError);
}

// OpenEXR's test images and their JPEG previews are valid: each decodes, except the two
// that hold NaN or infinite texels on purpose (BrightRingsNanInf.exr; AllHalfValues.exr holds
// every half value, infinities and NaNs included).
TEST(TextureLibrary, ValidTestImagesDecode) {
  CROSSRAY_NEED_TEST_DATA("exr-test-images/TestImages");
  TextureLibrary library;
  int images = 0;
  for (const auto& entry : fs::directory_iterator(path("exr-test-images/TestImages"))) {
    const std::string ext = entry.path().extension().string();
    if (ext != ".exr" && ext != ".jpg") continue;
    ++images;
    const auto texture = library.get(binding(entry.path()));
    const std::string name = entry.path().filename().string();
    const bool nonFinite = name == "BrightRingsNanInf.exr" || name == "AllHalfValues.exr";
    EXPECT_EQ(texture == TextureLibrary::fallbackTexture(), nonFinite) << name;
  }
  EXPECT_EQ(images, 21);  // 11 OpenEXR files, 10 JPEG previews
  ASSERT_EQ(library.warnings().size(), 2u);
  for (const std::string& w : library.warnings()) {
    EXPECT_NE(w.find(" NaN and "), std::string::npos) << w;
  }
}

// Every file of the corrupt-image corpora (OIIO's test suite, OpenEXR's damaged images):
// each gives a texture or a warning with the fallback, and strict mode an InputError exactly
// when the lenient one warned. A crash or abort here ends the test binary.
TEST(TextureLibrary, CorruptImagesNeverCrash) {
  CROSSRAY_NEED_TEST_DATA("corrupt-images/oiio");
  CROSSRAY_NEED_TEST_DATA("corrupt-images/openexr-damaged/Damaged");
  const fs::path roots[] = {path("corrupt-images/oiio"),
                            path("corrupt-images/openexr-damaged/Damaged")};
  std::vector<fs::path> files;
  for (const fs::path& root : roots) {
    ASSERT_TRUE(fs::is_directory(root)) << root;
    for (const auto& entry : fs::recursive_directory_iterator(root)) {
      if (entry.is_regular_file()) files.push_back(entry.path());
    }
  }
  std::sort(files.begin(), files.end());
  ASSERT_GT(files.size(), 250u);

  TextureLibrary lenient;
  TextureLibrary strict(true);
  std::map<std::string, std::string> refused;  // file name -> warning
  int decoded = 0;
  const bool print = std::getenv("CROSSRAY_PRINT_CORPUS") != nullptr;
  for (const fs::path& file : files) {
    const auto start = std::chrono::steady_clock::now();
    const std::size_t before = lenient.warnings().size();
    const auto texture = lenient.get(binding(file));
    const bool warned = lenient.warnings().size() == before + 1;
    EXPECT_EQ(warned, texture == TextureLibrary::fallbackTexture()) << file;
    EXPECT_LE(lenient.warnings().size(), before + 1) << file;
    if (warned) {
      refused[file.filename().string()] = lenient.warnings().back();
      EXPECT_THROW(strict.get(binding(file)), InputError) << file;
    } else {
      ++decoded;
      EXPECT_NO_THROW(strict.get(binding(file))) << file;
      EXPECT_GT(texture->width(0), 0);
    }
    if (print) {
      const std::chrono::duration<double> seconds = std::chrono::steady_clock::now() - start;
      std::cout << "[ corpus   ] " << seconds.count() << " s " << file.filename().string() << "\n";
    }
  }
  auto refusedFor = [&](const std::string& name) {
    const auto found = refused.find(name);
    return found == refused.end() ? std::string("(decoded)") : found->second;
  };
  auto mentions = [&](const std::string& name, const std::string& part) {
    return refusedFor(name).find(part) != std::string::npos;
  };
  // What crashes OIIO 2.4.7 is refused by the header checks, with the reason.
  EXPECT_TRUE(mentions("crash-cmyk-e12b.tif", "separated (CMYK)"))
      << refusedFor("crash-cmyk-e12b.tif");
  EXPECT_TRUE(mentions("crash-rawstrip-offset-past-eof.tif", "lies outside the file"))
      << refusedFor("crash-rawstrip-offset-past-eof.tif");
  EXPECT_TRUE(mentions("palette32bit-corrupt.bmp", "BMP compression 1 with 32 bits per pixel"))
      << refusedFor("palette32bit-corrupt.bmp");
  EXPECT_TRUE(mentions("crash-20250423.tga", "8-bit indices")) << refusedFor("crash-20250423.tga");
  EXPECT_TRUE(mentions("bomb-progressive-65500x65500.jpg", "65500 x 65500, over the limit"))
      << refusedFor("bomb-progressive-65500x65500.jpg");
  EXPECT_TRUE(mentions("bomb.png", "46340 x 46340, over the limit")) << refusedFor("bomb.png");
  EXPECT_TRUE(mentions("crash_4163.gif", "GIF is not a supported image format"));
  EXPECT_TRUE(mentions("crash-8a15.psd", "Photoshop PSD is not a supported"));
  // The JPEGs whose ICC profiles crash OIIO 2.4.7 in open() get through it once the profile
  // is removed; their entropy-coded data is damaged too, which libjpeg reports.
  EXPECT_TRUE(
      mentions("corrupt-icc-4551.jpg", "JPEG pixels unreadable: JPEG error: Corrupt JPEG data"))
      << refusedFor("corrupt-icc-4551.jpg");
  EXPECT_TRUE(mentions("corrupt-icc-4552.jpg", "JPEG pixels unreadable: JPEG error: Premature end"))
      << refusedFor("corrupt-icc-4552.jpg");
  // Damaged metadata alone does not cost the texture: it is removed before decoding.
  EXPECT_EQ(refusedFor("corrupt-exif.jpg"), "(decoded)");
  EXPECT_EQ(refusedFor("corrupt-exif-1626.jpg"), "(decoded)");
  if (print) {
    for (const auto& [name, why] : refused) std::cout << why << "\n";
  }
  std::cout << "[ corpus   ] " << files.size() << " files: " << decoded << " decoded, "
            << refused.size() << " refused\n";
}

}  // namespace
}  // namespace crossray
