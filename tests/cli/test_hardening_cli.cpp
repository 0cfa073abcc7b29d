// Hostile input and interruptions, as an attacker or an impatient user would try them: each
// gets exit 2 (diff: 4) with a message naming the file and the offending value, or 130 / 143
// for a signal; no crash, no hang past a few seconds (every run is under `timeout`), no file
// left behind and no input overwritten.
#include <gtest/gtest.h>

#include "cli/cli_test_support.hpp"

#include <sys/stat.h>

#include <filesystem>
#include <fstream>
#include <limits>
#include <string>

#include "image/image.hpp"
#include "image/image_io.hpp"

namespace crossray {
namespace {

namespace fs = std::filesystem;

using cli_test::CommandResult;
using cli_test::slurp;

fs::path outputDir(const std::string& name) { return cli_test::freshOutputDir("hardening", name); }

// Runs `crossray ARGS` in `dir` under a 30 s timeout: a hang shows as exit 124, not a stuck test.
CommandResult crossray(const std::string& args, const fs::path& dir, const std::string& env = "") {
  return cli_test::runCrossray(args, dir, dir, env + " timeout 30");
}

void write(const fs::path& path, const std::string& text) {
  std::ofstream(path, std::ios::binary) << text;
}

bool contains(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

// Every file in `dir` whose name starts with '.', the temporary files of atomic writes.
std::vector<std::string> hiddenFiles(const fs::path& dir) {
  std::vector<std::string> found;
  for (const auto& entry : fs::directory_iterator(dir)) {
    const std::string name = entry.path().filename().string();
    if (name[0] == '.') found.push_back(name);
  }
  return found;
}

const char* kSphere =
    "objects:\n"
    "  - shape: sphere\n";

struct Case {
  const char* name;
  std::string scene;
  std::string where;    // file:line:column the message must start with (after "error: ")
  std::string mention;  // and a part of it that names the value
};

// Extreme but finite camera values would reach Embree's ray.valid() assertion (Debian builds
// Embree with assertions on); the loader refuses them where the file gives them.
TEST(Hardening, ExtremeCamerasAreRefusedWhereTheFileGivesThem) {
  const fs::path dir = outputDir("Cameras");
  const Case cases[] = {
      {"eye", std::string("camera:\n  eye: [0, 0, 1e20]\n") + kSphere, "s.yaml:2:8", "1e+20"},
      {"hfov", std::string("camera:\n  horizontal_fov: 1e-20\n") + kSphere, "s.yaml:2:19",
       "narrower than the smallest"},
      {"vfov", std::string("camera:\n  vertical_fov: 1e-6\n") + kSphere, "s.yaml:2:17",
       "vertical field of view is 1e-06 degrees"},
      {"ortho",
       std::string("camera:\n  projection: orthographic\n  ortho_width: 1e300\n") + kSphere,
       "s.yaml:3:16", "beyond the largest ray coordinate"},
  };
  for (const Case& c : cases) {
    write(dir / "s.yaml", c.scene);
    const CommandResult r = crossray("trace s.yaml -o out.exr --quiet", dir);
    EXPECT_EQ(r.exitCode, 2) << c.name << ": " << r.err;
    EXPECT_TRUE(contains(r.err, "error: " + c.where + ": camera")) << c.name << ": " << r.err;
    EXPECT_TRUE(contains(r.err, c.mention)) << c.name << ": " << r.err;
    EXPECT_FALSE(fs::exists(dir / "out.exr")) << c.name;
  }
}

// The same guard for a glTF file the Khronos validator accepts: a camera with yfov 1e-20.
TEST(Hardening, GltfCameraWithATinyFieldOfViewIsRefused) {
  const fs::path dir = outputDir("GltfCamera");
  write(dir / "cam.gltf", R"({"asset": {"version": "2.0"}, "scene": 0,
    "scenes": [{"nodes": [0]}],
    "nodes": [{"camera": 0, "translation": [0, 0, 5]}],
    "cameras": [{"type": "perspective", "perspective": {"yfov": 1e-20, "znear": 0.1}}]})");
  const CommandResult r = crossray("trace cam.gltf -o out.exr --quiet", dir);
  EXPECT_EQ(r.exitCode, 2) << r.err;
  EXPECT_TRUE(contains(r.err, "cam.gltf: camera: the")) << r.err;
  EXPECT_TRUE(contains(r.err, "narrower than the smallest")) << r.err;
}

TEST(Hardening, FramesOverTheMemoryBudgetAreRefusedBeforeAllocating) {
  const fs::path dir = outputDir("Budget");
  write(dir / "big.yaml", "film: {width: 16384, height: 16384}\n");  // 2^28 pixels, nothing in it
  CommandResult r = crossray("trace big.yaml -o out.exr --quiet", dir);
  EXPECT_EQ(r.exitCode, 2) << r.err;
  EXPECT_TRUE(contains(r.err,
                       "the 16384x16384 frame (buffers, AOVs and output image) needs 36.0 GiB, "
                       "more than the memory budget of 16.0 GiB (CROSSRAY_MEMORY_LIMIT raises it)"))
      << r.err;
  write(dir / "small.yaml", std::string("film: {width: 200, height: 200}\n") + kSphere);
  r = crossray("trace small.yaml -o out.exr --quiet", dir, "CROSSRAY_MEMORY_LIMIT=1M");
  EXPECT_EQ(r.exitCode, 2) << r.err;
  EXPECT_TRUE(contains(r.err, "more than the memory budget of 1.0 MiB")) << r.err;
  r = crossray("raster small.yaml -o out.exr --quiet", dir, "CROSSRAY_MEMORY_LIMIT=1M");
  EXPECT_EQ(r.exitCode, 2) << r.err;
  EXPECT_TRUE(contains(r.err, "more than the memory budget of 1.0 MiB")) << r.err;
  r = crossray("trace small.yaml -o out.exr --quiet", dir, "CROSSRAY_MEMORY_LIMIT=lots");
  EXPECT_EQ(r.exitCode, 2) << r.err;
  EXPECT_TRUE(contains(r.err, "CROSSRAY_MEMORY_LIMIT is 'lots'")) << r.err;
  EXPECT_EQ(
      crossray("trace small.yaml -o out.exr --quiet", dir, "CROSSRAY_MEMORY_LIMIT=64M").exitCode,
      0);
}

// yaml-cpp 0.7's LoadAll allocates without end on text its parser cannot consume.
TEST(Hardening, OneCharacterTyposAreSyntaxErrorsWithTheirPlace) {
  const fs::path dir = outputDir("Typos");
  const Case cases[] = {
      {"lone comma", ",", "s.yaml:1:1", "unexpected ','"},
      {"comma after JSON", R"({"film": {"width": 16, "height": 16}},)", "s.yaml:1:38",
       "unexpected ','"},
      {"list then comma", "objects:\n  - shape: sphere\n,\n", "s.yaml:3:1", "YAML syntax error"},
      {"second document", "film: {width: 8}\n---\nfilm: {width: 9}\n", "s.yaml:2:1",
       "holds one YAML document"},
  };
  for (const Case& c : cases) {
    write(dir / "s.yaml", c.scene);
    const CommandResult r = crossray("trace s.yaml -o out.exr --quiet", dir);  // 124 if it hangs
    EXPECT_EQ(r.exitCode, 2) << c.name << ": " << r.err;
    EXPECT_TRUE(contains(r.err, "error: " + c.where + ": ")) << c.name << ": " << r.err;
    EXPECT_TRUE(contains(r.err, c.mention)) << c.name << ": " << r.err;
  }
}

TEST(Hardening, TaggedStringsAndNulBytesAreNotTakenAtFaceValue) {
  const fs::path dir = outputDir("Tags");
  write(dir / "s.yaml", "film:\n  width: !!str 16\n");
  CommandResult r = crossray("trace s.yaml -o out.exr --quiet", dir);
  EXPECT_EQ(r.exitCode, 2) << r.err;
  EXPECT_TRUE(contains(r.err, "s.yaml:2:10: ")) << r.err;
  EXPECT_TRUE(contains(r.err, "tagged tag:yaml.org,2002:str")) << r.err;
  write(dir / "part.yaml", kSphere);
  write(dir / "s.yaml",
        "include: \"part.yaml\\0.txt\"\n");  // the NUL would cut the name to part.yaml
  r = crossray("trace s.yaml -o out.exr --quiet", dir);
  EXPECT_EQ(r.exitCode, 2) << r.err;
  EXPECT_TRUE(contains(r.err, "s.yaml:1:10: ")) << r.err;
  EXPECT_TRUE(contains(r.err, "must not contain a NUL character (at character 10)")) << r.err;
}

TEST(Hardening, RadianceThatWouldOverflowIsRefusedWithItsPlace) {
  const fs::path dir = outputDir("Radiance");
  const Case cases[] = {
      {"light",
       std::string("lights:\n  - type: point\n    position: [0, 2, 2]\n    intensity: 1e308\n") +
           kSphere,
       "s.yaml:2:5", "light colour x intensity = 1e+308"},
      {"emission", std::string("materials:\n  hot: {emission: 1e39}\n") + kSphere, "s.yaml:2:19",
       "components must be in [0, 1e+15], got 1e+39"},
      {"ambient", std::string("ambient: 1e300\n") + kSphere, "s.yaml:1:10",
       "components must be in [0, 1e+15]"},
  };
  for (const Case& c : cases) {
    write(dir / "s.yaml", c.scene);
    const CommandResult r = crossray("trace s.yaml -o out.exr --quiet", dir);
    EXPECT_EQ(r.exitCode, 2) << c.name << ": " << r.err;
    EXPECT_TRUE(contains(r.err, "error: " + c.where + ": ")) << c.name << ": " << r.err;
    EXPECT_TRUE(contains(r.err, c.mention)) << c.name << ": " << r.err;
  }
}

// FIFOs would block a read forever: every path a user names must be a regular file.
TEST(Hardening, FifosAreRefusedWhereverAPathIsOpened) {
  const fs::path dir = outputDir("Fifos");
  ASSERT_EQ(mkfifo((dir / "fifo.png").c_str(), 0600), 0);
  ASSERT_EQ(mkfifo((dir / "fifo.exr").c_str(), 0600), 0);
  ASSERT_EQ(mkfifo((dir / "entry.json").c_str(), 0600), 0);
  write(dir / "tex.yaml", std::string("materials:\n  t: {diffuse_map: {file: fifo.png}}\n"
                                      "objects:\n  - {shape: sphere, material: t}\n"));
  CommandResult r = crossray("trace tex.yaml -o out.exr --quiet --strict", dir);
  EXPECT_EQ(r.exitCode, 2) << r.err;
  EXPECT_TRUE(contains(r.err, "fifo.png is not a regular file")) << r.err;
  write(dir / "env.yaml", std::string("environment: {equirect: fifo.png}\n") + kSphere);
  r = crossray("raster env.yaml -o out.exr --quiet --strict", dir);
  EXPECT_EQ(r.exitCode, 2) << r.err;
  EXPECT_TRUE(contains(r.err, "fifo.png is not a regular file")) << r.err;
  Image image(2, 2);
  writeImage((dir / "a.exr").string(), image);
  r = crossray("diff a.exr fifo.exr", dir);
  EXPECT_EQ(r.exitCode, 4) << r.err;
  EXPECT_TRUE(contains(r.err, "fifo.exr is not a regular file")) << r.err;
  r = crossray("report entry.json -o page.html", dir);
  EXPECT_EQ(r.exitCode, 2) << r.err;
  EXPECT_TRUE(contains(r.err, "entry.json is not a regular file")) << r.err;
  EXPECT_FALSE(fs::exists(dir / "page.html"));
}

// The checks follow the decoded data, never the file name: an EXR with NaN renamed .jpg.
TEST(Hardening, NanChecksFollowTheDataNotTheName) {
  const fs::path dir = outputDir("RenamedExr");
  Image image(4, 4);
  image.setBeauty(1, 2, Vec4f(std::numeric_limits<float>::quiet_NaN(), 0.0f, 0.0f, 1.0f));
  writeImage((dir / "nan.exr").string(), image);
  fs::rename(dir / "nan.exr", dir / "nan.jpg");
  CommandResult r = crossray("diff nan.jpg nan.jpg", dir);
  EXPECT_EQ(r.exitCode, 2) << r.err;
  EXPECT_TRUE(contains(r.err, "NaN/Inf values in image A, the first at (1, 2) channel R")) << r.err;
  write(dir / "tex.yaml",
        "materials:\n  t: {diffuse_map: {file: nan.jpg}}\nobjects:\n"
        "  - {shape: sphere, material: t}\n");
  r = crossray("trace tex.yaml -o out.exr --quiet --strict", dir);
  EXPECT_EQ(r.exitCode, 2) << r.err;
  EXPECT_TRUE(contains(r.err, "texture nan.jpg: 1 NaN and 0 infinite texels, the first at (1, 2)"))
      << r.err;
}

TEST(Hardening, OutputsNeverOverwriteAnInput) {
  const fs::path dir = outputDir("Overwrite");
  Image image(2, 2);
  image.setBeauty(1, 1, Vec4f(0.5f, 0.25f, 0.125f, 1.0f));
  writeImage((dir / "a.exr").string(), image);
  Image other = image;
  other.setBeauty(0, 0, Vec4f(1.0f));
  writeImage((dir / "b.exr").string(), other);
  const std::string before = slurp(dir / "a.exr");
  fs::create_directory(dir / "sub");
  // The same file by another spelling and through a link: by device and inode, not by name.
  fs::create_symlink(dir / "a.exr", dir / "link.exr");
  for (const char* output : {"a.exr", "./sub/../a.exr", "link.exr"}) {
    const CommandResult r = crossray(std::string("diff a.exr b.exr -o ") + output, dir);
    EXPECT_EQ(r.exitCode, 4) << output << ": " << r.err;
    EXPECT_TRUE(contains(r.err, "refusing to overwrite an input")) << r.err;
  }
  EXPECT_EQ(slurp(dir / "a.exr"), before);
  // A render's output may not be one of the files the render reads (here its texture).
  write(dir / "tex.yaml",
        "materials:\n  t: {diffuse_map: {file: a.exr}}\nobjects:\n"
        "  - {shape: sphere, material: t}\n");
  const CommandResult r = crossray("trace tex.yaml -o a.exr --quiet", dir);
  EXPECT_EQ(r.exitCode, 2) << r.err;
  EXPECT_TRUE(contains(r.err, "-o a.exr is the input file")) << r.err;
  EXPECT_EQ(slurp(dir / "a.exr"), before);
}

// max_depth 64 among glass objects grows the Whitted tree as 2^64 without a weight cutoff.
TEST(Hardening, DeepGlassRecursionIsBoundedByTheRayWeight) {
  const fs::path dir = outputDir("DeepGlass");
  std::string scene =
      "film: {width: 16, height: 12, spp: 1}\n"
      "camera: {eye: [0, 0, 6], look_at: [0, 0, 0]}\n"
      "render: {max_depth: 64}\n"
      "lights: [{type: point, position: [2, 4, 5]}]\n"
      "materials:\n  glass: {diffuse: 0, specular: 0, transmission: 1, ior: 1.5}\n"
      "objects:\n";
  for (int k = 0; k < 4; ++k) {
    scene += "  - {shape: sphere, material: glass, transform: [scale: 0.55, translate: [" +
             std::to_string(k % 2 ? 0.6 : -0.6) + ", " + std::to_string(k / 2 ? 0.6 : -0.6) +
             ", 0]]}\n";
  }
  write(dir / "s.yaml", scene);
  // Under the 30 s timeout (exit 124 otherwise): without the cutoff this does not finish.
  const CommandResult r = crossray("trace s.yaml -o out.exr", dir);
  EXPECT_EQ(r.exitCode, 0) << r.err;
}

// "Did you mean" compares the unknown name with every known one: over megabytes of names the
// edit distances alone would take minutes.
TEST(Hardening, DidYouMeanOverMegabytesOfNamesStaysFast) {
  const fs::path dir = outputDir("DidYouMean");
  std::string scene = "materials:\n";
  for (int k = 0; k < 20000; ++k) {
    scene += "  material_with_a_long_name_number_" + std::to_string(k) + "_" +
             std::string(20, 'x') + ": {}\n";
  }
  scene += "objects:\n  - {shape: sphere, material: " + std::string(1000, 'm') + "}\n";
  ASSERT_GT(scene.size(), std::size_t(1) << 20);
  write(dir / "s.yaml", scene);
  const CommandResult r = crossray("trace s.yaml -o out.exr --quiet", dir);  // 124 if it hangs
  EXPECT_EQ(r.exitCode, 2) << r.err.substr(0, 300);
  EXPECT_TRUE(contains(r.err, "s.yaml:20003:31: unknown material")) << r.err.substr(0, 300);
}

TEST(Hardening, RasterBudgetsTrianglesAndEnvironmentTextures) {
#if defined(__SANITIZE_ADDRESS__)
  // 17 million triangles take seconds in a release build and minutes under the sanitizers;
  // nothing here is about memory safety that the other tests do not cover.
  GTEST_SKIP() << "the triangle budget test runs in the release build only";
#endif
  const fs::path dir = outputDir("RasterBudget");
  std::string scene = "film: {width: 32, height: 24}\nrender: {tessellation: 256}\nobjects:\n";
  for (int k = 0; k < 9; ++k) {  // 2^21 triangles each at level 256
    scene += "  - {shape: torus, major_radius: 1, minor_radius: 0.3, transform: [translate: [" +
             std::to_string(k) + ", 0, -10]]}\n";
  }
  write(dir / "tori.yaml", scene);
  CommandResult r = crossray("raster tori.yaml -o out.exr --quiet", dir);
  EXPECT_EQ(r.exitCode, 2) << r.err;
  EXPECT_TRUE(contains(r.err, "triangles, more than its limit of 16777216")) << r.err;
  // A 16384 x 1 equirectangular image: the cube map's faces follow its smaller resolution.
  Image strip(16384, 1);
  writeImage((dir / "strip.exr").string(), strip);
  write(dir / "env.yaml", std::string("film: {width: 32, height: 24}\nrender: {max_depth: 1}\n"
                                      "environment: {equirect: strip.exr}\n") +
                              kSphere);
  r = crossray("raster env.yaml -o env.exr --quiet", dir);
  EXPECT_EQ(r.exitCode, 0) << r.err;
}

// Ctrl-C and kill during a long render: out within a second, no temporary file, the existing
// output as it was, 130 for SIGINT and 143 for SIGTERM.
// A background job of a non-interactive shell starts with SIGINT ignored, so a signal sent
// before crossray has installed its handlers (a slow start on a loaded machine) would be lost:
// wait until /proc shows SIGINT (bit 2) and SIGTERM (bit 15) caught.
constexpr const char* kWaitForHandlers =
    "i=0; while [ $i -lt 600 ]; do m=$(awk '/^SigCgt/{print $2}' /proc/$pid/status); "
    "[ -n \"$m\" ] && [ $(( 0x$m & 0x4002 )) -eq $(( 0x4002 )) ] && break; "
    "i=$((i + 1)); sleep 0.05; done; ";

TEST(Hardening, InterruptsCancelAtOnceAndLeaveNothingBehind) {
  const fs::path dir = outputDir("Interrupts");
  write(dir / "slow.yaml", std::string("film: {width: 1024, height: 768, spp: 64}\n"
                                       "camera: {eye: [0, 0, 4], look_at: [0, 0, 0]}\n"
                                       "lights: [{type: point, position: [2, 4, 5]}]\n") +
                               kSphere);
  write(dir / "out.exr", "the existing output\n");
  for (const auto& [signal, code] : {std::pair{"INT", 130}, std::pair{"TERM", 143}}) {
    const std::string script =
        std::string("cd '") + dir.string() + "' && ('" + CROSSRAY_EXECUTABLE +
        "' trace slow.yaml -o out.exr --quiet & pid=$!; " + kWaitForHandlers +
        "sleep 1.5; start=$(date +%s%N); kill -" + signal +
        " $pid; wait $pid; echo $? > code.txt; echo $(( ($(date +%s%N) - start) / 1000000 )) > "
        "ms.txt)";
    ASSERT_EQ(std::system(script.c_str()), 0);
    EXPECT_EQ(std::stoi(slurp(dir / "code.txt")), code) << signal;
    EXPECT_LT(std::stoi(slurp(dir / "ms.txt")), 1000) << signal << ": milliseconds to stop";
    EXPECT_TRUE(slurp(dir / "out.exr") == "the existing output\n")
        << signal << ": the output was replaced";
    write(dir / "out.exr", "the existing output\n");
    EXPECT_TRUE(hiddenFiles(dir).empty()) << signal << ": " << hiddenFiles(dir).front();
  }
}

}  // namespace
}  // namespace crossray
