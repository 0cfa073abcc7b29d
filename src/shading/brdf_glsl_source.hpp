#pragma once
// The shared shading source as GLSL text for the raster path: the bytes of brdf_prelude.glsl
// and the four shared files, embedded at configure time by cmake/CrossrayEmbedText.cmake
// (editing one re-runs CMake). A shader is assembled as
//   "#version 450 core\n" + sharedShadingGlsl() + the shader's own code.
#include <string>

namespace crossray {

extern const char* const kBrdfGlslPrelude;          // src/shading/brdf_prelude.glsl
extern const char* const kBrdfGlslTerms;            // src/shading/brdf_terms.glsl
extern const char* const kBrdfGlslLights;           // src/shading/lights.glsl
extern const char* const kBrdfGlslMaterials;        // src/shading/materials.glsl
extern const char* const kBrdfGlslShadingEquation;  // src/shading/shading_equation.glsl

// The prelude and the four files in the order shading/brdf.hpp includes them.
std::string sharedShadingGlsl();

}  // namespace crossray
