#pragma once
// crossray export: a scene in another renderer's format (docs/export.md), so a user can render
// it in POV-Ray, Mitsuba 3, pbrt-v4 or a glTF viewer, and the peer tests can compare crossray
// with them. Exporters are pure: they return the files' bytes, and the command writes them
// (atomically, and only once every file is made), so a failed export leaves nothing behind.
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "scene/scene.hpp"

namespace crossray {

enum class ExportFormat { PovRay, Mitsuba, Pbrt, Gltf, Glb };

// "pov", "mitsuba", "pbrt", "gltf", "glb"; nullopt for anything else.
std::optional<ExportFormat> exportFormatFromName(std::string_view name);
std::string_view exportFormatName(ExportFormat format);
// The format an output file's extension implies (.pov, .xml, .pbrt, .gltf, .glb), or nullopt.
std::optional<ExportFormat> exportFormatFromExtension(const std::string& path);
// "pov, mitsuba, pbrt, gltf or glb": for messages.
std::string exportFormatNames();

// What the export is for. Beauty: the scene as it looks. Ids (POV-Ray only, for the peer
// tests' geometry check; docs/export.md): every object unlit, red its 1-based object id / 255,
// green its distance from the eye over a range the file declares.
enum class ExportVariant { Beauty, Ids };

struct ExportOptions {
  // The level (Shape::tessellate) of shapes the target has no primitive for; nullopt: each
  // object's own tessellation level, else the scene's render.tessellation_level, as the
  // raster pipeline draws them.
  std::optional<int> tessellationLevel;
  bool strict = false;  // an approximation is an error
  ExportVariant variant = ExportVariant::Beauty;
};

// What an exporter could not express exactly in its target. Each distinct note is kept once;
// under --strict the first one throws InputError with the note as its message.
class ExportApproximations {
 public:
  explicit ExportApproximations(bool strict) : strict_(strict) {}
  // `what` names the scene element and the approximation, e.g. "light 'key': attenuation
  // (1, 0.1, 0) written as inverse-square (glTF lights have no constant or linear term)".
  void note(const std::string& what);
  const std::vector<std::string>& notes() const { return notes_; }

 private:
  bool strict_;
  std::vector<std::string> notes_;
};

struct ExportedFile {
  // Relative to the main file's folder, '/'-separated, never absolute or with "..". The first
  // file of an export is the main file.
  std::string name;
  std::string bytes;
};

struct ExportResult {
  std::vector<ExportedFile> files;
  std::vector<std::string> approximations;  // ExportApproximations::notes()
};

// `scene` in `format`. `mainName` is the main file's name without its folder ("room.xml");
// side files (meshes, buffers) are named from it. Throws InputError for what the target cannot
// express at all, and under options.strict for the first approximation.
ExportResult exportScene(const SceneDesc& scene, ExportFormat format, const std::string& mainName,
                         const ExportOptions& options);

// The level an exporter tessellates `object` at (ExportOptions::tessellationLevel).
int exportTessellationLevel(const SceneDesc& scene, const ObjectDesc& object,
                            const ExportOptions& options);

}  // namespace crossray
