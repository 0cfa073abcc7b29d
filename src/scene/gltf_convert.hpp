#pragma once
// Internal to crossray_scene: a validated glTF model converted into scene parts, with what
// loadGltfScene needs besides the asset to choose its defaults.
#include <optional>
#include <string>

#include "geometry/bounds.hpp"
#include "scene/gltf_loader.hpp"

namespace crossray::gltf_detail {

struct ConvertedGltf {
  GltfAsset asset;
  Bounds3 bounds;                    // of every placed object, in world space
  std::optional<double> filmAspect;  // width / height the file's camera asks for
};

ConvertedGltf loadAndConvert(const std::string& path, const GltfOptions& options);

}  // namespace crossray::gltf_detail
