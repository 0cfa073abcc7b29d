// The renderer against bare Embree on the same rays.
//
// Scene: a sphere tessellated to about a million triangles (level 250: 16 * 250^2 = 1e6),
// one directional light, shadows on, recursion depth 0, one sample per pixel. Five
// measurements on the same rays, each at 1 and 2 threads, interleaved repetition by repetition:
//   renderer     crossray's traceScene (Embree accelerator + Whitted shading + tiles, all AOVs)
//   bare 1       rtcIntersect1 for every primary ray, rtcOccluded1 for every shadow ray the
//                renderer would cast (hit facing the light), tiled the same way over TBB
//   bare 8       the same rays as rtcIntersect8 / rtcOccluded8 packets over 4 x 2 pixel blocks
//   accel 1 / 8  crossray's EmbreeAccelerator on the same rays without shading, single rays
//                and packets (intersectPacket / occludedPacket over the same blocks)
// Prints throughput in Mrays/s (medians), the renderer's ratio to both bare loops, the 2-thread
// speed-up, and the rays whose packet answer differs from the single-ray one (hit for hit:
// triangle, t, barycentrics, occlusion).
//
// usage: bench_render [width height [repetitions [part [level]]]]   (default 1024 768 3)
//   part: renderer | bare1 | bare8 | accel1 | accel8 runs only that one (for perf record), or
//         all for every one
//   level: the sphere's tessellation level (default bench::kSphereLevel, a million triangles);
//         a smaller one builds faster, for instruction counts under callgrind
#include <embree3/rtcore.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <string>
#include <vector>

#include <tbb/blocked_range2d.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include "accel/embree_accelerator.hpp"
#include "bench_scene.hpp"
#include "geometry/shapes/sphere.hpp"
#include "scene/camera.hpp"
#include "trace/render.hpp"

