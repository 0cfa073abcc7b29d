// The raster path against closed forms and against the ray tracer.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <string>

#include "math/errors.hpp"
#include "raster/raster_render.hpp"
#include "raster/raster_testing.hpp"
#include "scene/scene_loader.hpp"
#include "scene/scene_textures.hpp"
#include "texture/texture_library.hpp"
#include "trace/render.hpp"

namespace crossray {
namespace {

const std::string kHeader = R"(
camera:
  eye: [0, 0, 5]
  look_at: [0, 0, 0]
  up: [0, 1, 0]
  horizontal_fov: 30
film:
  width: 65
  height: 65
  spp: 1
)";

std::size_t pixel(int i, int j) { return std::size_t(j) * 65 + std::size_t(i); }  // kHeader's

std::size_t centre(const Frame& f) {
  return std::size_t(f.height() / 2) * std::size_t(f.width()) + std::size_t(f.width() / 2);
}

TEST(RasterRender, DiffuseSphereCentrePixelIsDCNdotL) {
  // Odd size: the centre pixel's centre is on the optical axis, which meets the sphere at
  // (0, 0, 1) where N = +z. L = normalize(1, 0, 1), so N.L = 1/sqrt(2).
  const SceneDesc scene = loadSceneFromString(kHeader + R"(
lights:
  - type: directional
    direction: [-1, 0, -1]
    color: [1, 0.8, 0.6]
materials:
  matte:
    diffuse: [0.6, 0.5, 0.4]
    specular: 0
objects:
  - shape: sphere
    material: matte
)",
                                              "diffuse_sphere.yaml");
  RasterOptions options;
  options.tessellationLevel = 64;
  const RasterResult r = rasterScene(scene, options);
  const std::size_t c = centre(r.frame);
  ASSERT_EQ(r.frame.objectId[c], 1u);
  const Vec3 L = glm::normalize(Vec3(1, 0, 1));
  const Vec3 D(0.6, 0.5, 0.4), C(1, 0.8, 0.6);
  // With the fragment's own (renormalized, §7.7.3) normal the shading is D C (N.L) to float
  // precision: a few roundings of 6e-8 each, 1e-6 relative.
  const Vec3 N(r.frame.normal[c]);
  for (int i = 0; i < 3; ++i) {
    EXPECT_NEAR(r.frame.rgba[c][i], D[i] * C[i] * glm::dot(N, L), 1e-6 * D[i] * C[i]) << i;
  }
  // The interpolated normal differs from the sphere's by the tessellation's second-order
  // error: level 64 cuts circles into 256 segments of delta = 0.0245 rad, and linear
  // interpolation of unit normals errs by at most delta^2 / 8 = 7.5e-5 rad.
  EXPECT_NEAR(N.z, 1.0, 1e-4);
  EXPECT_LT(std::hypot(N.x, N.y), 1e-4);
  for (int i = 0; i < 3; ++i) {
    EXPECT_NEAR(r.frame.rgba[c][i], D[i] * C[i] / std::sqrt(2.0), 1e-4 * D[i] * C[i]) << i;
  }
  EXPECT_NEAR(r.frame.depth[c], 4.0, 1e-4);  // distance eye -> (0, 0, 1), same bound
  EXPECT_EQ(r.frame.rgba[c].a, 1.0f);
  EXPECT_EQ(r.frame.objectId[0], 0u);  // corner: background
  EXPECT_EQ(r.frame.rgba[0].a, 0.0f);
  EXPECT_TRUE(std::isinf(r.frame.depth[0]));
}

