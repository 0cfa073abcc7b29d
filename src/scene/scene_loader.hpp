#pragma once
// The crossray scene file (YAML, docs/scene-format.md) resolved into a SceneDesc.
// Every error is an InputError whose message starts with "file:line:column: " (1-based)
// and names the offending key or value; the CLI maps it to exit code 2.
#include <cstdint>
#include <string>
#include <vector>

#include "scene/scene.hpp"

namespace crossray {

// Limits on what a scene may ask for. Files are untrusted: these keep a hostile or broken
// file from exhausting memory or time, and are far above what a real scene needs.
inline constexpr std::uintmax_t kMaxSceneFileBytes = 8ull << 20;    // one YAML file
inline constexpr std::uintmax_t kMaxSceneTotalBytes = 16ull << 20;  // all YAML files of a load
inline constexpr int kMaxIncludeDepth = 16;  // the scene file itself is depth 0
inline constexpr int kMaxImageSide = 32768;  // film width and height
inline constexpr long long kMaxImagePixels = 1ll << 28;
inline constexpr int kMaxSamplesPerPixel = 65536;
inline constexpr int kMaxRecursionDepth = 64;      // render.max_depth
inline constexpr int kMaxTessellationLevel = 256;  // render.tessellation, object tessellation

// One override of a value of the scene file, `key.path=value` (the command line's -D;
// docs/scene-format.md, "Overrides"): the path's steps are map keys, list indices or the
// names of list items; the value is YAML flow text.
struct SceneOverride {
  std::string text;               // as given, for messages and metadata: "camera.eye=[0, 1, 5]"
  std::vector<std::string> path;  // "objects[2].radius" and "objects.2.radius": objects, 2, radius
  std::string value;              // "[0, 1, 5]"
};

// Throws InputError "-D text (command line): message" for text without '=', an empty path or
// an empty step of it.
SceneOverride parseSceneOverride(const std::string& text);

// "-D text (command line)": where messages about an override's value say it was given.
std::string overrideLocation(const SceneOverride& override);

// Reads the scene file at `path` and everything it includes. Relative paths inside a file
// (include, mesh file) are relative to that file's folder. The overrides change the tree of
// the file at `path` (not its includes) in order before it is read, and are read as if
// written there; a .gltf/.glb file takes none (InputError).
SceneDesc loadScene(const std::string& path, const std::vector<SceneOverride>& overrides = {});

// The same for scene text held in memory; `virtualName` stands for its path in messages and
// as the folder relative includes and mesh files are looked up in.
SceneDesc loadSceneFromString(const std::string& text, const std::string& virtualName,
                              const std::vector<SceneOverride>& overrides = {});

}  // namespace crossray
