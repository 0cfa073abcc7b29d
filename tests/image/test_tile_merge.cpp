#include "image/tile_merge.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include "image/image.hpp"
#include "image/image_io.hpp"
#include "input/file_read.hpp"
#include "math/errors.hpp"
#include "output_dir.hpp"

namespace crossray {
namespace {

namespace fs = std::filesystem;

constexpr int kWidth = 13;  // odd sides: no tile layout divides them evenly
constexpr int kHeight = 7;

// A render with every AOV, values using the whole float significand (a lost bit would show),
// a miss (Z = +inf) and ids beyond what half holds.
Image makeRender() {
  Image image(kWidth, kHeight);
  for (Aov aov : {Aov::Depth, Aov::Normal, Aov::Albedo, Aov::ObjectId}) image.addAov(aov);
  std::mt19937_64 rng(20261218);
  std::uniform_real_distribution<float> value(-4.0f, 4.0f);
  for (ImageChannel& c : const_cast<std::vector<ImageChannel>&>(image.channels())) {
    for (float& v : c.values) v = value(rng);
  }
  for (int y = 0; y < kHeight; ++y) {
    for (int x = 0; x < kWidth; ++x) {
      image.setDepth(x, y, std::abs(image.depth(x, y)) * 100.0f);
      image.setObjectId(x, y, std::uint32_t(2049 + x + kWidth * y));
    }
  }
  image.setDepth(0, 0, std::numeric_limits<float>::infinity());
  return image;
}

// The pixels x0 <= x < x1, y0 <= y < y1 of `full` as a crop render holds them.
Image cropOf(const Image& full, int x0, int y0, int x1, int y1) {
  Image crop = Image::withoutChannels(x1 - x0, y1 - y0);
  crop.setFrame(x0, y0, full.width(), full.height());
  for (const ImageChannel& c : full.channels()) {
    ImageChannel& to = crop.addChannel(c.name);
    for (int y = y0; y < y1; ++y) {
      for (int x = x0; x < x1; ++x) {
        to.values[std::size_t((y - y0) * (x1 - x0) + (x - x0))] =
            c.values[std::size_t(y * full.width() + x)];
      }
    }
  }
  return crop;
}

// The metadata crossray trace records (cli/render_output.hpp), with one render's own values.
WriteOptions renderOptions(const std::string& commandLine, float renderTime,
                           std::uint64_t nonFinite, int seed = 7) {
  WriteOptions options;
  options.precision = ExrPrecision::Half;
  options.threads = 1;
  options.metadata = {
      {"gitCommit", std::string("0123abcd")},
      {"commandLine", commandLine},
      {"sceneFile", std::string("scenes/a.yaml")},
      {"sceneSha256", std::string("5ce9e")},
      {"inputs", std::string("5ce9e  a.yaml\n")},
      {"inputsSha256", std::string("1a9")},
      {"resolution", std::to_string(kWidth) + "x" + std::to_string(kHeight)},
      {"samples", 4},
      {"seed", seed},
      {"pipeline", std::string("trace")},
      {"horizontalFov", 45.123456789f},
      {"zMiss", std::numeric_limits<float>::infinity()},
      {"renderTime", renderTime},
      {"nonFiniteSamples", std::to_string(nonFinite)},
  };
  // Values whose text form (%g) rounds: only the exact matrices keep them.
  options.matrices = {
      {"worldToCamera", {0.1234567f, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 1.0000001f}}};
  return options;
}

struct TileSpec {
  int x0, y0, x1, y1;
};

// Crop layouts of the 13 x 7 frame: row strips (one a single row), rectangles with a 1-pixel
// tile, and the whole frame as one tile.
const std::vector<TileSpec> kRows = {{0, 0, 13, 3}, {0, 3, 13, 4}, {0, 4, 13, 7}};
const std::vector<TileSpec> kRectangles = {{0, 0, 1, 1}, {1, 0, 8, 1},  {8, 0, 13, 1},
                                           {0, 1, 5, 7}, {5, 1, 13, 5}, {5, 5, 13, 7}};

class TileMergeTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = test::freshOutputDir(std::string("tile_merge_") +
                                ::testing::UnitTest::GetInstance()->current_test_info()->name());
    full_ = makeRender();
    fullPath_ = (dir_ / "full.exr").string();
    writeImage(fullPath_, full_, renderOptions("crossray trace a.yaml -o full.exr", 2.5f, 3));
  }

