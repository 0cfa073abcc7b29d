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
    if (name == "depth") aovs.push_back(Aov::Depth);
    else if (name == "normal") aovs.push_back(Aov::Normal);
    else if (name == "albedo") aovs.push_back(Aov::Albedo);
    else if (name == "id") aovs.push_back(Aov::ObjectId);
    else throw UsageError(command + ": unknown AOV '" + name + "' (depth, normal, albedo, id, all, none)");
  }
  return aovs;
}

Image toImage(const FrameBuffer& frame, const std::vector<Aov>& aovs) {
  const PixelWindow& w = frame.window;
  Image image(w.width(), w.height());
  image.setFrame(w.x0, w.y0, frame.fullWidth, frame.fullHeight);
  for (Aov aov : aovs) image.addAov(aov);
  for (int y = w.y0; y < w.y1; ++y) {
    for (int x = w.x0; x < w.x1; ++x) {
      const std::size_t i = frame.index(x, y);
      const int ix = x - w.x0, iy = y - w.y0;
      image.setBeauty(ix, iy, frame.rgba[i]);
      if (image.hasAov(Aov::Depth)) image.setDepth(ix, iy, frame.depth[i]);
      if (image.hasAov(Aov::Normal)) image.setNormal(ix, iy, frame.normal[i]);
      if (image.hasAov(Aov::Albedo)) image.setAlbedo(ix, iy, frame.albedo[i]);
      if (image.hasAov(Aov::ObjectId)) image.setObjectId(ix, iy, frame.objectId[i]);
    }
  }
  return image;
}

Image toImage(const RasterFrame& frame, const std::vector<Aov>& aovs) {
  Image image(frame.width, frame.height);
  for (Aov aov : aovs) image.addAov(aov);
  for (int y = 0; y < frame.height; ++y) {
    for (int x = 0; x < frame.width; ++x) {
      const std::size_t i = std::size_t(y) * std::size_t(frame.width) + std::size_t(x);
      image.setBeauty(x, y, frame.rgba[i]);
      if (image.hasAov(Aov::Depth)) image.setDepth(x, y, frame.depth[i]);
      if (image.hasAov(Aov::Normal)) image.setNormal(x, y, frame.normal[i]);
      if (image.hasAov(Aov::Albedo)) image.setAlbedo(x, y, frame.albedo[i]);
      if (image.hasAov(Aov::ObjectId)) image.setObjectId(x, y, frame.objectId[i]);
    }
  }
  return image;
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
                                      const SceneDesc& scene) {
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
      {"samples", film.samplesPerPixel},
      {"seed", std::to_string(film.seed)},
      {"pipeline", command},
  };
}

}  // namespace crossray::cli
