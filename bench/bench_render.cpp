// The renderer against bare Embree on the same rays.
//
// Scene: a sphere tessellated to about a million triangles (level 250: 16 * 250^2 = 1e6),
// one directional light, shadows on, recursion depth 0, one sample per pixel. Three
// measurements on the same rays, each at 1 and 2 threads:
//   renderer    crossray's traceScene (Embree accelerator + Whitted shading + tiles)
//   bare Embree rtcIntersect1 for every primary ray, rtcOccluded1 for every shadow ray the
//               renderer would cast (hit facing the light), tiled the same way over TBB
// Prints throughput in Mrays/s, the renderer / bare ratio and the 2-thread speed-up.
//
// usage: bench_render [width height [repetitions]]   (default 1024 768 3; best of N)
#include <embree3/rtcore.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <memory>

#include <tbb/blocked_range2d.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include "accel/embree_accelerator.hpp"
#include "geometry/shapes/sphere.hpp"
#include "scene/camera.hpp"
#include "trace/render.hpp"

namespace {

using namespace crossray;

constexpr int kLevel = 250;

SceneDesc benchScene(int width, int height, const std::shared_ptr<const TriangleMesh>& mesh) {
  SceneDesc scene;
  scene.camera.eye = Vec3(0.0, 0.0, 3.2);
  scene.camera.horizontalFov = 50.0 * kPi / 180.0;
  scene.film.width = width;
  scene.film.height = height;
  scene.settings.maxDepth = 0;
  scene.settings.shadows = true;
  LightDesc sun;
  sun.type = LightType::Directional;
  sun.direction = unitLightDirection(Vec3(-0.4, -0.6, -0.7));
  scene.lights.push_back(sun);
  scene.materials.push_back(MaterialDesc{});
  ObjectDesc object;
  object.name = "tessellated sphere";
  object.mesh = mesh;
  scene.objects.push_back(object);
  return scene;
}

struct BareEmbree {
  RTCDevice device = nullptr;
  RTCScene scene = nullptr;

  BareEmbree(const TriangleMesh& mesh, int threads) {
    const std::string config = "threads=" + std::to_string(threads);
    device = rtcNewDevice(config.c_str());
    scene = rtcNewScene(device);
    rtcSetSceneBuildQuality(scene, RTC_BUILD_QUALITY_HIGH);
    RTCGeometry geometry = rtcNewGeometry(device, RTC_GEOMETRY_TYPE_TRIANGLE);
    auto* vertices = static_cast<float*>(
        rtcSetNewGeometryBuffer(geometry, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3,
                                3 * sizeof(float), mesh.positions.size()));
    for (std::size_t i = 0; i < mesh.positions.size(); ++i) {
      for (int c = 0; c < 3; ++c) vertices[3 * i + std::size_t(c)] = float(mesh.positions[i][c]);
    }
    auto* indices = static_cast<unsigned*>(
        rtcSetNewGeometryBuffer(geometry, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3,
                                3 * sizeof(unsigned), mesh.triangles.size()));
    for (std::size_t i = 0; i < mesh.triangles.size(); ++i) {
      for (int c = 0; c < 3; ++c)
        indices[3 * i + std::size_t(c)] = mesh.triangles[i][std::size_t(c)];
    }
    rtcSetGeometryBuildQuality(geometry, RTC_BUILD_QUALITY_HIGH);
    rtcCommitGeometry(geometry);
    rtcAttachGeometry(scene, geometry);
    rtcReleaseGeometry(geometry);
    rtcCommitScene(scene);
  }
  ~BareEmbree() {
    rtcReleaseScene(scene);
    rtcReleaseDevice(device);
  }
};

double now() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

struct Measurement {
  double seconds = 1e300;
  std::uint64_t rays = 0;
  double mraysPerSecond() const { return double(rays) / seconds * 1e-6; }
};

Measurement runRenderer(const SceneDesc& scene, int threads, int repetitions) {
  Measurement best;
  for (int r = 0; r < repetitions; ++r) {
    TraceOptions options;
    options.threads = threads;
    const TraceResult result = traceScene(scene, options);
    if (result.renderSeconds < best.seconds) {
      best.seconds = result.renderSeconds;
      best.rays = result.rays.total();
    }
  }
  return best;
}

// Times `castPixel(x, y)` (which returns the rays it cast) over every pixel, tiled over TBB
// like the renderer; best of `repetitions`.
template <typename CastPixel>
Measurement timeTiledRays(const SceneDesc& scene, int threads, int repetitions,
                          const CastPixel& castPixel) {
  Measurement best;
  for (int r = 0; r < repetitions; ++r) {
    std::atomic<std::uint64_t> rays{0};
    const double start = now();
    tbb::task_arena arena(threads);
    arena.execute([&] {
      tbb::parallel_for(
          tbb::blocked_range2d<int>(0, scene.film.height, 32, 0, scene.film.width, 32),
          [&](const tbb::blocked_range2d<int>& tile) {
            std::uint64_t local = 0;
            for (int y = tile.rows().begin(); y < tile.rows().end(); ++y) {
              for (int x = tile.cols().begin(); x < tile.cols().end(); ++x)
                local += castPixel(x, y);
            }
            rays += local;
          });
    });
    const double seconds = now() - start;
    if (seconds < best.seconds) {
      best.seconds = seconds;
      best.rays = rays.load();
    }
  }
  return best;
}

// crossray's EmbreeAccelerator on the same rays as the bare loop, without shading: separates
// the accelerator wrapper's cost from the integrator's.
Measurement runAccelerator(const SceneDesc& scene, int threads, int repetitions) {
  EmbreeOptions embreeOptions;
  embreeOptions.deviceConfig = "threads=" + std::to_string(threads);
  const EmbreeAccelerator accelerator(buildSceneGeometry(scene), embreeOptions);
  const Camera camera(scene.camera, scene.film.width, scene.film.height);
  const Vec3 L = -glm::normalize(scene.lights[0].direction);
  const double tMin = scene.camera.nearPlane / camera.focalLength();
  const double tMax = scene.camera.farPlane / camera.focalLength();
  return timeTiledRays(scene, threads, repetitions, [&](int x, int y) -> std::uint64_t {
    const Ray ray = camera.generateRay(x + 0.5, y + 0.5);
    SceneHit hit;
    if (!accelerator.intersect(ray, tMin, tMax, hit)) return 1;
    const SurfaceRecord s = completeSurfaceRecord(accelerator.geometry(), ray, hit);
    Vec3 Ng = s.geometricNormal;
    if (glm::dot(Ng, ray.direction) > 0.0) Ng = -Ng;
    if (glm::dot(Ng, L) <= 0.0) return 1;
    accelerator.occluded({s.point + 1e-4 * Ng, L}, 0.0, kInfinity);
    return 2;
  });
}

Measurement runBare(const SceneDesc& scene, const TriangleMesh& mesh, int threads,
                    int repetitions) {
  const BareEmbree embree(mesh, threads);
  const Camera camera(scene.camera, scene.film.width, scene.film.height);
  const Vec3 L = -glm::normalize(scene.lights[0].direction);
  const double tMin = scene.camera.nearPlane / camera.focalLength();
  const double tMax = scene.camera.farPlane / camera.focalLength();
  return timeTiledRays(scene, threads, repetitions, [&](int x, int y) -> std::uint64_t {
    RTCIntersectContext context;
    const Ray ray = camera.generateRay(x + 0.5, y + 0.5);
    RTCRayHit hit{};
    hit.ray.org_x = float(ray.origin.x);
    hit.ray.org_y = float(ray.origin.y);
    hit.ray.org_z = float(ray.origin.z);
    hit.ray.dir_x = float(ray.direction.x);
    hit.ray.dir_y = float(ray.direction.y);
    hit.ray.dir_z = float(ray.direction.z);
    hit.ray.tnear = float(tMin);
    hit.ray.tfar = float(tMax);
    hit.ray.mask = 0xffffffffu;
    hit.hit.geomID = RTC_INVALID_GEOMETRY_ID;
    rtcInitIntersectContext(&context);
    rtcIntersect1(embree.scene, &context, &hit);
    if (hit.hit.geomID == RTC_INVALID_GEOMETRY_ID) return 1;
    Vec3 Ng(hit.hit.Ng_x, hit.hit.Ng_y, hit.hit.Ng_z);
    if (glm::dot(Ng, ray.direction) > 0.0) Ng = -Ng;
    if (glm::dot(Ng, L) <= 0.0) return 1;  // the renderer casts no shadow ray here
    const Vec3 p = ray.at(hit.ray.tfar) + 1e-4 * glm::normalize(Ng);
    RTCRay shadow{};
    shadow.org_x = float(p.x);
    shadow.org_y = float(p.y);
    shadow.org_z = float(p.z);
    shadow.dir_x = float(L.x);
    shadow.dir_y = float(L.y);
    shadow.dir_z = float(L.z);
    shadow.tnear = 0.0f;
    shadow.tfar = 1e30f;
    shadow.mask = 0xffffffffu;
    rtcInitIntersectContext(&context);
    rtcOccluded1(embree.scene, &context, &shadow);
    return 2;
  });
}

}  // namespace

