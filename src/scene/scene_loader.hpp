#pragma once
// The crossray scene file (YAML, docs/scene-format.md) resolved into a SceneDesc.
// Every error is an InputError whose message starts with "file:line:column: " (1-based)
// and names the offending key or value; the CLI maps it to exit code 2.
#include <cstdint>
#include <string>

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

// Reads the scene file at `path` and everything it includes. Relative paths inside a file
// (include, mesh file) are relative to that file's folder.
SceneDesc loadScene(const std::string& path);

// The same for scene text held in memory; `virtualName` stands for its path in messages and
// as the folder relative includes and mesh files are looked up in.
SceneDesc loadSceneFromString(const std::string& text, const std::string& virtualName);

}  // namespace crossray