  // Writes the tiles of `layout`, tile i with render time i + 1 and i non-finite samples.
  std::vector<std::string> writeTiles(const std::vector<TileSpec>& layout, int seedOfLast = 7) {
    std::vector<std::string> paths;
    for (std::size_t i = 0; i < layout.size(); ++i) {
      const TileSpec& t = layout[i];
      const std::string crop = std::to_string(t.x0) + "," + std::to_string(t.y0) + "," +
                               std::to_string(t.x1) + "," + std::to_string(t.y1);
      const std::string path = (dir_ / ("tile_" + std::to_string(i) + ".exr")).string();
      const int seed = i + 1 == layout.size() ? seedOfLast : 7;
      writeImage(path, cropOf(full_, t.x0, t.y0, t.x1, t.y1),
                 renderOptions("crossray trace a.yaml --crop " + crop, float(i + 1), i, seed));
      paths.push_back(path);
    }
    return paths;
  }

  // The InputError message of merging `paths`, or "" when the merge succeeds.
  static std::string refusal(const std::vector<std::string>& paths) {
    try {
      mergeTiles(paths, "crossray merge");
    } catch (const InputError& e) { return e.what(); }
    return "";
  }

  fs::path dir_;
  Image full_;
  std::string fullPath_;
};

bool sameBits(const std::vector<float>& a, const std::vector<float>& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(float)) == 0;
}

const Attribute* find(const std::vector<Attribute>& attributes, const std::string& name) {
  for (const Attribute& a : attributes) {
    if (a.name == name) return &a;
  }
  return nullptr;
}

TEST_F(TileMergeTest, MergedFileIsTheFullRenderWithTheMergesOwnAttributes) {
  for (const auto* layout : {&kRows, &kRectangles}) {
    MergedExr merged = mergeTiles(writeTiles(*layout), "crossray merge tile_*.exr -o m.exr");
    EXPECT_EQ(merged.tiles, layout->size());
    const Image full = readImage(fullPath_);
    ASSERT_EQ(merged.image.channels().size(), full.channels().size());
    for (std::size_t c = 0; c < full.channels().size(); ++c) {
      EXPECT_EQ(merged.image.channels()[c].name, full.channels()[c].name);
      EXPECT_TRUE(sameBits(merged.image.channels()[c].values, full.channels()[c].values))
          << full.channels()[c].name;
    }
    EXPECT_EQ(merged.halfChannels,
              (std::vector<std::string>{"R", "G", "B", "A", "N.X", "N.Y", "N.Z", "albedo.R",
                                        "albedo.G", "albedo.B"}));
    EXPECT_EQ(merged.compression, ExrCompression::Piz);
    // The sums over the tiles: render times 1 + 2 + ... + n, non-finite samples 0 + ... + n-1.
    const std::size_t n = layout->size();
    EXPECT_EQ(std::get<float>(find(merged.attributes, "crossray:renderTime")->value),
              float(n * (n + 1) / 2));
    EXPECT_EQ(std::get<std::string>(find(merged.attributes, "crossray:nonFiniteSamples")->value),
              std::to_string(n * (n - 1) / 2));
    EXPECT_EQ(std::get<std::string>(find(merged.attributes, "crossray:commandLine")->value),
              "crossray merge tile_*.exr -o m.exr");

    // With the full render's commandLine, renderTime, nonFiniteSamples and DateTime (the only
    // attributes that describe one render rather than the image), the merged file is the full
    // render's file byte for byte.
    for (Attribute& a : merged.attributes) {
      if (a.name == "crossray:commandLine" || a.name == "crossray:renderTime" ||
          a.name == "crossray:nonFiniteSamples" || a.name == "DateTime") {
        a.value = full.findAttribute(a.name)->value;
      }
    }
    const std::vector<std::uint8_t> fullBytes =
        readFileBytes(fullPath_, fullPath_, std::uint64_t{1} << 24);
    const std::vector<unsigned char> mergedBytes = encodeMergedExr(merged);
    EXPECT_TRUE(
        std::equal(fullBytes.begin(), fullBytes.end(), mergedBytes.begin(), mergedBytes.end()));
  }
}