// An OBJ arrowhead quad (tests/scene/data/meshes/dart.obj) facing the camera: ear clipping
// leaves its notch empty in both pipelines, where a fan would fill the convex hull.
TEST(RasterRender, ConcaveObjQuadKeepsItsNotchInBothPipelines) {
  const SceneDesc scene =
      loadSceneFromString(kHeader + R"(
objects:
  - {shape: mesh, file: meshes/dart.obj}
)",
                          std::string(CROSSRAY_SOURCE_DIR) + "/tests/scene/data/dart.yaml");
  EXPECT_TRUE(scene.warnings.empty());
  const RasterResult raster = rasterScene(scene, RasterOptions{});
  const TraceResult trace = traceScene(scene, TraceOptions{});
  // Pixel (i, j) sees the plane z = 0 at x = (i - 32) s, y = (32 - j) s with the pixel size
  // s = 2 (5 tan 15 deg) / 65 = 0.0412. Column 11 is x = -0.866: in the notch for
  // -0.73 < y < 0.73 (between the edges to the reflex corner (-0.5, 0)), in the dart below.
  for (const Frame* f : {&raster.frame, &trace.frame}) {
    EXPECT_EQ(f->objectId[pixel(32, 32)], 1u);  // (0, 0)
    EXPECT_EQ(f->objectId[pixel(11, 32)], 0u);  // (-0.866, 0): inside the hull, not the dart
    EXPECT_EQ(f->objectId[pixel(11, 27)], 0u);  // (-0.866, 0.206)
    EXPECT_EQ(f->objectId[pixel(11, 52)], 1u);  // (-0.866, -0.825): the dart's lower barb
    EXPECT_EQ(f->objectId[pixel(11, 12)], 1u);  // (-0.866, 0.825): the upper barb
  }
}

// tests/scene/data/meshes/roof.obj: two quads in one smoothing group, meeting at right angles
// at the ridge x = 0, z = 1, without normals in the file. The loader averages them (7.24):
// A = +z at the ridge, B = (1, 0, 1) / sqrt 2 at the right eave x = 1, so on the right face
// the interpolated normal (6.61) is (1 - x) A + x B on both of its triangles, normalized.
// An orthographic camera down -z puts pixel (i, j) over x = (i - 32) / 10, y = (32 - j) / 10.
TEST(RasterRender, SmoothObjNormalIsTheInterpolatedVertexNormalInBothPipelines) {
  const std::string header = R"(
camera: {projection: orthographic, eye: [0, 0, 5], look_at: [0, 0, 0], up: [0, 1, 0],
         ortho_width: 6.5}
film: {width: 65, height: 65, spp: 1}
)";
  const std::string data = std::string(CROSSRAY_SOURCE_DIR) + "/tests/scene/data/";
  const SceneDesc smooth = loadSceneFromString(
      header + "objects:\n  - {shape: mesh, file: meshes/roof.obj}\n", data + "roof.yaml");
  const SceneDesc flat = loadSceneFromString(
      header + "objects:\n  - {shape: mesh, file: meshes/roof.obj, vertex_normals: flat}\n",
      data + "roof_flat.yaml");
  const double k = 1.0 / std::sqrt(2.0);
  const auto expected = [&](double x) {
    return glm::normalize((1.0 - x) * Vec3(0, 0, 1) + x * Vec3(k, 0, k));
  };
  // x = 0.5 is halfway: (sin 22.5 deg, 0, cos 22.5 deg).
  EXPECT_NEAR(expected(0.5).x, std::sin(kPi / 8.0), 1e-15);
  const TraceResult trace = traceScene(smooth, TraceOptions{});
  const RasterResult raster = rasterScene(smooth, RasterOptions{});
  const TraceResult traceFlat = traceScene(flat, TraceOptions{});
  const RasterResult rasterFlat = rasterScene(flat, RasterOptions{});
  for (const int i : {34, 37, 41}) {  // x = 0.2, 0.5, 0.9
    const double x = (i - 32) / 10.0;
    const std::size_t p = pixel(i, 30);  // y = 0.2, off the quad's diagonal
    const Vec3 n = expected(x);
    const Vec3 left(-n.x, n.y, n.z);  // the mirror image on the left face
    const std::size_t q = pixel(64 - i, 30);
    ASSERT_EQ(trace.frame.objectId[p], 1u);
    // The tracer: double precision, rounded once to the float layer.
    for (int c = 0; c < 3; ++c) {
      EXPECT_NEAR(trace.frame.normal[p][c], n[c], 2e-7) << i << " " << c;
      EXPECT_NEAR(trace.frame.normal[q][c], left[c], 2e-7) << i << " " << c;
    }
    // The raster path: float vertex normals interpolated per fragment and renormalized, a
    // few float roundings of 6e-8 each.
    for (int c = 0; c < 3; ++c) {
      EXPECT_NEAR(raster.frame.normal[p][c], n[c], 1e-6) << i << " " << c;
      EXPECT_NEAR(raster.frame.normal[q][c], left[c], 1e-6) << i << " " << c;
    }
    // vertex_normals: flat shades the face with its own normal in both.
    for (const Frame* f : {&traceFlat.frame, &rasterFlat.frame}) {
      EXPECT_NEAR(f->normal[p].x, k, 1e-6);
      EXPECT_NEAR(f->normal[p].z, k, 1e-6);
      EXPECT_NEAR(f->normal[q].x, -k, 1e-6);
    }
  }
}

