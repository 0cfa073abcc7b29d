// GLSL side of the shared shading source: the raster path places this text after its own
// #version line (4.50 core) and before brdf_terms.glsl, lights.glsl, materials.glsl and
// shading_equation.glsl. shading/brdf.hpp makes the same names for C++.
// GLSL has no typedef, hence macros; single precision, as the GL path renders in float.
#define real float
#define real2 vec2
#define real3 vec3
#define real4 vec4
#define CROSSRAY_SHARED
// float: a tangent shorter than 1e-5 of its length after Gram-Schmidt is parallel to N
// (TangentFrameX).
const real kParallelThreshold = 1e-5;
