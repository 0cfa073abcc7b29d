#pragma once
#include "math/types.hpp"

namespace crossray {

// P(t) = S + t V (5.2). V need not be unit length: object-space rays are not renormalized,
// so t means the same thing in world and object space (6.51).
struct Ray {
  Vec3 origin;
  Vec3 direction;

  Vec3 at(double t) const { return origin + t * direction; }
};

}  // namespace crossray