TEST_F(TileMergeTest, TheOrderOfTheTilesDoesNotChangeTheFile) {
  std::vector<std::string> paths = writeTiles(kRectangles);
  const std::vector<unsigned char> forward = encodeMergedExr(mergeTiles(paths, "m"));
  std::reverse(paths.begin(), paths.end());
  EXPECT_EQ(encodeMergedExr(mergeTiles(paths, "m")), forward);
}

TEST_F(TileMergeTest, DateTimeIsTheLatestTiles) {
  const std::vector<std::string> paths = writeTiles(kRows);
  TileMerge merge(kMaxReadValues);
  const char* times[] = {"2026:12:18 03:00:00", "2026:12:18 03:10:05", "2026:12:17 23:59:59"};
  for (std::size_t i = 0; i < paths.size(); ++i) {
    Image tile = readImage(paths[i]);
    for (Attribute& a : tile.attributes) {
      if (a.name == "DateTime") a.value = std::string(times[i]);
    }
    merge.add(paths[i], tile);
  }
  const MergedExr merged = merge.finish("m");
  EXPECT_EQ(std::get<std::string>(find(merged.attributes, "DateTime")->value),
            "2026:12:18 03:10:05");
}

TEST_F(TileMergeTest, RefusesOverlappingTilesNamingBothAndTheOverlap) {
  std::vector<TileSpec> layout = kRows;
  layout[1] = {0, 2, 13, 4};  // rows 2 and 3: row 2 is also in tile 0
  const std::vector<std::string> paths = writeTiles(layout);
  const std::string message = refusal(paths);
  EXPECT_NE(message.find(paths[1] + " (0,2,13,4) overlaps " + paths[0] + " (0,0,13,3) in 0,2,13,3"),
            std::string::npos)
      << message;
}

TEST_F(TileMergeTest, RefusesMissingPixelsListingTheRectangles) {
  std::vector<std::string> paths = writeTiles(kRectangles);
  paths.erase(paths.begin() + 4);  // 5,1,13,5
  paths.erase(paths.begin());      // 0,0,1,1
  const std::string message = refusal(paths);
  // 1 + 8 x 4 pixels, as the two tiles' own rectangles.
  EXPECT_NE(message.find("33 pixels of the 13x7 frame are in no tile (4 tiles given); missing, "
                         "as x0,y0,x1,y1:\n  0,0,1,1\n  5,1,13,5"),
            std::string::npos)
      << message;
}

TEST_F(TileMergeTest, RefusesTilesOfAnotherSeed) {
  const std::vector<std::string> paths = writeTiles(kRows, 8);
  const std::string message = refusal(paths);
  EXPECT_NE(message.find(paths[2] + ": crossray:seed is 8 but " + paths[0] + " has 7"),
            std::string::npos)
      << message;
}

