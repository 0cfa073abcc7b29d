#include "export/export.hpp"

#include <algorithm>
#include <array>
#include <utility>

#include "export/export_formats.hpp"
#include "math/errors.hpp"

namespace crossray {

namespace {

struct FormatName {
  ExportFormat format;
  std::string_view name;
  std::string_view extension;
};

constexpr std::array<FormatName, 5> kFormats{{
    {ExportFormat::PovRay, "pov", ".pov"},
    {ExportFormat::Mitsuba, "mitsuba", ".xml"},
    {ExportFormat::Pbrt, "pbrt", ".pbrt"},
    {ExportFormat::Gltf, "gltf", ".gltf"},
    {ExportFormat::Glb, "glb", ".glb"},
}};

std::string lowercase(std::string text) {
  std::transform(text.begin(), text.end(), text.begin(),
                 [](unsigned char c) { return char(c >= 'A' && c <= 'Z' ? c - 'A' + 'a' : c); });
  return text;
}

}  // namespace

std::optional<ExportFormat> exportFormatFromName(std::string_view name) {
  for (const FormatName& f : kFormats) {
    if (f.name == name) return f.format;
  }
  return std::nullopt;
}

std::string_view exportFormatName(ExportFormat format) {
  for (const FormatName& f : kFormats) {
    if (f.format == format) return f.name;
  }
  return "unknown";
}

std::optional<ExportFormat> exportFormatFromExtension(const std::string& path) {
  const std::string lower = lowercase(path);
  for (const FormatName& f : kFormats) {
    if (lower.size() > f.extension.size() &&
        lower.compare(lower.size() - f.extension.size(), f.extension.size(), f.extension) == 0) {
      return f.format;
    }
  }
  return std::nullopt;
}

std::string exportFormatNames() {
  std::string names;
  for (std::size_t i = 0; i < kFormats.size(); ++i) {
    if (i > 0) names += i + 1 == kFormats.size() ? " or " : ", ";
    names += kFormats[i].name;
  }
  return names;
}

void ExportApproximations::note(const std::string& what) {
  if (strict_) throw InputError(what + " (approximated; --strict refuses approximations)");
  if (std::find(notes_.begin(), notes_.end(), what) == notes_.end()) notes_.push_back(what);
}

int exportTessellationLevel(const SceneDesc& scene, const ObjectDesc& object,
                            const ExportOptions& options) {
  if (options.tessellationLevel) return *options.tessellationLevel;
  return object.tessellationLevel.value_or(scene.settings.tessellationLevel);
}

ExportResult exportScene(const SceneDesc& scene, ExportFormat format, const std::string& mainName,
                         const ExportOptions& options) {
  ExportApproximations approximations(options.strict);
  ExportResult result;
  switch (format) {
    case ExportFormat::PovRay:
      result.files = exportPovRay(scene, mainName, options, approximations);
      break;
    case ExportFormat::Mitsuba:
      result.files = exportMitsuba(scene, mainName, options, approximations);
      break;
    case ExportFormat::Pbrt:
      result.files = exportPbrt(scene, mainName, options, approximations);
      break;
    case ExportFormat::Gltf:
    case ExportFormat::Glb:
      result.files =
          exportGltf(scene, mainName, format == ExportFormat::Glb, options, approximations);
      break;
  }
  result.approximations = approximations.notes();
  return result;
}

}  // namespace crossray