// Small spheres at known positions: their pixel centroids (object id layer) in the raster
// image and in the ray tracer's (maxDepth 0) image.
TEST(RasterRender, CameraAgreesWithTheRayTracer) {
  std::string text = R"(
camera:
  eye: [1, 2, 6]
  look_at: [0, 0.3, 0]
  up: [0, 1, 0]
  horizontal_fov: 55
film:
  width: 160
  height: 100
  spp: 1
render:
  max_depth: 0
lights:
  - type: directional
    direction: [0, -1, -1]
objects:
)";
  const double positions[][3] = {
      {0, 0, 0}, {-2, 1, -1}, {1.5, -0.5, 1}, {2, 1.4, -2}, {-1.2, -0.8, 1.5}};
  for (const auto& p : positions) {
    text += "  - shape: sphere\n    radius: 0.12\n    transform:\n      - translate: [" +
            std::to_string(p[0]) + ", " + std::to_string(p[1]) + ", " + std::to_string(p[2]) +
            "]\n";
  }
  const SceneDesc scene = loadSceneFromString(text, "camera_spheres.yaml");
  RasterOptions options;
  options.tessellationLevel = 32;
  const RasterResult raster = rasterScene(scene, options);
  const TraceResult trace = traceScene(scene, TraceOptions{});
  for (std::uint32_t id = 1; id <= 5; ++id) {
    double rx = 0, ry = 0, rn = 0, tx = 0, ty = 0, tn = 0;
    for (int y = 0; y < 100; ++y) {
      for (int x = 0; x < 160; ++x) {
        const std::size_t i = std::size_t(y) * 160 + std::size_t(x);
        if (raster.frame.objectId[i] == id) rx += x, ry += y, rn += 1;
        if (trace.frame.objectId[i] == id) tx += x, ty += y, tn += 1;
      }
    }
    ASSERT_GT(tn, 10) << id;
    ASSERT_GT(rn, 10) << id;
    // Both sample at the same pixel centres; they differ only by pixels along the outline
    // that the tessellated sphere (256 segments of a circle, inscribed: 3e-4 of the radius
    // inside) misses. A whole outline pixel more or less moves a ~50-pixel centroid by
    // ~0.02 px; 0.1 px leaves room for a few and still catches a half-pixel offset or flip.
    EXPECT_NEAR(rx / rn, tx / tn, 0.1) << id;
    EXPECT_NEAR(ry / rn, ty / tn, 0.1) << id;
    EXPECT_NEAR(rn, tn, 0.1 * tn) << id;
  }
}