namespace {

using namespace crossray;

SceneDesc benchScene(int width, int height, const std::shared_ptr<const TriangleMesh>& mesh) {
  SceneDesc scene = bench::sunlitSphereScene(width, height);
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
  std::vector<double> seconds;
  std::uint64_t rays = 0;
  double median() const {
    std::vector<double> sorted = seconds;
    std::sort(sorted.begin(), sorted.end());
    return sorted.empty() ? 0.0 : sorted[sorted.size() / 2];
  }
  double mraysPerSecond() const { return double(rays) / median() * 1e-6; }
};

void runRenderer(const SceneDesc& scene, int threads, Measurement& m) {
  TraceOptions options;
  options.threads = threads;
  const TraceResult result = traceScene(scene, options);
  m.seconds.push_back(result.renderSeconds);
  m.rays = result.rays.total();
}

// Times `castBlock(x0, x1, y0, y1)` (which returns the rays it cast) over 4 x 2 pixel blocks
// covering the image, tiled over TBB like the renderer.
template <typename CastBlock>
void timeTiledBlocks(const SceneDesc& scene, int threads, const CastBlock& castBlock,
                     Measurement& m) {
  std::atomic<std::uint64_t> rays{0};
  const double start = now();
  tbb::task_arena arena(threads);
  arena.execute([&] {
    tbb::parallel_for(tbb::blocked_range2d<int>(0, scene.film.height, 32, 0, scene.film.width, 32),
                      [&](const tbb::blocked_range2d<int>& tile) {
                        std::uint64_t local = 0;
                        const int y1 = tile.rows().end(), x1 = tile.cols().end();
                        for (int y = tile.rows().begin(); y < y1; y += 2) {
                          for (int x = tile.cols().begin(); x < x1; x += 4)
                            local += castBlock(x, std::min(x + 4, x1), y, std::min(y + 2, y1));
                        }
                        rays += local;
                      });
  });
  m.seconds.push_back(now() - start);
  m.rays = rays.load();
}

// The single-ray loops visit a block's pixels one by one, the packet loops as one packet (lane
// k = pixel (x0 + k % 4, y0 + k / 4)).
template <typename CastPixel>
std::uint64_t perPixel(int x0, int x1, int y0, int y1, const CastPixel& castPixel) {
  std::uint64_t rays = 0;
  for (int y = y0; y < y1; ++y) {
    for (int x = x0; x < x1; ++x) rays += castPixel(x, y);
  }
  return rays;
}

// What a pixel's rays found, to compare packets with single rays hit for hit.
struct PixelRecord {
  std::uint32_t geomID = RTC_INVALID_GEOMETRY_ID, primID = 0;
  double t = 0.0, u = 0.0, v = 0.0;
  int shadow = 0;  // 0 no shadow ray, 1 unoccluded, 2 occluded
  bool operator==(const PixelRecord& o) const {
    if (geomID == RTC_INVALID_GEOMETRY_ID) return o.geomID == geomID;  // a miss: nothing else
    return geomID == o.geomID && primID == o.primID && t == o.t && u == o.u && v == o.v &&
           shadow == o.shadow;
  }
};

std::size_t mismatches(const std::vector<PixelRecord>& a, const std::vector<PixelRecord>& b) {
  std::size_t n = 0;
  for (std::size_t i = 0; i < a.size(); ++i) n += a[i] == b[i] ? 0 : 1;
  return n;
}

// The rays of the bench: the camera ray through each pixel centre and, where the hit faces the
// light, a shadow ray from just off the surface.
struct BenchRays {
  Camera camera;
  Vec3 L;
  double tMin, tMax;
  explicit BenchRays(const SceneDesc& scene)
      : camera(scene.camera, scene.film.width, scene.film.height),
        L(-glm::normalize(scene.lights[0].direction)),
        tMin(scene.camera.nearPlane / camera.focalLength()),
        tMax(scene.camera.farPlane / camera.focalLength()) {}
  Ray primary(int x, int y) const { return camera.generateRay(x + 0.5, y + 0.5); }
  // The shadow ray from the hit `point` with geometric normal Ng, if the hit faces the light.
  bool shadow(const Ray& ray, const Vec3& point, Vec3 Ng, Ray& shadowRay) const {
    if (glm::dot(Ng, ray.direction) > 0.0) Ng = -Ng;
    if (glm::dot(Ng, L) <= 0.0) return false;  // the renderer casts no shadow ray here
    shadowRay = {point + 1e-4 * glm::normalize(Ng), L};
    return true;
  }
};

void setRay(RTCRayN* ray, unsigned N, unsigned i, const Ray& r, float tNear, float tFar) {
  RTCRayN_org_x(ray, N, i) = float(r.origin.x);
  RTCRayN_org_y(ray, N, i) = float(r.origin.y);
  RTCRayN_org_z(ray, N, i) = float(r.origin.z);
  RTCRayN_dir_x(ray, N, i) = float(r.direction.x);
  RTCRayN_dir_y(ray, N, i) = float(r.direction.y);
  RTCRayN_dir_z(ray, N, i) = float(r.direction.z);
  RTCRayN_tnear(ray, N, i) = tNear;
  RTCRayN_tfar(ray, N, i) = tFar;
  RTCRayN_time(ray, N, i) = 0.0f;
  RTCRayN_mask(ray, N, i) = 0xffffffffu;
  RTCRayN_id(ray, N, i) = 0;
  RTCRayN_flags(ray, N, i) = 0;
}

void runBare1(const SceneDesc& scene, const BareEmbree& embree, int threads,
              std::vector<PixelRecord>& records, Measurement& m) {
  const BenchRays bench(scene);
  const int width = scene.film.width;
  timeTiledBlocks(
      scene, threads,
      [&](int x0, int x1, int y0, int y1) {
        return perPixel(x0, x1, y0, y1, [&](int x, int y) -> std::uint64_t {
          PixelRecord& record = records[std::size_t(y) * std::size_t(width) + std::size_t(x)];
          RTCIntersectContext context;
          const Ray ray = bench.primary(x, y);
          RTCRayHit hit{};
          setRay(reinterpret_cast<RTCRayN*>(&hit.ray), 1, 0, ray, float(bench.tMin),
                 float(bench.tMax));
          hit.hit.geomID = RTC_INVALID_GEOMETRY_ID;
          rtcInitIntersectContext(&context);
          rtcIntersect1(embree.scene, &context, &hit);
          record = {hit.hit.geomID, hit.hit.primID, hit.ray.tfar, hit.hit.u, hit.hit.v, 0};
          Ray shadowRay;
          if (hit.hit.geomID == RTC_INVALID_GEOMETRY_ID ||
              !bench.shadow(ray, ray.at(hit.ray.tfar),
                            Vec3(hit.hit.Ng_x, hit.hit.Ng_y, hit.hit.Ng_z), shadowRay))
            return 1;
          RTCRay shadow{};
          setRay(reinterpret_cast<RTCRayN*>(&shadow), 1, 0, shadowRay, 0.0f, 1e30f);
          rtcInitIntersectContext(&context);
          rtcOccluded1(embree.scene, &context, &shadow);
          record.shadow = shadow.tfar < 0.0f ? 2 : 1;
          return 2;
        });
      },
      m);
}

void runBare8(const SceneDesc& scene, const BareEmbree& embree, int threads,
              std::vector<PixelRecord>& records, Measurement& m) {
  const BenchRays bench(scene);
  const int width = scene.film.width;
  timeTiledBlocks(
      scene, threads,
      [&](int x0, int x1, int y0, int y1) -> std::uint64_t {
        constexpr unsigned N = 8;
        alignas(32) int valid[N], shadowValid[N];
        RTCRayHit8 hit;
        RTCRay8 shadow;
        Ray rays[N];
        for (unsigned k = 0; k < N; ++k) {
          const int x = x0 + int(k % 4), y = y0 + int(k / 4);
          valid[k] = x < x1 && y < y1 ? -1 : 0;
          rays[k] = bench.primary(valid[k] ? x : x0, valid[k] ? y : y0);
          setRay(reinterpret_cast<RTCRayN*>(&hit.ray), N, k, rays[k], float(bench.tMin),
                 float(bench.tMax));
          hit.hit.geomID[k] = RTC_INVALID_GEOMETRY_ID;
        }
        RTCIntersectContext context;
        rtcInitIntersectContext(&context);
        context.flags = RTC_INTERSECT_CONTEXT_FLAG_COHERENT;
        rtcIntersect8(valid, embree.scene, &context, &hit);
        std::uint64_t cast = 0;
        bool anyShadow = false;
        for (unsigned k = 0; k < N; ++k) {
          shadowValid[k] = 0;
          if (!valid[k]) continue;
          ++cast;
          Ray shadowRay = rays[k];
          if (hit.hit.geomID[k] != RTC_INVALID_GEOMETRY_ID &&
              bench.shadow(rays[k], rays[k].at(hit.ray.tfar[k]),
                           Vec3(hit.hit.Ng_x[k], hit.hit.Ng_y[k], hit.hit.Ng_z[k]), shadowRay)) {
            shadowValid[k] = -1;
            anyShadow = true;
            ++cast;
          }
          setRay(reinterpret_cast<RTCRayN*>(&shadow), N, k, shadowRay, 0.0f, 1e30f);
        }
        if (anyShadow) {
          rtcInitIntersectContext(&context);
          context.flags = RTC_INTERSECT_CONTEXT_FLAG_COHERENT;
          rtcOccluded8(shadowValid, embree.scene, &context, &shadow);
        }
        for (unsigned k = 0; k < N; ++k) {
          if (!valid[k]) continue;
          const int x = x0 + int(k % 4), y = y0 + int(k / 4);
          records[std::size_t(y) * std::size_t(width) + std::size_t(x)] = {
              hit.hit.geomID[k], hit.hit.primID[k],
              hit.ray.tfar[k],   hit.hit.u[k],
              hit.hit.v[k],      shadowValid[k] == 0 ? 0 : shadow.tfar[k] < 0.0f ? 2 : 1};
        }
        return cast;
      },
      m);
}

// crossray's EmbreeAccelerator on the same rays as the bare loops, without shading: separates
// the accelerator wrapper's cost from the integrator's. Each hit's record is completed at the
// detail the renderer asks for the bench's material (no maps, isotropic): Shading.
PixelRecord accelRecord(const Accelerator& accelerator, const Ray& ray, bool found,
                        const SceneHit& hit, const BenchRays& bench, Ray& shadowRay) {
  PixelRecord record;
  if (!found) return record;
  record = {hit.triangleIndex, hit.instanceIndex, hit.t, hit.barycentric.x, hit.barycentric.y, 0};
  const SurfaceRecord s =
      completeSurfaceRecord(accelerator.geometry(), ray, hit, SurfaceDetail::Shading);
  if (bench.shadow(ray, s.point, s.geometricNormal, shadowRay)) record.shadow = 1;
  return record;
}

void runAccel1(const SceneDesc& scene, const EmbreeAccelerator& accelerator, int threads,
               std::vector<PixelRecord>& records, Measurement& m) {
  const BenchRays bench(scene);
  const int width = scene.film.width;
  timeTiledBlocks(
      scene, threads,
      [&](int x0, int x1, int y0, int y1) {
        return perPixel(x0, x1, y0, y1, [&](int x, int y) -> std::uint64_t {
          const Ray ray = bench.primary(x, y);
          SceneHit hit;
          const bool found = accelerator.intersect(ray, bench.tMin, bench.tMax, hit);
          Ray shadowRay;
          PixelRecord& record = records[std::size_t(y) * std::size_t(width) + std::size_t(x)];
          record = accelRecord(accelerator, ray, found, hit, bench, shadowRay);
          if (record.shadow == 0) return 1;
          record.shadow = accelerator.occluded(shadowRay, 0.0, kInfinity) ? 2 : 1;
          return 2;
        });
      },
      m);
}

void runAccel8(const SceneDesc& scene, const EmbreeAccelerator& accelerator, int threads,
               std::vector<PixelRecord>& records, Measurement& m) {
  const BenchRays bench(scene);
  const int width = scene.film.width;
  timeTiledBlocks(
      scene, threads,
      [&](int x0, int x1, int y0, int y1) -> std::uint64_t {
        RayPacket primary, shadow;
        for (int k = 0; k < kPacketSize; ++k) {
          const int x = x0 + k % 4, y = y0 + k / 4;
          primary.active[k] = x < x1 && y < y1;
          if (!primary.active[k]) continue;
          primary.rays[k] = bench.primary(x, y);
          primary.tMin[k] = bench.tMin;
          primary.tMax[k] = bench.tMax;
        }
        SceneHit hits[kPacketSize];
        bool found[kPacketSize], blocked[kPacketSize];
        accelerator.intersectPacket(primary, hits, found);
        for (int k = 0; k < kPacketSize; ++k) {
          if (found[k]) prefetchSurfaceRecord(accelerator.geometry(), hits[k]);
        }
        PixelRecord block[kPacketSize];
        std::uint64_t cast = 0;
        for (int k = 0; k < kPacketSize; ++k) {
          if (!primary.active[k]) continue;
          ++cast;
          block[k] =
              accelRecord(accelerator, primary.rays[k], found[k], hits[k], bench, shadow.rays[k]);
          shadow.active[k] = block[k].shadow != 0;
          shadow.tMax[k] = kInfinity;
          cast += shadow.active[k] ? 1 : 0;
        }
        accelerator.occludedPacket(shadow, blocked);
        for (int k = 0; k < kPacketSize; ++k) {
          if (!primary.active[k]) continue;
          if (shadow.active[k]) block[k].shadow = blocked[k] ? 2 : 1;
          records[std::size_t(y0 + k / 4) * std::size_t(width) + std::size_t(x0 + k % 4)] =
              block[k];
        }
        return cast;
      },
      m);
}

}  // namespace

