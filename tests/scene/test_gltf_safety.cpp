// What the glTF loader refuses, and that the refusal names the file, the object and the value.
#include <gtest/gtest.h>
#include <sys/stat.h>

#include <cmath>
#include <fstream>
#include <iostream>
#include <iterator>
#include <limits>
#include <random>
#include <string>

#include "scene/gltf_loader.hpp"
#include "scene/gltf_test_support.hpp"
#include "test_data.hpp"

namespace crossray {
namespace {

using namespace gltf_test;

// A one-triangle model: its buffer (36 bytes of float positions) at `uri`.
std::string triangle(const std::string& uri, const std::string& byteLength = "36") {
  return R"({"asset": {"version": "2.0"}, "scenes": [{"nodes": [0]}], "nodes": [{"mesh": 0}],
  "meshes": [{"primitives": [{"attributes": {"POSITION": 0}}]}],
  "buffers": [{"uri": ")" +
         uri + R"(", "byteLength": )" + byteLength + R"(}],
  "bufferViews": [{"buffer": 0, "byteLength": 36}],
  "accessors": [{"bufferView": 0, "componentType": 5126, "count": 3, "type": "VEC3",
                 "min": [0, 0, 0], "max": [1, 1, 0]}]})";
}

std::string positions() {
  Buffer b;
  b.add(std::vector<float>{0, 0, 0, 1, 0, 0, 0, 1, 0});
  return std::string(b.bytes.begin(), b.bytes.end());
}

// dir/secret.bin (a valid buffer, outside the asset's folder) and dir/asset/ for the model.
struct Layout {
  fs::path dir, asset;
  explicit Layout(const std::string& name) : dir(freshDir(name)), asset(dir / "asset") {
    fs::create_directories(asset);
    writeFile(dir / "secret.bin", positions());
  }
  std::string model(const std::string& json) const {
    const fs::path path = asset / "model.gltf";
    writeFile(path, json);
    return path.string();
  }
};

void expectRefused(const std::string& path, const std::string& says,
                   const GltfOptions& options = {}) {
  const std::string message = errorOf([&] { loadGltf(path, options); });
  EXPECT_EQ(message.rfind(path + ": ", 0), 0u) << message;  // names the file first
  EXPECT_TRUE(contains(message, says)) << message;
}

TEST(GltfSafety, RefusesParentSegments) {
  const Layout l("parent-segments");
  expectRefused(l.model(triangle("../secret.bin")),
                "buffer 0: uri '../secret.bin' has a '..' segment");
  expectRefused(l.model(triangle("sub/../../secret.bin")),
                "uri 'sub/../../secret.bin' has a '..' segment");
}

TEST(GltfSafety, RefusesPercentEncodedParentSegments) {
  const Layout l("percent-parent");
  expectRefused(l.model(triangle("%2e%2e/secret.bin")),
                "uri '%2e%2e/secret.bin' has a '..' segment");
  expectRefused(l.model(triangle("%2E%2E%2Fsecret.bin")),
                "uri '%2E%2E%2Fsecret.bin' has a '..' segment");
}

TEST(GltfSafety, RefusesAbsolutePathsAndBackslashes) {
  const Layout l("absolute");
  expectRefused(l.model(triangle("/etc/passwd")), "uri '/etc/passwd' is an absolute path");
  expectRefused(l.model(triangle("%2Fetc%2Fpasswd")), "uri '%2Fetc%2Fpasswd' is an absolute path");
  expectRefused(l.model(triangle("..\\\\secret.bin")), "contains a backslash");
  expectRefused(l.model(triangle("%5C..%5Csecret.bin")), "decodes to a backslash");
  expectRefused(l.model(triangle("a%00b.bin")), "decodes to a NUL byte");
  expectRefused(l.model(triangle("a%zzb.bin")), "bad percent escape at character 2");
}

TEST(GltfSafety, RefusesSymbolicLinksLeadingOutOfTheFolder) {
  const Layout l("symlink");
  fs::create_symlink(l.dir / "secret.bin", l.asset / "link.bin");
  expectRefused(l.model(triangle("link.bin")), "is outside the asset's folder");
  // A link that stays inside is followed.
  writeFile(l.asset / "real.bin", positions());
  fs::create_symlink(l.asset / "real.bin", l.asset / "inner.bin");
  EXPECT_EQ(loadGltf(l.model(triangle("inner.bin"))).objects.size(), 1u);
}