TEST_F(TileMergeTest, RefusesTilesWhoseSharedAttributesDiffer) {
  const std::vector<std::string> paths = writeTiles(kRows);
  const Image first = readImage(paths[0]);
  struct Change {
    std::string attribute;
    AttributeValue value;
    std::string expected;
  };
  const std::vector<Change> changes = {
      {"crossray:sceneSha256", std::string("0ther"), "crossray:sceneSha256 is '0ther' but"},
      {"crossray:inputsSha256", std::string("2b"), "crossray:inputsSha256 is '2b' but"},
      {"crossray:samples", 16, "crossray:samples is 16 but"},
      {"crossray:gitCommit", std::string("fedc"), "crossray:gitCommit is 'fedc' but"},
      {"crossray:pipeline", std::string("raster"), "crossray:pipeline is 'raster' but"},
      {"compression", std::string("zip"), "compression is 'zip' but"},
      {"crossray:horizontalFov", 45.1234589f, "crossray:horizontalFov is 45.1234589 but"},
  };
  for (const Change& change : changes) {
    TileMerge merge(kMaxReadValues);
    merge.add(paths[0], first);
    Image second = readImage(paths[1]);
    for (Attribute& a : second.attributes) {
      if (a.name == change.attribute) a.value = change.value;
    }
    try {
      merge.add(paths[1], second);
      ADD_FAILURE() << change.attribute << " accepted";
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(paths[1] + ": " + change.expected), std::string::npos)
          << e.what();
    }
  }
}

TEST_F(TileMergeTest, RefusesTilesWithOtherChannelsOrTypesOrMatrices) {
  const std::vector<std::string> paths = writeTiles(kRows);
  const Image first = readImage(paths[0]);
  const auto refusalOf = [&](const Image& second) -> std::string {
    TileMerge merge(kMaxReadValues);
    merge.add(paths[0], first);
    try {
      merge.add(paths[1], second);
    } catch (const InputError& e) { return e.what(); }
    return "";
  };
  Image floats = readImage(paths[1]);
  floats.storedTypes[0] = "float";
  EXPECT_NE(refusalOf(floats).find(": channels R:float G:half"), std::string::npos);
  Image beauty = Image::withoutChannels(kWidth, 1);  // row 3 without the AOV layers
  beauty.setFrame(0, 3, kWidth, kHeight);
  for (const char* name : {"R", "G", "B", "A"}) beauty.addChannel(name, 0.5f);
  const std::string beautyPath = (dir_ / "beauty.exr").string();
  writeImage(beautyPath, beauty, renderOptions("crossray trace --aov none", 1.0f, 0));
  EXPECT_NE(refusalOf(readImage(beautyPath))
                .find(": channels R:half G:half B:half A:half but " + paths[0] +
                      " has R:half G:half B:half A:half Z:float id:float N.X:half"),
            std::string::npos);
  Image png = readImage(paths[1]);
  png.storedTypes.clear();  // what readImage gives for any format but OpenEXR
  EXPECT_NE(refusalOf(png).find(paths[1] + ": not an OpenEXR file"), std::string::npos);
  Image moved = readImage(paths[1]);
  moved.matrices[0].value[15] = 1.0f;  // the same %g text as 1.0000001
  EXPECT_NE(refusalOf(moved).find("camera matrices differ"), std::string::npos);
  Image extra = readImage(paths[1]);
  extra.attributes.push_back({"crossray:note", std::string("x")});
  EXPECT_NE(
      refusalOf(extra).find("attribute crossray:note = 'x', which " + paths[0] + " does not have"),
      std::string::npos);
}

