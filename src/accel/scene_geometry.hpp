#pragma once
// What an accelerator is built from, what it returns, and how the closest hit becomes a
// world-space surface record (the second of the two phases, STYLE.md).
//
// Conventions:
// - Every instance carries an object-to-world Transform. Rays are taken to object space with
//   inversePoint / inverseVector and are NOT renormalized, so t means the same thing in world
//   and object space (6.51) and a hit's t can be compared across instances.
// - Triangles are counter-clockwise seen from the side their normal points to (7.23).
// - Mesh hits report barycentrics (w1, w2) of the book's §6.2.1 (6.60): the hit point is
//   w0 P0 + w1 P1 + w2 P2 with w0 = 1 - w1 - w2. Embree's (u, v) are the same numbers.
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "geometry/mesh.hpp"
#include "geometry/ray.hpp"
#include "geometry/shape.hpp"
#include "math/transform.hpp"

namespace crossray {

struct SceneHit;

// An analytic shape placed in the world.
struct ShapeInstance {
  ShapePtr shape;
  Transform objectToWorld;
  std::uint32_t objectId = 0;    // reported in the surface record (picking, AOVs)
  std::uint32_t materialId = 0;  // index the shading layer resolves
};

// One placement of SceneGeometry::meshes[meshIndex]. A mesh may be placed many times.
struct MeshInstance {
  std::uint32_t meshIndex = 0;
  Transform objectToWorld;
  std::uint32_t objectId = 0;
  std::uint32_t materialId = 0;
};

struct SceneGeometry {
  std::vector<ShapeInstance> shapes;
  std::vector<std::shared_ptr<const TriangleMesh>> meshes;
  // Optional names for diagnostics: empty, or one per entry of `meshes`.
  std::vector<std::string> meshNames;
  std::vector<MeshInstance> meshInstances;

  // "mesh 3 'teapot'" (or "mesh 3" without a name), for warnings and errors.
  std::string describeMesh(std::size_t meshIndex) const;

  // Optional: decides whether a candidate mesh hit counts (alpha-masked and single-sided
  // materials); empty = every hit counts. Called from any thread during traversal with the
  // geometry the accelerator holds (its own copy of this one), the hit's t, instance,
  // triangle and barycentrics, the ray, and whether the query is `occluded` (a shadow ray).
  // Analytic shapes are never filtered (no scene gives them such materials).
  std::function<bool(const SceneGeometry& geometry, const SceneHit& hit, const Ray& worldRay,
                     bool occlusion)>
      meshHitFilter;
};

// Throws InputError naming the offending entry if a shape or mesh pointer is null, a mesh
// instance names a mesh that does not exist, a triangle indexes past its mesh's vertices,
// normals/uvs are neither empty nor one per vertex, or meshNames has the wrong size.
// Non-finite vertex positions are NOT rejected here: accelerators count and report them.
void validateSceneGeometry(const SceneGeometry& geometry);

enum class HitKind : std::uint8_t { Shape, Mesh };

// Phase 1 result: the nearest hit, cheap to produce inside the accelerator.
struct SceneHit {
  double t = kInfinity;
  HitKind kind = HitKind::Shape;
  // Index into SceneGeometry::shapes (kind Shape) or SceneGeometry::meshInstances (kind Mesh).
  std::uint32_t instanceIndex = 0;
  ShapeHit shapeHit;                // kind Shape: the shape's own uv and part
  std::uint32_t triangleIndex = 0;  // kind Mesh: index into the mesh's triangles
  Vec2 barycentric{0.0};            // kind Mesh: (w1, w2) of (6.60), see the file comment
};

// Phase 2 result, world space.
struct SurfaceRecord {
  Vec3 point{0.0};  // on the surface (the shape's re-projected point, or the barycentric point)
  // Unit. Shapes: the shape's normal (outward for closed shapes). Meshes: the side of
  // (P1-P0)x(P2-P0) in object space. Carried to world space by the inverse transpose (§4.5),
  // so it stays outward under mirroring transforms too.
  Vec3 geometricNormal{0.0};
  // Unit. Meshes with vertex normals: the interpolated normal (6.61) carried to world space
  // by the inverse transpose; otherwise the geometric normal.
  Vec3 shadingNormal{0.0};
  Vec2 uv{0.0};  // shapes: the shape's uv; meshes: interpolated uvs, or (w1, w2) without them
  // The direction of increasing u in world space (the x axis of the tangent frame, 7.37),
  // which orients anisotropic highlights (7.72). Shapes: dpdu; meshes: the triangle's s
  // direction (7.36), or its first edge without uvs. Neither unit nor orthogonal to the
  // normal: only anisotropic shading needs it, so it orthogonalizes it (materials.glsl's
  // TangentFrameX).
  Vec3 tangent{1.0, 0.0, 0.0};
  // World-space partial derivatives of the point with respect to uv (SurfaceGeometry::dpds,
  // dpdt; meshes: T and B of 7.36): ray differentials map a footprint through them.
  Vec3 dpds{0.0};
  Vec3 dpdt{0.0};
  // Handedness of the tangent frame (7.40) in world space: B = sign (N x T). Shapes: from
  // dpdt; meshes: the interpolated vertex signs (Listing 7.1, or the file's), else the
  // triangle's own.
  double tangentSign = 1.0;
  // Intersected by Embree in float (a triangle mesh) rather than in double (a shape).
  bool floatPrecision = false;
  std::uint32_t objectId = 0;
  std::uint32_t materialId = 0;
};

// The material of the instance `hit` lies on.
std::uint32_t hitMaterialId(const SceneGeometry& geometry, const SceneHit& hit);

// Completes the surface record of `hit`, which an accelerator built from `geometry` returned
// for `worldRay`. Call it for the closest hit only. `detail` (geometry/shape.hpp): Shading
// fills point, normals, precision and ids; Full also uv, tangent, dpds, dpdt and tangentSign,
// which cost world transforms, the shapes' trigonometry and, on meshes, the triangle's uv
// derivatives. The fields Shading fills are the same numbers Full gives; the others keep
// their defaults.
SurfaceRecord completeSurfaceRecord(const SceneGeometry& geometry, const Ray& worldRay,
                                    const SceneHit& hit,
                                    SurfaceDetail detail = SurfaceDetail::Full);

// Asks the CPU to fetch what completeSurfaceRecord will read for a mesh hit (the triangle's
// vertex attributes); nothing for a shape hit. Called for every hit of a packet before the
// first record is completed, the packet's cache misses overlap instead of following each other.
void prefetchSurfaceRecord(const SceneGeometry& geometry, const SceneHit& hit);

// Where an auxiliary ray of a ray differential (the ray through the neighbouring pixel, or
// its reflection) meets the surface `hit` lies on, for texture footprints (7.20): the same
// shape instance, or the plane of the same triangle with its vertex attributes extrapolated
// past the edges (as GL's helper pixels extrapolate them). nullopt when the ray misses the
// shape or runs parallel to the triangle's plane; the caller then uses the tangent plane.
// Shape hits are searched beyond tMin (a fraction of the main hit's t keeps a ray that leaves
// the same shape from finding its own origin).
std::optional<SurfaceRecord> auxiliarySurface(const SceneGeometry& geometry, const SceneHit& hit,
                                              const Ray& auxiliaryRay, double tMin);

// The ray in the instance's object space: not renormalized, so t is unchanged (6.51).
inline Ray toObjectSpace(const Transform& objectToWorld, const Ray& worldRay) {
  return {objectToWorld.inversePoint(worldRay.origin),
          objectToWorld.inverseVector(worldRay.direction)};
}

}  // namespace crossray
