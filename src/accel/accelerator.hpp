#pragma once
// The ray queries every accelerator answers. Implementations are immutable after
// construction, and both queries may be called concurrently from any number of threads.
#include "accel/scene_geometry.hpp"

namespace crossray {

class Accelerator {
 public:
  virtual ~Accelerator() = default;

  // Nearest hit with tMin < t < tMax along worldRay (t as in (6.51): the direction need not be
  // unit length). Requires 0 <= tMin < tMax and a finite, non-zero direction; tMax may be
  // infinite. On a hit fills `hit` and returns true; on a miss leaves `hit` untouched.
  virtual bool intersect(const Ray& worldRay, double tMin, double tMax, SceneHit& hit) const = 0;

  // Whether anything lies in (tMin, tMax): the shadow-ray query, free to stop at any hit.
  virtual bool occluded(const Ray& worldRay, double tMin, double tMax) const = 0;

  // The description this accelerator was built from (for completeSurfaceRecord).
  virtual const SceneGeometry& geometry() const = 0;
};

}  // namespace crossray