// The direct-lighting images of both pipelines agree pixel by pixel away from silhouettes:
// every light type, both BRDFs (the anisotropic one too), ambient and emission.
TEST(RasterRender, DirectLightingAgreesWithTheRayTracer) {
  SceneDesc scene = loadSceneFromString(R"(
camera:
  eye: [0, 1, 6]
  look_at: [0, 0, 0]
  up: [0, 1, 0]
  horizontal_fov: 45
film:
  width: 120
  height: 80
  spp: 1
render:
  max_depth: 0
  shadows: false
ambient: 0.05
lights:
  - {type: point, position: [3, 4, 4], color: [1, 0.9, 0.8], attenuation: [1, 0, 0.01]}
  - {type: spot, position: [-3, 3, 3], direction: [1, -1, -1], spot_exponent: 4, color: 0.7}
  - {type: directional, direction: [1, -1, -1], color: 0.3}
materials:
  plastic: {diffuse: [0.7, 0.2, 0.1], specular: 0.4, shininess: 30, emission: 0.02}
  metal: {model: cook_torrance, diffuse: [0.2, 0.3, 0.6], specular: [0.6, 0.5, 0.3], roughness: 0.25, diffuse_fraction: 0.3}
  brushed: {model: cook_torrance, diffuse: 0.3, specular: 0.5, roughness: [0.15, 0.5], diffuse_fraction: 0.2}
objects:
  - {shape: sphere, material: plastic, transform: [{translate: [-2.2, 0, 0]}]}
  - {shape: sphere, material: metal}
  - {shape: sphere, material: brushed, transform: [{translate: [2.2, 0, 0]}]}
)",
                                        "agreement.yaml");
  RasterOptions options;
  options.tessellationLevel = 64;
  const RasterResult raster = rasterScene(scene, options);
  const TraceResult trace = traceScene(scene, TraceOptions{});
  const int w = 120, h = 80;
  int compared = 0;
  double worst = 0.0;
  for (int y = 1; y < h - 1; ++y) {
    for (int x = 1; x < w - 1; ++x) {
      const std::size_t i = std::size_t(y) * w + std::size_t(x);
      const std::uint32_t id = trace.frame.objectId[i];
      bool interior = id != 0;
      for (int dy = -1; dy <= 1; ++dy)
        for (int dx = -1; dx <= 1; ++dx) {
          const std::size_t j = std::size_t(y + dy) * w + std::size_t(x + dx);
          interior = interior && trace.frame.objectId[j] == id && raster.frame.objectId[j] == id;
        }
      if (!interior) continue;
      for (int k = 0; k < 3; ++k) {
        const double t = trace.frame.rgba[i][k], r = raster.frame.rgba[i][k];
        // The raster's normal and point are the tessellation's: at level 64 the normal errs
        // by up to 7.5e-5 rad and the point by 7.5e-5 radii; the sharpest lobe here
        // (roughness 0.15) amplifies a normal error by ~2 / m^2 ~ 90: ~1e-2 relative, plus
        // the float evaluation (1e-5). 2e-2 relative to the pixel, or 2e-3 absolute.
        const double diff = std::abs(t - r) / (2e-2 * std::max(t, 0.1));
        worst = std::max(worst, diff);
        EXPECT_LE(diff, 1.0) << "pixel " << x << "," << y << " channel " << k << ": trace " << t
                             << " raster " << r;
      }
      ++compared;
    }
  }
  EXPECT_GT(compared, 1500);
  std::printf("compared %d pixels, largest difference / tolerance %.3f\n", compared, worst);
}

