// crossray merge against full renders (CTest label "farm", docs/farm.md "Merging tiles"):
// scenes from scenes/ rendered as trace --crop tiles in several layouts (row strips, columns,
// rectangles with a 1-pixel tile, a grid) at an odd size, merged, and compared with the full
// render of the same settings bit for bit: every channel's values and stored type, and every
// header attribute byte for byte but the three that describe one render (commandLine,
// renderTime, capDate). Then the refusals a farm meets: overlapping, missing, other-scene and
// other-seed tiles, each exit 2 with nothing written.
#include <gtest/gtest.h>

#include <ImfAttribute.h>
#include <ImfChannelList.h>
#include <ImfFloatAttribute.h>
#include <ImfHeader.h>
#include <ImfIO.h>
#include <ImfInputFile.h>
#include <ImfStringAttribute.h>

#include <algorithm>
#include <cstring>
#include <filesystem>
#include <string>
#include <vector>

#include "cli/cli_test_support.hpp"
#include "image/image.hpp"
#include "image/image_io.hpp"
#include "image/tile_merge.hpp"
#include "input/file_read.hpp"

namespace crossray {
namespace {

namespace fs = std::filesystem;

using cli_test::CommandResult;

constexpr int kWidth = 37;  // odd sides, so no layout divides them evenly
constexpr int kHeight = 23;

struct Crop {
  int x0, y0, x1, y1;
  std::string text() const {
    return std::to_string(x0) + "," + std::to_string(y0) + "," + std::to_string(x1) + "," +
           std::to_string(y1);
  }
};

// Row strips, one of them a single row.
const std::vector<Crop> kRows = {{0, 0, 37, 1}, {0, 1, 37, 12}, {0, 12, 37, 23}};
// Column strips, two a single column.
const std::vector<Crop> kColumns = {{0, 0, 1, 23}, {1, 0, 36, 23}, {36, 0, 37, 23}};
// Rectangles of different sizes, one of them a single pixel.
const std::vector<Crop> kRectangles = {
    {0, 0, 1, 1}, {1, 0, 37, 1}, {0, 1, 19, 23}, {19, 1, 37, 11}, {19, 11, 37, 23}};
// A 3 x 3 grid, as `crossray farm frame --tiles 9` might split the frame.
const std::vector<Crop> kGrid = {{0, 0, 13, 8},   {13, 0, 26, 8},   {26, 0, 37, 8},
                                 {0, 8, 13, 16},  {13, 8, 26, 16},  {26, 8, 37, 16},
                                 {0, 16, 13, 23}, {13, 16, 26, 23}, {26, 16, 37, 23}};

CommandResult crossray(const std::string& args, const fs::path& scratch) {
  return cli_test::runCrossray(args, scratch, CROSSRAY_SOURCE_DIR);
}

// The settings of every render: 37 x 23, 2 samples per pixel, and `extra`.
std::string settings(const std::string& extra) {
  return "--width " + std::to_string(kWidth) + " --height " + std::to_string(kHeight) +
         " --spp 2 --quiet --threads 2 " + extra;
}

// An OpenEXR stream into memory, for an attribute's bytes as the file holds them.
class MemoryOutput : public Imf::OStream {
 public:
  MemoryOutput() : Imf::OStream("memory") {}
  void write(const char c[], int n) override { bytes.append(c, std::size_t(n)); }
  std::uint64_t tellp() override { return bytes.size(); }
  void seekp(std::uint64_t) override {}
  std::string bytes;
};

std::string attributeBytes(const Imf::Attribute& a) {
  MemoryOutput out;
  a.writeValueTo(out, 2);
  return std::string(a.typeName()) + ":" + out.bytes;
}

std::string stringAttribute(const Imf::Header& h, const char* name) {
  const auto* a = h.findTypedAttribute<Imf::StringAttribute>(name);
  return a ? a->value() : std::string("(none)");
}

class MergeFarmTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = cli_test::freshOutputDir(
        "merge-farm", ::testing::UnitTest::GetInstance()->current_test_info()->name());
  }

  // Renders `scene` as the tiles of `layout` under `prefix`; returns their paths.
  std::vector<std::string> renderTiles(const std::string& scene, const std::string& extra,
                                       const std::vector<Crop>& layout, const std::string& prefix) {
    std::vector<std::string> paths;
    for (std::size_t i = 0; i < layout.size(); ++i) {
      const std::string path = (dir_ / (prefix + std::to_string(i) + ".exr")).string();
      const CommandResult r = crossray(
          "trace " + scene + " " + settings(extra) + " --crop " + layout[i].text() + " -o " + path,
          dir_);
      EXPECT_EQ(r.exitCode, 0) << r.err;
      paths.push_back(path);
    }
    return paths;
  }

