#include "cli/render_output.hpp"

#include <filesystem>
#include <sstream>

#include "cli/args.hpp"
#include "image/sha256.hpp"
#include "math/errors.hpp"
#include "math/input_files.hpp"
#include "math/libm_variant.hpp"
#include "version.hpp"

namespace crossray::cli {

std::vector<Aov> parseAovs(const std::string& command, const std::string& text) {
  if (text == "all") return {Aov::Depth, Aov::Normal, Aov::Albedo, Aov::ObjectId};
  if (text == "none") return {};
  std::vector<Aov> aovs;
  std::istringstream in(text);
  std::string name;
  while (std::getline(in, name, ',')) {
    if (name == "depth")
      aovs.push_back(Aov::Depth);
    else if (name == "normal")
      aovs.push_back(Aov::Normal);
    else if (name == "albedo")
      aovs.push_back(Aov::Albedo);
    else if (name == "id")
      aovs.push_back(Aov::ObjectId);
    else
      throw UsageError(command + ": unknown AOV '" + name +
                       "' (depth, normal, albedo, id, all, none)");
  }
  return aovs;
}

std::string commandLine(const std::string& command, int argc, char** argv) {
  std::string line = "crossray " + command;
  for (int i = 0; i < argc; ++i) line += std::string(" ") + argv[i];
  return line;
}

void refuseOverwritingInputs(const std::string& output, const SceneDesc& scene) {
  for (const std::string& input : sceneInputFiles(scene)) {
    if (sameFile(output, input)) {
      throw InputError("-o " + output + " is the input file " + input +
                       " (by device and inode): refusing to overwrite an input");
    }
  }
}

std::string inputListing(const SceneDesc& scene) {
  namespace fs = std::filesystem;
  std::error_code ec;
  const fs::path base = fs::weakly_canonical(fs::absolute(scene.sourceFile, ec).parent_path(), ec);
  std::string listing;
  for (const std::string& file : sceneInputFiles(scene)) {
    const fs::path canonical = fs::weakly_canonical(fs::absolute(file, ec), ec);
    fs::path shown = ec ? fs::path(file) : canonical.lexically_relative(base);
    if (shown.empty()) shown = canonical;
    listing += sha256File(file) + "  " + shown.generic_string() + "\n";
  }
  return listing;
}

std::vector<Attribute> commonMetadata(const std::string& command, int argc, char** argv,
                                      const SceneDesc& scene, int samples) {
  const std::string& scenePath = scene.sourceFile;
  const FilmDesc& film = scene.film;
  const std::string inputs = inputListing(scene);
  return {
      {"version", std::string(kVersion)},
      {"gitCommit", std::string(kGitCommit)},
      {"commandLine", commandLine(command, argc, argv)},
      {"sceneFile", scenePath},
      {"sceneSha256", sha256File(scenePath)},
      {"inputs", inputs},
      {"inputsSha256", sha256Hex(inputs)},
      {"libm", libmVariant()},
      {"resolution", std::to_string(film.width) + "x" + std::to_string(film.height)},
      {"samples", samples},
      {"seed", std::to_string(film.seed)},
      {"pipeline", command},
  };
}

}  // namespace crossray::cli
