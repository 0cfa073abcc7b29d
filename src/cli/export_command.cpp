// crossray export SCENE --to FORMAT -o OUT: the scene in another renderer's format
// (docs/export.md). Every file is made in memory first; then the side files and last the main
// file are written, each atomically, so a failed export writes nothing and a reader of the
// main file finds its side files complete.
#include <filesystem>
#include <iostream>
#include <string>
#include <vector>

#include "cli/args.hpp"
#include "cli/commands.hpp"
#include "cli/render_output.hpp"
#include "cli/scene_options.hpp"
#include "export/export.hpp"
#include "image/image_io.hpp"
#include "math/errors.hpp"
#include "math/input_files.hpp"
#include "scene/gltf_loader.hpp"
#include "scene/scene_loader.hpp"

namespace crossray::cli {

namespace {

namespace fs = std::filesystem;

// Where each file of the export goes: the main file (files[0]) at -o, side files beside it.
std::vector<fs::path> exportPaths(const fs::path& mainPath, const ExportResult& result) {
  std::vector<fs::path> paths;
  for (std::size_t i = 0; i < result.files.size(); ++i)
    paths.push_back(i == 0 ? mainPath : mainPath.parent_path() / fs::path(result.files[i].name));
  return paths;
}

// An export never overwrites a file its scene was read from: not with its main file, nor with
// a side file (a glTF scene's b.bin, exported with -o b.gltf, would be its buffer).
void refuseExportOverInputs(const std::vector<fs::path>& paths, const SceneDesc& scene) {
  const std::vector<std::string> inputs = sceneInputFiles(scene);
  for (std::size_t i = 0; i < paths.size(); ++i) {
    for (const std::string& input : inputs) {
      if (!sameFile(paths[i].string(), input)) continue;
      const std::string what =
          i == 0 ? "-o " + paths[0].string()
                 : "the side file " + paths[i].string() + " of -o " + paths[0].string();
      throw InputError(what + " is the input file " + input +
                       " (by device and inode): refusing to overwrite an input");
    }
  }
}

void writeExport(const std::vector<fs::path>& paths, const ExportResult& result) {
  // Side files first, the main file (files[0]) last.
  for (std::size_t i = result.files.size(); i-- > 0;) {
    const ExportedFile& file = result.files[i];
    const fs::path& path = paths[i];
    if (i > 0 && !path.parent_path().empty()) {
      std::error_code ec;
      fs::create_directories(path.parent_path(), ec);
      if (ec) {
        throw RenderError("cannot create folder " + path.parent_path().string() + ": " +
                          ec.message());
      }
    }
    writeFileAtomically(path.string(),
                        std::vector<unsigned char>(file.bytes.begin(), file.bytes.end()));
  }
}

}  // namespace

int runExport(int argc, char** argv) {
  Args args("export", "crossray export SCENE --to FORMAT -o OUT",
            "Writes the scene in another renderer's format (docs/export.md): POV-Ray 3.7 (pov),\n"
            "Mitsuba 3 XML (mitsuba), pbrt-v4 (pbrt), glTF 2.0 (gltf: .gltf + .bin; glb).\n"
            "Shapes a target has no primitive for are tessellated; what a target cannot\n"
            "express exactly is written as its closest equivalent, with one warning each.",
            {
                {"to", "FORMAT", "pov, mitsuba, pbrt, gltf or glb (default: from OUT's extension)"},
                {"output", "OUT", "the main file; side files (meshes, buffers) go beside it"},
                {"tessellation", "LEVEL",
                 "tessellation level of shapes the target has no primitive for (default: each "
                 "object's tessellation, else the scene's render.tessellation)"},
                {"strict", "", "refuse to approximate: exit 2 at the first approximation"},
                {"width", "N", "the film width to export for (as trace's --width)"},
                {"height", "N", "the film height to export for (as trace's --height)"},
                {"variant", "NAME",
                 "beauty (default), or ids (pov only): object ids and eye distances as flat\n"
                 "colours, for the geometry check against the id and Z AOVs (docs/export.md)"},
            },
            sceneOptions());
  if (!args.parse(argc, argv)) return kExitSuccess;
  if (args.positionals().size() != 1) throw UsageError("export: give exactly one SCENE");
  const std::string scenePath = args.positionals()[0];
  const std::vector<std::string> outputs = args.values("output");
  if (outputs.size() != 1 || outputs[0].empty()) throw UsageError("export: -o OUT is required");
  const std::string& out = outputs[0];

  std::optional<ExportFormat> format;
  if (const auto name = args.value("to")) {
    format = exportFormatFromName(*name);
    if (!format) {
      throw UsageError("export: --to must be " + exportFormatNames() + ", got '" + *name + "'");
    }
  } else {
    format = exportFormatFromExtension(out);
    if (!format) {
      throw UsageError("export: give --to FORMAT (" + exportFormatNames() +
                       "); OUT's extension names none");
    }
  }
  ExportOptions options;
  options.tessellationLevel = args.intValue("tessellation", 1, kMaxTessellationLevel);
  options.strict = args.has("strict");
  if (const auto variant = args.value("variant")) {
    if (*variant == "ids") {
      if (*format != ExportFormat::PovRay) throw UsageError("export: --variant ids needs --to pov");
      options.variant = ExportVariant::Ids;
    } else if (*variant != "beauty") {
      throw UsageError("export: --variant must be beauty or ids, got '" + *variant + "'");
    }
  }
  const SceneRequest request = sceneRequest("export", args, scenePath);

  const FilmSizeRequest filmSize = args.filmSize();
  SceneDesc scene = loadRequestedScene(request);
  if (const auto size = filmSize.over(scene.film.width, scene.film.height))
    resizeFilm(scene, size->width, size->height);
  for (const std::string& warning : scene.warnings)
    std::cerr << "crossray export: warning: " << warning << "\n";

  const ExportResult result =
      exportScene(scene, *format, fs::path(out).filename().string(), options);
  for (const std::string& note : result.approximations)
    std::cerr << "crossray export: warning: approximated: " << note << "\n";
  const std::vector<fs::path> paths = exportPaths(fs::path(out), result);
  refuseExportOverInputs(paths, scene);
  writeExport(paths, result);
  std::cout << "crossray export: wrote " << out;
  const std::size_t sideFiles = result.files.size() - 1;
  if (sideFiles > 0)
    std::cout << " and " << sideFiles << (sideFiles == 1 ? " side file" : " side files");
  const std::size_t notes = result.approximations.size();
  std::cout << " (" << exportFormatName(*format) << ", " << notes
            << (notes == 1 ? " approximation)\n" : " approximations)\n");
  return kExitSuccess;
}

}  // namespace crossray::cli
