#pragma once
// C++ side of the shared BRDF: brdf.glsl evaluated in double precision with GLM, which mirrors
// GLSL's built-ins. The functions and their convention (per-light terms include N.L and exclude
// the light colour) are documented in brdf.glsl; the raster path embeds the same file
// (shading/brdf_glsl_source.hpp).
#include <glm/glm.hpp>

namespace crossray::brdf {

using real = double;
using real2 = glm::dvec2;
using real3 = glm::dvec3;
using real4 = glm::dvec4;

// brdf.glsl calls GLSL's built-ins unqualified; vector arguments would find them by ADL, scalar
// ones need these.
using glm::abs;
using glm::clamp;
using glm::cross;
using glm::length;
using glm::dot;
using glm::cos;
using glm::exp;
using glm::max;
using glm::min;
using glm::normalize;
using glm::pow;
using glm::sin;
using glm::sqrt;

}  // namespace crossray::brdf

// The file is included by many translation units, so its functions must be inline in C++;
// GLSL has no such keyword (brdf_prelude.glsl defines the macro empty).
#define CROSSRAY_SHARED inline
namespace crossray::brdf {
#include "shading/brdf.glsl"
}  // namespace crossray::brdf
#undef CROSSRAY_SHARED