// Phong's lobe (7.7) and Blinn's (7.8) on the same sphere, specular only, in both pipelines:
// at the centre pixel N = V, so R = N and Phong's lobe is cos^m(a) where Blinn's is
// cos^m(a/2) (H halfway between N and L); both peak at the pixel where R.L is largest
// (R.L = 1 exactly where N = H), and the two pipelines agree pixel by pixel.
TEST(RasterRender, PhongAndBlinnPhongHighlightsAgreeWithTheClosedFormAndTheRayTracer) {
  const double a = 0.6, m = 10.0;  // L at angle a from the centre pixel's normal
  const Vec3 light(std::sin(a), 0.0, std::cos(a));
  const Vec3 S(0.9, 0.7, 0.5);
  struct Renders {
    TraceResult trace;
    RasterResult raster;
  };
  const auto render = [&](const std::string& model) {
    SceneDesc scene = loadSceneFromString(kHeader + R"(
lights:
  - type: directional
    direction: [0, 0, -1]
materials:
  shiny: {model: )" + model + R"(, diffuse: 0, specular: [0.9, 0.7, 0.5], shininess: 10}
objects:
  - shape: sphere
    material: shiny
)",
                                          model + ".yaml");
    scene.lights[0].direction = -light;  // the exact unit vector the closed forms use
    RasterOptions options;
    options.tessellationLevel = 64;
    return Renders{traceScene(scene, TraceOptions{}), rasterScene(scene, options)};
  };
  const Renders phongImages = render("phong");
  const Renders blinnImages = render("blinn_phong");
  const Frame& tracePhong = phongImages.trace.frame;
  const Frame& rasterPhong = phongImages.raster.frame;
  const Frame& traceBlinn = blinnImages.trace.frame;
  const Frame& rasterBlinn = blinnImages.raster.frame;
  const std::size_t c = centre(tracePhong);
  ASSERT_EQ(tracePhong.objectId[c], 1u);
  ASSERT_EQ(rasterPhong.objectId[c], 1u);
  const double NoL = light.z;                       // N = V = +z at the centre pixel
  const double NoH = std::sqrt((1.0 + NoL) / 2.0);  // cos(a/2)
  for (int k = 0; k < 3; ++k) {
    const double phong = S[k] * std::pow(NoL, m), blinn = S[k] * std::pow(NoH, m);
    EXPECT_NEAR(tracePhong.rgba[c][k], phong, 1e-6 * phong) << k;
    EXPECT_NEAR(traceBlinn.rgba[c][k], blinn, 1e-6 * blinn) << k;
    // The narrower lobe: cos^10(0.6) = 0.147 against cos^10(0.3) = 0.633 (per unit S).
    EXPECT_NEAR(traceBlinn.rgba[c][k] - tracePhong.rgba[c][k], blinn - phong, 2e-6 * blinn) << k;
    // The raster normal errs by up to 1e-4 rad (DiffuseSphereCentrePixelIsDCNdotL), which the
    // lobe amplifies by m tan(a) = 6.8 for Blinn and twice that for Phong (R turns by twice
    // the normal's error): 2e-3 relative.
    EXPECT_NEAR(rasterPhong.rgba[c][k], phong, 2e-3 * phong) << k;
    EXPECT_NEAR(rasterBlinn.rgba[c][k], blinn, 2e-3 * blinn) << k;
  }
  // The peak: over the sphere's pixels, R.L from the tracer's normal (the unit sphere at the
  // origin: the point is its normal) and V toward the eye (0, 0, 5).
  const auto RoL = [&](std::size_t i) {
    const Vec3 N(tracePhong.normal[i]);
    const Vec3 V = glm::normalize(Vec3(0.0, 0.0, 5.0) - N);
    return glm::dot(2.0 * glm::dot(N, V) * N - V, light);
  };
  const auto brightest = [](const Frame& f) {
    std::size_t best = 0;
    for (std::size_t i = 0; i < f.rgba.size(); ++i) {
      if (f.rgba[i].r > f.rgba[best].r) best = i;
    }
    return best;
  };
  std::size_t peak = c;
  for (std::size_t i = 0; i < tracePhong.rgba.size(); ++i) {
    if (tracePhong.objectId[i] == 1u && RoL(i) > RoL(peak)) peak = i;
  }
  // The peak is in the middle row (the plane of the eye, N and L); its pixels are about
  // 0.04 rad of normal apart there, so R, turning twice as fast, is within 0.045 rad of L at
  // the nearest pixel centre: R.L > 1 - 0.045^2 / 2.
  EXPECT_GT(RoL(peak), 1.0 - 1e-3);
  EXPECT_NE(peak, c);
  EXPECT_EQ(brightest(tracePhong), peak);
  EXPECT_EQ(brightest(rasterPhong), peak);
  EXPECT_EQ(brightest(traceBlinn), peak);
  EXPECT_EQ(brightest(rasterBlinn), peak);
  for (int k = 0; k < 3; ++k) {
    const double phong = S[k] * std::pow(RoL(peak), m);
    EXPECT_NEAR(tracePhong.rgba[peak][k], phong, 1e-5 * phong) << k;
  }
  // Every pixel whose 3x3 neighbourhood is sphere in both images: as in
  // DirectLightingAgreesWithTheRayTracer, 2e-2 relative to the pixel or 2e-3 absolute.
  int compared = 0;
  double worst = 0.0;
  for (const Renders* images : {&phongImages, &blinnImages}) {
    const Frame& t = images->trace.frame;
    const Frame& r = images->raster.frame;
    for (int y = 1; y < t.height() - 1; ++y) {
      for (int x = 1; x < t.width() - 1; ++x) {
        bool interior = true;
        for (int dy = -1; dy <= 1; ++dy)
          for (int dx = -1; dx <= 1; ++dx) {
            const std::size_t j = t.index(x + dx, y + dy);
            interior = interior && t.objectId[j] == 1u && r.objectId[j] == 1u;
          }
        if (!interior) continue;
        const std::size_t i = t.index(x, y);
        for (int k = 0; k < 3; ++k) {
          const double tv = t.rgba[i][k], rv = r.rgba[i][k];
          const double diff = std::abs(tv - rv) / (2e-2 * std::max(tv, 0.1));
          worst = std::max(worst, diff);
          EXPECT_LE(diff, 1.0) << "pixel " << x << "," << y << " channel " << k << ": trace " << tv
                               << " raster " << rv;
        }
        ++compared;
      }
    }
  }
  EXPECT_GT(compared, 2 * 1500);
  std::printf("compared %d pixels, largest difference / tolerance %.3f\n", compared, worst);
}