  std::string renderFull(const std::string& scene, const std::string& extra) {
    const std::string path = (dir_ / "full.exr").string();
    const CommandResult r =
        crossray("trace " + scene + " " + settings(extra) + " -o " + path, dir_);
    EXPECT_EQ(r.exitCode, 0) << r.err;
    return path;
  }

  static std::string joined(const std::vector<std::string>& paths) {
    std::string s;
    for (const std::string& p : paths) s += " " + p;
    return s;
  }

  // Merges `tiles` with the command, expecting exit 2, a message containing `expected` and
  // no output file.
  void expectRefusal(const std::vector<std::string>& tiles, const std::string& expected) {
    const fs::path output = dir_ / "refused.exr";
    const CommandResult r = crossray("merge" + joined(tiles) + " -o " + output.string(), dir_);
    EXPECT_EQ(r.exitCode, 2) << r.err;
    EXPECT_NE(r.err.find(expected), std::string::npos) << r.err;
    EXPECT_FALSE(fs::exists(output));
  }

  // Checks the merge of `tiles` against `full`, layer by layer and attribute by attribute.
  void expectMergeIsFullRender(const std::vector<std::string>& tiles, const std::string& full) {
    const std::string merged = (dir_ / "merged.exr").string();
    fs::remove(merged);
    const std::string args = "merge" + joined(tiles) + " -o " + merged;
    const CommandResult r = crossray(args + " --quiet", dir_);
    ASSERT_EQ(r.exitCode, 0) << r.err;

    // Pixels: every channel, bit for bit (+inf Z of misses included).
    const Image a = readImage(full), b = readImage(merged);
    ASSERT_EQ(a.channels().size(), b.channels().size());
    EXPECT_EQ(a.storedTypes, b.storedTypes);
    for (std::size_t c = 0; c < a.channels().size(); ++c) {
      const std::vector<float>& va = a.channels()[c].values;
      const std::vector<float>& vb = b.channels()[c].values;
      EXPECT_EQ(a.channels()[c].name, b.channels()[c].name);
      ASSERT_EQ(va.size(), vb.size());
      EXPECT_EQ(std::memcmp(va.data(), vb.data(), va.size() * sizeof(float)), 0)
          << full << ": channel " << a.channels()[c].name;
    }

    // The header: the same attribute names, each with the same type and bytes, but the three
    // that describe one render.
    const Imf::InputFile fa(full.c_str()), fb(merged.c_str());
    const Imf::Header &ha = fa.header(), &hb = fb.header();
    std::vector<std::string> namesA, namesB;
    for (auto it = ha.begin(); it != ha.end(); ++it) namesA.push_back(it.name());
    for (auto it = hb.begin(); it != hb.end(); ++it) namesB.push_back(it.name());
    EXPECT_EQ(namesA, namesB);
    int compared = 0;
    for (auto it = ha.begin(); it != ha.end(); ++it) {
      const std::string name = it.name();
      if (name == "crossray:commandLine" || name == "crossray:renderTime" || name == "capDate") {
        continue;
      }
      const Imf::Attribute* other = hb.findTypedAttribute<Imf::Attribute>(name);
      ASSERT_NE(other, nullptr) << name;
      EXPECT_EQ(attributeBytes(it.attribute()), attributeBytes(*other)) << full << ": " << name;
      ++compared;
    }
    // OpenEXR's 10 (channels, windows, compression, chromaticities...), capDate, Software, the
    // two camera matrices and crossray's 22 metadata attributes (23 with a note): all but the
    // three compared, each of them present.
    EXPECT_GE(namesA.size(), 36u);
    EXPECT_EQ(compared, int(namesA.size()) - 3);
    EXPECT_EQ(stringAttribute(hb, "crossray:commandLine"), "crossray " + args + " --quiet");
    float seconds = 0.0f;
    std::string latest;
    for (const std::string& tile : tiles) {
      const Imf::InputFile f(tile.c_str());
      seconds += f.header().typedAttribute<Imf::FloatAttribute>("crossray:renderTime").value();
      latest = std::max(latest, stringAttribute(f.header(), "capDate"));
    }
    // Summed in double, in frame order, by the merge: within a float rounding of each step.
    EXPECT_NEAR(hb.typedAttribute<Imf::FloatAttribute>("crossray:renderTime").value(), seconds,
                1e-5f * std::max(seconds, 1.0f) * float(tiles.size()));
    EXPECT_EQ(stringAttribute(hb, "capDate"), latest);

    // And the merge with the full render's three values is the full render's file, byte for
    // byte: the pixel blocks, the offsets and every other attribute are the same.
    MergedExr m = mergeTiles(tiles, "m");
    for (Attribute& attr : m.attributes) {
      if (const Attribute* own = a.findAttribute(attr.name);
          own && (attr.name == "crossray:commandLine" || attr.name == "crossray:renderTime" ||
                  attr.name == "DateTime")) {
        attr.value = own->value;
      }
    }
    const std::vector<std::uint8_t> fullBytes = readFileBytes(full, full, std::uint64_t{1} << 26);
    const std::vector<unsigned char> mergedBytes = encodeMergedExr(m);
    EXPECT_TRUE(
        std::equal(fullBytes.begin(), fullBytes.end(), mergedBytes.begin(), mergedBytes.end()))
        << full << ": " << fullBytes.size() << " bytes, the merge " << mergedBytes.size();
  }

