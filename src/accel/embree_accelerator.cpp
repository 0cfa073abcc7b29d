// The only file that includes Embree (STYLE.md: a move to Embree 4 touches one file).
#include "accel/embree_accelerator.hpp"

#include <embree3/rtcore.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <iostream>
#include <limits>
#include <mutex>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include "accel/unbounded_shapes.hpp"
#include "math/errors.hpp"
#include "math/float_steps.hpp"

namespace crossray {
namespace {

// Embree ignores primitives with a float coordinate outside (-1.844e18, 1.844e18) or NaN
// (rtcCommitScene documentation; FLT_LARGE and isvalid() in its sources).
constexpr float kEmbreeLargestCoordinate = 1.844e18f;

// World bounds of an analytic instance are padded by this fraction of their magnitude so that
// Embree's float ray and float box tests cannot cull a hit the double-precision callback would
// find. The float ray's line is off by ~6e-8 (2^-24) of |origin| + t|direction|; 1e-5 covers
// origins up to ~100x the instance's own coordinate magnitude away.
constexpr double kBoundsPadding = 1e-5;

constexpr unsigned kInvalidId = RTC_INVALID_GEOMETRY_ID;

// |x| and its float rounding both below kEmbreeLargestCoordinate, in one double comparison
// (no conversion: converting a double beyond the float range is undefined).
constexpr double kEmbreeCoordinateBound = roundsToAtLeast(kEmbreeLargestCoordinate);

bool representable(double x) { return std::abs(x) < kEmbreeCoordinateBound; }

// Without short-circuits: every ray of a packet asks, and six comparisons cost less than the
// branches between them.
bool representable(const Vec3& p) {
  return representable(p.x) & representable(p.y) & representable(p.z);
}

bool representable(const Bounds3& b) {
  return !b.empty() && representable(b.lower) && representable(b.upper);
}

// What Embree's ray.valid() asserts (Debian builds it with assertions on): origin and
// direction within +-1.844e18 in float, no NaN interval. No scene value may reach that
// assertion: a ray Embree cannot hold hits nothing.
bool embreeCanTrace(const Ray& ray, double tMin, double tMax) {
  return representable(ray.origin) & representable(ray.direction) & !std::isnan(tMin) &
         !std::isnan(tMax);
}

Bounds3 padded(const Bounds3& b) {
  const Vec3 magnitude = glm::max(glm::abs(b.lower), glm::abs(b.upper));
  const double scale = std::max({magnitude.x, magnitude.y, magnitude.z, b.upper.x - b.lower.x,
                                 b.upper.y - b.lower.y, b.upper.z - b.lower.z});
  const Vec3 pad(kBoundsPadding * scale);
  return {b.lower - pad, b.upper + pad};
}

const char* errorName(RTCError code) {
  switch (code) {
    case RTC_ERROR_NONE: return "RTC_ERROR_NONE";
    case RTC_ERROR_UNKNOWN: return "RTC_ERROR_UNKNOWN";
    case RTC_ERROR_INVALID_ARGUMENT: return "RTC_ERROR_INVALID_ARGUMENT";
    case RTC_ERROR_INVALID_OPERATION: return "RTC_ERROR_INVALID_OPERATION";
    case RTC_ERROR_OUT_OF_MEMORY: return "RTC_ERROR_OUT_OF_MEMORY";
    case RTC_ERROR_UNSUPPORTED_CPU: return "RTC_ERROR_UNSUPPORTED_CPU";
    case RTC_ERROR_CANCELLED: return "RTC_ERROR_CANCELLED";
  }
  return "unknown RTCError";
}

// A mesh as Embree gets it: the triangles it can represent, and where each came from.
struct PreparedMesh {
  std::vector<std::array<std::uint32_t, 3>> triangles;
  std::vector<std::uint32_t> originalIndex;  // Embree primID -> mesh triangle; empty if identical
  Bounds3 objectBounds;                      // of the kept triangles
  std::size_t useCount = 0;
  RTCScene subScene = nullptr;  // built only when the mesh is instanced

  std::uint32_t originalTriangle(unsigned primID) const {
    return originalIndex.empty() ? primID : originalIndex[primID];
  }
};

enum class TopLevelKind : std::uint8_t { Shapes, Mesh };

// What a geometry ID of the top-level scene stands for.
struct TopLevelGeometry {
  TopLevelKind kind = TopLevelKind::Shapes;
  std::uint32_t meshInstanceIndex = 0;
};

}  // namespace

struct EmbreeAccelerator::Impl {
  SceneGeometry geometry;
  EmbreeOptions options;
  EmbreeBuildStats stats;

  RTCDevice device = nullptr;
  RTCScene scene = nullptr;
  std::vector<PreparedMesh> meshes;        // parallel to geometry.meshes
  std::vector<TopLevelGeometry> topLevel;  // by geometry ID
  unsigned shapesGeometryId = kInvalidId;
  std::vector<std::uint32_t> shapeOfPrimitive;  // user primID -> index into geometry.shapes
  std::vector<Bounds3> primitiveBounds;         // padded world bounds per user primID
  UnboundedShapes unbounded;                    // tested beside the hierarchy

