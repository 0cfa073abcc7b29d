#pragma once
// The raster path's own GLSL (everything else is the shared shading source, shading/brdf.hpp).
// The main fragment shader's light arrays hold brdf::kMaxLights lights.
namespace crossray::raster_shaders {

extern const char* const kMainVertex;
// The raster path's own fragment functions, after the shared BRDF and before every fragment
// shader's own code.
extern const char* const kFragmentCommon;
extern const char* const kMainFragment;        // placed after the shared BRDF and kFragmentCommon
extern const char* const kBackgroundFragment;  // after the shared BRDF, with kProbeVertex
extern const char* const kShadowVertex;
// The casters' alpha test (casterMaskedOut), before kShadowFragment and kTransmissionFragment.
extern const char* const kCasterAlphaTest;
extern const char* const kShadowFragment;  // after the shared BRDF (its uv transform)
extern const char* const kTransmissionVertex;
extern const char* const kTransmissionFragment;  // after the shared BRDF (Fresnel, lights)
extern const char* const kProbeVertex;

}  // namespace crossray::raster_shaders
