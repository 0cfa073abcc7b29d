// The pbrt-v4 exporter against pbrt-v4's documented scene format (no pbrt-v4 binary is packaged
// for Debian 12): exact lines for small scenes, the camera's field of view and handedness
// reasoned through pbrt's LookAt and raster conventions, the approximations it reports.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>

#include "export/export.hpp"
#include "export/pbrt_syntax.hpp"
#include "geometry/shapes/torus.hpp"
#include "math/errors.hpp"
#include "scene/camera.hpp"
#include "scene/scene_loader.hpp"

namespace crossray {
namespace {

ExportResult exportYaml(const std::string& yaml, bool strict = false) {
  const SceneDesc scene = loadSceneFromString(yaml, "test.yaml");
  ExportOptions options;
  options.strict = strict;
  return exportScene(scene, ExportFormat::Pbrt, "test.pbrt", options);
}

const std::string& text(const ExportResult& result) { return result.files.at(0).bytes; }

bool contains(const std::string& haystack, const std::string& needle) {
  return haystack.find(needle) != std::string::npos;
}

const pbrt_syntax::Statement* findStatement(const pbrt_syntax::Parsed& parsed,
                                            const std::string& directive,
                                            const std::string& name = "") {
  for (const auto& s : parsed.statements) {
    if (s.directive == directive && (name.empty() || s.name == name)) return &s;
  }
  return nullptr;
}

// A diffuse sphere under an inverse-square point light with direct lighting only: every
// element has an exact pbrt counterpart.
const char* kExactScene = R"(
camera: {eye: [0, 1, 6], look_at: [0, 0, 0], horizontal_fov: 60}
film: {width: 640, height: 480, spp: 4}
render: {max_depth: 0}
lights:
  - {type: point, name: key, position: [3, 5, 4], color: [1, 0.9, 0.8], attenuation: [0, 0, 1]}
materials:
  clay: {diffuse: [0.8, 0.3, 0.2], specular: 0}
objects:
  - {shape: sphere, radius: 2, material: clay,
     transform: [scale: [1, 2, 3], translate: [4, 5, 6]]}
)";

TEST(PbrtExport, ExactSceneHasNoApproximationsAndIsWellFormed) {
  const ExportResult result = exportYaml(kExactScene);
  ASSERT_EQ(result.files.size(), 1u);
  EXPECT_EQ(result.files[0].name, "test.pbrt");
  EXPECT_TRUE(result.approximations.empty()) << result.approximations.front();
  const pbrt_syntax::Parsed parsed = pbrt_syntax::parse(text(result));
  EXPECT_TRUE(parsed.errors.empty()) << parsed.errors.front();
}

TEST(PbrtExport, CameraBlockOfALandscapeFilm) {
  const std::string pbrt = text(exportYaml(kExactScene));
  // pbrt's fov spans the shorter (vertical) axis: 2 atan(tan(30 deg) * 480 / 640) in degrees.
  EXPECT_TRUE(contains(pbrt,
                       "Scale -1 1 1\n"
                       "LookAt 0 1 6  0 0 0  0 1 0\n"
                       "Camera \"perspective\" \"float fov\" [ 46.8264489 ]\n"
                       "Film \"rgb\" \"integer xresolution\" [ 640 ] \"integer yresolution\" "
                       "[ 480 ] \"string filename\" [ \"test.exr\" ]\n"
                       "PixelFilter \"box\" \"float xradius\" [ 0.5 ] \"float yradius\" [ 0.5 ]\n"
                       "Sampler \"stratified\" \"integer xsamples\" [ 2 ] \"integer ysamples\" "
                       "[ 2 ] \"bool jitter\" [ true ]\n"
                       "Integrator \"path\" \"integer maxdepth\" [ 1 ]\n"))
      << pbrt;
}

TEST(PbrtExport, PortraitFilmKeepsTheHorizontalFov) {
  // The horizontal axis is the shorter one: pbrt's fov is crossray's horizontal_fov itself.
  const std::string pbrt =
      text(exportYaml("camera: {horizontal_fov: 50}\nfilm: {width: 300, height: 400}\n"));
  EXPECT_TRUE(contains(pbrt, "Camera \"perspective\" \"float fov\" [ 50 ]\n")) << pbrt;
  // One sample: the pixel centre, unjittered, as crossray's.
  EXPECT_TRUE(contains(pbrt,
                       "\"integer xsamples\" [ 1 ] \"integer ysamples\" [ 1 ] "
                       "\"bool jitter\" [ false ]"));
}

TEST(PbrtExport, StrataFollowCrossraysGrid) {
  // 8 samples: 2 rows of 4 columns (sampling.hpp's StrataGrid).
  const std::string pbrt = text(exportYaml("film: {spp: 8}\n"));
  EXPECT_TRUE(contains(pbrt, "\"integer xsamples\" [ 4 ] \"integer ysamples\" [ 2 ]"));
}

TEST(PbrtExport, OrthographicScreenWindowIsTheViewRectangle) {
  const std::string pbrt = text(exportYaml(
      "camera: {projection: orthographic, ortho_width: 4}\nfilm: {width: 200, height: 100}\n"));
  EXPECT_TRUE(contains(pbrt, "Camera \"orthographic\" \"float screenwindow\" [ -2 2 -1 1 ]\n"));
}

TEST(PbrtExport, TransformedSphereLines) {
  const std::string pbrt = text(exportYaml(kExactScene));
  // Column-major: diag(1, 2, 3) then the translation (4, 5, 6) in the last column.
  EXPECT_TRUE(contains(pbrt,
                       "AttributeBegin\n"
                       "  Transform [ 1 0 0 0 0 2 0 0 0 0 3 0 4 5 6 1 ]\n"
                       "  NamedMaterial \"clay\"\n"
                       "  Shape \"sphere\" \"float radius\" [ 2 ]\n"
                       "AttributeEnd\n"))
      << pbrt;
  EXPECT_TRUE(contains(pbrt,
                       "MakeNamedMaterial \"clay\"\n  \"string type\" [ \"diffuse\" ] "
                       "\"rgb reflectance\" [ 0.8 0.3 0.2 ]\n"));
}

TEST(PbrtExport, TransformNumbersReadColumnMajorGiveTheObjectToWorldMatrix) {
  // pbrt fills its matrix row by row from the 16 numbers and transposes it: the numbers are
  // columns. Apply them that way to a point and compare with crossray's own transform.
  const SceneDesc scene = loadSceneFromString(
      "objects:\n  - {shape: sphere, transform: [scale: [1, 2, 3], "
      "rotate: {axis: [1, 1, 0], angle: 30}, translate: [4, 5, 6]]}\n",
      "t.yaml");
  const ExportResult result = exportScene(scene, ExportFormat::Pbrt, "t.pbrt", {});
  const pbrt_syntax::Parsed parsed = pbrt_syntax::parse(text(result));
  const pbrt_syntax::Statement* transform = findStatement(parsed, "Transform");
  ASSERT_NE(transform, nullptr);
  const std::vector<double>& t = transform->numbers;
  const Vec3 p(0.3, -1.2, 2.5);
  Vec3 q(0.0);
  for (int row = 0; row < 3; ++row) {
    q[row] = t[0 * 4 + row] * p.x + t[1 * 4 + row] * p.y + t[2 * 4 + row] * p.z + t[3 * 4 + row];
  }
  const Vec3 expected = scene.objects[0].objectToWorld.point(p);
  // Nine significant digits per matrix entry: a relative error of 5e-9 on values near 10.
  for (int k = 0; k < 3; ++k) EXPECT_NEAR(q[k], expected[k], 1e-7);
}

// pbrt's perspective camera, from its documented conventions, applied to the statements the
// exporter wrote: the CTM at Camera is cameraFromWorld = Scale(-1, 1, 1) * LookAt, LookAt's
// camera x is normalize(up x dir), its y is dir x x, z = dir; screen = camera xy / (z tan(fov/2))
// over a window [-frame, frame] x [-1, 1] (frame = width / height > 1) or [-1, 1] x
// [-1/frame, 1/frame]; raster x grows with screen x, raster y grows downwards (top row +y).
Vec2 pbrtRaster(const pbrt_syntax::Parsed& parsed, const Vec3& world, int width, int height) {
  const auto* scale = findStatement(parsed, "Scale");
  const auto* lookAt = findStatement(parsed, "LookAt");
  const auto* camera = findStatement(parsed, "Camera", "perspective");
  EXPECT_TRUE(scale && lookAt && camera);
  const std::vector<double>& v = lookAt->numbers;
  const Vec3 eye(v[0], v[1], v[2]), look(v[3], v[4], v[5]), up(v[6], v[7], v[8]);
  const Vec3 dir = glm::normalize(look - eye);
  const Vec3 right = glm::normalize(glm::cross(glm::normalize(up), dir));
  const Vec3 newUp = glm::cross(dir, right);
  const Vec3 d = world - eye;
  const Vec3 cam(scale->numbers[0] * glm::dot(right, d), scale->numbers[1] * glm::dot(newUp, d),
                 scale->numbers[2] * glm::dot(dir, d));
  const double fov = camera->find("fov")->numbers.at(0) * kPi / 180.0;
  const double frame = double(width) / double(height);
  const double xMax = frame > 1.0 ? frame : 1.0, yMax = frame > 1.0 ? 1.0 : 1.0 / frame;
  const double sx = cam.x / (cam.z * std::tan(fov / 2.0));
  const double sy = cam.y / (cam.z * std::tan(fov / 2.0));
  return {(sx + xMax) / (2.0 * xMax) * width, (yMax - sy) / (2.0 * yMax) * height};
}

void expectSameImagePositions(const std::string& yaml) {
  const SceneDesc scene = loadSceneFromString(yaml, "h.yaml");
  const ExportResult result = exportScene(scene, ExportFormat::Pbrt, "h.pbrt", {});
  const pbrt_syntax::Parsed parsed = pbrt_syntax::parse(text(result));
  const int w = scene.film.width, h = scene.film.height;
  const Camera camera(scene.camera, w, h);
  // Points seen by crossray at known raster positions, right and left, top and bottom.
  for (const Vec2 raster :
       {Vec2(0.8 * w, 0.3 * h), Vec2(0.1 * w, 0.9 * h), Vec2(0.5 * w, 0.5 * h)}) {
    const Ray ray = camera.generateRay(raster.x, raster.y);
    const Vec3 world = ray.origin + 3.0 * ray.direction;
    const Vec2 p = pbrtRaster(parsed, world, w, h);
    // The fov is written with nine digits: positions agree to ~1e-6 pixels.
    EXPECT_NEAR(p.x, raster.x, 1e-4) << yaml;
    EXPECT_NEAR(p.y, raster.y, 1e-4) << yaml;
  }
}

TEST(PbrtExport, HandednessKeepsRightOnTheRight) {
  // Without Scale -1 1 1, pbrt's LookAt puts world +x (crossray's right here) at camera -x:
  // the mirror image.
  expectSameImagePositions("camera: {eye: [0, 0, 5]}\nfilm: {width: 64, height: 48}\n");
  expectSameImagePositions(
      "camera: {eye: [2, 3, 4], look_at: [0.5, -1, 0], up: [0.2, 1, 0.1], horizontal_fov: 70}\n"
      "film: {width: 40, height: 90}\n");
}

TEST(PbrtExport, TorusIsATriangleMeshWithItsTessellation) {
  const ExportResult result = exportYaml(
      "render: {max_depth: 0}\nobjects:\n  - {name: ring, shape: torus, major_radius: 1, "
      "minor_radius: 0.25,"
      " tessellation: 2}\n");
  const pbrt_syntax::Parsed parsed = pbrt_syntax::parse(text(result));
  ASSERT_TRUE(parsed.errors.empty()) << parsed.errors.front();
  const pbrt_syntax::Statement* mesh = findStatement(parsed, "Shape", "trianglemesh");
  ASSERT_NE(mesh, nullptr);
  const TriangleMesh expected = Torus(1.0, 0.25).tessellate(2);
  EXPECT_EQ(mesh->find("P")->numbers.size(), 3 * expected.positions.size());
  EXPECT_EQ(mesh->find("N")->numbers.size(), 3 * expected.normals.size());
  EXPECT_EQ(mesh->find("uv")->numbers.size(), 2 * expected.uvs.size());
  const std::vector<double>& indices = mesh->find("indices")->numbers;
  ASSERT_EQ(indices.size(), 3 * expected.triangles.size());
  EXPECT_EQ(indices[0], double(expected.triangles[0][0]));
  EXPECT_EQ(*std::max_element(indices.begin(), indices.end()),
            double(expected.positions.size() - 1));
  ASSERT_EQ(result.approximations.size(), 1u);
  EXPECT_EQ(result.approximations[0],
            "object 1 (torus 'ring'): torus tessellated at level 2 (pbrt-v4 has no torus)");
}

TEST(PbrtExport, CappedCylinderIsATubeAndTwoDisks) {
  const std::string pbrt =
      text(exportYaml("objects:\n  - {shape: cylinder, radius: 0.5, height: 2}\n"));
  EXPECT_TRUE(contains(pbrt,
                       "  Shape \"cylinder\" \"float radius\" [ 0.5 ] \"float zmin\" [ 0 ] "
                       "\"float zmax\" [ 2 ]\n"
                       "  AttributeBegin\n    ReverseOrientation\n"
                       "    Shape \"disk\" \"float radius\" [ 0.5 ]\n  AttributeEnd\n"
                       "  Shape \"disk\" \"float height\" [ 2 ] \"float radius\" [ 0.5 ]\n"))
      << pbrt;
}

TEST(PbrtExport, SpotConeAnglesAndBookLightScale) {
  const ExportResult result = exportYaml(
      "lights:\n  - {type: spot, name: beam, position: [0, 4, 0], direction: [0, -1, 0],"
      " inner_cone_angle: 10, outer_cone_angle: 30, attenuation: [0, 0, 2]}\n");
  const pbrt_syntax::Parsed parsed = pbrt_syntax::parse(text(result));
  const pbrt_syntax::Statement* spot = findStatement(parsed, "LightSource", "spot");
  ASSERT_NE(spot, nullptr);
  // pbrt-v4 reads "coneangle" (the outer angle) and "conedeltaangle" (outer - inner).
  EXPECT_EQ(spot->find("coneangle")->numbers, std::vector<double>{30.0});
  EXPECT_EQ(spot->find("conedeltaangle")->numbers, std::vector<double>{20.0});
  EXPECT_EQ(spot->find("from")->numbers, (std::vector<double>{0, 4, 0}));
  EXPECT_EQ(spot->find("to")->numbers, (std::vector<double>{0, 3, 0}));
  // Book Lambert: pi, over kq = 2 (exact inverse square): pi / 2 to nine digits.
  EXPECT_NEAR(spot->find("scale")->numbers.at(0), kPi / 2.0, 1e-8);
  ASSERT_EQ(result.approximations.size(), 1u);
  EXPECT_EQ(result.approximations[0],
            "light 1 (spot 'beam'): the cone's t^2 falloff between its angles is written as pbrt's "
            "smoothstep (the same angles)");
}

TEST(PbrtExport, NormalizedLambertLightsAreNotScaled) {
  const std::string pbrt = text(exportYaml(
      "render: {lambert: normalized}\nlights:\n  - {type: directional, direction: [0, -1, 0]}\n"));
  EXPECT_TRUE(contains(pbrt,
                       "LightSource \"distant\" \"rgb L\" [ 1 1 1 ] \"point3 from\" "
                       "[ 0 0 0 ] \"point3 to\" [ 0 -1 0 ]\n"))
      << pbrt;
}

TEST(PbrtExport, DiffuseMirrorIsAMixOfItsTwoParts) {
  // crossray adds D (N.L) and the 0.6-weighted mirror ray; pbrt's mix picks the second material
  // with probability amount = 0.6 / (0.2 + 0.6), so each reflectance is divided by its weight.
  const ExportResult result = exportYaml(
      "materials:\n  m: {diffuse: 0.2, mirror: 0.6}\nobjects:\n  - {shape: sphere, material: m}\n");
  EXPECT_TRUE(contains(text(result),
                       "MakeNamedMaterial \"m surface\"\n"
                       "  \"string type\" [ \"diffuse\" ] \"rgb reflectance\" [ 0.8 0.8 0.8 ]\n"
                       "MakeNamedMaterial \"m mirror\"\n"
                       "  \"string type\" [ \"conductor\" ] \"rgb reflectance\" [ 0.8 0.8 0.8 ] "
                       "\"float roughness\" [ 0 ]\n"
                       "MakeNamedMaterial \"m\"\n"
                       "  \"string type\" [ \"mix\" ] \"string materials\" [ \"m surface\" "
                       "\"m mirror\" ] \"float amount\" [ 0.75 ]\n"))
      << text(result);
  const pbrt_syntax::Parsed parsed = pbrt_syntax::parse(text(result));
  EXPECT_TRUE(parsed.errors.empty()) << parsed.errors.front();
}

TEST(PbrtExport, ApproximationsNameTheElements) {
  const ExportResult result = exportYaml(R"(
ambient: 0.1
render: {background: [0.1, 0.2, 0.3], max_depth: 2}
lights:
  - {type: point, position: [0, 5, 0]}
  - {type: spot, name: old, position: [0, 5, 0], direction: [0, -1, 0], spot_exponent: 2}
materials:
  shiny: {diffuse: 0.5, specular: 0.5, shininess: 50}
  steel: {model: cook_torrance, roughness: 0.2}
objects:
  - {name: cone, shape: cone, material: shiny}
  - {name: ground, shape: plane, material: steel}
)");
  const std::vector<std::string>& notes = result.approximations;
  auto has = [&](const std::string& start) {
    return std::any_of(notes.begin(), notes.end(),
                       [&](const std::string& n) { return n.rfind(start, 0) == 0; });
  };
  EXPECT_TRUE(has("render.max_depth 2: pbrt's path tracer adds"));
  EXPECT_TRUE(has("render.background (0.1, 0.2, 0.3): written as pbrt's infinite light"));
  EXPECT_TRUE(has("ambient (0.1, 0.1, 0.1): dropped"));
  EXPECT_TRUE(
      has("light 1 (point): attenuation (1, 0, 0) written as inverse-square, equal at "
          "distance 5 (the light to camera.look_at; pbrt's point and spot lights"));
  EXPECT_TRUE(
      has("light 2 (spot 'old'): spot_exponent 2 (cos^p, the book's spot) written as pbrt's cone"));
  EXPECT_TRUE(has("material 'shiny': the Blinn-Phong highlight"));
  EXPECT_TRUE(has("material 'steel': Cook-Torrance (Beckmann roughness 0.2, 0.2)"));
  EXPECT_TRUE(has("object 1 (cone 'cone'): cone tessellated at level 16"));
  EXPECT_TRUE(has("light 2 (spot 'old'): attenuation (1, 0, 0)"));
  // Identity: far 1000 times the Frobenius norm sqrt(3) of the inverse.
  EXPECT_TRUE(
      has("object 2 (plane 'ground'): the infinite plane written as a square of half-size "
          "1732.05 around the camera"));
  EXPECT_EQ(notes.size(), 10u) << ::testing::PrintToString(notes);
  const pbrt_syntax::Parsed parsed = pbrt_syntax::parse(text(result));
  EXPECT_TRUE(parsed.errors.empty()) << parsed.errors.front();
}

TEST(PbrtExport, GltfAlphaAndSingleSidedMaterialsAreNoted) {
  SceneDesc scene = loadSceneFromString(
      "render: {max_depth: 0}\nmaterials:\n  leaf: {diffuse: 0.5}\n"
      "objects:\n  - {shape: disk, material: leaf}\n",
      "a.yaml");
  scene.materials[0].alphaMode = AlphaMode::Mask;  // what the glTF importer sets
  scene.materials[0].doubleSided = false;
  const ExportResult result = exportScene(scene, ExportFormat::Pbrt, "a.pbrt", {});
  EXPECT_EQ(result.approximations,
            (std::vector<std::string>{"material 'leaf': alpha dropped (written opaque)",
                                      "material 'leaf': single-sided, but pbrt draws back faces "
                                      "too"}));
}

TEST(PbrtExport, StrictRefusesTheFirstApproximation) {
  EXPECT_NO_THROW(exportYaml(kExactScene, true));
  try {
    exportYaml("render: {max_depth: 0}\nobjects:\n  - {name: c, shape: cone}\n", true);
    FAIL() << "expected an InputError";
  } catch (const InputError& e) {
    EXPECT_EQ(
        std::string(e.what()),
        "object 1 (cone 'c'): cone tessellated at level 16 (pbrt-v4 has no cone) (approximated; "
        "--strict refuses approximations)");
  }
}

TEST(PbrtExport, TextIsDeterministic) {
  EXPECT_EQ(text(exportYaml(kExactScene)), text(exportYaml(kExactScene)));
}

// The syntax checker the CLI test runs on every shipped scene rejects what pbrt's parser would.
TEST(PbrtSyntaxChecker, RejectsMalformedFiles) {
  const std::string camera = "LookAt 0 0 5 0 0 0 0 1 0\nCamera \"perspective\"\n";
  EXPECT_TRUE(
      pbrt_syntax::parse(camera + "WorldBegin\nAttributeBegin\nAttributeEnd\n").errors.empty());
  auto firstError = [&](const std::string& world) {
    const pbrt_syntax::Parsed parsed = pbrt_syntax::parse(camera + "WorldBegin\n" + world);
    return parsed.errors.empty() ? std::string() : parsed.errors.front();
  };
  EXPECT_EQ(firstError("AttributeBegin\n"), "unbalanced AttributeBegin/AttributeEnd");
  EXPECT_EQ(firstError("Sphere \"a\"\n"), "line 4: unknown directive Sphere");
  EXPECT_EQ(firstError("LightSource \"point\" \"rgb I\" [ 1 1 ]\n"),
            "line 4: parameter \"rgb I\" has 2 values");
  EXPECT_EQ(firstError("Shape \"sphere\" \"float radius\" 1\n"),
            "line 4: parameter \"float radius\" needs a bracketed list");
  EXPECT_EQ(firstError("Shape \"disk\" \"integer n\" [ 1.5 ]\n"),
            "line 4: n: expected a number of type integer");
  EXPECT_EQ(firstError("Shape \"trianglemesh\" \"point3 P\" [ 0 0 0 1 0 0 0 1 0 ] "
                       "\"integer indices\" [ 0 1 3 ]\n"),
            "line 4: trianglemesh index 3.000000 outside its 3 P");
  EXPECT_EQ(firstError("Transform [ 1 0 0 ]\n"), "line 4: Transform needs 16 numbers");
  EXPECT_EQ(firstError("NamedMaterial \"nowhere\"\n"),
            "line 4: material \"nowhere\" is not defined");
  EXPECT_EQ(pbrt_syntax::parse("WorldBegin\nCamera \"perspective\"\n").errors.front(),
            "line 2: Camera after WorldBegin");
}

}  // namespace
}  // namespace crossray
