// crossray trace SCENE -o OUT.{exr,png,jpg}: the Whitted ray tracer.
#include <algorithm>
#include <cstdio>
#include <iostream>
#include <sstream>
#include <string>

#include "accel/embree_isa.hpp"
#include "cli/args.hpp"
#include "cli/commands.hpp"
#include "cli/render_output.hpp"
#include "cli/scene_options.hpp"
#include "image/image.hpp"
#include "image/image_io.hpp"
#include "math/errors.hpp"
#include "scene/gltf_loader.hpp"
#include "scene/scene_loader.hpp"
#include "trace/render.hpp"

namespace crossray::cli {

namespace {

PixelWindow parseCrop(const std::string& text) {
  PixelWindow w;
  char comma[3] = {};
  std::istringstream in(text);
  in >> w.x0 >> comma[0] >> w.y0 >> comma[1] >> w.x1 >> comma[2] >> w.y1;
  if (!in || !in.eof() || comma[0] != ',' || comma[1] != ',' || comma[2] != ',') {
    throw UsageError("trace: --crop must be x0,y0,x1,y1 (pixels, x1 and y1 exclusive), got '" +
                     text + "'");
  }
  return w;
}

std::string millions(std::uint64_t n) {
  char text[32];
  if (n >= 10'000'000)
    std::snprintf(text, sizeof text, "%.1fM", double(n) * 1e-6);
  else
    std::snprintf(text, sizeof text, "%llu", static_cast<unsigned long long>(n));
  return text;
}

}  // namespace

int runTrace(int argc, char** argv) {
  Args args(
      "trace", "crossray trace SCENE.yaml -o OUTPUT.{exr,png,jpg} [options]",
      "Renders a scene file with the Whitted ray tracer (analytic shapes, Embree meshes,\n"
      "Phong, Blinn-Phong and Cook-Torrance, texture maps, environments, shadows, reflection,\n"
      "refraction); a .gltf/.glb file renders directly (docs/gltf.md). EXR output is\n"
      "scene-linear Rec.709 with AOV layers; PNG/JPEG go through an OCIO display transform.",
      {
          {"output", "FILE",
           ".exr, .png, .jpg or .jpeg; several -o write each file from the one render", true},
          {"width", "N",
           "override the film width; alone, the height keeps the scene's aspect ratio "
           "(rounded, halves up)"},
          {"height", "N", "override the film height; alone, the width keeps the aspect ratio"},
          {"spp", "N", "override the samples per pixel"},
          {"seed", "N", "override the sampling seed"},
          {"max-depth", "N", "override the reflection/refraction depth (0 = direct light)"},
          {"shadows", "on|off", "override the scene's shadow setting"},
          {"threads", "N",
           "worker threads (default 0: every hardware thread); the image does not change"},
          {"tile-size", "N", "tile side in pixels (default 32); the image does not change"},
          {"crop", "x0,y0,x1,y1",
           "render only these pixels (x1, y1 exclusive), exactly as "
           "the full render would"},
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
          {"png-alpha", "", "keep the alpha channel in PNG output (default: opaque)"},
          {"strict", "",
           "a texture that cannot be used is an error (exit 2), not a "
           "warning and the magenta-black fallback"},
          {"progress", "bar|plain|none",
           "progress on stderr: a bar with the elapsed time and an ETA (the default on a "
           "terminal), one "
           "line per percent with both (for logs), or none (the default otherwise)"},
          {"quiet", "", "no progress and no summary line"},
      },
      sceneOptions());
  if (!args.parse(argc, argv)) return kExitSuccess;
  if (args.positionals().size() != 1) {
    throw UsageError("trace: expected exactly one scene file, got " +
                     std::to_string(args.positionals().size()));
  }
  const std::string scenePath = args.positionals()[0];
  const bool quiet = args.has("quiet");

  // Everything that can be checked before rendering is checked first: a bad output path
  // must not cost a render, and no file is touched until the image is complete.
  const std::vector<std::string> outputs = outputPaths("trace", args.values("output"));
  // Display images hold the beauty only: without an EXR among the outputs the AOV and
  // Cryptomatte layers they would drop are not built (the id manifest is still written).
  const bool exr = !std::all_of(outputs.begin(), outputs.end(), isDisplayImagePath);
  const auto spp = args.intValue("spp", 1, 65536);
  const auto maxDepth = args.intValue("max-depth", 0, 64);
  const FilmSizeRequest filmSize = args.filmSize();
  const int threads = args.threads();
  const auto tileSize = args.intValue("tile-size", 1, 4096);
  const auto seed = args.uint64Value("seed");
  const AovRequest aovs = parseAovs("trace", args.value("aov").value_or("all"));
  const std::optional<ExrCompression> compression =
      parseCompression("trace", args.value("compression"));
  checkCryptomatteCompression("trace", aovs, compression);
  const float depthMiss = parseDepthMiss("trace", args.value("z-miss"));
  const float exposure = parseExposure("trace", args.value("exposure"));
  std::optional<bool> shadows;
  if (const auto s = args.value("shadows")) {
    if (*s != "on" && *s != "off")
      throw UsageError("trace: --shadows must be on or off, got '" + *s + "'");
    shadows = *s == "on";
  }

  ProgressStyle progress = quiet ? ProgressStyle::None : ProgressStyle::Bar;
  if (const auto p = args.value("progress")) {
    if (*p != "bar" && *p != "plain" && *p != "none")
      throw UsageError("trace: --progress must be bar, plain or none, got '" + *p + "'");
    if (!quiet)
      progress = *p == "plain" ? ProgressStyle::Plain
                 : *p == "bar" ? ProgressStyle::Bar
                               : ProgressStyle::None;
  }

  std::optional<PixelWindow> crop;
  if (const auto text = args.value("crop")) crop = parseCrop(*text);

  const SceneRequest request = sceneRequest("trace", args, scenePath);
  SceneDesc scene = loadRequestedScene(request);
  refuseOverwritingInputs(outputs, scene);
  for (const std::string& warning : scene.warnings)
    std::cerr << "crossray trace: warning: " << warning << "\n";
  if (const auto unlit = unlitSceneWarning(scene))
    std::cerr << "crossray trace: warning: " << *unlit << "\n";
  if (const auto size = filmSize.over(scene.film.width, scene.film.height)) {
    if (std::uint64_t(size->width) * std::uint64_t(size->height) > (std::uint64_t{1} << 28)) {
      throw UsageError("trace: --width x --height is more than 2^28 pixels");
    }
    resizeFilm(scene, size->width, size->height);
  }
  if (spp) scene.film.samplesPerPixel = *spp;
  if (seed) scene.film.seed = *seed;
  if (maxDepth) scene.settings.maxDepth = *maxDepth;
  if (shadows) scene.settings.shadows = *shadows;

  TraceOptions options;
  options.threads = threads;
  options.tileSize = tileSize.value_or(32);
  options.progress = progress;
  options.crop = crop;
  options.strictTextures = args.has("strict");
  options.embreeIsaConfig = embreeIsaConfigFromEnvironment();
  options.idCoverage = exr && aovs.cryptomatte;

  const TraceResult result = traceScene(scene, options);
  for (const std::string& w : result.warnings)
    std::cerr << "crossray trace: warning: " << w << "\n";

  WriteOptions write;
  write.precision = args.has("half") ? ExrPrecision::Half : ExrPrecision::Float;
  write.compression = compression;
  write.display = args.value("display").value_or("");
  write.view = args.value("view").value_or("");
  write.exposure = exposure;
  write.displayAlpha = args.has("png-alpha");
  write.threads = options.threads;
  const auto& film = scene.film;
  write.metadata = commonMetadata("trace", argc, argv, scene, film.samplesPerPixel, depthMiss);
  write.matrices = cameraMatrices(scene);
  if (const auto note = args.value("note")) write.metadata.push_back({"note", *note});
  if (const auto overrides = overridesAttribute(request)) write.metadata.push_back(*overrides);
  write.metadata.insert(write.metadata.end(),
                        {
                            {"embreeIsa", result.embreeIsa},
                            {"maxDepth", scene.settings.maxDepth},
                            {"shadows", std::string(scene.settings.shadows ? "on" : "off")},
                            {"renderTime", float(result.renderSeconds)},
                            {"nonFiniteSamples", std::to_string(result.nonFiniteSamples)},
                        });
  Image image = toImage(result.frame, exr ? aovs.layers : std::vector<Aov>{}, depthMiss);
  addObjectIds(image, write, {aovs.layers, exr && aovs.cryptomatte}, scene, result.frame);
  for (const std::string& output : outputs) writeImage(output, image, write);

  if (const auto black = blackImageWarning(scene, result.frame))
    std::cerr << "crossray trace: warning: " << *black << "\n";
  if (result.nonFiniteSamples > 0) {
    std::cerr << "crossray trace: warning: " << result.nonFiniteSamples
              << " samples were NaN or Inf and were left out of their pixels";
    if (result.pixelsWithoutSamples > 0) {
      std::cerr << " (" << result.pixelsWithoutSamples << " pixels had no finite sample: black)";
    }
    std::cerr << "\n";
  }
  if (!quiet) {
    const RayCounts& r = result.rays;
    const double seconds = result.renderSeconds > 0.0 ? result.renderSeconds : 1e-9;
    char line[512];
    std::snprintf(line, sizeof line,
                  "crossray trace: %s -> %s: %dx%d, %d spp, build %.2f s, render %.2f s, rays "
                  "%s primary + %s shadow + %s reflection + %s refraction, %.2f Mrays/s\n",
                  scenePath.c_str(), joinedPaths(outputs).c_str(), result.frame.window.width(),
                  result.frame.window.height(), film.samplesPerPixel, result.buildSeconds,
                  result.renderSeconds, millions(r.primary).c_str(), millions(r.shadow).c_str(),
                  millions(r.reflection).c_str(), millions(r.refraction).c_str(),
                  double(r.total()) / seconds * 1e-6);
    std::cerr << line;
  }
  return kExitSuccess;
}

}  // namespace crossray::cli