TEST(GltfSafety, RefusesFifosWithoutOpeningThem) {
  const Layout l("fifo");
  ASSERT_EQ(mkfifo((l.asset / "fifo.bin").c_str(), 0600), 0);
  // Opening the FIFO for reading would block this test forever.
  expectRefused(l.model(triangle("fifo.bin")), "fifo.bin is not a regular file");
  expectRefused(l.model(triangle("missing.bin")), "missing.bin does not exist");
}

TEST(GltfSafety, DoesNotReadOtherSchemes) {
  const Layout l("schemes");
  // Valid glTF that crossray does not fetch: the geometry is skipped with a warning.
  const GltfAsset a = loadGltf(l.model(triangle("file:///etc/passwd")));
  EXPECT_TRUE(a.objects.empty());
  bool said = false;
  for (const std::string& w : a.warnings)
    said = said || contains(w, "uri 'file:///etc/passwd' is not read");
  EXPECT_TRUE(said);
}

TEST(GltfSafety, RefusesBuffersBeyondTheBudget) {
  const Layout l("budget");
  // 2^40 bytes: refused from the JSON, before tinygltf could try to allocate it.
  expectRefused(l.model(triangle(Buffer{}.dataUri(), "1099511627776")),
                "/buffers/0/byteLength: integer 1099511627776 is too large");
  // Within 32 bits but over the byte budget.
  Buffer large;
  large.add(std::vector<std::uint8_t>(2000, 7));
  GltfOptions small;
  small.maxTotalBytes = 4000;  // the JSON (about 3.1 kB) fits, the buffer too, not both
  expectRefused(l.model(triangle(large.dataUri(), "2000")),
                "buffer 0: byteLength 2000 would bring the bytes read to", small);
  expectRefused(l.model(triangle(large.dataUri(), "2000")), "more than the budget of 4000 bytes",
                small);
  // A buffer file larger than the per-file limit (the JSON itself is below it).
  writeFile(l.asset / "big.bin", std::string(4000, '\0'));
  GltfOptions tiny;
  tiny.maxFileBytes = 1000;
  expectRefused(l.model(triangle("big.bin", "4000")),
                "uri 'big.bin' is 4000 bytes, more than the limit of 1000", tiny);
}

TEST(GltfSafety, RefusesTheTinygltfAllocationBomb) {
  // 56 bytes that make tinygltf 2.7 read its folder as a file of the size of a directory.
  CROSSRAY_NEED_TEST_DATA("tinygltf-models/tests/issue-416.gltf");
  const std::string path = test_data::path("tinygltf-models/tests/issue-416.gltf").string();
  expectRefused(path, "image 0: uri '%!QAAAQAAA5' has a bad percent escape at character 1");
}

TEST(GltfSafety, RefusesDeepJson) {
  const Layout l("deep");
  std::string deep = R"({"asset": {"version": "2.0"}, "extras": )";
  deep += std::string(100, '[') + std::string(100, ']') + "}";
  expectRefused(l.model(deep), "the JSON nests deeper than 64 levels");
}

TEST(GltfSafety, RefusesBrokenGlbContainers) {
  const fs::path dir = freshDir("glb");
  const std::string good = glb(R"({"asset": {"version": "2.0"}})", {});
  const auto write = [&](const std::string& name, const std::string& bytes) {
    writeFile(dir / name, bytes);
    return (dir / name).string();
  };
  expectRefused(write("short.glb", "glTF"),
                "GLB: the file is 4 bytes, too short for the 12-byte header");
  expectRefused(write("magic.glb", "gltf" + good.substr(4)), "GLB: no 'glTF' magic");
  std::string longer = good;
  longer[8] = char(longer[8] + 4);  // the header claims 4 more bytes than the file has
  expectRefused(write("length.glb", longer), "GLB: the header says");
  std::string chunk = good;
  chunk[12] = char(chunk[12] + 8);  // the JSON chunk runs past the end
  expectRefused(write("chunk.glb", chunk), "chunk 0: length");
  expectRefused(write("bom.glb", glb("\xEF\xBB\xBF{\"asset\": {\"version\": \"2.0\"}}", {})),
                "byte order mark");
  EXPECT_TRUE(loadGltf(write("good.glb", good)).objects.empty());
}

