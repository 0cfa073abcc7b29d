// GLSL side of the shared BRDF: the raster path places this text after its own #version line
// (4.50 core) and before brdf.glsl. shading/brdf.hpp makes the same three names for C++.
// GLSL has no typedef, hence macros; single precision, as the GL path renders in float.
#define real float
#define real2 vec2
#define real3 vec3
#define real4 vec4
#define CROSSRAY_SHARED
