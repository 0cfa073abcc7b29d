#pragma once
// C++ side of the shared shading source: brdf_terms.glsl, lights.glsl, materials.glsl and
// shading_equation.glsl evaluated in double precision with GLM, which mirrors GLSL's built-ins.
// The functions and their convention (per-light terms include N.L and exclude the light
// colour) are documented in those files; the raster path embeds the same files
// (shading/brdf_glsl_source.hpp).
#include <glm/glm.hpp>

namespace crossray::brdf {

using real = double;
using real2 = glm::dvec2;
using real3 = glm::dvec3;
using real4 = glm::dvec4;

// The shared files call GLSL's built-ins unqualified; vector arguments would find them by ADL,
// scalar ones need these.
using glm::abs;
using glm::clamp;
using glm::cos;
using glm::cross;
using glm::dot;
using glm::exp;
using glm::length;
using glm::max;
using glm::min;
using glm::normalize;
using glm::pow;
using glm::sin;
using glm::sqrt;

// double: a tangent shorter than 1e-9 of its length after Gram-Schmidt is parallel to N
// (TangentFrameX); brdf_prelude.glsl has float's.
constexpr real kParallelThreshold = 1e-9;

}  // namespace crossray::brdf

// The file is included by many translation units, so its functions must be inline in C++;
// GLSL has no such keyword (brdf_prelude.glsl defines the macro empty).
#define CROSSRAY_SHARED inline
namespace crossray::brdf {
#include "shading/brdf_terms.glsl"
#include "shading/lights.glsl"
#include "shading/materials.glsl"
#include "shading/shading_equation.glsl"
}  // namespace crossray::brdf
#undef CROSSRAY_SHARED