TEST(GltfSafety, RefusesNodeCyclesAndSecondParents) {
  const Layout l("nodes");
  const std::string head = R"({"asset": {"version": "2.0"}, "nodes": )";
  expectRefused(l.model(head + R"([{"children": [1]}, {"children": [2]}, {"children": [1]}]})"),
                "node 1: has two parents, node 0 and node 2");
  expectRefused(l.model(head + R"([{}, {"children": [2]}, {"children": [1]}]})"),
                "node 1: is in a cycle of children");
  expectRefused(l.model(head + R"([{"children": [0]}]})"), "node 0: is its own child");
  expectRefused(l.model(head + R"([{"children": [1, 1]}, {}]})"), "node 0: lists child 1 twice");
  expectRefused(l.model(head + R"([{"children": [4]}]})"),
                "node 0: child 4 does not exist (the file has 1 node)");
  expectRefused(l.model(head + R"([{"children": [1]}, {}], "scenes": [{"nodes": [1]}]})"),
                "scene 0: node 1 is a child of node 0 and cannot be a root");
}

std::string replaced(std::string text, const std::string& from, const std::string& to) {
  const std::size_t at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  return at == std::string::npos ? text : text.replace(at, from.size(), to);
}

// A triangle model with its data embedded and one part of the JSON replaced.
std::string embeddedTriangle(const std::string& indices, const std::string& accessors,
                             const std::string& extra = "") {
  Buffer b;
  b.add(std::vector<float>{0, 0, 0, 1, 0, 0, 0, 1, 0});
  b.add(std::vector<std::uint8_t>{0, 1, 5, 0});
  return R"({"asset": {"version": "2.0"}, "scenes": [{"nodes": [0]}], "nodes": [{"mesh": 0}],
  "meshes": [{"primitives": [{"attributes": {"POSITION": 0})" +
         indices + R"(}]}],
  "buffers": [)" +
         b.embedded() + R"(],
  "bufferViews": [{"buffer": 0, "byteLength": 36}, {"buffer": 0, "byteOffset": 36, "byteLength": 4}],
  "accessors": [)" +
         accessors + "]" + extra + "}";
}

const std::string kPositions =
    R"({"bufferView": 0, "componentType": 5126, "count": 3, "type": "VEC3", "min": [0, 0, 0], "max": [1, 1, 0]})";

TEST(GltfSafety, RefusesOutOfRangeData) {
  const Layout l("ranges");
  // The third index is 5 in a three-vertex primitive.
  expectRefused(
      l.model(embeddedTriangle(
          R"(, "indices": 1)",
          kPositions +
              R"(, {"bufferView": 1, "componentType": 5121, "count": 3, "type": "SCALAR"})")),
      "mesh 0 primitive 0: index 2 (accessor 1) is 5; the primitive has 3 vertices");
  // Four positions in a 36-byte view.
  expectRefused(l.model(embeddedTriangle(
                    "", R"({"bufferView": 0, "componentType": 5126, "count": 4, "type": "VEC3"})")),
                "accessor 0: count 4 of 12-byte elements at stride 12 from byteOffset 0 needs "
                "bytes [0, 48) of bufferView 0, which has 36");
  expectRefused(
      l.model(embeddedTriangle(
          "",
          R"({"bufferView": 0, "byteOffset": 2, "componentType": 5126, "count": 2, "type": "VEC3"})")),
      "accessor 0: byteOffset 2 is not a multiple of the component size 4");
  expectRefused(
      l.model(embeddedTriangle(
          "", kPositions +
                  R"(, {"bufferView": 7, "componentType": 5121, "count": 3, "type": "SCALAR"})")),
      "accessor 1: bufferView 7 does not exist (the file has 2 buffer views)");
  expectRefused(l.model(embeddedTriangle(R"(, "material": 3)", kPositions)),
                "mesh 0 primitive 0: material 3 does not exist (the file has 0 materials)");
  // A sparse substitution aimed past the accessor.
  expectRefused(l.model(embeddedTriangle(
                    "", R"({"bufferView": 0, "componentType": 5126, "count": 3, "type": "VEC3",
      "sparse": {"count": 1, "indices": {"bufferView": 1, "byteOffset": 2, "componentType": 5121},
                 "values": {"bufferView": 0}}})")),
                "accessor 0 sparse: index 5 (entry 0) is not below the accessor's count 3");
  // Positions must be VEC3 FLOAT.
  expectRefused(l.model(embeddedTriangle(
                    "", R"({"bufferView": 0, "componentType": 5123, "count": 3, "type": "VEC3"})")),
                "attribute POSITION must be VEC3 FLOAT, got VEC3 UNSIGNED_SHORT");
}

TEST(GltfSafety, RefusesBufferViewsOutsideTheirBuffer) {
  const Layout l("views");
  const std::string view = R"("byteOffset": 36, "byteLength": 4)";
  expectRefused(l.model(replaced(embeddedTriangle("", kPositions), view,
                                 R"("byteOffset": 36, "byteLength": 8)")),
                "bufferView 1: bytes [36, 44) are not inside buffer 0 (40 bytes)");
  // An image in a buffer view is handed to tinygltf's image callback as a pointer into the
  // buffer: it is checked before tinygltf runs.
  const std::string image = embeddedTriangle(
      "", kPositions, R"(, "images": [{"bufferView": 1, "mimeType": "image/png"}])");
  expectRefused(l.model(replaced(image, view, R"("byteOffset": 99, "byteLength": 4)")),
                "bufferView 1: bytes [99, 103) are not inside buffer 0 (40 bytes)");
}

TEST(GltfSafety, RefusesNonFinitePositions) {
  const Layout l("nan");
  Buffer b;
  b.add(std::vector<float>{0, 0, 0, std::numeric_limits<float>::quiet_NaN(), 0, 0, 0, 1, 0});
  expectRefused(l.model(triangle(b.dataUri())),
                "mesh 0 primitive 0: POSITION (accessor 0) element 1 is not finite");
}

TEST(GltfSafety, RefusesRequiredExtensionsItDoesNotRead) {
  const Layout l("required");
  expectRefused(
      l.model(R"({"asset": {"version": "2.0"}, "extensionsUsed": ["KHR_draco_mesh_compression"],
                           "extensionsRequired": ["KHR_draco_mesh_compression"]})"),
      "requires the extension KHR_draco_mesh_compression, which crossray does not support");
  expectRefused(l.model(R"({"asset": {"version": "1.0"}})"),
                "asset: version '1.0' is not glTF 2.x");
}

// Damaged copies of real files (bytes overwritten, runs deleted, the file cut short) load or
// are refused with an InputError: nothing else escapes, nothing crashes (run under the
// sanitizers in CI), nothing hangs.
TEST(GltfSafety, SurvivesDamagedFiles) {
  const std::string sparse =
      "tinygltf-models/models/SparseMorphTargets-issue280/singleBlendshapeCube_sparse.glb";
  CROSSRAY_NEED_TEST_DATA(sparse);
  const fs::path dir = freshDir("damaged");
  const std::vector<fs::path> originals = {
      "/usr/share/assimp/models/glTF2/BoxTextured-glTF-Binary/BoxTextured.glb",
      "/usr/share/assimp/models/glTF2/BoxTextured-glTF-Embedded/BoxTextured.gltf",
      test_data::path(sparse),
  };
  std::mt19937_64 random(20240611);
  int loaded = 0, refused = 0;
  for (const fs::path& original : originals) {
    ASSERT_TRUE(fs::exists(original)) << "missing test model " << original;
    std::ifstream in(original, std::ios::binary);
    const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    for (int k = 0; k < 150; ++k) {
      std::string damaged = bytes;
      const auto at = [&](std::size_t n) {
        return std::size_t(random() % std::max<std::size_t>(n, 1));
      };
      switch (k % 3) {
        case 0:  // a few bytes overwritten, most often in the first kilobyte (headers, JSON)
          for (int i = 0; i < 1 + k % 4; ++i) {
            damaged[k % 2 ? at(std::min<std::size_t>(damaged.size(), 1024)) : at(damaged.size())] =
                char(random() & 0xFF);
          }
          break;
        case 1:  // a run deleted
          damaged.erase(at(damaged.size()), 1 + at(64));
          break;
        default:  // cut short
          damaged.resize(at(damaged.size()));
      }
      const fs::path path = dir / ("damaged" + original.extension().string());
      writeFile(path, damaged);
      try {
        loadGltfScene(path.string());
        ++loaded;
      } catch (const InputError&) { ++refused; }
    }
  }
  EXPECT_EQ(loaded + refused, 450);
  EXPECT_GT(refused, 100);  // most damage is found
  std::cout << "damaged files: " << loaded << " loaded, " << refused << " refused\n";
}

}  // namespace
}  // namespace crossray
