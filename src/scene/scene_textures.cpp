#include "scene/scene_textures.hpp"

namespace crossray {

namespace {

std::shared_ptr<const MipChain> load(TextureLibrary& library,
                                     const std::optional<TextureBinding>& binding) {
  return binding ? library.get(*binding) : nullptr;
}

}  // namespace

SceneTextures::SceneTextures(const SceneDesc& scene, TextureLibrary& library) {
  materials_.reserve(scene.materials.size());
  for (const MaterialDesc& m : scene.materials) {
    materials_.push_back({load(library, m.diffuseMap), load(library, m.glossMap),
                          load(library, m.emissionMap), load(library, m.roughnessMap),
                          load(library, m.occlusionMap), load(library, m.normalMap),
                          load(library, m.heightMap)});
  }
  if (scene.environment) {
    environment_ = library.environment(scene.environment->cubeFaces, scene.environment->equirect,
                                       scene.environment->where);
  }
}

}  // namespace crossray
