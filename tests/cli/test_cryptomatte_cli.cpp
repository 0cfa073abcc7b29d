// The object ids of trace and raster images made usable without the scene file: the
// crossray:idManifest header of the id layer and the opt-in Cryptomatte layers (--aov
// cryptomatte), read back from the files, through crop and merge, and by oiiotool.
#include <gtest/gtest.h>

#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "cli/cli_test_support.hpp"
#include "image/cryptomatte.hpp"
#include "image/image.hpp"
#include "image/image_io.hpp"

namespace crossray {
namespace {

namespace fs = std::filesystem;

using cli_test::CommandResult;

class CryptomatteCliTest : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = cli_test::freshOutputDir("cli-cryptomatte", info->name());
    // A 12 x 8 film: an unnamed sphere in front of a named box, half of the frame empty.
    std::ofstream(dir_ / "scene.yaml")
        << "camera:\n  eye: [0, 0, 6]\n  look_at: [0, 0, 0]\n  horizontal_fov: 40\n"
           "film:\n  width: 12\n  height: 8\n  spp: 4\n"
           "lights:\n  - type: point\n    position: [0, 3, 6]\n"
           "objects:\n  - shape: sphere\n    radius: 0.9\n"
           "    transform: [{translate: [-0.6, 0, 1]}]\n"
           "  - name: box\n    shape: box\n    size: [1.6, 1.6, 1.6]\n"
           "    transform: [{translate: [0.5, 0, 0]}]\n";
  }
  CommandResult crossray(const std::string& args) {
    return cli_test::runCrossray(args, dir_, dir_);
  }
  Image render(const std::string& args, const std::string& file) {
    const CommandResult r = crossray(args + " --quiet -o " + file);
    EXPECT_EQ(r.exitCode, 0) << r.err;
    return readImage((dir_ / file).string());
  }
  fs::path dir_;
};

std::string text(const Image& image, const std::string& name) {
  const Attribute* a = image.findAttribute(name);
  EXPECT_NE(a, nullptr) << name;
  return a && std::holds_alternative<std::string>(a->value) ? std::get<std::string>(a->value) : "";
}

const std::vector<float>& values(const Image& image, const std::string& channel) {
  static const std::vector<float> none;
  const ImageChannel* c = image.findChannel(channel);
  EXPECT_NE(c, nullptr) << channel;
  return c ? c->values : none;
}

float idOf(const std::string& name) { return cryptomatteFloat(murmurHash3_32(name)); }

bool sameBits(float a, float b) { return std::memcmp(&a, &b, sizeof a) == 0; }

const std::vector<std::string> kCryptoChannels = {
    "CryptoObject00.R", "CryptoObject00.G", "CryptoObject00.B", "CryptoObject00.A",
    "CryptoObject01.R", "CryptoObject01.G", "CryptoObject01.B", "CryptoObject01.A",
    "CryptoObject02.R", "CryptoObject02.G", "CryptoObject02.B", "CryptoObject02.A"};

TEST_F(CryptomatteCliTest, TheIdManifestOfAShippedSceneNamesEveryObjectById) {
  const fs::path scene = fs::path(CROSSRAY_SOURCE_DIR) / "scenes" / "three_spheres.yaml";
  std::string args = "'";
  args.append(scene.string()).append("' --width 16 --height 12");
  const char* expected = R"({"1":"floor","2":"clay ball","3":"mirror ball","4":"glass ball"})";
  EXPECT_EQ(
      text(render("trace " + args + " --spp 1 --max-depth 0", "trace.exr"), "crossray:idManifest"),
      expected);
  EXPECT_EQ(text(render("raster " + args, "raster.exr"), "crossray:idManifest"), expected);
}

TEST_F(CryptomatteCliTest, UnnamedObjectsAreNamedByTheirExportLabel) {
  const Image image = render("trace scene.yaml --aov id", "ids.exr");
  EXPECT_EQ(text(image, "crossray:idManifest"), R"j({"1":"object 1 (sphere)","2":"box"})j");
  // Without the id layer there is no manifest; the default images have no Cryptomatte.
  EXPECT_EQ(
      render("trace scene.yaml --aov depth", "depth.exr").findAttribute("crossray:idManifest"),
      nullptr);
  for (const Attribute& a : image.attributes) EXPECT_NE(a.name.rfind("cryptomatte/", 0), 0u);
  EXPECT_EQ(image.findChannel("CryptoObject00.R"), nullptr);
}

