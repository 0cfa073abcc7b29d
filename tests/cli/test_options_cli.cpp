// The options every command shares, as a user types them: --width or --height alone keeps
// the scene's aspect ratio, several -o write one render, --threads 0 is every hardware
// thread, an option given twice or misspelled is a usage error (exit 1) with the closest
// names suggested, and the common other spellings (--samples, --nthreads, -t) are accepted.
#include <gtest/gtest.h>

#include "cli/cli_test_support.hpp"

#include <filesystem>
#include <fstream>
#include <string>
#include <variant>

#include "image/image.hpp"
#include "image/image_io.hpp"

namespace crossray {
namespace {

namespace fs = std::filesystem;

using cli_test::CommandResult;

fs::path outputDir(const std::string& name) {
  return cli_test::freshOutputDir("options-cli", name);
}

// Runs `crossray ARGS` in the source folder (scene paths are relative to it).
CommandResult crossray(const std::string& args, const fs::path& scratch) {
  return cli_test::runCrossray(args, scratch, CROSSRAY_SOURCE_DIR);
}

// Built by appending: GCC 12's -Wrestrict misfires on a chain of + starting from a literal.
std::string quoted(const fs::path& p) {
  std::string out = "'";
  out += p.string();
  out += "'";
  return out;
}

// A usage error: exit code 1 and exactly this message, then the pointer to --help.
void expectUsageError(const CommandResult& r, const std::string& command,
                      const std::string& message) {
  EXPECT_EQ(r.exitCode, 1) << r.err;
  EXPECT_EQ(r.err,
            "crossray " + command + ": " + message + "\nRun 'crossray " + command + " --help'.\n");
}

bool sameChannels(const Image& a, const Image& b) {
  if (a.width() != b.width() || a.height() != b.height()) return false;
  if (a.channels().size() != b.channels().size()) return false;
  for (std::size_t i = 0; i < a.channels().size(); ++i) {
    if (a.channels()[i].name != b.channels()[i].name ||
        a.channels()[i].values != b.channels()[i].values) {
      return false;
    }
  }
  return true;
}

// scenes/three_spheres.yaml has a 640 x 480 (4:3) film.
const std::string kFourByThree = "scenes/three_spheres.yaml";
// Quick renders: one sample, direct light, no AOV layers.
const std::string kQuick = " --spp 1 --max-depth 0 --aov none --quiet";

struct Size {
  int width, height;
};

Size renderedSize(const std::string& command, const std::string& scene, const std::string& size,
                  const fs::path& dir) {
  const fs::path exr = dir / "size.exr";
  fs::remove(exr);
  const CommandResult r =
      crossray(command + " " + scene + " -o " + quoted(exr) + size + " --aov none --quiet", dir);
  EXPECT_EQ(r.exitCode, 0) << command << size << ": " << r.err;
  if (r.exitCode != 0) return {0, 0};
  const Image image = readImage(exr.string());
  return {image.width(), image.height()};
}

void expectSize(const std::string& command, const std::string& scene, const std::string& size,
                int width, int height, const fs::path& dir) {
  const Size s = renderedSize(command, scene, size, dir);
  EXPECT_EQ(s.width, width) << command << size;
  EXPECT_EQ(s.height, height) << command << size;
}

TEST(OptionsCli, WidthOrHeightAloneKeepsTheAspectRatio) {
  const fs::path dir = outputDir("Aspect");
  const std::string trace = "trace", raster = "raster";
  expectSize(trace, kFourByThree, " --width 100 --max-depth 0", 100, 75, dir);  // 100 x 3/4
  expectSize(trace, kFourByThree, " --height 60 --max-depth 0", 80, 60, dir);   // 60 x 4/3
  expectSize(trace, kFourByThree, " --width 50 --height 50 --max-depth 0", 50, 50, dir);
  expectSize(raster, kFourByThree, " --height 30", 40, 30, dir);
  expectSize(raster, kFourByThree, " --width 48", 48, 36, dir);
}

// The other side is rounded to the nearest integer, halves up, and is at least 1.
TEST(OptionsCli, TheOtherSideIsRoundedHalvesUp) {
  const fs::path dir = outputDir("Rounding");
  expectSize("trace", kFourByThree, " --width 101 --max-depth 0", 101, 76, dir);  // 75.75
  expectSize("trace", kFourByThree, " --height 50 --max-depth 0", 67, 50, dir);   // 66.67
  expectSize("trace", kFourByThree, " --width 102 --max-depth 0", 102, 77, dir);  // 76.5
  expectSize("trace", kFourByThree, " --width 2 --max-depth 0", 2, 2, dir);       // 1.5
  expectSize("trace", kFourByThree, " --width 1 --max-depth 0", 1, 1, dir);       // 0.75
  std::ofstream(dir / "wide.yaml") << "film: {width: 1000, height: 10, spp: 1}\n"
                                      "lights: [{type: point, position: [0, 0, 5]}]\n"
                                      "objects: [{shape: sphere, radius: 1}]\n";
  const std::string wide = quoted(dir / "wide.yaml");
  expectSize("trace", wide, " --width 1", 1, 1, dir);      // 0.01, at least 1
  expectSize("trace", wide, " --width 150", 150, 2, dir);  // 1.5
  expectSize("trace", wide, " --height 3", 300, 3, dir);
  expectSize("raster", wide, " --width 149", 149, 1, dir);  // 1.49
}

TEST(OptionsCli, TheSideComputedMustFitTheLimit) {
  const fs::path dir = outputDir("AspectLimit");
  expectUsageError(
      crossray("trace " + kFourByThree + " -o " + quoted(dir / "x.exr") + " --height 32768", dir),
      "trace",
      "--height 32768 keeps the scene's 640x480 aspect ratio: the width would be "
      "43691, more than 32768 (give both --width and --height)");
  EXPECT_FALSE(fs::exists(dir / "x.exr"));
}

TEST(OptionsCli, CheckKeepsEachScenesAspectRatio) {
  const fs::path dir = outputDir("CheckAspect");
  const CommandResult r =
      crossray("check " + kFourByThree + " --width 48 --stage 1 --threads 0 --json", dir);
  ASSERT_EQ(r.exitCode, 0) << r.err;
  EXPECT_NE(r.out.find("\"width\":48,\"height\":36"), std::string::npos) << r.out;
}

// trace and raster write every -o from the one render: the same pixels as separate renders.
TEST(OptionsCli, SeveralOutputsFromOneRender) {
  const fs::path dir = outputDir("SeveralOutputs");
  for (const std::string command : {"trace", "raster"}) {
    const std::string common = command + " " + kFourByThree + " --width 40 --spp 1";
    const fs::path bothExr = dir / (command + "-both.exr"), bothPng = dir / (command + "-both.png");
    const fs::path oneExr = dir / (command + "-one.exr"), onePng = dir / (command + "-one.png");
    const CommandResult both =
        crossray(common + " -o " + quoted(bothExr) + " --output " + quoted(bothPng), dir);
    ASSERT_EQ(both.exitCode, 0) << both.err;
    // One render, one summary line naming both files.
    EXPECT_NE(both.err.find(" -> " + bothExr.string() + ", " + bothPng.string() + ": 40x30"),
              std::string::npos)
        << both.err;
    ASSERT_EQ(crossray(common + " --quiet -o " + quoted(oneExr), dir).exitCode, 0);
    ASSERT_EQ(crossray(common + " --quiet -o " + quoted(onePng), dir).exitCode, 0);
    const Image a = readImage(bothExr.string()), b = readImage(oneExr.string());
    EXPECT_EQ(a.channels().size(), 12u) << command;  // RGBA and every AOV
    EXPECT_TRUE(sameChannels(a, b)) << command;
    EXPECT_TRUE(sameChannels(readImage(bothPng.string()), readImage(onePng.string()))) << command;
  }
}

TEST(OptionsCli, TheSameOutputTwiceIsAUsageError) {
  const fs::path dir = outputDir("SameOutput");
  const std::string a = (dir / "a.png").string();
  const std::string sameFolder = (dir / "." / "a.png").string();
  for (const std::string command : {"trace", "raster"}) {
    const std::string common = command + " " + kFourByThree;
    expectUsageError(crossray(common + " -o '" + a + "' -o '" + a + "'", dir), command,
                     "-o " + a + " given twice");
    expectUsageError(crossray(common + " -o '" + a + "' -o '" + sameFolder + "'", dir), command,
                     "-o " + a + " and -o " + sameFolder + " are the same file");
    EXPECT_FALSE(fs::exists(dir / "a.png"));
  }
  // The same file under two names (a hard link) is refused too.
  std::ofstream(dir / "old.exr") << "x";
  fs::create_hard_link(dir / "old.exr", dir / "link.exr");
  const std::string old = (dir / "old.exr").string(), link = (dir / "link.exr").string();
  expectUsageError(crossray("trace " + kFourByThree + " -o '" + old + "' -o '" + link + "'", dir),
                   "trace", "-o " + old + " and -o " + link + " are the same file");
}

// An option given twice, where twice means nothing, is a usage error naming it.
TEST(OptionsCli, AnOptionGivenTwiceIsAUsageError) {
  const fs::path dir = outputDir("Twice");
  const std::string out = " -o " + quoted(dir / "x.exr");
  const std::string trace = "trace " + kFourByThree + out;
  expectUsageError(crossray(trace + " --width 10 --width 20", dir), "trace", "--width given twice");
  expectUsageError(crossray(trace + " --quiet --quiet", dir), "trace", "--quiet given twice");
  expectUsageError(crossray(trace + " --spp 1 --samples 2", dir), "trace",
                   "--spp given twice (as --spp and --samples)");
  expectUsageError(crossray(trace + " -t 1 --threads=2", dir), "trace",
                   "--threads given twice (as -t and --threads)");
  expectUsageError(crossray("raster " + kFourByThree + out + " --shadows on --shadows off", dir),
                   "raster", "--shadows given twice");
  expectUsageError(crossray("diff a.exr b.exr -o d.exr -o d.png", dir), "diff", "-o given twice");
  expectUsageError(crossray("diff a.exr b.exr --fail 1 --fail 2", dir), "diff",
                   "--fail given twice");
  expectUsageError(crossray("check " + kFourByThree + " -o kept --output kept2", dir), "check",
                   "--output given twice (as -o and --output)");
  expectUsageError(crossray("report a.json -o a.html -o b.html", dir), "report", "-o given twice");
  EXPECT_FALSE(fs::exists(dir / "x.exr"));
}

TEST(OptionsCli, ThreadsZeroIsEveryHardwareThread) {
  const fs::path dir = outputDir("ThreadsZero");
  const std::string common = "trace " + kFourByThree + " --width 64 --spp 4 --quiet";
  for (const char* threads : {"0", "1", "2"}) {
    const fs::path exr = dir / (std::string("threads") + threads + ".exr");
    ASSERT_EQ(crossray(common + " --threads " + threads + " -o " + quoted(exr), dir).exitCode, 0)
        << threads;
  }
  const Image zero = readImage((dir / "threads0.exr").string());
  EXPECT_TRUE(sameChannels(zero, readImage((dir / "threads1.exr").string())));
  EXPECT_TRUE(sameChannels(zero, readImage((dir / "threads2.exr").string())));

  const std::string raster = "raster " + kFourByThree + " --width 64 --quiet";
  for (const char* threads : {"0", "1"}) {
    const fs::path exr = dir / (std::string("raster") + threads + ".exr");
    ASSERT_EQ(crossray(raster + " --threads " + threads + " -o " + quoted(exr), dir).exitCode, 0)
        << threads;
  }
  EXPECT_TRUE(sameChannels(readImage((dir / "raster0.exr").string()),
                           readImage((dir / "raster1.exr").string())));

  const std::string out = " -o " + quoted(dir / "x.exr");
  expectUsageError(crossray("trace " + kFourByThree + out + " --threads -1", dir), "trace",
                   "--threads must be an integer in [0, 1024], got '-1'");
  expectUsageError(crossray("raster " + kFourByThree + out + " -t -3", dir), "raster",
                   "--threads must be an integer in [0, 1024], got '-3'");
  expectUsageError(crossray("check " + kFourByThree + " --nthreads=-2", dir), "check",
                   "--threads must be an integer in [0, 1024], got '-2'");
}

TEST(OptionsCli, MisspelledOptionsGetSuggestions) {
  const fs::path dir = outputDir("Suggestions");
  const std::string trace = "trace " + kFourByThree + " -o " + quoted(dir / "x.exr");
  expectUsageError(crossray(trace + " --widht 5", dir), "trace",
                   "unknown option '--widht'; did you mean '--width'?");
  expectUsageError(crossray(trace + " --widht=5", dir), "trace",
                   "unknown option '--widht'; did you mean '--width'?");
  expectUsageError(crossray(trace + " -width 5", dir), "trace",
                   "unknown option '-width'; did you mean '--width'?");
  expectUsageError(crossray(trace + " --sample 4", dir), "trace",
                   "unknown option '--sample'; did you mean '--samples'?");
  expectUsageError(crossray(trace + " --shadow on", dir), "trace",
                   "unknown option '--shadow'; did you mean '--shadows'?");
  expectUsageError(crossray(trace + " --frobnicate", dir), "trace",
                   "unknown option '--frobnicate'");
  expectUsageError(crossray("raster " + kFourByThree + " --tesselation 4", dir), "raster",
                   "unknown option '--tesselation'; did you mean '--tessellation'?");
  expectUsageError(crossray("diff a.exr b.exr --failpercnt 1", dir), "diff",
                   "unknown option '--failpercnt'; did you mean '--failpercent'?");
  expectUsageError(crossray("check " + kFourByThree + " --level 4,8,16", dir), "check",
                   "unknown option '--level'; did you mean '--levels'?");
  expectUsageError(crossray("report a.json --titel T", dir), "report",
                   "unknown option '--titel'; did you mean '--title'?");
  // The other spellings exist only where their option does.
  expectUsageError(crossray("diff a.exr b.exr -t 2", dir), "diff", "unknown option '-t'");
  expectUsageError(crossray("diff a.exr b.exr --samples 2", dir), "diff",
                   "unknown option '--samples'");
}

std::string stringAttribute(const Image& image, const std::string& name) {
  const Attribute* a = image.findAttribute(name);
  if (!a) return "<missing " + name + ">";
  if (const auto* s = std::get_if<std::string>(&a->value)) return *s;
  if (const auto* i = std::get_if<int>(&a->value)) return std::to_string(*i);
  return "<other type>";
}

TEST(OptionsCli, CommonSpellingsOfTheOptions) {
  const fs::path dir = outputDir("Aliases");
  const std::string trace = "trace " + kFourByThree + " --width 32 --max-depth 0 --quiet";
  const fs::path spp = dir / "spp.exr", samples = dir / "samples.exr";
  ASSERT_EQ(crossray(trace + " --spp 2 --threads 1 -o " + quoted(spp), dir).exitCode, 0);
  ASSERT_EQ(crossray(trace + " --samples 2 --nthreads 2 -o " + quoted(samples), dir).exitCode, 0);
  const Image a = readImage(spp.string()), b = readImage(samples.string());
  EXPECT_EQ(stringAttribute(b, "crossray:samples"), "2");
  EXPECT_TRUE(sameChannels(a, b));
  const fs::path t = dir / "t.exr";
  ASSERT_EQ(crossray(trace + " --samples=2 -t 2 -o " + quoted(t), dir).exitCode, 0);
  EXPECT_TRUE(sameChannels(a, readImage(t.string())));
  const fs::path raster = dir / "raster.exr";
  ASSERT_EQ(crossray("raster " + kFourByThree + " --width 32 --quiet --samples 1 -t 1 -o " +
                         quoted(raster),
                     dir)
                .exitCode,
            0);

  // --help shows them beside their options, and only where the option is.
  for (const std::string command : {"trace", "raster", "check"}) {
    const CommandResult help = crossray(command + " --help", dir);
    EXPECT_EQ(help.exitCode, 0);
    EXPECT_NE(help.out.find("\n  -t, --threads N "), std::string::npos) << command;
    EXPECT_NE(help.out.find("(also --nthreads)\n"), std::string::npos) << command;
    EXPECT_NE(help.out.find("\n  -o, --output "), std::string::npos) << command;
    EXPECT_NE(help.out.find("\n  -h, --help "), std::string::npos) << command;
    EXPECT_NE(help.out.find("alone, the height keeps"), std::string::npos) << command;
    EXPECT_NE(help.out.find("default 0: every hardware thread"), std::string::npos) << command;
  }
  for (const std::string command : {"trace", "raster"}) {
    const CommandResult help = crossray(command + " --help", dir);
    EXPECT_NE(help.out.find("\n  --spp N "), std::string::npos) << command;
    EXPECT_NE(help.out.find("(also --samples)\n"), std::string::npos) << command;
    EXPECT_NE(help.out.find("several -o write each file from the one render (repeatable)\n"),
              std::string::npos)
        << command;
  }
  const CommandResult diff = crossray("diff --help", dir);
  EXPECT_EQ(diff.out.find("--nthreads"), std::string::npos);
  EXPECT_EQ(diff.out.find("--samples"), std::string::npos);
  EXPECT_NE(diff.out.find("\n  -o, --output FILE "), std::string::npos);
}

// An option's description written on several lines keeps its column on each: every line of
// "options:" is indented, a continuation line as far as the descriptions start (28 columns).
TEST(OptionsCli, WrappedDescriptionsKeepTheirColumn) {
  const fs::path dir = outputDir("wrapped-help");
  for (const std::string command : {"trace", "raster", "diff", "check", "report", "export"}) {
    const CommandResult help = crossray(command + " --help", dir);
    ASSERT_EQ(help.exitCode, 0) << command;
    const std::size_t options = help.out.find("\noptions:\n");
    ASSERT_NE(options, std::string::npos) << command;
    std::size_t start = options + 10;
    while (start < help.out.size()) {
      const std::size_t end = help.out.find('\n', start);
      const std::string line = help.out.substr(start, end - start);
      EXPECT_EQ(line.rfind("  ", 0), 0u) << command << ": '" << line << "'";
      start = end + 1;
    }
  }
  const CommandResult exportHelp = crossray("export --help", dir);
  EXPECT_NE(exportHelp.out.find("object ids and eye distances as flat\n" + std::string(28, ' ') +
                                "colours, for the geometry check"),
            std::string::npos)
      << exportHelp.out;
}

}  // namespace
}  // namespace crossray
