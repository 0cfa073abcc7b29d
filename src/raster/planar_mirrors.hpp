#pragma once
// Planar mirrors in the raster path (§5.6): the scene reflected in a flat mirror's plane,
// drawn with the projection's near plane replaced by the mirror plane (oblique near-plane
// clipping), is what the tracer's one mirror bounce sees through each pixel of the mirror.
// The geometry here needs no GL context: `check` asks the same questions of a scene.
#include <optional>

#include "math/types.hpp"
#include "scene/camera.hpp"
#include "scene/scene.hpp"

namespace crossray {

// The world-space plane <N, D> (unit N, D = -N.P0) of an object whose every point lies in one
// plane and whose every shading normal is that plane's normal (an analytic rectangle, disk,
// triangle or plane; a mesh with coplanar vertices and no bent vertex normals); nullopt
// otherwise.
std::optional<Vec4> flatSurfacePlane(const ObjectDesc& object);

// The plane of an object the raster path reflects the scene in: its material has a mirror
// colour and no normal or height map (which bend the reflection), and its surface is flat.
std::optional<Vec4> planarMirrorPlane(const SceneDesc& scene, const ObjectDesc& object);

// Whether one mirror bounce of the tracer is what the raster path draws: the scene has a
// mirror object, every object with a mirror material is a planar mirror, and no material is
// transmissive (the raster path refracts nothing).
bool mirrorsAllPlanar(const SceneDesc& scene);

// The reflection through the plane <N, D> (unit N): P' = P - 2 (N.P + D) N, for points
// (w = 1) and directions (w = 0) alike. It is its own inverse and flips handedness.
Mat4 reflectionMatrix(const Vec4& plane);

// The projection `projection` (glFrustum 5.52 or glOrtho 5.58) with its near plane replaced
// by the camera-space plane `clipPlane` (points with clipPlane.P >= 0 are kept; for a
// perspective camera its w is negative: the eye is on the clipped side): row 3 becomes
// u C - M4 (5.67), u = 2 (M4.Q) / (C.Q) (5.66), Q the view volume's corner opposite the near
// plane, Q = M^-1 Q' with Q' = <sgn C'x, sgn C'y, 1, 1>, C' = (M^-1)^T C (5.64). Points of the
// plane map to NDC z = -1. nullopt when C.Q <= 0: the whole view volume lies on the clipped
// side, and nothing of the reflected scene is in view.
std::optional<Mat4> obliqueProjection(const Mat4& projection, const Vec4& clipPlane);

// The camera's view of the scene reflected in the mirror plane `plane`: world points move by
// the reflection, then by the camera's view and the oblique projection whose near plane is
// the mirror's (so what lies behind the mirror is clipped). Shading stays at the real points:
// the viewer they see is the reflected eye (the reflected ray leaves the mirror towards them
// on the line from the reflected eye). nullopt when the camera sees the plane edge-on.
struct MirrorView {
  Mat4 viewProjection{1.0};
  // Of the ordinary projection with the reflected view: the background pass's directions
  // (the oblique far plane is not the camera's).
  Mat4 inverseViewProjection{1.0};
  Vec3 eye{0.0}, back{0.0};   // the reflected eye and camera back vector, in world space
  bool objectsInView = true;  // false: the view volume is all behind the mirror plane
};
std::optional<MirrorView> mirrorView(const Camera& camera, const Vec4& plane);

}  // namespace crossray
