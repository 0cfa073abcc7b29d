#pragma once
// The options of every command that loads a scene: -D overrides of the scene file's values
// (docs/scene-format.md, "Overrides") and, for .gltf/.glb files, the scene, the camera
// (docs/gltf.md, "Choosing the camera") and the BRDF of the materials.
#include <optional>
#include <string>
#include <vector>

#include "cli/args.hpp"
#include "image/image.hpp"
#include "scene/gltf_loader.hpp"
#include "scene/scene.hpp"
#include "scene/scene_loader.hpp"

namespace crossray::cli {

// --define (-D), --gltf-scene, --camera, --eye, --look-at, --up, --fov, --gltf-brdf.
std::vector<OptionSpec> sceneOptions();

// What those options ask of the load of one scene file.
struct SceneRequest {
  std::string path;
  std::vector<SceneOverride> overrides;
  std::optional<GltfOptions> gltf;  // set when a glTF option is given
};

// Checks the options against the file before anything is loaded: a glTF option on a YAML
// scene, --camera with --eye, --eye without --look-at are UsageError (prefixed with
// `command`); a malformed -D is an InputError naming it.
SceneRequest sceneRequest(const std::string& command, const Args& args, const std::string& path);

// Throws InputError, as loadScene.
SceneDesc loadRequestedScene(const SceneRequest& request);

// The image attribute "overrides": the -D texts in order, one a line; nullopt without any.
std::optional<Attribute> overridesAttribute(const SceneRequest& request);

}  // namespace crossray::cli
