#pragma once
// Internal to crossray_scene: everything in a tinygltf model is checked here before the
// converter reads any of it. tinygltf 2.7 checks little itself: it keeps indices as given,
// does not hold accessors or buffer views against their buffers, and keeps values outside
// their ranges.
#include <string>
#include <vector>

#include "scene/gltf_files.hpp"
#include "scene/gltf_loader.hpp"
#include "scene/gltf_tinygltf.hpp"

namespace crossray::gltf_detail {

// The extensions the converter reads; a file that requires any other one is refused.
bool isSupportedExtension(const std::string& name);

// Throws InputError "<shown>: <object>: <problem>" at the first problem: a reference to an
// object that does not exist; a buffer view outside its buffer; an accessor or sparse
// substitution outside its buffer view, misaligned, with a type the attribute does not
// allow, or indexing past the accessor; a node cycle, a node with two parents; a value
// outside its range. What is valid but not used is reported in `warnings`.
// Images whose bytes lie in a buffer crossray does not read get their ImageRef::missing set.
void validateModel(const tinygltf::Model& model, PreparedAsset& prep, const GltfOptions& options,
                   std::vector<std::string>& warnings);

// The light a node places (KHR_lights_punctual), or -1. Valid after validateModel.
int nodeLight(const tinygltf::Node& node);

}  // namespace crossray::gltf_detail
