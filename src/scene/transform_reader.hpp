#pragma once
// Internal to crossray_scene: the `transform` list of a scene file.
#include "math/transform.hpp"
#include "scene/yaml_value.hpp"

namespace crossray::scene_detail {

// A list of steps, each a map with exactly one key, applied in the order listed: for steps
// S1, S2, ..., Sn the object-to-world matrix is M = Sn ... S2 S1 (column vectors), so S1
// acts on the object first. Steps: translate [x, y, z]; scale s or [x, y, z];
// rotate {axis: [x, y, z], angle: degrees} (right-hand rule, 4.22); quaternion [w, x, y, z]
// (scalar first, 4.32; normalized); matrix: 16 numbers or 4 rows of 4, row-major as printed
// in the book (the bottom row must be 0 0 0 1). An empty value is the identity.
Transform readTransform(const Value& value);

}  // namespace crossray::scene_detail
