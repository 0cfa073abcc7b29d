#include "trace/render.hpp"

#include <algorithm>
#include <chrono>
#include <map>
#include <string>

#include "accel/embree_accelerator.hpp"
#include "accel/embree_isa.hpp"
#include "math/errors.hpp"
#include "math/memory_budget.hpp"
#include "scene/camera.hpp"
#include "trace/tile_renderer.hpp"

namespace crossray {

SceneGeometry buildSceneGeometry(const SceneDesc& scene) {
  SceneGeometry geometry;
  std::map<const TriangleMesh*, std::uint32_t> meshIndex;  // instances share one mesh
  for (std::size_t i = 0; i < scene.objects.size(); ++i) {
    const ObjectDesc& object = scene.objects[i];
    const auto id = static_cast<std::uint32_t>(i + 1);
    if (object.shape) {
      geometry.shapes.push_back({object.shape, object.objectToWorld, id, object.material});
      continue;
    }
    auto [it, inserted] = meshIndex.try_emplace(object.mesh.get(),
                                                static_cast<std::uint32_t>(geometry.meshes.size()));
    if (inserted) {
      geometry.meshes.push_back(object.mesh);
      geometry.meshNames.push_back(object.name + " (" + object.where.str() + ")");
    }
    geometry.meshInstances.push_back({it->second, object.objectToWorld, id, object.material});
  }
  return geometry;
}

namespace {

double secondsSince(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

}  // namespace

bool sceneSamplesTextures(const SceneDesc& scene) {
  if (scene.environment) return true;
  return std::any_of(scene.materials.begin(), scene.materials.end(),
                     [](const MaterialDesc& m) { return m.hasMaps(); });
}

TraceResult traceScene(const SceneDesc& scene, const TraceOptions& options) {
  TextureLibrary library(options.strictTextures);
  const SceneTextures textures(scene, library);
  TraceResult result = traceScene(scene, textures, options);
  result.warnings = library.warnings();
  return result;
}

TraceResult traceScene(const SceneDesc& scene, const SceneTextures& textures,
                       const TraceOptions& options) {
  const int width = scene.film.width, height = scene.film.height;
  const PixelWindow window = options.crop.value_or(PixelWindow{0, 0, width, height});
  if (window.x0 < 0 || window.y0 < 0 || window.x1 > width || window.y1 > height ||
      window.x0 >= window.x1 || window.y0 >= window.y1) {
    throw InputError("crop " + std::to_string(window.x0) + "," + std::to_string(window.y0) + "," +
                     std::to_string(window.x1) + "," + std::to_string(window.y1) +
                     " is empty or outside the " + std::to_string(width) + "x" +
                     std::to_string(height) + " image");
  }
  const Camera camera(scene.camera, width, height);
  // Per pixel: the frame (RGBA, Z, N, albedo, id: 48 bytes), the output image of the
  // same layers and the writer's copy of it; with the coverage, its six ranks (48 bytes) and
  // their twelve channels, twice.
  const double pixelBytes = 48.0 * 3.0 + (options.idCoverage ? 48.0 * 3.0 : 0.0);
  checkMemoryBudget(pixelBytes * double(window.width()) * double(window.height()),
                    "the " + std::to_string(window.width()) + "x" +
                        std::to_string(window.height()) +
                        " frame (buffers, AOVs and output image)");

  const auto buildStart = std::chrono::steady_clock::now();
  EmbreeOptions embreeOptions;
  if (options.threads > 0)
    embreeOptions.deviceConfig = "threads=" + std::to_string(options.threads);
  embreeOptions.isaConfig =
      checkedEmbreeIsaConfig(options.embreeIsaConfig, "the Embree ISA setting");
  SceneGeometry geometry = buildSceneGeometry(scene);
  geometry.meshHitFilter =
      makeMeshHitFilter(scene, textures);  // alpha masks, single-sided materials
  const EmbreeAccelerator accelerator(std::move(geometry), embreeOptions);
  const EmbreeBuildStats& stats = accelerator.stats();

  TraceResult result{
      Frame(width, height, window),
      {},
      0,
      0,
      secondsSince(buildStart),
      0.0,
      stats.droppedTriangles + stats.droppedShapeInstances + stats.droppedMeshInstances,
      {},
      effectiveEmbreeIsa(embreeOptions.isaConfig)};
  const WhittedIntegrator integrator(scene, accelerator, textures);
  // Footprints cost three auxiliary rays' surface points per hit: only for scenes that sample
  // textures.
  const bool footprints = sceneSamplesTextures(scene);
  // Primary rays are clipped by the near and far planes exactly as the rasterizer's frustum
  // clips: a perspective ray <x, a y, -e> reaches view depth z at t = z / e; an orthographic
  // ray has unit length along -z.
  const bool perspective = scene.camera.projection == Projection::Perspective;
  const double depthScale = perspective ? camera.focalLength() : 1.0;
  const double tMin = scene.camera.nearPlane / depthScale;
  const double tMax = scene.camera.farPlane / depthScale;

  TileSettings tiles;
  tiles.samplesPerPixel = scene.film.samplesPerPixel;
  tiles.seed = scene.film.seed;
  tiles.threads = options.threads;
  tiles.tileSize = options.tileSize;
  tiles.progress = options.progress;
  tiles.idCoverage = options.idCoverage;

  // The differentials of the camera ray through raster position (x, y) of pixel (px, py).
  const auto cameraDifferentials = [&](int px, int py, double x, double y,
                                       RayDifferentials& differentials) {
    // GL's fine derivatives as llvmpipe takes them (docs/textures.md): differences across
    // the pixel's 2 x 2 quad, along its own row and its own column; quads pair the
    // columns (2k, 2k + 1) and the rows (2k, 2k + 1) of GL's bottom-up window y.
    // Measured: the tracer's dFdx and dFdy of a texture coordinate then equal llvmpipe's
    // to 1e-5 texels, for even and odd image heights. The sample's place in its pixel
    // moves all four alike.
    const double fx = x - px, fy = y - py;
    const int x0 = px - (px & 1);
    const int glY = height - 1 - py;
    const int y0 = height - 1 - (glY | 1);  // the upper row of the pair (2k, 2k + 1) in GL's y
    differentials = {camera.generateRay(x0 + fx, y), camera.generateRay(x0 + 1 + fx, y),
                     camera.generateRay(x, y0 + fy), camera.generateRay(x, y0 + 1 + fy), true};
  };
  // Without footprints every ray's differentials are these (not valid), built once rather than
  // per block and sample.
  const RayDifferentials noDifferentials[kPacketSize] = {};

  static_assert(kBlockSize == kPacketSize, "a block's camera rays are one packet");
  const auto renderStart = std::chrono::steady_clock::now();
  const TileStats tileStats = renderTiles(
      result.frame, tiles,
      [&](const SampleBlock& block, SampleResult(&results)[kBlockSize], RayCounts& rays) {
        Ray primary[kPacketSize];
        for (int i = 0; i < block.count; ++i)
          primary[i] = camera.generateRay(block.x[i], block.y[i]);
        if (!footprints) {
          integrator.tracePrimaryPacket(primary, noDifferentials, block.count, tMin, tMax, results,
                                        rays);
          return;
        }
        RayDifferentials differentials[kPacketSize];
        for (int i = 0; i < block.count; ++i) {
          cameraDifferentials(block.px[i], block.py[i], block.x[i], block.y[i], differentials[i]);
        }
        integrator.tracePrimaryPacket(primary, differentials, block.count, tMin, tMax, results,
                                      rays);
      });
  result.renderSeconds = secondsSince(renderStart);
  result.rays = tileStats.rays;
  result.nonFiniteSamples = tileStats.nonFiniteSamples;
  result.pixelsWithoutSamples = tileStats.pixelsWithoutSamples;
  return result;
}

}  // namespace crossray