int main(int argc, char** argv) {
  const int width = argc > 2 ? std::atoi(argv[1]) : 1024;
  const int height = argc > 2 ? std::atoi(argv[2]) : 768;
  const int repetitions = argc > 3 ? std::max(1, std::atoi(argv[3])) : 3;
  const auto mesh = std::make_shared<const TriangleMesh>(Sphere(1.0).tessellate(kLevel));
  const SceneDesc scene = benchScene(width, height, mesh);
  std::printf("bench_render: %dx%d, %zu triangles, primary + shadow rays, best of %d\n", width,
              height, mesh->triangleCount(), repetitions);

  Measurement renderer[3], bare[3], wrapper[3];
  for (int threads : {1, 2}) {
    renderer[threads] = runRenderer(scene, threads, repetitions);
    bare[threads] = runBare(scene, *mesh, threads, repetitions);
    wrapper[threads] = runAccelerator(scene, threads, repetitions);
    std::printf(
        "  %d thread%s: renderer %7.2f Mrays/s (%llu rays, %.3f s)   bare Embree %7.2f "
        "Mrays/s (%llu rays, %.3f s)   ratio %.3f\n",
        threads, threads == 1 ? " " : "s", renderer[threads].mraysPerSecond(),
        static_cast<unsigned long long>(renderer[threads].rays), renderer[threads].seconds,
        bare[threads].mraysPerSecond(), static_cast<unsigned long long>(bare[threads].rays),
        bare[threads].seconds, renderer[threads].mraysPerSecond() / bare[threads].mraysPerSecond());
    std::printf(
        "             accelerator alone (no shading) %7.2f Mrays/s (%llu rays)   ratio to bare "
        "%.3f\n",
        wrapper[threads].mraysPerSecond(), static_cast<unsigned long long>(wrapper[threads].rays),
        wrapper[threads].mraysPerSecond() / bare[threads].mraysPerSecond());
  }
  std::printf("  speed-up 2 threads / 1 thread: renderer %.3fx, bare Embree %.3fx\n",
              renderer[2].mraysPerSecond() / renderer[1].mraysPerSecond(),
              bare[2].mraysPerSecond() / bare[1].mraysPerSecond());
  return 0;
}
