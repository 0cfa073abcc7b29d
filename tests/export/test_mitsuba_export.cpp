// The Mitsuba 3 exporter's text (docs/export.md, "Mitsuba 3"): exact elements for native shapes,
// the sensor, lights and BSDFs, PLY side files, and the approximations it notes. The peer tests
// (tests/peers/) render its output with Mitsuba itself.
#include <gtest/gtest.h>

#include <string>

#include "export/export.hpp"
#include "math/errors.hpp"
#include "scene/scene_loader.hpp"

namespace crossray {
namespace {

ExportResult exportText(const std::string& yaml, bool strict = false) {
  const SceneDesc scene = loadSceneFromString(yaml, "test.yaml");
  ExportOptions options;
  options.strict = strict;
  return exportScene(scene, ExportFormat::Mitsuba, "room.xml", options);
}

bool contains(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

TEST(MitsubaExport, SphereIsMitsubasSphereWithItsCentreAndScaledRadius) {
  const ExportResult result = exportText(R"(
objects:
  - {shape: sphere, radius: 0.5, transform: [scale: 2, translate: [1, 2, -3]]}
)");
  ASSERT_EQ(result.files.size(), 1u);
  EXPECT_EQ(result.files[0].name, "room.xml");
  EXPECT_TRUE(contains(result.files[0].bytes,
                       "  <shape type=\"sphere\" id=\"object_1\">\n"
                       "    <point name=\"center\" value=\"1, 2, -3\"/>\n"
                       "    <float name=\"radius\" value=\"1\"/>\n"
                       "    <ref id=\"material_0\"/>\n"
                       "  </shape>\n"))
      << result.files[0].bytes;
  EXPECT_TRUE(contains(result.files[0].bytes, "<scene version=\"3.0.0\">"));
}

TEST(MitsubaExport, SensorHasTheHorizontalFovAndTheLookat) {
  const ExportResult result = exportText(R"(
camera: {eye: [0, 1.5, 6], look_at: [0, 0.5, 0], horizontal_fov: 50, near: 0.1, far: 100}
film: {width: 160, height: 120, spp: 16}
)");
  const std::string& xml = result.files[0].bytes;
  EXPECT_TRUE(contains(xml,
                       "<sensor type=\"perspective\">\n"
                       "    <float name=\"fov\" value=\"50\"/>\n"
                       "    <string name=\"fov_axis\" value=\"x\"/>\n"
                       "    <float name=\"near_clip\" value=\"0.1\"/>\n"
                       "    <float name=\"far_clip\" value=\"100\"/>\n"
                       "    <transform name=\"to_world\">\n"
                       "      <lookat origin=\"0, 1.5, 6\" target=\"0, 0.5, 0\" up=\"0, 1, "
                       "0\"/>\n"))
      << xml;
  // 16 = 4 x 4: crossray's stratified grid.
  EXPECT_TRUE(contains(xml, "<default name=\"spp\" value=\"16\"/>"));
  EXPECT_TRUE(contains(xml, "<sampler type=\"stratified\">"));
  EXPECT_TRUE(contains(xml, "<default name=\"width\" value=\"160\"/>"));
  EXPECT_TRUE(contains(xml, "<default name=\"height\" value=\"120\"/>"));
  EXPECT_TRUE(contains(xml, "<integer name=\"width\" value=\"$width\"/>"));
  EXPECT_TRUE(contains(xml, "<rfilter type=\"box\"/>"));
}

TEST(MitsubaExport, VerticalFovStaysVertical) {
  const ExportResult result = exportText(R"(
camera: {vertical_fov: 40}
)");
  EXPECT_TRUE(contains(result.files[0].bytes,
                       "<float name=\"fov\" value=\"40\"/>\n"
                       "    <string name=\"fov_axis\" value=\"y\"/>"));
}

TEST(MitsubaExport, OrthographicSensorIsScaledByTheHalfWidth) {
  const ExportResult result = exportText(R"(
camera: {projection: orthographic, ortho_width: 6}
)");
  EXPECT_TRUE(contains(result.files[0].bytes, "<sensor type=\"orthographic\">"));
  EXPECT_TRUE(contains(result.files[0].bytes, "<scale value=\"3, 3, 1\"/>"));
}

TEST(MitsubaExport, BoxIsABinaryPlyWithItsTessellation) {
  const ExportResult result = exportText(R"(
objects:
  - {shape: box, size: [1, 2, 3]}
)");
  ASSERT_EQ(result.files.size(), 2u);
  EXPECT_EQ(result.files[1].name, "room_meshes/1_box.ply");
  const std::string& ply = result.files[1].bytes;
  // Four vertices per face, so each face keeps its own normal: 24 vertices, 12 triangles.
  const std::string header =
      "ply\nformat binary_little_endian 1.0\ncomment crossray export\nelement vertex 24\n"
      "property float x\nproperty float y\nproperty float z\n"
      "property float nx\nproperty float ny\nproperty float nz\n"
      "property float u\nproperty float v\n"
      "element face 12\nproperty list uchar int vertex_indices\nend_header\n";
  ASSERT_EQ(ply.substr(0, header.size()), header);
  EXPECT_EQ(ply.size(), header.size() + 24 * 8 * 4 + 12 * (1 + 3 * 4));
  EXPECT_TRUE(contains(result.files[0].bytes,
                       "<string name=\"filename\" value=\"room_meshes/1_box.ply\"/>"));
  // Its faces are flat: the mesh is the box itself.
  EXPECT_TRUE(result.approximations.empty());
}

TEST(MitsubaExport, DiskAndRectangleAreScaledUnitShapes) {
  const ExportResult result = exportText(R"(
objects:
  - {shape: disk, radius: 2}
  - {shape: rectangle, width: 4, height: 6, transform: [translate: [0, 0, 1]]}
)");
  const std::string& xml = result.files[0].bytes;
  EXPECT_TRUE(contains(xml,
                       "<shape type=\"disk\" id=\"object_1\">\n"
                       "    <transform name=\"to_world\">\n"
                       "      <matrix value=\"2 0 0 0 0 2 0 0 0 0 1 0 0 0 0 1\"/>\n"))
      << xml;
  EXPECT_TRUE(contains(xml, "<matrix value=\"2 0 0 0 0 3 0 0 0 0 1 1 0 0 0 1\"/>")) << xml;
  EXPECT_TRUE(result.approximations.empty());
}

TEST(MitsubaExport, NormalizedLambertAndInverseSquareLightsAreExact) {
  const ExportResult result = exportText(R"(
render: {lambert: normalized}
lights:
  - {type: point, position: [0, 4, 0], color: [2, 3, 4], attenuation: [0, 0, 0.5]}
  - {type: directional, direction: [0, -1, 0], color: 0.5}
materials:
  clay: {diffuse: [0.8, 0.4, 0.2], specular: 0}
objects:
  - {shape: sphere, material: clay}
)");
  const std::string& xml = result.files[0].bytes;
  EXPECT_TRUE(contains(xml,
                       "<emitter type=\"point\">\n"
                       "    <point name=\"position\" value=\"0, 4, 0\"/>\n"
                       "    <rgb name=\"intensity\" value=\"4, 6, 8\"/>\n"))
      << xml;
  EXPECT_TRUE(contains(xml, "<rgb name=\"irradiance\" value=\"0.5, 0.5, 0.5\"/>"));
  EXPECT_TRUE(contains(xml,
                       "<bsdf type=\"twosided\" id=\"material_0\">\n"
                       "    <bsdf type=\"diffuse\">\n"
                       "      <rgb name=\"reflectance\" value=\"0.8, 0.4, 0.2\"/>\n"))
      << xml;
  EXPECT_TRUE(result.approximations.empty());
}

TEST(MitsubaExport, BookLambertPutsPiIntoTheLights) {
  // D (N.L) (7.6) against Mitsuba's R/pi: the light carries the pi.
  const ExportResult result = exportText(R"(
lights: [{type: directional, direction: [0, -1, 0]}]
)");
  EXPECT_TRUE(contains(result.files[0].bytes,
                       "<rgb name=\"irradiance\" value=\"3.141592653589793, 3.141592653589793, "
                       "3.141592653589793\"/>"));
}

TEST(MitsubaExport, ConstantAttenuationIsNotedAndRefusedUnderStrict) {
  const std::string yaml = R"(
camera: {eye: [0, 0, 5], look_at: [0, 0, 0]}
render: {lambert: normalized}
lights: [{type: point, name: key, position: [0, 3, 4]}]
)";
  const ExportResult result = exportText(yaml);
  ASSERT_EQ(result.approximations.size(), 1u);
  EXPECT_EQ(result.approximations[0],
            "light 1 (point 'key'): attenuation (1, 0, 0) written as inverse-square, equal at "
            "distance 5 (the light to camera.look_at; Mitsuba's point and spot lights have no "
            "constant or linear term)");
  // Equal at d = 5: I = C0 d^2.
  EXPECT_TRUE(contains(result.files[0].bytes, "<rgb name=\"intensity\" value=\"25, 25, 25\"/>"));
  EXPECT_THROW(exportText(yaml, true), InputError);
}

TEST(MitsubaExport, PureMirrorIsAConductorAndGlassADielectric) {
  const ExportResult result = exportText(R"(
materials:
  chrome: {diffuse: 0, mirror: 0.9}
  glass: {diffuse: 0, transmission: 1, ior: 1.33}
objects:
  - {shape: sphere, material: chrome}
  - {shape: sphere, material: glass}
)");
  const std::string& xml = result.files[0].bytes;
  EXPECT_TRUE(contains(xml,
                       "    <bsdf type=\"conductor\">\n"
                       "      <string name=\"material\" value=\"none\"/>\n"
                       "      <rgb name=\"specular_reflectance\" value=\"0.9, 0.9, 0.9\"/>\n"))
      << xml;
  EXPECT_TRUE(contains(xml,
                       "<bsdf type=\"dielectric\" id=\"material_1\">\n"
                       "    <float name=\"int_ior\" value=\"1.33\"/>\n"))
      << xml;
}

TEST(MitsubaExport, CookTorranceIsABlendOfDiffuseAndABeckmannConductor) {
  const ExportResult result = exportText(R"(
materials:
  copper: {model: cook_torrance, diffuse: [0.5, 0.2, 0.1], specular: 0.25, roughness: 0.2,
           diffuse_fraction: 0.25}
objects:
  - {shape: sphere, material: copper}
)");
  // (7.53): weight 1 - k on the microfacet term; (7.70): eta = (1 + 0.5) / (1 - 0.5) = 3.
  EXPECT_TRUE(contains(result.files[0].bytes,
                       "    <bsdf type=\"blendbsdf\">\n"
                       "      <float name=\"weight\" value=\"0.75\"/>\n"
                       "      <bsdf type=\"diffuse\">\n"
                       "        <rgb name=\"reflectance\" value=\"0.5, 0.2, 0.1\"/>\n"
                       "      </bsdf>\n"
                       "      <bsdf type=\"roughconductor\">\n"
                       "        <string name=\"distribution\" value=\"beckmann\"/>\n"
                       "        <float name=\"alpha\" value=\"0.2\"/>\n"
                       "        <rgb name=\"eta\" value=\"3, 3, 3\"/>\n"
                       "        <rgb name=\"k\" value=\"0, 0, 0\"/>\n"))
      << result.files[0].bytes;
  ASSERT_EQ(result.approximations.size(), 1u);
  EXPECT_EQ(result.approximations[0],
            "material 'copper': Cook-Torrance written as a blend of diffuse and roughconductor "
            "(Beckmann, Smith's G instead of the V-groove G)");
}

TEST(MitsubaExport, PlaneIsItsPartUnderTheView) {
  const ExportResult result = exportText(R"(
objects:
  - {shape: plane, transform: [{rotate: {axis: [1, 0, 0], angle: -90}}]}
)");
  ASSERT_EQ(result.files.size(), 2u);
  EXPECT_EQ(result.files[1].name, "room_meshes/1_plane.ply");
  ASSERT_EQ(result.approximations.size(), 1u);
  EXPECT_EQ(result.approximations[0],
            "object 1 (plane): the infinite plane written as its part under the camera's view "
            "volume (to camera.far), tessellated");
}

TEST(MitsubaExport, SharedMeshIsWrittenOnce) {
  const ExportResult result = exportText(R"(
definitions:
  tri: {shape: mesh, positions: [0, 0, 0, 1, 0, 0, 0, 1, 0], indices: [0, 1, 2]}
objects:
  - {instance: tri}
  - {instance: tri, transform: [translate: [2, 0, 0]]}
)");
  ASSERT_EQ(result.files.size(), 2u);
  EXPECT_EQ(result.files[1].name, "room_meshes/1_mesh.ply");
  // No normals: crossray shades the triangle flat, so Mitsuba must not smooth it.
  EXPECT_TRUE(contains(result.files[0].bytes, "<boolean name=\"face_normals\" value=\"true\"/>"));
}

TEST(MitsubaExport, OutputIsDeterministic) {
  const std::string yaml = R"(
lights: [{type: spot, position: [0, 3, 0], direction: [0, -1, 0], spot_exponent: 8}]
objects:
  - {shape: torus}
  - {shape: sphere, transform: [scale: [1, 2, 1]]}
)";
  const ExportResult a = exportText(yaml);
  const ExportResult b = exportText(yaml);
  ASSERT_EQ(a.files.size(), 3u);
  for (std::size_t i = 0; i < a.files.size(); ++i) EXPECT_EQ(a.files[i].bytes, b.files[i].bytes);
  EXPECT_EQ(a.files[2].name, "room_meshes/2_sphere.ply");
  EXPECT_EQ(a.approximations,
            (std::vector<std::string>{
                "light 1 (spot): the book's cos^8 falloff (7.4) written as Mitsuba's linear ramp "
                "to cutoff_angle 47.0161 with the same half-intensity angle",
                "light 1 (spot): attenuation (1, 0, 0) written as inverse-square, equal at "
                "distance 3 (the light to camera.look_at; Mitsuba's point and spot lights have "
                "no constant or linear term)",
                "object 1 (torus): tessellated at level 16",
                "object 2 (sphere): ellipsoid (a sphere under a non-uniform scale) tessellated at "
                "level 16"}));
}

}  // namespace
}  // namespace crossray