// A sphere above a floor lit from straight above: the floor under it is in shadow (ambient
// only), the floor beside it is lit, and switching shadows off lights it.
void checkShadow(const std::string& light) {
  SceneDesc scene = loadSceneFromString(R"(
camera:
  eye: [0, 6, 6]
  look_at: [0, 0, 0]
  up: [0, 1, 0]
  horizontal_fov: 50
film:
  width: 81
  height: 81
ambient: 0.1
lights:
)" + light + R"(
materials:
  matte:
    diffuse: 0.5
    specular: 0
objects:
  - shape: rectangle
    width: 10
    height: 10
    material: matte
    transform:
      - rotate: {axis: [1, 0, 0], angle: -90}
  - shape: sphere
    radius: 1
    material: matte
    transform:
      - translate: [0, 2, 0]
)",
                                        "shadow.yaml");
  // The floor point (0, 0, 0) is the centre pixel (the camera looks at it); the sphere
  // does not hide it (the line of sight passes sqrt(2) from the sphere's centre) but lies
  // between it and the light: shadowed, ambient only, 0.5 x 0.1.
  RasterResult on = rasterScene(scene, RasterOptions{});
  scene.settings.shadows = false;
  RasterResult off = rasterScene(scene, RasterOptions{});
  const std::size_t c = centre(on.frame);
  ASSERT_EQ(on.frame.objectId[c], 1u);
  EXPECT_NEAR(on.frame.rgba[c].r, 0.05, 1e-6);
  EXPECT_GT(off.frame.rgba[c].r, 0.2f);
  // Every floor pixel lies between its shadowed value (ambient only) and its value with
  // shadows off; the filtered penumbra (raster/shadow_filter.hpp) is a thin band at the
  // shadow's edge, and every lit pixel (visibility 1) equals the pixel with shadows off.
  int lit = 0, penumbra = 0;
  for (std::size_t i = 0; i < on.frame.rgba.size(); ++i) {
    if (on.frame.objectId[i] != 1u) continue;
    EXPECT_GE(on.frame.rgba[i].r, 0.05f - 1e-6f) << i;
    EXPECT_LE(on.frame.rgba[i].r, off.frame.rgba[i].r) << i;
    if (on.frame.rgba[i].r == off.frame.rgba[i].r)
      ++lit;
    else if (on.frame.rgba[i].r > 0.0501f)
      ++penumbra;
  }
  EXPECT_GT(lit, 1000);
  EXPECT_LT(penumbra, 60);
}