  fs::path dir_;
};

// Analytic shapes, float layers, zip: two layouts of the same frame.
TEST_F(MergeFarmTest, ThreeSpheresRowsAndGrid) {
  const std::string scene = "scenes/three_spheres.yaml";
  const std::string full = renderFull(scene, "");
  expectMergeIsFullRender(renderTiles(scene, "", kRows, "row_"), full);
  expectMergeIsFullRender(renderTiles(scene, "", kGrid, "grid_"), full);
}

// Textures, half layers and piz; rectangles with a 1-pixel tile.
TEST_F(MergeFarmTest, CheckerPlaneHalfRectangles) {
  const std::string scene = "scenes/checker_plane.yaml";
  const std::string full = renderFull(scene, "--half");
  expectMergeIsFullRender(renderTiles(scene, "--half", kRectangles, "rect_"), full);
}

// An orthographic camera, uncompressed, a finite Z for misses and a note; 1-column strips.
TEST_F(MergeFarmTest, OrthoEllipsoidsColumns) {
  const std::string scene = "scenes/ortho_ellipsoids.yaml";
  const std::string extra = "--compression none --z-miss 1000 --note farm";
  const std::string full = renderFull(scene, extra);
  expectMergeIsFullRender(renderTiles(scene, extra, kColumns, "col_"), full);
}

// Meshes from a glTF file and a normal map, two AOVs only.
TEST_F(MergeFarmTest, GltfNormalTilesRows) {
  const std::string scene = "scenes/gltf_normal_tiles.yaml";
  const std::string extra = "--aov depth,id";
  const std::string full = renderFull(scene, extra);
  expectMergeIsFullRender(renderTiles(scene, extra, kRows, "row_"), full);
}

TEST_F(MergeFarmTest, RefusesOverlappingMissingOtherSceneAndOtherSeedTiles) {
  const std::string scene = "scenes/three_spheres.yaml";
  const std::vector<std::string> grid = renderTiles(scene, "", kGrid, "grid_");

  // A tile over two others: rows 6..9 of the left column.
  std::vector<std::string> overlapping = grid;
  overlapping.push_back(renderTiles(scene, "", {{0, 6, 13, 10}}, "over_")[0]);
  expectRefusal(overlapping, overlapping.back() + " (0,6,13,10) overlaps " + grid[0] +
                                 " (0,0,13,8) in 0,6,13,8");

  // The centre tile and a corner missing: both rectangles listed.
  std::vector<std::string> missing = grid;
  missing.erase(missing.begin() + 8);
  missing.erase(missing.begin() + 4);
  expectRefusal(missing,
                "181 pixels of the 37x23 frame are in no tile (7 tiles given); "
                "missing, as x0,y0,x1,y1:\n  13,8,26,16\n  26,16,37,23");

  // The centre tile of another scene at the same size.
  std::vector<std::string> otherScene = grid;
  otherScene[4] = renderTiles("scenes/cook_torrance.yaml", "", {kGrid[4]}, "other_")[0];
  expectRefusal(otherScene, otherScene[4] + ": crossray:sceneSha256 is '");

  // The centre tile of another seed.
  std::vector<std::string> otherSeed = grid;
  otherSeed[4] = renderTiles(scene, "--seed 12345", {kGrid[4]}, "seed_")[0];
  expectRefusal(otherSeed, otherSeed[4] + ": crossray:seed is 12345 but " + grid[0] + " has ");
}

}  // namespace
}  // namespace crossray