TEST_F(TileMergeTest, RefusesFilesThatAreNotCrossrayRenders) {
  const std::vector<std::string> paths = writeTiles(kRows);
  const auto refusalOf = [&](const Image& tile) -> std::string {
    TileMerge merge(kMaxReadValues);
    try {
      merge.add("t.exr", tile);
    } catch (const InputError& e) { return e.what(); }
    return "";
  };
  Image png = readImage(paths[0]);
  png.storedTypes.clear();  // what readImage gives for any format but OpenEXR
  EXPECT_NE(refusalOf(png).find("t.exr: not an OpenEXR file"), std::string::npos);
  Image anonymous = readImage(paths[0]);
  std::erase_if(anonymous.attributes,
                [](const Attribute& a) { return a.name == "crossray:sceneSha256"; });
  EXPECT_NE(refusalOf(anonymous).find("not a crossray render: it has no crossray:sceneSha256"),
            std::string::npos);
  Image integer = readImage(paths[0]);
  integer.storedTypes[2] = "uint";
  EXPECT_NE(refusalOf(integer).find("channel B is stored as uint"), std::string::npos);
  Image foreign = readImage(paths[0]);
  foreign.attributes.push_back({"owner", std::string("someone")});
  EXPECT_NE(refusalOf(foreign).find("attribute owner is not one crossray writes"),
            std::string::npos);
  Image stretched = readImage(paths[0]);
  for (Attribute& a : stretched.attributes) {
    if (a.name == "PixelAspectRatio") a.value = 2.0f;
  }
  EXPECT_NE(refusalOf(stretched).find("PixelAspectRatio is 2, not 1"), std::string::npos);
  Image resized = readImage(paths[0]);
  resized.setFrame(0, 0, 14, 7);
  EXPECT_NE(refusalOf(resized).find("crossray:resolution '13x7' is not its display window, 14x7"),
            std::string::npos);
  Image lossy = readImage(paths[0]);
  for (Attribute& a : lossy.attributes) {
    if (a.name == "compression") a.value = std::string("dwaa");
  }
  EXPECT_NE(refusalOf(lossy).find("dwaa is lossy"), std::string::npos);
}

TEST_F(TileMergeTest, RefusesTilesOutsideTheFrameNaNsAndFramesOverTheBudget) {
  const std::vector<std::string> paths = writeTiles(kRows);
  Image outside = readImage(paths[2]);
  outside.setFrame(0, 5, kWidth, kHeight);  // rows 5..7: one past the bottom
  TileMerge merge(kMaxReadValues);
  try {
    merge.add(paths[2], outside);
    ADD_FAILURE() << "a tile outside the frame accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("its pixels 0,5,13,8 are not all inside the display "
                                         "window 0,0,13,7"),
              std::string::npos)
        << e.what();
  }
  Image nan = readImage(paths[1]);
  nan.findChannel("Z")->values[4] = std::numeric_limits<float>::quiet_NaN();
  try {
    merge.add(paths[1], nan);
    ADD_FAILURE() << "a NaN accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find(paths[1] + ": channel Z is NaN at pixel (4, 3)"),
              std::string::npos)
        << e.what();
  }
  // The refused tiles left nothing behind: the three good ones still make the frame.
  for (const std::string& path : paths) merge.add(path, readImage(path));
  EXPECT_EQ(merge.finish("m").tiles, 3u);

  // 13 x 7 pixels x 12 channels = 1092 values.
  TileMerge small(1091);
  try {
    small.add(paths[0], readImage(paths[0]));
    ADD_FAILURE() << "a frame over the budget accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("with 12 channels, is over the 1091 values"),
              std::string::npos)
        << e.what();
  }
  TileMerge fits(1092);
  EXPECT_NO_THROW(fits.add(paths[0], readImage(paths[0])));
}

TEST_F(TileMergeTest, RefusesATileGivenTwiceAndABadRenderTime) {
  const std::vector<std::string> paths = writeTiles(kRows);
  TileMerge merge(kMaxReadValues);
  merge.add(paths[0], readImage(paths[0]));
  try {
    merge.add(paths[0], readImage(paths[0]));
    ADD_FAILURE() << "a tile given twice accepted";
  } catch (const InputError& e) { EXPECT_EQ(std::string(e.what()), paths[0] + " is given twice"); }
  Image late = readImage(paths[1]);
  for (Attribute& a : late.attributes) {
    if (a.name == "crossray:renderTime") a.value = -1.0f;
  }
  try {
    merge.add(paths[1], late);
    ADD_FAILURE() << "a negative render time accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()),
              paths[1] + ": crossray:renderTime -1 is not a number of seconds");
  }
}

TEST_F(TileMergeTest, RefusesNoTiles) {
  TileMerge merge(kMaxReadValues);
  EXPECT_THROW(merge.finish("m"), InputError);
}

}  // namespace
}  // namespace crossray
