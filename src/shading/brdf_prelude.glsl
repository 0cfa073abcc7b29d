// GLSL side of the shared BRDF: the raster path places this text after its own #version line
// (4.50 core) and before brdf.glsl. shading/brdf.hpp makes the same three names for C++.
// GLSL has no typedef, hence macros; single precision, as the GL path renders in float.
#define real float
#define real3 vec3
#define CROSSRAY_SHARED