TEST(RasterRender, DirectionalShadowMap) {
  checkShadow("  - type: directional\n    direction: [0, -1, 0]\n");
}

TEST(RasterRender, PointLightCubeShadowMap) {
  checkShadow("  - type: point\n    position: [0, 5, 0]\n");
}

TEST(RasterRender, SpotLightCubeShadowMap) {
  checkShadow(
      "  - type: spot\n    position: [0, 5, 0]\n    direction: [0, -1, 0]\n    spot_exponent: 2\n");
}

TEST(RasterRender, EveryShippedSceneRendersWithoutNaN) {
  int scenes = 0;
  for (const auto& entry :
       std::filesystem::directory_iterator(std::string(CROSSRAY_SOURCE_DIR) + "/scenes")) {
    if (entry.path().extension() != ".yaml") continue;
    SceneDesc scene = loadScene(entry.path().string());
    resizeFilm(scene, 48, 36);
    RasterOptions options;
    options.shadowMapSize = 256;
    const RasterResult r = rasterScene(scene, options);
    int covered = 0;
    for (std::size_t i = 0; i < r.frame.rgba.size(); ++i) {
      for (int k = 0; k < 4; ++k) ASSERT_TRUE(std::isfinite(r.frame.rgba[i][k])) << entry.path();
      if (r.frame.objectId[i] != 0) ++covered;
    }
    EXPECT_GT(covered, 0) << entry.path();
    ++scenes;
  }
  EXPECT_GE(scenes, 9);
}

TEST(RasterRender, MultisamplingAveragesTheEdges) {
  SceneDesc scene = loadSceneFromString(kHeader + R"(
lights:
  - type: directional
    direction: [0, 0, -1]
objects:
  - shape: sphere
)",
                                        "msaa.yaml");
  RasterOptions options;
  options.samples = 4;
  const RasterResult r = rasterScene(scene, options);
  EXPECT_GE(r.samples, 4);
  int partial = 0;  // outline pixels covered by some samples only
  for (const Vec4f& c : r.frame.rgba) partial += c.a > 0.01f && c.a < 0.99f;
  EXPECT_GT(partial, 20);
}

TEST(RasterRender, RefusesASizeAboveTheDriverLimit) {
  SceneDesc scene = loadSceneFromString(kHeader + "objects:\n  - shape: sphere\n", "big.yaml");
  resizeFilm(scene, 20000, 8);
  try {
    rasterScene(scene, RasterOptions{});
    FAIL() << "no InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("20000x8 exceeds the OpenGL driver's limit"),
              std::string::npos)
        << e.what();
    EXPECT_NE(std::string(e.what()).find("GL_MAX_RENDERBUFFER_SIZE"), std::string::npos)
        << e.what();
  }
}

TEST(RasterRender, BrokenShaderIsARenderErrorWithItsNameAndLog) {
  const SceneDesc scene = loadSceneFromString(kHeader + "objects:\n  - shape: sphere\n", "s.yaml");
  TextureLibrary library;
  const SceneTextures textures(scene, library);
  try {
    raster_testing::rasterSceneWithMainFragment(scene, textures, RasterOptions{},
                                                "void main() { undeclaredThing = 1.0; }\n");
    FAIL() << "no RenderError";
  } catch (const RenderError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("shader 'raster_main.frag' failed to compile"), std::string::npos) << m;
    EXPECT_NE(m.find("undeclaredThing"), std::string::npos) << m;  // the compiler's log
  }
}

}  // namespace
}  // namespace crossray
