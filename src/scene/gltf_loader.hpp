#pragma once
// glTF 2.0 files (.gltf with its buffers and images, .glb, data URIs) as scene parts or a
// whole SceneDesc (docs/gltf.md). Files are untrusted: every file access stays inside the
// asset's folder and within a byte budget, the JSON is checked before tinygltf sees it, and
// every index, range and value is checked before any data is read. Every problem is an
// InputError "file.gltf: accessor 3: message"; what is accepted but not rendered (animations,
// skins, unsupported extensions, ...) is listed in `warnings`.
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "geometry/vertex_normals.hpp"
#include "scene/scene.hpp"

namespace crossray {

// A view given instead of the file's cameras (docs/gltf.md, "Choosing the camera"): a
// perspective camera at `eye` looking at `lookAt`.
struct GltfView {
  Vec3 eye{0.0};
  Vec3 lookAt{0.0, 0.0, -1.0};
  Vec3 up{0.0, 1.0, 0.0};
  double verticalFov = 45.0 * kPi / 180.0;  // radians, the default camera's
};

struct GltfOptions {
  int scene = -1;  // -1: the file's `scene`, else scene 0 (or every root node if it has none)
  std::uintmax_t maxFileBytes = 256ull << 20;  // each file: the .gltf/.glb and each buffer
  std::uintmax_t maxTotalBytes = 1ull << 30;   // all bytes read or decoded in one load
  // Primitives without NORMAL: by default flat, as glTF specifies; Smooth averages the face
  // normals (geometry/vertex_normals.hpp, each triangle a face).
  VertexNormalOptions normals = {};
  // The BRDF of the file's metallic-roughness materials: by default the glTF specification's
  // own (its Appendix B), as glTF viewers show the model; Book maps them to the book's
  // Cook-Torrance (docs/gltf.md, "Materials").
  MetallicRoughnessBrdf metallicRoughnessBrdf = MetallicRoughnessBrdf::Gltf;
  // Which of the file's cameras: "" or "auto", the one of the scene's node with the lowest
  // index; else a camera's index, its name, or the name of a node with a camera. A camera
  // that does not exist, or that no node of the scene places, is an InputError.
  std::string camera;
  // loadGltfScene: this view instead of any camera (the film stays as the file sizes it).
  std::optional<GltfView> view;
};

// The parts of a scene a glTF file gives. Objects' `material` indexes `materials`; the
// camera is the first one the scene places (docs/gltf.md), lights are KHR_lights_punctual.
struct GltfAsset {
  std::vector<MaterialDesc> materials;
  std::vector<ObjectDesc> objects;
  std::optional<CameraDesc> camera;
  std::vector<LightDesc> lights;
  std::vector<std::string> warnings;
  std::vector<std::string> inputFiles;  // the glTF file and the buffer files it read
};

// Objects placed from one file beyond this are refused (a small file can instance a mesh of
// many primitives from many nodes).
inline constexpr std::size_t kMaxGltfObjects = std::size_t(1) << 20;

// Throws InputError.
GltfAsset loadGltf(const std::string& path, const GltfOptions& options = {});

// The asset as a whole scene: its camera, else one framing the scene's bounding sphere; its
// lights, else one directional light and an ambient term (docs/gltf.md, "Defaults").
SceneDesc loadGltfScene(const std::string& path, const GltfOptions& options = {});

// True for names ending in .gltf or .glb, in any case.
bool isGltfPath(const std::string& path);

}  // namespace crossray
