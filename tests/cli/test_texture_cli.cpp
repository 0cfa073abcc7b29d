// Textures through both pipelines, end to end from scene files: texel values in closed form,
// the row-order rule, the handedness of normal maps on mirrored uvs, flat height maps, and
// bad textures (warning and fallback, or an error under --strict).
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "cli/cli_test_support.hpp"
#include "image/image_io.hpp"
#include "scene/gltf_test_support.hpp"

namespace crossray {
namespace {

namespace fs = std::filesystem;
using cli_test::CommandResult;

const fs::path kSource = CROSSRAY_SOURCE_DIR;
const char* const kPipelines[] = {"trace", "raster"};

fs::path writeScene(const fs::path& dir, const std::string& name, const std::string& text) {
  const fs::path path = dir / name;
  std::ofstream(path) << text;
  return path;
}

CommandResult crossray(const std::string& args, const fs::path& dir) {
  return cli_test::runCrossray(args, dir, dir);
}

double srgbToLinear(double v) {
  return v <= 0.04045 ? v / 12.92 : std::pow((v + 0.055) / 1.055, 2.4);
}

// An emissive unit square filling an orthographic 256 x 256 view of scenes/textures/checker.png:
// every pixel centre is a texel centre (7.17), so both pipelines return the texel itself, sRGB
// decoded. uv_scale [1, -1] with offset [0, 1] shows the file upright: the rectangle's
// v runs up (its parametrization) and t = 0 is the file's top row (docs/textures.md).
std::string checkerQuad(const std::string& mapExtra) {
  return "camera: {projection: orthographic, ortho_width: 1, eye: [0, 0, 2], look_at: [0, 0, 0]}\n"
         "film: {width: 256, height: 256, spp: 1}\n"
         "render: {shadows: false}\n"
         "materials:\n"
         "  screen:\n"
         "    diffuse: 0\n"
         "    emission: 1\n"
         "    emission_map: {file: '" +
         (kSource / "scenes/textures/checker.png").string() + "'" + mapExtra +
         "}\n"
         "objects:\n"
         "  - {shape: rectangle, width: 1, height: 1, material: screen}\n";
}

TEST(TextureCli, TexelCentresReturnTheTexelInBothPipelines) {
  const fs::path dir = cli_test::freshOutputDir("texture_cli", "texel_centres");
  const fs::path scene =
      writeScene(dir, "quad.yaml", checkerQuad(", uv_scale: [1, -1], uv_offset: [0, 1]"));
  const double light = srgbToLinear(230.0 / 255.0), dark = srgbToLinear(40.0 / 255.0);
  for (const char* pipeline : kPipelines) {
    const fs::path out = dir / (std::string(pipeline) + ".exr");
    const CommandResult r =
        crossray(std::string(pipeline) + " quad.yaml -o " + out.string() + " --quiet", dir);
    ASSERT_EQ(r.exitCode, 0) << pipeline << ": " << r.err;
    const Image image = readImage(out.string());
    // Float texels and a bilinear weight of exactly 0 at texel centres: 2e-6 covers the float
    // rounding of s and t (an ulp of 1 is 6e-8, times 256 texels) against the texel step.
    const double tol = 2e-6;
    // The top-left square of the file is red, the top-right green (tools/make-assets).
    EXPECT_NEAR(image.beauty(5, 5).r, light, tol) << pipeline;
    EXPECT_NEAR(image.beauty(5, 5).g, dark, tol) << pipeline;
    EXPECT_NEAR(image.beauty(250, 5).g, light, tol) << pipeline;
    EXPECT_NEAR(image.beauty(250, 5).r, dark, tol) << pipeline;
    // Square (1, 0) is dark, (1, 1) light, the bottom-left (0, 7) dark.
    EXPECT_NEAR(image.beauty(40, 5).g, dark, tol) << pipeline;
    EXPECT_NEAR(image.beauty(40, 40).g, light, tol) << pipeline;
    EXPECT_NEAR(image.beauty(5, 250).r, dark, tol) << pipeline;
  }
}

// Without the flip the rectangle shows row 0 of the file at v = 0, its bottom edge.
TEST(TextureCli, TheFirstRowOfTheFileIsTZero) {
  const fs::path dir = cli_test::freshOutputDir("texture_cli", "row_order");
  writeScene(dir, "quad.yaml", checkerQuad(""));
  for (const char* pipeline : kPipelines) {
    const fs::path out = dir / (std::string(pipeline) + ".exr");
    const CommandResult r =
        crossray(std::string(pipeline) + " quad.yaml -o " + out.string() + " --quiet", dir);
    ASSERT_EQ(r.exitCode, 0) << pipeline << ": " << r.err;
    const Image image = readImage(out.string());
    EXPECT_NEAR(image.beauty(5, 250).r, srgbToLinear(230.0 / 255.0), 2e-6)
        << pipeline;  // red: bottom-left
    EXPECT_NEAR(image.beauty(5, 250).g, srgbToLinear(40.0 / 255.0), 2e-6) << pipeline;
  }
}

// scenes/models/normal_tiles.gltf seen from straight above: tile A (x < 0) has its uvs as they
// are, tile B (x > 0) the same uvs mirrored in s, so its bumps are A's mirrored in x. The world
// normals must be mirrored too: N_B(x, z) = (-N_A.x, N_A.y, N_A.z) at N_A(-x, z). A wrong
// handedness (7.40) would mirror the z slopes as well, or none.
TEST(TextureCli, NormalMapsFollowMirroredUvs) {
  const fs::path dir = cli_test::freshOutputDir("texture_cli", "mirrored_normals");
  writeScene(dir, "tiles.yaml",
             "camera: {projection: orthographic, ortho_width: 4.4, eye: [0, 5, 0], look_at: [0, 0, "
             "0], up: [0, 0, -1]}\n"
             "film: {width: 220, height: 100, spp: 1}\n"
             "render: {shadows: false}\n"
             "lights: [{type: directional, direction: [0, -1, 0]}]\n"
             "objects:\n"
             "  - gltf: '" +
                 (kSource / "scenes/models/normal_tiles.gltf").string() + "'\n");
  for (const char* pipeline : kPipelines) {
    const fs::path out = dir / (std::string(pipeline) + ".exr");
    const CommandResult r =
        crossray(std::string(pipeline) + " tiles.yaml -o " + out.string() + " --quiet", dir);
    ASSERT_EQ(r.exitCode, 0) << pipeline << ": " << r.err;
    const Image image = readImage(out.string());
    int compared = 0;
    double largestSlope = 0.0;
    // The view spans x in [-2.2, 2.2]: pixel i and 219 - i are mirror images in x. Tile A covers
    // x in [-2.1, -0.1], i.e. pixels 5..104; the rows cover z in [-1, 1] within 0..99.
    for (int y = 5; y < 95; y += 3) {
      for (int x = 8; x < 100; x += 3) {
        const Vec3f a = image.normal(x, y), b = image.normal(219 - x, y);
        // Float normals from a 8-bit map; the tiles' texels are mirrored exactly, so the
        // normals agree to the float rounding of the tangent frame (1e-4 leaves 100x).
        EXPECT_NEAR(b.x, -a.x, 1e-4) << pipeline << " at " << x << "," << y;
        EXPECT_NEAR(b.y, a.y, 1e-4) << pipeline << " at " << x << "," << y;
        EXPECT_NEAR(b.z, a.z, 1e-4) << pipeline << " at " << x << "," << y;
        largestSlope = std::max(largestSlope, double(std::abs(a.z)));
        ++compared;
      }
    }
    EXPECT_GT(compared, 900) << pipeline;
    EXPECT_GT(largestSlope, 0.1) << pipeline << ": the normal map did not perturb the normals";
  }
}

// A flat height map (every texel 1/2) gives N = <0, 0, 1> in tangent space (7.30): the same
// image as no map, up to the float rounding of the tangent frame.
TEST(TextureCli, AFlatHeightMapChangesNothing) {
  const fs::path dir = cli_test::freshOutputDir("texture_cli", "flat_height");
  const std::string base =
      "camera: {eye: [0, 0.5, 4], look_at: [0, 0, 0]}\n"
      "film: {width: 96, height: 72, spp: 1}\n"
      "lights: [{type: point, position: [2, 3, 4]}]\n"
      "ambient: 0.05\n"
      "objects:\n"
      "  - {shape: sphere, material: m}\n"
      "  - {shape: torus, major_radius: 1.2, minor_radius: 0.2, material: m, transform: [{rotate: "
      "{axis: [1, 0, 0], angle: 70}}]}\n"
      "materials:\n"
      "  m:\n"
      "    diffuse: [0.7, 0.4, 0.2]\n"
      "    specular: 0.5\n"
      "    shininess: 40\n";
  writeScene(dir, "plain.yaml", base);
  writeScene(dir, "flat.yaml",
             base + "    height_map: '" + (kSource / "scenes/textures/flat_height.png").string() +
                 "'\n    bump_scale: 3\n");
  for (const char* pipeline : kPipelines) {
    const std::string p = pipeline;
    ASSERT_EQ(crossray(p + " plain.yaml -o " + p + "-plain.exr --quiet", dir).exitCode, 0);
    ASSERT_EQ(crossray(p + " flat.yaml -o " + p + "-flat.exr --quiet", dir).exitCode, 0);
    const Image a = readImage((dir / (p + "-plain.exr")).string()),
                b = readImage((dir / (p + "-flat.exr")).string());
    double largest = 0.0;
    for (int y = 0; y < a.height(); ++y) {
      for (int x = 0; x < a.width(); ++x) {
        const Vec4f d = glm::abs(a.beauty(x, y) - b.beauty(x, y));
        largest = std::max({largest, double(d.r), double(d.g), double(d.b)});
      }
    }
    // Gram-Schmidt and the normalization of the unchanged normal round (double in the
    // tracer, float in GL): 1e-5 is 100 float ulps of these values.
    EXPECT_LT(largest, 1e-5) << pipeline;
  }
}

// A texture that cannot be used: a warning naming it and the magenta-black fallback, exit 0;
// under --strict exit 2 and no image.
TEST(TextureCli, BadTexturesWarnOrFailUnderStrict) {
  const fs::path dir = cli_test::freshOutputDir("texture_cli", "bad_texture");
  std::ofstream(dir / "broken.png") << "not a png at all";
  writeScene(
      dir, "bad.yaml",
      "camera: {projection: orthographic, ortho_width: 1, eye: [0, 0, 2], look_at: [0, 0, 0]}\n"
      "film: {width: 8, height: 8}\n"
      "materials: {m: {diffuse: 0, emission: 1, emission_map: broken.png}}\n"
      "objects: [{shape: rectangle, material: m}]\n");
  for (const char* pipeline : kPipelines) {
    const std::string p = pipeline;
    const CommandResult lenient = crossray(p + " bad.yaml -o " + p + ".exr --quiet", dir);
    EXPECT_EQ(lenient.exitCode, 0) << p << ": " << lenient.err;
    EXPECT_NE(lenient.err.find("warning"), std::string::npos) << lenient.err;
    EXPECT_NE(lenient.err.find("broken.png"), std::string::npos) << lenient.err;
    EXPECT_NE(lenient.err.find("fallback"), std::string::npos) << lenient.err;
    const Image image = readImage((dir / (p + ".exr")).string());
    // The fallback's 8 x 8 texels are magenta (1, 0, 1) and black, one per pixel here.
    bool magenta = false, black = false;
    for (int y = 0; y < 8; ++y) {
      for (int x = 0; x < 8; ++x) {
        const Vec4f c = image.beauty(x, y);
        magenta = magenta || (c.r > 0.9f && c.g < 0.1f && c.b > 0.9f);
        black = black || (c.r < 0.1f && c.g < 0.1f && c.b < 0.1f);
      }
    }
    EXPECT_TRUE(magenta && black) << p << ": the fallback checkerboard is not visible";
    const CommandResult strict = crossray(p + " bad.yaml -o " + p + "-strict.exr --strict", dir);
    EXPECT_EQ(strict.exitCode, 2) << p << ": " << strict.err;
    EXPECT_NE(strict.err.find("broken.png"), std::string::npos) << strict.err;
    EXPECT_FALSE(fs::exists(dir / (p + "-strict.exr"))) << p;
  }
}

// A glTF quad in the z = 0 plane facing +z (counter-clockwise seen from +z), 2 x 2, with one
// material: base colour white, alpha `alpha`, alphaMode `mode`, doubleSided `doubleSided`.
std::string quadGltf(double alpha, const std::string& mode, bool doubleSided) {
  gltf_test::Buffer b;
  const std::size_t positions = b.add(std::vector<float>{-1, -1, 0, 1, -1, 0, 1, 1, 0, -1, 1, 0});
  const std::size_t indices = b.add(std::vector<std::uint16_t>{0, 1, 2, 0, 2, 3});
  return R"({"asset": {"version": "2.0"}, "buffers": [)" + b.embedded() + R"(],
    "bufferViews": [{"buffer": 0, "byteOffset": )" +
         std::to_string(positions) + R"(, "byteLength": 48},
                    {"buffer": 0, "byteOffset": )" +
         std::to_string(indices) + R"(, "byteLength": 12}],
    "accessors": [{"bufferView": 0, "componentType": 5126, "type": "VEC3", "count": 4, "min": [-1, -1, 0], "max": [1, 1, 0]},
                  {"bufferView": 1, "componentType": 5123, "type": "SCALAR", "count": 6}],
    "materials": [{"pbrMetallicRoughness": {"baseColorFactor": [1, 1, 1, )" +
         std::to_string(alpha) + R"(]},
                   "alphaMode": ")" +
         mode + R"(", "doubleSided": )" + (doubleSided ? "true" : "false") + R"(}],
    "meshes": [{"primitives": [{"attributes": {"POSITION": 0}, "indices": 1, "material": 0}]}],
    "nodes": [{"mesh": 0}], "scenes": [{"nodes": [0]}], "scene": 0})";
}

// The quad seen from +z (its front) or -z: which pixels of a 9 x 9 view hit it (the id AOV).
int coveredPixels(const fs::path& dir, const std::string& pipeline, const std::string& model,
                  double eyeZ) {
  writeScene(dir, "view.yaml",
             "camera: {projection: orthographic, ortho_width: 3.3, eye: [0, 0, " +
                 std::to_string(eyeZ) +
                 "], look_at: [0, 0, 0]}\n"
                 "film: {width: 9, height: 9, spp: 1}\n"
                 "lights: [{type: directional, direction: [0, 0, -1]}]\n"
                 "objects: [{gltf: " +
                 model + "}]\n");
  const CommandResult r = crossray(pipeline + " view.yaml -o view.exr --quiet", dir);
  EXPECT_EQ(r.exitCode, 0) << pipeline << ": " << r.err;
  if (r.exitCode != 0) return -1;
  const Image image = readImage((dir / "view.exr").string());
  int covered = 0;
  for (int y = 0; y < 9; ++y) {
    for (int x = 0; x < 9; ++x) covered += image.objectId(x, y) != 0 ? 1 : 0;
  }
  return covered;
}

// glTF alphaMode MASK against alphaCutoff (0.5 by default), and doubleSided false: both
// pipelines drop the masked quad and the back of the single-sided one. The quad spans 2 of
// the view's 3.3 units: the 5 x 5 middle pixels (centres within +-0.73; the next at +-1.1,
// so no pixel centre lies on an edge, where the two rasterization rules may differ).
TEST(TextureCli, AlphaMaskAndSingleSidedMaterials) {
  const fs::path dir = cli_test::freshOutputDir("texture_cli", "alpha_sides");
  gltf_test::writeFile(dir / "opaque.gltf", quadGltf(0.3, "OPAQUE", true));
  gltf_test::writeFile(dir / "kept.gltf", quadGltf(0.7, "MASK", true));
  gltf_test::writeFile(dir / "masked.gltf", quadGltf(0.3, "MASK", true));
  gltf_test::writeFile(dir / "one_sided.gltf", quadGltf(1.0, "OPAQUE", false));
  for (const char* pipeline : kPipelines) {
    const std::string p = pipeline;
    EXPECT_EQ(coveredPixels(dir, p, "opaque.gltf", 3.0), 25) << p << ": OPAQUE ignores alpha";
    EXPECT_EQ(coveredPixels(dir, p, "kept.gltf", 3.0), 25) << p << ": alpha 0.7 passes the cutoff";
    EXPECT_EQ(coveredPixels(dir, p, "masked.gltf", 3.0), 0) << p << ": alpha 0.3 is masked";
    EXPECT_EQ(coveredPixels(dir, p, "one_sided.gltf", 3.0), 25) << p << ": the front";
    EXPECT_EQ(coveredPixels(dir, p, "one_sided.gltf", -3.0), 0) << p << ": the back is culled";
    EXPECT_EQ(coveredPixels(dir, p, "opaque.gltf", -3.0), 25) << p << ": double-sided";
  }
}

}  // namespace
}  // namespace crossray