TEST_F(CryptomatteCliTest, APngAloneIsThePngBesideAnExrItsManifestIncluded) {
  // With display images only, the layers they drop are not built; the manifest stays.
  const Image alone = render("trace scene.yaml --aov all,cryptomatte", "alone.png");
  const CommandResult r =
      crossray("trace scene.yaml --aov all,cryptomatte --quiet -o beside.png -o beside.exr");
  ASSERT_EQ(r.exitCode, 0) << r.err;
  const Image beside = readImage((dir_ / "beside.png").string());
  const Image exr = readImage((dir_ / "beside.exr").string());
  const char* manifest = R"j({"1":"object 1 (sphere)","2":"box"})j";
  EXPECT_EQ(text(alone, "crossray:idManifest"), manifest);
  EXPECT_EQ(text(beside, "crossray:idManifest"), manifest);
  ASSERT_EQ(alone.channels().size(), beside.channels().size());
  for (const ImageChannel& c : alone.channels()) EXPECT_EQ(c.values, values(beside, c.name));
  for (const char* layer : {"Z", "N.X", "albedo.R", "id", "CryptoObject00.R"})
    EXPECT_NE(exr.findChannel(layer), nullptr) << layer;
}

TEST_F(CryptomatteCliTest, TraceWritesTheHeaderAndRanksWhoseCoverageAddsUpToAlpha) {
  const Image image = render("trace scene.yaml --aov all,cryptomatte", "crypto.exr");
  for (const char* layer : {"Z", "N.X", "albedo.R", "id"})
    EXPECT_NE(image.findChannel(layer), nullptr);
  EXPECT_EQ(text(image, "cryptomatte/3ae39a5/name"), "CryptoObject");
  EXPECT_EQ(text(image, "cryptomatte/3ae39a5/hash"), "MurmurHash3_32");
  EXPECT_EQ(text(image, "cryptomatte/3ae39a5/conversion"), "uint32_to_float32");
  const nlohmann::json manifest =
      nlohmann::json::parse(text(image, "cryptomatte/3ae39a5/manifest"));
  EXPECT_EQ(manifest,
            nlohmann::json({{"object 1 (sphere)", cryptomatteHex(idOf("object 1 (sphere)"))},
                            {"box", cryptomatteHex(idOf("box"))}}));
  const std::vector<float>& alpha = values(image, "A");
  int edges = 0;
  for (std::size_t i = 0; i < alpha.size(); ++i) {
    float sum = 0.0f;
    for (std::size_t c = 0; c < kCryptoChannels.size(); c += 2) {
      const float id = values(image, kCryptoChannels[c])[i];
      const float coverage = values(image, kCryptoChannels[c + 1])[i];
      EXPECT_TRUE(id == 0.0f || sameBits(id, idOf("box")) ||
                  sameBits(id, idOf("object 1 (sphere)")))
          << i;
      sum += coverage;
    }
    // 4 samples: every coverage a multiple of 1/4, so the sum is exact, as is A (hits / 4).
    EXPECT_EQ(sum, alpha[i]) << i;
    const float first = values(image, "CryptoObject00.G")[i];
    if (first > 0.0f && first < 1.0f) ++edges;
  }
  EXPECT_GT(edges, 0);  // the edges are covered in part, so the ranks are not the id layer's
}

TEST_F(CryptomatteCliTest, OneSampleRanksTheIdLayersObjectInBothPipelines) {
  for (const std::string command : {"trace scene.yaml --spp 1", "raster scene.yaml"}) {
    const Image image = render(command + " --aov id,cryptomatte", "one.exr");
    const std::vector<float>& id = values(image, "id");
    const std::vector<std::string> names = {"object 1 (sphere)", "box"};
    int hits = 0;
    for (std::size_t i = 0; i < id.size(); ++i) {
      const float expected = id[i] == 0.0f ? 0.0f : idOf(names[std::size_t(id[i]) - 1]);
      EXPECT_TRUE(sameBits(values(image, "CryptoObject00.R")[i], expected)) << command << i;
      EXPECT_EQ(values(image, "CryptoObject00.G")[i], id[i] == 0.0f ? 0.0f : 1.0f) << command;
      EXPECT_EQ(values(image, "CryptoObject00.A")[i], 0.0f) << command;
      hits += id[i] != 0.0f;
    }
    EXPECT_GT(hits, 0) << command;
  }
}

