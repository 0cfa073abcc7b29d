// crossray raster SCENE -o OUT.{exr,png,jpg}: the OpenGL 4.5 (OSMesa) direct-lighting image.
#include <cmath>
#include <cstdio>
#include <iostream>
#include <string>

#include "cli/args.hpp"
#include "cli/commands.hpp"
#include "cli/modules.hpp"
#include "cli/render_output.hpp"
#include "cli/scene_options.hpp"
#include "image/image_io.hpp"
#include "scene/gltf_loader.hpp"
#include "scene/scene_loader.hpp"

namespace crossray::cli {

int runRaster(int argc, char** argv) {
  Args args(
      "raster", "crossray raster SCENE.yaml -o OUTPUT.{exr,png,jpg} [options]",
      "Renders a scene file through OpenGL 4.5 core on OSMesa (llvmpipe): tessellated\n"
      "shapes, per-pixel shading with the ray tracer's BRDF source, shadow maps. The\n"
      "image is the direct-lighting image (no reflection or refraction of other objects;\n"
      "mirrors reflect the scene's environment unless --max-depth 0), to compare with\n"
      "'crossray trace --max-depth 0'. A .gltf/.glb file renders directly. See\n"
      "docs/pipelines.md.",
      {
          {"output", "FILE",
           ".exr, .png, .jpg or .jpeg; several -o write each file from the one render", true},
          {"width", "N",
           "override the film width; alone, the height keeps the scene's aspect ratio "
           "(rounded, halves up)"},
          {"height", "N", "override the film height; alone, the width keeps the aspect ratio"},
          {"spp", "N",
           "samples per pixel (default 1: exactly at pixel centres; more = "
           "multisampling with the driver's sample pattern)"},
          {"threads", "N",
           "llvmpipe threads (LP_NUM_THREADS; default 0: every hardware thread); the image "
           "does not change"},
          {"tessellation", "N",
           "tessellation level of every analytic shape (overrides "
           "the scene's render.tessellation and per-object levels)"},
          {"shadows", "on|off", "override the scene's shadow setting"},
          {"shadow-map-size", "N", "side of each shadow map in texels (default 2048)"},
          {"aov", "LIST",
           "EXR layers besides RGBA: depth,normal,albedo,id,cryptomatte | all | none "
           "(default all: every one but cryptomatte, the CryptoObject00-02 ID mattes; "
           "all,cryptomatte for both)"},
          {"half", "", "write EXR beauty, normal and albedo as half floats"},
          compressionOption(),
          {"z-miss", "inf|VALUE",
           "EXR Z where nothing was hit (default inf); a finite value keeps filters "
           "such as resizing free of NaNs"},
          {"note", "TEXT", "recorded in the image's metadata as crossray:note (why it was made)"},
          {"display", "NAME", "OCIO display for PNG/JPEG (default: the config's)"},
          {"view", "NAME", "OCIO view for PNG/JPEG (default: the display's)"},
          exposureOption(),
          {"max-depth", "N",
           "0: mirrors do not reflect the environment (the tracer's "
           "direct-lighting image); default: the scene's render.max_depth"},
          {"strict", "",
           "a texture that cannot be used is an error (exit 2), not a "
           "warning and the magenta-black fallback"},
          {"quiet", "", "no summary line"},
      },
      sceneOptions());
  if (!args.parse(argc, argv)) return kExitSuccess;
  if (args.positionals().size() != 1) {
    throw UsageError("raster: expected exactly one scene file, got " +
                     std::to_string(args.positionals().size()));
  }
  const std::string scenePath = args.positionals()[0];

  const std::vector<std::string> outputs = outputPaths("raster", args.values("output"));
  const auto spp = args.intValue("spp", 1, 256);
  const FilmSizeRequest filmSize = args.filmSize();
  const int threads = args.threads();
  const auto tessellation = args.intValue("tessellation", 1, 256);
  const auto shadowMapSize = args.intValue("shadow-map-size", 1, 65536);
  const auto maxDepth = args.intValue("max-depth", 0, 64);
  const AovRequest aovs = parseAovs("raster", args.value("aov").value_or("all"));
  const std::optional<ExrCompression> compression =
      parseCompression("raster", args.value("compression"));
  checkCryptomatteCompression("raster", aovs, compression);
  const float depthMiss = parseDepthMiss("raster", args.value("z-miss"));
  const float exposure = parseExposure("raster", args.value("exposure"));
  std::optional<bool> shadows;
  if (const auto s = args.value("shadows")) {
    if (*s != "on" && *s != "off")
      throw UsageError("raster: --shadows must be on or off, got '" + *s + "'");
    shadows = *s == "on";
  }

  const SceneRequest request = sceneRequest("raster", args, scenePath);
  SceneDesc scene = loadRequestedScene(request);
  refuseOverwritingInputs(outputs, scene);
  for (const std::string& warning : scene.warnings)
    std::cerr << "crossray raster: warning: " << warning << "\n";
  if (const auto unlit = unlitSceneWarning(scene))
    std::cerr << "crossray raster: warning: " << *unlit << "\n";
  // The GL driver's limit on the size is checked when the frame is made.
  if (const auto size = filmSize.over(scene.film.width, scene.film.height))
    resizeFilm(scene, size->width, size->height);
  if (shadows) scene.settings.shadows = *shadows;
  if (maxDepth) scene.settings.maxDepth = *maxDepth;

  RasterOptions options;
  options.strictTextures = args.has("strict");
  options.threads = threads;
  options.tessellationLevel = tessellation;
  options.shadowMapSize = shadowMapSize.value_or(2048);
  // The scene's spp is the ray tracer's; the raster path defaults to 1 (pixel centres).
  options.samples = spp.value_or(1);
  const RasterResult result = rasterModule().rasterScene(scene, options);
  for (const std::string& w : result.warnings)
    std::cerr << "crossray raster: warning: " << w << "\n";

  std::uint64_t nonFinite = 0;
  for (const Vec4f& c : result.frame.rgba) {
    if (!std::isfinite(c.r) || !std::isfinite(c.g) || !std::isfinite(c.b) || !std::isfinite(c.a))
      ++nonFinite;
  }

  WriteOptions write;
  write.precision = args.has("half") ? ExrPrecision::Half : ExrPrecision::Float;
  write.compression = compression;
  write.display = args.value("display").value_or("");
  write.view = args.value("view").value_or("");
  write.exposure = exposure;
  write.threads = options.threads;
  write.metadata = commonMetadata("raster", argc, argv, scene, options.samples, depthMiss);
  write.matrices = cameraMatrices(scene);
  if (const auto note = args.value("note")) write.metadata.push_back({"note", *note});
  if (const auto overrides = overridesAttribute(request)) write.metadata.push_back(*overrides);
  write.metadata.insert(
      write.metadata.end(),
      {
          // One bounce at most: planar mirrors reflect the scene, others the environment.
          {"maxDepth", result.maxDepth},
          {"shadows", std::string(scene.settings.shadows ? "on" : "off")},
          {"renderTime", float(result.renderSeconds)},
          {"nonFiniteSamples", std::to_string(nonFinite)},
          {"tessellation", tessellation
                               ? "override " + std::to_string(*tessellation)
                               : "default " + std::to_string(scene.settings.tessellationLevel) +
                                     ", per-object levels from the scene"},
          {"shadowMapSize", options.shadowMapSize},
          {"msaaSamples", result.samples},
          {"glRenderer", result.renderer},
      });
  Image image = toImage(result.frame, aovs.layers, depthMiss);
  addObjectIds(image, write, aovs, scene, result.frame);
  for (const std::string& output : outputs) writeImage(output, image, write);
  if (const auto black = blackImageWarning(scene, result.frame))
    std::cerr << "crossray raster: warning: " << *black << "\n";
  if (nonFinite > 0) {
    std::cerr << "crossray raster: warning: " << nonFinite << " pixels are NaN or Inf\n";
  }
  if (!args.has("quiet")) {
    char line[512];
    std::snprintf(
        line, sizeof line,
        "crossray raster: %s -> %s: %dx%d, %d samples, %zu triangles, render %.3f s (%s)\n",
        scenePath.c_str(), joinedPaths(outputs).c_str(), result.frame.width(),
        result.frame.height(), result.samples, result.triangles, result.renderSeconds,
        result.renderer.c_str());
    std::cerr << line;
  }
  return kExitSuccess;
}

}  // namespace crossray::cli
