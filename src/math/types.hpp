#pragma once
// Vector and matrix types. GLM mirrors GLSL, so the shared BRDF source compiles in both.
// The CPU pipeline works in double precision (the torus needs it, and references should
// not depend on float rounding); the GL path and Embree's ray structures use float.
#include <limits>

#include <glm/glm.hpp>

namespace crossray {

using Vec2 = glm::dvec2;
using Vec3 = glm::dvec3;
using Vec4 = glm::dvec4;
using Mat3 = glm::dmat3;
using Mat4 = glm::dmat4;

using Vec2f = glm::vec2;
using Vec3f = glm::vec3;
using Vec4f = glm::vec4;
using Mat4f = glm::mat4;

inline constexpr double kPi = 3.14159265358979323846;
inline constexpr double kInfinity = std::numeric_limits<double>::infinity();

}  // namespace crossray
