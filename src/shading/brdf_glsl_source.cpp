#include "shading/brdf_glsl_source.hpp"

namespace crossray {

std::string sharedShadingGlsl() {
  return std::string(kBrdfGlslPrelude) + kBrdfGlslTerms + kBrdfGlslLights + kBrdfGlslMaterials +
         kBrdfGlslShadingEquation;
}

}  // namespace crossray
