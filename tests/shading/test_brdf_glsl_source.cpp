// The raster path's copy of the shared shading source: the embedded text must be the files'
// bytes, and
// that text must compile as GLSL 4.50 (checked with glslangValidator when it is installed).
#include <gtest/gtest.h>

#include <unistd.h>

#include <cstdlib>
#include <fstream>
#include <iterator>
#include <sstream>
#include <string>

#include "shading/brdf_glsl_source.hpp"

namespace crossray {
namespace {

std::string readFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  EXPECT_TRUE(in) << "cannot open " << path;
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

TEST(BrdfGlslSource, EmbedsTheFilesByteForByte) {
  const std::string dir = std::string(CROSSRAY_SOURCE_DIR) + "/src/shading/";
  EXPECT_EQ(std::string(kBrdfGlslPrelude), readFile(dir + "brdf_prelude.glsl"));
  EXPECT_EQ(std::string(kBrdfGlslTerms), readFile(dir + "brdf_terms.glsl"));
  EXPECT_EQ(std::string(kBrdfGlslLights), readFile(dir + "lights.glsl"));
  EXPECT_EQ(std::string(kBrdfGlslMaterials), readFile(dir + "materials.glsl"));
  EXPECT_EQ(std::string(kBrdfGlslShadingEquation), readFile(dir + "shading_equation.glsl"));
  std::string all;
  for (const char* file : {"brdf_prelude.glsl", "brdf_terms.glsl", "lights.glsl", "materials.glsl",
                           "shading_equation.glsl"}) {
    all += readFile(dir + file);
  }
  EXPECT_EQ(sharedShadingGlsl(), all);
}

bool haveGlslang() { return std::system("glslangValidator -v > /dev/null 2>&1") == 0; }

// Compiles "#version 450 core" + the shared source + body as one shader of the given stage.
void expectCompiles(const std::string& stage, const std::string& body) {
  const std::string base = ::testing::TempDir() + "crossray_brdf_" + std::to_string(getpid());
  const std::string shader = base + "." + stage;
  const std::string log = base + "_" + stage + ".log";
  {
    std::ofstream out(shader, std::ios::binary);
    out << "#version 450 core\n" << sharedShadingGlsl() << body;
  }
  const int status = std::system(("glslangValidator " + shader + " > " + log + " 2>&1").c_str());
  EXPECT_EQ(status, 0) << readFile(log);
  std::remove(shader.c_str());
  std::remove(log.c_str());
}

TEST(BrdfGlslSource, CompilesAsGlsl450InFragmentAndVertexShaders) {
  if (!haveGlslang()) GTEST_SKIP() << "glslangValidator not installed (Debian: glslang-tools)";
  // Each stage calls the per-light functions so that their bodies are type-checked in use.
  expectCompiles("frag", R"(
layout(location = 0) in vec3 vN;
layout(location = 1) in vec3 vL;
layout(location = 2) in vec3 vV;
layout(location = 0) out vec4 colour;
void main() {
  vec3 N = normalize(vN), L = normalize(vL), V = normalize(vV);
  vec3 eta = eta_FromSpecular(vec3(0.04));
  vec3 k = BlinnPhong_PerLight(N, L, V, vec3(0.5), vec3(1.0), 32.0, false)
         + Phong_PerLight(N, L, V, vec3(0.5), vec3(1.0), 32.0, true)
         + CookTorrance_PerLight(N, L, V, vec3(0.5), vec3(1.0), eta, 0.3, 0.5, true)
         + CookTorranceAnisotropic_PerLight(N, vec3(1.0, 0.0, 0.0), L, V, vec3(0.5),
                                            vec3(1.0), eta, 0.2, 0.4, 0.5, false);
  Refraction r = Refract_Snell(N, L, 1.0, 1.5);
  colour = vec4(k * Attenuation_Distance(2.0, vec3(1.0, 0.0, 0.5))
                  * Attenuation_Spot(vec3(0.0, 0.0, -1.0), L, 8.0)
                + (r.totalInternalReflection ? vec3(0.0) : r.direction), 1.0);
}
)");
  expectCompiles("vert", R"(
layout(location = 0) in vec3 position;
layout(location = 1) in vec3 normal;
layout(location = 0) out vec3 primary;
void main() {
  vec3 L = normalize(vec3(1.0) - position), V = normalize(-position);
  primary = BlinnPhong_PerLight(normal, L, V, vec3(0.8), vec3(0.2), 16.0, false);
  gl_Position = vec4(position + Reflect_Mirror(normal, L), 1.0);
}
)");
}

}  // namespace
}  // namespace crossray