  std::mutex errorMutex;
  std::string firstError;
  std::atomic<std::int64_t> allocatedBytes{0};

  Impl(SceneGeometry g, EmbreeOptions o) : geometry(std::move(g)), options(std::move(o)) {}
  ~Impl() {
    if (scene) rtcReleaseScene(scene);
    for (PreparedMesh& mesh : meshes) {
      if (mesh.subScene) rtcReleaseScene(mesh.subScene);
    }
    if (device) rtcReleaseDevice(device);
  }

  void warn(const std::string& message) const {
    if (options.warn) {
      options.warn(message);
    } else {
      std::cerr << "crossray: warning: " << message << '\n';
    }
  }

  // Errors are recorded by the callback and thrown here, between Embree calls: throwing from
  // inside the callback would unwind through Embree's C API.
  void throwIfEmbreeFailed(const char* during) {
    std::lock_guard<std::mutex> lock(errorMutex);
    if (!firstError.empty())
      throw RenderError("Embree error " + std::string(during) + ": " + firstError);
  }

  void createDevice();
  void prepareMeshes();
  void buildShapes(RTCScene target, unsigned geometryId);
  void buildMeshInstance(RTCScene target, unsigned geometryId, std::uint32_t instanceIndex);
  RTCGeometry newTriangleGeometry(const PreparedMesh& prepared, const TriangleMesh& mesh);
  void build();
};

namespace {

void recordError(void* userPtr, RTCError code, const char* message) {
  auto* impl = static_cast<EmbreeAccelerator::Impl*>(userPtr);
  std::lock_guard<std::mutex> lock(impl->errorMutex);
  if (impl->firstError.empty()) {
    impl->firstError = std::string(errorName(code)) + ": " + (message ? message : "(no message)");
  }
}

bool monitorMemory(void* userPtr, ssize_t bytes, bool /*post*/) {
  auto* impl = static_cast<EmbreeAccelerator::Impl*>(userPtr);
  const auto delta = static_cast<std::int64_t>(bytes);
  const std::int64_t total = impl->allocatedBytes.fetch_add(delta) + delta;
  if (delta > 0 && total > static_cast<std::int64_t>(impl->options.memoryLimitBytes)) {
    impl->allocatedBytes.fetch_sub(delta);  // refused: Embree does not keep this allocation
    return false;
  }
  return true;
}

// The context every query passes to Embree: the original double-precision rays and the
// nearest analytic hit so far, one entry per lane of the query (one for rtcIntersect1, eight
// for rtcIntersect8). Embree hands `embree` back to the callbacks, which cast it back; a
// ray's id is its entry.
struct DoubleRayContext {
  RTCIntersectContext embree;
  const EmbreeAccelerator::Impl* impl;
  const Ray* worldRay;
  const double* tMin;
  const double* tMax;
  double* shapeT;  // t of the nearest analytic hit so far (valid while it is Embree's nearest)
  std::uint32_t* shapeIndex;
  ShapeHit* shapeHit;
  bool occlusionFilter;  // the closest-hit query judges mesh faces as occluded does
};
static_assert(std::is_standard_layout_v<DoubleRayContext>);
static_assert(offsetof(DoubleRayContext, embree) == 0);

DoubleRayContext* doubleRayContext(RTCIntersectContext* context) {
  return reinterpret_cast<DoubleRayContext*>(context);
}

// The per-lane state a query of `lanes` rays keeps: its analytic hits so far.
template <int lanes>
struct LaneState {
  double shapeT[lanes];
  std::uint32_t shapeIndex[lanes];
  ShapeHit shapeHit[lanes];
};

void shapeBounds(const RTCBoundsFunctionArguments* args) {
  const auto* impl = static_cast<const EmbreeAccelerator::Impl*>(args->geometryUserPtr);
  const Bounds3& b = impl->primitiveBounds[args->primID];
  RTCBounds& out = *args->bounds_o;
  out.lower_x = roundedDown(b.lower.x);
  out.lower_y = roundedDown(b.lower.y);
  out.lower_z = roundedDown(b.lower.z);
  out.upper_x = roundedUp(b.upper.x);
  out.upper_y = roundedUp(b.upper.y);
  out.upper_z = roundedUp(b.upper.z);
}

// Callbacks see N lanes (1 for rtcIntersect1, 8 for rtcIntersect8, also when Embree traces
// one lane of a packet alone; 1 for each ray of an emulated packet), laid out as RTCRayHitN /
// RTCRayN; a ray's id is its lane in the context (initializeRay).
void shapeIntersect(const RTCIntersectFunctionNArguments* args) {
  DoubleRayContext& context = *doubleRayContext(args->context);
  const unsigned N = args->N;
  RTCRayN* ray = RTCRayHitN_RayN(args->rayhit, N);
  RTCHitN* rayHit = RTCRayHitN_HitN(args->rayhit, N);
  const std::uint32_t shapeIndex = context.impl->shapeOfPrimitive[args->primID];
  const ShapeInstance& instance = context.impl->geometry.shapes[shapeIndex];
  for (unsigned i = 0; i < N; ++i) {
    if (args->valid[i] == 0) continue;
    const unsigned lane = RTCRayN_id(ray, N, i);
    // Only nearer hits count: the nearest analytic hit is known in double, a triangle's in
    // float.
    const bool nearestIsShape = RTCHitN_geomID(rayHit, N, i) == args->geomID &&
                                RTCHitN_instID(rayHit, N, i, 0) == kInvalidId;
    const double tMax =
        nearestIsShape ? context.shapeT[lane]
                       : std::min(context.tMax[lane], static_cast<double>(RTCRayN_tfar(ray, N, i)));
    ShapeHit hit;
    if (!instance.shape->intersect(toObjectSpace(instance.objectToWorld, context.worldRay[lane]),
                                   context.tMin[lane], tMax, hit)) {
      continue;
    }
    context.shapeT[lane] = hit.t;
    context.shapeIndex[lane] = shapeIndex;
    context.shapeHit[lane] = hit;
    // Rounded up so that Embree culls nothing nearer than the double-precision t.
    RTCRayN_tfar(ray, N, i) = roundedUp(hit.t);
    RTCHitN_u(rayHit, N, i) = 0.0f;
    RTCHitN_v(rayHit, N, i) = 0.0f;
    RTCHitN_Ng_x(rayHit, N, i) = 0.0f;
    RTCHitN_Ng_y(rayHit, N, i) = 0.0f;
    RTCHitN_Ng_z(rayHit, N, i) = 0.0f;
    RTCHitN_primID(rayHit, N, i) = args->primID;
    RTCHitN_geomID(rayHit, N, i) = args->geomID;
    RTCHitN_instID(rayHit, N, i, 0) = args->context->instID[0];
  }
}

void shapeOccluded(const RTCOccludedFunctionNArguments* args) {
  const DoubleRayContext& context = *doubleRayContext(args->context);
  const ShapeInstance& instance =
      context.impl->geometry.shapes[context.impl->shapeOfPrimitive[args->primID]];
  for (unsigned i = 0; i < args->N; ++i) {
    if (args->valid[i] == 0) continue;
    const unsigned lane = RTCRayN_id(args->ray, args->N, i);
    if (instance.shape->occluded(toObjectSpace(instance.objectToWorld, context.worldRay[lane]),
                                 context.tMin[lane], context.tMax[lane])) {
      // Embree's "occluded" marker
      RTCRayN_tfar(args->ray, args->N, i) = -std::numeric_limits<float>::infinity();
    }
  }
}

// The scene's mesh hit filter on a candidate triangle hit (alpha masks, single-sided
// materials): a rejected candidate is invisible to both queries.
void meshFilter(const RTCFilterFunctionNArguments* args, bool occlusion) {
  const DoubleRayContext& context = *doubleRayContext(args->context);
  const EmbreeAccelerator::Impl& impl = *context.impl;
  const unsigned N = args->N;
  for (unsigned i = 0; i < N; ++i) {
    if (args->valid[i] == 0) continue;
    const unsigned instID = RTCHitN_instID(args->hit, N, i, 0);
    const bool instanced = instID != kInvalidId;
    const TopLevelGeometry& top =
        impl.topLevel[instanced ? instID : RTCHitN_geomID(args->hit, N, i)];
    const MeshInstance& instance = impl.geometry.meshInstances[top.meshInstanceIndex];
    SceneHit hit;
    hit.t = static_cast<double>(RTCRayN_tfar(args->ray, N, i));  // the candidate's distance
    hit.kind = HitKind::Mesh;
    hit.instanceIndex = top.meshInstanceIndex;
    hit.triangleIndex =
        impl.meshes[instance.meshIndex].originalTriangle(RTCHitN_primID(args->hit, N, i));
    hit.barycentric = Vec2(RTCHitN_u(args->hit, N, i), RTCHitN_v(args->hit, N, i));
    const unsigned lane = RTCRayN_id(args->ray, N, i);
    if (!impl.geometry.meshHitFilter(impl.geometry, hit, context.worldRay[lane], occlusion))
      args->valid[i] = 0;
  }
}

void meshIntersectFilter(const RTCFilterFunctionNArguments* args) {
  meshFilter(args, doubleRayContext(args->context)->occlusionFilter);
}
void meshOccludedFilter(const RTCFilterFunctionNArguments* args) { meshFilter(args, true); }

// Points the context at `lanes` rays and their state; every lane starts without a shape hit.
template <int lanes>
void initializeContext(DoubleRayContext& context, const EmbreeAccelerator::Impl* impl,
                       const Ray* worldRay, const double* tMin, const double* tMax,
                       LaneState<lanes>& state) {
  rtcInitIntersectContext(&context.embree);
  if (lanes > 1) context.embree.flags = RTC_INTERSECT_CONTEXT_FLAG_COHERENT;
  context.impl = impl;
  context.worldRay = worldRay;
  context.tMin = tMin;
  context.tMax = tMax;
  context.shapeT = state.shapeT;
  context.shapeIndex = state.shapeIndex;
  context.shapeHit = state.shapeHit;
  context.occlusionFilter = false;
  for (int i = 0; i < lanes; ++i) {
    state.shapeT[i] = tMax[i];
    state.shapeIndex[i] = 0;
  }
}

// The float interval contains the double one, so Embree's culling never loses a hit; the
// exact bounds are applied in double by the callbacks and to triangle hits afterwards.
void initializeRay(RTCRayN* ray, unsigned N, unsigned i, const Ray& worldRay, float tNear,
                   double tMax) {
  RTCRayN_org_x(ray, N, i) = static_cast<float>(worldRay.origin.x);
  RTCRayN_org_y(ray, N, i) = static_cast<float>(worldRay.origin.y);
  RTCRayN_org_z(ray, N, i) = static_cast<float>(worldRay.origin.z);
  RTCRayN_dir_x(ray, N, i) = static_cast<float>(worldRay.direction.x);
  RTCRayN_dir_y(ray, N, i) = static_cast<float>(worldRay.direction.y);
  RTCRayN_dir_z(ray, N, i) = static_cast<float>(worldRay.direction.z);
  RTCRayN_tnear(ray, N, i) = tNear;
  RTCRayN_tfar(ray, N, i) =
      std::isinf(tMax) ? std::numeric_limits<float>::infinity() : roundedUp(tMax);
  RTCRayN_time(ray, N, i) = 0.0f;
  RTCRayN_mask(ray, N, i) = ~0u;
  // The ray's lane in the query's context. Callbacks index the context by it, not by their
  // own lane: on ISAs without native 8-wide packets (SSE) Embree emulates rtcIntersect8 and
  // rtcOccluded8 one ray at a time, and its callbacks then see each ray as lane 0 of N = 1.
  RTCRayN_id(ray, N, i) = i;
  RTCRayN_flags(ray, N, i) = 0;
}

void initializeHit(RTCHitN* hit, unsigned N, unsigned i) {
  RTCHitN_geomID(hit, N, i) = kInvalidId;
  RTCHitN_primID(hit, N, i) = kInvalidId;
  RTCHitN_instID(hit, N, i, 0) = kInvalidId;
}

enum class Resolved : std::uint8_t { Miss, Hit, Again };

// Lane i of Embree's answer as a SceneHit. Again: a float triangle hit at or below tMin, which
// must not hide a real hit behind it; the caller looks again from tNear past it.
Resolved resolveHit(const EmbreeAccelerator::Impl& impl, const DoubleRayContext& context,
                    RTCRayHitN* rayHit, unsigned N, unsigned i, SceneHit& hit, float& tNear) {
  RTCRayN* ray = RTCRayHitN_RayN(rayHit, N);
  RTCHitN* embreeHit = RTCRayHitN_HitN(rayHit, N);
  const unsigned geomID = RTCHitN_geomID(embreeHit, N, i);
  if (geomID == kInvalidId) return Resolved::Miss;
  const unsigned instID = RTCHitN_instID(embreeHit, N, i, 0);
  const TopLevelGeometry& top = impl.topLevel[instID != kInvalidId ? instID : geomID];
  if (top.kind == TopLevelKind::Shapes) {
    hit = SceneHit{};
    hit.t = context.shapeT[i];
    hit.kind = HitKind::Shape;
    hit.instanceIndex = context.shapeIndex[i];
    hit.shapeHit = context.shapeHit[i];
    return Resolved::Hit;
  }
  const float tfar = RTCRayN_tfar(ray, N, i);
  const double t = static_cast<double>(tfar);
  if (t >= context.tMax[i]) return Resolved::Miss;
  if (t <= context.tMin[i]) {
    tNear = nextFloatUp(tfar);
    return Resolved::Again;
  }
  const MeshInstance& instance = impl.geometry.meshInstances[top.meshInstanceIndex];
  hit = SceneHit{};
  hit.t = t;
  hit.kind = HitKind::Mesh;
  hit.instanceIndex = top.meshInstanceIndex;
  hit.triangleIndex =
      impl.meshes[instance.meshIndex].originalTriangle(RTCHitN_primID(embreeHit, N, i));
  // Embree's (u, v) = (w1, w2) of (6.60)
  hit.barycentric = Vec2(RTCHitN_u(embreeHit, N, i), RTCHitN_v(embreeHit, N, i));
  return Resolved::Hit;
}

// Robust mode makes Embree's triangle test watertight (edge functions computed from each edge's
// two vertices alone, the same in both triangles that share it), so a ray through a shared
// edge hits one of them. The default test rounds the two sides differently and can pass
// between them, showing what lies behind (docs/ray-tracer.md, "Watertight triangles").
RTCScene newScene(RTCDevice device) {
  RTCScene scene = rtcNewScene(device);
  rtcSetSceneFlags(scene, RTC_SCENE_FLAG_ROBUST);
  rtcSetSceneBuildQuality(scene, RTC_BUILD_QUALITY_HIGH);
  return scene;
}

}  // namespace

void EmbreeAccelerator::Impl::createDevice() {
  std::string config = options.deviceConfig;
  if (!options.isaConfig.empty()) config += (config.empty() ? "" : ",") + options.isaConfig;
  device = rtcNewDevice(config.empty() ? nullptr : config.c_str());
  if (!device) {
    throw RenderError("Embree error creating the device with config '" + config +
                      "': " + errorName(rtcGetDeviceError(nullptr)));
  }
  rtcSetDeviceErrorFunction(device, recordError, this);
  if (options.memoryLimitBytes > 0) rtcSetDeviceMemoryMonitorFunction(device, monitorMemory, this);
}

void EmbreeAccelerator::Impl::prepareMeshes() {
  meshes.resize(geometry.meshes.size());
  for (const MeshInstance& instance : geometry.meshInstances) ++meshes[instance.meshIndex].useCount;
  for (std::size_t m = 0; m < meshes.size(); ++m) {
    PreparedMesh& prepared = meshes[m];
    if (prepared.useCount == 0) continue;
    const TriangleMesh& mesh = *geometry.meshes[m];
    std::vector<bool> vertexOk(mesh.positions.size());
    for (std::size_t v = 0; v < mesh.positions.size(); ++v) {
      vertexOk[v] = representable(mesh.positions[v]);
    }
    std::size_t dropped = 0;
    std::size_t firstDropped = 0;
    prepared.triangles.reserve(mesh.triangles.size());
    for (std::size_t k = 0; k < mesh.triangles.size(); ++k) {
      const auto& tri = mesh.triangles[k];
      if (vertexOk[tri[0]] && vertexOk[tri[1]] && vertexOk[tri[2]]) {
        prepared.triangles.push_back(tri);
        for (std::uint32_t index : tri) prepared.objectBounds.extend(mesh.positions[index]);
        if (dropped > 0) prepared.originalIndex.push_back(static_cast<std::uint32_t>(k));
        continue;
      }
      if (dropped++ == 0) {
        firstDropped = k;
        // From here on primIDs and triangle indices differ: record the mapping so far.
        prepared.originalIndex.resize(prepared.triangles.size());
        for (std::size_t i = 0; i < prepared.originalIndex.size(); ++i) {
          prepared.originalIndex[i] = static_cast<std::uint32_t>(i);
        }
      }
    }
    stats.meshTriangles += prepared.triangles.size();
    stats.droppedTriangles += dropped;
    if (dropped > 0) {
      warn("Embree: " + geometry.describeMesh(m) + ": dropped " + std::to_string(dropped) + " of " +
           std::to_string(mesh.triangles.size()) +
           " triangles with a non-finite vertex or a coordinate beyond +-1.844e18 (first: "
           "triangle " +
           std::to_string(firstDropped) + ")");
    }
  }
}

RTCGeometry EmbreeAccelerator::Impl::newTriangleGeometry(const PreparedMesh& prepared,
                                                         const TriangleMesh& mesh) {
  RTCGeometry triangles = rtcNewGeometry(device, RTC_GEOMETRY_TYPE_TRIANGLE);
  auto* vertices = static_cast<float*>(rtcSetNewGeometryBuffer(triangles, RTC_BUFFER_TYPE_VERTEX, 0,
                                                               RTC_FORMAT_FLOAT3, 3 * sizeof(float),
                                                               mesh.positions.size()));
  auto* indices = static_cast<std::uint32_t*>(
      rtcSetNewGeometryBuffer(triangles, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3,
                              3 * sizeof(std::uint32_t), prepared.triangles.size()));
  if (vertices && indices) {
    for (std::size_t v = 0; v < mesh.positions.size(); ++v) {
      // Vertices only dropped triangles use may be unrepresentable; Embree never reads them.
      const Vec3& p = mesh.positions[v];
      const bool ok = representable(p);
      vertices[3 * v + 0] = ok ? static_cast<float>(p.x) : 0.0f;
      vertices[3 * v + 1] = ok ? static_cast<float>(p.y) : 0.0f;
      vertices[3 * v + 2] = ok ? static_cast<float>(p.z) : 0.0f;
    }
    for (std::size_t k = 0; k < prepared.triangles.size(); ++k) {
      for (int c = 0; c < 3; ++c) indices[3 * k + c] = prepared.triangles[k][c];
    }
  }
  if (geometry.meshHitFilter) {
    rtcSetGeometryUserData(triangles, this);
    rtcSetGeometryIntersectFilterFunction(triangles, meshIntersectFilter);
    rtcSetGeometryOccludedFilterFunction(triangles, meshOccludedFilter);
  }
  rtcSetGeometryBuildQuality(triangles, RTC_BUILD_QUALITY_HIGH);
  rtcCommitGeometry(triangles);
  return triangles;
}

void EmbreeAccelerator::Impl::buildShapes(RTCScene target, unsigned geometryId) {
  unbounded = UnboundedShapes(geometry);
  stats.unboundedShapeInstances = unbounded.size();
  for (std::size_t i = 0; i < geometry.shapes.size(); ++i) {
    const ShapeInstance& instance = geometry.shapes[i];
    if (unbounded.contains(static_cast<std::uint32_t>(i))) continue;
    const Bounds3 world = padded(instance.shape->bounds().transformed(instance.objectToWorld));
    if (!representable(world)) {
      ++stats.droppedShapeInstances;
      warn("Embree: shape instance " + std::to_string(i) + " (" +
           std::string(instance.shape->typeName()) + ", object id " +
           std::to_string(instance.objectId) +
           ") dropped: its world bounds are not finite or exceed +-1.844e18");
      continue;
    }
    shapeOfPrimitive.push_back(static_cast<std::uint32_t>(i));
    primitiveBounds.push_back(world);
  }
  stats.shapeInstances = shapeOfPrimitive.size();
  if (shapeOfPrimitive.empty()) return;

  // One user geometry for all analytic instances, one generic set of callbacks for all shapes.
  RTCGeometry user = rtcNewGeometry(device, RTC_GEOMETRY_TYPE_USER);
  rtcSetGeometryUserPrimitiveCount(user, static_cast<unsigned>(shapeOfPrimitive.size()));
  rtcSetGeometryUserData(user, this);
  rtcSetGeometryBoundsFunction(user, shapeBounds, nullptr);
  rtcSetGeometryIntersectFunction(user, shapeIntersect);
  rtcSetGeometryOccludedFunction(user, shapeOccluded);
  rtcSetGeometryBuildQuality(user, RTC_BUILD_QUALITY_HIGH);
  rtcCommitGeometry(user);
  rtcAttachGeometryByID(target, user, geometryId);
  rtcReleaseGeometry(user);
  shapesGeometryId = geometryId;
  topLevel.push_back({TopLevelKind::Shapes, 0});
}

void EmbreeAccelerator::Impl::buildMeshInstance(RTCScene target, unsigned geometryId,
                                                std::uint32_t instanceIndex) {
  const MeshInstance& instance = geometry.meshInstances[instanceIndex];
  PreparedMesh& prepared = meshes[instance.meshIndex];
  const TriangleMesh& mesh = *geometry.meshes[instance.meshIndex];
  const bool direct = prepared.useCount == 1 && instance.objectToWorld.isIdentity();
  if (direct) {
    RTCGeometry triangles = newTriangleGeometry(prepared, mesh);
    rtcAttachGeometryByID(target, triangles, geometryId);
    rtcReleaseGeometry(triangles);
    topLevel.push_back({TopLevelKind::Mesh, instanceIndex});
    return;
  }
  if (!prepared.subScene) {
    prepared.subScene = newScene(device);
    RTCGeometry triangles = newTriangleGeometry(prepared, mesh);
    rtcAttachGeometryByID(prepared.subScene, triangles, 0);
    rtcReleaseGeometry(triangles);
    rtcCommitScene(prepared.subScene);
    ++stats.instancedMeshes;
  }
  // The instance transform as Embree wants it: float 3x4, column-major (columns of M, then T).
  const Mat4& m = instance.objectToWorld.matrix();
  float transform[12];
  for (int column = 0; column < 4; ++column) {
    for (int row = 0; row < 3; ++row)
      transform[3 * column + row] = static_cast<float>(m[column][row]);
  }
  RTCGeometry placed = rtcNewGeometry(device, RTC_GEOMETRY_TYPE_INSTANCE);
  rtcSetGeometryInstancedScene(placed, prepared.subScene);
  rtcSetGeometryTransform(placed, 0, RTC_FORMAT_FLOAT3X4_COLUMN_MAJOR, transform);
  rtcCommitGeometry(placed);
  rtcAttachGeometryByID(target, placed, geometryId);
  rtcReleaseGeometry(placed);
  topLevel.push_back({TopLevelKind::Mesh, instanceIndex});
}

void EmbreeAccelerator::Impl::build() {
  validateSceneGeometry(geometry);
  createDevice();
  prepareMeshes();
  scene = newScene(device);
  buildShapes(scene, 0);
  stats.meshInstances = geometry.meshInstances.size();
  for (std::size_t i = 0; i < geometry.meshInstances.size(); ++i) {
    const MeshInstance& instance = geometry.meshInstances[i];
    const PreparedMesh& prepared = meshes[instance.meshIndex];
    if (prepared.triangles.empty()) continue;  // nothing Embree could hit
    const Bounds3 world = padded(prepared.objectBounds.transformed(instance.objectToWorld));
    if (!representable(world)) {
      ++stats.droppedMeshInstances;
      warn("Embree: mesh instance " + std::to_string(i) + " (object id " +
           std::to_string(instance.objectId) + ") of " + geometry.describeMesh(instance.meshIndex) +
           " dropped: its world bounds exceed +-1.844e18");
      continue;
    }
    buildMeshInstance(scene, static_cast<unsigned>(topLevel.size()), static_cast<std::uint32_t>(i));
    throwIfEmbreeFailed("while building mesh instances");
  }
  throwIfEmbreeFailed("while building the scene");
  rtcCommitScene(scene);
  throwIfEmbreeFailed("while committing the scene");
}

EmbreeAccelerator::EmbreeAccelerator(SceneGeometry geometry, EmbreeOptions options)
    : impl_(std::make_unique<Impl>(std::move(geometry), std::move(options))) {
  impl_->build();
}

EmbreeAccelerator::~EmbreeAccelerator() = default;

const SceneGeometry& EmbreeAccelerator::geometry() const { return impl_->geometry; }

const EmbreeBuildStats& EmbreeAccelerator::stats() const { return impl_->stats; }

bool EmbreeAccelerator::intersect(const Ray& worldRay, double tMin, double tMax,
                                  SceneHit& hit) const {
  return nearest(worldRay, tMin, tMax, hit, false);
}

bool EmbreeAccelerator::nearestOccluder(const Ray& worldRay, double tMin, double tMax,
                                        SceneHit& hit) const {
  return nearest(worldRay, tMin, tMax, hit, true);
}

bool EmbreeAccelerator::nearest(const Ray& worldRay, double tMin, double tMax, SceneHit& hit,
                                bool occlusion) const {
  if (!embreeCanTrace(worldRay, tMin, tMax)) return false;
  // The unbounded shapes first: their nearest hit bounds the hierarchy's search, which then
  // finds only something nearer.
  SceneHit unboundedHit;
  const bool unboundedFound =
      !impl_->unbounded.empty() &&
      impl_->unbounded.intersect(impl_->geometry, worldRay, tMin, tMax, unboundedHit);
  float tNear = std::max(0.0f, roundedDown(tMin));
  // A float triangle hit can land within an ulp outside (tMin, tMax); one at or below tMin
  // must not hide a real hit behind it, so look again past it (a few times at most).
  for (int attempt = 0; attempt < 4; ++attempt) {
    DoubleRayContext context;
    LaneState<1> state;
    initializeContext(context, impl_.get(), &worldRay, &tMin, &tMax, state);
    context.occlusionFilter = occlusion;
    RTCRayHit rayHit;
    auto* rayHitN = reinterpret_cast<RTCRayHitN*>(&rayHit);
    initializeRay(RTCRayHitN_RayN(rayHitN, 1), 1, 0, worldRay, tNear, tMax);
    initializeHit(RTCRayHitN_HitN(rayHitN, 1), 1, 0);
    rtcIntersect1(impl_->scene, &context.embree, &rayHit);
    const Resolved resolved = resolveHit(*impl_, context, rayHitN, 1, 0, hit, tNear);
    if (resolved == Resolved::Again) continue;
    if (resolved == Resolved::Hit) return true;
    break;
  }
  if (unboundedFound) hit = unboundedHit;
  return unboundedFound;
}

bool EmbreeAccelerator::occluded(const Ray& worldRay, double tMin, double tMax) const {
  // Triangle hits within a float ulp outside (tMin, tMax) may count: harmless for shadow rays,
  // whose intervals stop well short of the surfaces at either end.
  if (!embreeCanTrace(worldRay, tMin, tMax)) return false;
  if (!impl_->unbounded.empty() && impl_->unbounded.occluded(impl_->geometry, worldRay, tMin, tMax))
    return true;
  DoubleRayContext context;
  LaneState<1> state;
  initializeContext(context, impl_.get(), &worldRay, &tMin, &tMax, state);
  RTCRay ray;
  initializeRay(reinterpret_cast<RTCRayN*>(&ray), 1, 0, worldRay, std::max(0.0f, roundedDown(tMin)),
                tMax);
  rtcOccluded1(impl_->scene, &context.embree, &ray);
  return ray.tfar == -std::numeric_limits<float>::infinity();
}

namespace {

// The packet's rays in Embree's layout, with the valid mask: a lane is traced when it is active
// and Embree can trace it (embreeCanTrace); the others get an empty interval. False when no lane
// is traced.
bool initializePacketRays(const RayPacket& packet, RTCRayN* rays, int (&valid)[kPacketSize]) {
  constexpr unsigned N = kPacketSize;
  bool any = false;
  // An untraced lane holds this ray: its own may be unset or beyond Embree's range, and
  // Embree's SSE kernels check every lane of a 4-wide half they trace.
  const Ray idle{Vec3(0.0), Vec3(0.0, 0.0, 1.0)};
  for (unsigned i = 0; i < N; ++i) {
    const bool traced =
        packet.active[i] && embreeCanTrace(packet.rays[i], packet.tMin[i], packet.tMax[i]);
    valid[i] = traced ? -1 : 0;
    any = any || traced;
    initializeRay(rays, N, i, traced ? packet.rays[i] : idle,
                  traced ? std::max(0.0f, roundedDown(packet.tMin[i])) : 0.0f,
                  traced ? packet.tMax[i] : 0.0);
  }
  return any;
}

// One rtcIntersect8 for the packet; a lane whose float hit lands at or below its tMin (rare:
// rays leaving a surface) is asked again alone, so every lane gets the single-ray answer.
void intersectHierarchy(const EmbreeAccelerator& self, const EmbreeAccelerator::Impl& impl,
                        const RayPacket& packet, SceneHit (&hits)[kPacketSize],
                        bool (&found)[kPacketSize]) {
  static_assert(kPacketSize == 8, "the packet is traced with rtcIntersect8");
  constexpr unsigned N = kPacketSize;
  alignas(32) int valid[N];
  DoubleRayContext context;
  LaneState<N> state;
  initializeContext(context, &impl, packet.rays, packet.tMin, packet.tMax, state);
  RTCRayHit8 rayHit;
  auto* rayHitN = reinterpret_cast<RTCRayHitN*>(&rayHit);
  for (unsigned i = 0; i < N; ++i) {
    found[i] = false;
    initializeHit(RTCRayHitN_HitN(rayHitN, N), N, i);
  }
  if (!initializePacketRays(packet, RTCRayHitN_RayN(rayHitN, N), valid)) return;
  rtcIntersect8(valid, impl.scene, &context.embree, &rayHit);
  for (unsigned i = 0; i < N; ++i) {
    if (valid[i] == 0) continue;
    float tNear = 0.0f;
    const Resolved resolved = resolveHit(impl, context, rayHitN, N, i, hits[i], tNear);
    found[i] = resolved == Resolved::Again
                   ? self.intersect(packet.rays[i], packet.tMin[i], packet.tMax[i], hits[i])
                   : resolved == Resolved::Hit;
  }
}

}  // namespace

void EmbreeAccelerator::intersectPacket(const RayPacket& packet, SceneHit (&hits)[kPacketSize],
                                        bool (&found)[kPacketSize]) const {
  if (impl_->unbounded.empty()) {
    intersectHierarchy(*this, *impl_, packet, hits, found);
    return;
  }
  // Each lane's nearest hit on the unbounded shapes bounds its search of the hierarchy (as in
  // intersect), which then finds only something nearer; a lane it leaves empty gets that hit.
  RayPacket lowered = packet;
  SceneHit unboundedHits[kPacketSize];
  bool unboundedFound[kPacketSize];
  for (int i = 0; i < kPacketSize; ++i) {
    unboundedFound[i] = packet.active[i] &&
                        embreeCanTrace(packet.rays[i], packet.tMin[i], packet.tMax[i]) &&
                        impl_->unbounded.intersect(impl_->geometry, packet.rays[i], packet.tMin[i],
                                                   lowered.tMax[i], unboundedHits[i]);
  }
  intersectHierarchy(*this, *impl_, lowered, hits, found);
  for (int i = 0; i < kPacketSize; ++i) {
    if (found[i] || !unboundedFound[i]) continue;
    hits[i] = unboundedHits[i];
    found[i] = true;
  }
}

void EmbreeAccelerator::occludedPacket(const RayPacket& packet,
                                       bool (&blocked)[kPacketSize]) const {
  constexpr unsigned N = kPacketSize;
  alignas(32) int valid[N];
  DoubleRayContext context;
  LaneState<N> state;
  initializeContext(context, impl_.get(), packet.rays, packet.tMin, packet.tMax, state);
  RTCRay8 ray;
  for (unsigned i = 0; i < N; ++i) blocked[i] = false;
  if (!initializePacketRays(packet, reinterpret_cast<RTCRayN*>(&ray), valid)) return;
  rtcOccluded8(valid, impl_->scene, &context.embree, &ray);
  for (unsigned i = 0; i < N; ++i) {
    blocked[i] = valid[i] != 0 && ray.tfar[i] == -std::numeric_limits<float>::infinity();
  }
  if (impl_->unbounded.empty()) return;
  for (unsigned i = 0; i < N; ++i) {
    blocked[i] =
        blocked[i] || (valid[i] != 0 && impl_->unbounded.occluded(impl_->geometry, packet.rays[i],
                                                                  packet.tMin[i], packet.tMax[i]));
  }
}

}  // namespace crossray
