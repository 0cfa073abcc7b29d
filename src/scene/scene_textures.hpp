#pragma once
// Every texture a scene uses, loaded once before rendering through one TextureLibrary: each
// material's maps and the environment. Both pipelines build this from the same SceneDesc,
// so the ray tracer samples and the raster path uploads the same MIP chains.
#include <cstdint>
#include <memory>
#include <vector>

#include "scene/scene.hpp"
#include "texture/texture.hpp"
#include "texture/texture_library.hpp"

namespace crossray {

// The maps of one material, null where it has none.
struct MaterialTextures {
  std::shared_ptr<const MipChain> diffuse, gloss, emission, roughness, occlusion, normal, height;
};

class SceneTextures {
 public:
  // Loads through `library`: its warnings and strictness apply.
  SceneTextures(const SceneDesc& scene, TextureLibrary& library);
  const MaterialTextures& material(std::uint32_t index) const { return materials_.at(index); }
  const CubeMap* environment() const { return environment_.get(); }

 private:
  std::vector<MaterialTextures> materials_;
  std::shared_ptr<const CubeMap> environment_;
};

}  // namespace crossray