int main(int argc, char** argv) {
  const int width = argc > 2 ? std::atoi(argv[1]) : 1024;
  const int height = argc > 2 ? std::atoi(argv[2]) : 768;
  const int repetitions = argc > 3 ? std::max(1, std::atoi(argv[3])) : 3;
  const std::string only = argc > 4 && std::string(argv[4]) != "all" ? argv[4] : "";
  const int level = argc > 5 ? std::max(1, std::atoi(argv[5])) : bench::kSphereLevel;
  const auto mesh = std::make_shared<const TriangleMesh>(Sphere(1.0).tessellate(level));
  const SceneDesc scene = benchScene(width, height, mesh);
  std::printf("bench_render: %dx%d, %zu triangles, primary + shadow rays, median of %d\n", width,
              height, mesh->triangleCount(), repetitions);
  const auto runs = [&](const char* part) { return only.empty() || only == part; };

  Measurement renderer[3], bare1[3], bare8[3], accel1[3], accel8[3];
  const std::size_t pixels = std::size_t(width) * std::size_t(height);
  for (int threads : {1, 2}) {
    const BareEmbree embree(*mesh, threads);
    EmbreeOptions embreeOptions;
    embreeOptions.deviceConfig = "threads=" + std::to_string(threads);
    const EmbreeAccelerator accelerator(buildSceneGeometry(scene), embreeOptions);
    std::vector<PixelRecord> bare1Records(pixels), bare8Records(pixels), accel1Records(pixels),
        accel8Records(pixels);
    for (int r = 0; r < repetitions; ++r) {
      if (runs("renderer")) runRenderer(scene, threads, renderer[threads]);
      if (runs("bare1")) runBare1(scene, embree, threads, bare1Records, bare1[threads]);
      if (runs("bare8")) runBare8(scene, embree, threads, bare8Records, bare8[threads]);
      if (runs("accel1")) runAccel1(scene, accelerator, threads, accel1Records, accel1[threads]);
      if (runs("accel8")) runAccel8(scene, accelerator, threads, accel8Records, accel8[threads]);
    }
    if (!only.empty()) continue;
    const auto mrays = [&](const Measurement& m) { return m.mraysPerSecond(); };
    std::printf(
        "  %d thread%s: renderer %6.2f   bare 1 %6.2f   bare 8 %6.2f   accel 1 %6.2f   "
        "accel 8 %6.2f Mrays/s\n",
        threads, threads == 1 ? " " : "s", mrays(renderer[threads]), mrays(bare1[threads]),
        mrays(bare8[threads]), mrays(accel1[threads]), mrays(accel8[threads]));
    std::printf(
        "             renderer / bare 1 %.3f   renderer / bare 8 %.3f   accel 8 / bare 1 "
        "%.3f   accel 8 / bare 8 %.3f\n",
        mrays(renderer[threads]) / mrays(bare1[threads]),
        mrays(renderer[threads]) / mrays(bare8[threads]),
        mrays(accel8[threads]) / mrays(bare1[threads]),
        mrays(accel8[threads]) / mrays(bare8[threads]));
    std::printf(
        "             rays: renderer %llu, bare %llu; packet vs single-ray mismatches: "
        "bare %zu, accel %zu of %zu pixels\n",
        static_cast<unsigned long long>(renderer[threads].rays),
        static_cast<unsigned long long>(bare1[threads].rays),
        mismatches(bare1Records, bare8Records), mismatches(accel1Records, accel8Records), pixels);
  }
  if (!only.empty()) return 0;
  std::printf("  speed-up 2 threads / 1 thread: renderer %.3fx, bare 1 %.3fx, bare 8 %.3fx\n",
              renderer[2].mraysPerSecond() / renderer[1].mraysPerSecond(),
              bare1[2].mraysPerSecond() / bare1[1].mraysPerSecond(),
              bare8[2].mraysPerSecond() / bare8[1].mraysPerSecond());
  return 0;
}
