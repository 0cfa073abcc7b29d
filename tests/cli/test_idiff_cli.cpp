// crossray diff as an idiff drop-in: idiff's single-dash spellings, --idiff-compatible's verdict
// on the cases where idiff 2.4 and crossray's default differ, the difference image options, and
// the same exit codes and report lines as the real /usr/bin/idiff on tiny image pairs.
#include <gtest/gtest.h>

#include "cli/cli_test_support.hpp"

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <limits>
#include <string>
#include <vector>

#include "image/image.hpp"
#include "image/image_io.hpp"

namespace crossray {
namespace {

namespace fs = std::filesystem;

using cli_test::CommandResult;

constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();
constexpr float kInf = std::numeric_limits<float>::infinity();

fs::path outputDir(const std::string& name) { return cli_test::freshOutputDir("idiff-cli", name); }

CommandResult crossray(const std::string& args, const fs::path& dir) {
  return cli_test::runCrossray("diff " + args, dir, dir);
}

// A one-channel ("Y") EXR of width x values.size() / width at data-window origin (x0, y0)
// inside an 8 x 8 display window.
void writeY(const fs::path& path, int width, const std::vector<float>& values, int x0 = 0,
            int y0 = 0) {
  const int height = int(values.size()) / width;
  Image image = Image::withoutChannels(width, height);
  image.setFrame(x0, y0, 8, 8);
  image.addChannel("Y").values = values;
  writeImage(path.string(), image);
}

// Two channels ("Y", "Z") of width x height, pixel by pixel.
void writeYZ(const fs::path& path, int width, const std::vector<float>& yz) {
  const std::size_t n = yz.size() / 2;
  Image image = Image::withoutChannels(width, int(n) / width);
  // Filled before they are added: adding a channel may move the ones before it.
  std::vector<float> y(n), z(n);
  for (std::size_t i = 0; i < n; ++i) {
    y[i] = yz[2 * i];
    z[i] = yz[2 * i + 1];
  }
  image.addChannel("Y").values = y;
  image.addChannel("Z").values = z;
  writeImage(path.string(), image);
}

// The image pairs both idiff tests use: each a case where idiff's rules matter.
void writePairs(const fs::path& dir) {
  writeY(dir / "zero4.exr", 4, {0, 0, 0, 0});
  writeY(dir / "one4.exr", 4, {0.5f, 0, 0, 0});  // one pixel of 4 (25%) off by 0.5
  writeY(dir / "one.exr", 1, {1});
  writeY(dir / "onehalf.exr", 1, {1.5f});  // relative: 0.5 / mean(1, 1.5) = 0.4
  writeY(dir / "ones3.exr", 3, {1, 1, 1});
  writeY(dir / "nan1.exr", 3, {kNaN, 1, 1});          // one NaN
  writeY(dir / "nan2.exr", 3, {kNaN, kNaN, 1});       // two NaNs
  writeY(dir / "inf2.exr", 3, {1, kInf, kInf});       // two infinities
  writeY(dir / "infs.exr", 3, {kInf, kNaN, -kInf});   // inf, NaN, -inf
  writeY(dir / "infs2.exr", 3, {-kInf, kNaN, kInf});  // the same with the signs swapped
  writeY(dir / "neg.exr", 1, {-4});
  writeY(dir / "neg2.exr", 1, {-4.5f});  // PSNR's peak: idiff takes the largest |value|
  writeY(dir / "two2.exr", 2, {1, 1, 1, 1});
  writeY(dir / "three2.exr", 3, {1, 1, 0, 1, 1, 0});        // wider, black outside A
  writeY(dir / "three2b.exr", 3, {1, 1, 5, 1, 1, 0});       // wider, 5 outside A
  writeY(dir / "shifted.exr", 2, {1, 1, 1, 1}, 1, 1);       // the same size one pixel down right
  writeYZ(dir / "yz.exr", 2, {1, 0, 1, 0, 1, 0, 1, 0.5f});  // Y as two2, Z 0.5 at (1, 1)
  // An RGBA gradient and its 8-bit display encodings (RGB, sRGB): files of other formats, and
  // other channel counts, read as idiff reads them.
  Image gradient(4, 3);
  for (int y = 0; y < 3; ++y) {
    for (int x = 0; x < 4; ++x)
      gradient.setBeauty(x, y, Vec4f(float(x) / 4, float(y) / 2, 0.5f, 1));
  }
  writeImage((dir / "g.exr").string(), gradient);
  writeImage((dir / "g.png").string(), gradient);
  writeImage((dir / "g.jpg").string(), gradient);
}

TEST(IdiffCli, SingleDashSpellingsAreTheLongOptions) {
  const fs::path dir = outputDir("Spellings");
  writePairs(dir);
  // 1 of 4 pixels fails by 0.5: over -fail 0.1, within -failpercent 30 (then warns).
  EXPECT_EQ(crossray("zero4.exr one4.exr -fail 0.1", dir).exitCode, 2);
  EXPECT_EQ(crossray("zero4.exr one4.exr -fail 0.1 -failpercent 30", dir).exitCode, 1);
  EXPECT_EQ(crossray("zero4.exr one4.exr -failpercent 30 -warnpercent 30", dir).exitCode, 0);
  EXPECT_EQ(crossray("zero4.exr one4.exr -fail 1 -warn 1", dir).exitCode, 0);
  EXPECT_EQ(crossray("zero4.exr one4.exr -failpercent 30 -hardfail 0.4", dir).exitCode, 2);
  EXPECT_EQ(crossray("zero4.exr one4.exr -fail 1 -warn 1 -hardwarn 0.4", dir).exitCode, 1);
  EXPECT_EQ(crossray("zero4.exr one4.exr -allowfailures 1 -warn 1", dir).exitCode, 0);
  // 0.5 > 0.3 x max(1, 1.5) = 0.45 (crossray's relative rule) but not > 0.35 x 1.5 = 0.525.
  EXPECT_EQ(crossray("one.exr onehalf.exr -failrelative 0.3 -warn 1", dir).exitCode, 2);
  EXPECT_EQ(crossray("one.exr onehalf.exr -failrelative 0.35 -warn 1", dir).exitCode, 0);
  EXPECT_EQ(crossray("one.exr onehalf.exr -fail 1 -warnrelative 0.3", dir).exitCode, 1);
  const CommandResult quiet = crossray("zero4.exr one4.exr -q", dir);
  EXPECT_EQ(quiet.exitCode, 2);
  EXPECT_EQ(quiet.out, "FAILURE\n");
  // The help names each spelling beside its option.
  const CommandResult help = crossray("--help", dir);
  EXPECT_NE(help.out.find("(also -fail)"), std::string::npos) << help.out;
  EXPECT_NE(help.out.find("(also -od)"), std::string::npos) << help.out;
  // Mistyped, unsupported and misused: usage errors (1), naming the option.
  const CommandResult typo = crossray("zero4.exr one4.exr -fial 1", dir);
  EXPECT_EQ(typo.exitCode, 1);
  EXPECT_NE(typo.err.find("'-fial'"), std::string::npos) << typo.err;
  EXPECT_NE(typo.err.find("--fail"), std::string::npos) << typo.err;
  EXPECT_EQ(crossray("zero4.exr one4.exr -p", dir).exitCode, 1);
  EXPECT_EQ(crossray("zero4.exr one4.exr -a", dir).exitCode, 1);
  EXPECT_EQ(crossray("zero4.exr one4.exr --idiff-compatible --json", dir).exitCode, 1);
  EXPECT_EQ(crossray("zero4.exr one4.exr --idiff-compatible -o d.png", dir).exitCode, 1);
  EXPECT_EQ(crossray("zero4.exr one4.exr -o d.png -scale 2", dir).exitCode, 1);
  EXPECT_EQ(crossray("zero4.exr one4.exr -o d.exr -scale x", dir).exitCode, 1);
  EXPECT_FALSE(fs::exists(dir / "d.png"));
}

// Each row: the files and flags, crossray's default exit code, idiff 2.4's.
struct VerdictCase {
  const char* args;
  int crossray, idiff;
};

TEST(IdiffCli, IdiffCompatibleVerdictWhereTheRulesDiffer) {
  const fs::path dir = outputDir("Verdicts");
  writePairs(dir);
  const VerdictCase cases[] = {
      // Within -allowfailures idiff passes outright, even over -hardfail.
      {"zero4.exr one4.exr -allowfailures 1 -hardfail 0.1", 2, 0},
      // idiff warns only when some pixel fails: none fails here, one is over -warn.
      {"zero4.exr one4.exr -fail 1", 1, 0},
      // Relative error 0.5 / mean(1, 1.5) = 0.4 is over 0.35 (crossray's 0.5 / 1.5 is not).
      {"one.exr onehalf.exr -failrelative 0.35 -warn 1", 0, 2},
      {"one.exr onehalf.exr -failrelative 0.4 -warn 1", 0, 0},  // 0.4 is not over 0.4
      // A NaN: crossray fails; idiff only sets its max error to inf, counting no pixel.
      {"ones3.exr nan1.exr", 2, 0},
      {"ones3.exr nan2.exr", 2, 0},  // the second NaN is not counted either
      {"ones3.exr inf2.exr", 2, 2},  // the second infinity is (relative error NaN)
      {"infs.exr infs2.exr", 2, 0},  // +inf matches -inf in idiff, NaN matches NaN
      {"infs.exr infs.exr", 2, 0},   // the same NaN in both: crossray fails on any NaN
      // Sizes: crossray needs equal data windows; idiff compares the union, black outside.
      {"two2.exr three2.exr", 3, 0},
      {"two2.exr three2b.exr", 3, 2},
      {"two2.exr shifted.exr", 3, 2},
      // Channels: crossray matches names (Z only in B: a note); idiff positions, 0 if missing.
      {"two2.exr yz.exr", 0, 2},
      {"yz.exr two2.exr", 3, 2},
  };
  for (const VerdictCase& c : cases) {
    EXPECT_EQ(crossray(std::string(c.args) + " -q", dir).exitCode, c.crossray) << c.args;
    EXPECT_EQ(crossray(std::string(c.args) + " -q --idiff-compatible", dir).exitCode, c.idiff)
        << c.args;
  }
  // idiff's report: its counts over the union (6 pixels) against A's 4 pixels (150%).
  const CommandResult r = crossray("two2.exr shifted.exr --idiff-compatible", dir);
  EXPECT_EQ(r.out,
            "Comparing \"two2.exr\" and \"shifted.exr\"\n"
            "  Mean error = 0.666667\n"
            "  RMS error = 0.816497\n"
            "  Peak SNR = 1.76091\n"
            "  Max error  = 1 @ (0, 0, Y)  values are 1 vs 0\n"
            "  6 pixels (150%) over 1e-06\n"
            "  6 pixels (150%) over 1e-06\n"
            "FAILURE\n");
  // PSNR with idiff's peak, the largest |value| (4.5): 20 log10(4.5 / 0.5) = 19.0849 dB.
  const CommandResult psnr = crossray("neg.exr neg2.exr --idiff-compatible", dir);
  EXPECT_NE(psnr.out.find("  Peak SNR = 19.0849\n"), std::string::npos) << psnr.out;
}

TEST(IdiffCli, DifferenceImageSignAbsScaleAndOnlyIfDifferent) {
  const fs::path dir = outputDir("DifferenceImage");
  writePairs(dir);
  // idiff's -o: A - B, signed; -abs |A - B|; -scale multiplies. 0 - 0.5 = -0.5 at (0, 0).
  ASSERT_EQ(crossray("zero4.exr one4.exr --idiff-compatible -q -o d.exr", dir).exitCode, 2);
  EXPECT_EQ(readImage((dir / "d.exr").string()).findChannel("Y")->values,
            (std::vector<float>{-0.5f, 0, 0, 0}));
  crossray("zero4.exr one4.exr --idiff-compatible -q -o d.exr -abs -scale 4", dir);
  EXPECT_EQ(readImage((dir / "d.exr").string()).findChannel("Y")->values,
            (std::vector<float>{2, 0, 0, 0}));
  // The union of the windows (3 x 2, names from the image with more channels).
  crossray("two2.exr three2b.exr --idiff-compatible -q -o u.exr", dir);
  EXPECT_EQ(readImage((dir / "u.exr").string()).findChannel("Y")->values,
            (std::vector<float>{0, 0, -5, 0, 0, 0}));
  // The default mode: |A - B| times -scale.
  crossray("zero4.exr one4.exr -q -o e.exr -scale 2", dir);
  EXPECT_EQ(readImage((dir / "e.exr").string()).findChannel("Y")->values,
            (std::vector<float>{1, 0, 0, 0}));
  // -od: no file when nothing differs, in either mode.
  EXPECT_EQ(crossray("zero4.exr zero4.exr -od -o same.exr", dir).exitCode, 0);
  EXPECT_EQ(crossray("zero4.exr zero4.exr -od -o same2.exr --idiff-compatible", dir).exitCode, 0);
  EXPECT_FALSE(fs::exists(dir / "same.exr"));
  EXPECT_FALSE(fs::exists(dir / "same2.exr"));
  EXPECT_EQ(crossray("zero4.exr one4.exr -od -o differs.exr -q", dir).exitCode, 2);
  EXPECT_TRUE(fs::exists(dir / "differs.exr"));
}

// The real idiff (OpenImageIO 2.4, Debian's openimageio-tools) on the same files and flags:
// the same exit code, stdout and stderr, byte for byte.
TEST(IdiffCli, SameVerdictAndReportAsTheRealIdiff) {
  const char* idiff = "/usr/bin/idiff";
  if (!fs::exists(idiff)) {
    if (const char* ci = std::getenv("CI"); ci && std::string(ci) == "true") {
      FAIL() << "idiff not installed (tools/install-deps installs it)";
    }
    GTEST_SKIP() << "idiff not installed (tools/install-deps installs it)";
  }
  const fs::path dir = outputDir("RealIdiff");
  writePairs(dir);
  const std::vector<std::string> runs = {
      "zero4.exr one4.exr",
      "zero4.exr one4.exr -allowfailures 1",
      "zero4.exr one4.exr -allowfailures 1 -hardfail 0.1",
      "zero4.exr one4.exr -fail 1",
      "zero4.exr one4.exr -fail 0.5 -warn 0.5",
      "zero4.exr one4.exr -failpercent 25",
      "zero4.exr one4.exr -failpercent 24.9",
      "zero4.exr one4.exr -failpercent 25 -warnpercent 25",
      "zero4.exr one4.exr -failpercent 25 -hardfail 0.4",
      "zero4.exr one4.exr -failpercent 25 -warnpercent 25 -hardwarn 0.4",
      "one.exr onehalf.exr -failrelative 0.4",
      "one.exr onehalf.exr -failrelative 0.39",
      "one.exr onehalf.exr -failrelative 0.39 -warnrelative 0.41",
      "ones3.exr nan1.exr",
      "ones3.exr nan2.exr",
      "ones3.exr inf2.exr",
      "infs.exr infs2.exr",
      "infs.exr infs.exr",
      "nan1.exr ones3.exr",
      "neg.exr neg2.exr",
      "two2.exr three2.exr",
      "two2.exr three2b.exr",
      "two2.exr shifted.exr",
      "two2.exr yz.exr",
      "yz.exr two2.exr",
      "g.exr g.png",
      "g.png g.jpg -failrelative 0.02 -failpercent 50",
  };
  // Every run with -v (the whole report, pass or not); a pass, a warning and a failure also
  // without it and with -q (idiff starts in about a second: these are the test's time).
  std::vector<std::string> flagSets;
  for (const std::string& run : runs) flagSets.push_back(run + " -v");
  for (const char* run :
       {"zero4.exr one4.exr -fail 1", "zero4.exr one4.exr -failpercent 25", "zero4.exr one4.exr"}) {
    flagSets.push_back(run);
    flagSets.push_back(std::string(run) + " -q");
  }
  for (const std::string& flags : flagSets) {
    const fs::path out = dir / "idiff.txt", err = dir / "idiff-err.txt";
    const std::string command = "cd '" + dir.string() + "' && " + idiff + " " + flags + " >'" +
                                out.string() + "' 2>'" + err.string() + "' </dev/null";
    const int status = std::system(command.c_str());
    ASSERT_TRUE(WIFEXITED(status)) << flags;
    const CommandResult ours = crossray(flags + " --idiff-compatible", dir);
    EXPECT_EQ(ours.exitCode, WEXITSTATUS(status)) << flags;
    EXPECT_EQ(ours.out, cli_test::slurp(out)) << flags;
    EXPECT_EQ(ours.err, cli_test::slurp(err)) << flags;
  }
  // The difference images, value for value: windows, channel counts, -abs and -scale.
  for (const char* flags : {"two2.exr shifted.exr -abs -scale 3", "g.png g.exr",
                            "yz.exr two2.exr -abs", "two2.exr yz.exr -scale -2"}) {
    const std::string command = "cd '" + dir.string() + "' && " + idiff + " -q " + flags +
                                " -o idiff-diff.exr >/dev/null 2>&1 </dev/null";
    ASSERT_NE(std::system(command.c_str()), -1);
    crossray(std::string(flags) + " -q --idiff-compatible -o our-diff.exr", dir);
    const Image theirs = readImage((dir / "idiff-diff.exr").string());
    const Image ours = readImage((dir / "our-diff.exr").string());
    ASSERT_EQ(ours.channels().size(), theirs.channels().size()) << flags;
    EXPECT_EQ(ours.width(), theirs.width()) << flags;
    EXPECT_EQ(ours.height(), theirs.height()) << flags;
    EXPECT_EQ(ours.originX(), theirs.originX()) << flags;
    for (std::size_t c = 0; c < ours.channels().size(); ++c) {
      EXPECT_EQ(ours.channels()[c].name, theirs.channels()[c].name) << flags;
      EXPECT_EQ(ours.channels()[c].values, theirs.channels()[c].values) << flags;
    }
    fs::remove(dir / "idiff-diff.exr");
  }
}

}  // namespace
}  // namespace crossray