bool sameChannels(const Image& a, const Image& b) {
  for (const std::string& name : kCryptoChannels) {
    const std::vector<float>& x = values(a, name);
    const std::vector<float>& y = values(b, name);
    if (x.size() != y.size() || std::memcmp(x.data(), y.data(), x.size() * sizeof(float)) != 0) {
      return false;
    }
  }
  return true;
}

TEST_F(CryptomatteCliTest, TheSameForAnyThreadCountAndTileSize) {
  const Image one = render("trace scene.yaml --aov cryptomatte --threads 1 --tile-size 3", "a.exr");
  const Image two = render("trace scene.yaml --aov cryptomatte --threads 2 --tile-size 5", "b.exr");
  EXPECT_TRUE(sameChannels(one, two));
}

TEST_F(CryptomatteCliTest, MergedCropsKeepTheManifestAndTheChannels) {
  const Image full = render("trace scene.yaml --aov id,cryptomatte", "full.exr");
  render("trace scene.yaml --aov id,cryptomatte --crop 0,0,12,3", "top.exr");
  render("trace scene.yaml --aov id,cryptomatte --crop 0,3,12,8", "bottom.exr");
  const CommandResult r = crossray("merge top.exr bottom.exr -o merged.exr");
  ASSERT_EQ(r.exitCode, 0) << r.err;
  const Image merged = readImage((dir_ / "merged.exr").string());
  EXPECT_TRUE(sameChannels(full, merged));
  for (const char* name :
       {"cryptomatte/3ae39a5/name", "cryptomatte/3ae39a5/hash", "cryptomatte/3ae39a5/conversion",
        "cryptomatte/3ae39a5/manifest", "crossray:idManifest"}) {
    EXPECT_EQ(text(merged, name), text(full, name)) << name;
  }
}

TEST_F(CryptomatteCliTest, DwaaIsRefusedAndTheHelpNamesTheLayer) {
  for (const char* command : {"trace", "raster"}) {
    const CommandResult r = crossray(std::string(command) +
                                     " scene.yaml --aov cryptomatte --compression dwaa -o x.exr");
    EXPECT_EQ(r.exitCode, 1) << r.err;
    EXPECT_NE(r.err.find("--compression dwaa is lossy on the CryptoObject"), std::string::npos)
        << r.err;
    EXPECT_FALSE(fs::exists(dir_ / "x.exr"));
    const CommandResult help = crossray(std::string(command) + " --help");
    EXPECT_NE(help.out.find("depth,normal,albedo,id,cryptomatte"), std::string::npos) << help.out;
  }
  const CommandResult bad = crossray("trace scene.yaml --aov crypto -o x.exr");
  EXPECT_EQ(bad.exitCode, 1);
  EXPECT_NE(bad.err.find("(depth, normal, albedo, id, cryptomatte, all, none)"), std::string::npos)
      << bad.err;
}

TEST_F(CryptomatteCliTest, OiiotoolListsTheCryptomatteHeaderAndLayers) {
  if (std::system("command -v oiiotool >/dev/null 2>&1") != 0) {
    if (const char* ci = std::getenv("CI"); ci && std::string(ci) == "true") {
      FAIL() << "oiiotool not installed (tools/install-deps installs it)";
    }
    GTEST_SKIP() << "oiiotool not installed (tools/install-deps installs it)";
  }
  render("trace scene.yaml --aov id,cryptomatte", "crypto.exr");
  const std::string command =
      "cd '" + dir_.string() + "' && oiiotool --info -v crypto.exr > info.txt 2>&1";
  ASSERT_EQ(std::system(command.c_str()), 0);
  const std::string info = cli_test::slurp(dir_ / "info.txt");
  for (const char* expected :
       {"cryptomatte/3ae39a5/name: \"CryptoObject\"",
        "cryptomatte/3ae39a5/hash: \"MurmurHash3_32\"",
        "cryptomatte/3ae39a5/conversion: \"uint32_to_float32\"", "cryptomatte/3ae39a5/manifest:",
        "crossray:idManifest:", "CryptoObject00.R", "CryptoObject02.A"}) {
    EXPECT_NE(info.find(expected), std::string::npos) << expected << "\n" << info;
  }
}

}  // namespace
}  // namespace crossray
