#pragma once
// The shared BRDF as GLSL text for the raster path: the bytes of brdf_prelude.glsl and
// brdf.glsl, embedded at configure time by cmake/CrossrayEmbedText.cmake (editing either file
// re-runs CMake). A shader is assembled as
//   "#version 450 core\n" + kBrdfGlslPrelude + kBrdfGlslSource + the shader's own code.

namespace crossray {

extern const char* const kBrdfGlslPrelude;  // src/shading/brdf_prelude.glsl
extern const char* const kBrdfGlslSource;   // src/shading/brdf.glsl

}  // namespace crossray
