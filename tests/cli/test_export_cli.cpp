// `crossray export` as a command, whatever the format: it never overwrites an input (with its
// main file or with a side file), its summary line, and its bound on --tessellation.
#include <gtest/gtest.h>

#include <fstream>
#include <string>

#include "cli/cli_test_support.hpp"

namespace crossray::cli_test {
namespace {

const fs::path kScene = fs::path(CROSSRAY_SOURCE_DIR) / "scenes" / "three_spheres.yaml";

TEST(ExportCli, SummarySaysOneSideFile) {
  const fs::path dir = freshOutputDir("ExportCli", "Summary");
  const CommandResult r = runCrossray("export '" + kScene.string() + "' -o s.gltf", dir, dir);
  ASSERT_EQ(r.exitCode, 0) << r.err;
  // three_spheres has no texture maps: the buffer s.bin is the one side file.
  EXPECT_NE(r.out.find("crossray export: wrote s.gltf and 1 side file (gltf, "), std::string::npos)
      << r.out;
  EXPECT_TRUE(fs::exists(dir / "s.bin"));
}

TEST(ExportCli, ASideFileNeverOverwritesAnInput) {
  const fs::path dir = freshOutputDir("ExportCli", "SideFile");
  // a.gltf reads its buffer from b.bin (exported as b.gltf + b.bin, then renamed).
  ASSERT_EQ(runCrossray("export '" + kScene.string() + "' -o b.gltf", dir, dir).exitCode, 0);
  fs::rename(dir / "b.gltf", dir / "a.gltf");
  const std::string buffer = slurp(dir / "b.bin");
  // Exported as b.gltf, a.gltf's side file would be b.bin: its own buffer.
  const CommandResult r = runCrossray("export a.gltf -o b.gltf", dir, dir);
  EXPECT_EQ(r.exitCode, 2) << r.err;
  EXPECT_NE(r.err.find("the side file b.bin of -o b.gltf is the input file"), std::string::npos)
      << r.err;
  EXPECT_EQ(slurp(dir / "b.bin"), buffer);
  EXPECT_FALSE(fs::exists(dir / "b.gltf"));
  // The main file is checked as before.
  const CommandResult main = runCrossray("export a.gltf --to pbrt -o a.gltf", dir, dir);
  EXPECT_EQ(main.exitCode, 2) << main.err;
  EXPECT_NE(main.err.find("-o a.gltf is the input file"), std::string::npos) << main.err;
}

TEST(ExportCli, TessellationIsBoundedAsInSceneFiles) {
  const fs::path dir = freshOutputDir("ExportCli", "Tessellation");
  // The scene file's own bound (kMaxTessellationLevel), as raster's and check's: a torus at
  // 256 is 2 million triangles; at the 1024 the command allowed before, 33 million (some 3 GB
  // of mesh, more than the raster path's limit of 2^24 triangles).
  const CommandResult r =
      runCrossray("export '" + kScene.string() + "' --tessellation 257 -o s.xml", dir, dir);
  EXPECT_EQ(r.exitCode, 1) << r.err;
  EXPECT_NE(r.err.find("--tessellation"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(dir / "s.xml"));
}

TEST(ExportCli, TessellationsAreHeldToTheMemoryBudget) {
  const fs::path dir = freshOutputDir("ExportCli", "MemoryBudget");
  {
    std::ofstream scene(dir / "ring.yaml");
    scene << "objects: [{shape: torus, major_radius: 1, minor_radius: 0.25}]\n";
  }
  // Level 64: 257^2 vertices, some 14 MB planned (216 bytes a vertex, 52 a triangle).
  const CommandResult small = runCrossray("export ring.yaml --tessellation 64 -o small.pbrt", dir,
                                          dir, "CROSSRAY_MEMORY_LIMIT=64M");
  EXPECT_EQ(small.exitCode, 0) << small.err;
  // Level 256: 1025^2 vertices, some 330 MB: more than 64 MiB, refused before anything is
  // written, by every format that tessellates a torus (POV-Ray has a torus primitive).
  for (const std::string out : {"ring.xml", "ring.pbrt", "ring.gltf"}) {
    const CommandResult r = runCrossray("export ring.yaml --tessellation 256 -o " + out, dir, dir,
                                        "CROSSRAY_MEMORY_LIMIT=64M");
    EXPECT_EQ(r.exitCode, 2) << out << ": " << r.err;
    EXPECT_NE(r.err.find("the export's tessellated meshes up to object 1 (torus) needs "),
              std::string::npos)
        << r.err;
    EXPECT_FALSE(fs::exists(dir / out)) << out;
  }
}

}  // namespace
}  // namespace crossray::cli_test
